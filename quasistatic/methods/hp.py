"""Constant surface tension (3.41) by hp collocation on a mesh graded geometrically to the tips.

Why.  As ``eps = gamma / zeta`` falls, the solution of (3.41) is LEFM's away from the tips and
turns, in a layer of width ``~ eps`` at each tip, into the finite tip angle ``phi(1)`` with the
``(1-x)^k ln^j(1-x)`` terms of :mod:`quasistatic.methods.enriched` (E1), whose coefficients grow like
``eps^-k``.  Global series then need more terms as ``eps`` falls.  Piecewise polynomials on a
mesh graded geometrically toward ``x = 1`` (ratio ``q``, down to ``q^L < eps * 1e-7``) resolve the
layer and the logarithms at a cost that grows only like ``log(1/eps)`` (the hp-FEM argument:
exponential convergence in the degree ``p`` on geometric meshes for such singular functions).

Method (docs/hp.md).  ``phi`` is odd, so only ``[0, 1]`` is meshed, with nodes ``0, 1 - q, ...,
1 - q^L, 1``.  On each element ``r = m + h s``, ``s in [-1, 1]``, ``phi`` is a polynomial of degree
``p`` in the hierarchical basis ``(1 - s)/2``, ``(1 + s)/2``, ``P_k(s) - P_{k-2}(s)`` (``k = 2..p``),
continuous across elements, ``phi(0) = 0``; the tip value ``phi(1)`` is an unknown.  For odd
``phi``::

    H[phi](x) = (1/pi) int_0^1 phi(r) (1/(r - x) + 1/(r + x)) dr,

and on one element ``int P_k(s) / (s - y) ds = -2 Q_k(y)`` (Legendre functions of the second
kind; principal value on the cut), by the three-term recurrence, forward for ``|y| <= 1.05`` and
backward (Miller) beyond, where the forward recurrence loses the minimal solution
(:mod:`quasistatic.numerics.legendre`).  The equation
``gamma phi' + zeta H[phi] = -sigma`` is collocated at the ``p`` Gauss points of each element.

On the last element ``phi`` also has ``c s ln(s/rho)`` (``s = 1 - x``, ``rho`` the element's size):
the ``(1-x) ln(1-x)`` term of the tip expansion, which no polynomial there follows.  Without it
the error of ``phi(1)`` fell only like the smallest element; with it the grading may stop 1e3
below the layer (:data:`DEPTH`).  Its transform is closed form (:func:`tip_log_moment`), and the
last element has ``p + 1`` collocation points: ``L p + 1`` unknowns and equations.
``resolution`` is ``p``.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from numpy.polynomial import legendre as leg

from ..numerics.legendre import legendre_q
from ..numerics.linalg import FactoredSystem, equilibrated, solve_equilibrated
from ..numerics.partscache import persistent

#: the mesh ratio and how far below the layer width the grading goes: with the last element's
#: enrichment the error of phi(1) falls like (q^L / eps)^(5/2) (about 1e-11 at q^L = 1e-3 eps,
#: measured at gamma0 = 1e-2 and 1e-4; without it, only like 1.5e-3 q^L / eps), docs/hp.md
RATIO = 0.15
#: breakpoints of a face load closer than this (in x, on the scaled crack) to another node are
#: merged with it (:mod:`quasistatic.methods.hpload`), so a point force may act up to this far
#: from where it was asked
MERGE = 1e-13
DEPTH = 1e-3


#: the smallest element, ``q^L``, stays above this.  The mesh and the collocation points are
#: distances from the tip, exact at any depth (in ``x`` they rounded near 1, which put a noise of
#: about ``1e-21 / q^L`` on ``phi(1)`` and stopped the grading at 1e-10).  What limits it now is the
#: condition number, which grows like ``(zeta/gamma)^(1/2)`` (the tip slope's size): 4e4 at
#: ``gamma0 = 1e-8``, 2e6 at ``1e-11`` (measured), so the estimate's floor of 10 cond eps
#: (:data:`TAIL_FLOOR`) passes 1e-10 near ``gamma0 = 3e-9`` and is 4e-9 at
#: ``1e-11``, though the error against a deeper mesh stays near 3e-12 to ``1e-10``; deeper grading
#: would buy estimates no better than that floor (README, Limits)
SMALLEST = 1e-14


def _wanted_levels(eps: float) -> int:
    return math.ceil(math.log(min(eps, 1.0) * DEPTH) / math.log(RATIO) - 1e-9)


def levels_for(eps: float) -> int:
    """The number of geometric levels ``L``: ``q^L <= min(eps, 1) * DEPTH``, and ``q^L >= SMALLEST``."""
    return max(2, min(_wanted_levels(eps), math.floor(math.log(SMALLEST) / math.log(RATIO))))


def mesh_floor_reached(eps: float) -> bool:
    """Whether the grading stopped at :data:`SMALLEST` above ``eps * DEPTH``: the error of the
    grading, which no change of ``p`` shows, is then not estimated."""
    return _wanted_levels(eps) > levels_for(eps)


#: the tip slope's relative error at degree 8 (the largest for gamma0/zeta1 from 3e-2 down to 1e-5)
#: and its fall per step of 4 in the degree (0.011-0.02), measured (docs/hp.md)
ERROR_AT_8 = 2e-5
FALL_PER_STEP = 0.015


def start_degree(tol: float) -> int:
    """Where the ``tol`` loop starts: the first of ``8, 12, 16, ...`` at which the measured
    convergence (:data:`ERROR_AT_8`, :data:`FALL_PER_STEP`) puts the error below ``tol``.  Only the
    start: the loop's estimate (degrees ``p - 8, p - 4, p``) decides, and climbs on if it must."""
    steps = math.log(tol / ERROR_AT_8) / math.log(FALL_PER_STEP)
    return 8 + 4 * max(0, math.ceil(steps - 1e-9))


def tip_distances(levels: int) -> np.ndarray:
    """The nodes as distances ``1 - x`` from the tip: ``1, q, q^2, ..., q^L, 0`` (``x = 0`` first)."""
    return np.concatenate([RATIO ** np.arange(levels + 1), [0.0]])


class TipMesh:
    """The elements between the nodes ``dist`` (distances from the tip, :func:`tip_distances`):
    midpoints ``dm`` and half-widths ``h`` as distances, so that ``x = 1 - dm + h s`` on element
    ``e``; shared by both hp methods' assembly and series."""

    def __init__(self, dist: np.ndarray):
        self.dist = dist
        self.dm = 0.5 * (dist[:-1] + dist[1:])
        self.h = 0.5 * (dist[:-1] - dist[1:])
        self._increasing = dist[::-1].copy()

    def element(self, r: np.ndarray, nearer_tip: bool) -> tuple:
        """``(element, local s)`` of the points at distances ``r``; at a node, the element nearer
        the tip (``nearer_tip``) or the one farther from it."""
        ne = self.h.size
        side = "left" if nearer_tip else "right"
        e = np.clip(ne - np.searchsorted(self._increasing, r, side=side), 0, ne - 1)
        return e, (self.dm[e] - r) / self.h[e]


#: points within this (in the local coordinate) of an element end are at the end: the logs dropped
#: there cancel only if both neighbours drop the same one
END = 1e-12


def _harmonic(kmax: int) -> np.ndarray:
    return np.concatenate([[0.0], np.cumsum(1.0 / np.arange(1, kmax + 1))])


def _q_finite(y: np.ndarray, h, kmax: int) -> np.ndarray:
    """``Q_k(y)``, and at ``|y| = 1`` the finite part with ``ln|r - x|`` dropped:
    ``Q_k = P_k Q_0 - W_{k-1}``, ``W_{k-1}(+-1) = (+-1)^(k-1) H_k``, ``Q_0 -> +-ln(2h)/2``
    (``h``: the half-width of each ``y``'s element, broadcast against ``y``)."""
    end = np.abs(np.abs(y) - 1.0) <= END          # at an element end, up to the rounding of x
    y = np.where(end, np.sign(y), y)
    q = legendre_q(np.where(end, 0.5, y), kmax)
    if np.any(end):
        k = np.arange(kmax + 1)
        sy = np.sign(y[end])[:, None]
        logs = np.log(2.0 * np.broadcast_to(np.asarray(h, float), y.shape)[end])[:, None]
        q[end] = sy ** k * (sy * 0.5 * logs) - sy ** (k - 1) * _harmonic(kmax)[None, :]
    return q


def element_moments(r: np.ndarray, dm, h, kmax: int) -> np.ndarray:
    """``int_e P_k(s) (1/(t - x) + 1/(t + x)) dt`` for ``k = 0..kmax`` at ``x = 1 - r`` (rows), over
    the element of half-width ``h`` whose midpoint lies ``dm`` from the tip (``s = (dm - (1 - t))/h``)
    and its mirror image: the transform of an odd function's piece.  ``y = (dm - r)/h`` is formed
    from distances, exact however small the element.  At an element end the finite part
    (:func:`_q_finite`): the dropped logs cancel between neighbours (where the function is
    continuous) and at ``x = 0, 1`` (where it vanishes).  ``dm``, ``h`` may be arrays (one per
    element): the moments of every element then come from one evaluation of the recurrences,
    shape ``(elements, r.size, kmax + 1)``."""
    dm, h = np.asarray(dm, float)[..., None], np.asarray(h, float)[..., None]
    y = np.stack(np.broadcast_arrays((dm - r) / h, (r + dm - 2.0) / h))
    q = _q_finite(y, h, kmax)
    return -2.0 * (q[0] + q[1])


_SERIES = np.arange(60)


#: the far series' bands: beyond |y| = bound, this many terms reach rounding (|y|^-terms < 1e-17)
_BANDS = ((1e4, 5), (64.0, 10), (16.0, 15), (2.0, 58))


def _far_series(y: np.ndarray) -> np.ndarray:
    """``sum_j y^-(j+1) / (j+2)^2`` by Horner's rule in ``w = 1/y``, with as many terms as the band
    of ``|y|`` needs (:data:`_BANDS`); the terms of ``|y| > 2`` fall at least like ``2^-j``."""
    out = np.empty_like(y)
    ay = np.abs(y)
    done = np.zeros(y.shape, dtype=bool)
    for bound, terms in _BANDS:
        sel = (ay > bound) & ~done
        if not sel.any():
            continue
        w = 1.0 / y[sel]
        acc = np.zeros_like(w)
        for j in range(terms - 1, -1, -1):
            acc = acc * w + 1.0 / (j + 2.0) ** 2
        out[sel] = acc * w
        done |= sel
    return out


def tip_log_moment(y: np.ndarray) -> np.ndarray:
    """``K(y) = int_0^1 u ln u / (u - y) du`` (principal value for ``0 < y < 1``): ``-1 + y J(y)``
    with ``J(y) = PV int_0^1 ln u/(u - y) du = ln y ln|1/y - 1| + pi^2/6 - spence(1/y)`` (``y > 0``),
    ``-(ln|y| ln(1 + c) + ln c ln(1 + c) + spence(1 + c))``, ``c = 1/|y|`` (``y < 0``), and for
    ``|y| > 2`` the series ``sum_j y^-(j+1) / (j+2)^2`` (``spence(z) = int_1^z ln t/(1-t) dt``)."""
    from scipy.special import spence
    y = np.asarray(y, float)
    out = np.empty_like(y)
    big = np.abs(y) > 2.0
    out[big] = _far_series(y[big])
    pos = ~big & (y > 0.0)
    yp = y[pos]
    with np.errstate(divide="ignore", invalid="ignore"):
        jp = np.where(yp == 1.0, math.pi**2 / 6.0 - spence(1.0),
                      np.log(yp) * np.log(np.abs(1.0 / yp - 1.0)) + math.pi**2 / 6.0 - spence(1.0 / yp))
    out[pos] = -1.0 + yp * jp
    neg = ~big & (y < 0.0)
    yn = -y[neg]
    c = 1.0 / yn
    out[neg] = -1.0 - yn * (np.log(yn) * np.log1p(c) + np.log(c) * np.log1p(c) + spence(1.0 + c))
    out[~big & (y == 0.0)] = -1.0
    return out


def _enrichment(r: np.ndarray, rho: float) -> tuple:
    """The last element's function ``v = s ln(s/rho)``, ``s = 1 - |x| < rho`` (odd in ``x``, 0 beyond
    the element), with its slope ``v'`` and transform ``H[v]`` at the points ``x >= 0`` whose
    distances from the tip are ``r = 1 - x``:
    ``H[v](x) = -(rho/pi) (K(s/rho) + K((2 - s)/rho))`` (:func:`tip_log_moment`, both halves)."""
    s = np.asarray(r, float)
    inside = (s > 0.0) & (s < rho)
    with np.errstate(divide="ignore", invalid="ignore"):
        logs = np.log(np.where(inside, s, rho) / rho)
    v = np.where(inside, s * logs, 0.0)
    dv = np.where(inside, -(logs + 1.0), 0.0)
    dv = np.where(s == 0.0, np.inf, dv)
    hv = -(rho / math.pi) * (tip_log_moment(s / rho) + tip_log_moment((2.0 - s) / rho))
    return v, dv, hv


@lru_cache(maxsize=8)
def _shape_coefficients(p: int) -> np.ndarray:
    """Legendre coefficients (rows ``P_0..P_p``) of the local shape functions (columns): left and
    right vertex, then the bubbles ``P_k - P_{k-2}``."""
    s = np.zeros((p + 1, p + 1))
    s[0, 0], s[1, 0] = 0.5, -0.5
    s[0, 1], s[1, 1] = 0.5, 0.5
    for k in range(2, p + 1):
        s[k, k], s[k - 2, k] = 1.0, -1.0
    s.flags.writeable = False
    return s


def _dofs(elements: int, p: int) -> np.ndarray:
    """Global index of each element's local shape functions; ``-1`` for ``phi(0) = 0``.
    Vertex ``j`` (node ``j``, ``j = 1..L+1``) is unknown ``j - 1``; bubbles follow."""
    out = np.empty((elements, p + 1), dtype=int)
    for e in range(elements):
        out[e, 0] = e - 1                      # left vertex (node e); node 0 is fixed
        out[e, 1] = e                          # right vertex (node e + 1)
        out[e, 2:] = elements + e * (p - 1) + np.arange(p - 1)
    return out


@persistent(maxsize=16)
def parts(levels: int, p: int) -> tuple:
    """``(A1, A0, dist, dofs, points)``: ``A = gamma A1 + zeta A0`` collocates ``phi'`` and
    ``H[phi]`` at the Gauss points (``p`` per element, ``p + 1`` on the last, for the enrichment's
    coefficient, the last unknown); ``dist`` are the nodes and ``points`` the collocation points as
    distances from the tip (:func:`tip_distances`: exact however small the elements, where ``x``
    would round to 1).  Cached per mesh and degree (the mesh depends on ``eps`` only through its
    number of levels)."""
    dist = tip_distances(levels)
    ne = dist.size - 1
    mesh = TipMesh(dist)
    dm, h = mesh.dm, mesh.h
    g, _ = leg.leggauss(p)
    gl, _ = leg.leggauss(p + 1)
    # x = 1 - dm + h s, so the distance of local point s is dm - h s
    r = np.concatenate([(dm[:-1, None] - h[:-1, None] * g).ravel(), dm[-1] - h[-1] * gl])
    shape = _shape_coefficients(p)
    dshape = leg.legder(shape, axis=0)                            # d/ds, rows P_0..P_{p-1}
    dofs = _dofs(ne, p)
    n = ne * p + 1
    a1 = np.zeros((n, n))
    a0 = np.zeros((n, n))
    # phi' at the points of its own element
    for e in range(ne):
        rows = slice(e * p, (e + 1) * p + (1 if e == ne - 1 else 0))
        dvals = leg.legvander(gl if e == ne - 1 else g, p - 1) @ dshape     # (points, p+1)
        cols = dofs[e]
        keep = cols >= 0
        a1[rows, cols[keep]] += dvals[:, keep] / h[e]
    # H[phi] at every point from every element, both halves of the odd function
    moments = element_moments(r, dm, h, p)                        # (elements, n, p+1)
    for e in range(ne):
        block = (moments[e] @ shape) / np.pi                      # (n, p+1)
        cols = dofs[e]
        keep = cols >= 0
        a0[:, cols[keep]] += block[:, keep]
    _, a1[:, -1], a0[:, -1] = _enrichment(r, 2.0 * h[-1])
    # Fortran order: gamma A1 + zeta A0 is then in the layout of getrf's workspace (linalg.equilibrated)
    a1, a0 = np.asfortranarray(a1), np.asfortranarray(a0)
    for arr in (a1, a0, dist, dofs, r):
        arr.flags.writeable = False
    return a1, a0, dist, dofs, r


class HpSeries:
    """``phi`` on the graded mesh (module docstring): nodal values and bubble coefficients."""

    method = "hp"

    def __init__(self, raw: np.ndarray, dist: np.ndarray, dofs: np.ndarray, p: int):
        self.raw = np.asarray(raw, float)
        self.dist, self.dofs, self.p = dist, dofs, p
        #: the nodes in x (those within rounding of the tip coincide with it)
        self.nodes = 1.0 - dist
        self.resolution = p
        full = np.concatenate([self.raw, [0.0]])                  # index -1 -> phi(0) = 0
        self.coef = _shape_coefficients(p) @ full[dofs].T         # (p+1, elements) Legendre coefficients
        self.mesh = TipMesh(dist)
        self._dm, self._h = self.mesh.dm, self.mesh.h
        #: the last element's enrichment: phi += c s ln(s/rho), s = 1 - |x| < rho (module docstring)
        self.c_tip, self.rho = float(self.raw[-1]), float(2.0 * self._h[-1])

    def _tip_part(self, x, which: int) -> np.ndarray:
        """``c v`` (``which = 0``) or ``c v'`` (1) of the enrichment at ``|x|``, flattened."""
        return self.c_tip * _enrichment(1.0 - np.abs(np.asarray(x, float)).ravel(), self.rho)[which]

    def _locate(self, x):
        """``(|x|, element, local s)``; at a node, the element nearer the tip."""
        ax = np.abs(np.asarray(x, float)).ravel()
        e, s = self.mesh.element(1.0 - ax, nearer_tip=True)
        return ax, e, s

    def _series(self, x, coef, degree: int) -> np.ndarray:
        """``sum_k coef[k, e(x)] P_k(s(x))`` at every ``x`` (flattened)."""
        _, e, s = self._locate(x)
        return np.einsum("ik,ki->i", leg.legvander(s, degree), coef[:, e])

    def slope(self, x) -> np.ndarray:
        x = np.asarray(x, float)
        return (np.sign(x).ravel() * (self._series(x, self.coef, self.p) + self._tip_part(x, 0))).reshape(x.shape)

    def curvature(self, x) -> np.ndarray:
        """``phi'``; log-singular at the tips (infinite there), as for the constant model."""
        x = np.asarray(x, float)
        _, e, _ = self._locate(x)
        with np.errstate(invalid="ignore"):
            vals = self._series(x, leg.legder(self.coef, axis=0), self.p - 1) / self._h[e] + self._tip_part(x, 1)
        return np.where(np.abs(x) >= 1.0, np.copysign(np.inf, self.tip_slope), vals.reshape(x.shape))

    def opening(self, x) -> np.ndarray:
        """``u2(x) = -int_x^1 phi``: element integrals of the Legendre series (exact)."""
        x = np.asarray(x, float)
        _, e, _ = self._locate(x)
        integ = leg.legint(self.coef, axis=0, lbnd=-1.0)          # int_{-1}^{s} per element
        whole = leg.legval(1.0, integ) * self._h                  # each element's integral
        tail = np.concatenate([np.cumsum(whole[::-1])[::-1], [0.0]])   # int from node e to 1
        partial = self._series(x, integ, self.p + 1) * self._h[e]
        # the enrichment: int_x^1 c v = c F(min(s, rho)), F(s) = s^2 ln(s/rho)/2 - s^2/4
        s = np.clip(1.0 - np.abs(x).ravel(), 0.0, self.rho)
        with np.errstate(divide="ignore", invalid="ignore"):
            f = np.where(s > 0.0, 0.5 * s * s * np.log(s / self.rho) - 0.25 * s * s, 0.0)
        return np.where(np.abs(x) <= 1.0, (-(tail[e] - partial) - self.c_tip * f).reshape(x.shape), 0.0)

    def slope_sides(self, t: float) -> tuple[float, float]:
        """``phi`` just left and just right of ``x = t`` (``0 <= t < 1``) on the half crack: at a node
        of the mesh (a point force's, where ``phi`` jumps by ``-P / gamma0``, (C1); within ``2 MERGE``)
        the end values of the two elements that meet there, which run from the centre (``dist = 1``)
        to the tip; at the centre ``phi(0-) = -phi(0+)`` (``phi`` is odd).  Elsewhere ``phi(t)``
        twice.  The tip enrichment, continuous, is the same on both sides."""
        j = int(np.argmin(np.abs(self.dist - (1.0 - t))))
        if abs(self.dist[j] - (1.0 - t)) > 2.0 * MERGE or j == self.dist.size - 1:
            here = float(self.slope(np.array(t)))
            return here, here
        tip = float(self._tip_part(np.array([t]), 0)[0])
        right = float(self.coef[:, j] @ (-1.0) ** np.arange(self.p + 1)) + tip          # s = -1: x = t+
        left = float(self.coef[:, j - 1].sum()) + tip if j > 0 else -right                # s = +1: x = t-
        return left, right

    @property
    def tip_slope(self) -> float:
        return float(self.raw[self.dist.size - 2])

    @property
    def tip_curvature(self) -> float:
        return -math.inf if self.tip_slope < 0 else math.inf

    @property
    def crack_volume(self) -> float:
        """``Delta V = -4 int_0^1 x phi dx`` (both faces), Gauss-Legendre per element (exact), and the
        enrichment's part in closed form."""
        g, w, van = _volume_rule(self.p)
        x = 1.0 - (self._dm[:, None] - self._h[:, None] * g)
        vals = (van @ self.coef).T                                 # (elements, points)
        # int_0^1 x c v dx = c rho^2 (rho/9 - 1/4)
        tip = self.c_tip * self.rho**2 * (self.rho / 9.0 - 0.25)
        return float(-4.0 * (np.sum(self._h[:, None] * w * x * vals) + tip))

    def shear(self, x) -> np.ndarray:
        return np.zeros_like(np.asarray(x, float))


@lru_cache(maxsize=16)
def _volume_rule(p: int) -> tuple:
    """Gauss-Legendre with ``p + 2`` points and the Legendre values there (exact for ``x phi``)."""
    g, w = leg.leggauss(p + 2)
    return g, w, leg.legvander(g, p)


def solve_hp(p: int, gamma: float, zeta: float, sigma: float, levels: int | None = None):
    """Solve (3.41) at degree ``p`` on the mesh for ``eps = gamma / zeta`` (or on ``levels``
    levels, a deeper grading for reference solutions): ``(series, system)``.
    Rows and columns are equilibrated (:func:`quasistatic.numerics.linalg.equilibrated`): the ``phi'`` rows
    carry ``1/h`` over element sizes spanning many decades, and the enrichment's coefficient grows
    like ``1/eps``; the condition number is then the problem's."""
    a1, a0, dist, dofs, _ = parts(levels_for(gamma / zeta) if levels is None else levels, p)
    system = equilibrated(gamma * a1 + zeta * a0)
    raw = solve_equilibrated(system, np.full(a0.shape[0], -sigma))
    return HpSeries(raw, dist, dofs, p), system


def scaling_tangent(rep: HpSeries, system: FactoredSystem, gamma: float, zeta: float) -> HpSeries:
    """``d phi / dt`` along ``gamma e^-t`` at a fixed mesh: ``A c_t = gamma A1 c``."""
    a1, _, dist, dofs, _ = parts(rep.dist.size - 2, rep.p)
    return HpSeries(solve_equilibrated(system, gamma * (a1 @ rep.raw)), dist, dofs, rep.p)


# ------------------------------------------------------------- the method's interface
#: the estimates are never below this many times ``condition number * eps`` (relative): near that
#: floor of rounding (``cond * eps`` = 1e-12 to 4e-12) and of the grading (at most 3e-12 against a
#: mesh three levels deeper) the convergence in the degree slows, and the tail underestimated
#: (6.6e-12 against 2.2e-12 at gamma0 = 0.05, p = 20; docs/hp.md)
TAIL_FLOOR = 10.0


def discretise(params, sign: float, resolution: int) -> tuple[HpSeries, FactoredSystem]:
    """The interface of :class:`quasistatic.methods.Method`: (3.41) at degree ``resolution``."""
    return solve_hp(resolution, params.gamma0, params.zeta1, params.sigma)


def tangent(rep: HpSeries, system: FactoredSystem, params, sign: float) -> HpSeries:
    """The interface of :class:`quasistatic.methods.Method`: :func:`scaling_tangent`."""
    return scaling_tangent(rep, system, params.gamma0, params.zeta1)


def start(params, sign: float, tol: float, first: int, cap: int) -> tuple[int, int | None]:
    """The tol loop's first degree (:func:`start_degree`), and the one fixed degree where the mesh
    floor is reached (the grading's error, which no degree shows, is not estimated there: climbing
    in the degree would only cost time)."""
    first = min(cap, start_degree(tol))
    return first, (first if mesh_floor_reached(params.gamma0 / params.zeta1) else None)


def estimate_floor(system: FactoredSystem) -> float:
    """The relative floor of the estimates: ``TAIL_FLOOR * condition number * eps``."""
    return TAIL_FLOOR * system.condition_number * np.finfo(float).eps


def unestimated(params, sign: float, rep) -> str:
    """Why no error estimate is possible (empty where it is): the mesh floor is reached."""
    if mesh_floor_reached(params.gamma0 / params.zeta1):
        return (f"tol not met: the mesh graded to the tips stops at elements of {SMALLEST:g} "
                f"(below, the condition number would floor any estimate), above what gamma0/zeta1 = "
                f"{params.gamma0 / params.zeta1:.3g} needs; its error is not estimated (README, Limits)")
    return ""
