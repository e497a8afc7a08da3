"""The growth loop over an evolving reference configuration (Chapter V, Section 5.2).

At half-length ``a`` the reference crack is the slit ``|X1| <= a``; scaled by
``a`` it is the unit slit with ``gamma0* = gamma0/(E a)``, ``gamma1* = gamma1/(E a^2)``,
``sigma* = sigma/E``.  Points are not transferred between bulk and surface: a
growth increment lengthens the slit by ``da`` at each tip and the next static
solve is on the new slit.

Loop, per load level of the ramp: solve (once per half-length, at unit load:
the problem is linear in ``sigma``), evaluate the criterion, and while it holds
advance both tips by ``da`` and re-evaluate at the same load.  Each evaluation
is a *step*.  Events: ``initiation`` (at the exact critical load, located
between two ramp levels), ``unstable_growth`` (at fixed load the criterion
still holds after an advance and the critical load falls with ``a``),
``stable_growth`` and ``arrest``, ``entropy_violation`` (growth with negative
dissipation, (5.11)), and the admissibility events ``interpenetration``,
``inaccurate``, ``near_singular`` and ``singular_crossing`` (the path of the
scaled parameters crosses the singular set of Theorem 2: detected by a change
of sign of the determinant of the collocated operator, located by bisection).
"""

from __future__ import annotations

import dataclasses
import logging
import math
from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np

from ..files.history import Event, History, MemoryWriter
from ..physics.combined_tips import CombinedTips, parts_intensity_ratio
from ..physics.criteria import TipState, make_criterion, not_a_number
from ..physics.tipstates import AHEAD_R, StaticTips
from ..scene.sections import reachable_lengths
from .stepping import step_until_done

log = logging.getLogger(__name__)


@dataclass
class LoopState:
    """Everything the next step depends on (a history's last step determines it)."""

    step: int = 0
    k: int = 0                  # load level index
    advances: int = 0           # increments so far: a = a0 + advances * da
    grown_here: int = 0         # advances at the current load level
    initiated: bool = False
    unstable_here: bool = False
    total: float = 0.0
    strained: bool = False      # a large_strain event was recorded
    done: bool = False


#: numerics.tip_states = "auto": the interpolants' nodes are solved to tol over this
AUTO_NODE_TOL_FACTOR = 10.0


class QuasiStaticSimulation:
    """One quasi-static scene's growth run (the load-level loop); observers receive each step and event as it happens."""

    def __init__(self, scene, writer=None):
        self.scene = scene
        self.criterion = make_criterion(scene)
        self.writer = writer if writer is not None else MemoryWriter()
        self.static = StaticTips(scene)
        #: ``[[load.parts]]``: the parts' states combined per level (L17); None for one pattern
        self.parts = CombinedTips(scene) if scene.load_parts is not None else None
        self.x = self.static.x
        self.stopped_by_admissibility = False
        #: the lengths judged for admissibility: per length, and with load parts per length and level
        #: (their summed opening changes with the level's factors; one pattern's only scales)
        self._checked: set[tuple[int, int]] = set()
        self._tip = lru_cache(maxsize=4)(self._tip_uncached)
        self._interp = None
        #: tip states interpolated in a: the scene's choice, until numerics.tip_states = "auto" finds
        #: that the interpolants do not converge within its budget (:meth:`interpolant`)
        self.interpolating = scene.tip_states == "interpolated"
        self.notes: list[str] = []

    # ------------------------------------------------------------------ static
    def half_length(self, advances: int) -> float:
        return self.scene.a0 + advances * self.scene.da

    def scaled(self, a: float) -> dict:
        return self.static.scaled(a)

    def _state(self, advances: int, k: int):
        """The tip state and profiles at ``advances`` increments, at level ``k`` with load parts (the
        state at the level's factors in units of ``E``), else at unit load (any level)."""
        return self._tip(advances, k if self.parts is not None else 0)

    def _critical(self, ts: TipState, k: int) -> float:
        """The critical load: the lead part's factor with load parts (L17), else the criterion's."""
        if self.parts is not None:
            return self.parts.critical(ts.a, k, self.criterion.resistance)
        return self.criterion.critical_load(ts)

    def _evaluated_at(self, load: float) -> float:
        """The load the criterion is evaluated at: ``E`` with load parts (their states are at the
        level's factors in units of ``E``), else the level's load."""
        return self.scene.E if self.parts is not None else load

    def _intensity(self, ts: TipState, load: float) -> float:
        """``K / (load sqrt(pi a))``; with load parts against the lead factor (NaN where it is 0)."""
        if self.parts is None:
            return self.criterion.intensity_ratio(ts)
        return parts_intensity_ratio(ts, load, self.scene.E)

    def _tip_uncached(self, advances: int, k: int):
        a = self.half_length(advances)
        if self.parts is not None:
            return self.parts.state(a, k)
        if self.interpolating and self.interpolant() is not None:
            interp = self.interpolant()
            return interp.tip_state(a), interp.profile(a)
        try:
            return self.static.state(a)
        except ValueError as exc:
            from ..scene import SceneError
            raise SceneError(f"the solver refuses the static problem at a = {a:.10g} ({exc}); the history "
                             "holds every step before") from None

    def interpolant(self):
        """The tip states in ``a`` on ``[a0, max_half_length]`` (``numerics.tip_states = "interpolated"``,
        :class:`~propagate.physics.tipstates.TipStateInterpolant`): built on first use, tens of
        static solves whatever the number of steps; every interpolated quantity's error estimate
        carries the interpolation error (measured against fresh solves at the new points), and the
        stored profiles are interpolated to the same relative accuracy (checked too).  Under
        ``auto`` an interpolant that does not pay is dropped for the direct solves (:meth:`_accepted`)."""
        if self._interp is None and self.interpolating:
            self._interp = self._built()
            if self.scene.tip_states_auto and not self._accepted(self._interp):
                self._interp, self.interpolating = None, False
                return None
            if not self._interp.converged:
                self._refuse(self._interp)
        return self._interp

    def _top(self) -> float:
        sc = self.scene
        return max(sc.a0, min(sc.max_half_length, sc.a0 + sc.max_steps * sc.da))

    def _built(self):
        """The interpolant: under ``auto`` with at most half the solves of the direct loop
        (``2^k + 1`` Chebyshev-Lobatto points) and its nodes solved to a tenth of ``tol``, so that with
        the interpolation error the estimates still meet ``tol`` (the solves' own errors would
        otherwise use it up)."""
        from ..physics.tipstates import TipStateInterpolant
        sc = self.scene
        lengths = reachable_lengths(sc.a0, sc.max_half_length, sc.da, sc.max_steps)
        budget = min(2 ** max(4, int(math.log2(max(lengths // 2 - 1, 1)))) + 1, 257) if sc.tip_states_auto else 257
        static = (StaticTips(dataclasses.replace(sc, tol=sc.tol / AUTO_NODE_TOL_FACTOR))
                  if sc.tip_states_auto and sc.tol is not None else self.static)
        return TipStateInterpolant(static, sc.a0, self._top(), sc.interpolation_tol, check_profiles=True,
                                   max_points=budget)

    def _accepted(self, interp) -> bool:
        """``auto``: the interpolant converged and its relative error estimates (interpolation and
        solves) meet ``tol``; the note says which way it went.  The face-side tip stress counts where
        the criterion compares it (ccts, stress "face"); so does the Steigmann-Ogden tip strain,
        ``(1 + nu)(1 - 2 nu) t1`` or 0, which its criteria do not read."""
        sc = self.scene
        face = sc.criterion == "ccts" and sc.stress == "face"
        skip = () if face else ("t1", "strain1") if sc.model == "steigmann-ogden" else ("t1",)
        worst = interp.worst_relative_error(skip=skip)
        if interp.converged and (sc.tol is None or worst <= sc.tol):
            lengths = reachable_lengths(sc.a0, sc.max_half_length, sc.da, sc.max_steps)
            self.notes.append(f"numerics.tip_states auto: tip states interpolated in a ({interp.points} static solves "
                              f"for up to {lengths} half-lengths; every error estimate carries the interpolation error)")
            return True
        why = (f"did not reach interpolation_tol {sc.interpolation_tol:g} within {interp.points} solves"
               if not interp.converged else
               f"carry a relative error estimate {worst:.1e} (interpolation and solves) above tol {sc.tol:g}")
        self.notes.append(f"numerics.tip_states auto: the interpolants in a {why}; solved at every half-length instead")
        return False

    def _refuse(self, interp) -> None:
        """``interpolated`` asked for and not reached: a bad scene, naming the worst profile."""
        from ..scene import SceneError
        sc = self.scene
        worst = max(interp.profile_errors.items(), key=lambda kv: kv[1], default=("", 0.0))
        raise SceneError(f"numerics.tip_states = \"interpolated\": the interpolants in a on [{sc.a0:g}, "
                         f"{self._top():g}] did not reach interpolation_tol {sc.interpolation_tol:g} within "
                         f"{interp.points} solves (worst profile: {worst[0]} {worst[1]:.1e}); use \"direct\"")

    def check(self) -> None:
        """Solve at ``a0`` before anything is written: a scene whose static problem the solver
        refuses is a bad scene (:class:`~propagate.scene.SceneError`), not a crash mid-run."""
        if self.interpolating:
            self.interpolant()    # SceneError naming numerics.tip_states if the interpolants do not converge
        self._state(0, 0)     # SceneError naming a0 if the solver refuses it

    # -------------------------------------------------------------------- loop
    def _event(self, st: LoopState, kind: str, a: float, load: float, message: str) -> None:
        self.writer.event(Event(st.step, kind, float(a), float(load), message))

    def _admissibility(self, st: LoopState, ts: TipState, load: float) -> bool:
        """Record admissibility events for a newly reached half-length; True if the run goes on."""
        key = (st.advances, st.k if self.parts is not None else 0)
        if key in self._checked:
            return True
        zero = load == 0.0 if self.parts is None else not np.any(self.parts.factors[:, st.k])
        if zero and not ts.admissible and not ts.near_singular:
            return True        # a zero load opens nothing: judged at the first load > 0 here
        sigma = self._evaluated_at(load)
        self._checked.add(key)
        sc = self.scene
        problems = []          # (kind, half-length of the event, message)
        if not ts.admissible and not ts.near_singular:
            problems.append(("interpenetration", ts.a, ts.inadmissibility(sigma, sc.E, shown=load)))
        if ts.near_singular:
            problems.append(("near_singular", ts.a, (f"condition number {ts.condition_number:.3e}: "
                                                     "the operator is near-singular (Theorem 2)")))
        crit = self.criterion
        rel = crit.relative_error(ts, sigma)
        rests = crit.rests_on(ts, sigma)
        if self.parts is not None:
            rests["critical load"] = self._critical(ts, st.k)
        nan = not_a_number(rests)
        if nan:
            problems.append(("inaccurate", ts.a, nan))
        elif sc.tol is not None and not rel <= sc.tol:
            problems.append(("inaccurate", ts.a, (f"relative error estimate {rel:.2e} of the criterion's "
                                                  f"quantity is above tol {sc.tol:g}")))
        if sc.formulation == "printed" and st.advances > 0:
            prev = self.half_length(st.advances - 1)
            a_s = self.static.singular_crossing(prev, ts.a)
            if a_s is not None:
                problems.append(("singular_crossing", a_s, self.static.crossing_message(a_s)))
        for kind, a_ev, msg in problems:
            self._event(st, kind, a_ev, load, msg)
        if problems and (sc.on_inadmissible == "stop" or nan):
            self.stopped_by_admissibility = True
            return False
        return True

    def step(self, st: LoopState) -> LoopState:
        """Evaluate one step and return the next state."""
        sc, crit = self.scene, self.criterion
        ts, prof = self._state(st.advances, st.k)
        a = ts.a
        load = float(sc.loads[st.k])          # the row's load (the lead part's factor with load parts)
        sigma = self._evaluated_at(load)
        s = sigma / sc.E
        go_on = self._admissibility(st, ts, load)
        holds = go_on and crit.holds(ts, sigma)
        sigma_c = self._critical(ts, st.k)
        room = a + sc.da <= sc.max_half_length * (1.0 + 1e-12)
        grow = holds and room
        diss = crit.dissipation(ts, self._state(st.advances + 1, st.k)[0], sigma) if grow else 0.0
        total = st.total + diss
        row = {
            "step": st.step, "load_index": st.k, "load": load, "half_length": a,
            "advances": st.advances, "tip_stress": crit.tip_stress(ts, sigma),
            "critical_load": sigma_c, "driving_force": crit.driving_force(ts, sigma),
            "dissipation": diss, "dissipation_total": total, "dissipation_body_total": 2.0 * total,
            "tip_energy_flux": crit.energy_flux(ts, sigma),
            "energy_release_rate": crit.release_rate(ts, sigma),
            "stress_intensity_ratio": self._intensity(ts, load),
            "tip_strain": crit.tip_strain(ts, sigma),
            "tip_curvature": s * ts.kappa1 / a, "grew": int(grow), "admissible": int(ts.admissible),
            "relative_error_estimate": crit.relative_error(ts, sigma), "condition_number": ts.condition_number,
            "resolution": ts.resolution,
        }
        profile = {"opening": a * s * prof["u2"], "face_x1": a * (self.x + s * prof["u1"]),
                   "stress_ahead": s * sc.E * prof["ahead"],
                   # 0 at zero load, also where u2,11 is infinite (the tips of the constant model)
                   "curvature": s * prof["curv"] / a if s else np.zeros_like(prof["curv"])}
        strained = crit.strain(ts, sigma) > sc.large_strain
        if not st.strained and strained:
            self._event(st, "large_strain", a, load, (
                f"{crit.strain_named(ts, sigma)} exceeds stop.large_strain = {sc.large_strain:g}: "
                "outside the small-strain theory the static solution rests on"))
        if grow and not st.initiated:
            prev = float(sc.loads[st.k - 1]) if st.k > 0 else -math.inf
            at = sigma_c if prev < sigma_c <= load else load
            self._event(st, "initiation", a, at, f"criterion {sc.criterion!r} met at a = {a:.6g}, "
                        f"critical load {sigma_c:.10g}")
        # an increment that straddles the arrest length (the criterion fails at a + da: a load that
        # falls off as the crack grows) has a trapezoid below zero by O(da^2); that is the step's
        # discretisation, not a violation of (5.11)
        if grow and diss < 0.0 and crit.holds(self._state(st.advances + 1, st.k)[0], sigma):
            self._event(st, "entropy_violation", a, load,
                        f"growth with negative dissipation {diss:.3e} violates (5.11)")
        nxt = replace(st, step=st.step + 1, total=total, initiated=st.initiated or grow,
                      strained=st.strained or strained)
        if grow and st.grown_here >= 1 and not st.unstable_here:
            prev_ts, _ = self._state(st.advances - 1, st.k)
            prev_c = self._critical(prev_ts, st.k)
            if sigma_c <= prev_c:
                # recorded at the first unstable length, with the exact critical load there
                self._event(st, "unstable_growth", prev_ts.a, prev_c,
                            f"at fixed load the criterion keeps holding as the crack grows "
                            f"(critical load {prev_c:.10g} at a = {prev_ts.a:.6g} falls to {sigma_c:.6g})")
                nxt.unstable_here = True
                if sc.on_unstable == "stop":
                    nxt.done = True
        if holds and not room:
            self._event(st, "max_half_length", a, load, f"next increment would pass "
                        f"max_half_length = {sc.max_half_length:g}")
            nxt.done = True
        if grow:
            nxt.advances, nxt.grown_here = st.advances + 1, st.grown_here + 1
        else:
            if st.grown_here > 0 and go_on and not nxt.done:
                kind = "arrest"
                if not st.unstable_here:
                    self._event(st, "stable_growth", a, load, f"grew {st.grown_here} increment(s) "
                                f"at load {load:.6g}, then the criterion failed")
                self._event(st, kind, a, load, f"growth arrested at a = {a:.6g}")
            nxt.k, nxt.grown_here, nxt.unstable_here = st.k + 1, 0, False
        if not go_on:
            nxt.done = True
        if nxt.k >= len(sc.loads):
            nxt.done = True
        if not nxt.done and nxt.step >= sc.max_steps:
            self._event(st, "max_steps", a, load, f"stopped after max_steps = {sc.max_steps}")
            nxt.done = True
        row["ended"] = int(nxt.done)
        self.writer.step(row, profile)
        return nxt

    def run(self, state: LoopState | None = None, progress: bool = False) -> LoopState:
        """Step until done.  Ctrl-C (SIGINT) or SIGTERM stop the run after the step in hand:
        ``KeyboardInterrupt`` is raised between steps, never inside a write."""
        st = state or LoopState()
        sc = self.scene
        bound = len(sc.loads) + math.ceil((sc.max_half_length - sc.a0) / sc.da)   # at most this many

        def postfix(k: int, st: LoopState) -> str:
            last = getattr(self.writer, "events", [])
            load = sc.loads[min(k, len(sc.loads) - 1)]
            return (f"level {min(k + 1, len(sc.loads))}/{len(sc.loads)} load={load:.4g} "
                    f"a={self.half_length(st.advances):.5g}" + (f" {last[-1].kind}" if last else ""))

        return step_until_done(self.step, st, progress, min(bound, sc.max_steps), postfix)

    def axes(self) -> dict:
        return {"x": self.x, "ahead_r": AHEAD_R}

    def state_from(self, hist: History) -> LoopState:
        """The state after ``hist``'s last row, once that row is what this scene gives there."""
        from ..files.history import check_last_row
        if len(hist):
            s, crit = hist.steps, self.criterion
            level = int(s["load_index"][-1])
            ts, _ = self._state(int(s["advances"][-1]), level)
            sigma = self._evaluated_at(float(s["load"][-1]))
            check_last_row(hist.path, {k: float(s[k][-1]) for k in ("critical_load", "tip_stress", "driving_force")},
                           {"critical_load": self._critical(ts, level), "tip_stress": crit.tip_stress(ts, sigma),
                            "driving_force": crit.driving_force(ts, sigma)},
                           "a key of [material], [surface], [criterion] or [numerics]")
        return state_from_history(hist, self.scene)

    def resume_from(self, hist: History) -> None:
        """Continue after ``hist``: its half-lengths are checked, its admissibility stop stands."""
        levels = hist.steps["load_index"] if self.parts is not None else np.zeros(len(hist), dtype=int)
        self._checked.update((int(a), int(k)) for a, k in zip(hist.steps["advances"], levels, strict=True))
        self.stopped_by_admissibility = hist.stopped_by_admissibility

    def finish(self, hist: History, st: LoopState) -> None:
        hist.notes = list(self.scene.notes) + self.notes
        hist.stopped_by_admissibility = self.stopped_by_admissibility
        hist.final_half_length = self.half_length(st.advances)


def state_from_history(hist: History, scene) -> LoopState:
    """The loop state after the last complete step of ``hist`` (the run resumes from it)."""
    s = hist.steps
    n = len(hist)
    if n == 0:
        return LoopState()
    k, adv, grew = int(s["load_index"][-1]), int(s["advances"][-1]), bool(s["grew"][-1])
    st = LoopState(step=n, total=float(s["dissipation_total"][-1]), initiated=bool(s["grew"].any()),
                   strained=any(e.kind == "large_strain" for e in hist.events), done=bool(s["ended"][-1]))
    if grew:
        same = (s["load_index"] == k) & (s["grew"] == 1)
        run = 0
        for i in range(n - 1, -1, -1):
            if not same[i]:
                break
            run += 1
        st.k, st.advances, st.grown_here = k, adv + 1, run
        st.unstable_here = any(e.kind == "unstable_growth" and s["load_index"][e.step] == k
                               for e in hist.events)
    else:
        st.k, st.advances = k + 1, adv
    if st.k >= len(scene.loads):
        st.done = True
    return st
