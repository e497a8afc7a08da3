"""The dynamic driver's events: what the integration watches for and what it records.

Located exactly by ``solve_ivp``'s event functions: ``arrest`` (``v = 0`` falling, or ``F = R``
falling when the tip is massless), ``max_half_length``, the next inadmissible length (a *barrier*:
interpenetration, inaccuracy, a singular crossing), ``v / c_R`` passing ``speed_threshold``
(``fast_crack``) and ``large_strain``.  Located exactly on an arrested load piece (no integration
runs there): ``initiation`` and ``restart`` (the critical load on a linear load piece) and
``large_strain``.
"""

from __future__ import annotations

from dataclasses import dataclass

from ...files.history import Event
from .state import DynState


@dataclass
class Detectors:
    """The event functions of one integration, with the kind each detects, and the barriers
    ahead of the tip when it started."""

    functions: list
    kinds: list
    ahead: list


class TipEvents:
    """Detects and records the events of one dynamic run; ``sim`` is its
    :class:`~propagate.drivers.dynamic.DynamicSimulation`."""

    def __init__(self, sim):
        self.sim = sim

    def emit(self, st: DynState, kind: str, t: float, a: float, message: str) -> None:
        """Record one event at time ``t`` and half-length ``a``."""
        self.sim.writer.event(Event(st.row, kind, float(a), float(self.sim.drive.factor(t)), message, float(t)))

    def strain_message(self, ts, sigma: float) -> str:
        return (f"{self.sim.criterion.strain_named(ts, sigma)} exceeds stop.large_strain = "
                f"{self.sim.scene.large_strain:g}: outside the small-strain theory the static solution rests on")

    # ------------------------------------------------------------ arrested pieces
    def strain_while_arrested(self, st: DynState, t0: float, t1: float) -> None:
        """``large_strain`` on an arrested piece ``[t0, t1]``: where the load first reaches it."""
        sim = self.sim
        if not st.strained:
            hit = sim.drive.first_strain(st.a, t0, t1, sim.scene.large_strain)
            if hit is not None:
                st.strained = True
                self.emit(st, "large_strain", hit, st.a, self.strain_message(*sim.drive.at(st.a, hit)))

    def growth_starts(self, st: DynState, start: float, sigma_c: float) -> None:
        """``initiation`` (the first time) or ``restart`` at ``start``, where the load reached the
        critical load ``sigma_c``."""
        sc = self.sim.scene
        st.moving = True
        kind = "initiation" if not st.initiated else "restart"
        st.initiated = True
        self.emit(st, kind, start, st.a, f"criterion {sc.criterion!r} met at a = {st.a:.8g}, "
                  f"critical load {sigma_c:.10g}, t = {start:.10g} {sc.units['time']}")

    # ------------------------------------------------------------ moving pieces
    def detectors(self, st: DynState) -> Detectors:
        """The event functions ``g(t, y)`` for ``solve_ivp`` from the state ``st``."""
        sim = self.sim
        sc, mo, crit, at = sim.scene, sim.motion, sim.criterion, sim.drive.at
        events, kinds = [], []

        def arrest(t, y):
            if mo.massless:
                return crit.driving_force(*at(y[0], t)) - mo.resistance
            return y[1]
        arrest.terminal, arrest.direction = True, -1.0
        events.append(arrest)
        kinds.append("arrest")

        def longest(t, y):
            return y[0] - sc.max_half_length
        longest.terminal, longest.direction = True, 1.0
        events.append(longest)
        kinds.append("max_half_length")
        # a barrier just met lies within rounding of st.a: it is behind (decided from st.a alone,
        # so a resumed run decides alike)
        ahead = [b for b in sim.barriers if b[0] > st.a * (1.0 + 1e-9)]
        if ahead:
            def barrier(t, y):
                return y[0] - ahead[0][0]
            barrier.terminal, barrier.direction = True, 1.0     # the next barrier needs a new event
            events.append(barrier)
            kinds.append("barrier")
        if not st.fast:
            def fast(t, y):
                v = mo.speed(crit.driving_force(*at(y[0], t))) if mo.massless else y[1]
                return v / sim.speeds.c_R - sim.dyn.speed_threshold
            fast.terminal, fast.direction = False, 1.0
            events.append(fast)
            kinds.append("fast_crack")
        if not st.strained:
            def strain(t, y):
                return crit.strain(*at(y[0], t)) - sc.large_strain
            strain.terminal, strain.direction = False, 1.0
            events.append(strain)
            kinds.append("large_strain")
        return Detectors(events, kinds, ahead)

    def record(self, st: DynState, watch: Detectors, t_events, y_events, end_t: float) -> None:
        """Record the events an integration found up to ``end_t``, in time order, and update ``st``."""
        sim = self.sim
        sc, mo, crit = sim.scene, sim.motion, sim.criterion
        hits = sorted((float(te[0]), i) for i, te in enumerate(t_events) if te.size)
        for te, i in hits:
            if te > end_t:
                continue
            kind, ye = watch.kinds[i], y_events[i][0]
            ts, sigma = sim.drive.at(float(ye[0]), te)
            if kind == "fast_crack":
                st.fast = True
                v = mo.speed(crit.driving_force(ts, sigma)) if mo.massless else float(ye[1])
                why = ("Freund's 1 - v/c_R is an approximation of the exact g(v) (docs/dynamics.md (D10))"
                       if mo.freund else "the static bulk (no inertia) is a poor approximation from here")
                self.emit(st, kind, te, ye[0], f"v / c_R = {v / sim.speeds.c_R:.4g} passed "
                          f"dynamics.speed_threshold = {sim.dyn.speed_threshold:g}: {why}")
            elif kind == "large_strain":
                st.strained = True
                self.emit(st, kind, te, ye[0], self.strain_message(ts, sigma))
            elif kind == "barrier":
                self.emit(st, watch.ahead[0][1], te, ye[0], watch.ahead[0][2])
                if sc.on_inadmissible == "stop" or watch.ahead[0][1] == "singular_crossing":
                    sim.stopped_by_admissibility = True
                    st.done = True
            elif kind == "arrest":
                st.moving = False
                why = ("the driving force fell to the resistance" if mo.massless else
                       "the speed fell to zero (the tip's inertia carries it past F = R)")
                self.emit(st, "arrest", te, ye[0], f"{why}: arrested at a = {ye[0]:.8g}, "
                          f"t = {te:.10g} {sc.units['time']}")
            elif kind == "max_half_length":
                st.done = True
                self.emit(st, kind, te, ye[0], f"reached max_half_length = {sc.max_half_length:g}")
