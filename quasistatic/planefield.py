"""The field in the whole plane, from the solution on the crack line (issue 28; docs/planefield.md).

Models whose faces carry no shear traction (``lefm``, ``constant``) leave ``sigma12 = 0`` on the
whole line ``y = 0`` (the problem is symmetric), so one Westergaard function ``Z(z)``, analytic off
the crack, gives the cracked body's part of the field (plane strain, ``E = 1``, ``kappa = 3 - 4 nu``,
``mu = 1 / (2 (1 + nu))``)::

    sigma11 = Re Z - y Im Z',   sigma22 = Re Z + y Im Z',   sigma12 = -y Re Z'                 (F1)
    2 mu u1 = (1 - 2 nu) Re W - y Im Z,   2 mu u2 = 2 (1 - nu) Im W - y Re Z,   W' = Z       (F2)

and the Cauchy integrals of the face data give them (docs/planefield.md, (F3)-(F5))::

    Z(z) = (zeta1/pi) int_{-1}^{1} phi(r)/(r - z) dr,   W(z) = (zeta1/pi) int_{-1}^{1} u2(r)/(r - z) dr.

On the faces Plemelj's formula gives ``Re Z = zeta1 H[phi]`` (the normal stress (3.32)) and
``Im Z = zeta1 phi`` with ``2 (1 - nu^2) zeta1 = 1``, so ``u2`` is the solution's opening: the
field is the solution's, with nothing fitted.  The far field adds ``sigma22 = sigma``,
``u1 = -nu (1 + nu) sigma x``, ``u2 = (1 - nu^2) sigma y``; a face load (:mod:`quasistatic.loads`)
has none.

The integrals.  LEFM's in closed form (Griffith: ``Z = sigma (z / sqrt(z^2 - 1) - 1)``).  For the
constant model, the hp representation (:mod:`quasistatic.methods.hp`,
:mod:`quasistatic.methods.hpload`) is piecewise Legendre: on an element ``t = m + h s``,
``int P_k(s)/(t - z) dt = -2 Q_k(w)``, ``w = (z - m)/h``, with the Legendre functions of the second
kind at complex ``w`` (:func:`legendre_q_complex`), and the tip enrichment's integrals in closed form
with the dilogarithm.  They are exact for the representation up to rounding, however near the
faces or the tips the point lies.
"""

from __future__ import annotations

import itertools
import math
from functools import lru_cache
from typing import NamedTuple

import numpy as np
from numpy.polynomial import legendre as leg
from scipy.special import spence

from .numerics.chebyshev_cauchy import (
    chebyshev_to_legendre,
    g_cauchy,
    joukowski,
    polynomial_cauchy,
    power_sums,
)
from .numerics.legendre import FAR_TERMS, cauchy_sums, legendre_q_complex
from .numerics.linalg import compiled

#: a point on a face (``y = 0``, ``|x| < 1``) is evaluated this far above it: the upper face's limit
ABOVE = 1e-150


def points(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """``z = x + i y``; on the faces ``y = +ABOVE`` (the upper face), at a tip NaN."""
    y = np.where((y == 0.0) & (np.abs(x) < 1.0), ABOVE, y)
    z = x + 1j * y
    return np.where((y == 0.0) & (np.abs(x) == 1.0), np.nan + 0j, z)


class PlaneField(NamedTuple):
    """The field at points ``z = x + i y`` (shape ``S``), scaled (2.7): lengths by ``a``, stresses by ``E``.

    Attributes
    ----------
    x, y : ndarray
        The points (reference configuration), shape ``S``.
    u : ndarray
        Displacement ``(u1, u2)``, shape ``S + (2,)``, units of ``a``.
    sigma : ndarray
        Stress ``[[s11, s12], [s12, s22]]``, shape ``S + (2, 2)``, units of ``E``.
    deformed : ndarray
        The current positions ``(x + u1, y + u2)``, shape ``S + (2,)``.
    nu : float
        Poisson's ratio (for ``sigma33 = nu (sigma11 + sigma22)`` in plane strain).
    u_error, sigma_error : ndarray or None
        The largest absolute error estimate of ``u`` and of ``sigma`` per point, shape ``S``.
    """

    x: np.ndarray
    y: np.ndarray
    u: np.ndarray
    sigma: np.ndarray
    deformed: np.ndarray
    nu: float
    u_error: np.ndarray | None = None
    sigma_error: np.ndarray | None = None
    #: what the caller should know of some points (on a face: the upper face's limit; at a tip: NaN)
    notes: tuple = ()

    @property
    def von_mises(self) -> np.ndarray:
        """Plane-strain von Mises stress (:func:`von_mises`)."""
        return von_mises(self.sigma, self.nu)

    @property
    def hydrostatic(self) -> np.ndarray:
        """``(sigma11 + sigma22 + sigma33) / 3``, ``sigma33 = nu (sigma11 + sigma22)``."""
        return (1.0 + self.nu) * (self.sigma[..., 0, 0] + self.sigma[..., 1, 1]) / 3.0


def von_mises(sigma: np.ndarray, nu: float) -> np.ndarray:
    """``sqrt(((s11 - s22)^2 + (s22 - s33)^2 + (s33 - s11)^2)/2 + 3 s12^2)``, ``s33 = nu (s11 + s22)``."""
    s11, s22, s12 = sigma[..., 0, 0], sigma[..., 1, 1], sigma[..., 0, 1]
    s33 = nu * (s11 + s22)
    return np.sqrt(0.5 * ((s11 - s22) ** 2 + (s22 - s33) ** 2 + (s33 - s11) ** 2) + 3.0 * s12 * s12)


def _dilog_j(y: np.ndarray) -> np.ndarray:
    """``J(y) = int_0^1 ln u / (u - y) du = Li2(1/y)`` (analytic off ``[0, 1]``)."""
    return spence(1.0 - 1.0 / y)


#: the tip moments' far series are used where |y| exceeds this (terms: |y|^-(N+1) < 1e-17)
TIP_FAR, TIP_TERMS = 8.0, 20


def _tip_moments(y: np.ndarray) -> tuple:
    """``K1 = int_0^1 u ln u/(u - y)``, ``K1' = J + ln(1 - 1/y)``, ``K2 = int_0^1 u^2 ln u/(u - y)``,
    ``M2 = int_0^1 u^2/(u - y)`` (F7): by the dilogarithm ``J = Li2(1/y)`` near the tip's element, and
    where ``|y| > TIP_FAR`` (most points: the element is small) by their series in ``1/y``,
    ``K1 = sum y^-m/(m+1)^2``, ``K1' = sum y^-m (1/m^2 - 1/m)``, ``K2 = sum y^-m/(m+2)^2``,
    ``M2 = -sum y^-m/(m+2)`` (``m >= 1``), from ``Li2(1/y) = sum y^-n/n^2`` and ``ln(1 - 1/y) = -sum y^-n/n``."""
    y = np.asarray(y, dtype=complex)
    k1, dk1, k2, m2 = (np.empty_like(y) for _ in range(4))
    far = np.abs(y) > TIP_FAR
    near = ~far
    if near.any():
        yn = y[near]
        j = _dilog_j(yn)
        k1[near] = -1.0 + yn * j
        dk1[near] = j + np.log(1.0 - 1.0 / yn)
        k2[near] = -0.25 - yn + yn * yn * j
        m2[near] = 0.5 + yn + yn * yn * _log_moment(yn)
    if far.any():
        v = 1.0 / y[far]
        m = np.arange(TIP_TERMS, 0, -1, dtype=float)
        acc = [np.zeros(v.shape, complex) for _ in range(4)]
        for mm in m:                                    # Horner from the highest power down
            acc[0] = (acc[0] + 1.0 / (mm + 1.0) ** 2) * v
            acc[1] = (acc[1] + (1.0 / mm**2 - 1.0 / mm)) * v
            acc[2] = (acc[2] + 1.0 / (mm + 2.0) ** 2) * v
            acc[3] = (acc[3] - 1.0 / (mm + 2.0)) * v
        k1[far], dk1[far], k2[far], m2[far] = acc
    return k1, dk1, k2, m2


def _log_moment(y: np.ndarray) -> np.ndarray:
    """``int_0^1 du / (u - y) = log((y - 1)/y)``."""
    return np.log((y - 1.0) / y)


#: element-point pairs with ``|w| > FAR`` take the far expansion of :func:`_element_sums`, in bins of
#: ``|w|`` whose lower ends set the number of terms (``|w|^-(N+1) < 1e-17``)
FAR_BINS = (8.0, 30.0, 200.0, 1e4)


@lru_cache(maxsize=8)
def _power_moments(kmax: int, terms: int) -> np.ndarray:
    """``M[k, n] = int_{-1}^{1} P_k(s) s^n ds`` (``k <= kmax``, ``n < terms``), by Gauss-Legendre (exact)."""
    g, wts = leg.leggauss((kmax + terms) // 2 + 2)
    return (leg.legvander(g, kmax) * wts[:, None]).T @ (g[:, None] ** np.arange(terms))


def _element_sums(w: np.ndarray, h: np.ndarray, pcoef: np.ndarray, ucoef: np.ndarray, points: int) -> tuple:
    """``sum_e int_e f/(t - z) dt`` for the Legendre series ``pcoef`` (and its ``z``-derivative) and
    ``ucoef`` (columns per element) at the points of ``w = (z - m_e)/h_e`` (elements, points):
    ``-2 sum_k c_k Q_k(w)`` (F6) near an element, and far from it (``|w| > FAR_BINS[0]``) the
    expansion ``-sum_n mu_n w^-(n+1)``, ``mu_n = int f(s) s^n ds``, by Horner (the pairs far from the
    small elements by the tip are most of them, and need a few terms)."""
    kmax = pcoef.shape[0] - 1
    if compiled():
        mom = _power_moments(kmax, FAR_TERMS)
        return tuple(cauchy_sums(w, h, pcoef, ucoef, mom.T @ pcoef, mom.T @ ucoef))
    out = np.zeros((3, points), dtype=complex)
    aw = np.abs(w)
    near = ~(aw > FAR_BINS[0])
    e, i = np.nonzero(near)
    if e.size:
        q, dq = legendre_q_complex(w[e, i], kmax)
        vals = (-2.0 * np.einsum("jk,kj->j", q, pcoef[:, e]), -2.0 * np.einsum("jk,kj->j", dq, pcoef[:, e]) / h[e],
                -2.0 * np.einsum("jk,kj->j", q, ucoef[:, e]))
        for row, v in enumerate(vals):
            out[row] += np.bincount(i, v.real, points) + 1j * np.bincount(i, v.imag, points)
    edges = (*FAR_BINS, np.inf)
    for lo, hi in itertools.pairwise(edges):
        e, i = np.nonzero((aw > lo) & (aw <= hi))
        if not e.size:
            continue
        terms = math.ceil(39.0 / math.log(lo)) + 1
        mom = _power_moments(kmax, terms)
        mu_p, mu_u = (mom.T @ pcoef)[:, e], (mom.T @ ucoef)[:, e]          # (terms, pairs)
        v = 1.0 / w[e, i]
        sp, sd, su = mu_p[-1] + 0j, terms * mu_p[-1] + 0j, mu_u[-1] + 0j
        for n in range(terms - 2, -1, -1):
            sp, sd, su = sp * v + mu_p[n], sd * v + (n + 1) * mu_p[n], su * v + mu_u[n]
        vals = (-v * sp, v * v * sd / h[e], -v * su)
        for row, val in enumerate(vals):
            out[row] += np.bincount(i, val.real, points) + 1j * np.bincount(i, val.imag, points)
    return out[0], out[1], out[2]


def _half_integrals(rep, z: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``int_0^1 f(t)/(t - z) dt`` for ``f = phi`` and ``f = u2`` of an hp representation, and the
    first of them differentiated in ``z`` (:class:`quasistatic.methods.hp.HpSeries`)."""
    coef = rep.coef
    dm, h = rep._dm, rep._h
    m = 1.0 - dm                                                  # element midpoints in t
    zz = z.ravel()
    w = (zz[None, :] - m[:, None]) / h[:, None]                   # (elements, points)
    # u2 = -int_t^1 phi: per element h * legint(coef) minus the integral from the element's right end
    integ = leg.legint(coef, axis=0, lbnd=-1.0) * h[None, :]       # (p + 2, elements)
    whole = leg.legval(1.0, integ)                                 # each element's integral of phi
    tail = np.concatenate([np.cumsum(whole[::-1])[::-1], [0.0]])   # int from node e to 1
    ucoef = integ.copy()
    ucoef[0] -= tail[:-1]
    pcoef = np.vstack([coef, np.zeros((1, coef.shape[1]))])       # phi's, padded to degree p + 1
    i_phi, d_phi, i_u = _element_sums(w, h, pcoef, ucoef, zz.size)
    # the tip enrichment: phi += c v(s), v = s ln(s/rho) for s = 1 - t < rho; its opening part is
    # +c rho^2/4 on t < 1 - rho and -c F(s), F = s^2 ln(s/rho)/2 - s^2/4, on the last element
    c, rho = rep.c_tip, rep.rho
    y = (1.0 - zz) / rho
    k1, dk1, k2, m2 = _tip_moments(y)
    i_phi = i_phi - c * rho * k1
    d_phi = d_phi + c * dk1
    i_u = i_u + c * rho * rho / 4.0 * (np.log((1.0 - rho - zz) / (-zz))) + c * rho * rho * (0.5 * k2 - 0.25 * m2)
    return i_phi, d_phi, i_u


#: points per block of the hp integrals: the Legendre functions of a block take
#: ``elements x BLOCK x (degree + 2)`` complex numbers (about 20 MB at 6 elements and degree 20)
BLOCK = 8192


def hp_potentials(rep, zeta1: float, z: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(Z, Z', W)`` of an odd ``phi`` in an hp representation at ``z`` (flattened): (F3)-(F5),
    in blocks of :data:`BLOCK` points."""
    zz = np.asarray(z, dtype=complex).ravel()
    out = np.empty((3, zz.size), dtype=complex)
    scale = zeta1 / math.pi
    for lo in range(0, zz.size, BLOCK):
        part = zz[lo:lo + BLOCK]
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):       # NaN at the tips
            ip, dp, iu = _half_integrals(rep, part)
            im, dm_, ium = _half_integrals(rep, -part)
        # phi odd: int_{-1}^0 phi/(r - z) = int_0^1 phi/(t + z); u2 even: int_{-1}^0 u2/(r - z) = -int_0^1 u2/(t + z)
        out[:, lo:lo + BLOCK] = scale * np.stack([ip + im, dp - dm_, iu - ium])
    return out[0], out[1], out[2]


def griffith_potentials(sigma: float, z: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """LEFM under the far field ``sigma`` (6.2): ``Z = sigma (z / sqrt(z^2 - 1) - 1)``,
    ``Z' = -sigma / (z^2 - 1)^(3/2)``, ``W = sigma (sqrt(z^2 - 1) - z)`` (the branch ``~ z``)."""
    zz = np.asarray(z, dtype=complex).ravel()
    root = np.sqrt(zz - 1.0) * np.sqrt(zz + 1.0)
    with np.errstate(divide="ignore", invalid="ignore"):          # the tips: NaN
        return sigma * (zz / root - 1.0), -sigma / root**3, sigma * (root - zz)


def _sine_coefficients(c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The weighted series ``phi'' = sum c_n T_n / sqrt(1 - x^2)`` (odd ``n``) of
    :class:`quasistatic.methods.spectral.WeightedChebyshev`: the sine coefficients (index ``k``) of
    ``phi - c_1 g`` and of ``u2 - c_1 (pi (1 - x^2)/8 + x g)``, (F12)."""
    n = 2 * np.arange(c.size) + 1
    alpha = np.zeros(2 * c.size + 2)                     # phi: even k
    alpha[2] -= c[0] / 4.0
    alpha[n[1:] - 1] += c[1:] / (2.0 * n[1:] * (n[1:] - 1))
    alpha[n[1:] + 1] -= c[1:] / (2.0 * n[1:] * (n[1:] + 1))
    k = np.arange(alpha.size)
    opening = np.zeros(alpha.size + 1)                   # u2: odd k
    opening[1] -= c[0] / 2.0
    even = k[2::2]
    opening[even - 1] -= alpha[even] / (2.0 * (even - 1))
    opening[even + 1] += alpha[even] / (2.0 * (even + 1))
    return alpha, opening


def curvature_series_potentials(rep, zeta1: float, shear: float, nu: float, z: np.ndarray) -> tuple:
    """``(Z, Z', W, Phi, Phi', phi)`` of a weighted Chebyshev solution of the curvature model
    (:class:`quasistatic.methods.spectral.WeightedChebyshev`) at ``z`` (flattened), (F12)-(F13):
    exact for the series.  ``shear = s gamma1``: the faces' ``sigma12 = s gamma1 phi''`` (3.60)."""
    zz = np.asarray(z, dtype=complex).ravel()
    c = rep.c
    s, zeta = joukowski(zz)
    alpha, opening = _sine_coefficients(c)
    k = np.arange(alpha.size, dtype=float)
    sums = power_sums(zeta, np.vstack([alpha, k * alpha]))
    su = power_sums(zeta, opening)[0]
    cg, dcg = g_cauchy(zz, s)
    _, _, c_quad = polynomial_cauchy(zz, np.zeros(1), np.array([2.0, 0.0, -2.0]) / 3.0)   # C[1 - t^2]
    with np.errstate(divide="ignore", invalid="ignore"):
        c_phi = c[0] * cg - sums[0]
        d_phi = c[0] * dcg + sums[1] / s
        c_u = c[0] * (np.pi / 8.0 * c_quad + zz * cg) - su
    weights = np.zeros(2 * c.size)
    weights[1::2] = shear * c
    big, dbig, small = shear_potentials(zz, s, zeta, weights, nu)
    return zeta1 * c_phi, zeta1 * d_phi, zeta1 * c_u, big, dbig, small


def steigmann_potentials(rep, params, z: np.ndarray) -> tuple:
    """``(Z, Z', W, Phi, Phi', phi)`` of a Steigmann-Ogden series
    (:class:`quasistatic.methods.steigmann_series.SteigmannOgdenSeries`) at ``z`` (flattened):
    ``phi = sum a_n T_n`` and ``u2 = int_1^x phi`` by their Legendre coefficients (F6), the shear
    ``sigma12 = C_s sum m d_m T_m / sqrt(1 - x^2)`` by (F10), (F13); exact for the series."""
    zz = np.asarray(z, dtype=complex).ravel()
    opening = np.polynomial.chebyshev.chebint(rep.a, lbnd=1.0)
    slope = np.pad(rep.a, (0, opening.size - rep.a.size))
    lp, lu = chebyshev_to_legendre(np.column_stack([slope, opening])).T
    c_phi, d_phi, c_u = polynomial_cauchy(zz, lp, lu)
    s, zeta = joukowski(zz)
    weights = np.zeros(2 * rep.d.size + 1)
    weights[rep.m] = params.stretching * rep.m * rep.d
    big, dbig, small = shear_potentials(zz, s, zeta, weights, params.nu)
    z1 = params.zeta1
    return z1 * c_phi, z1 * d_phi, z1 * c_u, big, dbig, small


def weighted_cauchy(z: np.ndarray, s: np.ndarray, zeta: np.ndarray, weights: np.ndarray) -> tuple:
    """``(C[tau], C[tau]', C[T])`` of the weighted series ``tau = sum_n beta_n T_n / sqrt(1 - x^2)`` (odd
    ``n``, ``weights[n] = beta_n``) and of ``T = int_{-1}^x tau = -sum (beta_n/n) sin(n theta)``, by (F10)."""
    n = np.arange(weights.size, dtype=float)
    sums = power_sums(zeta, np.vstack([weights, n * weights, np.divide(weights, n, out=np.zeros_like(weights),
                                                                        where=n > 0)]))
    with np.errstate(divide="ignore", invalid="ignore"):
        c_tau = -sums[0] / s
        d_tau = sums[1] / (s * s) + z * sums[0] / s**3
    return c_tau, d_tau, sums[2]


def shear_potentials(z: np.ndarray, s: np.ndarray, zeta: np.ndarray, weights: np.ndarray, nu: float) -> tuple:
    """``(Phi, Phi', phi)`` of the faces' shear ``sigma12 = tau(x)`` on the upper face, ``tau = sum_n
    beta_n T_n / sqrt(1 - x^2)`` (odd ``n``, ``weights[n] = beta_n``), (F13): ``Phi = -C[tau]/(1 + kappa)``,
    ``phi = -C[T]/(1 + kappa)`` with ``T = int_{-1}^x tau`` (:func:`weighted_cauchy`)."""
    kappa = 3.0 - 4.0 * nu
    c_tau, d_tau, c_t = weighted_cauchy(z, s, zeta, weights)
    return -c_tau / (1.0 + kappa), -d_tau / (1.0 + kappa), -c_t / (1.0 + kappa)


def singular_series_potentials(rep, zeta1: float, z: np.ndarray) -> tuple:
    """``(Z, Z', W)`` of the square-root weighted series of the body-force model without surface tension
    (:class:`quasistatic.methods.bodyforce.SingularSeries`, ``phi = sum c_n T_n / sqrt(1 - x^2)``,
    ``u2 = -sum (c_n/n) sin(n theta)``) at ``z`` (flattened), by (F10): exact for the series."""
    zz = np.asarray(z, dtype=complex).ravel()
    s, zeta = joukowski(zz)
    weights = np.zeros(2 * rep.c.size)
    weights[1::2] = rep.c
    c_phi, d_phi, c_u = weighted_cauchy(zz, s, zeta, weights)
    return zeta1 * c_phi, zeta1 * d_phi, zeta1 * c_u


#: the enrichment functions' piecewise Legendre fits (:func:`_enrichment_fits`): degree, and the
#: elements' edges graded by 4 toward both tips down to 4^-25 (about 1e-15) of the half-length.  Each
#: element ends a third of its length from the tip's singularity, so its Bernstein ellipse has
#: ``rho = 3`` and the fit's error is about ``3^-34 = 6e-17`` of the function
ENRICHMENT_DEGREE = 34
ENRICHMENT_LEVELS = 25


@lru_cache(maxsize=1)
def _enrichment_fits() -> tuple:
    """The enrichment functions ``s_kj`` of :mod:`quasistatic.methods.enriched` and their openings
    ``-int_t^1 s_kj`` as Legendre series on elements graded geometrically toward both tips, where
    ``(1 -+ t)^k ln^j (1 -+ t)`` is singular (docs/planefield.md, (F22)): ``(m, h, pcoef, ucoef)`` with
    ``pcoef, ucoef`` of shape ``(J, degree + 1, elements)``; read-only."""
    from .methods.enriched import ENRICHMENT, enrichment_openings, singular_function
    tail = 0.25 ** np.arange(1, ENRICHMENT_LEVELS + 1)
    edges = np.unique(np.concatenate([[-1.0, 0.0, 1.0], tail - 1.0, 1.0 - tail]))
    m, h = 0.5 * (edges[1:] + edges[:-1]), 0.5 * np.diff(edges)
    g, wts = leg.leggauss(ENRICHMENT_DEGREE + 8)
    t = m[None, :] + h[None, :] * g[:, None]                          # (nodes, elements)
    proj = leg.legvander(g, ENRICHMENT_DEGREE) * wts[:, None] * (np.arange(ENRICHMENT_DEGREE + 1) + 0.5)
    theta = np.arccos(np.clip(t, -1.0, 1.0))
    pcoef = np.stack([proj.T @ singular_function(theta, k, j)[0] for k, j in ENRICHMENT])
    ucoef = np.einsum("nk,nej->jke", proj, enrichment_openings(t))
    out = (m, h, pcoef, ucoef)
    for arr in out:
        arr.flags.writeable = False
    return out


#: the elements within this distance of a tip are one cluster for points far from it (:func:`_enrichment_clusters`)
CLUSTER = 1.0 / 16.0


@lru_cache(maxsize=1)
def _enrichment_clusters() -> tuple:
    """The elements of :func:`_enrichment_fits` within :data:`CLUSTER` of each tip, merged into one
    pseudo-element per tip for points far from it: ``(keep, m, h, pcoef, ucoef)`` with ``keep`` the
    other elements' indices and the two pseudo-elements' Legendre coefficients (the first
    :data:`FAR_TERMS` are the cluster's own by projection on its members' Gauss rules, the rest 0): a
    far expansion needs only the first :data:`FAR_TERMS` moments, which they fix exactly."""
    m, h, pcoef, ucoef = _enrichment_fits()
    g, wts = leg.leggauss(ENRICHMENT_DEGREE + FAR_TERMS + 2)
    vander = leg.legvander(g, ENRICHMENT_DEGREE)                         # member elements' P_l at the nodes
    keep = np.nonzero(np.abs(m) + h <= 1.0 - CLUSTER + 1e-15)[0]
    out_m, out_h, out_p, out_u = [], [], [], []
    for side in (1.0, -1.0):
        members = np.nonzero(side * m - h >= 1.0 - CLUSTER - 1e-15)[0]
        c, half = side * (1.0 - 0.5 * CLUSTER), 0.5 * CLUSTER
        merged = []
        for coef in (pcoef, ucoef):
            acc = np.zeros((coef.shape[0], ENRICHMENT_DEGREE + 1))
            for e in members:
                s = (m[e] - c) / half + (h[e] / half) * g                   # the member's nodes in the cluster's variable
                vals = coef[:, :, e] @ vander.T                             # (J, nodes)
                acc[:, :FAR_TERMS] += (vals * wts * (h[e] / half)) @ leg.legvander(s, FAR_TERMS - 1)
            acc[:, :FAR_TERMS] *= np.arange(FAR_TERMS) + 0.5
            merged.append(acc)
        out_m.append(c)
        out_h.append(half)
        out_p.append(merged[0])
        out_u.append(merged[1])
    out = (keep, np.array(out_m), np.array(out_h), np.stack(out_p, axis=-1), np.stack(out_u, axis=-1))
    for arr in out:
        arr.flags.writeable = False
    return out


def _enrichment_sums(zz: np.ndarray, enrich: np.ndarray) -> tuple:
    """``sum_kj e_kj int s_kj/(t - z) dt`` (and its ``z``-derivative, and the openings') by the fits of
    :func:`_enrichment_fits`; points farther than 16 cluster half-widths from both tips' clusters take
    the two pseudo-elements of :func:`_enrichment_clusters` in place of their members (about 8
    elements a point instead of 52)."""
    m, h, pcoef, ucoef = _enrichment_fits()
    keep, cm, ch, cp, cu = _enrichment_clusters()
    p, u = np.tensordot(enrich, pcoef, axes=1), np.tensordot(enrich, ucoef, axes=1)
    far = np.all(np.abs((zz[None, :] - cm[:, None]) / ch[:, None]) > 16.0, axis=0)
    out = [np.zeros(zz.size, dtype=complex) for _ in range(3)]
    if (~far).any():
        near = zz[~far]
        for acc, val in zip(out, _element_sums((near[None, :] - m[:, None]) / h[:, None], h, p, u, near.size)):
            acc[~far] = val
    if far.any():
        pts = zz[far]
        em, eh = np.concatenate([m[keep], cm]), np.concatenate([h[keep], ch])
        ep = np.concatenate([p[:, keep], np.tensordot(enrich, cp, axes=1)], axis=1)
        eu = np.concatenate([u[:, keep], np.tensordot(enrich, cu, axes=1)], axis=1)
        for acc, val in zip(out, _element_sums((pts[None, :] - em[:, None]) / eh[:, None], eh, ep, eu, pts.size)):
            acc[far] = val
    return tuple(out)


def chebyshev_series_potentials(rep, zeta1: float, z: np.ndarray) -> tuple:
    """``(Z, Z', W)`` of a Chebyshev series of the constant model (:class:`quasistatic.methods.chebyshev.ChebyshevSeries`,
    ``phi = sum a_m T_m``) at ``z`` (flattened): the polynomial by its Legendre coefficients (F6), exact; for
    an :class:`quasistatic.methods.enriched.EnrichedSeries` also its enrichment functions, by their
    piecewise Legendre fits (F22)."""
    zz = np.asarray(z, dtype=complex).ravel()
    cheb = np.zeros(2 * rep.a.size)
    cheb[1::2] = rep.a
    opening = np.polynomial.chebyshev.chebint(cheb, lbnd=1.0)
    lp, lu = chebyshev_to_legendre(np.column_stack([np.pad(cheb, (0, 1)), opening])).T
    c_phi, d_phi, c_u = polynomial_cauchy(zz, lp, lu)
    enrich = getattr(rep, "e", None)
    if enrich is not None and np.any(enrich):
        i_phi, d_e, i_u = _enrichment_sums(zz, enrich)
        c_phi, d_phi, c_u = c_phi + i_phi / math.pi, d_phi + d_e / math.pi, c_u + i_u / math.pi
    return zeta1 * c_phi, zeta1 * d_phi, zeta1 * c_u


def _gradients(y, potentials, nu: float, far_sigma: float) -> tuple:
    """``(s11, s22, s12, 2 mu u1,1, 2 mu u2,1)`` from (F1)-(F2) and, with six potentials, the
    shear part (F14), at points of height ``y``."""
    zv, dz = potentials[0], potentials[1]
    kappa = 3.0 - 4.0 * nu
    s11 = zv.real - y * dz.imag
    s22 = zv.real + y * dz.imag + far_sigma
    s12 = -y * dz.real
    g11 = (1.0 - 2.0 * nu) * zv.real - y * dz.imag - nu * far_sigma
    g21 = 2.0 * (1.0 - nu) * zv.imag - y * dz.real
    if len(potentials) > 3:
        big, dbig = potentials[3], potentials[4]
        s11 = s11 + (3.0 + kappa) * big.real - 2.0 * y * dbig.imag
        s22 = s22 + (1.0 - kappa) * big.real + 2.0 * y * dbig.imag
        s12 = s12 - 2.0 * y * dbig.real - (1.0 + kappa) * big.imag
        g11 = g11 + 2.0 * kappa * big.real - 2.0 * y * dbig.imag
        g21 = g21 - 2.0 * y * dbig.real
    return s11, s22, s12, g11, g21


def field_from_potentials(x, y, potentials, nu: float, far_sigma: float) -> PlaneField:
    """(F1)-(F2) from ``(Z, Z', W)`` at ``z = x + i y``, plus the far field ``sigma22 = far_sigma``;
    with ``(Z, Z', W, Phi, Phi', phi)`` also the faces' shear (F14)."""
    x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
    shape = x.shape
    pots = [np.asarray(v).reshape(shape) for v in potentials]
    zv, wv = pots[0], pots[2]
    mu = 1.0 / (2.0 * (1.0 + nu))
    s11, s22, s12, _, _ = _gradients(y, pots, nu, far_sigma)
    u1 = ((1.0 - 2.0 * nu) * wv.real - y * zv.imag) / (2.0 * mu) - nu * (1.0 + nu) * far_sigma * x
    u2 = (2.0 * (1.0 - nu) * wv.imag - y * zv.real) / (2.0 * mu) + (1.0 - nu * nu) * far_sigma * y
    if len(pots) > 3:
        kappa = 3.0 - 4.0 * nu
        big, small = pots[3], pots[5]
        u1 = u1 + (2.0 * kappa * small.real - 2.0 * y * big.imag) / (2.0 * mu)
        u2 = u2 - 2.0 * y * big.real / (2.0 * mu)
    u = np.stack([u1, u2], axis=-1)
    sigma = np.stack([np.stack([s11, s12], axis=-1), np.stack([s12, s22], axis=-1)], axis=-2)
    return PlaneField(x=x, y=y, u=u, sigma=sigma, deformed=np.stack([x + u1, y + u2], axis=-1), nu=nu)


def represented_field(x, y, potentials, rep, coarser, nu: float, far_sigma: float) -> PlaneField:
    """The field of ``potentials(rep, z)`` at the points, with its error estimate from the
    representation ``coarser`` (none: no estimate), :func:`with_error`."""
    x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
    z = points(x, y)
    out = field_from_potentials(x, y, potentials(rep, z), nu, far_sigma)
    if coarser is None:
        return with_error(out, None)
    return with_error(out, field_from_potentials(x, y, potentials(coarser, z), nu, far_sigma))


def point_notes(x: np.ndarray, y: np.ndarray, cracks=((-1.0, 1.0),)) -> tuple:
    """The notes of :class:`PlaneField` for points on the faces or at a tip of the ``cracks``
    (``(left, right)`` each; the unit crack by default)."""
    on_line = y == 0.0
    faces = sum(int(np.count_nonzero(on_line & (x > lo) & (x < hi))) for lo, hi in cracks)
    tips = sum(int(np.count_nonzero(on_line & ((x == lo) | (x == hi)))) for lo, hi in cracks)
    out = []
    if faces:
        where = "|x| < 1" if tuple(cracks) == ((-1.0, 1.0),) else "on a crack"
        out.append(f"{faces} point(s) on the faces (y = 0, {where}): the upper face's limit")
    if tips:
        out.append(f"{tips} point(s) at a tip: NaN (the stress is singular there)")
    return tuple(out)


def with_error(field: PlaneField, coarser: PlaneField | None) -> PlaneField:
    """``field`` with its error estimates: the largest difference from ``coarser`` per point (zero
    for a closed form, ``coarser = None``)."""
    notes = point_notes(field.x, field.y)
    if coarser is None:
        zero = np.zeros(field.x.shape)
        return field._replace(u_error=zero, sigma_error=zero.copy(), notes=notes)
    du = np.abs(field.u - coarser.u).max(axis=-1)
    ds = np.abs(field.sigma - coarser.sigma).max(axis=(-2, -1))
    return field._replace(u_error=du, sigma_error=ds, notes=notes)


def check_contour(load, radius: float) -> None:
    """Refuse (ValueError) a circle about the tip that leaves the crack's span (``0 < radius < 1``)
    or reaches the faces' load ``load`` (a scaled face pattern, or None): J's faces' part holds only
    where the faces carry no applied traction."""
    if load is not None and load.kind != "remote":
        if load.point_forces(1.0):
            reach = max(t for t, _ in load.point_forces(1.0))
        else:
            reach = max((hi for lo, hi, p_lo, p_hi in load.pieces(1.0) if p_lo or p_hi), default=0.0)
        if radius >= 1.0 - reach:
            raise ValueError(f"radius {radius!r} reaches the load (it acts up to x = {reach:g}); take radius < "
                             f"{1.0 - reach:g}")
    if not 0.0 < radius < 1.0:
        raise ValueError(f"radius must be in (0, 1) (the circle about the tip, inside the crack), got {radius!r}")


def face_shear_work(potentials_at, shear, scale: float, nu: float, far_sigma: float, radius: float,
                    points: int = 800) -> float:
    """``2 scale int_{1-r}^{1} psi u1,1 dx`` on the upper face (``sigma12 = scale psi``, ``psi = shear(x)``
    square-root singular at the tip), the shear part of the faces' term of J (F15): ``u1,1`` from
    the field at the upper face's limit, Gauss-Legendre in ``v`` with ``x = 1 - r v^2``."""
    return shear_work_from(lambda x, y, z: _gradients(y, potentials_at(z), nu, far_sigma), shear, scale, nu,
                           radius, points)


def shear_work_from(gradients_at, shear, scale: float, nu: float, radius: float, points: int = 800) -> float:
    """:func:`face_shear_work` with the field's ``gradients_at(x, y, z) -> (s11, s22, s12, 2 mu u1,1,
    2 mu u2,1)`` (a field with a part besides the potentials: :mod:`quasistatic.gapfield`)."""
    g, wts = np.polynomial.legendre.leggauss(points)
    v = 0.5 * (g + 1.0)
    x = 1.0 - radius * v * v
    y = np.full(x.shape, ABOVE)
    mu = 1.0 / (2.0 * (1.0 + nu))
    g11 = gradients_at(x, y, x + 1j * y)[3]
    integrand = shear(x) * (g11 / (2.0 * mu)) * 2.0 * radius * v
    return float(2.0 * scale * 0.5 * np.sum(wts * integrand))


def contour_j(potentials_at, nu: float, far_sigma: float, radius: float, points: int = 800) -> float:
    """Rice's ``J = int_Gamma (w n1 - t . u,1) ds`` on the circle of ``radius`` about the tip
    ``x = 1``, from the lower face to the upper (docs/planefield.md, (F8)): ``w`` the strain energy
    density of plane strain, ``t = sigma n``, ``u,1`` from (F2) differentiated,
    ``2 mu u1,1 = (1 - 2 nu) Re Z - y Im Z'``, ``2 mu u2,1 = 2 (1 - nu) Im Z - y Re Z'`` (and the far
    field's ``-nu (1 + nu) sigma``); Gauss-Legendre in the angle.  ``potentials_at(z) -> (Z, Z', W)``."""
    return contour_j_from(lambda x, y, z: _gradients(y, potentials_at(z), nu, far_sigma), nu, radius, points)


def contour_j_from(gradients_at, nu: float, radius: float, points: int = 800) -> float:
    """:func:`contour_j` with the field's ``gradients_at(x, y, z) -> (s11, s22, s12, 2 mu u1,1, 2 mu u2,1)``."""
    g, wts = np.polynomial.legendre.leggauss(points)
    theta, wts = math.pi * g, math.pi * wts
    z = 1.0 + radius * np.exp(1j * theta)
    mu = 1.0 / (2.0 * (1.0 + nu))
    s11, s22, s12, g11, g21 = gradients_at(z.real, z.imag, z)
    u11, u21 = g11 / (2.0 * mu), g21 / (2.0 * mu)
    e22 = (1.0 - nu * nu) * s22 - nu * (1.0 + nu) * s11
    density = 0.5 * (s11 * u11 + s22 * e22 + 2.0 * s12 * (1.0 + nu) * s12)
    n1, n2 = np.cos(theta), np.sin(theta)
    t1, t2 = s11 * n1 + s12 * n2, s12 * n1 + s22 * n2
    return float(np.sum(wts * (density * n1 - (t1 * u11 + t2 * u21))) * radius)
