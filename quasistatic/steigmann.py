"""Steigmann-Ogden surface elasticity on the faces of the straight mode-I crack.

The model (docs/steigmann_ogden.md has the derivation and equation numbers (S1)-(S12)).  Each
face carries the surface energy per unit reference length (scaled by ``E a``, (2.7))::

    W = (gamma0/2) u2,1^2 + (C_s/2) u1,1^2 + (chi/2) u2,11^2                                   (S1)

It is the Steigmann-Ogden energy expanded to second order about the flat face with residual
tension ``gamma0``. ``C_s = lambda_s + 2 mu_s`` is the stretching modulus and ``chi`` the bending
rigidity. The first-order term ``gamma0 u1,1`` integrates to tip values (a pair of point forces)
and is dropped, as the dissertation's constant model drops it.
Its first variation gives the face conditions (S2) ``sigma12 = -C_s u1,11`` and
``sigma22 = -gamma0 u2,11 + chi u2,1111``. The tip conditions that the energy requires (S3) are
``u2 = 0`` and ``u2,1 = 0`` (the folded surface keeps its 180 degree fold: a change of the fold
angle is a concentrated curvature of infinite bending energy) and ``C_s u1,1 = 0`` (the two
faces' stretching forces would add to a point force on the bulk, of infinite energy).

With ``phi = u2,1`` (odd) and the face strain ``w = u1,1`` (even), the maps (3.32)-(3.34) give::

    gamma0 phi' - chi phi''' + zeta1 H[phi] + zeta2 H[sigma12] = -sigma                          (S4)
    w + (1/zeta1) H[sigma12] + (1+nu)(1-2nu)(gamma0 phi' - chi phi''') = -(1 - nu^2) sigma        (S5)

with ``sigma12 = -C_s w'``.  Weights from the tip behaviour (S6)-(S7): ``phi`` is smooth with
``phi(+-1) = 0`` (``chi > 0``): ``phi = sum a_n (T_n - T_1)``, odd ``n >= 3``; bending-free
(Gurtin-Murdoch) ``phi(1)`` is finite: ``phi = sum a_n T_n``.  ``w = sum d_m sin(m theta)`` (odd
``m``): ``w(+-1) = 0`` and ``w' ~ (1-x)^(-1/2)`` allowed, ``H[w'] = -sum m d_m U_{m-1}`` (3.47).
``H[T_n]`` in closed form (S8).  Both equations are collocated at ``theta_j = (2j-1) pi/(4K)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np
from numpy.polynomial import chebyshev as cheb

from .energy import curvature_tip_flux
from .methods.spectral import galerkin_rule
from .models.parameters import PlaneStrain, check_scaled
from .numerics.linalg import FactoredSystem


@dataclass(frozen=True)
class SurfaceParameters(PlaneStrain):
    """Scaled parameters of the Steigmann-Ogden faces (2.7).

    Attributes
    ----------
    nu, sigma : float
        Poisson's ratio; far-field tension / ``E``.
    gamma0 : float
        Residual surface tension / ``(E a)``.
    stretching : float
        ``C_s = lambda_s + 2 mu_s``, the surface stretching modulus / ``(E a)``.
    bending : float
        ``chi``, the bending rigidity / ``(E a^3)``.
    """

    nu: float
    sigma: float
    gamma0: float
    stretching: float
    bending: float

    @property
    def m1(self) -> float:
        """``(1 + nu)(1 - 2 nu) = 1 / (2 (lambda + mu))`` with ``E = 1``."""
        return (1.0 + self.nu) * (1.0 - 2.0 * self.nu)


def check_parameters(nu, sigma, gamma0, stretching, bending) -> SurfaceParameters:
    """Validate (:func:`quasistatic.models.parameters.check_scaled`); ``ValueError`` names the parameter."""
    nu, sigma, surface = check_scaled(nu, sigma, gamma0=gamma0, stretching=stretching, bending=bending)
    gamma0, stretching, bending = surface["gamma0"], surface["stretching"], surface["bending"]
    if gamma0 == 0.0 and bending == 0.0:
        raise ValueError("model 'steigmann-ogden' needs gamma0 > 0 or bending > 0 (with both 0 the "
                         "normal face condition is LEFM's: use model 'lefm')")
    return SurfaceParameters(nu, sigma, gamma0, stretching, bending)


_g, _w = np.polynomial.legendre.leggauss(400)
#: Gauss-Legendre on theta in (0, pi) for H[phi] ahead of the tip
_AHEAD_RULE = (0.5 * np.pi * (_g + 1.0), 0.5 * np.pi * _w)


def _u(theta: np.ndarray, m: np.ndarray) -> np.ndarray:
    """``U_m(cos theta)`` for ``theta`` in ``(0, pi)``."""
    return np.sin(np.multiply.outer(theta, m + 1)) / np.sin(theta)[:, None]


@lru_cache(maxsize=32)
def _hilbert_matrix(theta_key: tuple, nmax: int) -> np.ndarray:
    """``H[T_n](x_j)``, ``n = 0..nmax`` (S8): ``(T_n(x) ln((1-x)/(1+x)) + 2 sum'_{k<n} U_{n-1-k}(x)
    int T_k) / pi`` from ``(T_n(r) - T_n(x))/(r - x) = 2 sum'_{k<n} T_k(r) U_{n-1-k}(x)``."""
    theta = np.array(theta_key)
    x = np.cos(theta)
    k = np.arange(nmax + 1)
    with np.errstate(divide="ignore"):
        moments = np.where(k % 2 == 0, 2.0 / (1.0 - k.astype(float) ** 2), 0.0)
    moments[0] *= 0.5
    n_idx, k_idx = np.meshgrid(k, k, indexing="ij")
    mask = k_idx < n_idx
    coupling = np.zeros((nmax + 1, nmax + 1))
    coupling[(n_idx - 1 - k_idx)[mask], n_idx[mask]] = 2.0 * moments[k_idx[mask]]
    out = (np.cos(np.multiply.outer(theta, k)) * np.log((1.0 - x) / (1.0 + x))[:, None]
           + _u(theta, k) @ coupling) / np.pi
    out.flags.writeable = False
    return out


def _phi_basis(terms: int, bending: bool) -> np.ndarray:
    """Chebyshev coefficients (columns) of the basis of ``phi``: ``T_n - T_1`` (``n = 3, 5, ...``)
    with bending, ``T_n`` (``n = 1, 3, ...``) without."""
    n = 2 * np.arange(terms) + (3 if bending else 1)
    basis = np.zeros((n[-1] + 1, terms))
    basis[n, np.arange(terms)] = 1.0
    if bending:
        basis[1, :] = -1.0
    return basis


def _collocation_theta(terms: int) -> np.ndarray:
    return (2 * np.arange(1, terms + 1) - 1) * np.pi / (4 * terms)


class SteigmannOgdenSeries:
    """``phi = u2,1`` and the face strain ``w = u1,1`` of one solution (module docstring)."""

    method = "spectral"

    def __init__(self, phi_coefficients: np.ndarray, d: np.ndarray, params: SurfaceParameters, terms: int):
        self.a = np.asarray(phi_coefficients, float)          # full Chebyshev series of phi
        self.d = np.asarray(d, float)
        self.m = 2 * np.arange(self.d.size) + 1
        self.params = params
        self.resolution = terms
        self._opening = cheb.chebint(self.a, lbnd=1.0)        # u2 = -int_x^1 phi = int_1^x phi

    def slope(self, x) -> np.ndarray:
        return cheb.chebval(np.asarray(x, float), self.a)

    def curvature(self, x) -> np.ndarray:
        """``phi' = u2,11``."""
        return cheb.chebval(np.asarray(x, float), cheb.chebder(self.a))

    def third(self, x) -> np.ndarray:
        """``phi''' = u2,1111``."""
        return cheb.chebval(np.asarray(x, float), cheb.chebder(self.a, 3))

    def opening(self, x) -> np.ndarray:
        x = np.asarray(x, float)
        return np.where(np.abs(x) <= 1.0, cheb.chebval(np.abs(x), self._opening), 0.0)

    def face_strain(self, x) -> np.ndarray:
        """``w = u1,1`` on the faces (total, with the far field)."""
        th = np.arccos(np.clip(np.asarray(x, float), -1.0, 1.0))
        return np.sin(np.multiply.outer(th, self.m)) @ self.d if self.d.size else np.zeros_like(th)

    def shear(self, x) -> np.ndarray:
        """``sigma12 = -C_s w' = C_s sum m d_m T_m / sqrt(1 - x^2)`` on the upper face."""
        th = np.arccos(np.clip(np.asarray(x, float), -1.0, 1.0))
        if not self.d.size:
            return np.zeros_like(th)
        with np.errstate(divide="ignore", invalid="ignore"):
            return self.params.stretching * (np.cos(np.multiply.outer(th, self.m)) @ (self.m * self.d)) / np.sin(th)

    def normal_traction(self, x) -> np.ndarray:
        """``sigma22 = -gamma0 u2,11 + chi u2,1111`` on the faces (S2)."""
        p = self.params
        return -p.gamma0 * self.curvature(x) + p.bending * self.third(x)

    def face_displacement(self, x) -> np.ndarray:
        """``u1 = int_0^x w`` on the faces (odd): ``int_0^x sin(m theta(t)) dt`` in closed form
        (:func:`quasistatic.methods.spectral`'s ``G_m``)."""
        x = np.asarray(x, float)
        th = np.arccos(np.clip(x, -1.0, 1.0))
        if not self.d.size:
            return np.zeros_like(x)
        m = self.m
        mm1 = np.where(m > 1, m - 1, 1)
        g = -(np.sin(np.multiply.outer(th, m - 1)) / mm1 - np.sin(np.multiply.outer(th, m + 1)) / (m + 1)) / 2.0
        g[..., 0] = (x * np.sin(th) + np.pi / 2.0 - th) / 2.0
        return g @ self.d

    def stress_ahead(self, x) -> np.ndarray:
        """``sigma22(x, 0)`` for ``|x| > 1``: ``sigma + zeta1 H[phi] + zeta2 H[sigma12]`` (3.34), (3.36),
        with (S8) outside (``ln|(1-x)/(1+x)|``, no principal value) and
        ``H[T_m / sqrt(1-r^2)](x) = -(|x| - sqrt(x^2-1))^m / sqrt(x^2-1)``."""
        x = np.abs(np.atleast_1d(np.asarray(x, float)))
        p = self.params
        # H[phi] = phi(1) H[r] + H[g], g = phi - phi(1) r vanishing at the tips: H[r] in closed form,
        # H[g] by Gauss-Legendre in theta (r = cos theta clusters the nodes at the tips; no
        # principal value outside the crack)
        tip = self.tip_slope
        h_r = (2.0 + x * np.log((x - 1.0) / (x + 1.0))) / np.pi
        t, w = _AHEAD_RULE
        r = np.cos(t)
        g = (self.slope(r) - tip * r) * np.sin(t) * w
        h_phi = tip * h_r + (g / (r[None, :] - x[:, None])).sum(axis=1) / np.pi
        out = p.sigma + p.zeta1 * h_phi
        if self.d.size:
            root = np.sqrt(x * x - 1.0)
            h_tau = -(np.power.outer(x - root, self.m) / root[:, None]) @ (self.m * self.d) * p.stretching
            out = out + p.zeta2 * h_tau
        return out

    @property
    def tip_slope(self) -> float:
        return float(self.slope(1.0))

    @property
    def tip_curvature(self) -> float:
        return float(self.curvature(1.0))

    @property
    def shear_coefficient(self) -> float:
        """``tau0`` of ``sigma12 ~ tau0 (1 - x)^(-1/2)`` at the tip: ``C_s sum m d_m / sqrt 2``."""
        return float(self.params.stretching * (self.m * self.d).sum() / math.sqrt(2.0)) if self.d.size else 0.0

    @property
    def crack_volume(self) -> float:
        """``Delta V = 2 int u2 = -2 int x phi dx`` (both faces)."""
        prod = cheb.chebmulx(self.a)
        integral = cheb.chebint(prod, lbnd=-1.0)
        return float(-2.0 * cheb.chebval(1.0, integral))


@lru_cache(maxsize=16)
def assemble_parts(params: SurfaceParameters, terms: int, method: str = "spectral") -> tuple:
    """``(A0, Ag, Ac, Ab, basis)`` with ``A = A0 + gamma0 Ag + C_s Ac + chi Ab`` for (S4)-(S5),
    collocated (``spectral``) or projected on ``U_{2i} sqrt(1-x^2)`` (``galerkin``, the second
    method); the basis and the block structure follow ``params`` (bending or not, stretching
    or not).  Cached and read-only: a level's solve and its scaling tangent share one assembly."""
    p = params
    if method == "galerkin":
        theta, proj = galerkin_rule(terms)
        parts = _parts_at(p, terms, theta)
        parts = (*(_project(a, proj, len(theta)) for a in parts[:4]), parts[4])
    else:
        parts = _parts_at(p, terms, _collocation_theta(terms))
    for a in parts:
        a.flags.writeable = False
    return parts


def _project(a: np.ndarray, proj: np.ndarray, n: int) -> np.ndarray:
    """Project each block row (``n`` node rows per equation) with ``proj``."""
    rows = a.shape[0] // n
    return np.vstack([proj @ a[i * n:(i + 1) * n] for i in range(rows)])


def _parts_at(params: SurfaceParameters, terms: int, theta: np.ndarray) -> tuple:
    p = params
    x = np.cos(theta)
    basis = _phi_basis(terms, p.bending > 0)
    deg = basis.shape[0] - 1
    van = cheb.chebvander(x, deg)
    d1 = van[:, :deg] @ cheb.chebder(basis, 1)
    d3 = van[:, :deg - 2] @ cheb.chebder(basis, 3) if deg >= 3 else np.zeros((x.size, terms))
    hil = p.zeta1 * (_hilbert_matrix(tuple(theta), deg) @ basis)
    if p.stretching == 0.0:
        zero = np.zeros((x.size, terms))
        return hil, d1, zero, -d3, basis
    m = 2 * np.arange(terms) + 1
    mu = _u(theta, m - 1) * m                                  # m U_{m-1}(x_j) = -H[w'] per d_m
    zero = np.zeros((x.size, terms))
    a0 = np.block([[hil, zero], [zero, np.sin(np.multiply.outer(theta, m))]])
    ag = np.block([[d1, zero], [p.m1 * d1, zero]])
    ab = np.block([[-d3, zero], [-p.m1 * d3, zero]])
    ac = np.block([[zero, p.zeta2 * mu], [zero, mu / p.zeta1]])
    return a0, ag, ac, ab, basis


def _rhs(params: SurfaceParameters, terms: int, pressure=None, method: str = "spectral") -> np.ndarray:
    """Far field ``sigma`` (S4)-(S5), or an even face pressure ``q(x)`` with no far field; at the
    collocation points or projected (``galerkin``)."""
    p = params
    if method == "galerkin":
        theta, proj = galerkin_rule(terms)
    else:
        theta, proj = _collocation_theta(terms), None
    x = np.cos(theta)
    if pressure is not None:
        q = np.asarray(pressure(x), float) * np.ones(x.size)
        rhs_n, rhs_t = -q, -p.m1 * q
    else:
        rhs_n, rhs_t = np.full(x.size, -p.sigma), np.full(x.size, -(1.0 - p.nu**2) * p.sigma)
    if proj is not None:
        rhs_n, rhs_t = proj @ rhs_n, proj @ rhs_t
    return rhs_n if p.stretching == 0.0 else np.concatenate([rhs_n, rhs_t])


def _series(params, terms, basis, solution) -> SteigmannOgdenSeries:
    coef = basis @ solution[:terms]
    return SteigmannOgdenSeries(coef, solution[terms:], params, terms)


def solve_series(params: SurfaceParameters, terms: int, pressure=None, method: str = "spectral"):
    """One resolution: ``(series, factored system, raw solution)``."""
    a0, ag, ac, ab, basis = assemble_parts(params, terms, method)
    p = params
    system = FactoredSystem(a0 + p.gamma0 * ag + p.stretching * ac + p.bending * ab)
    raw = system.solve(_rhs(params, terms, pressure, method))
    rep = _series(params, terms, basis, raw)
    rep.method = method
    return rep, system, raw


def scaling_tangent(params: SurfaceParameters, terms: int, system: FactoredSystem,
                    raw: np.ndarray, method: str = "spectral") -> SteigmannOgdenSeries:
    """``d/dt`` of the solution along ``(gamma0 e^-t, C_s e^-t, chi e^-3t)``: ``A c_t = -(dA/dt) c``
    with ``dA/dt = -(gamma0 Ag + C_s Ac + 3 chi Ab)`` (exact for the discrete system)."""
    _, ag, ac, ab, basis = assemble_parts(params, terms, method)
    p = params
    ct = system.solve((p.gamma0 * ag + p.stretching * ac + 3.0 * p.bending * ab) @ raw)
    return _series(params, terms, basis, ct)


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

    def faces(self, n: int = 201):
        """Current faces ``(X1, x1, x2_upper, x2_lower)`` on ``n`` tip-clustered points (3.3)."""
        from .fields import reference_grid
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
        from .solution import Faces
        return Faces(big, big + u1, u2, -u2)

    def _strain(self, x):
        rep, p = self.representation, self.params
        if p.stretching:
            return rep.face_strain(x)
        return -p.m1 * (p.gamma0 * rep.curvature(x) - p.bending * rep.third(x)) - (1.0 - p.nu**2) * p.sigma

    @property
    def _profile(self):
        from .solution import profile
        return profile(self.opening)

    @property
    def min_opening(self) -> float:
        return float(self._profile[1].min())

    @property
    def admissibility_reason(self) -> str:
        from .solution import CLOSING, interpenetration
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


#: resolutions of the tol loop: first, cap
FIRST, CAP = 16, 256
ORDER = 2


def _tip_values(params: SurfaceParameters, terms: int, rep, system, raw) -> dict:
    tangent = scaling_tangent(params, terms, system, raw, rep.method)
    volume = rep.crack_volume
    p = params
    # (S10): the compliance rate (E1) plus the work of the far-field stretch of the faces,
    # -(1/2) C_s w_far d(int w dx)/da with int_{-1}^{1} w dx = pi d_1 / 2 and w_far = -nu (1+nu) sigma
    compliance = 0.25 * p.sigma * (2.0 * volume + tangent.crack_volume)
    stretch = 0.0
    if p.stretching:
        w_far = -p.nu * (1.0 + p.nu) * p.sigma
        stretch = -0.5 * p.stretching * w_far * 0.5 * np.pi * (rep.d[0] + tangent.d[0])
    # bending-free: phi(1) != 0 makes phi' log-singular at the tip, as in the constant model
    kappa = rep.tip_curvature if p.bending else math.copysign(math.inf, -rep.tip_slope)
    return {"tip_slope": rep.tip_slope, "tip_curvature": kappa, "crack_volume": volume,
            "energy_release_rate": compliance + stretch, "compliance_release_rate": compliance,
            "tip_energy_flux": curvature_tip_flux(p.nu, rep.shear_coefficient),
            "surface_flux": p.bending * rep.tip_curvature**2 + p.gamma0 * rep.tip_slope**2,
            "shear_coefficient": rep.shear_coefficient}


def solve_steigmann_ogden(*, nu: float, sigma: float, gamma0: float = 0.0, stretching: float = 0.0,
                          bending: float = 0.0, terms: int | None = None,
                          tol: float | None = None, method: str = "spectral") -> SteigmannOgdenSolution:
    """Solve the Steigmann-Ogden crack (S4)-(S5) in scaled units.

    Parameters
    ----------
    nu, sigma : float
        Poisson's ratio and the far-field tension / ``E``.
    gamma0, stretching, bending : float
        Residual tension / ``(E a)``, stretching modulus ``lambda_s + 2 mu_s`` / ``(E a)``,
        bending rigidity / ``(E a^3)`` (S1).  ``bending = 0`` is Gurtin-Murdoch.
    terms : int, optional
        Unknowns per field; otherwise ``tol`` (default ``1e-8``, relative, on the tip curvature, or
        on the tip slope without bending) chooses it by doubling from 16 up to 256.
    method : {"spectral", "galerkin"}
        Collocation, or the Petrov-Galerkin projection on ``U_{2i} sqrt(1-x^2)`` (a second method).
    """
    from .models.parameters import check_choice
    from .solve import _estimates
    params = check_parameters(nu, sigma, gamma0, stretching, bending)
    check_choice("method", method, ("spectral", "galerkin"))
    if terms is not None and tol is not None:
        raise ValueError("give tol or terms, not both")
    if terms is not None and (isinstance(terms, bool) or not isinstance(terms, int) or not 4 <= terms <= 512):
        raise ValueError(f"terms must be an integer in 4..512, got {terms!r}")
    tol = 1e-8 if tol is None and terms is None else tol
    if tol is not None and not 0.0 < tol < 1.0:
        raise ValueError(f"tol must satisfy 0 < tol < 1, got {tol!r}")
    key = "tip_curvature" if params.bending > 0 else "tip_slope"

    def at(k):
        rep, system, raw = solve_series(params, k, method=method)
        return rep, system, _tip_values(params, k, rep, system, raw)

    notes = []
    if terms is not None:
        rep, system, now = at(terms)
        est = _estimates(now, at(terms // 2)[2], at(terms // 4)[2] if terms >= 16 else None, ORDER)
    else:
        k = FIRST
        older, prev = at(k // 4)[2], at(k // 2)[2]
        while True:
            rep, system, now = at(k)
            est = _estimates(now, prev, older, ORDER)
            if est[key] <= tol * max(abs(now[key]), 1e-300):
                break
            if 2 * k > CAP:
                notes.append(f"tol={tol:g} not met at the largest resolution {k} (error estimate "
                             f"{est[key]:.2e}); returned that resolution")
                break
            older, prev, k = prev, now, 2 * k
    if params.stretching > 0:
        notes.append("with C_s > 0 the tip conditions (S3) leave a square-root shear traction at the tip "
                     f"(tau0 = {now['shear_coefficient']:.3e}): bounded strains, r^-1/2 stresses "
                     "(docs/steigmann_ogden.md)")
    return SteigmannOgdenSolution(params, rep, system.condition_number, now, est, notes, method=method)

