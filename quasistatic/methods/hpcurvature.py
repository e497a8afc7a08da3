"""Curvature-dependent tension (3.61), consistent shear sign, by hp collocation for ``psi = phi''``
on a mesh graded geometrically to the tips, with the tip singularity as one enrichment.

Why.  With the consistent sign ``s = -1`` the symbol of (3.61), ``i sgn(k) (zeta1 + zeta2 gamma1 k^2)
+ i gamma0 k``, has no real root; its roots ``k`` give the tip layers, the thinner of width
``delta = 1 / max|k|`` (``~ zeta2 gamma1 / gamma0`` as ``gamma1 -> 0``).  The weighted Chebyshev
basis of :mod:`quasistatic.methods.spectral` resolves that layer only with ``K ~ delta^(-1/2)`` terms
(issue 13: ``tol = 1e-8`` needs ``K ~ 2048`` at ``gamma1 = 1e-4``).  Here the cost grows like
``log(1/delta)`` (docs/hp.md, "The curvature model").

Representation (odd ``psi``; only ``[0, 1]`` is meshed, nodes of :func:`quasistatic.methods.hp.tip_distances`)::

    psi(x) = b (w(x) + t(x) / sqrt2) + p(x),   w(x) = (1 - x)^(-1/2) - (1 + x)^(-1/2),      (H1)

``t`` the hat function of the tip node (1 at ``x = 1``, 0 at the other nodes), ``p`` continuous and
piecewise polynomial of degree ``p`` (hierarchical Legendre basis) with ``p(0) = 0`` (oddness) and
``p(1) = 0``.  Near the tip the exact ``psi`` is ``(1-x)^(-1/2) (a0 + a1 (1-x) + a1' (1-x) ln(1-x)
+ ...)`` (the weighted series of :mod:`quasistatic.methods.spectral`): its regular part vanishes at the
tip, and so does the regular part ``-(1+x)^(-1/2) + 1/sqrt2`` of ``b``'s function (a regular part
``v != 0`` there would make ``H[psi]`` log-infinite, ``(v/pi) ln(1-x)``).  So ``b = b0``.  Then,
exactly::

    phi'(x) = C + int_0^x psi,   phi(x) = C x + int_0^x (x - t) psi(t) dt,   C from phi(1) = 0 (3.63).

For the enrichment in closed form (``phi_w(+-1) = 0`` built in)::

    phi_w  = (8 sqrt2 / 3) x + (4/3) ((1-x)^(3/2) - (1+x)^(3/2)),
    phi_w' = 8 sqrt2 / 3 - 2 (1-x)^(1/2) - 2 (1+x)^(1/2),                                (H2)

and with ``J(x) = H[(1-r)^(-1/2)](x) = ln|(sqrt2 + a)/(sqrt2 - a)| / (pi a)``, ``a = sqrt(1-x)``
(``x < 1``; ``-2 arctan(sqrt2 / b) / (pi b)``, ``b = sqrt(x-1)``, for ``x > 1``) and
``H[(1-r) f] = (1-x) H[f] - (1/pi) int f``::

    H[w](x)     = J(x) + J(-x),
    H[phi_w](x) = (8 sqrt2/3) H[r] + (4/3) (J3(x) + J3(-x)),
    J3(x)       = H[(1-r)^(3/2)] = (1-x)^2 J(x) - (2 sqrt2/pi)(1-x) - 4 sqrt2/(3 pi),       (H3)
    H[r](x)     = (2 + x ln|(1-x)/(1+x)|) / pi.

The piecewise polynomials' transforms are the Legendre-Q moments of :mod:`quasistatic.methods.hp`
(``int P_k(s)/(s-y) ds = -2 Q_k(y)``, both halves of the odd function).  The equation
``gamma0 phi' + zeta1 H[phi] + s zeta2 gamma1 H[psi] = -sigma`` is collocated at the ``p`` Gauss
points of each element: ``L p`` equations for the ``L p - 1`` polynomial unknowns and ``b``
(``L`` elements).
Rows and columns are equilibrated (:func:`quasistatic.numerics.linalg.equilibrated`).
"""

from __future__ import annotations

import functools
import math

import numpy as np
from numpy.polynomial import legendre as leg

from ..models.parameters import layer_width
from ..numerics.linalg import FactoredSystem, equilibrated, solve_equilibrated
from ..numerics.partscache import persistent
from .hp import RATIO, TipMesh, _q_finite, _shape_coefficients, element_moments, tip_distances

SQ2 = math.sqrt(2.0)
#: the grading goes this far below the layer width: phi'(1) no longer changes once q^L < 1e-3 delta,
#: but b0 (and the tip flux, which goes like b0^2) has a relative error of about 5e-3 q^L / delta
#: (measured, docs/hp.md): this puts it near 1e-12
DEPTH = 1e-10
#: the enrichment's tip curvature phi_w'(1), int_0^1 x phi_w dx and H[phi_w](1) (limits of (H2), (H3))
W_TIP_CURVATURE = 2.0 * SQ2 / 3.0
W_MOMENT = (8.0 * SQ2 / 9.0 + (4.0 / 3.0) * (4.0 / 35.0 - (2.0 / 7.0) * (2.0**3.5 - 1.0)
                                              + (2.0 / 5.0) * (2.0**2.5 - 1.0)))
W_HILBERT_TIP = SQ2 * (48.0 * math.log(2.0) - 32.0) / (9.0 * math.pi)
#: finite part of H[w] at |x| = 1 (hilbert_w)
W_SHEAR_TIP = SQ2 / math.pi + 3.0 * math.log(2.0) / (SQ2 * math.pi)


def levels_for(delta: float) -> int:
    """Geometric levels ``L`` with ``q^L <= delta * DEPTH``.  Coordinates are distances from the
    tip (:func:`quasistatic.methods.hp.tip_distances`), so the elements may be far smaller than the rounding of ``x``."""
    return max(2, math.ceil(math.log(min(delta, 1.0) * DEPTH) / math.log(RATIO) - 1e-9))


# --- the enrichment w and what follows from it, (H1)-(H3), at the distance r = 1 - x -------------

def _j(rho: np.ndarray, far: np.ndarray | None = None) -> np.ndarray:
    """``J`` at the distance ``rho = 1 - x`` from the tip: ``H[(1-r)^(-1/2)](1 - rho)``; log-infinite
    at ``rho = 2`` (the other tip).  ``far = 2 - rho`` (the distance from the other tip), where
    given, forms ``sqrt2 - sqrt(rho) = far / (sqrt2 + sqrt(rho))`` without cancellation."""
    rho = np.asarray(rho, float)
    inside = rho > 0.0
    a = np.sqrt(np.where(inside, rho, 1.0))
    t = a / SQ2
    gap = 1.0 - t if far is None else np.asarray(far, float) / (SQ2 * (SQ2 + a))     # 1 - t
    with np.errstate(divide="ignore", invalid="ignore"):
        # ln|(sqrt2 + a)/(sqrt2 - a)| / (pi a) = ln|(1 + t)/(1 - t)| / (pi sqrt2 t), a = sqrt(rho)
        ratio = np.where(t < 1e-4, 1.0 + t * t / 3.0, np.log(np.abs((1.0 + t) / gap)) / (2.0 * t))
        b = np.sqrt(np.where(inside, 1.0, -rho))
        beyond = np.where(rho < 0.0, -2.0 * np.arctan(SQ2 / b) / (math.pi * b), SQ2 / math.pi)
    return np.where(inside, 2.0 / (math.pi * SQ2) * ratio, beyond)


def w(r: np.ndarray) -> np.ndarray:
    """``w = (1-x)^(-1/2) - (1+x)^(-1/2)`` at ``r = 1 - x`` (infinite at the tip)."""
    r = np.asarray(r, float)
    with np.errstate(divide="ignore"):
        return 1.0 / np.sqrt(r) - 1.0 / np.sqrt(2.0 - r)


def phi_w(r: np.ndarray) -> np.ndarray:
    r = np.asarray(r, float)
    return 8.0 * SQ2 / 3.0 * (1.0 - r) + (4.0 / 3.0) * (r**1.5 - (2.0 - r) ** 1.5)


def dphi_w(r: np.ndarray) -> np.ndarray:
    r = np.asarray(r, float)
    return 8.0 * SQ2 / 3.0 - 2.0 * np.sqrt(r) - 2.0 * np.sqrt(2.0 - r)


def opening_w(r: np.ndarray) -> np.ndarray:
    """``-int_x^1 phi_w = -(F(1) - F(x))`` with ``F = (4 sqrt2/3) x^2 - (8/15)((1-x)^(5/2) + (1+x)^(5/2))``."""
    r = np.asarray(r, float)
    return -(4.0 * SQ2 / 3.0 * r * (2.0 - r) - (8.0 / 15.0) * (2.0**2.5 - r**2.5 - (2.0 - r) ** 2.5))


def hilbert_w(r: np.ndarray) -> np.ndarray:
    """``H[w]`` at ``x = 1 - r`` (``x >= 0``), (H3); ``-(x-1)^(-1/2)``-singular beyond the tip.  At
    the tip the ``-(1+r)^(-1/2)`` part (value ``-1/sqrt2`` there) is log-infinite: the finite part
    with ``ln|1 - x|`` dropped, :data:`W_SHEAR_TIP`, consistent with :func:`element_moments`, so
    that the tip hat of :func:`parts` (value ``+1/sqrt2``) cancels it."""
    r = np.asarray(r, float)
    tip = r == 0.0
    y = np.where(tip, 0.5, r)
    return np.where(tip, W_SHEAR_TIP, _j(y) + _j(2.0 - y, y))


def hilbert_phi_w(r: np.ndarray) -> np.ndarray:
    """``H[phi_w]`` at ``x = 1 - r`` (``x >= 0``), (H3); the limit :data:`W_HILBERT_TIP` at the tip."""
    r = np.asarray(r, float)
    tip = r == 0.0
    y = np.where(tip, 0.5, r)
    c1, c0 = 2.0 * SQ2 / math.pi, 4.0 * SQ2 / (3.0 * math.pi)
    j3 = y**2 * _j(y) - c1 * y - c0                            # J3(x)
    j3m = (2.0 - y) ** 2 * _j(2.0 - y, y) - c1 * (2.0 - y) - c0   # J3(-x)
    with np.errstate(divide="ignore", invalid="ignore"):
        hr = (2.0 + (1.0 - y) * np.log(np.abs(y / (2.0 - y)))) / math.pi
    return np.where(tip, W_HILBERT_TIP, 8.0 * SQ2 / 3.0 * hr + (4.0 / 3.0) * (j3 + j3m))


def integral_hilbert_w(r: np.ndarray) -> np.ndarray:
    """``int_0^x H[w] = (M(-x) - M(x)) / pi`` at ``x = 1 - r`` (``0 <= x <= 1``), with
    ``M(x) = int_{-1}^{1} (1-r)^(-1/2) ln|r - x| dr = 2((c-a) ln|c-a| + (c+a) ln(c+a) - 2c)``,
    ``a = sqrt(1-x)``, ``c = sqrt2``."""
    r = np.asarray(r, float)

    def m(a):
        d = SQ2 - a
        with np.errstate(divide="ignore", invalid="ignore"):
            dl = np.where(d != 0.0, d * np.log(np.abs(np.where(d != 0.0, d, 1.0))), 0.0)
        return 2.0 * (dl + (SQ2 + a) * np.log(SQ2 + a) - 2.0 * SQ2)
    return (m(np.sqrt(2.0 - r)) - m(np.sqrt(r))) / math.pi


def _dofs(elements: int, p: int) -> np.ndarray:
    """Global index of each element's shape functions (``-1``: fixed to 0 at ``x = 0`` and the tip).
    Interior vertices are unknowns ``0 .. L-1``; bubbles follow; ``b`` is the last unknown."""
    out = np.empty((elements, p + 1), dtype=int)
    for e in range(elements):
        out[e, 0] = e - 1
        out[e, 1] = e if e < elements - 1 else -1
        out[e, 2:] = elements - 1 + e * (p - 1) + np.arange(p - 1)
    return out


@persistent(maxsize=16)
def parts(levels: int, p: int) -> tuple:
    """``(A0, A1, A2, tensors, dist, points)``: ``A = zeta1 A0 + gamma0 A1 + s zeta2 gamma1 A2``
    collocates ``H[phi]``, ``phi'`` and ``H[psi]`` at the Gauss points (``points``: their distances
    from the tip); ``tensors`` map the unknowns to each element's Legendre coefficients of ``psi``,
    ``phi'`` and ``phi``.  Cached per mesh and degree."""
    return parts_on(tip_distances(levels), p)


def parts_on(dist: np.ndarray, p: int) -> tuple:
    """:func:`parts` on any mesh of distances from the tip ``dist`` (descending from 1 to 0): the tip
    grading, or the tip grading with a load's breakpoints (:func:`solve_hp_curvature_under_load`)."""
    ne = dist.size - 1
    mesh = TipMesh(dist)
    dm, h = mesh.dm, mesh.h
    m = 1.0 - dm
    n = ne * p
    dofs = _dofs(ne, p)
    shape = _shape_coefficients(p)
    tpsi = np.zeros((ne, p + 1, n))
    for e in range(ne):
        keep = dofs[e] >= 0
        tpsi[e][:, dofs[e][keep]] = shape[:, keep]
    tpsi[-1][:, -1] = shape[:, 1] / SQ2                          # b's tip hat: b (w + t / sqrt2), (H1)
    ti1 = leg.legint(tpsi, axis=1, lbnd=-1.0)                   # int_{-1}^{s} psi ds, (ne, p+2, n)
    ti2 = leg.legint(ti1, axis=1, lbnd=-1.0)                    # (ne, p+3, n)
    step = h[:, None] * 2.0 * tpsi[:, 0, :]                     # int of psi over each element
    s_node = np.vstack([np.zeros(n), np.cumsum(step, axis=0)])  # int_0^{node e} psi
    phi_step = h[:, None] * (2.0 * s_node[:-1] + h[:, None] * ti2.sum(axis=1))   # P_k(1) = 1
    big_phi = np.vstack([np.zeros(n), np.cumsum(phi_step, axis=0)])   # int_0^x (x-t) psi at nodes
    c = -big_phi[-1]                                            # phi(1) = 0 (3.63)
    tdphi = h[:, None, None] * ti1
    tdphi[:, 0, :] += c[None, :] + s_node[:-1]
    tphi = h[:, None, None] ** 2 * ti2
    tphi[:, 0, :] += big_phi[:-1] + h[:, None] * s_node[:-1] + c[None, :] * m[:, None]
    tphi[:, 1, :] += h[:, None] * s_node[:-1] + c[None, :] * h[:, None]
    g, _ = leg.leggauss(p)
    r = (dm[:, None] - h[:, None] * g).ravel()                  # distances of the collocation points
    a0, a1, a2 = np.zeros((n, n)), np.zeros((n, n)), np.zeros((n, n))
    vdphi = leg.legvander(g, p + 1)
    # phi on element e is local (h^2 I2 of its own psi) plus P0, P1 terms that depend on every
    # unknown (the integrals up to node e and C): the local parts over the element's own columns,
    # the global ones as two products of rank ne, not ne dense (n x n) products
    first, second = np.empty((n, ne)), np.empty((n, ne))
    moments = element_moments(r, dm, h, p + 2) / math.pi          # (elements, n, p+3)
    for e in range(ne):
        a1[e * p:(e + 1) * p] = vdphi @ tdphi[e]
        mom = moments[e]
        own = np.flatnonzero(np.any(tpsi[e] != 0.0, axis=0))
        a0[:, own] += mom @ (h[e] ** 2 * ti2[e][:, own])
        a2[:, own] += mom[:, :p + 1] @ tpsi[e][:, own]
        first[:, e], second[:, e] = mom[:, 0], mom[:, 1]
    a0 += first @ (tphi[:, 0, :] - h[:, None] ** 2 * ti2[:, 0, :])
    a0 += second @ (tphi[:, 1, :] - h[:, None] ** 2 * ti2[:, 1, :])
    a0[:, -1] += hilbert_phi_w(r)
    a1[:, -1] += dphi_w(r)
    a2[:, -1] += hilbert_w(r)
    # Fortran order: the operator is then in the layout of getrf's workspace (linalg.equilibrated)
    a0, a1, a2 = np.asfortranarray(a0), np.asfortranarray(a1), np.asfortranarray(a2)
    out = (a0, a1, a2, (tpsi, tdphi, tphi), dist, r)
    for arr in (a0, a1, a2, tpsi, tdphi, tphi, dist, r):
        arr.flags.writeable = False
    return out


class CurvatureHpSeries:
    """``psi = phi''`` of (H1) on the graded mesh and what follows from it (module docstring)."""

    method = "hp"

    def __init__(self, raw: np.ndarray, dist: np.ndarray, tensors: tuple, p: int):
        self.raw = np.asarray(raw, float)
        self.dist, self.p, self.resolution = dist, p, p
        self.b0 = float(self.raw[-1])
        self.cpsi, self.cdphi, self.cphi = (t @ self.raw for t in tensors)   # (elements, degree + 1)
        self.mesh = TipMesh(dist)
        self._dm, self._h = self.mesh.dm, self.mesh.h

    @property
    def nodes(self) -> np.ndarray:
        """The mesh's nodes in ``x``."""
        return 1.0 - self.dist

    def _element(self, r: np.ndarray) -> tuple:
        return self.mesh.element(r, nearer_tip=False)

    def _series(self, r: np.ndarray, coef: np.ndarray) -> np.ndarray:
        e, s = self._element(r)
        return np.einsum("ik,ik->i", leg.legvander(s, coef.shape[1] - 1), coef[e])

    def _faces(self, x, coef, enrichment) -> np.ndarray:
        """The function at ``|x|`` (0 beyond the tips): its pieces plus ``b0`` times the enrichment's."""
        x = np.asarray(x, float)
        r = 1.0 - np.abs(x).ravel()
        inside = r >= 0.0
        out = np.zeros(r.shape)
        out[inside] = self._series(r[inside], coef) + self.b0 * enrichment(r[inside])
        return out.reshape(x.shape)

    def _transform(self, x, coef, enrichment) -> np.ndarray:
        """``H`` of the odd function with these element coefficients plus ``b0`` times the
        enrichment's transform, at every ``x`` (even in ``x``)."""
        x = np.asarray(x, float)
        r = 1.0 - np.abs(x).ravel()
        moments = element_moments(r, self._dm, self._h, coef.shape[1] - 1)
        out = self.b0 * enrichment(r) + np.einsum("enk,ek->n", moments, coef) / math.pi
        return out.reshape(x.shape)

    def slope(self, x) -> np.ndarray:
        """``phi(x)`` (odd)."""
        return np.sign(x) * self._faces(x, self.cphi, phi_w)

    def curvature(self, x) -> np.ndarray:
        """``phi'(x) = u2,11`` (even); at a tip :attr:`tip_curvature`."""
        return self._faces(x, self.cdphi, dphi_w)

    def shear(self, x) -> np.ndarray:
        """``psi = phi''`` (odd); square-root singular at the tips."""
        with np.errstate(divide="ignore"):
            return np.sign(x) * self._faces(x, self.cpsi, w)

    def opening(self, x) -> np.ndarray:
        """``u2(x) = -int_x^1 phi`` (exact element integrals and (H2))."""
        x = np.asarray(x, float)
        r = 1.0 - np.abs(x).ravel()
        inside = r >= 0.0
        integ = leg.legint(self.cphi, axis=1, lbnd=-1.0)         # int_{-1}^{s} per element
        whole = integ.sum(axis=1) * self._h
        tail = np.concatenate([np.cumsum(whole[::-1])[::-1], [0.0]])   # int from node e to the tip
        e, _ = self._element(r[inside])
        partial = self._series(r[inside], integ) * self._h[e]
        out = np.zeros(r.shape)
        out[inside] = -(tail[e] - partial) + self.b0 * opening_w(r[inside])
        return out.reshape(x.shape)

    def hilbert_slope(self, x) -> np.ndarray:
        """``H[phi](x)``, on the faces and beyond (even)."""
        return self._transform(x, self.cphi, hilbert_phi_w)

    hilbert_slope_outside = hilbert_slope

    def hilbert_shear(self, x) -> np.ndarray:
        """``H[phi''](x)``, on the faces and beyond (even)."""
        return self._transform(x, self.cpsi, hilbert_w)

    def integral_hilbert_shear(self, x) -> np.ndarray:
        """``int_0^x H[phi''] = (1/pi) int_0^1 psi(t) ln|(t + x)/(t - x)| dt`` (odd, ``|x| <= 1``), with
        the log moments ``int P_k(s) ln|s - y| ds = 2 (Q_{k+1} - Q_{k-1})(y) / (2k + 1)`` (``k >= 1``)
        and ``(1-y) ln|1-y| + (1+y) ln|1+y| - 2`` (``k = 0``)."""
        x = np.asarray(x, float)
        r = 1.0 - np.abs(x).ravel()
        kmax = self.cpsi.shape[1] - 1
        k = np.arange(1, kmax + 1)
        out = self.b0 * integral_hilbert_w(r)
        for e in range(self._dm.size):
            dm, h = self._dm[e], self._h[e]
            total = np.zeros(r.size)
            for y, sign in (((r + dm - 2.0) / h, 1.0), ((dm - r) / h, -1.0)):
                q = _q_finite(y, h, kmax + 1)              # the finite parts cancel in Q_{k+1} - Q_{k-1}
                with np.errstate(divide="ignore", invalid="ignore"):
                    l0 = (np.where(y != 1.0, (1.0 - y) * np.log(np.abs(1.0 - y)), 0.0)
                          + np.where(y != -1.0, (1.0 + y) * np.log(np.abs(1.0 + y)), 0.0) - 2.0)
                lk = 2.0 * (q[:, 2:] - q[:, :-2]) / (2 * k + 1)
                total += sign * (l0 * self.cpsi[e, 0] + lk @ self.cpsi[e, 1:])
            out += h * total / math.pi
        return np.sign(x) * out.reshape(x.shape)

    @property
    def tip_slope(self) -> float:
        return 0.0

    @property
    def tip_curvature(self) -> float:
        """``phi'(1)``: the last element's ``phi'`` at ``s = 1`` plus ``b0 phi_w'(1)``."""
        return float(self.cdphi[-1].sum() + self.b0 * W_TIP_CURVATURE)

    @property
    def crack_volume(self) -> float:
        """``Delta V = -4 int_0^1 x phi dx``: Gauss-Legendre per element (exact) and (H2) in closed form."""
        deg = self.cphi.shape[1] - 1
        g, wg = leg.leggauss(deg // 2 + 2)
        x = (1.0 - self._dm)[:, None] + self._h[:, None] * g
        vals = np.einsum("gk,ek->eg", leg.legvander(g, deg), self.cphi)
        return float(-4.0 * (np.sum(self._h[:, None] * wg * x * vals) + self.b0 * W_MOMENT))


def solve_hp_curvature(p: int, zeta1: float, zeta2: float, gamma0: float, gamma1: float, sigma: float,
                       sign: float):
    """Solve (3.61) at degree ``p`` on the mesh for the layer width :func:`layer_width`:
    ``(series, system)``."""
    a0, a1, a2, tensors, dist, _ = parts(levels_for(layer_width(zeta1, zeta2, gamma0, gamma1)), p)
    system = equilibrated(zeta1 * a0 + gamma0 * a1 + sign * zeta2 * gamma1 * a2)
    raw = solve_equilibrated(system, np.full(a0.shape[0], -sigma))
    return CurvatureHpSeries(raw, dist, tensors, p), system


#: why point forces are not taken (:func:`solve_hp_curvature_under_load`)
POINT_FORCES = ("model 'curvature' under point forces (load.pattern = \"wedge\") is not solved: psi = phi'' has "
                "1/(x - b) there (docs/loads_curvature.md, (K2)); use a pressure")


def solve_hp_curvature_under_load(p: int, zeta1: float, zeta2: float, gamma0: float, gamma1: float, load,
                                  factor: float, sign: float = -1.0):
    """(3.61) with a face pressure ``factor p(x)`` in place of the far field (docs/loads_curvature.md,
    (K0)): the tip grading of :func:`solve_hp_curvature` with each breakpoint of the load a node and
    nodes graded toward it from both sides (:func:`quasistatic.methods.hpload.load_mesh`), where
    ``psi`` has ``ln|x - c|`` at a jump of the pressure (K1) and ``(x - c) ln|x - c|`` at a kink;
    the right-hand side ``-factor p`` at the Gauss points, which lie inside the elements, where the
    pressure is linear.  Point forces are not taken: their ``psi ~ 1/(x - b)`` (K2) is no
    polynomial's.  ``(series, system)``."""
    from .hpload import breakpoints, load_mesh
    if load.point_forces(1.0):
        raise ValueError(POINT_FORCES)
    levels = levels_for(layer_width(zeta1, zeta2, gamma0, gamma1))
    dist, _ = load_mesh(levels, [(x, "force" if kind == "jump" else kind) for x, kind in breakpoints(load)])
    a0, a1, a2, tensors, dist, r = _parts_on_mesh(dist.tobytes(), p)
    system = equilibrated(zeta1 * a0 + gamma0 * a1 + sign * zeta2 * gamma1 * a2)
    raw = solve_equilibrated(system, -factor * load.pressure(1.0, 1.0 - r))
    return CurvatureHpSeries(raw, dist, tensors, p), system


@functools.lru_cache(maxsize=8)
def _parts_on_mesh(key: bytes, p: int) -> tuple:
    return parts_on(np.frombuffer(key, dtype=float).copy(), p)


def scaling_tangent(rep: CurvatureHpSeries, system: FactoredSystem, zeta1: float, zeta2: float,
                    gamma0: float, gamma1: float, sign: float) -> CurvatureHpSeries:
    """``d phi / dt`` along ``(gamma0 e^-t, gamma1 e^-2t)`` at a fixed mesh:
    ``A c_t = (gamma0 A1 + 2 s zeta2 gamma1 A2) c``."""
    _, a1, a2, tensors, dist, _ = parts(levels_for(layer_width(zeta1, zeta2, gamma0, gamma1)), rep.p)
    rhs = gamma0 * (a1 @ rep.raw) + 2.0 * sign * zeta2 * gamma1 * (a2 @ rep.raw)
    return CurvatureHpSeries(solve_equilibrated(system, rhs), dist, tensors, rep.p)


# ------------------------------------------------------------- the method's interface
def discretise(params, sign: float, resolution: int) -> tuple[CurvatureHpSeries, FactoredSystem]:
    """The interface of :class:`quasistatic.methods.Method`: (3.61) at degree ``resolution``."""
    return solve_hp_curvature(resolution, params.zeta1, params.zeta2, params.gamma0, params.gamma1,
                              params.sigma, sign)


def tangent(rep: CurvatureHpSeries, system: FactoredSystem, params, sign: float) -> CurvatureHpSeries:
    """The interface of :class:`quasistatic.methods.Method`: :func:`scaling_tangent`."""
    return scaling_tangent(rep, system, params.zeta1, params.zeta2, params.gamma0, params.gamma1, sign)


def condition_factor(params) -> float:
    """The ratio ``zeta1 / (zeta2 gamma1)`` of the symbol's extremes in ``psi`` (``zeta1 + gamma0 k +
    zeta2 gamma1 k^2`` over ``k^2``), which the equilibrated system inherits (docs/hp.md): a healthy
    operator's condition number is this times ``resolution**2``."""
    return max(1.0, params.zeta1 / (params.zeta2 * params.gamma1))


def refuse(formulation: str) -> str:
    """Why this method does not solve ``formulation`` (empty where it does): the consistent one only."""
    if formulation == "consistent":
        return ""
    return ("method 'hp' of model 'curvature' solves formulation 'consistent' only: the printed "
            "operator's symbol changes sign at k* (oscillations along the whole crack), which a "
            "mesh graded to the tips does not resolve; use method 'galerkin' or 'spectral'")
