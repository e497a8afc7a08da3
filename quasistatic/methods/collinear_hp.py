"""Constant surface tension (3.41) on several cracks of one line by hp collocation (docs/collinear.md).

Each crack is meshed as the single crack of :mod:`quasistatic.methods.hp` is, but whole: its two
halves are graded geometrically (ratio ``q``) toward both tips, since without the symmetry of one
crack in a uniform field ``phi`` is no longer odd (Q5).  On every element ``phi`` is a polynomial of
degree ``p`` in the hierarchical basis of :mod:`~quasistatic.methods.hp`, continuous across elements;
both tip values are unknowns, and each tip element carries the enrichment ``c sigma ln(sigma/rho)``
(``sigma`` the distance from that tip).  Per crack, ``2 (L + 1) p + 3`` unknowns meet as many
equations: (3.41) at the Gauss points (``p + 1`` on each tip element) and the closure
``int phi = 0`` (the opening vanishes at both tips, Q5), which symmetry gave for free before.

The transform of every element at every point is ``-2 Q_k(y) / pi`` with ``y`` formed from tip
distances (exact however small the element and however small the gap to a neighbour), and of
each enrichment the closed form of :func:`quasistatic.methods.hp.tip_log_moment`.  A neighbour's
tip is, for this crack's equation, a logarithm ``(zeta1 phi_tip / pi) ln|x - tip|`` at the far end
of the ligament: each crack is graded down to ``min(gamma0/zeta1, gap) * DEPTH`` so that the
elements nearest its tip resolve that too.

The periodic row adds the images at ``+-W, +-2W`` by the same transforms and the remainder of the
cotangent kernel (:func:`quasistatic.methods.collinear_lefm.periodic_remainder`) by Gauss-Legendre
quadrature per element (the enrichment's part after ``sigma = rho u^4``, which smooths
``sigma ln sigma``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numpy.polynomial import legendre as leg

from ..models.cracks import Collinear
from ..numerics.legendre import legendre_q
from ..numerics.linalg import FactoredSystem, equilibrated, solve_equilibrated
from .collinear_lefm import IMAGES, periodic_remainder
from .hp import _shape_coefficients, levels_for, tip_distances, tip_log_moment


@dataclass(frozen=True)
class CrackMesh:
    """One crack's elements, left to right.  ``anchor`` is the coordinate of the tip an element is
    measured from (its own half's tip), ``toward`` ``+1`` for the left half (``x = anchor + dm + h s``)
    and ``-1`` for the right half (``x = anchor - dm + h s``)."""

    anchor: np.ndarray
    toward: np.ndarray
    dm: np.ndarray
    h: np.ndarray
    levels: int

    @property
    def elements(self) -> int:
        return self.h.size

    @property
    def middle(self) -> np.ndarray:
        return self.anchor + self.toward * self.dm


def crack_mesh(left: float, right: float, levels: int) -> CrackMesh:
    """Both halves of ``[left, right]`` graded toward their tips (:func:`quasistatic.methods.hp.tip_distances`)."""
    a = 0.5 * (right - left)
    dist = a * tip_distances(levels)                  # a, a q, ..., a q^L, 0 (centre to tip)
    dl = dist[::-1]                                   # left half: from the left tip to the centre
    dm_l, h_l = 0.5 * (dl[:-1] + dl[1:]), 0.5 * (dl[1:] - dl[:-1])
    dm_r, h_r = 0.5 * (dist[:-1] + dist[1:]), 0.5 * (dist[:-1] - dist[1:])
    ne = levels + 1
    return CrackMesh(anchor=np.concatenate([np.full(ne, left), np.full(ne, right)]),
                     toward=np.concatenate([np.ones(ne), -np.ones(ne)]),
                     dm=np.concatenate([dm_l, dm_r]), h=np.concatenate([h_l, h_r]), levels=levels)


def _dofs(elements: int, p: int) -> np.ndarray:
    """Local shape function -> unknown of one crack: vertices ``0..elements`` (nodes left to right),
    bubbles after them, then the left and right tips' enrichments."""
    out = np.empty((elements, p + 1), dtype=int)
    out[:, 0] = np.arange(elements)
    out[:, 1] = np.arange(1, elements + 1)
    out[:, 2:] = elements + 1 + np.arange(elements)[:, None] * (p - 1) + np.arange(p - 1)[None, :]
    return out


def unknowns(elements: int, p: int) -> int:
    return elements * p + 3


@dataclass(frozen=True)
class Points:
    """Collocation points as ``(anchor, toward, r)``: ``x = anchor + toward r``, ``r`` a tip
    distance; ``crack`` and ``element`` say whose points they are."""

    anchor: np.ndarray
    toward: np.ndarray
    r: np.ndarray
    crack: np.ndarray
    element: np.ndarray
    local: np.ndarray

    @property
    def x(self) -> np.ndarray:
        return self.anchor + self.toward * self.r

    def take(self, rows: np.ndarray) -> Points:
        return Points(*(getattr(self, f)[rows] for f in ("anchor", "toward", "r", "crack", "element", "local")))


def _collocation(meshes: list[CrackMesh], p: int, degrees: list | None = None) -> Points:
    """The Gauss points of every element: as many as its degree (``p``, or ``degrees[k][e]``), one
    more on each tip element (its enrichment)."""
    parts = []
    for k, m in enumerate(meshes):
        for e in range(m.elements):
            d = p if degrees is None else int(degrees[k][e])
            s = _gauss_points(d + 1 if e in (0, m.elements - 1) else d)
            # x = anchor + toward dm + h s: as a distance from the anchor, r = dm + toward h s
            r = m.dm[e] + m.toward[e] * m.h[e] * s
            parts.append((np.full(s.size, m.anchor[e]), np.full(s.size, m.toward[e]), r,
                          np.full(s.size, k), np.full(s.size, e), s))
    return Points(*(np.concatenate([q[i] for q in parts]) for i in range(6)))


@lru_cache(maxsize=64)
def _gauss_points(n: int) -> np.ndarray:
    """The ``n`` Gauss-Legendre points on ``[-1, 1]`` (per degree, not per element)."""
    s = leg.leggauss(n)[0]
    s.flags.writeable = False
    return s


def _offsets(pts: Points, anchor: float, toward: float, dm) -> np.ndarray:
    """``x - (anchor + toward dm)`` at every point (rows) for every ``dm`` (columns): exact where the
    point and the element share their anchor (the anchors' difference is then 0)."""
    return (pts.anchor[:, None] - anchor) + (pts.toward * pts.r)[:, None] - toward * np.asarray(dm)[None, :]


def _transform_block(pts: Points, mesh: CrackMesh, shift: float, p: int) -> np.ndarray:
    """``H`` of every shape function of ``mesh`` (shifted by ``shift``) at every point:
    ``(points, elements, p + 1)``."""
    shape = _shape_coefficients(p)
    out = np.empty((pts.r.size, mesh.elements, p + 1))
    for side in (1.0, -1.0):
        sel = mesh.toward == side
        anchor = mesh.anchor[sel][0] + shift
        y = _offsets(pts, anchor, side, mesh.dm[sel]) / mesh.h[sel][None, :]
        q = legendre_q(y, p)                                   # (points, elements, p + 1)
        out[:, sel] = (-2.0 / math.pi) * (q @ shape)
    return out


def scatter(a0, rows, dofs: np.ndarray, o: int, block: np.ndarray) -> None:
    """Add ``block`` (``(rows, elements, slots)``) into ``a0``'s ``rows`` at the unknowns ``o + dofs``,
    slot by slot (each slot's unknowns are distinct across the elements; ``-1``, a bubble above an
    element's degree, is skipped).  Slot 1 (an element's right vertex) before slot 0 (the next one's
    left vertex) adds to a shared vertex in element order, as an element loop would."""
    for k in (1, 0, *range(2, dofs.shape[1])):
        cols = dofs[:, k]
        keep = cols >= 0
        if keep.all():
            a0[np.ix_(rows, cols + o)] += block[:, :, k]
        elif keep.any():
            a0[np.ix_(rows, cols[keep] + o)] += block[:, keep, k]


def _enrichment_transform(pts: Points, tip: float, side: int, rho: float) -> np.ndarray:
    """``H[v]`` of the enrichment ``v = sigma ln(sigma/rho)`` at the tip ``tip`` (``side`` 0 left,
    1 right): ``+-(rho/pi) K(r/rho)`` with ``r`` the points' signed distance into the crack."""
    r = (pts.anchor - tip) + pts.toward * pts.r
    if side == 1:
        return -(rho / math.pi) * tip_log_moment(-r / rho)
    return (rho / math.pi) * tip_log_moment(r / rho)


def _enrichment_values(sigma: np.ndarray, rho: float) -> tuple[np.ndarray, np.ndarray]:
    """``v = sigma ln(sigma/rho)`` and ``dv/dsigma`` for ``0 <= sigma < rho`` (0 beyond)."""
    inside = (sigma > 0.0) & (sigma < rho)
    with np.errstate(divide="ignore", invalid="ignore"):
        logs = np.log(np.where(inside, sigma, rho) / rho)
    return np.where(inside, sigma * logs, 0.0), np.where(inside, logs + 1.0, 0.0)


def _log_integral(s, rho: float) -> np.ndarray:
    """``F(s) = int_0^s sigma ln(sigma/rho) dsigma = s^2 ln(s/rho)/2 - s^2/4`` (``0 <= s <= rho``)."""
    s = np.asarray(s, float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(s > 0.0, 0.5 * s * s * np.log(s / rho) - 0.25 * s * s, 0.0)


def _tip_rho(mesh: CrackMesh) -> float:
    return float(2.0 * mesh.h[0])


def _remainder_block(pts: Points, mesh: CrackMesh, period: float, p: int) -> tuple[np.ndarray, np.ndarray]:
    """``(1/pi) int phi R(t - x) dt`` of every shape function (``(points, elements, p + 1)``) and of
    both enrichments (``(points, 2)``), by Gauss-Legendre quadrature; ``R`` is smooth on a cell."""
    gq, wq = leg.leggauss(p + 10)
    vals = leg.legvander(gq, p) @ _shape_coefficients(p)                 # (nodes, p + 1)
    t = mesh.middle[:, None] + mesh.h[:, None] * gq[None, :]              # (elements, nodes)
    x = pts.x
    r = periodic_remainder(t[None, :, :] - x[:, None, None], period)      # (points, elements, nodes)
    block = np.einsum("pen,n,nk->pek", r, wq, vals) * (mesh.h[None, :, None] / math.pi)
    u, wu = leg.leggauss(24)
    u, wu = 0.5 * (u + 1.0), 0.5 * wu
    rho = _tip_rho(mesh)
    weight = 16.0 * rho * rho * u**7 * np.log(u)                         # sigma = rho u^4
    left, right = mesh.anchor[0], mesh.anchor[-1]
    enr = np.stack([periodic_remainder((left + rho * u**4)[None, :] - x[:, None], period) @ (wu * weight),
                    periodic_remainder((right - rho * u**4)[None, :] - x[:, None], period) @ (wu * weight)],
                   axis=1) / math.pi
    return block, enr


@dataclass(frozen=True)
class Assembly:
    a1: np.ndarray
    a0: np.ndarray
    meshes: list
    offsets: np.ndarray
    dofs: list
    points: Points


def _meshes(cracks: Collinear, eps: float) -> list[CrackMesh]:
    """Each crack graded to ``min(gamma0/zeta1, its ligaments) * DEPTH`` (module docstring)."""
    out = []
    for k, c in enumerate(cracks.cracks):
        near = min(eps, *cracks.tip_gaps(k))
        out.append(crack_mesh(c.left, c.right, levels_for(near / c.half_length)))
    return out


def _own(a1, a0, mesh: CrackMesh, pts: Points, rows: np.ndarray, closure: int, o: int, size: int, p: int,
         dofs: np.ndarray | None = None) -> None:
    """Crack ``mesh``'s equations on itself: ``phi'`` at its points (``rows``), its transforms there,
    and its closure row ``closure``; its unknowns start at ``o``, and ``dofs`` maps each element's
    shape functions to them (default :func:`_dofs`: continuous at every node)."""
    dofs = _dofs(mesh.elements, p) if dofs is None else dofs
    rho = _tip_rho(mesh)
    own = pts.take(rows)
    dshape = leg.legder(_shape_coefficients(p), axis=0)
    for e in range(mesh.elements):
        sel = rows[own.element == e]
        keep = dofs[e] >= 0                               # -1: a bubble above the element's degree
        a1[np.ix_(sel, dofs[e][keep] + o)] += (leg.legvander(pts.local[sel], p - 1) @ dshape)[:, keep] / mesh.h[e]
    for side, e in ((0, 0), (1, mesh.elements - 1)):
        sel = rows[own.element == e]
        _, dv = _enrichment_values(pts.r[sel], rho)
        a1[sel, o + size - 2 + side] += dv if side == 0 else -dv
    _transforms(a0, mesh, own, rows, 0.0, o, size, p, dofs)
    # the closure int phi = 0: hats integrate to h, the first bubble (P_2 - P_0) to -2h,
    # each enrichment to -rho^2/4
    for e in range(mesh.elements):
        a0[closure, dofs[e][0] + o] += mesh.h[e]
        a0[closure, dofs[e][1] + o] += mesh.h[e]
        if p >= 2:
            a0[closure, dofs[e][2] + o] += -2.0 * mesh.h[e]
    a0[closure, o + size - 2:o + size] += -0.25 * rho * rho


def _transforms(a0, mesh: CrackMesh, pts: Points, rows: np.ndarray, shift: float, o: int, size: int, p: int,
                dofs: np.ndarray | None = None) -> None:
    """The transforms of ``mesh`` (shifted by ``shift``) at the points ``pts`` (matrix ``rows``)."""
    dofs = _dofs(mesh.elements, p) if dofs is None else dofs
    scatter(a0, rows, dofs, o, _transform_block(pts, mesh, shift, p))
    rho = _tip_rho(mesh)
    for side in (0, 1):
        tip = (mesh.anchor[0] if side == 0 else mesh.anchor[-1]) + shift
        a0[rows, o + size - 2 + side] += _enrichment_transform(pts, tip, side, rho)


@lru_cache(maxsize=32)
def _unit_parts(levels: int, p: int) -> tuple[np.ndarray, np.ndarray]:
    """A crack's equations on itself for the crack ``[-1, 1]``: ``(A1, A0)`` on its own unknowns,
    rows its points then its closure.  Scaled to half-length ``a`` (:func:`_place_own`): ``phi'`` of
    the polynomial unknowns by ``1/a``, the enrichment's transform by ``a``, the closure by ``a`` and
    ``a^2``; the rest is scale-free."""
    mesh = crack_mesh(-1.0, 1.0, levels)
    pts = _collocation([mesh], p)
    size = unknowns(mesh.elements, p)
    a1, a0 = np.zeros((size, size)), np.zeros((size, size))
    _own(a1, a0, mesh, pts, np.arange(pts.r.size), size - 1, 0, size, p)
    for arr in (a1, a0):
        arr.flags.writeable = False
    return a1, a0


def _place_own(a1, a0, mesh: CrackMesh, rows: np.ndarray, closure: int, o: int, size: int, p: int) -> None:
    """:func:`_unit_parts` scaled to this crack's half-length and placed at its rows and unknowns."""
    u1, u0 = _unit_parts(mesh.levels, p)
    a = 0.5 * float(mesh.anchor[-1] - mesh.anchor[0])
    cols = np.arange(o, o + size)
    enr = slice(size - 2, size)
    allrows = np.concatenate([rows, [closure]])
    s1, s0 = u1.copy(), u0.copy()
    s1[:, :size - 2] /= a
    s0[:-1, enr] *= a
    s0[-1, :size - 2] *= a
    s0[-1, enr] *= a * a
    a1[np.ix_(allrows, cols)] += s1
    a0[np.ix_(allrows, cols)] += s0


def assemble(cracks: Collinear, p: int, eps: float) -> Assembly:
    """``A = gamma0 A1 + zeta1 A0``: ``phi'`` (A1) and the transforms (A0) at every crack's
    collocation points, then the closures (in A0), crack by crack.  Each crack's equations on itself
    come scaled from :func:`_unit_parts` (cached per grading and degree); only the neighbours', the
    images' and a row's remainder are computed for the geometry at hand."""
    meshes = _meshes(cracks, eps)
    dofs_of = [_dofs(m.elements, p) for m in meshes]
    sizes = [unknowns(m.elements, p) for m in meshes]
    offsets = np.concatenate([[0], np.cumsum(sizes)])
    n = int(offsets[-1])
    pts = _collocation(meshes, p)
    nc = pts.r.size
    a1, a0 = np.zeros((n, n)), np.zeros((n, n))
    shifts = [0.0] if cracks.period is None else [i * cracks.period for i in range(-IMAGES, IMAGES + 1)]
    everywhere = np.arange(nc)
    for m, mesh in enumerate(meshes):
        o, size = int(offsets[m]), sizes[m]
        mine = np.nonzero(pts.crack == m)[0]
        _place_own(a1, a0, mesh, mine, nc + m, o, size, p)
        for shift in shifts:
            rows = everywhere[pts.crack != m] if shift == 0.0 else everywhere
            if rows.size:
                _transforms(a0, mesh, pts.take(rows), rows, shift, o, size, p)
        if cracks.period is not None:
            block, enr = _remainder_block(pts, mesh, cracks.period, p)
            for e in range(mesh.elements):
                a0[:nc, dofs_of[m][e] + o] += block[:, e, :]
            a0[:nc, o + size - 2:o + size] += enr
    return Assembly(a1, a0, meshes, offsets, dofs_of, pts)


class HpCracks:
    """``phi`` of every crack on its graded mesh (module docstring)."""

    method = "hp"

    def __init__(self, cracks: Collinear, asm: Assembly, raw: np.ndarray, p: int):
        self.cracks, self.p, self.resolution = cracks, p, p
        self._meshes = asm.meshes
        raw = np.asarray(raw, float)
        shape = _shape_coefficients(p)
        self._coef, self._enr = [], []
        for k in range(len(asm.meshes)):
            mine = raw[asm.offsets[k]:asm.offsets[k + 1]]
            dofs = asm.dofs[k]
            self._coef.append(shape @ np.where(dofs >= 0, mine[dofs], 0.0).T)     # (p + 1, elements)
            self._enr.append(mine[-2:])

    def _locate(self, k: int, x: np.ndarray) -> tuple:
        """Element and local coordinate of the points ``x`` of crack ``k`` (at a node, the element
        nearer the nearer tip)."""
        mesh, c = self._meshes[k], self.cracks.cracks[k]
        x = np.asarray(x, float).ravel()
        right = x > c.centre
        r = np.where(right, c.right - x, x - c.left)                   # distance from the nearer tip
        ne = mesh.levels + 1
        dist = c.half_length * tip_distances(mesh.levels)[::-1]         # 0, q^L a, ..., a
        j = np.clip(np.searchsorted(dist, r, side="right") - 1, 0, ne - 1)   # 0 = tip element
        e = np.where(right, mesh.elements - 1 - j, j)
        s = (x - mesh.middle[e]) / mesh.h[e]
        return e, s, r, right

    def slope(self, k: int, x) -> np.ndarray:
        """``phi`` on crack ``k`` at ``x``."""
        x = np.asarray(x, float)
        e, s, r, right = self._locate(k, x)
        vals = np.einsum("ik,ki->i", leg.legvander(np.clip(s, -1, 1), self.p), self._coef[k][:, e])
        rho = _tip_rho(self._meshes[k])
        v, _ = _enrichment_values(r, rho)
        vals = vals + np.where(right, self._enr[k][1], self._enr[k][0]) * v
        return vals.reshape(x.shape)

    def curvature(self, k: int, x) -> np.ndarray:
        """``phi'`` on crack ``k`` at ``x`` (log-infinite at the tips, as for one crack)."""
        x = np.asarray(x, float)
        e, s, r, right = self._locate(k, x)
        mesh = self._meshes[k]
        d = leg.legder(self._coef[k], axis=0)
        vals = np.einsum("ik,ki->i", leg.legvander(np.clip(s, -1, 1), self.p - 1), d[:, e]) / mesh.h[e]
        _, dv = _enrichment_values(r, _tip_rho(mesh))
        vals = vals + np.where(right, -self._enr[k][1], self._enr[k][0]) * dv
        return vals.reshape(x.shape)

    def pieces(self, k: int) -> tuple:
        """Crack ``k``'s representation for integrals over it: its mesh, the Legendre coefficients of
        ``phi`` (``(p + 1, elements)``), those of the polynomial part of ``u2 = int_left^t phi``
        (``(p + 2, elements)``: each element's ``h legint`` plus what the elements before it hold),
        and the left and right tips' enrichment coefficients."""
        mesh = self._meshes[k]
        integ = leg.legint(self._coef[k], axis=0, lbnd=-1.0) * mesh.h[None, :]
        integ[0] += np.concatenate([[0.0], np.cumsum(leg.legval(1.0, integ))[:-1]])
        return mesh, self._coef[k], integ, self._enr[k]

    def opening(self, k: int, x) -> np.ndarray:
        """``u2(x) = int_left^x phi``, exact: the Legendre series of :meth:`pieces`, and the
        enrichments' integrals in closed form, ``F(s) = s^2 ln(s/rho)/2 - s^2/4``
        (``int_0^s sigma ln(sigma/rho)``); 0 outside the crack."""
        x = np.asarray(x, float)
        flat = x.ravel()
        c = self.cracks.cracks[k]
        mesh, _, ucoef, _ = self.pieces(k)
        e, s, _, _ = self._locate(k, flat)
        poly = np.einsum("ik,ki->i", leg.legvander(np.clip(s, -1.0, 1.0), self.p + 1), ucoef[:, e])
        rho = _tip_rho(mesh)
        left_part = _log_integral(np.clip(flat - c.left, 0.0, rho), rho)
        right_part = _log_integral(rho, rho) - _log_integral(np.clip(c.right - flat, 0.0, rho), rho)
        u = poly + self._enr[k][0] * left_part + self._enr[k][1] * right_part
        return np.where((flat > c.left) & (flat < c.right), u, 0.0).reshape(x.shape)

    def slope_sides(self, k: int, x: float) -> tuple[float, float]:
        """``phi`` on crack ``k`` just left and just right of ``x``: one value, ``phi`` is continuous
        under the far field (a point force's jump is :class:`~quasistatic.methods.collinear_hpload.LoadedHpCracks`')."""
        here = float(self.slope(k, np.array([float(x)]))[0])
        return here, here

    def tip_slope(self, k: int, side: int) -> float:
        """``phi`` at the tip: the first (left) or last (right) nodal value."""
        end = np.array([-1.0 if side == 0 else 1.0])
        return float(leg.legvander(end, self.p)[0] @ self._coef[k][:, 0 if side == 0 else -1])

    def crack_volume(self, k: int) -> float:
        """``Delta V_k = 2 int u2 = 2 int phi(t) (right - t) dt``: Gauss-Legendre per element (exact for
        the polynomial pieces) and the enrichments in closed form, ``rho^3/9`` and
        ``2a (-rho^2/4) + rho^3/9`` (their ``int (right - t) v``)."""
        mesh, c = self._meshes[k], self.cracks.cracks[k]
        g, w = leg.leggauss(self.p + 2)
        t = mesh.middle[:, None] + mesh.h[:, None] * g[None, :]
        vals = (leg.legvander(g, self.p) @ self._coef[k]).T               # (elements, nodes)
        poly = np.sum(mesh.h[:, None] * w[None, :] * (c.right - t) * vals)
        rho = _tip_rho(mesh)
        left_enr = 2.0 * c.half_length * (-0.25 * rho**2) + rho**3 / 9.0
        right_enr = -rho**3 / 9.0
        return float(2.0 * (poly + self._enr[k][0] * left_enr + self._enr[k][1] * right_enr))


def solve(cracks: Collinear, p: int, gamma0: float, zeta1: float, pressures) -> tuple[HpCracks, FactoredSystem]:
    """(3.41) on every crack at degree ``p``; ``pressures[k]`` the uniform pressure on crack ``k``."""
    asm = assemble(cracks, p, gamma0 / zeta1)
    system = equilibrated(gamma0 * asm.a1 + zeta1 * asm.a0)
    rhs = np.zeros(asm.a0.shape[0])
    pressures = np.asarray(pressures, float)
    nc = asm.points.r.size
    rhs[:nc] = -pressures[asm.points.crack]
    return HpCracks(cracks, asm, solve_equilibrated(system, rhs), p), system
