"""The dynamic driver: crack growth in time by the tip equation of motion (Chapter V).

One run is a :class:`DynamicSimulation`: it builds the tip-state interpolants in ``a``
(:class:`propagate.physics.tipstates.TipStateInterpolant`, once per run), then steps from output
time to output time.  Between them :mod:`~propagate.drivers.dynamic.integration` integrates the
equation of motion and the energy integrals, :mod:`~propagate.drivers.dynamic.events` locates and
records the events, and at each output time :mod:`~propagate.drivers.dynamic.rows` writes the row,
with the energy budget (D11)-(D13).

Every output row holds the integrator's whole state (time, half-length, speed, phase,
the energy integrals, the next step size), and each output interval starts a fresh
``solve_ivp`` from that state: an uninterrupted run and one resumed from its file perform
the same floating-point operations, so ``--resume`` continues bit for bit
(:func:`~propagate.drivers.dynamic.state.state_from_history`).
"""

from __future__ import annotations

import logging

import numpy as np

from ...files.history import History, MemoryWriter
from ...physics.combined_tips import share_kinks, unit_parts
from ...physics.criteria import make_criterion
from ...physics.kinetics import TipMotion
from ...physics.tipstates import AHEAD_R, StaticTips, TipStateInterpolant
from ...physics.waves import wave_speeds
from ...scene.loading import PartsHistory
from ..stepping import stepping
from .drive import PartsDrive, PatternDrive
from .events import TipEvents
from .integration import Integrator
from .rows import Rows
from .state import DynState, state_from_history

log = logging.getLogger(__name__)


class DynamicSimulation:
    """One dynamic scene's run; observers receive each output row and event."""

    def __init__(self, scene, writer=None):
        if scene.dynamics is None:
            raise ValueError("DynamicSimulation needs a scene with dynamics.mode = \"dynamic\"")
        self.scene = scene
        self.dyn = scene.dynamics
        self.criterion = make_criterion(scene)
        self.writer = writer if writer is not None else MemoryWriter()
        self.static = StaticTips(scene, work=True)
        self.x = self.static.x
        #: ``[[load.parts]]``: each part's unit-load tips, solved and interpolated on their own
        self.part_tips = None
        if scene.load_parts is not None:
            # each part without the work of its own load: the budget under parts takes the cross works (D16)
            self.part_tips, histories = unit_parts(scene, StaticTips)
            share_kinks(self.part_tips)
            self.load = PartsHistory(tuple(histories), scene.lead_part)
        else:
            self.load = scene.load_history
        self.speeds = wave_speeds(scene.E, scene.nu, self.dyn.density)
        self.motion = TipMotion(resistance=self.criterion.resistance, tip_mass=self.dyn.tip_mass,
                                surface_density=self.dyn.surface_density, mobility=self.dyn.mobility,
                                c_R=self.speeds.c_R, freund=self.dyn.bulk_inertia == "freund")
        self.times = np.linspace(self.load.start, self.load.end, self.dyn.outputs)
        # Clapeyron's stored = F D / 2 holds where the load factor is the only load: LEFM and constant
        # tension.  Steigmann-Ogden also stores energy, but the far field stretches its faces (a second
        # load, docs/steigmann_ogden.md (S10)), so under it the budget uses the released energy
        # int 2 G v dt; under a face load (no far field) Clapeyron holds (docs/loads_steigmann.md (O5))
        # under load parts the conjugates come from the parts' cross works, which the several-crack solver
        # takes for LEFM and constant tension (D16); elsewhere the budget is the released energy's
        face = scene.face_load is not None and scene.face_load.kind != "remote"
        self.stores_energy = scene.model in ("lefm", "constant") or (
            scene.model == "steigmann-ogden" and face and self.part_tips is None)
        self.stopped_by_admissibility = False
        self.interp: TipStateInterpolant | None = None
        # a breakpoint of a face load fixed in the body on the crack (a wedge force off the centre,
        # the end of a patch) moves along the scaled faces: profiles at fixed scaled points have a
        # moving kink and are solved at each output instead of interpolated (the tip states stay
        # smooth in a: the scene keeps every breakpoint off the tips' path)
        patterns = [p for p, _ in scene.load_parts] if scene.load_parts is not None else [scene.face_load]
        self.direct_profiles = any(fl is not None and any(0.0 < e < scene.max_half_length for e in fl.body_breakpoints())
                                   for fl in patterns)
        self.drive: PatternDrive | PartsDrive | None = None
        self.interps: list[TipStateInterpolant] = []
        self.events = TipEvents(self)
        self.integrator = Integrator(self, self.events)
        self.rows = Rows(self, self.events)

    # ------------------------------------------------------------ static part
    def check(self) -> None:
        """Build the interpolants before anything is written; a static problem the solver
        refuses is a bad scene (:class:`~propagate.scene.SceneError`)."""
        from ...scene import SceneError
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
            tips = self.part_tips or [self.static]
            self.interps = [TipStateInterpolant(t, sc.a0, a_end, self.dyn.interpolation_tol) for t in tips]
            self.interp = self.interps[0]
            # a part alone may interpenetrate where the sum does not: under parts the faces are judged
            # on the summed opening at each row (Rows.admissibility)
            self.barriers = sorted(b for it in self.interps for b in it.barriers() if b[1] != "singular_crossing"
                                   and not (self.part_tips and b[1] == "interpenetration"))
            if self.part_tips:
                from ...physics.part_works import PartWorks
                works = (PartWorks(sc, sc.a0, a_end, self.dyn.interpolation_tol) if self.stores_energy else None)
                self.drive = PartsDrive(self, self.interps, self.load, works)
            else:
                self.drive = PatternDrive(self, self.interp)
            if self.crossing is not None:
                self.barriers.append((self.crossing, "singular_crossing",
                                      self.static.crossing_message(self.crossing)))
            for note in self.notes():
                log.info(note)
        return self.interp

    def unit_profile(self, a: float) -> dict:
        """The unit-load profiles at ``a``: interpolated, or solved (:attr:`direct_profiles`)."""
        if self.direct_profiles:
            return self.static.state(a)[1]
        return self.build().profile(a)

    def unit_profiles(self, a: float) -> list[dict]:
        """Each part's unit-load profiles at ``a`` (:meth:`unit_profile` per part)."""
        self.build()
        if self.direct_profiles:
            return [t.state(a)[1] for t in self.part_tips]
        return [it.profile(a) for it in self.interps]

    def axes(self) -> dict:
        return {"x": self.x, "ahead_r": AHEAD_R}

    def notes(self) -> list[str]:
        self.build()
        sp = self.speeds
        rel = {k: max(it.relative_error(k) for it in self.interps) for k in self.interp.errors}
        worst = max(rel, key=rel.get)
        points, converged = sum(it.points for it in self.interps), all(it.converged for it in self.interps)
        per = f" ({len(self.interps)} load parts)" if self.part_tips else ""
        u = self.scene.units
        speed = f"{u['length']}/{u['time']}" if u["length"] != "1" or u["time"] != "1" else "length/time"
        out = [(f"wave speeds: c_d = {sp.c_d:.6g}, c_s = {sp.c_s:.6g}, c_R = {sp.c_R:.6g} {speed} "
                f"(c_R/c_s = {sp.rayleigh_ratio:.6f})"),
               f"tip-state interpolants: {points} static solves{per} on [{self.scene.a0:g}, "
               f"{self.scene.max_half_length:g}], largest relative error estimate {rel[worst]:.2e} "
               f"({worst})" + ("" if converged else "; NOT converged to dynamics.interpolation_tol")]
        if self.part_tips and self.drive.works is not None:
            w = self.drive.works
            how = "the several-crack solver on the one crack" if self.scene.model == "lefm" else "one-crack hp"
            out.append(f"load.parts: work and stored from the parts' cross works C(a), {w.solves} solves ({how}), "
                       f"error estimate {w.error:.1e} (docs/dynamics.md (D16))")
        elif self.part_tips:
            out.append("load.parts: the energy budget's supply is the released energy int 2 G v dt (no cross works "
                       "for model 'steigmann-ogden', docs/dynamics.md (D16))")
        fl = self.scene.face_load
        if fl is not None and not self.part_tips and self.scene.model == "lefm" and fl.point_forces(self.scene.a0):
            out.append("work and stored of the point forces are regularised: their log-infinite opening less its "
                       "part independent of a, in units.length (docs/loads.md (L15)); work - stored is unaffected")
        return out

    def _write(self, st: DynState, last: bool) -> None:
        if last:
            st.done = True
        row, profile = self.rows.row(st)
        self.rows.admissibility(st, row)
        self.writer.step(row, profile)
        st.total = row["dissipation_total"]
        st.row += 1

    def state_from(self, hist: History) -> DynState:
        """The state after ``hist``'s last row, once that row is what this scene gives there."""
        from ...files.history import check_last_row
        if len(hist):
            s, mo = hist.steps, self.motion
            self.build()
            t = float(s["time"][-1])
            ts, _ = self.drive.at(float(s["half_length"][-1]), t)
            v = float(s["speed"][-1])
            check_last_row(hist.path, {k: float(s[k][-1]) for k in ("critical_load", "speed_ratio", "dissipation_rate")},
                           {"critical_load": self.drive.critical(ts, t), "speed_ratio": v / self.speeds.c_R,
                            "dissipation_rate": 2.0 * mo.dissipation(v)},
                           "a key of [material], [surface], [criterion], [numerics] or [dynamics]")
        return state_from_history(hist, self)

    def resume_from(self, hist: History) -> None:
        self.stopped_by_admissibility = hist.stopped_by_admissibility
        self.rows.inaccurate = any(e.kind == "inaccurate" for e in hist.events)
        self.rows.faces_judged = any(e.kind == "interpenetration" for e in hist.events)
        self.rows.start_judged = bool(np.any(hist.steps["load"] > 0))

    def finish(self, hist: History, st: DynState) -> None:
        hist.notes = list(self.scene.notes) + self.notes()
        hist.stopped_by_admissibility = self.stopped_by_admissibility
        hist.final_half_length = st.a

    def initial_state(self) -> DynState:
        """At the first load time, as if loaded from zero at ``a0`` (so ``work = stored`` then)."""
        self.build()
        ts, s0 = self.drive.at(self.scene.a0, self.load.start)
        q0 = self.drive.stored(ts, s0, self.load.start)
        return DynState(row=0, t=self.load.start, a=self.scene.a0, q=q0)

    def run(self, state: DynState | None = None, progress: bool = False) -> DynState:
        """Integrate to the end of the load history (or a terminal event), one row per output time.
        Ctrl-C (SIGINT) or SIGTERM stop the run after the row in hand."""
        self.build()
        st = state or self.initial_state()
        n = self.times.size
        with stepping(progress, n, st.row, "output") as tick:
            if st.row == 0:
                self.integrator.stuck(st, st.t, st.t)     # the criterion may already hold at the start
                self._write(st, last=False)
            while not st.done and st.row < n:
                self.integrator.advance(st, float(self.times[st.row]))
                self._write(st, last=st.done or st.row == n - 1)
                tick(lambda: f"t={st.t:.4g} a={st.a:.5g} v/c_R={st.v / self.speeds.c_R:.3g}", st.done)
        return st
