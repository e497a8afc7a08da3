"""The dynamic driver's output rows: the state, the criterion's quantities and the energy budget
of the body at one output time, and the admissibility events a row raises.

Energy budget of the body (both tips, per unit thickness; docs/dynamics.md (D11)-(D13))::

    work - stored = surface + kinetic + kinetic_surface + radiated + dissipated      (D13)

with ``work = sigma D - int D dsigma`` and ``stored = sigma D / 2`` from the interpolant of the
load's conjugate displacement ``D`` (the crack volume ``Delta V`` under the far field; under a face
load the work of the load over its factor, docs/loads.md (L14)-(L16)), the right-hand side from the
equation of motion and the ``G`` interpolant: two independent routes.  The curvature model stores no energy, and under
the far field the Steigmann-Ogden faces carry a second load (S10), so there the left-hand side is
``released`` (``int 2 F v dt``) and ``stored`` is NaN.
"""

from __future__ import annotations

import math

import numpy as np

from ...physics.combined_tips import parts_intensity_ratio
from ...physics.criteria import not_a_number
from .events import TipEvents
from .state import DynState


class Rows:
    """The rows of one dynamic run; ``sim`` is its :class:`~propagate.drivers.dynamic.DynamicSimulation`."""

    def __init__(self, sim, events: TipEvents):
        self.sim, self.events = sim, events
        self.inaccurate = False          # an inaccurate event was recorded (once per run)
        self.start_judged = False        # the start was judged at the first output with a load
        self.faces_judged = False        # load parts: an interpenetration of the summed faces was recorded
        self.state = None                # the last row's tip state

    def budget(self, st: DynState, ts, sigma: float) -> dict:
        """The energy budget (D11)-(D13) at ``st`` and its error estimate."""
        sim = self.sim
        sc, mo = sim.scene, sim.motion
        work, stored, work_err = sim.drive.energies(ts, sigma, st.t, st.q)
        surface = 2.0 * mo.resistance * (st.a - sc.a0)
        kinetic = mo.tip_mass * st.v * st.v
        spent = surface + kinetic + st.kinetic_surface + st.radiated + st.dissipated
        supplied = work - stored if sim.stores_energy else st.released
        # the driving force's relative error (G's where the model stores energy; (5.25)'s otherwise,
        # where the compliance G is not the driving force, or not derived under a face load)
        rel_g = sim.criterion.relative_error(ts, sigma)
        err = (10.0 * sim.dyn.rtol * ((abs(work) if math.isfinite(work) else 0.0) + abs(supplied) + spent)
               + abs(st.released) * rel_g + work_err)
        return {"work": work, "stored": stored, "surface_energy": surface, "kinetic_energy": kinetic,
                "budget_residual": supplied - spent, "budget_error": err}

    def row(self, st: DynState) -> tuple[dict, dict]:
        """The output row at ``st`` and its profiles."""
        sim = self.sim
        crit, mo, drive = sim.criterion, sim.motion, sim.drive
        ts, sigma, prof, s = drive.row_state(st.a, st.t)
        load = drive.factor(st.t)
        f = crit.driving_force(ts, sigma)
        if mo.massless:
            st.v = mo.speed(f) if st.moving else 0.0
        budget = self.budget(st, ts, sigma)
        total = 0.5 * st.dissipated          # per tip, the (5.10) dissipation: never decreases
        row = {
            "step": st.row, "load_index": st.row, "load": load, "half_length": st.a, "advances": 0,
            "tip_stress": crit.tip_stress(ts, sigma), "critical_load": drive.critical(ts, st.t),
            "driving_force": f, "dissipation": total - st.total, "dissipation_total": total,
            "dissipation_body_total": 2.0 * total, "tip_energy_flux": crit.energy_flux(ts, sigma),
            "energy_release_rate": crit.release_rate(ts, sigma), "tip_strain": crit.tip_strain(ts, sigma),
            "stress_intensity_ratio": self.intensity_ratio(ts, load),
            "tip_curvature": s * ts.kappa1 / st.a, "grew": int(st.moving), "admissible": int(ts.admissible),
            "relative_error_estimate": crit.relative_error(ts, sigma), "condition_number": ts.condition_number,
            "resolution": ts.resolution, "ended": int(st.done),
            "time": st.t, "speed": st.v, "moving": int(st.moving), "complementary_work": st.q,
            "released": st.released, "radiated": st.radiated, "kinetic_surface": st.kinetic_surface,
            "dissipated": st.dissipated, "next_step": st.h, "load_rate": drive.load_rate(st.t),
            "speed_ratio": st.v / sim.speeds.c_R, "work": budget["work"], "stored": budget["stored"],
            "surface_energy": budget["surface_energy"], "kinetic_energy": budget["kinetic_energy"],
            "dissipation_rate": 2.0 * mo.dissipation(st.v), "budget_residual": budget["budget_residual"],
            "budget_error": budget["budget_error"],
        }
        self.state = ts
        return row, self.profile(st, prof, s)

    def intensity_ratio(self, ts, load: float) -> float:
        """``K / (load sqrt(pi a))``; under load parts against the lead factor (NaN where it is 0)."""
        if not self.sim.drive.parts:
            return self.sim.criterion.intensity_ratio(ts)
        return parts_intensity_ratio(ts, load, self.sim.scene.E)

    def profile(self, st: DynState, prof: dict, s: float) -> dict:
        """The faces and the stress ahead at ``st`` from the profiles ``prof`` at the factor ``s``
        (``sigma / E`` times unit-load profiles, or summed profiles and 1)."""
        sim = self.sim
        a = st.a
        return {"opening": a * s * prof["u2"], "face_x1": a * (sim.x + s * prof["u1"]),
                "stress_ahead": s * sim.scene.E * prof["ahead"],
                "curvature": s * prof["curv"] / a if s else np.zeros_like(prof["curv"])}

    def admissibility(self, st: DynState, row: dict) -> None:
        """Admissibility events of a row: an inadmissible start, a static error estimate above
        ``tol`` (also when the interpolants did not converge), once each."""
        sim = self.sim
        sc = sim.scene
        problems = []
        drive = sim.drive
        loaded = bool(np.any(drive.history(st.t) != 0.0)) if drive.parts else sim.load(st.t) > 0.0
        if not self.start_judged and loaded:
            # the start is judged at the first output with a load (a zero load opens nothing)
            self.start_judged = True
            for a, kind, msg in sim.barriers:
                if a <= sc.a0 and kind == "interpenetration":
                    msg = sim.interp.tip_state(sc.a0).inadmissibility(sim.load(st.t), sc.E) or msg
                if a <= sc.a0:
                    problems.append((kind, msg))
        if drive.parts and loaded and not self.state.admissible and not self.faces_judged:
            # under load parts the faces are judged on the summed opening of each row (D15)
            self.faces_judged = True
            problems.append(("interpenetration", self.state.inadmissibility(sc.E, sc.E, shown=row["load"])))
        if st.row == 0 and not all(it.converged for it in sim.interps):
            problems.append(("inaccurate", ("the tip-state interpolants did not reach "
                             f"dynamics.interpolation_tol = {sim.dyn.interpolation_tol:g}")))
        nan = not_a_number({"critical load": row["critical_load"], "driving force": row["driving_force"],
                            "error estimate": row["relative_error_estimate"]})
        if nan:
            problems.append(("inaccurate", nan))
        elif sc.tol is not None and not row["relative_error_estimate"] <= sc.tol and not self.inaccurate:
            self.inaccurate = True
            problems.append(("inaccurate", (f"relative error estimate {row['relative_error_estimate']:.2e} of the "
                             f"criterion's quantity is above tol {sc.tol:g}")))
        for kind, msg in problems:
            self.events.emit(st, kind, st.t, st.a, msg)
        if problems and (sc.on_inadmissible == "stop" or nan):
            sim.stopped_by_admissibility = True
            st.done = True
            row["ended"] = 1
