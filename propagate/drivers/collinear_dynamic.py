"""Several cracks on one line in time: one equation of motion per tip (issue 27; docs/collinear.md,
"Dynamics").

Each tip moves outward from its crack by the equation of motion (D6) of its own static driving
force ``G_i``, tip ``i``'s release rate of the current configuration at the load ``sigma(t)`` (Q6)
(:class:`propagate.physics.kinetics.TipMotion`): massless, at the speed (D7) ``v_i = speed(G_i)``, the
root of ``g(v) G - R - v/M - rho_s v^2 = 0``; with a tip mass ``m`` (``dynamics.tip_mass``), its speed a
state, ``m dv_i/dt = g(v_i) G_i - R - v_i/M - rho_s v_i^2``.  Beside the tip positions (and speeds) the
integrator carries the energy integrals of docs/dynamics.md, summed over the tips.

Under ``[[load.parts]]`` each part has its own factor history and ``G_i`` is the square of the parts'
summed amplitude at the instant's factors (Q29), and the load's work conjugate is each part's
through the parts' cross works (Q30); the drive (:mod:`propagate.drivers.collinear_drive`) answers
every question that depends on the load.

Between two output times ``solve_ivp`` integrates each linear piece of the load history.  The
configuration is solved with ``numerics.tol`` at the interval's start (its estimate is the row's),
and at that resolution, one solve per evaluation, inside the interval.  While no tip moves the
configuration is frozen and every ``G_i`` grows like ``sigma^2``: the time at which the first tip
starts (``initiation``, or ``restart`` after an ``arrest``) is exact, ``load.first_reaching``.

Each tip is moving or stopped, and the flags change only at terminal events: a moving tip stops
when its ``G_i`` falls to ``R`` (massless) or its speed to 0 (massive: inertia carries it past
``G_i = R``), a stopped tip starts when its ``G_i`` rises to ``R``.  A massless moving tip's speed is
the root (D7) continued smoothly below ``R`` (:meth:`~propagate.physics.kinetics.TipMotion.speed`),
so no step has a kink inside and each stop is located on a smooth dense output; when the last
moving tip stops, that instant is the ``arrest`` (exact to ``rtol``, as for one crack).  Further
terminal events: a ligament falling to ``coalescence_gap`` (the cracks merge, as in the
quasi-static loop, and the integration goes on), a row's ligament across its period
(``separation``) and ``stop.max_half_length``.  Every row holds the whole state (the flags are its
``tip_grew``), and each interval starts afresh from it, so ``--resume`` continues bit for bit.

Energy budget of the body: ``work - stored = surface + kinetic + kinetic_surface + radiated + dissipated
+ coalescence`` with ``work = sigma Delta V - int Delta V dsigma`` and ``stored = sigma Delta V / 2`` from the
cracks' volumes (under a face load, ``Delta V`` is the load's work conjugate ``D``, docs/collinear_loads.md
(Q22), and ``sigma`` its factor), the right-hand side from the tips' motion and their ``G`` (``kinetic = sum m v_i^2 / 2``):
the residual checks each tip's ``G`` (Q6) against the volumes along the run.  ``coalescence`` is what
cutting the ligaments released at fixed load, ``(sigma/2) d(Delta V)`` at each merge (for LEFM it falls
only like ``1/ln(a/g)`` with the coalescence gap ``g``, docs/collinear.md, "Coalescence"), and the
kinetic energy of the two tips that meet, which the impact takes.
"""

from __future__ import annotations

import itertools
from collections import OrderedDict
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp

from ..files.history import Event, History, MemoryWriter
from ..physics.collinear_tips import cracks_of, ligaments
from ..physics.criteria import make_criterion
from ..physics.kinetics import TipMotion
from ..physics.tipstates import reference_grid
from ..physics.waves import wave_speeds
from .collinear_drive import make_drive
from .collinear_rows import largest_half, problems, profiles, slot_columns, strain_message
from .stepping import stepping

#: the energy integrals beside the positions, and their history columns
INTEGRALS = ("q", "released", "radiated", "kinetic_surface", "dissipated")
COLUMNS = ("complementary_work", "released", "radiated", "kinetic_surface", "dissipated")


@dataclass
class TipsState:
    """The state at output row ``row - 1``: time, every tip slot's position (NaN once merged away)
    and travel, the cracks as pairs of slots, the integrals, the next first step, and which tips
    move (``going``; ``moving`` is that any does)."""

    row: int
    t: float
    pos: np.ndarray
    travel: np.ndarray
    cracks: tuple
    q: float = 0.0
    released: float = 0.0
    radiated: float = 0.0
    kinetic_surface: float = 0.0
    dissipated: float = 0.0
    merged: float = 0.0
    h: float = 0.0
    moving: bool = False
    initiated: bool = False
    done: bool = False
    total: float = 0.0
    going: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=bool))
    #: each slot's speed (a state with a tip mass; zero where stopped or merged away)
    speed: np.ndarray = field(default_factory=lambda: np.zeros(0))
    #: a large_strain event was recorded
    strained: bool = False


#: configurations whose unit-load rates the integrator keeps (its stages, events and root finding
#: ask the same positions more than once)
RATES_KEPT = 8


class CollinearDynamicSimulation:
    """One dynamic scene of several cracks (or a row): the module docstring's integration."""

    def __init__(self, scene, writer=None):
        self.scene, self.dyn = scene, scene.dynamics
        self.writer = writer if writer is not None else MemoryWriter()
        self.layout = lay = scene.layout
        #: what drives the tips: one pattern, or the load's parts (:mod:`~propagate.drivers.collinear_drive`)
        self.drive = make_drive(scene)
        self.tips = self.drive.tips
        self.resistance = make_criterion(scene).resistance
        self.speeds_of = wave_speeds(scene.E, scene.nu, self.dyn.density)
        self.motion = TipMotion(resistance=self.resistance, tip_mass=self.dyn.tip_mass,
                                surface_density=self.dyn.surface_density, mobility=self.dyn.mobility,
                                c_R=self.speeds_of.c_R, freund=self.dyn.bulk_inertia == "freund")
        self.massive = not self.motion.massless
        self.load = self.drive.load
        self.times = np.linspace(self.load.start, self.load.end, self.dyn.outputs)
        self.x0 = np.array([c + side * a for c, a in zip(lay.centres, lay.a0s, strict=True) for side in (-1.0, 1.0)])
        self.outward = np.tile([-1.0, 1.0], lay.count)
        self.x = reference_grid(scene.profile_points)
        self.stopped_by_admissibility = False
        #: the admissibility kinds already recorded (each once in a run)
        self.reported: set = set()
        self._resolution = None
        self._kept: OrderedDict = OrderedDict()

    # ------------------------------------------------------------------ state
    def initial_state(self) -> TipsState:
        n = self.layout.count
        st = TipsState(row=0, t=self.load.start, pos=self.x0.copy(), travel=np.zeros(2 * n),
                       cracks=tuple((2 * k, 2 * k + 1) for k in range(n)), going=np.zeros(2 * n, dtype=bool),
                       speed=np.zeros(2 * n))
        st.q = self.drive.stored(self.drive.state(self.ends(st), st.t), st.t)     # as if loaded from zero
        return st

    def ends(self, st: TipsState, pos=None) -> list[tuple[float, float]]:
        pos = st.pos if pos is None else pos
        return [(float(pos[lo]), float(pos[hi])) for lo, hi in st.cracks]

    def _slots(self, st: TipsState) -> list[int]:
        return [s for pair in st.cracks for s in pair]

    def _rates(self, st: TipsState, pos, resolution: int) -> tuple:
        """:meth:`~propagate.physics.collinear_tips.CollinearTips.rates` at the positions ``pos``, kept."""
        key = (tuple(self.ends(st, pos)), resolution)
        if key not in self._kept:
            self._kept[key] = self.drive.rates(list(key[0]), resolution)
            if len(self._kept) > RATES_KEPT:
                self._kept.popitem(last=False)
        return self._kept[key]

    def _forces(self, st: TipsState, pos, t: float, resolution: int | None):
        """``(G per tip, D)`` at the positions ``pos`` (slots) at time ``t``: ``D`` the load's work
        conjugate, the cracks' volume under the far field (``W = sigma D``); 0 under load parts."""
        if resolution is None:
            state = self.tips.state(self.ends(st, pos))
            s = self.load(t) / self.scene.E
            return s * s * state.g1 * self.scene.E * self.tips.length, s * float(state.conjugate1.sum())
        return self.drive.forces(self._rates(st, pos, resolution), t)

    # ------------------------------------------------------------ integration
    def rhs(self, t: float, y: np.ndarray, st: TipsState, rate: float) -> np.ndarray:
        slots = self._slots(st)
        pos = st.pos.copy()
        pos[slots] = y[:len(slots)]
        g, volume = self._forces(st, pos, t, self._resolution)
        mo, n = self.motion, len(slots)
        going = st.going[slots]
        if self.massive:
            v = np.where(going, np.maximum(y[n:2 * n], 0.0), 0.0)
        else:
            v = np.array([mo.speed(gi, continued=True) if go else 0.0 for gi, go in zip(g, going, strict=True)])
        bulk = np.array([mo.bulk_factor(vi) for vi in v])
        out = np.empty(y.size)
        out[:n] = self.outward[slots] * v
        head = n
        if self.massive:
            out[n:2 * n] = np.where(going, [mo.net_force(gi, vi) / mo.tip_mass for gi, vi in zip(g, v, strict=True)], 0.0)
            head = 2 * n
        out[head:] = [float(np.dot(volume, rate)), float(np.sum(g * v)), float(np.sum((1.0 - bulk) * g * v)),
                      float(np.sum(mo.surface_density * v**3)), float(sum(mo.dissipation(vi) for vi in v))]
        return out

    def _pack(self, st: TipsState) -> np.ndarray:
        slots = self._slots(st)
        speeds = [st.speed[slots]] if self.massive else []
        return np.concatenate([st.pos[slots], *speeds, [getattr(st, k) for k in INTEGRALS]])

    def _unpack(self, st: TipsState, y: np.ndarray, t: float) -> None:
        slots = self._slots(st)
        n = len(slots)
        st.t = float(t)
        st.pos[slots] = y[:n]
        st.travel[slots] = np.abs(st.pos[slots] - self.x0[slots])
        head = n
        if self.massive:
            st.speed = st.speed.copy()
            st.speed[slots] = np.where(st.going[slots], np.maximum(y[n:2 * n], 0.0), 0.0)
            head = 2 * n
        for i, k in enumerate(INTEGRALS):
            setattr(st, k, float(y[head + i]))

    def _events(self, st: TipsState) -> list:
        """Terminal event functions on the packed state: each tip's ``G_i - R`` (falling for a moving
        tip, rising for a stopped one), each facing ligament minus the gap, and the largest
        half-length against ``stop.max_half_length``."""
        slots = self._slots(st)
        index = {s: i for i, s in enumerate(slots)}
        out, count = [], len(slots)
        for slot in slots:
            if self.massive and st.going[slot]:
                def tip(t, y, *_, i=count + index[slot]):      # a massive tip stops when its speed does
                    return y[i]
            else:
                def tip(t, y, *_, i=index[slot]):
                    pos = st.pos.copy()
                    pos[slots] = y[:len(slots)]
                    return self._forces(st, pos, t, self._resolution)[0][i] - self.resistance
            tip.terminal, tip.direction, tip.pair, tip.slot = True, (-1.0 if st.going[slot] else 1.0), None, slot
            tip.kind = "tip"
            out.append(tip)
        gap_tol, top = self.layout.coalescence_gap, self.scene.max_half_length
        for i, j, _ in ligaments(st.cracks, st.pos, self.layout.period):
            a, b = st.cracks[i], st.cracks[j]
            shift = self.layout.period if j <= i else 0.0          # the ligament across the row's period

            def gap(t, y, *_, a=a, b=b, shift=shift):
                return (y[index[b[0]]] + shift - y[index[a[1]]]) - gap_tol
            gap.terminal, gap.direction, gap.pair, gap.slot, gap.kind = True, -1, (a, b), None, "gap"
            out.append(gap)

        def length(t, y, *_):
            return max(0.5 * (y[index[hi]] - y[index[lo]]) for lo, hi in st.cracks) - top
        length.terminal, length.direction, length.pair, length.slot, length.kind = True, 1, None, None, "length"
        out.append(length)
        if not st.strained and self.scene.model != "lefm":
            def strain(t, y, *_):
                pos = st.pos.copy()
                pos[slots] = y[:len(slots)]
                return self.drive.strain(self._rates(st, pos, self._resolution), t) - self.scene.large_strain
            strain.terminal, strain.direction, strain.pair, strain.slot, strain.kind = True, 1, None, None, "strain"
            out.append(strain)
        return out

    def _strain_event(self, st: TipsState, t: float, strains: np.ndarray) -> None:
        """``large_strain`` at time ``t``, once per run, naming the tip or the wedge force of the largest
        ``|u2,1|`` (``strains`` as :meth:`~propagate.physics.collinear_tips.CollinearState.strains`)."""
        self.writer.event(Event(st.row, "large_strain", float(largest_half(self.ends(st))), float(self.drive.factor(t)),
                                strain_message(strains, st.cracks, self.tips.kink_points, self.scene.large_strain),
                                time=t))
        st.strained = True

    def _quiescent(self, st: TipsState, t1: float) -> bool:
        """While no tip moves: jump to the first time a tip's criterion holds (exact) or to ``t1``;
        True if the interval ends quiescent."""
        drive = self.drive
        state = drive.state(self.ends(st), st.t)
        # the first time a tip starts: the load rising through its critical value (exact, linear
        # pieces), or on a held or falling piece standing above it by more than the solves' own error
        # (1e-6); right after an arrest the load stands at it, and unloading on from there starts nothing
        t_c, sigma_c = drive.first_start(state, self.resistance, st.t, t1)
        end = t1 if t_c is None else t_c
        if not st.strained:
            t_s = drive.first_strain(state, self.scene.large_strain, st.t, end)
            if t_s is not None:
                self._strain_event(st, t_s, drive.state_strains(state, t_s))
        st.q += drive.complementary(state, st.t, end)
        st.t = float(end)
        if t_c is None:
            return True
        self._event(st, "restart" if st.initiated else "initiation", drive.factor(end),
                    f"a tip's criterion holds at load {sigma_c:.10g}: the tips start to move")
        st.going = np.zeros(st.pos.size, dtype=bool)
        st.going[self._slots(st)] = drive.starting(state, self.resistance, sigma_c, end)
        st.initiated, st.moving = True, True
        return False

    def _pieces(self, st: TipsState, t1: float, resolution: int) -> tuple:
        """Integrate the pieces of the load history from ``st.t`` to ``t1`` at one ``resolution``,
        without touching ``st``: ``(y, t, event, next step)`` at ``t1`` or at the first terminal event."""
        self._resolution = resolution
        y, t, h = self._pack(st), st.t, st.h
        events = self._events(st)
        cuts = self.load.breakpoints(st.t, t1)
        for lo, hi in itertools.pairwise(cuts):
            if hi <= lo:
                continue
            # an event can leave less of the piece than the last step (the step is no longer than it)
            first = min(h, hi - lo) if h else None
            sol = solve_ivp(self.rhs, (lo, hi), y, method=self.dyn.integrator, rtol=self.dyn.rtol,
                            atol=self.dyn.atol, args=(st, self.drive.rate(lo)), events=events, first_step=first)
            if not sol.success:
                raise RuntimeError(f"the tips' integration failed at t = {lo:g}: {sol.message}")
            if sol.t.size > 1:
                h = float(sol.t[-1] - sol.t[-2])
            hit = [(te[0], k) for k, te in enumerate(sol.t_events) if te.size]
            if hit:
                te, k = min(hit)
                return sol.y_events[k][0], float(te), events[k], h
            y, t = sol.y[:, -1], float(hi)
        return y, t, None, h

    def advance(self, st: TipsState, t1: float) -> None:
        """Integrate from ``st.t`` to ``t1`` (or a terminal event that ends the run).  The resolution
        is the one ``numerics.tol`` needs at the interval's end (a ligament that shrinks needs more
        terms): an interval integrated at a coarser one is integrated again at that one."""
        while st.t < t1 and not st.done:
            if not st.moving and self._quiescent(st, t1):
                return
            resolution = self.drive.state(self.ends(st), st.t).resolution
            for _ in range(4):
                y, t, event, h = self._pieces(st, t1, resolution)
                trial = TipsState(st.row, t, st.pos.copy(), st.travel.copy(), st.cracks, going=st.going, speed=st.speed)
                self._unpack(trial, y, t)
                needed = self.drive.state(self.ends(trial), t).resolution
                if needed <= resolution:
                    break
                resolution = needed
            self._unpack(st, y, t)
            st.h = h
            if event is None:
                continue
            if event.kind == "tip":
                self._stop_or_start(st, event.slot)
            elif event.kind == "strain":
                self._strain_event(st, st.t, self.drive.strains(self._rates(st, st.pos, resolution), st.t))
            else:
                self._terminal(st, event)

    def _stop_or_start(self, st: TipsState, slot: int) -> None:
        """Tip ``slot``'s ``G`` met ``R``: a moving tip stops, a stopped one starts.  When none is left
        moving, this instant is the ``arrest`` (the tips' positions in its message, to 12 digits)."""
        st.going = st.going.copy()
        st.going[slot] = not st.going[slot]
        st.speed = st.speed.copy()
        st.speed[slot] = 0.0                      # a tip stops at zero speed, and starts from it
        if st.going.any():
            return
        st.moving = False
        where = ", ".join(f"{st.pos[s]:.12g}" for s in self._slots(st))
        self._event(st, "arrest", self.drive.factor(st.t), f"every tip's driving force is below the resistance: the "
                    f"last moving tip stopped at t = {st.t:.12g}; tips at {where}")

    def _terminal(self, st: TipsState, ev) -> None:
        """A terminal event: the largest half-length at its stop, or a ligament at the gap.  Every
        ligament at the gap then merges, not only the event's: two can close together (the two sides
        of a crack in a row of two per cell are the same pair), and the integration restarts with
        none at or below it, unless the merged crack is already past ``stop.max_half_length``."""
        sigma = self.drive.factor(st.t)
        if ev.pair is None:
            self._event(st, "max_half_length", sigma, f"a crack reached max_half_length = {self.scene.max_half_length:g}")
            st.done = True
            return
        closing = self.layout.coalescence_gap * (1.0 + 1e-9)
        while not st.done:
            shut = [(st.cracks[i], st.cracks[j]) for i, j, gap in ligaments(st.cracks, st.pos, self.layout.period)
                    if gap <= closing]
            if not shut:
                break
            self._merge(st, *shut[0])
        top = self.scene.max_half_length
        if not st.done and largest_half(self.ends(st)) >= top:
            # the merged crack can be longer than the stop at once: its event would never cross
            self._event(st, "max_half_length", sigma, f"the merged crack is longer than max_half_length = {top:g}")
            st.done = True

    def _merge(self, st: TipsState, a, b) -> None:
        """Crack ``a`` and the crack ``b`` to its right become one (a row's cut through ends the run).
        Under load parts cutting the ligament releases ``F C F / (2E)`` after less before (Q30)."""
        sigma = self.drive.factor(st.t)
        cracks = list(st.cracks)
        i, j = cracks.index(a), cracks.index(b)
        if j <= i:
            self._event(st, "separation", sigma, "the ligament across the row's period closed: the body is cut "
                        "through along the line")
            st.done = True
            return
        merged = tuple(cracks[:i] + [(a[0], b[1])] + cracks[j + 1:])
        impact = 0.5 * self.motion.tip_mass * float(st.speed[a[1]] ** 2 + st.speed[b[0]] ** 2)
        if self.drive.parts:          # (F/2) . dD at fixed factors: F C F / (2 E) after less before (Q30)
            before = self.drive.stored(self.drive.state(self.ends(st), st.t), st.t)
            after_state = TipsState(st.row, st.t, st.pos, st.travel, merged)
            released = self.drive.stored(self.drive.state(self.ends(after_state), st.t), st.t) - before
            said = f"cutting the ligament released (F/2) . dD = {released:.6g}"
        else:
            before = self._forces(st, st.pos, st.t, None)[1]
            after = self._forces(TipsState(st.row, st.t, st.pos, st.travel, merged), st.pos, st.t, None)[1]
            released = 0.5 * sigma * (after - before)
            said = f"cutting the ligament released (sigma/2) d(Delta V) = {released:.6g}"
        st.merged += impact + released
        self._event(st, "coalescence", sigma, f"crack {a[0] // 2} and crack {b[0] // 2} met at t = {st.t:.10g}: "
                    f"one crack from {st.pos[a[0]]:.12g} to {st.pos[b[1]]:.12g}; {said}"
                    + (f" and the meeting tips' kinetic energy {impact:.6g}" if self.massive else "")
                    + " (coalescence_energy)")
        st.pos[[a[1], b[0]]] = np.nan
        st.going = st.going.copy()
        st.going[[a[1], b[0]]] = False
        st.speed = st.speed.copy()
        st.speed[[a[1], b[0]]] = 0.0
        st.cracks = merged

    def _event(self, st: TipsState, kind: str, load: float, message: str) -> None:
        self.writer.event(Event(st.row, kind, float(largest_half(self.ends(st))), float(load), message, time=st.t))

    # -------------------------------------------------------------------- rows
    def _row(self, st: TipsState) -> tuple[dict, dict]:
        sc, mo = self.scene, self.motion
        sigma = self.drive.factor(st.t)
        state = self.drive.state(self.ends(st), st.t)
        g = state.release_rates(sigma, sc.E)
        critical = state.critical_loads(self.resistance, sc.E)
        slots = self._slots(st)
        v = st.speed[slots] if self.massive else np.where(st.going[slots], [mo.speed(gi) for gi in g], 0.0)
        n = 2 * self.layout.count
        row = slot_columns(state, st.cracks, st.pos, g, critical, v, state.volumes(sigma, sc.E), self.layout.count)
        if self.drive.parts:          # the parts' factors and work conjugates D = C F / E (Q30)
            stored = self.drive.stored(state, st.t)
            work = 2.0 * stored - st.q
        else:
            dv = (float(np.nansum(row["crack_volume"])) if self.tips.face_load is None
                  else (sigma / sc.E) * float(state.conjugate1.sum()))
            work, stored = sigma * dv - st.q, 0.5 * sigma * dv
        supplied = work - stored
        surface = self.resistance * float(st.travel.sum())
        kinetic = 0.5 * mo.tip_mass * float(np.sum(v * v))
        spent = surface + kinetic + st.kinetic_surface + st.radiated + st.dissipated + st.merged
        total = st.dissipated
        err = (10.0 * self.dyn.rtol * (abs(work) + abs(stored) + spent) + abs(st.released) * float(state.g_error.max())
               + (self._works_error(state, st.t) if self.drive.parts else 0.0))
        row.update({
            "step": st.row, "load_index": st.row, "load": sigma, "advances": 0,
            "dissipation": total - st.total, "dissipation_total": total, "dissipation_body_total": total,
            "grew": int(st.moving), "admissible": int(not state.notes), "ended": int(st.done),
            "time": st.t, "speed_ratio": float(v.max()) / self.speeds_of.c_R, "load_rate": self.drive.load_rate(st.t),
            "complementary_work": st.q, "released": st.released, "radiated": st.radiated,
            "kinetic_surface": st.kinetic_surface, "dissipated": st.dissipated, "next_step": st.h,
            "work": work, "stored": stored, "surface_energy": surface, "kinetic_energy": kinetic,
            "coalescence_energy": st.merged,
            "budget_residual": supplied - spent, "budget_error": err,
            "tip_advances": np.zeros(n, dtype=np.int64), "tip_travel": st.travel.copy(),
            "tip_grew": st.going.astype(np.int8),
        })
        return row, profiles(state, self.ends(st), st.cracks, self.x, self.layout.count, sigma, sc.E)

    def _works_error(self, state, t: float) -> float:
        """An estimate of the parts' ``stored`` and ``work`` error from their cross works: Betti's
        asymmetry, ``|F| |C - C^T| |F| / E`` (Q30)."""
        f = np.abs(self.load(t))
        return float(f @ state.works_asymmetry @ f) / self.scene.E

    def _admissibility(self, st: TipsState, row: dict) -> None:
        """Admissibility events at an output row, each kind once in the run: what the static solve of
        the row's configuration notes (near-singular, interpenetration, tol not met) and a tip's
        relative error estimate above ``tol``.  A NaN in a tip's ``G`` stops the run, and so does any
        event with ``stop.on_inadmissible = "stop"`` (the row is the history's last)."""
        sc, sigma = self.scene, self.drive.factor(st.t)
        if not self.drive.loaded(st.t):                    # a zero load opens nothing
            return
        found, nan = problems(self.drive.state(self.ends(st), st.t), sc.tol, st.cracks)
        new = [(k, m) for k, m in found if k not in self.reported]
        for kind, message in new:
            self.reported.add(kind)
            self._event(st, kind, sigma, message)
        if (new and sc.on_inadmissible == "stop") or nan:
            self.stopped_by_admissibility = True
            st.done = True
            row["ended"] = 1

    def _write(self, st: TipsState, last: bool) -> None:
        if last:
            st.done = True
        row, profile = self._row(st)
        self._admissibility(st, row)
        self.writer.step(row, profile)
        st.total = row["dissipation_total"]
        st.row += 1

    def check(self) -> None:
        st = self.initial_state()
        self.drive.state(self.ends(st), st.t)

    def run(self, state: TipsState | None = None, progress: bool = False) -> TipsState:
        st = state or self.initial_state()
        n = self.times.size
        with stepping(progress, n, st.row, "output") as tick:
            if st.row == 0:
                self.advance(st, st.t)
                self._write(st, last=False)
            while not st.done and st.row < n:
                self.advance(st, float(self.times[st.row]))
                self._write(st, last=st.done or st.row == n - 1)
                tick(lambda: f"t={st.t:.4g} cracks={len(st.cracks)}", st.done)
        return st

    def axes(self) -> dict:
        return {"x": self.x, "tip": 2 * self.layout.count, "crack": self.layout.count}

    def state_from(self, hist: History) -> TipsState:
        s, n = hist.steps, len(hist)
        if n == 0:
            return self.initial_state()
        pos = np.array(s["tip_position"][-1], float)
        cracks = cracks_of(s["tip_active"][-1])
        kinds = {e.kind for e in hist.events}
        st = TipsState(row=n, t=float(s["time"][-1]), pos=pos, travel=np.array(s["tip_travel"][-1], float),
                       cracks=tuple(cracks), h=float(s["next_step"][-1]), moving=bool(s["grew"][-1]),
                       going=np.asarray(s["tip_grew"][-1]).astype(bool),
                       speed=(np.nan_to_num(np.asarray(s["tip_speed"][-1], float)) if self.massive
                              else np.zeros(pos.size)),
                       initiated="initiation" in kinds, done=bool(s["ended"][-1]), strained="large_strain" in kinds,
                       total=float(s["dissipation_total"][-1]), merged=float(s["coalescence_energy"][-1]))
        for k, col in zip(INTEGRALS, COLUMNS, strict=True):
            setattr(st, k, float(s[col][-1]))
        return st

    def resume_from(self, hist: History) -> None:
        self.stopped_by_admissibility = hist.stopped_by_admissibility
        self.reported = {e.kind for e in hist.events if e.kind in ("near_singular", "interpenetration", "inaccurate")}

    def finish(self, hist: History, st: TipsState) -> None:
        hist.notes = list(self.scene.notes)
        hist.stopped_by_admissibility = self.stopped_by_admissibility
        hist.final_half_length = max(0.5 * (hi - lo) for lo, hi in self.ends(st))
