"""The result of a static solve: named fields, tip quantities and their accuracy."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property, lru_cache
from typing import NamedTuple

import numpy as np

from . import fields
from .models import MODELS
from .models.lefm import irwin_flux
from .models.parameters import Parameters

SQRT_2PI = float(np.sqrt(2.0 * np.pi))


@lru_cache(maxsize=8)
def _gauss_legendre(n: int) -> tuple[np.ndarray, np.ndarray]:
    return np.polynomial.legendre.leggauss(n)


CLOSING = "closing load (sigma < 0): the faces of the linear solution interpenetrate"


def profile(opening) -> tuple[np.ndarray, np.ndarray]:
    """``(x, u2)`` on 399 interior tip-clustered points: where admissibility is judged."""
    x = fields.reference_grid(401)[1:-1]
    return x, opening(x)


def interpenetration(x: np.ndarray, u2: np.ndarray, sigma: float) -> str:
    """Why an opening profile under a tensile load is not physical (``u2 < 0``), or ``""``."""
    scale = max(float(np.abs(u2).max()), 1e-300)
    if sigma > 0 and u2.min() < -1e-9 * scale:
        where = float(x[np.argmin(u2)])
        return (f"faces interpenetrate: u2 = {u2.min():.3e} < 0 at x = {where:+.4f} "
                f"(min_opening; linearised contact is violated)")
    return ""


class SolutionWarning(UserWarning):
    """A solution that is not to be trusted as it stands: near-singular operator (Theorem 2) or
    a closing load.  Raised by :func:`quasistatic.solve` besides the ``warnings`` list."""


class Faces(NamedTuple):
    """Current-configuration faces on the reference points, scaled by ``a`` (3.3)."""

    X1: np.ndarray
    x1: np.ndarray
    x2_upper: np.ndarray
    x2_lower: np.ndarray


class FaceTraction(NamedTuple):
    """Face tractions on the upper face, units of ``E``: (3.35)/(3.60)."""

    sigma12: np.ndarray
    sigma22: np.ndarray


@dataclass(repr=False)
class Solution:
    """A solution of the static problem at a fixed crack, like scipy's ``OdeResult``.

    All values are scaled (2.7): lengths by the half-length ``a``, stresses by
    ``E``.  Callables take reference abscissae ``x`` (``|x| <= 1`` on the faces).

    Attributes
    ----------
    model, formulation, method : str
        What was solved and how (``method`` is the one ``auto`` picked).
    resolution : int
        Unknowns of the discretisation (``terms`` or ``nodes``; 0 for closed forms).
    params : Parameters
        ``nu, sigma, gamma0, gamma1``.
    error_estimate : float
        A-posteriori estimate of the absolute error of the primary tip quantity
        (``tip_curvature`` for ``curvature``, ``tip_slope`` for ``constant``) from the
        resolutions ``R/4, R/2, R`` (:func:`quasistatic.numerics.estimates.estimates`);
        ``error_estimates`` holds one per tip quantity.
    condition_number : float
        1-norm condition number of the discrete system.
    warnings : list of str
        Everything a user must know before trusting the numbers: the solver's
        notes plus, computed on first access, the admissibility verdict.
    choices : list of str
        What the solver chose and why (``auto``'s method): information, not warnings.
    residual_points : tuple
        Where :attr:`residual` checks the equation (no collocation points of the method); empty: the
        points the method names (:meth:`quasistatic.methods.Method.residual_points`).
    discretisation : quasistatic.methods.Method
        The method's row of :data:`quasistatic.methods.METHODS` that solved (its order of
        convergence, resolutions, conditioning).
    solver : callable
        The driver that made this solution (:func:`quasistatic.solve`), which :meth:`resolve`
        calls again.
    """

    model: str
    formulation: str
    method: str
    params: Parameters
    representation: object
    condition_number: float = 1.0
    error_estimates: dict = field(default_factory=dict)
    tip_values: dict = field(default_factory=dict)
    notes: list = field(default_factory=list)
    near_singular: bool = False
    choices: list = field(default_factory=list)
    elapsed_s: float = 0.0
    residual_points: tuple = ()
    discretisation: object = field(default=None, repr=False, compare=False)
    solver: Callable | None = field(default=None, repr=False, compare=False)

    # ----------------------------------------------------------------- basics
    @property
    def warnings(self) -> list:
        reason = self.admissibility_reason
        return list(self.notes) + ([reason] if reason and reason not in self.notes else [])

    @property
    def sign(self) -> float:
        return 1.0 if self.formulation == "printed" else -1.0

    @property
    def resolution(self) -> int:
        return int(self.representation.resolution)

    @property
    def error_estimate(self) -> float:
        key = MODELS[self.model].primary
        return float(self.error_estimates.get(key, 0.0)) if key else 0.0

    def resolve(self, resolution: int | None = None, **changes) -> Solution:
        """The same problem (model, formulation, method) solved again at a fixed ``resolution``
        (default: this one) with parameters ``changes`` (``nu``, ``sigma``, ``gamma0``, ``gamma1``)."""
        kw = self._model_parameters(changes)
        if self.model == "lefm":
            return self.solver("lefm", **kw)
        key = "nodes" if self.method == "spline" else "terms"
        return self.solver(self.model, method=self.method, **{key: resolution or self.resolution}, **kw)

    def _model_parameters(self, changes: dict) -> dict:
        """The keyword arguments of :func:`quasistatic.solve` for this model's parameters with
        ``changes``: ``gamma1`` for the curvature model only (with its formulation), ``gamma0`` for
        every model but LEFM."""
        kw = dict(self.params.as_dict(), **changes)
        if self.model != "curvature":
            kw.pop("gamma1")
        if self.model == "lefm":
            kw.pop("gamma0")
        elif self.model == "curvature":
            kw["formulation"] = self.formulation
        return kw

    # ----------------------------------------------------------------- fields
    def slope(self, x) -> np.ndarray:
        """``phi(x) = u2,1(x, 0)``."""
        return self.representation.slope(x)

    def curvature(self, x) -> np.ndarray:
        """``u2,11(x, 0) = phi'(x)``."""
        return self.representation.curvature(x)

    def opening(self, x) -> np.ndarray:
        """``u2(x, 0)`` on the upper face (``u2(+-1) = 0``); 0 on the bonded line ``|x| >= 1``
        ahead of the tips (the faces end there)."""
        x = np.asarray(x, dtype=float)
        inside = np.abs(x) < 1.0
        out = np.zeros(x.shape)
        if np.any(inside):
            out[inside] = fields.opening(self.representation, x[inside])
        return out

    def face_traction(self, x) -> FaceTraction:
        """``(sigma12, sigma22)`` on the upper face, (3.35)/(3.60)."""
        return FaceTraction(*fields.face_traction(self.model, self.params, self.sign, self.representation, x))

    def stress_ahead(self, x) -> np.ndarray:
        """``sigma22(x, 0)`` for ``|x| > 1`` with the far field added back (3.34), (3.36); for an hp
        representation of the constant model the exact Cauchy integral ``sigma + Re Z(x)`` of
        :mod:`quasistatic.planefield` (the angle quadrature of :func:`quasistatic.fields.hilbert_outside`
        is off by about 1e-7 relative there: the tip's ``phi'`` is log-singular)."""
        if self.model == "constant" and hasattr(self.representation, "c_tip"):
            return self._line_stress(x) + self.params.sigma
        return fields.stress_ahead(self.model, self.params, self.sign, self.representation, x)

    def _line_stress(self, x) -> np.ndarray:
        """``Re Z(x)`` ahead of the tips (the cracked body's ``sigma22``), hp representations only."""
        from .planefield import hp_potentials
        x = np.asarray(x, dtype=float)
        if np.any(np.abs(x) <= 1.0):
            raise ValueError("stress_ahead is defined on the line ahead of the tips, |x| > 1")
        return hp_potentials(self.representation, self.params.zeta1, x.astype(complex))[0].real.reshape(x.shape)

    def face_strain(self, x) -> np.ndarray:
        """``u1,1`` on the faces including the far field (3.33), (3.37)."""
        return fields.face_strain(self.model, self.params, self.sign, self.representation, x)

    def faces(self, n: int = 201) -> Faces:
        """Current faces ``(X1, x1, x2_upper, x2_lower)`` on ``n`` reference points (3.3)."""
        return Faces(*fields.faces(self.model, self.params, self.sign, self.representation, n))

    def plot(self, points: int = 401):
        """A matplotlib figure of the solution (issue 30): the opening ``u2 / a``, the face tractions
        ``sigma22 / E`` (and ``sigma12 / E`` where the faces carry shear), and ``sigma22 / E`` ahead of
        the tip against the distance ``(x - a) / a`` (log axis), titled with the model, method,
        resolution and error estimate.  Not saved: ``fig.savefig(...)``."""
        import matplotlib.pyplot as plt
        fig, (left, mid, right) = plt.subplots(1, 3, figsize=(11, 3.4), constrained_layout=True)
        x = np.cos(np.linspace(np.pi, 0.0, points))[1:-1]
        left.plot(x, self.opening(x), "k")
        left.set_xlabel("x / a")
        left.set_ylabel("opening u2 / a (upper face)")
        if self.model != "lefm":
            tr = self.face_traction(x)
            mid.plot(x, tr.sigma22, label="sigma22 / E")
            if MODELS[self.model].shear_faces:
                mid.plot(x, tr.sigma12, label="sigma12 / E")
                mid.set_yscale("symlog", linthresh=max(float(np.percentile(np.abs(tr.sigma22), 90)), 1e-12))
            mid.legend(frameon=False, fontsize=8)
        else:
            mid.axhline(0.0, color="k")
            mid.text(0.5, 0.55, "traction-free faces (LEFM)", transform=mid.transAxes, ha="center", fontsize=8)
        mid.set_xlabel("x / a")
        mid.set_ylabel("face traction / E")
        r = np.geomspace(1e-4, 10.0, 120)
        right.loglog(r, np.abs(self.stress_ahead(1.0 + r)), "k", label="|sigma22| / E")
        right.set_xlabel("distance ahead of the tip, (x - a) / a")
        right.set_ylabel("|sigma22| / E ahead")
        key = MODELS[self.model].primary
        what = (f", error estimate of {key} {self.error_estimate:.1e}" if key and self.resolution else " (closed form)")
        fig.suptitle(f"{self.model}" + (f" ({self.formulation})" if self.model == "curvature" else "")
                     + f": {self.method}, resolution {self.resolution}{what}", fontsize=9)
        plt.close(fig)                 # kept by the caller, not by pyplot's list of open figures
        return fig

    def field(self, x, y, estimate: bool = True):
        """Displacement and stress anywhere in the plane (issue 28, :mod:`quasistatic.planefield`).

        Parameters
        ----------
        x, y : array_like
            Points in the reference configuration, scaled by ``a`` (broadcast together).  A point on
            a face (``y = 0``, ``|x| < 1``) gives the upper face's limit; a tip gives NaN; both are
            said in the result's ``notes``.
        estimate : bool
            Also estimate the field's error: the difference from the same field at the method's
            next coarser resolution (one more solve).

        Returns
        -------
        quasistatic.planefield.PlaneField
            ``u`` shape ``S + (2,)`` (units of ``a``), ``sigma`` shape ``S + (2, 2)`` (units of
            ``E``), ``deformed`` (the current positions), and, with ``estimate``, ``u_error`` and
            ``sigma_error`` (largest absolute error estimate per point).  The far field is uniaxial,
            ``sigma22 = sigma``, ``sigma11 = sigma12 = 0``, and the body at infinity is stretched by
            it; under a face load there is none.  Models ``lefm`` (closed form), ``constant`` (from
            its hp representation; another method's solution is solved again by hp at the same
            tolerance) and ``curvature`` (from the weighted Chebyshev series, exact for it, with the
            faces' shear as a second potential, docs/planefield.md (F10)-(F14); an hp or spline
            solution is solved again by ``galerkin`` at the same tolerance).
        """
        from . import planefield
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        far = self.params.sigma if getattr(self, "load", None) is None else 0.0
        if self.model == "lefm":
            out = planefield.field_from_potentials(
                x, y, planefield.griffith_potentials(self.params.sigma, planefield.points(x, y)), self.params.nu, far)
            return planefield.with_error(out, None)
        sol, potentials = self._field_source
        coarser = self._field_coarser.representation if estimate else None
        return planefield.represented_field(x, y, potentials, sol.representation, coarser, self.params.nu, far)

    @cached_property
    def _field_source(self) -> tuple:
        """The solution whose representation the field is taken from, and its potentials
        ``(rep, z) -> (Z, Z', W[, Phi, Phi', phi])`` (:mod:`quasistatic.planefield`); solved again
        (hp, or the series) once per solution, however many fields and contours are asked of it."""
        from . import planefield
        p = self.params
        if self.model == "constant":
            sol = self if self.method == "hp" else self._as_hp()
            return sol, lambda rep, z: planefield.hp_potentials(rep, p.zeta1, z)
        if self.model == "curvature":
            sol = self if self.method in ("spectral", "galerkin") else self._as_series()
            shear = self.sign * p.gamma1
            return sol, lambda rep, z: planefield.curvature_series_potentials(rep, p.zeta1, shear, p.nu, z)
        raise NotImplementedError(f"the plane field of model {self.model!r} is not derived")

    @cached_property
    def _field_coarser(self) -> Solution:
        """The field's source solved at the resolution of the estimate (once per solution): the hp
        degree less 4 (exponential convergence), half the terms of a weighted series (algebraic,
        ``K^-2`` for ``b0``)."""
        sol = self._field_source[0]
        res = sol.representation.resolution
        return sol.resolve(max(res - 4, 2) if sol.method == "hp" else max(res // 2, 4))

    def j_integral(self, radius: float, points: int = 800, estimate: bool = True) -> dict:
        """Rice's J on the circle of ``radius`` (units of ``a``) about the tip ``x = 1``, from the
        field (:func:`quasistatic.planefield.contour_j`), and the faces' part (docs/planefield.md, (F8), (F15)).

        Path independence in the bulk, with the faces' tractions between the contour and the tip,
        gives ``J_bulk(r) + 2 int_{1-r}^{1} (sigma12 u1,1 + sigma22 u2,1) dx = F``, the bulk flux into
        the tip (:attr:`tip_energy_flux`).  ``faces`` is that integral plus the faces' own flux into
        the tip, so ``total = bulk + faces`` is independent of ``r`` and equals ``G`` where the
        model stores energy:

        * LEFM: free faces, ``J = G``;
        * constant: ``faces = gamma0 phi(1 - r)^2`` (the strings' work ``(gamma0/2) d(phi^2)`` per
          face, and their flux ``gamma0 phi(1)^2``), ``total = G`` (E3);
        * curvature: ``faces = gamma0 phi(1 - r)^2 + 2 s gamma1 int_{1-r}^{1} phi'' u1,1 dx``
          (``u1,1`` from the field, Gauss-Legendre in ``v``, ``x = 1 - r v^2``), ``total = F`` (E8)
          of the representation's own ``b0``.

        Returns ``{"bulk", "faces", "total"}`` in units of ``E a``, and with ``estimate`` the
        ``error`` of ``total``: its difference from the same J at the coarser resolution of
        :meth:`field`'s estimate (0 for LEFM's closed form).
        """
        from . import planefield
        load = getattr(self, "load", None)
        far = self.params.sigma if load is None else 0.0
        planefield.check_contour(load, radius)
        if self.model == "lefm":
            bulk = planefield.contour_j(lambda z: planefield.griffith_potentials(self.params.sigma, z),
                                        self.params.nu, far, radius, points)
            return {"bulk": bulk, "faces": 0.0, "total": bulk} | ({"error": 0.0} if estimate else {})
        sol, potentials = self._field_source

        def parts(s) -> tuple[float, float]:
            at = lambda z: potentials(s.representation, z)
            bulk = planefield.contour_j(at, self.params.nu, far, radius, points)
            faces = self.params.gamma0 * float(s.slope(np.array(1.0 - radius))) ** 2
            if self.model == "curvature":
                faces += planefield.face_shear_work(at, s.representation.shear, self.sign * self.params.gamma1,
                                                    self.params.nu, far, radius)
            return bulk, faces
        bulk, faces = parts(sol)
        out = {"bulk": bulk, "faces": faces, "total": bulk + faces}
        if estimate:
            out["error"] = abs(out["total"] - sum(parts(self._field_coarser)))
        return out

    def _as_series(self) -> Solution:
        """The curvature problem solved by the weighted Chebyshev series (``galerkin``) at this
        solution's tolerance (its estimate), for the field."""
        p = self.params
        tol = max(self.error_estimate / max(abs(self.tip_curvature), 1e-300), 1e-12)
        return self.solver(self.model, nu=p.nu, sigma=p.sigma, gamma0=p.gamma0, gamma1=p.gamma1,
                           formulation=self.formulation, method="galerkin", tol=min(tol, 1e-6))

    def _as_hp(self) -> Solution:
        """The same problem solved by hp collocation at this solution's tolerance (its estimate)."""
        tol = max(self.error_estimate / max(abs(self.tip_slope), 1e-300), 1e-12)
        return self.solver(self.model, nu=self.params.nu, sigma=self.params.sigma, gamma0=self.params.gamma0,
                           method="hp", tol=min(tol, 1e-6))

    def __repr__(self) -> str:
        q = "tip_curvature" if self.model == "curvature" else ("tip_slope" if self.model == "constant" else "tip_stress")
        return (f"Solution(model={self.model!r}, formulation={self.formulation!r}, method={self.method!r}, "
                f"resolution={self.resolution}, {q}={getattr(self, q):.10g}, "
                f"error_estimate={self.error_estimate:.2e}, condition_number={self.condition_number:.3g}, "
                f"near_singular={self.near_singular})")

    # ---------------------------------------------------------- tip quantities
    @property
    def tip_face_strain(self) -> float:
        """``u1,1`` at the tip from the face side, (3.33) + (3.37); the value whose error
        is ``error_estimates["tip_face_strain"]`` for ``curvature``."""
        if "tip_face_strain" in self.tip_values:
            return self.tip_values["tip_face_strain"]
        return float(self.face_strain(np.array(1.0)))

    @property
    def tip_slope(self) -> float:
        """``phi(1)``: 0 for ``curvature`` by (3.63), finite for ``constant``, infinite for LEFM."""
        return float(self.representation.tip_slope)

    @property
    def tip_curvature(self) -> float:
        """``phi'(1) = u2,11(1, 0)``; infinite for ``constant`` (log singularity) and LEFM."""
        return float(self.representation.tip_curvature)

    @property
    def tip_stress(self) -> float:
        """``sigma22(1, 0)`` from the face side, (6.5), units of ``E``; ``inf`` where singular."""
        if self.model == "curvature":
            return float(-self.params.gamma0 * self.tip_curvature)
        if self.params.sigma == 0.0:
            return 0.0
        return float(np.copysign(np.inf, self.params.sigma))

    @property
    def tip_stress_reason(self) -> str:
        return {
            "lefm": "LEFM: the stress is square-root singular at the tip (6.1)",
            "constant": "constant surface tension: u2,11 and sigma22 are log-singular at the tip (3.35)",
        }.get(self.model, "")

    @property
    def b0(self) -> float:
        """Coefficient of ``phi'' ~ b0 (1 - x)^(-1/2)`` at ``x = 1`` (``curvature`` only).

        From the equation ((B0) in :mod:`quasistatic.methods.spectral`) where the representation
        has it and ``zeta2 >= 1e-3``; otherwise ``sum c_n / sqrt 2`` (second order).
        """
        if "b0" in self.tip_values:
            return self.tip_values["b0"]
        rep, p = self.representation, self.params
        if hasattr(rep, "b0_from_equation") and p.zeta2 >= 1e-3:
            return rep.b0_from_equation(p.sigma, p.gamma0, p.zeta2, p.gamma1, self.sign)
        return float(getattr(rep, "b0", 0.0))

    @property
    def shear_intensity(self) -> float:
        """``lim sqrt(2 pi r) sigma12`` behind the tip: ``sqrt(2 pi) s gamma1 b0`` (units ``E sqrt(a)``)."""
        if self.model != "curvature":
            return 0.0
        return SQRT_2PI * self.sign * self.params.gamma1 * self.b0

    @property
    def stress_intensity(self) -> float:
        """Mode-I intensity of the normal stress ahead of the tip, units ``E sqrt(a)``.

        ``K = lim sqrt(2 pi (x - 1)) sigma22(x, 0)``.  LEFM: ``sigma sqrt(pi)`` (6.2).
        ``curvature``: from (3.34) only ``zeta2 H[sigma12]`` is square-root singular and
        ``H[(1-r)^(-1/2)](x) ~ -1/sqrt(x - 1)``, so ``K = -zeta2 * shear_intensity``.
        ``constant``: 0 (the stress ahead is only log-singular).
        """
        if self.model == "lefm":
            return float(self.params.sigma * np.sqrt(np.pi))
        if self.model == "constant":
            return 0.0
        return float(-self.params.zeta2 * self.shear_intensity)

    @property
    def tip_energy_flux(self) -> float:
        """Energy flux into one tip, units ``E a`` (:mod:`quasistatic.energy`, docs/energy.md).

        LEFM: Irwin ``(1 - nu^2) K^2`` (6.4).  ``constant``: ``gamma0 phi(1)^2`` (E3), carried by
        the face strings (the bulk part vanishes).  ``curvature``: (E8),
        ``-pi (1+nu)(3-4nu) tau^2 / (2(1-nu))`` with ``tau = s gamma1 b0``: negative.
        Error estimate: ``error_estimates["tip_energy_flux"]``.
        """
        if self.model == "lefm":
            return irwin_flux(self.params.nu, self.stress_intensity)
        return float(self.tip_values["tip_energy_flux"])

    @property
    def crack_volume(self) -> float:
        """The crack's volume change ``Delta V = int [u2] dx`` (both faces), units ``a^2`` at the
        scaled load ``sigma`` (:func:`quasistatic.fields.crack_volume`, closed form); LEFM
        ``pi sigma / zeta1``.  Error estimate: ``error_estimates["crack_volume"]``."""
        if self.model == "lefm":
            return fields.crack_volume(self.representation)
        return float(self.tip_values["crack_volume"])

    @property
    def energy_release_rate(self) -> float:
        """Compliance energy release rate per tip at fixed load, ``(sigma/4) d Delta V / da`` (E1),
        units ``E a``.  The released energy only where the model stores energy (LEFM,
        ``constant``; see :func:`quasistatic.reciprocity.reciprocity`); for ``constant`` it equals
        ``gamma0 phi(1)^2`` (E3).  Error estimate: ``error_estimates["energy_release_rate"]``."""
        if self.model == "lefm":
            return irwin_flux(self.params.nu, self.stress_intensity)
        return float(self.tip_values["energy_release_rate"])

    def mean_stress_ahead(self, distance: float, points: int = 24,
                          coarser: Solution | None = None) -> tuple[float, float]:
        """Mean of ``sigma22`` over ``1 < x < 1 + distance`` ahead of the tip (far field included),
        and an estimate of its absolute error; ``distance`` in units of ``a``.

        The square-root (curvature) and log (constant) singularities are tamed by
        ``x = 1 + distance u^4`` and the integral taken by Gauss-Legendre in ``u`` with
        ``2 points`` nodes.  The error estimate is the change with ``points`` nodes plus the
        change at half the resolution (``coarser``, or :meth:`resolve`): the stress ahead converges
        more slowly than the tip quantities (the series of ``H[sigma12]`` there like ``K^-2``).
        LEFM: ``sigma sqrt(2 d + d^2) / d`` exactly.
        """
        d = float(distance)
        if not (math.isfinite(d) and d > 0.0):
            raise ValueError(f"distance must be a finite number > 0, got {distance!r}")
        if not 4 <= int(points) <= 32:
            raise ValueError(f"points must be in 4..32 (the nodes u^4 stay above rounding), got {points!r}")
        if self.model == "lefm":
            return float(self.params.sigma * math.sqrt(2.0 * d + d * d) / d), 0.0

        def mean(sol, n):
            gx, gw = _gauss_legendre(n)
            u = 0.5 * (gx + 1.0)
            return float(np.dot(0.5 * gw, sol.stress_ahead(1.0 + d * u**4) * 4.0 * u**3))

        fine = mean(self, 2 * points)
        r = self.resolution
        other = coarser if coarser is not None else self.resolve(r // 2 if r // 2 >= 4 else 2 * r)
        return fine, abs(fine - mean(self, points)) + abs(fine - mean(other, 2 * points))

    # ------------------------------------------------------------- diagnostics
    @cached_property
    def _profile(self) -> tuple[np.ndarray, np.ndarray]:
        return profile(self.opening)

    @property
    def opening_center(self) -> float:
        return float(self.opening(np.array(0.0)))

    @property
    def min_opening(self) -> float:
        """Smallest ``u2`` on the faces (interior grid of 399 tip-clustered points)."""
        return float(self._profile[1].min())

    @property
    def admissible(self) -> bool:
        return not self.admissibility_reason

    @property
    def admissibility_reason(self) -> str:
        """Why the solution is not physical, or ``""``."""
        reason = interpenetration(*self._profile, self.params.sigma)
        if reason:
            return reason
        if self.params.sigma > 0 and self.model == "curvature" and self.tip_curvature < 0:
            return ("faces interpenetrate at the tips: u2 ~ phi'(1) (1-x)^2 / 2 with "
                    f"phi'(1) = {self.tip_curvature:.3e} < 0")
        if self.params.sigma < 0:
            return CLOSING
        if self.near_singular:
            return "operator near-singular (Theorem 2): tip quantities are not reliable"
        return ""

    @cached_property
    def residual(self) -> float:
        """Max residual of the integro-differential equation at non-collocation points,
        by an independent quadrature (QUADPACK, :mod:`quasistatic.residual`)."""
        if self.model == "lefm":
            return 0.0
        from .residual import max_residual
        points = self.residual_points or (self.discretisation.residual_points(self.resolution)
                                          if self.discretisation is not None else ())
        return max_residual(self.model, self.params, self.sign, self.representation,
                            points, getattr(self, "_knots", ()))

    @cached_property
    def centre_load(self) -> float:
        """For ``spline``: ``P = int_{-h}^{h} R dx``, the concentrated centre load that the
        spline limit solves for (``h * R`` tends to a constant); 0 for other methods."""
        rep = self.representation
        if getattr(rep, "method", "") != "spline":
            return 0.0
        from .residual import residual_at
        gx, gw = np.polynomial.legendre.leggauss(4)
        pts = 0.5 * rep.h * (gx + 1.0)
        vals = [residual_at(self.model, self.params, self.sign, rep, float(p), self._knots)
                for p in pts]
        return float(2.0 * 0.5 * rep.h * np.dot(gw, vals))

    @property
    def _knots(self) -> tuple:
        rep = self.representation
        if getattr(rep, "method", "") != "spline":
            return ()
        k = np.arange(1, rep.nodes) * rep.h
        return tuple(np.concatenate([-k[::-1], [0.0], k]))

    def summary(self, residual: bool = False) -> dict:
        """The tip quantities and diagnostics as a plain dict (``propagate solve --json``); with
        ``residual`` also the QUADPACK residual (:attr:`residual`, about 0.5 s: computed only when
        asked for)."""
        p = self.params
        out = {
            "model": self.model, "formulation": self.formulation, "method": self.method,
            "resolution": self.resolution, "nu": p.nu, "sigma": p.sigma,
            "gamma0": p.gamma0, "gamma1": p.gamma1,
            "tip_slope": self.tip_slope, "tip_curvature": self.tip_curvature,
            "tip_stress": self.tip_stress, "opening_center": self.opening_center,
            "min_opening": self.min_opening, "error_estimate": self.error_estimate,
            "condition_number": self.condition_number,
            "elapsed_s": self.elapsed_s, "warnings": list(self.warnings), "choices": list(self.choices),
            "admissible": self.admissible, "b0": self.b0,
            "stress_intensity": self.stress_intensity, "tip_energy_flux": self.tip_energy_flux,
            "energy_release_rate": self.energy_release_rate,
            "tip_energy_flux_error": float(self.error_estimates.get("tip_energy_flux", 0.0)),
            "energy_release_rate_error": float(self.error_estimates.get("energy_release_rate", 0.0)),
        }
        if residual:
            out["residual"] = self.residual
        return out


@dataclass(repr=False)
class FaceLoadSolution(Solution):
    """A solution of the constant-tension model (3.41) under a face load fixed in the body
    (:mod:`quasistatic.loads`, issue 26; docs/loads_constant.md), in place of the far field.

    ``load`` is the pattern on the scaled crack (``a = 1``) and ``params.sigma`` its factor (a
    pressure over ``E``; a force over ``E a``).  There is no far field: the face traction is
    ``sigma22 = -sigma p(x) - gamma0 u2,11`` (C0), the stress ahead ``zeta1 H[phi]`` and the face
    strain ``-(1 + nu)(1 - 2 nu)(sigma p + gamma0 u2,11)`` (3.33) with the pressure in place of
    the far field.  The energy release rate per tip is ``gamma0 phi(1)^2`` (E3), which the tests
    check against the compliance ``G`` at fixed body loads, ``(1/4) dW/da`` with ``W`` the work
    of the face loads (docs/loads_constant.md, (C5)).
    """

    load: object = None

    def _pressure(self, x) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        if self.load.point_forces(1.0):
            return np.zeros(x.shape)
        return self.params.sigma * self.load.pressure(1.0, x)

    def resolve(self, resolution: int | None = None, **changes) -> Solution:
        """As :meth:`Solution.resolve`, under the same load."""
        kw = self._model_parameters(changes)
        return self.solver(self.model, method=self.method, terms=resolution or self.resolution,
                           load=self.load, **kw)

    @property
    def energy_release_rate(self) -> float:
        """Constant tension: ``gamma0 phi(1)^2`` (E3).  Curvature: NaN, not derived (the model stores
        no energy, docs/energy.md; its criterion is (5.25) with the tip flux)."""
        if self.model == "curvature":
            return math.nan
        return super().energy_release_rate

    @property
    def load_work(self) -> float:
        """The work of the face load on both faces, ``W / (E a^2)`` (docs/loads.md (L14)): ``2 P u2(b)``
        per force pair, or ``2 int p u2`` over the crack; the work conjugate of the load factor, with
        ``G = (1/4) dW/da`` at fixed body loads (C5).  Error estimate: ``error_estimates["load_work"]``."""
        return float(self.tip_values["load_work"])

    @property
    def tip_stress(self) -> float:
        """``sigma22(1, 0)`` from the face side.  Constant tension: ``-gamma0 u2,11``, log-infinite with
        the sign of the opening at the tip (``-phi(1)``), 0 where the tip does not open.  Curvature:
        (6.5) with the pressure at the tip, ``-sigma p(1) - gamma0 u2,11(1)``, finite (K0)."""
        if self.model == "curvature":
            return float(self.face_traction(np.array(1.0)).sigma22)
        slope = self.tip_slope
        return 0.0 if slope == 0.0 else math.copysign(math.inf, -slope)

    def face_traction(self, x) -> FaceTraction:
        """(C0), (K0): ``(s gamma1 u2,111, -sigma p(x) - gamma0 u2,11)`` on the upper face (point
        forces not included; no shear for constant tension)."""
        s12, s22 = fields.face_traction(self.model, self.params, self.sign, self.representation, x)
        return FaceTraction(s12, s22 - self._pressure(x))

    def stress_ahead(self, x) -> np.ndarray:
        """``sigma22(x, 0)`` for ``|x| > 1`` (3.34), no far field: ``zeta1 H[phi] = Re Z(x)``, and
        for the curvature model ``+ zeta2 H[sigma12]``."""
        if self.model == "curvature":
            return fields.stress_ahead(self.model, self.params, self.sign, self.representation, x) - self.params.sigma
        return self._line_stress(x)

    def face_strain(self, x) -> np.ndarray:
        """``u1,1`` on the faces (3.33), no far field: ``(1 + nu)(1 - 2 nu) sigma22`` of (C0), and for
        the curvature model ``- H[sigma12] / zeta1`` with ``H[sigma12]`` from the equation (K3)."""
        nu, prm = self.params.nu, self.params
        s22 = self.face_traction(x).sigma22
        out = (1.0 + nu) * (1.0 - 2.0 * nu) * s22
        if self.model == "curvature":
            shear = (s22 - prm.zeta1 * self.representation.hilbert_slope(np.asarray(x, dtype=float))) / prm.zeta2
            out = out - shear / prm.zeta1
        return out

    @cached_property
    def residual(self) -> float:
        """Max residual of (3.41) with the load on its right, by QUADPACK (:mod:`quasistatic.residual`)
        at points off the breakpoints."""
        from .methods.hpload import breakpoints
        from .residual import max_residual
        rep = self.representation
        if self.model == "curvature":
            # the load's breakpoints (psi's logarithms there); not the nodes next to the tip, where
            # psi's (1 - x)^(-1/2) overflows QUADPACK's breakpoint handling
            nodes = tuple(sorted({sign * x for x, _ in breakpoints(self.load) for sign in (-1.0, 1.0)}))
        else:
            nodes = tuple(np.concatenate([-(1.0 - rep.dist), 1.0 - rep.dist]))
        points = [x for x in (0.05, 0.33, 0.61, 0.87, 0.97) if np.min(np.abs(1.0 - rep.dist - x)) > 1e-3]
        return max_residual(self.model, self.params, self.sign, rep, points, nodes, load=self.load)

    def summary(self, residual: bool = False) -> dict:
        out = super().summary(residual)
        out["load"] = self.load.describe()
        return out
