"""Constant surface tension (3.41) by a Chebyshev series enriched with the tip singularities.

Why.  The solution of (3.41) has a finite tip slope ``phi(1)`` and therefore,
from ``gamma phi' = -sigma - zeta H[phi]`` and ``H[c] = (c/pi) ln((1-x)/(1+x))``,
a log-singular ``phi'``.  Repeating the argument (``H[(1-r)^k ln^j(1-r)]`` has a
``(1-x)^k ln^(j+1)(1-x)`` term), near ``x = 1``

    phi = phi(1) + sum_{k >= 1} sum_{j=0}^{k} c_kj (1-x)^k ln^j(1-x),                       (E1)

so the Chebyshev coefficients of (3.51) decay like ``m^-3`` and ``phi(1) = sum a_m``
converges like ``K^-2``.

Method (``method="spectral"`` for ``constant``).  The trial space is the odd
Chebyshev polynomials ``T_1..T_{2K-1}`` plus the odd singular functions

    s_kj(x) = f_kj(1 - x) - f_kj(1 + x),    f_kj(t) = t^k ln^j t,    (k, j) in ENRICHMENT,

which carry the leading terms of (E1) at both tips.  The equation is tested,
as in Section 3.3.2, against ``U_{n-1}(x) sqrt(1 - x^2)`` (odd ``n``, ``K + J`` of
them).  With ``<f, H[g]> = -<H[f], g>`` and (3.47) no Hilbert transform is left::

    <U_{n-1} w2, gamma phi' + zeta H[phi]> = gamma <U_{n-1} w2, phi'> + zeta <T_n, phi>,

which for ``phi = T_m`` is the corrected (3.52) (``gamma pi m / 2 delta_nm + zeta G_nm``)
and for ``phi = s_kj`` two integrals taken once per resolution by a graded
Gauss rule in ``theta = arccos x``.  The enrichment columns are made orthogonal
to the polynomial space (their Chebyshev projection is subtracted) and scaled,
which does not change the solution but keeps the system's condition number
near ``K^3``.  Measured: ``tip_slope`` to 1e-11 relative with ``K = 32``
(35 unknowns), against ``K^-2`` for the plain series.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from ..numerics.linalg import FactoredSystem
from .chebyshev import ChebyshevSeries, galerkin_parts, pressure_rhs

#: exponents (k, j) of the enrichment functions t^k ln^j t
ENRICHMENT = ((1, 1), (2, 1), (2, 2))


def _f(t, k, j):
    return t**k * np.log(t) ** j


def _df(t, k, j):
    out = k * t ** (k - 1) * np.log(t) ** j
    if j:
        out = out + j * t ** (k - 1) * np.log(t) ** (j - 1)
    return out


def _antiderivative(t, k, j):
    """``F(t) = int_0^t s^k ln^j s ds`` by ``F_kj = t^(k+1) ln^j t/(k+1) - j F_k,j-1/(k+1)``."""
    t = np.asarray(t, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = t ** (k + 1) * np.log(t) ** j / (k + 1)
    out = np.where(t > 0, out, 0.0)
    if j:
        out = out - j * _antiderivative(t, k, j - 1) / (k + 1)
    return out


def _graded_theta_rule(panels: int = 48, order: int = 20) -> tuple[np.ndarray, np.ndarray]:
    """Composite Gauss-Legendre on ``[0, pi]``, panels graded like ``s^4`` towards both ends."""
    gx, gw = np.polynomial.legendre.leggauss(order)
    edges = 0.5 * np.pi * np.linspace(0.0, 1.0, panels + 1) ** 4
    mid, half = 0.5 * (edges[1:] + edges[:-1]), 0.5 * np.diff(edges)
    t = (mid[:, None] + half[:, None] * gx).ravel()
    w = (half[:, None] * gw).ravel()
    return np.concatenate([t, np.pi - t[::-1]]), np.concatenate([w, w[::-1]])


@lru_cache(maxsize=1)
def _end_graded_rule(order: int = 20, levels: int = 40) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre on ``[0, 2]``, panels graded geometrically (ratio about 2.5) from ``1e-16`` to the
    middle, toward both ends."""
    g, w = np.polynomial.legendre.leggauss(order)
    half = np.geomspace(1e-16, 1.0, levels)
    edges = np.concatenate([[0.0], half, 2.0 - half[-2::-1], [2.0]])
    mid, width = 0.5 * (edges[1:] + edges[:-1]), 0.5 * np.diff(edges)
    nodes, weights = (mid[:, None] + width[:, None] * g).ravel(), (width[:, None] * w).ravel()
    nodes.flags.writeable = weights.flags.writeable = False
    return nodes, weights


def singular_function(theta: np.ndarray, k: int, j: int) -> tuple[np.ndarray, np.ndarray]:
    """``s_kj`` and ``s_kj'`` at ``x = cos(theta)``, with ``1 -+ x = 2 sin^2, 2 cos^2 (theta/2)``."""
    a, b = 2.0 * np.sin(theta / 2.0) ** 2, 2.0 * np.cos(theta / 2.0) ** 2
    with np.errstate(divide="ignore", invalid="ignore"):
        s = _f(a, k, j) - _f(b, k, j)
        ds = -_df(a, k, j) - _df(b, k, j)
    return np.where(a > 0, s, -_f(2.0, k, j)), ds


@lru_cache(maxsize=32)
def enriched_parts(terms: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Parameter-free parts ``(P1, P0, beta, scale)`` with ``A = gamma P1 + zeta P0``.

    Columns ``0..K-1``: ``T_1..T_{2K-1}``; columns ``K..K+J-1``: the orthogonalised,
    scaled enrichment functions ``(s_kj - sum_m beta_m T_m) / scale``.
    Rows: test functions ``U_{n-1} sqrt(1-x^2)``, ``n = 1, 3, ..., 2(K+J) - 1``.
    """
    j_count = len(ENRICHMENT)
    size = terms + j_count
    n = 2 * np.arange(size) + 1
    m = 2 * np.arange(terms) + 1
    gram, diag = galerkin_parts(size)
    p0 = np.zeros((size, size))
    p1 = np.zeros((size, size))
    p0[:, :terms] = gram[:, :terms]
    p1[:, :terms] = diag[:, :terms]
    theta, w = _graded_theta_rule(panels=max(48, size))
    st = np.sin(theta)
    test_t = np.cos(np.multiply.outer(theta, n))          # T_n
    test_u = np.sin(np.multiply.outer(theta, n))          # U_{n-1} sqrt(1-x^2)
    cheb = np.cos(np.multiply.outer(theta, m))
    beta = np.zeros((j_count, terms))
    scale = np.ones(j_count)
    for col, (k, j) in enumerate(ENRICHMENT):
        s, ds = singular_function(theta, k, j)
        c0 = test_t.T @ (s * st * w)
        c1 = test_u.T @ (ds * st * w)
        beta[col] = (2.0 / np.pi) * (cheb.T @ (s * w))
        c0 = c0 - p0[:, :terms] @ beta[col]
        c1 = c1 - p1[:, :terms] @ beta[col]
        scale[col] = max(np.abs(c0).max(), np.abs(c1).max())
        p0[:, terms + col] = c0 / scale[col]
        p1[:, terms + col] = c1 / scale[col]
    for a in (p0, p1, beta, scale):
        a.flags.writeable = False
    return p1, p0, beta, scale


@lru_cache(maxsize=1)
def _first_moments() -> np.ndarray:
    """``int_{-1}^{1} x s_kj dx = 2 (F_kj(2) - F_{k+1,j}(2))`` for the enrichment functions."""
    return np.array([2.0 * (_antiderivative(2.0, k, j) - _antiderivative(2.0, k + 1, j))
                     for k, j in ENRICHMENT])


class EnrichedSeries(ChebyshevSeries):
    """``phi = sum_m A_m T_m + sum_kj e_kj s_kj`` (odd ``m``)."""

    method = "spectral"

    def __init__(self, poly: np.ndarray, enrich: np.ndarray, resolution: int):
        super().__init__(poly)
        self.e = np.asarray(enrich, dtype=float)
        self.resolution = resolution

    def slope(self, x) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        th = np.arccos(np.clip(x, -1.0, 1.0))
        out = super().slope(x)
        for e, (k, j) in zip(self.e, ENRICHMENT):
            out = out + e * singular_function(th, k, j)[0]
        return out

    def curvature(self, x) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        th = np.arccos(np.clip(x, -1.0, 1.0))
        out = super().curvature(x)
        inner = np.abs(x) < 1.0
        for e, (k, j) in zip(self.e, ENRICHMENT):
            out = np.where(inner, out + e * np.where(inner, singular_function(th, k, j)[1], 0.0), out)
        return out

    def hilbert_slope_outside(self, x) -> np.ndarray:
        """``H[phi](x)`` for ``|x| > 1``: the polynomial part exactly (:meth:`ChebyshevSeries.hilbert_slope_outside`),
        and each ``s_kj(t) = f(1 - t) - f(1 + t)``, ``f(u) = u^k ln^j u``, as
        ``(1/pi) int_0^2 f(u) (1/(1 - u - x) - 1/(u - 1 - x)) du`` by Gauss-Legendre on panels graded
        geometrically toward both ends (:func:`_end_graded_rule`), where ``f`` is singular and the
        kernel nearly so as ``|x| -> 1``."""
        x = np.abs(np.asarray(x, dtype=float))
        u, w = _end_graded_rule()
        kernel = 1.0 / (1.0 - u - x[..., None]) - 1.0 / (u - 1.0 - x[..., None])
        with np.errstate(divide="ignore", invalid="ignore"):
            f = np.stack([_f(u, k, j) for k, j in ENRICHMENT])          # (J, nodes)
        enrichment = (kernel * w) @ (f.T @ self.e) / np.pi
        return super().hilbert_slope_outside(x) + enrichment

    def opening(self, x) -> np.ndarray:
        """``u2 = -int_x^1 phi``; ``int_x^1 s_kj = F(1-x) - F(2) + F(1+x)``."""
        ax = np.abs(np.asarray(x, dtype=float))
        return super().opening(ax) + enrichment_openings(ax) @ self.e

    @property
    def crack_volume(self) -> float:
        """``Delta V = -2 int x phi dx``: the polynomial part as for :class:`ChebyshevSeries`, and
        ``int x s_kj dx = 2 int_0^2 (1 - t) t^k ln^j t dt = 2 (F_kj(2) - F_{k+1,j}(2))``."""
        return float(super().crack_volume - 2.0 * float(self.e @ _first_moments()))

    @property
    def tip_slope(self) -> float:
        """``phi(1) = sum A_m + sum e_kj s_kj(1)``, ``s_kj(1) = -2^k ln^j 2``."""
        return float(self.a.sum() - sum(e * _f(2.0, k, j) for e, (k, j) in zip(self.e, ENRICHMENT)))


def enrichment_openings(x) -> np.ndarray:
    """``-int_x^1 s_kj`` for each enrichment function (shape ``x.shape + (J,)``)."""
    ax = np.abs(np.asarray(x, dtype=float))
    return -np.stack([_antiderivative(1.0 - ax, k, j) - _antiderivative(2.0, k, j)
                      + _antiderivative(1.0 + ax, k, j) for k, j in ENRICHMENT], axis=-1)


def raw_opening_columns(x, terms: int) -> np.ndarray:
    """``u2`` of each column of the orthogonalised, scaled system (:func:`enriched_parts`)."""
    _, _, beta, scale = enriched_parts(terms)
    poly = ChebyshevSeries.opening_columns(x, terms)
    return np.concatenate([poly, (enrichment_openings(x) - poly @ beta.T) / scale], axis=-1)


def _series(raw: np.ndarray, terms: int) -> EnrichedSeries:
    """The series from the solution vector of the orthogonalised, scaled system."""
    _, _, beta, scale = enriched_parts(terms)
    b = raw[terms:] / scale
    return EnrichedSeries(raw[:terms] - b @ beta, b, terms)


def solve_enriched(terms: int, gamma: float, zeta: float, sigma: float,
                   pressure=None) -> tuple[EnrichedSeries, FactoredSystem]:
    """Assemble and solve the enriched Petrov-Galerkin system; return ``(series, system)``.

    ``pressure``: an even face pressure ``p(x)`` in place of the far field ``sigma``.
    """
    p1, p0, _, _ = enriched_parts(terms)
    system = FactoredSystem(gamma * p1 + zeta * p0)
    if pressure is not None:
        rhs = pressure_rhs(p0.shape[0], pressure)
    else:
        rhs = np.zeros(p0.shape[0])
        rhs[0] = -sigma * np.pi / 2.0
    return _series(system.solve(rhs), terms), system


def scaling_tangent(rep: EnrichedSeries, system: FactoredSystem, gamma: float) -> EnrichedSeries:
    """``d phi / dt`` along the growth path ``gamma e^-t`` (2.7): ``A c_t = gamma P1 c``."""
    terms = rep.resolution
    p1, _, beta, scale = enriched_parts(terms)
    raw = np.concatenate([rep.a + rep.e @ beta, rep.e * scale])
    return _series(system.solve(gamma * (p1 @ raw)), terms)


# ------------------------------------------------------------- the method's interface
def discretise(params, sign: float, resolution: int) -> tuple[EnrichedSeries, FactoredSystem]:
    """The interface of :class:`quasistatic.methods.Method`: (3.41) in the enriched basis."""
    return solve_enriched(resolution, params.gamma0, params.zeta1, params.sigma)


def tangent(rep: EnrichedSeries, system: FactoredSystem, params, sign: float) -> EnrichedSeries:
    """The interface of :class:`quasistatic.methods.Method`: :func:`scaling_tangent`."""
    return scaling_tangent(rep, system, params.gamma0)


def under_pressure(params, sign: float, resolution: int, pressure) -> EnrichedSeries:
    """The optional interface of :class:`quasistatic.methods.Method`: (3.41) under an even face
    pressure ``p(x)`` in place of the far field."""
    return solve_enriched(resolution, params.gamma0, params.zeta1, 0.0, pressure=pressure)[0]
