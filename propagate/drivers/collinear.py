"""The load-level loop for several cracks on one line, or a periodic row (issue 27, docs/collinear.md).

Per load level: solve the configuration once at unit load (:mod:`propagate.physics.collinear_tips`),
and while some tip's ``G`` reaches the resistance ``R`` (``2 (rho_Gc + gamma_s)``, energy;
``2 gamma_s``, griffith) advance *those* tips by their crack's ``da`` (each tip by its own
criterion: a crack's inner and outer tips grow at different loads) and re-evaluate at the same
load.  Each evaluation is a step.

Coalescence.  When the ligament between two facing tips is at most ``cracks.coalescence_gap``
(or an increment would cross it) the two cracks become one: the merged crack spans from the left
crack's left tip to the right crack's right tip, and the run goes on from that reference
configuration.  Assumed at the merge (docs/collinear.md, "Coalescence"): the ligament's remaining
material is cut without a criterion (it is at most the gap tolerance), the faces of the merged
crack carry the same surface tension as before (no memory of the ligament), and the increment that
ends in the coalescence is charged its dissipation at its start (the configuration at its end has
no ligament to solve).  In a periodic row a coalescence across the cell's end cuts the body in
two: a ``separation`` event ends the run.

Slots.  Tips and cracks keep the slots of the initial layout (crack ``k``: tips ``2k``, ``2k + 1``);
a tip's position is ``X0 -+ advances * da`` exactly, so a resumed run continues bit for bit.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field, replace

import numpy as np

from ..files.history import Event, History, MemoryWriter
from ..physics.collinear_parts import CombinedCollinearTips
from ..physics.collinear_tips import CollinearTips, cracks_of, ligaments
from ..physics.criteria import make_criterion
from ..physics.tipstates import reference_grid
from .collinear_rows import largest_half, problems, profiles, slot_columns, strain_message, tip_name
from .stepping import step_until_done

log = logging.getLogger(__name__)


@dataclass
class RowState:
    """Everything the next step depends on: the load level, each tip slot's advances, the cracks as
    pairs of tip slots (left to right), and the run's bookkeeping."""

    step: int = 0
    k: int = 0
    advances: tuple = ()
    cracks: tuple = ()
    grown_here: int = 0
    initiated: bool = False
    unstable_here: bool = False
    total: float = 0.0
    done: bool = False
    #: the smallest critical load over the tips at the previous step (an unstable growth compares)
    prev_critical: float = math.inf
    flagged: set = field(default_factory=set)
    #: a large_strain event was recorded
    strained: bool = False


class CollinearSimulation:
    """One scene of several cracks (or a row): the load-level loop of the module docstring."""

    def __init__(self, scene, writer=None):
        self.scene = scene
        self.writer = writer if writer is not None else MemoryWriter()
        lay = scene.layout
        self.layout = lay
        #: the configurations' unit states; with ``[[load.parts]]`` each part's, combined per level (Q27)
        self.tips = CombinedCollinearTips(scene) if scene.load_parts is not None else CollinearTips(scene)
        self.resistance = make_criterion(scene).resistance
        n = lay.count
        self.x0 = np.array([c + side * a for c, a in zip(lay.centres, lay.a0s, strict=True) for side in (-1.0, 1.0)])
        self.da = np.repeat(np.asarray(lay.das, float), 2)
        self.outward = np.tile([-1.0, 1.0], n)
        self.x = reference_grid(scene.profile_points)
        self.stopped_by_admissibility = False

    # ------------------------------------------------------------------ geometry
    def initial(self) -> RowState:
        n = self.layout.count
        return RowState(advances=(0,) * (2 * n), cracks=tuple((2 * k, 2 * k + 1) for k in range(n)))

    def positions(self, advances) -> np.ndarray:
        """Each tip slot's position, ``X0 -+ advances da`` (exact, for resume)."""
        return self.x0 + self.outward * np.asarray(advances) * self.da

    def ends(self, st: RowState, advances=None) -> list[tuple[float, float]]:
        pos = self.positions(st.advances if advances is None else advances)
        return [(float(pos[lo]), float(pos[hi])) for lo, hi in st.cracks]

    def solved(self, st: RowState, advances=None):
        try:
            return self.tips.state(self.ends(st, advances), st.k)
        except ValueError as exc:
            from ..scene import SceneError
            raise SceneError(f"the solver refuses the configuration at step {st.step} ({exc}); the history "
                             "holds every step before") from None

    # ---------------------------------------------------------------------- loop
    def check(self) -> None:
        """Solve the initial configuration before anything is written (a refusal is a bad scene)."""
        self.solved(self.initial())

    def _event(self, st: RowState, kind: str, load: float, message: str) -> None:
        self.writer.event(Event(st.step, kind, float(largest_half(self.ends(st))), float(load), message))

    def _admissibility(self, st: RowState, state, load: float) -> bool:
        """Events for what the solve noted at a newly reached configuration; True if the run goes on."""
        key = self._judged_key(st.cracks, st.advances, st.k)
        if key in st.flagged or state.is_unloaded(load):
            return True
        st.flagged.add(key)
        found, nan = problems(state, self.scene.tol, st.cracks)
        for kind, msg in found:
            self._event(st, kind, load, msg)
        if found and (self.scene.on_inadmissible == "stop" or nan):
            self.stopped_by_admissibility = True
            return False
        return True

    def _judged_key(self, cracks, advances, level: int) -> tuple:
        """What admissibility is judged once for: a configuration, and with load parts its level too (the
        summed load changes with the level, not only its size)."""
        return (tuple(cracks), tuple(advances), level if self.scene.load_parts is not None else 0)

    def step(self, st: RowState) -> RowState:
        """Evaluate one step and return the next state."""
        sc = self.scene
        state = self.solved(st)
        load = float(sc.loads[st.k])
        go_on = self._admissibility(st, state, load)
        g = state.release_rates(load, sc.E)
        critical = state.critical_loads(self.resistance, sc.E)
        slots = [s for pair in st.cracks for s in pair]
        holds = (g - self.resistance >= 0.0) & go_on
        ends = self.ends(st)
        new_half = [0.5 * ((hi + self.da[r] * holds[2 * i + 1]) - (lo - self.da[l] * holds[2 * i]))
                    for i, ((lo, hi), (l, r)) in enumerate(zip(ends, st.cracks, strict=True))]
        room = max(new_half) <= sc.max_half_length * (1.0 + 1e-12)
        grow = bool(holds.any()) and room
        advanced = list(st.advances)
        for i, s in enumerate(slots):
            if grow and holds[i]:
                advanced[s] += 1
        merges = self._merges(st.cracks, self.positions(advanced)) if grow else []
        diss = self._dissipation(st, state, g, holds, advanced, merges, load) if grow else 0.0
        total = st.total + diss
        row = self._row(st, state, load, g, critical, holds if grow else np.zeros_like(holds), diss, total)
        nxt = replace(st, step=st.step + 1, total=total, initiated=st.initiated or grow,
                      prev_critical=row["critical_load"])
        self._strain(st, nxt, state, load)
        self._growth_events(st, nxt, state, load, critical, grow, holds, room)
        if grow:
            nxt.advances, nxt.grown_here = tuple(advanced), st.grown_here + 1
            nxt.cracks = self._merge(st, nxt, merges, load)
        else:
            if st.grown_here > 0 and go_on and not nxt.done:
                if not st.unstable_here:
                    self._event(st, "stable_growth", load, f"grew {st.grown_here} step(s) at load {load:.6g}, "
                                "then every tip's criterion failed")
                self._event(st, "arrest", load, "growth arrested at every tip")
            nxt.k, nxt.grown_here, nxt.unstable_here = st.k + 1, 0, False
        if not go_on or nxt.k >= len(sc.loads):
            nxt.done = True
        if not nxt.done and nxt.step >= sc.max_steps:
            self._event(st, "max_steps", load, f"stopped after max_steps = {sc.max_steps}")
            nxt.done = True
        row["ended"] = int(nxt.done)
        self.writer.step(row, profiles(state, self.ends(st), st.cracks, self.x, self.layout.count, load, self.scene.E))
        return nxt

    def _growth_events(self, st, nxt, state, load, critical, grow, holds, room) -> None:
        sc = self.scene
        active = critical[np.isfinite(critical)]
        sigma_c = float(active.min()) if active.size else math.inf
        if grow and not st.initiated:
            prev = float(sc.loads[st.k - 1]) if st.k > 0 else -math.inf
            at = sigma_c if prev < sigma_c <= load else load
            tips = ", ".join(tip_name(st.cracks, i) for i in np.nonzero(holds)[0])
            self._event(st, "initiation", at, f"criterion {sc.criterion!r} met at {tips}, critical load {sigma_c:.10g}")
        if grow and st.grown_here >= 1 and not st.unstable_here:
            prev_c = st.prev_critical
            if sigma_c <= prev_c:
                self._event(st, "unstable_growth", prev_c, f"at fixed load the criterion keeps holding as the "
                            f"cracks grow (smallest critical load {prev_c:.10g} falls to {sigma_c:.6g})")
                nxt.unstable_here = True
                if sc.on_unstable == "stop":
                    nxt.done = True
        if bool(holds.any()) and not room:
            self._event(st, "max_half_length", load, f"the next increment would pass max_half_length = "
                        f"{sc.max_half_length:g}")
            nxt.done = True

    def _strain(self, st: RowState, nxt: RowState, state, load: float) -> None:
        """A ``large_strain`` event, once per run, where a tip's ``|u2,1|``, or the faces' slope at a
        wedge force (their kink, (C1)), first passes ``stop.large_strain``."""
        strains = state.strains(load, self.scene.E)
        if not st.strained and strains.max() > self.scene.large_strain:
            self._event(st, "large_strain", load,
                        strain_message(strains, st.cracks, self.tips.kink_points, self.scene.large_strain))
            nxt.strained = True

    def _merges(self, cracks, pos) -> list:
        gap_tol = self.layout.coalescence_gap
        return [(i, j, gap) for i, j, gap in ligaments(cracks, pos, self.layout.period) if gap <= gap_tol]

    def _merge(self, st: RowState, nxt: RowState, merges: list, load: float) -> tuple:
        """The cracks after the coalescences ``merges`` (events; a row's cut through ends the run)."""
        cracks = list(st.cracks)
        for i, j, gap in sorted(merges, key=lambda m: -m[0]):
            if j < i or (self.layout.period is not None and len(cracks) == 1):
                self._event(st, "separation", load, f"the ligament across the row's period closed to {gap:.6g}: "
                            "the body is cut through along the line")
                nxt.done = True
                continue
            left, right = cracks[i], cracks[j]
            self._event(st, "coalescence", load, f"crack {left[0] // 2} and crack {right[0] // 2} met (ligament "
                        f"{gap:.6g} <= coalescence_gap {self.layout.coalescence_gap:g}): one crack from "
                        f"{self.positions(nxt.advances)[left[0]]:.6g} to {self.positions(nxt.advances)[right[1]]:.6g}")
            cracks[i:j + 1] = [(left[0], right[1])]
        return tuple(cracks)

    def _dissipation(self, st, state, g, holds, advanced, merges, load) -> float:
        """Per grown tip ``int (G - R) dl`` over its increment: trapezoidal on the states before and
        after, or (an increment that ends in a coalescence) the left-point value."""
        sc = self.scene
        excess = g - self.resistance
        if merges:
            after = excess
        else:
            after = self.solved(st, advanced).release_rates(load, sc.E) - self.resistance
        slots = [s for pair in st.cracks for s in pair]
        return float(sum(0.5 * (excess[i] + after[i]) * self.da[s] for i, s in enumerate(slots) if holds[i]))

    def _row(self, st, state, load, g, critical, grew, diss, total) -> dict:
        n = 2 * self.layout.count
        grew_at = np.zeros(n, dtype=np.int8)
        for i, s in enumerate(s for pair in st.cracks for s in pair):
            grew_at[s] = int(grew[i])
        row = slot_columns(state, st.cracks, self.positions(st.advances), g, critical, np.zeros(g.size),
                           state.volumes(load, self.scene.E), self.layout.count)
        row.update({
            "step": st.step, "load_index": st.k, "load": load, "advances": int(sum(st.advances)),
            "dissipation": diss, "dissipation_total": total, "dissipation_body_total": total, "grew": int(grew.any()),
            "admissible": int(not any("interpenetrate" in note or "near-singular" in note for note in state.notes)),
            "tip_advances": np.asarray(st.advances, dtype=np.int64), "tip_travel": np.asarray(st.advances) * self.da,
            "tip_speed": np.zeros(n), "tip_grew": grew_at,
        })
        return row

    def run(self, state: RowState | None = None, progress: bool = False) -> RowState:
        """Step until done; Ctrl-C or SIGTERM stop the run between steps (:mod:`.stepping`)."""
        st = state or self.initial()
        sc = self.scene
        bound = len(sc.loads) + math.ceil(2 * self.layout.count * (sc.max_half_length - min(self.layout.a0s))
                                          / min(self.layout.das))

        def postfix(k: int, st: RowState) -> str:
            load = sc.loads[min(k, len(sc.loads) - 1)]
            return f"level {min(k + 1, len(sc.loads))}/{len(sc.loads)} load={load:.4g} cracks={len(st.cracks)}"

        return step_until_done(self.step, st, progress, min(bound, sc.max_steps), postfix)

    def axes(self) -> dict:
        return {"x": self.x, "tip": 2 * self.layout.count, "crack": self.layout.count}

    def state_from(self, hist: History) -> RowState:
        """The state after ``hist``'s last row (the run resumes from it)."""
        s, n = hist.steps, len(hist)
        st = self.initial()
        if n == 0:
            return st
        adv = tuple(int(a) for a in s["tip_advances"][-1])
        st = RowState(step=n, advances=adv, cracks=cracks_of(s["tip_active"][-1]), total=float(s["dissipation_total"][-1]),
                      initiated=bool(s["grew"].any()), done=bool(s["ended"][-1]),
                      prev_critical=float(s["critical_load"][-1]),
                      strained=any(e.kind == "large_strain" for e in hist.events))
        # the configurations the run has judged: a resumed run judges none of them again
        unloaded = (np.asarray(s["load"]) == 0.0 if self.scene.load_parts is None else
                    ~np.any(self.tips.factors[:, np.asarray(s["load_index"], dtype=int)], axis=0))
        st.flagged = {self._judged_key(cracks_of(s["tip_active"][i]), (int(a) for a in s["tip_advances"][i]),
                                       int(s["load_index"][i])) for i in range(n) if not unloaded[i]}
        k = int(s["load_index"][-1])
        if bool(s["grew"][-1]):
            grown = s["tip_grew"][-1].astype(bool)
            st.advances = tuple(a + int(grown[i]) for i, a in enumerate(adv))
            st.cracks = self._replayed_merge(st)
            run = 0
            for i in range(n - 1, -1, -1):
                if not (s["load_index"][i] == k and s["grew"][i] == 1):
                    break
                run += 1
            st.k, st.grown_here = k, run
            st.unstable_here = any(e.kind == "unstable_growth" and s["load_index"][e.step] == k for e in hist.events)
        else:
            st.k = k + 1
        if st.k >= len(self.scene.loads):
            st.done = True
        return st

    def _replayed_merge(self, st: RowState) -> tuple:
        """The cracks after the last row's increment, merged as the run merged them (no events)."""
        cracks = list(st.cracks)
        for i, j, _ in sorted(self._merges(st.cracks, self.positions(st.advances)), key=lambda m: -m[0]):
            if j > i:
                cracks[i:j + 1] = [(cracks[i][0], cracks[j][1])]
        return tuple(cracks)

    def resume_from(self, hist: History) -> None:
        self.stopped_by_admissibility = hist.stopped_by_admissibility

    def finish(self, hist: History, st: RowState) -> None:
        hist.notes = list(self.scene.notes)
        hist.stopped_by_admissibility = self.stopped_by_admissibility
        hist.final_half_length = max(0.5 * (hi - lo) for lo, hi in self.ends(st))
