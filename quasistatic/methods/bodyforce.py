"""The discretisations of the body-force model of Section 3.5 ((3.108)-(3.110)); the model, its kernel
and :class:`~quasistatic.models.bodyforce.BodyForce` are :mod:`quasistatic.models.bodyforce`.

Discretisation.  ``K`` is smooth on the scale ``width`` (the potential's length over ``a``); it
is evaluated by composite Gauss-Legendre in ``theta`` (``a = cos theta``) with panels no wider
than ``width / 2`` and at least ``2 R`` of them, so refining the resolution ``R`` refines the
quadrature and the solver's error estimate covers both (Nystrom).  The kernel itself is
tabulated once per (potential, ``nu``, ``a``) as a piecewise Chebyshev interpolant on panels
graded toward ``s = 0`` and split at the potential's breakpoints (its interpolation error is
``BodyForce.kernel_error``).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from ..models.bodyforce import QUAD_POINTS, BodyForce
from ..numerics.linalg import FactoredSystem
from .chebyshev import CAVEAT as CHEBYSHEV_CAVEAT
from .spectral import galerkin_rule


@lru_cache(maxsize=16)
def _theta_rule(panels: int) -> tuple[np.ndarray, np.ndarray]:
    """Composite Gauss-Legendre on ``theta in (0, pi)``: nodes ``a = cos theta`` and weights of ``da``."""
    g, w = np.polynomial.legendre.leggauss(QUAD_POINTS)
    edges = np.linspace(0.0, np.pi, panels + 1)
    half = 0.5 * (edges[1:] - edges[:-1])
    th = (0.5 * (edges[1:] + edges[:-1])[:, None] + half[:, None] * g).ravel()
    wt = (half[:, None] * w).ravel() * np.sin(th)
    for arr in (th, wt):
        arr.flags.writeable = False
    return np.cos(th), wt


def panels_for(body: BodyForce, resolution: int) -> int:
    """Quadrature panels in ``theta`` for resolution ``R``: at least ``2 R`` and none wider than
    ``width / 2`` in ``a``."""
    return int(max(2 * resolution, math.ceil(2.0 * math.pi / (0.5 * body.width)), 16))


def operator_columns(body: BodyForce, x: np.ndarray, openings, resolution: int) -> np.ndarray:
    """``K[u2_n](x_j)`` for the basis openings ``openings(a) -> (len(a), terms)``."""
    a, w = _theta_rule(panels_for(body, resolution))
    return (body.matrix(np.asarray(x, float), a) * w) @ openings(a)


# ------------------------------------------------------------------- bases and solvers

class SingularSeries:
    """``phi = sum c_n T_n(x) / sqrt(1 - x^2)`` (odd ``n``): the weighted basis of the body-force
    model without surface tension, ``H[phi] = sum c_n U_{n-1}`` (3.46),
    ``u2 = -sum c_n sin(n theta) / n``.  The square-root tip singularity is in the span; its
    strength is ``sum c_n``."""

    method = "weighted"

    def __init__(self, coefficients: np.ndarray):
        self.c = np.asarray(coefficients, dtype=float)
        self.n = 2 * np.arange(self.c.size) + 1
        self.resolution = int(self.c.size)

    def slope(self, x) -> np.ndarray:
        x = np.asarray(x, float)
        th = np.arccos(np.clip(x, -1.0, 1.0))
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.cos(np.multiply.outer(th, self.n)) @ self.c / np.sin(th)

    def opening(self, x) -> np.ndarray:
        th = np.arccos(np.clip(np.abs(np.asarray(x, float)), -1.0, 1.0))
        return -(np.sin(np.multiply.outer(th, self.n)) / self.n) @ self.c

    def curvature(self, x) -> np.ndarray:
        """``phi' = (d phi / d theta) / (-sin theta)`` with ``phi = sum c_n cos(n theta) / sin theta``:
        ``phi' = sum c_n (n sin(n theta) sin theta + cos(n theta) cos theta) / sin^3 theta``."""
        x = np.asarray(x, float)
        th = np.arccos(np.clip(x, -1.0, 1.0))
        nt = np.multiply.outer(th, self.n)
        st, ct = np.sin(th)[..., None], np.cos(th)[..., None]
        with np.errstate(divide="ignore", invalid="ignore"):
            return ((self.n * np.sin(nt) * st + np.cos(nt) * ct) / st**3) @ self.c

    @property
    def crack_volume(self) -> float:
        """``2 int u2 = -2 sum c_n int_0^pi sin(n t) sin t dt / n = -pi c_1``."""
        return float(-np.pi * self.c[0])

    @property
    def intensity(self) -> float:
        """``lim u2 / sqrt(2 (1 - x))`` at the tip: ``-sum c_n``."""
        return float(-self.c.sum())

    @property
    def tip_slope(self) -> float:
        return -math.copysign(math.inf, self.intensity) if self.intensity else 0.0

    @property
    def tip_curvature(self) -> float:
        return self.tip_slope


def _collocation_theta(terms: int) -> np.ndarray:
    return (2 * np.arange(1, terms + 1) - 1) * np.pi / (4 * terms)


def _singular_openings(terms: int):
    n = 2 * np.arange(terms) + 1
    return lambda a: -np.sin(np.multiply.outer(np.arccos(np.clip(np.abs(a), -1, 1)), n)) / n


def solve_singular(terms: int, zeta1: float, sigma: float, body: BodyForce):
    """(3.108) with ``gamma~ = 0`` by collocation at ``theta_j = (2j - 1) pi / (4 K)``."""
    th = _collocation_theta(terms)
    n = 2 * np.arange(terms) + 1
    u = np.sin(np.multiply.outer(th, n)) / np.sin(th)[:, None]
    kcols = operator_columns(body, np.cos(th), _singular_openings(terms), terms)
    system = FactoredSystem(zeta1 * u + kcols)
    return SingularSeries(system.solve(np.full(terms, -sigma))), system


def solve_chebyshev_body(terms: int, gamma: float, zeta: float, sigma: float, body: BodyForce):
    """(3.108) with ``gamma~ > 0``: the Galerkin system of :mod:`quasistatic.methods.chebyshev` plus
    ``(1/zeta) <U_{n-1} sqrt(1-x^2), K[u2_m]>`` (docs/potentials.md, (P15)), by Gauss-Chebyshev of
    the second kind with ``4 K`` points."""
    from .chebyshev import ChebyshevSeries, galerkin_system
    matrix, rhs = galerkin_system(terms, gamma, zeta, sigma)
    theta, proj = galerkin_rule(terms)
    kcols = operator_columns(body, np.cos(theta), lambda a: ChebyshevSeries.opening_columns(a, terms), terms)
    system = FactoredSystem(matrix + (proj @ kcols) / zeta)
    return ChebyshevSeries(system.solve(rhs)), system


def solve_enriched_body(terms: int, gamma: float, zeta: float, sigma: float, body: BodyForce):
    """(3.108) with ``gamma~ > 0`` in the enriched basis of :mod:`quasistatic.methods.enriched` (its
    Petrov-Galerkin rows ``<U_{n-1} sqrt(1-x^2), .>`` applied to ``K[u2]`` of every column)."""
    from .enriched import _series, enriched_parts, raw_opening_columns
    p1, p0, _, _ = enriched_parts(terms)
    size = p0.shape[0]
    theta, proj = galerkin_rule(size)
    kmat = proj @ operator_columns(body, np.cos(theta), lambda a: raw_opening_columns(a, terms), terms)
    system = FactoredSystem(gamma * p1 + zeta * p0 + kmat)
    rhs = np.zeros(size)
    rhs[0] = -sigma * np.pi / 2.0
    return _series(system.solve(rhs), terms), system


def solve_weighted_body(terms: int, zeta1: float, zeta2: float, gamma0: float, gamma1: float,
                        sigma: float, sign: float, method: str, body: BodyForce):
    """(3.109)-(3.110) (either shear sign): the weighted-Chebyshev systems of
    :mod:`quasistatic.methods.spectral` plus the collocated or projected ``K[u2_n]``.  The series keeps
    ``int_0^pi K[phi](cos t) dt`` from the same columns (:func:`b0_body_term`): the midpoint rule of the
    collocation points (``K`` even), or the Galerkin rule's uniform points with the tip's ``K(1)`` as the
    trapezoidal rule's ends; both spectrally accurate for the smooth periodic ``K[phi](cos t)``."""
    from .spectral import WeightedChebyshev, collocation_parts, galerkin_parts

    def columns(a):
        return WeightedChebyshev.opening_columns(a, terms)
    if method == "spectral":
        a0, a1, a2 = collocation_parts(terms)
        x = np.cos(_collocation_theta(terms))
        kcols = operator_columns(body, x, columns, terms)
        kmat = kcols
        rhs = np.full(terms, -sigma)
    else:
        a0, a1, a2 = galerkin_parts(terms)
        theta, proj = galerkin_rule(terms)
        kcols = operator_columns(body, np.cos(theta), columns, terms)
        kmat = proj @ kcols
        rhs = np.zeros(terms)
        rhs[0] = -sigma * np.pi / 2.0
    system = FactoredSystem(zeta1 * a0 + gamma0 * a1 + sign * zeta2 * gamma1 * a2 + kmat)
    rep = WeightedChebyshev(system.solve(rhs), method)
    values = kcols @ rep.c
    if method == "spectral":
        rep.kernel_integral = float(np.pi / terms * values.sum())
    else:
        tip = float(operator_columns(body, np.ones(1), columns, terms)[0] @ rep.c)
        rep.kernel_integral = float(np.pi / (values.size + 1) * (values.sum() + tip))
    return rep, system


def b0_body_term(rep, params, sign: float) -> float:
    """The body force's part of ``b0`` by (B0) (:mod:`quasistatic.methods.spectral`): in (3.109)-(3.110)
    ``K[phi]`` joins the right-hand side ``F`` of ``s zeta2 gamma1 H[phi''] = F``, so the inversion (3.49)
    adds ``-(1/(pi sqrt2 s zeta2 gamma1)) int_0^pi K[phi](cos t) dt`` to (B0) of the equation without it
    (docs/planefield.md, (F23)); the integral is the one :func:`solve_weighted_body` kept from its own
    columns of ``K``, so it costs no second application of the operator."""
    return -rep.kernel_integral / (np.pi * math.sqrt(2.0) * sign * params.zeta2 * params.gamma1)


# ------------------------------------------------------------- the method's interface
#: the caveats of the bases without a body force, which hold with it too
CAVEATS = {"chebyshev": CHEBYSHEV_CAVEAT}


def discretise(params, sign: float, resolution: int, variant: str, body: BodyForce) -> tuple:
    """The interface of :class:`quasistatic.methods.Method` with a body force: ``variant`` names the
    basis (``weighted``: :func:`solve_singular`; ``enriched``, ``chebyshev``: the constant model's;
    ``spectral``, ``galerkin``: the curvature model's)."""
    if variant == "weighted":
        return solve_singular(resolution, params.zeta1, params.sigma, body)
    if variant in ("enriched", "chebyshev"):
        solver = solve_enriched_body if variant == "enriched" else solve_chebyshev_body
        return solver(resolution, params.gamma0, params.zeta1, params.sigma, body)
    return solve_weighted_body(resolution, params.zeta1, params.zeta2, params.gamma0, params.gamma1,
                               params.sigma, sign, variant, body)


def tangent(rep, system, params, sign: float):
    """Not derived: the energy quantities of the body-force model are not (README, Limits)."""
    raise NotImplementedError("the energy quantities are not derived for the body-force model (Section 3.5)")


def start(params, sign: float, tol: float, first: int, cap: int) -> tuple[int, None]:
    """As the weighted basis's :func:`quasistatic.methods.spectral.start`: the printed operator's
    ``k*`` (0 for every other model and sign) bounds the first resolution from below."""
    from .spectral import start as weighted_start
    return weighted_start(params, sign, tol, first, cap)


def unestimated(params, sign: float, rep) -> str:
    """As :func:`quasistatic.methods.spectral.unestimated`: fewer terms than ``k*``."""
    from .spectral import unestimated as weighted_unestimated
    return weighted_unestimated(params, sign, rep)
