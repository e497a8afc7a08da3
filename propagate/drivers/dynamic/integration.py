"""The dynamic driver's integration in time: the tip equation of motion and the energy integrals.

Per tip, ``da/dt = v`` and (D6) of :mod:`propagate.physics.kinetics`, with the static driving force
``F(a, sigma(t))`` of the scene's criterion evaluated on the tip-state interpolants in ``a``; beside
them the energy integrals of (D11)-(D13) (:data:`~propagate.drivers.dynamic.state.INTEGRALS`).
``scipy.integrate.solve_ivp`` integrates one linear piece of the load history at a time, with the
scene's ``rtol``/``atol`` and the events of :mod:`propagate.drivers.dynamic.events`; while the tip
is arrested the integrals are updated exactly and no integration runs.
"""

from __future__ import annotations

import itertools

import numpy as np
from scipy.integrate import solve_ivp

from .events import TipEvents
from .state import INTEGRALS, DynState


class Integrator:
    """Integrates one dynamic run's state (:class:`~propagate.drivers.dynamic.state.DynState`) in
    time; ``sim`` is the :class:`~propagate.drivers.dynamic.DynamicSimulation` it belongs to."""

    def __init__(self, sim, events: TipEvents):
        self.sim, self.events = sim, events

    def rhs(self, t: float, y: np.ndarray, rate: float) -> np.ndarray:
        sim = self.sim
        crit, mo = sim.criterion, sim.motion
        ts, sigma = sim.drive.at(y[0], t)
        f = crit.driving_force(ts, sigma)
        massless = mo.massless
        v = mo.speed(f, continued=True) if massless else max(y[1], 0.0)
        g = mo.bulk_factor(v)
        out = [v] if massless else [v, mo.net_force(f, v) / mo.tip_mass]
        out += [sim.drive.complementary_rate(ts, sigma, t, rate), 2.0 * f * v, 2.0 * (1.0 - g) * f * v,
                2.0 * mo.surface_density * v ** 3, 2.0 * mo.dissipation(v)]
        return np.array(out)

    def pack(self, st: DynState) -> np.ndarray:
        head = [st.a] if self.sim.motion.massless else [st.a, st.v]
        return np.array(head + [getattr(st, k) for k in INTEGRALS])

    def unpack(self, st: DynState, y: np.ndarray, t: float) -> None:
        st.t, st.a = float(t), float(y[0])
        massless = self.sim.motion.massless
        off = 1 if massless else 2
        if not massless:        # a massless tip's speed is set from the state by the row
            st.v = max(float(y[1]), 0.0)
        for i, k in enumerate(INTEGRALS):
            setattr(st, k, float(y[off + i]))

    def atol(self) -> np.ndarray:
        sim = self.sim
        sc, d = sim.scene, sim.dyn
        smax = sim.drive.scale()
        energy = 2.0 * sim.criterion.resistance * sc.a0 + smax * smax / sc.E * sc.a0 * sc.a0
        head = [d.atol] if sim.motion.massless else [d.atol, d.atol * sim.speeds.c_R / sc.a0]
        return np.array(head + [d.atol / sc.a0 * energy] * len(INTEGRALS))

    def stuck(self, st: DynState, t0: float, t1: float) -> float:
        """Arrested on ``[t0, t1]`` (one linear load piece): update the integrals exactly and
        return the time growth starts (``t1`` if it does not)."""
        drive = self.sim.drive
        self.events.strain_while_arrested(st, t0, t1)
        start, sigma_c = drive.first_growth(st.a, t0, t1, st.initiated)
        end = t1 if start is None else start
        st.q += drive.complementary(st.a, t0, end)
        st.t = end
        if start is not None:
            self.events.growth_starts(st, start, sigma_c)
        return end

    def moving(self, st: DynState, t0: float, t1: float) -> None:
        """Integrate the equation of motion on ``[t0, t1]`` (one linear load piece) until ``t1``
        or a terminal event; updates ``st``."""
        sim = self.sim
        if t1 <= t0:
            return
        # the factor's rate in the complementary work's integrand (D ds/dt; D . dF/dt under load parts)
        rate = sim.load.rate(0.5 * (t0 + t1))
        watch = self.events.detectors(st)
        first = min(st.h, t1 - t0) if st.h > 0 else None
        sol = solve_ivp(lambda t, y: self.rhs(t, y, rate), (t0, t1), self.pack(st), method=sim.dyn.integrator,
                        rtol=sim.dyn.rtol, atol=self.atol(), events=watch.functions, first_step=first)
        if sol.status == -1:
            raise RuntimeError(f"solve_ivp failed at t = {sol.t[-1]:.10g}: {sol.message}")
        if sol.t.size >= 2:
            st.h = float(sol.t[-1] - sol.t[-2])
        end_t = float(sol.t[-1])
        self.events.record(st, watch, sol.t_events, sol.y_events, end_t)
        self.unpack(st, sol.y[:, -1], end_t)
        if not st.moving:
            st.v = 0.0

    def advance(self, st: DynState, t1: float) -> None:
        """From ``st.t`` to ``t1`` (or a terminal event) over the linear pieces of the load."""
        cuts = self.sim.load.breakpoints(st.t, t1)
        for lo, hi in itertools.pairwise(cuts):
            if st.done:
                return
            t = float(lo)
            while t < hi and not st.done:
                if not st.moving:
                    t = self.stuck(st, t, float(hi))
                    if not st.moving:
                        break
                self.moving(st, t, float(hi))
                t = st.t
            st.t = float(hi) if not st.done else st.t
