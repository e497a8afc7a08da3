"""The solution of the body-force model of Section 3.5 ((3.108)-(3.110)): named fields and tip quantities
with their accuracy, its field in the plane and J (:mod:`quasistatic.gapfield`, docs/planefield.md
(F19)-(F23)); the model is :mod:`quasistatic.models.bodyforce`, its discretisations
:mod:`quasistatic.methods.bodyforce`."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .models import MODELS
from .models.lefm import irwin_flux
from .solution import Solution


@dataclass
class BodyForceSolution(Solution):
    """A solution of (3.108)-(3.110), with the mutual body force of Section 3.5.

    The profile, slope, tip slope and curvature, ``b0`` and the tip stress are those of the
    representation, as for :class:`Solution`; for ``lefm`` the stress intensity comes from the
    strength of the square-root term (:class:`quasistatic.methods.bodyforce.SingularSeries`).  The local
    tip flux is Irwin's ``(1 - nu^2) K^2`` for ``lefm`` (the body force is bounded at the tip) and
    as for :class:`Solution` otherwise.  Not derived with a body force (``NotImplementedError``):
    the compliance energy release rate, the stress ahead of the tip, the face strain, the
    residual.
    """

    body_force: object = None

    @property
    def error_estimate(self) -> float:
        key = MODELS[self.model].primary or "stress_intensity_ratio"
        return float(self.error_estimates.get(key, 0.0))

    @property
    def stress_intensity_ratio(self) -> float:
        """``K_I / (sigma sqrt(pi a))``: 1 without the body force (``lefm`` only)."""
        return float(self.tip_values.get("stress_intensity_ratio", math.nan))

    @property
    def stress_intensity(self) -> float:
        if self.model == "lefm":
            return float(self.params.sigma * np.sqrt(np.pi) * self.stress_intensity_ratio)
        return super().stress_intensity

    @property
    def tip_energy_flux(self) -> float:
        if self.model == "lefm":
            return irwin_flux(self.params.nu, self.stress_intensity)
        return MODELS[self.model].tip_flux(self.params, self.sign, {"tip_slope": self.tip_slope, "b0": self.b0})

    def resolve(self, resolution: int | None = None, **changes) -> Solution:
        """As :meth:`Solution.resolve`, with the same body force."""
        kw = self._model_parameters(changes)
        if self.model == "constant":
            kw["formulation"] = "consistent"
        return self.solver(self.model, method=self.method, terms=resolution or self.resolution,
                           body_force=self.body_force, **kw)

    @property
    def crack_volume(self) -> float:
        return float(self.tip_values["crack_volume"])

    def _not_derived(self, what: str):
        raise NotImplementedError(f"{what} is not derived for the body-force model (Section 3.5): the "
                                  "maps (3.32)-(3.34) would need the body force's own contribution")

    @property
    def energy_release_rate(self) -> float:
        self._not_derived("the compliance energy release rate")

    def stress_ahead(self, x) -> np.ndarray:
        self._not_derived("the stress ahead of the tip")

    @cached_property
    def _field_source(self) -> tuple:
        """This solution and the potentials of its cracked body's part (:func:`quasistatic.gapfield.face_potentials`)."""
        from .gapfield import face_potentials
        return self, face_potentials(self.model, self.params, self.sign)

    def field(self, x, y, estimate: bool = True):
        """Displacement and stress anywhere in the plane (:mod:`quasistatic.gapfield`, docs/planefield.md
        (F19)-(F22)): the cracked body's part from this solution's representation, exact for it, plus
        the body force's Lame fields summed over the crack.  Parameters and result as
        :meth:`Solution.field`; the far field is uniaxial, ``sigma22 = sigma``.  With ``estimate`` the
        error estimate is the tip quantities' estimate (:func:`quasistatic.numerics.estimates.pointwise`,
        the method's order) at each point, from the fields of the solutions at half and a quarter of the
        resolution, their body-force sums on half and a quarter of the quadrature's panels (which covers
        the sum's quadrature error too).

        Raises
        ------
        NotImplementedError
            For a body force given only on the crack line (:func:`quasistatic.models.bodyforce.rank_one`).
        """
        from . import planefield
        from .gapfield import body_force_field, field_panels
        from .numerics.estimates import pointwise
        panels = field_panels(self)
        out = body_force_field(x, y, self, self.representation, panels)
        if not estimate:
            return planefield.with_error(out, None)
        coarse, coarser = (body_force_field(x, y, self, sol.representation, max(panels // k, 1))
                           for sol, k in ((self._field_coarser, 2), (self._field_coarsest, 4)))
        order = self.discretisation.order
        return out._replace(u_error=pointwise(out.u, coarse.u, coarser.u, order).max(axis=-1),
                            sigma_error=pointwise(out.sigma, coarse.sigma, coarser.sigma, order).max(axis=(-2, -1)),
                            notes=planefield.point_notes(out.x, out.y))

    @cached_property
    def _field_coarsest(self) -> Solution:
        """The solution at half the resolution of :attr:`_field_coarser` (the field's third level)."""
        return self.resolve(max(self._field_coarser.representation.resolution // 2, 1))

    def j_integral(self, radius: float, points: int = 800, estimate: bool = True) -> dict:
        """Rice's J on the circle of ``radius`` about the tip with the body force (:func:`quasistatic.gapfield.j_parts`,
        docs/planefield.md (F23)): ``{"bulk", "faces", "body", "total"}``, ``total = bulk + faces - body`` with
        ``body = int b . u,1 dA`` over the disc, the same on every circle and the tip's flux
        (:attr:`tip_energy_flux`); with ``estimate`` the ``error`` of ``total``: its difference at half the
        resolution, half the quadrature's panels and half the disc's points."""
        from . import planefield
        from .gapfield import DISC_ORDER, field_panels, j_parts
        planefield.check_contour(None, radius)
        panels = field_panels(self)
        out = j_parts(self, self.representation, panels, radius, points)
        if estimate:
            coarse = j_parts(self, self._field_coarser.representation, max(panels // 2, 1), radius, points,
                             disc=DISC_ORDER // 2)
            out["error"] = abs(out["total"] - coarse["total"])
        return out

    def face_strain(self, x) -> np.ndarray:
        self._not_derived("the face strain u1,1")

    def face_traction(self, x):
        self._not_derived("the face traction")

    @cached_property
    def residual(self) -> float:
        self._not_derived("the QUADPACK residual")

    def summary(self, residual: bool = False) -> dict:
        p = self.params
        return {
            "model": self.model, "formulation": self.formulation, "method": self.method,
            "body_force": self.body_force.description, "resolution": self.resolution,
            "nu": p.nu, "sigma": p.sigma, "gamma0": p.gamma0, "gamma1": p.gamma1,
            "tip_slope": self.tip_slope, "tip_curvature": self.tip_curvature,
            "tip_stress": self.tip_stress, "opening_center": self.opening_center,
            "min_opening": self.min_opening, "error_estimate": self.error_estimate,
            "condition_number": self.condition_number, "elapsed_s": self.elapsed_s,
            "warnings": list(self.warnings), "admissible": self.admissible, "b0": self.b0,
            "stress_intensity": self.stress_intensity, "tip_energy_flux": self.tip_energy_flux,
            "crack_volume": self.crack_volume,
        }
