"""The series of the Steigmann-Ogden crack (S4)-(S5), collocated or projected; the model is
:mod:`quasistatic.models.steigmann_ogden` (docs/steigmann_ogden.md).

Weights from the tip behaviour (S6)-(S7): ``phi`` is smooth with
``phi(+-1) = 0`` (``chi > 0``): ``phi = sum a_n (T_n - T_1)``, odd ``n >= 3``; bending-free
(Gurtin-Murdoch) ``phi(1)`` is finite: ``phi = sum a_n T_n``.  ``w = sum d_m sin(m theta)`` (odd
``m``): ``w(+-1) = 0`` and ``w' ~ (1-x)^(-1/2)`` allowed, ``H[w'] = -sum m d_m U_{m-1}`` (3.47).
``H[T_n]`` in closed form (S8).  Both equations are collocated at ``theta_j = (2j-1) pi/(4K)``.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from numpy.polynomial import chebyshev as cheb

from ..models.compliance import compliance_release_rate
from ..models.curvature import curvature_tip_flux
from ..models.steigmann_ogden import SurfaceParameters
from ..numerics.linalg import FactoredSystem
from .spectral import galerkin_rule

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


def rhs_of(params: SurfaceParameters, terms: int, normal, tangential, method: str = "spectral") -> np.ndarray:
    """The right sides of (S4) and (S5) from functions of ``x`` on the faces, at the collocation
    points or projected (``galerkin``); (S5)'s only where the stretching block is solved."""
    if method == "galerkin":
        theta, proj = galerkin_rule(terms)
    else:
        theta, proj = _collocation_theta(terms), None
    x = np.cos(theta)
    rhs_n = np.asarray(normal(x), float) * np.ones(x.size)
    rhs_t = np.asarray(tangential(x), float) * np.ones(x.size) if params.stretching else None
    if proj is not None:
        rhs_n = proj @ rhs_n
        rhs_t = None if rhs_t is None else proj @ rhs_t
    return rhs_n if rhs_t is None else np.concatenate([rhs_n, rhs_t])


def _rhs(params: SurfaceParameters, terms: int, pressure=None, method: str = "spectral") -> np.ndarray:
    """Far field ``sigma`` (S4)-(S5), or an even face pressure ``q(x)`` with no far field."""
    p = params
    if pressure is not None:
        return rhs_of(p, terms, lambda x: -np.asarray(pressure(x), float), lambda x: -p.m1 * np.asarray(pressure(x), float),
                      method)
    return rhs_of(p, terms, lambda x: -p.sigma, lambda x: -(1.0 - p.nu**2) * p.sigma, method)


def series_of(params, terms, basis, solution) -> SteigmannOgdenSeries:
    coef = basis @ solution[:terms]
    return SteigmannOgdenSeries(coef, solution[terms:], params, terms)


def solve_series(params: SurfaceParameters, terms: int, pressure=None, method: str = "spectral"):
    """One resolution: ``(series, factored system, raw solution)``."""
    a0, ag, ac, ab, basis = assemble_parts(params, terms, method)
    p = params
    system = FactoredSystem(a0 + p.gamma0 * ag + p.stretching * ac + p.bending * ab)
    raw = system.solve(_rhs(params, terms, pressure, method))
    rep = series_of(params, terms, basis, raw)
    rep.method = method
    rep.raw = raw
    return rep, system, raw


def scaling_tangent(params: SurfaceParameters, terms: int, system: FactoredSystem,
                    raw: np.ndarray, method: str = "spectral") -> SteigmannOgdenSeries:
    """``d/dt`` of the solution along ``(gamma0 e^-t, C_s e^-t, chi e^-3t)``: ``A c_t = -(dA/dt) c``
    with ``dA/dt = -(gamma0 Ag + C_s Ac + 3 chi Ab)`` (exact for the discrete system)."""
    _, ag, ac, ab, basis = assemble_parts(params, terms, method)
    p = params
    ct = system.solve((p.gamma0 * ag + p.stretching * ac + 3.0 * p.bending * ab) @ raw)
    return series_of(params, terms, basis, ct)


#: resolutions of the tol loop: first, cap; the smallest fixed one
FIRST, CAP, MINIMUM = 16, 256, 4
#: algebraic order of the tip quantities (measured, docs/steigmann_ogden.md)
ORDER = 2


def tip_values(params: SurfaceParameters, rep, system) -> dict:
    """The tip quantities of one solution, with the energies (S10)-(S11)."""
    tangent = scaling_tangent(params, rep.resolution, system, rep.raw, rep.method)
    volume = rep.crack_volume
    p = params
    # (S10): the compliance rate (E1) plus the work of the far-field stretch of the faces,
    # -(1/2) C_s w_far d(int w dx)/da with int_{-1}^{1} w dx = pi d_1 / 2 and w_far = -nu (1+nu) sigma
    compliance = compliance_release_rate(p.sigma, volume, tangent.crack_volume)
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
