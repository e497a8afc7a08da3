"""The dynamic driver: crack growth in time by the tip equation of motion (Chapter V).

Per tip, ``da/dt = v`` and (D6) of :mod:`propagate.physics.kinetics`, with the static driving force
``F(a, sigma(t))`` of the scene's criterion (:mod:`propagate.physics.criteria`) evaluated on the
tip-state interpolants in ``a`` (:class:`propagate.physics.tipstates.TipStateInterpolant`, built once
per run).  ``scipy.integrate.solve_ivp`` integrates between consecutive output times, split
at the kinks of the load history, with the scene's ``rtol``/``atol``; events locate
initiation (exact: the critical load on a linear load piece), arrest (``v = 0`` falling, or
``F = R`` falling when massless), ``max_half_length``, an inadmissible length, ``v / c_R``
passing ``speed_threshold`` (``fast_crack``) and ``large_strain``.

Every output row holds the integrator's whole state (time, half-length, speed, phase,
the energy integrals, the next step size), and each output interval starts a fresh
``solve_ivp`` from that state: an uninterrupted run and one resumed from its file perform
the same floating-point operations, so ``--resume`` continues bit for bit.

Energy budget of the body (both tips, per unit thickness; docs/dynamics.md (D11)-(D13))::

    work - stored = surface + kinetic + kinetic_surface + radiated + dissipated      (D13)

with ``work = sigma Delta V - int Delta V dsigma`` and ``stored = sigma Delta V / 2`` from the
crack-volume interpolant, the right-hand side from the equation of motion and the ``G``
interpolant: two independent routes.  The curvature model stores no energy, so there the
left-hand side is ``released`` (``int 2 F v dt``) and ``stored`` is NaN.
"""

from __future__ import annotations

import itertools
import logging
import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from ..files.history import Event, History, MemoryWriter
from ..physics.criteria import make_criterion
from ..physics.kinetics import TipMotion
from ..physics.tipstates import AHEAD_R, StaticTips, TipStateInterpolant
from ..physics.waves import wave_speeds

log = logging.getLogger(__name__)


@dataclass
class DynState:
    """The state after output row ``row - 1`` (a history's last row determines it)."""

    row: int
    t: float
    a: float
    v: float = 0.0
    moving: bool = False
    q: float = 0.0                 # complementary work int Delta V dsigma
    released: float = 0.0
    radiated: float = 0.0
    kinetic_surface: float = 0.0
    dissipated: float = 0.0
    h: float = 0.0                 # next first step of solve_ivp (0: its own choice)
    initiated: bool = False
    fast: bool = False
    strained: bool = False
    done: bool = False
    total: float = 0.0             # dissipation_total of the last row (per tip)


_INTEGRALS = ("q", "released", "radiated", "kinetic_surface", "dissipated")


class DynamicSimulation:
    """One dynamic scene's run; observers receive each output row and event."""

    def __init__(self, scene, writer=None):
        if scene.dynamics is None:
            raise ValueError("DynamicSimulation needs a scene with dynamics.mode = \"dynamic\"")
        self.scene = scene
        self.dyn = scene.dynamics
        self.criterion = make_criterion(scene)
        self.writer = writer if writer is not None else MemoryWriter()
        self.static = StaticTips(scene)
        self.x = self.static.x
        self.speeds = wave_speeds(scene.E, scene.nu, self.dyn.density)
        self.motion = TipMotion(resistance=self.criterion.resistance, tip_mass=self.dyn.tip_mass,
                                surface_density=self.dyn.surface_density, mobility=self.dyn.mobility,
                                c_R=self.speeds.c_R, freund=self.dyn.bulk_inertia == "freund")
        self.load = scene.load_history
        self.times = np.linspace(self.load.start, self.load.end, self.dyn.outputs)
        # Clapeyron's stored = sigma Delta V / 2 holds where sigma is the only load: LEFM and constant
        # tension.  Steigmann-Ogden also stores energy, but the far field stretches its faces (a second
        # load, docs/steigmann_ogden.md (S10)), so its budget uses the released energy int 2 G v dt
        self.stores_energy = scene.model in ("lefm", "constant")
        self.stopped_by_admissibility = False
        self._inaccurate = False
        self._start_judged = False
        self.interp: TipStateInterpolant | None = None

    # ------------------------------------------------------------ static part
    def check(self) -> None:
        """Build the interpolants before anything is written; a static problem the solver
        refuses is a bad scene (:class:`~propagate.scene.SceneError`)."""
        from ..scene import SceneError
        try:
            self.build()
        except ValueError as exc:
            raise SceneError(f"the scene's static problem is refused by the solver: {exc}") from None

    def build(self) -> TipStateInterpolant:
        if self.interp is None:
            sc = self.scene
            # the driving force has a pole where the path crosses the singular set of Theorem 2:
            # no integration passes it, so the interpolants end there (and so does the run)
            self.crossing = self.static.first_crossing(sc.a0, sc.max_half_length)
            a_end = self.crossing if self.crossing is not None else sc.max_half_length
            self.interp = TipStateInterpolant(self.static, sc.a0, a_end, self.dyn.interpolation_tol)
            self.barriers = [b for b in self.interp.barriers() if b[1] != "singular_crossing"]
            if self.crossing is not None:
                self.barriers.append((self.crossing, "singular_crossing",
                                      self.static.crossing_message(self.crossing)))
            for note in self.notes():
                log.info(note)
        return self.interp

    def axes(self) -> dict:
        return {"x": self.x, "ahead_r": AHEAD_R}

    def notes(self) -> list[str]:
        it, sp = self.build(), self.speeds
        rel = {k: self._rel(k) for k in it.errors}
        worst = max(rel, key=rel.get)
        u = self.scene.units
        speed = f"{u['length']}/{u['time']}" if u["length"] != "1" or u["time"] != "1" else "length/time"
        out = [(f"wave speeds: c_d = {sp.c_d:.6g}, c_s = {sp.c_s:.6g}, c_R = {sp.c_R:.6g} {speed} "
                f"(c_R/c_s = {sp.rayleigh_ratio:.6f})"),
               f"tip-state interpolants: {it.points} static solves on [{self.scene.a0:g}, "
               f"{self.scene.max_half_length:g}], largest relative error estimate {rel[worst]:.2e} "
               f"({worst})" + ("" if it.converged else "; NOT converged to dynamics.interpolation_tol")]
        return out

    def _rel(self, name: str) -> float:
        it = self.interp
        col = list(it.errors).index(name)
        scale = float(np.max(np.abs(it.values[:, col])))
        return it.error(name) / scale if scale else 0.0

    # ---------------------------------------------------------------- physics
    def _volume(self, ts, sigma: float) -> float:
        """``Delta V`` at ``sigma`` (dimensional, length^2)."""
        return sigma / self.scene.E * ts.a * ts.a * ts.volume1

    def _rhs(self, t: float, y: np.ndarray, rate: float) -> np.ndarray:
        it, crit, mo = self.interp, self.criterion, self.motion
        ts = it.tip_state(y[0])
        sigma = self.load(t)
        f = crit.driving_force(ts, sigma)
        massless = mo.massless
        v = mo.speed(f) if massless else max(y[1], 0.0)
        g = mo.bulk_factor(v)
        out = [v] if massless else [v, mo.net_force(f, v) / mo.tip_mass]
        out += [self._volume(ts, sigma) * rate, 2.0 * f * v, 2.0 * (1.0 - g) * f * v,
                2.0 * mo.surface_density * v ** 3, 2.0 * mo.dissipation(v)]
        return np.array(out)

    def _pack(self, st: DynState) -> np.ndarray:
        head = [st.a] if self.motion.massless else [st.a, st.v]
        return np.array(head + [getattr(st, k) for k in _INTEGRALS])

    def _unpack(self, st: DynState, y: np.ndarray, t: float) -> None:
        st.t, st.a = float(t), float(y[0])
        off = 1 if self.motion.massless else 2
        if not self.motion.massless:        # a massless tip's speed is set from the state by row()
            st.v = max(float(y[1]), 0.0)
        for i, k in enumerate(_INTEGRALS):
            setattr(st, k, float(y[off + i]))

    def _atol(self) -> np.ndarray:
        sc, d = self.scene, self.dyn
        smax = float(np.max(self.load.values))
        energy = 2.0 * self.criterion.resistance * sc.a0 + smax * smax / sc.E * sc.a0 * sc.a0
        head = [d.atol] if self.motion.massless else [d.atol, d.atol * self.speeds.c_R / sc.a0]
        return np.array(head + [d.atol / sc.a0 * energy] * len(_INTEGRALS))

    # ---------------------------------------------------------------- events
    def _event(self, st: DynState, kind: str, t: float, a: float, message: str) -> None:
        self.writer.event(Event(st.row, kind, float(a), float(self.load(t)), message, float(t)))

    def _stuck(self, st: DynState, t0: float, t1: float) -> float:
        """Arrested on ``[t0, t1]`` (one linear load piece): update the integrals exactly and
        return the time growth starts (``t1`` if it does not)."""
        it, crit, sc = self.interp, self.criterion, self.scene
        ts = it.tip_state(st.a)
        if not st.strained:
            unit = crit.tip_strain(ts, sc.E)
            if unit > 0:
                hit = self.load.first_reaching(sc.large_strain / unit * sc.E, t0, t1)
                if hit is not None and self.load(hit) > 0:
                    st.strained = True
                    self._event(st, "large_strain", hit, st.a, self._strain_message(ts, self.load(hit)))
        sigma_c = crit.critical_load(ts)
        start = None
        hit = self.load.first_reaching(sigma_c, t0, t1) if math.isfinite(sigma_c) else None
        if hit is not None and (hit > t0 or self.load.rate(t0) > 0 or not st.initiated):
            # at an arrest the load equals the critical load and is falling or held: growth
            # restarts only where the load rises through it (or at the start of the run)
            start = hit
        end = t1 if start is None else start
        s0, s1 = self.load(t0), self.load(end)
        st.q += st.a * st.a * ts.volume1 / sc.E * 0.5 * (s1 * s1 - s0 * s0)
        st.t = end
        if start is not None:
            st.moving = True
            kind = "initiation" if not st.initiated else "restart"
            st.initiated = True
            self._event(st, kind, start, st.a, f"criterion {sc.criterion!r} met at a = {st.a:.8g}, "
                        f"critical load {sigma_c:.10g}, t = {start:.10g} {self.scene.units['time']}")
        return end

    def _strain_message(self, ts, sigma: float) -> str:
        e = self.criterion.tip_strain(ts, sigma)
        return (f"tip strain {e:.3g} exceeds stop.large_strain = {self.scene.large_strain:g}: outside the "
                "small-strain theory the static solution rests on")

    def _moving(self, st: DynState, t0: float, t1: float) -> None:
        """Integrate the equation of motion on ``[t0, t1]`` (one linear load piece) until ``t1``
        or a terminal event; updates ``st``."""
        sc, mo, crit, it = self.scene, self.motion, self.criterion, self.interp
        if t1 <= t0:
            return
        rate = self.load.rate(0.5 * (t0 + t1))
        events, kinds = [], []

        def arrest(t, y):
            if mo.massless:
                return crit.driving_force(it.tip_state(y[0]), self.load(t)) - mo.resistance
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
        ahead = [b for b in self.barriers if b[0] > st.a * (1.0 + 1e-9)]
        if ahead:
            def barrier(t, y):
                return y[0] - ahead[0][0]
            barrier.terminal, barrier.direction = True, 1.0     # the next barrier needs a new event
            events.append(barrier)
            kinds.append("barrier")
        if not st.fast:
            def fast(t, y):
                v = mo.speed(crit.driving_force(it.tip_state(y[0]), self.load(t))) if mo.massless else y[1]
                return v / self.speeds.c_R - self.dyn.speed_threshold
            fast.terminal, fast.direction = False, 1.0
            events.append(fast)
            kinds.append("fast_crack")
        if not st.strained:
            def strain(t, y):
                return crit.tip_strain(it.tip_state(y[0]), self.load(t)) - sc.large_strain
            strain.terminal, strain.direction = False, 1.0
            events.append(strain)
            kinds.append("large_strain")
        first = min(st.h, t1 - t0) if st.h > 0 else None
        sol = solve_ivp(lambda t, y: self._rhs(t, y, rate), (t0, t1), self._pack(st), method=self.dyn.integrator,
                        rtol=self.dyn.rtol, atol=self._atol(), events=events, first_step=first)
        if sol.status == -1:
            raise RuntimeError(f"solve_ivp failed at t = {sol.t[-1]:.10g}: {sol.message}")
        if sol.t.size >= 2:
            st.h = float(sol.t[-1] - sol.t[-2])
        hits = sorted((float(te[0]), i) for i, te in enumerate(sol.t_events) if te.size)
        end_t = float(sol.t[-1])
        for te, i in hits:
            if te > end_t:
                continue
            kind, ye = kinds[i], sol.y_events[i][0]
            ts = it.tip_state(float(ye[0]))
            if kind == "fast_crack":
                st.fast = True
                v = mo.speed(crit.driving_force(ts, self.load(te))) if mo.massless else float(ye[1])
                why = ("Freund's 1 - v/c_R is an approximation of the exact g(v) (docs/dynamics.md (D10))"
                       if mo.freund else "the static bulk (no inertia) is a poor approximation from here")
                self._event(st, kind, te, ye[0], f"v / c_R = {v / self.speeds.c_R:.4g} passed "
                            f"dynamics.speed_threshold = {self.dyn.speed_threshold:g}: {why}")
            elif kind == "large_strain":
                st.strained = True
                self._event(st, kind, te, ye[0], self._strain_message(ts, self.load(te)))
            elif kind == "barrier":
                self._event(st, ahead[0][1], te, ye[0], ahead[0][2])
                if sc.on_inadmissible == "stop" or ahead[0][1] == "singular_crossing":
                    self.stopped_by_admissibility = True
                    st.done = True
            elif kind == "arrest":
                st.moving = False
                why = ("the driving force fell to the resistance" if mo.massless else
                       "the speed fell to zero (the tip's inertia carries it past F = R)")
                self._event(st, "arrest", te, ye[0], f"{why}: arrested at a = {ye[0]:.8g}, "
                            f"t = {te:.10g} {self.scene.units['time']}")
            elif kind == "max_half_length":
                st.done = True
                self._event(st, kind, te, ye[0], f"reached max_half_length = {sc.max_half_length:g}")
        self._unpack(st, sol.y[:, -1], end_t)
        if not st.moving:
            st.v = 0.0

    def advance(self, st: DynState, t1: float) -> None:
        """From ``st.t`` to ``t1`` (or a terminal event) over the linear pieces of the load."""
        cuts = self.load.breakpoints(st.t, t1)
        for lo, hi in itertools.pairwise(cuts):
            if st.done:
                return
            t = float(lo)
            while t < hi and not st.done:
                if not st.moving:
                    t = self._stuck(st, t, float(hi))
                    if not st.moving:
                        break
                self._moving(st, t, float(hi))
                t = st.t
            st.t = float(hi) if not st.done else st.t

    # ------------------------------------------------------------------ rows
    def row(self, st: DynState) -> tuple[dict, dict]:
        sc, crit, mo, it = self.scene, self.criterion, self.motion, self.interp
        ts = it.tip_state(st.a)
        sigma = self.load(st.t)
        s = sigma / sc.E
        f = crit.driving_force(ts, sigma)
        if mo.massless:
            st.v = mo.speed(f) if st.moving else 0.0
        dv = self._volume(ts, sigma)
        work = sigma * dv - st.q
        stored = 0.5 * sigma * dv if self.stores_energy else math.nan
        surface = 2.0 * mo.resistance * (st.a - sc.a0)
        kinetic = mo.tip_mass * st.v * st.v
        spent = surface + kinetic + st.kinetic_surface + st.radiated + st.dissipated
        supplied = work - stored if self.stores_energy else st.released
        rel_g = ts.g_error / abs(ts.g1) if ts.g1 else 0.0
        err = (10.0 * self.dyn.rtol * (abs(work) + abs(supplied) + spent)
               + abs(st.released) * rel_g + 1.5 * abs(sigma * s) * st.a * st.a * ts.volume_error)
        total = 0.5 * (st.released - surface)
        row = {
            "step": st.row, "load_index": st.row, "load": sigma, "half_length": st.a, "advances": 0,
            "tip_stress": crit.tip_stress(ts, sigma), "critical_load": crit.critical_load(ts),
            "driving_force": f, "dissipation": total - st.total, "dissipation_total": total,
            "dissipation_body_total": 2.0 * total, "tip_energy_flux": crit.energy_flux(ts, sigma),
            "energy_release_rate": crit.release_rate(ts, sigma), "tip_strain": crit.tip_strain(ts, sigma),
            "stress_intensity_ratio": crit.intensity_ratio(ts),
            "tip_curvature": s * ts.kappa1 / st.a, "grew": int(st.moving), "admissible": int(ts.admissible),
            "relative_error_estimate": crit.relative_error(ts, sigma), "condition_number": ts.condition_number,
            "resolution": ts.resolution, "ended": int(st.done),
            "time": st.t, "speed": st.v, "moving": int(st.moving), "complementary_work": st.q,
            "released": st.released, "radiated": st.radiated, "kinetic_surface": st.kinetic_surface,
            "dissipated": st.dissipated, "next_step": st.h, "load_rate": self.load.rate(st.t),
            "speed_ratio": st.v / self.speeds.c_R, "work": work, "stored": stored,
            "surface_energy": surface, "kinetic_energy": kinetic,
            "dissipation_rate": 2.0 * mo.dissipation(st.v), "budget_residual": supplied - spent,
            "budget_error": err,
        }
        prof = it.profile(st.a)
        a = st.a
        profile = {"opening": a * s * prof["u2"], "face_x1": a * (self.x + s * prof["u1"]),
                   "stress_ahead": s * sc.E * prof["ahead"],
                   "curvature": s * prof["curv"] / a if s else np.zeros_like(prof["curv"])}
        return row, profile

    def _admissibility(self, st: DynState, row: dict) -> None:
        """Admissibility events of a row: an inadmissible start, a static error estimate above
        ``tol`` (also when the interpolants did not converge), once each."""
        sc = self.scene
        problems = []
        sigma = self.load(st.t)
        if not self._start_judged and sigma > 0.0:
            # the start is judged at the first output with a load (a zero load opens nothing)
            self._start_judged = True
            for a, kind, msg in self.barriers:
                if a <= sc.a0 and kind == "interpenetration":
                    msg = self.interp.tip_state(sc.a0).inadmissibility(sigma, sc.E) or msg
                if a <= sc.a0:
                    problems.append((kind, msg))
        if st.row == 0 and not self.interp.converged:
            problems.append(("inaccurate", ("the tip-state interpolants did not reach "
                             f"dynamics.interpolation_tol = {self.dyn.interpolation_tol:g}")))
        if sc.tol is not None and row["relative_error_estimate"] > sc.tol and not self._inaccurate:
            self._inaccurate = True
            problems.append(("inaccurate", (f"relative error estimate {row['relative_error_estimate']:.2e} of the "
                             f"criterion's quantity is above tol {sc.tol:g}")))
        for kind, msg in problems:
            self._event(st, kind, st.t, st.a, msg)
        if problems and sc.on_inadmissible == "stop":
            self.stopped_by_admissibility = True
            st.done = True
            row["ended"] = 1

    def _write(self, st: DynState, last: bool) -> None:
        if last:
            st.done = True
        row, profile = self.row(st)
        self._admissibility(st, row)
        self.writer.step(row, profile)
        st.total = row["dissipation_total"]
        st.row += 1

    def state_from(self, hist: History) -> DynState:
        return state_from_history(hist, self)

    def resume_from(self, hist: History) -> None:
        self.stopped_by_admissibility = hist.stopped_by_admissibility
        self._inaccurate = any(e.kind == "inaccurate" for e in hist.events)
        self._start_judged = bool(np.any(hist.steps["load"] > 0))

    def finish(self, hist: History, st: DynState) -> None:
        hist.notes = list(self.scene.notes) + self.notes()
        hist.stopped_by_admissibility = self.stopped_by_admissibility
        hist.final_half_length = st.a

    def initial_state(self) -> DynState:
        """At the first load time, as if loaded from zero at ``a0`` (so ``work = stored`` then)."""
        s0 = self.load(self.load.start)
        q0 = 0.5 * s0 * self._volume(self.build().tip_state(self.scene.a0), s0)
        return DynState(row=0, t=self.load.start, a=self.scene.a0, q=q0)

    def run(self, state: DynState | None = None, progress: bool = False) -> DynState:
        """Integrate to the end of the load history (or a terminal event), one row per output time.
        Ctrl-C (SIGINT) or SIGTERM stop the run after the row in hand."""
        from .levels import stepping
        self.build()
        st = state or self.initial_state()
        n = self.times.size
        with stepping(progress, n, st.row, "output") as tick:
            if st.row == 0:
                self._stuck(st, st.t, st.t)         # the criterion may already hold at the start
                self._write(st, last=False)
            while not st.done and st.row < n:
                self.advance(st, float(self.times[st.row]))
                self._write(st, last=st.done or st.row == n - 1)
                tick(lambda: f"t={st.t:.4g} a={st.a:.5g} v/c_R={st.v / self.speeds.c_R:.3g}", st.done)
        return st


def state_from_history(hist: History, sim: DynamicSimulation) -> DynState:
    """The state after the last complete row of ``hist`` (the run resumes from it)."""
    s, n = hist.steps, len(hist)
    if n == 0:
        return sim.initial_state()
    kinds = {e.kind for e in hist.events}
    st = DynState(row=n, t=float(s["time"][-1]), a=float(s["half_length"][-1]), v=float(s["speed"][-1]),
                  moving=bool(s["moving"][-1]), h=float(s["next_step"][-1]),
                  initiated="initiation" in kinds, fast="fast_crack" in kinds, strained="large_strain" in kinds,
                  done=bool(s["ended"][-1]), total=float(s["dissipation_total"][-1]))
    for k, col in zip(_INTEGRALS, ("complementary_work", "released", "radiated", "kinetic_surface",
                                   "dissipated"), strict=True):
        setattr(st, k, float(s[col][-1]))
    return st
