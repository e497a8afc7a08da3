"""The solution of the Steigmann-Ogden crack: named fields and tip quantities with their accuracy
(docs/steigmann_ogden.md); the model is :mod:`quasistatic.models.steigmann_ogden`, the series
:mod:`quasistatic.methods.steigmann_series`."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from .fields import reference_grid
from .methods.steigmann_series import SteigmannOgdenSeries
from .models.steigmann_ogden import SurfaceParameters
from .solution import CLOSING, Faces, interpenetration, profile


@dataclass
class SteigmannOgdenSolution:
    """A solution of the Steigmann-Ogden crack, with its accuracy (like :class:`quasistatic.Solution`).

    ``tip_values`` and ``error_estimates`` hold the tip quantities at the finest resolution and
    their estimates from ``R/4, R/2, R``; the energy quantities are derived in docs/steigmann_ogden.md.
    """

    params: SurfaceParameters
    representation: SteigmannOgdenSeries
    condition_number: float
    tip_values: dict
    error_estimates: dict
    notes: list = field(default_factory=list)
    model: str = "steigmann-ogden"
    method: str = "spectral"

    @property
    def resolution(self) -> int:
        return self.representation.resolution

    @property
    def error_estimate(self) -> float:
        return float(self.error_estimates.get(self.primary, 0.0))

    @property
    def primary(self) -> str:
        return "tip_curvature" if self.params.bending > 0 else "tip_slope"

    def opening(self, x):
        return self.representation.opening(x)

    def slope(self, x):
        return self.representation.slope(x)

    def curvature(self, x):
        return self.representation.curvature(x)

    @property
    def tip_slope(self) -> float:
        return self.tip_values["tip_slope"]

    @property
    def tip_curvature(self) -> float:
        return self.tip_values["tip_curvature"]

    @property
    def tip_stress(self) -> float:
        """``sigma22`` on the faces at the tip, (S2); log-singular (infinite) without bending."""
        if not self.params.bending:
            return -self.params.gamma0 * self.tip_curvature
        return float(self.representation.normal_traction(1.0))

    @property
    def crack_volume(self) -> float:
        return self.tip_values["crack_volume"]

    @property
    def energy_release_rate(self) -> float:
        """Released energy per tip (S10): the compliance rate (E1) plus the work of the far-field
        stretch of the faces; units ``E a``."""
        return self.tip_values["energy_release_rate"]

    @property
    def tip_energy_flux(self) -> float:
        """Bulk flux into one tip from the ``r^-1/2`` shear field, (E8) with ``tau0``."""
        return self.tip_values["tip_energy_flux"]

    @property
    def surface_flux(self) -> float:
        """The faces' configurational flux into one tip (S11): ``chi phi'(1)^2 + gamma0 phi(1)^2``."""
        return self.tip_values["surface_flux"]

    @property
    def stress_intensity(self) -> float:
        """``K`` ahead of the tip from the shear term: ``-zeta2 sqrt(2 pi) tau0`` (as (E6))."""
        return float(-self.params.zeta2 * math.sqrt(2.0 * math.pi) * self.representation.shear_coefficient)

    near_singular: bool = False

    @property
    def tip_face_strain(self) -> float:
        """``u1,1`` at the tip: 0 by (S3) with ``C_s > 0``; else (S5) at the tip."""
        rep, p = self.representation, self.params
        if p.stretching:
            return 0.0
        return float(-p.m1 * (p.gamma0 * rep.curvature(1.0) - p.bending * rep.third(1.0)) - (1.0 - p.nu**2) * p.sigma)

    @property
    def b0(self) -> float:
        return 0.0

    def stress_ahead(self, x) -> np.ndarray:
        return self.representation.stress_ahead(x)

    def field(self, x, y, estimate: bool = True):
        """Displacement and stress anywhere in the plane, as :meth:`quasistatic.Solution.field`:
        the Westergaard part of the opening and the faces' shear ``sigma12 = -C_s w'`` as a second
        potential (:func:`quasistatic.planefield.steigmann_potentials`, docs/planefield.md (F13)),
        exact for the series; the estimate is the difference from the series at half the terms."""
        from . import planefield
        coarser = self._coarser if estimate else None
        return planefield.represented_field(x, y, lambda rep, z: planefield.steigmann_potentials(rep, self.params, z),
                                            self.representation, coarser, self.params.nu, self.params.sigma)

    @cached_property
    def _coarser(self) -> SteigmannOgdenSeries:
        """The series at half the terms (the field's and J's estimates; solved once per solution)."""
        from .methods.steigmann_series import solve_series
        return solve_series(self.params, max(self.resolution // 2, 4), method=self.method)[0]

    def j_integral(self, radius: float, points: int = 800, estimate: bool = True) -> dict:
        """Rice's J on the circle of ``radius`` about the tip, as :meth:`quasistatic.Solution.j_integral`.
        The faces' term (F15) is in closed form from the face fields at ``x = 1 - r``:
        ``2 int_{1-r}^{1} (sigma12 w + sigma22 phi) dx`` plus the surface flux ``S`` (S11) is
        ``-2 b(1 - r) = C_s w^2 + gamma0 phi^2 + chi phi'^2 - 2 chi phi phi''`` (``+ 2 chi phi''(1) phi(1)``,
        zero by (S3)), ``b`` the faces' configurational flux of (S11); so ``total = F + S = G`` (S10).
        With ``estimate``, ``error``: the difference of ``total`` from the series at half the terms."""
        from . import planefield
        planefield.check_contour(None, radius)
        bulk, faces = self._j_parts(self.representation, radius, points)
        out = {"bulk": bulk, "faces": faces, "total": bulk + faces}
        if estimate:
            out["error"] = abs(out["total"] - sum(self._j_parts(self._coarser, radius, points)))
        return out

    def _j_parts(self, rep, radius: float, points: int) -> tuple[float, float]:
        from numpy.polynomial import chebyshev as cheb

        from . import planefield
        p = self.params
        bulk = planefield.contour_j(lambda z: planefield.steigmann_potentials(rep, p, z), p.nu, p.sigma, radius, points)
        x = np.array([1.0 - radius, 1.0])
        phi, dphi = rep.slope(x), rep.curvature(x)
        ddphi = cheb.chebval(x, cheb.chebder(rep.a, 2))
        w = rep.face_strain(x[:1])[0] if p.stretching else 0.0
        faces = (p.stretching * w * w + p.gamma0 * phi[0] ** 2 + p.bending * dphi[0] ** 2
                 - 2.0 * p.bending * phi[0] * ddphi[0] + 2.0 * p.bending * ddphi[1] * phi[1])
        return float(bulk), float(faces)

    def faces(self, n: int = 201):
        """Current faces ``(X1, x1, x2_upper, x2_lower)`` on ``n`` tip-clustered points (3.3)."""
        big = reference_grid(n)
        rep = self.representation
        if self.params.stretching:
            u1 = rep.face_displacement(big)
        else:
            # u1 = int_0^x w by 64-point Gauss-Legendre on [0, x] (w is a polynomial here)
            g, w = np.polynomial.legendre.leggauss(64)
            pts = 0.5 * np.multiply.outer(big, g + 1.0)
            u1 = 0.5 * big * (self._strain(pts) @ w)
        u2 = self.opening(big)
        return Faces(big, big + u1, u2, -u2)

    def _strain(self, x):
        rep, p = self.representation, self.params
        if p.stretching:
            return rep.face_strain(x)
        return -p.m1 * (p.gamma0 * rep.curvature(x) - p.bending * rep.third(x)) - (1.0 - p.nu**2) * p.sigma

    @property
    def _profile(self):
        return profile(self.opening)

    @property
    def min_opening(self) -> float:
        return float(self._profile[1].min())

    @property
    def admissibility_reason(self) -> str:
        reason = interpenetration(*self._profile, self.params.sigma)
        return reason or (CLOSING if self.params.sigma < 0 else "")

    @property
    def admissible(self) -> bool:
        return not self.admissibility_reason

    @property
    def warnings(self) -> list:
        reason = self.admissibility_reason
        return list(self.notes) + ([reason] if reason else [])

    def summary(self) -> dict:
        p = self.params
        return {"model": self.model, "method": self.method, "resolution": self.resolution,
                "nu": p.nu, "sigma": p.sigma, "gamma0": p.gamma0, "stretching": p.stretching,
                "bending": p.bending, "tip_slope": self.tip_slope, "tip_curvature": self.tip_curvature,
                "tip_stress": self.tip_stress, "opening_center": float(self.opening(0.0)),
                "error_estimate": self.error_estimate, "condition_number": self.condition_number,
                "energy_release_rate": self.energy_release_rate, "tip_energy_flux": self.tip_energy_flux,
                "surface_flux": self.surface_flux, "stress_intensity": self.stress_intensity,
                "crack_volume": self.crack_volume, "warnings": self.warnings}


@dataclass
class SteigmannOgdenLoadSolution(SteigmannOgdenSolution):
    """A Steigmann-Ogden solution under a face load fixed in the body (docs/loads_steigmann.md), in
    place of the far field: ``load`` is the pattern on the scaled crack and ``params.sigma`` its factor
    (a pressure over ``E``; a force over ``E a``).  There is no far field.  The energy release rate is
    the tip's flux ``F + S`` (S11), which the tests check against the compliance ``(1/4) dW/da`` at
    fixed body loads (O5), ``W`` the work of the load (:attr:`load_work`)."""

    load: object = None

    @property
    def tip_stress(self) -> float:
        """``sigma22`` on the faces at the tip (O1): ``-sigma p(1) - gamma0 u2,11 + chi u2,1111``;
        log-infinite without bending (O7)."""
        return float(self.tip_values["tip_stress"])

    @property
    def energy_release_rate(self) -> float:
        """Released energy per tip, ``F + S`` (S11) (no far-field stretch of the faces: no far field);
        units ``E a``."""
        return self.tip_values["energy_release_rate"]

    @property
    def load_work(self) -> float:
        """The work of the face load on both faces, ``W / (E a^2)`` (docs/loads.md (L14)), with
        ``G = (1/4) dW/da`` at fixed body loads (O5).  Estimate: ``error_estimates["load_work"]``."""
        return float(self.tip_values["load_work"])

    @property
    def tip_face_strain(self) -> float:
        """``u1,1`` at the tip: 0 by (S3) with ``C_s > 0``; else ``(1 + nu)(1 - 2 nu) sigma22(1)`` (O1)."""
        return 0.0 if self.params.stretching else float(self.params.m1 * self.tip_stress)

    def field(self, x, y, estimate: bool = True):
        raise ValueError("the field in the plane is derived for the far field of the Steigmann-Ogden crack, not "
                         "under a face load (docs/loads_steigmann.md)")

    def j_integral(self, radius: float, points: int = 800, estimate: bool = True) -> dict:
        raise ValueError("J is derived for the far field of the Steigmann-Ogden crack; under a face load the "
                         "release rate is the tip flux F + S, checked against (1/4) dW/da (docs/loads_steigmann.md)")

    def face_u1(self, x) -> np.ndarray:
        """``u1`` of the faces (odd).  With ``C_s > 0`` the series' ``int_0^x w``; else (O1)
        integrated: ``(1 + nu)(1 - 2 nu) (-sigma Q - gamma0 phi + chi phi'')``, ``Q = int_0^x q``, less
        its limit at ``0+`` (a centre force's ``Q(0+) = chi phi''(0+) = P/2``); at a force ``b`` the
        steps of ``Q`` and of ``chi phi''`` cancel, so ``u1`` is continuous."""
        rep, p = self.representation, self.params
        x = np.asarray(x, float)
        if p.stretching:
            return rep.face_displacement(x)
        ax = np.clip(np.abs(x), 0.0, 1.0)

        def body(t):
            return -p.sigma * self._load_integral(t) - p.gamma0 * rep.slope(t) + p.bending * rep.second(t)
        return np.sign(x) * p.m1 * (body(ax) - body(np.full(ax.shape, 1e-300)))

    def _load_integral(self, t) -> np.ndarray:
        """``int_0^t q`` per unit factor for ``0 < t <= 1`` (a force at ``b`` is a step, at the centre
        half of it on each side)."""
        forces = self.load.point_forces(1.0)
        if not forces:
            return self.load.pressure_integral(1.0, t)
        return sum(force * (0.5 if b == 0.0 else (t > b).astype(float)) + 0.0 * t for b, force in forces)

    def faces(self, n: int = 201):
        big = reference_grid(n)
        u2 = self.opening(big)
        return Faces(big, big + self.face_u1(big), u2, -u2)

    def summary(self) -> dict:
        out = super().summary()
        out["load"] = self.load.describe()
        out["load_work"] = self.load_work
        return out
