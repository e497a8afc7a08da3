"""Constant surface tension under face loads fixed in the body, by hp collocation on a mesh graded
to the tips and to the load's breakpoints (issue 26; docs/loads_constant.md).

The equation.  A face pressure ``p(x)`` (even) and point forces ``P_j`` per face at ``x = +-b_j``
replace the far field on the right of (3.41)::

    gamma phi' + (zeta/pi) PV int phi(r)/(r - x) dr = -p(x) - sum_j P_j (delta(x - b_j) + delta(x + b_j)),

``int phi = 0`` (``phi`` odd).  The local behaviour at a breakpoint (docs/loads_constant.md,
(C1)-(C4)):

* a point force at ``b > 0``: integrating across ``b``, the string carries it,
  ``gamma [phi]_b = -P`` (C1): the slope jumps, the opening has a kink of finite angle, where LEFM
  has a log-infinite opening.  The Hilbert transform of the jump is ``-(zeta [phi]/pi) ln|x - b|``,
  so ``phi = [phi] H(x - b) + (zeta [phi] / (pi gamma)) (x - b) (ln|x - b| - 1) + ...`` (C2);
* a force at the centre (``b = 0``, all of it there): ``phi`` is odd, so ``phi(0+) = -P / (2 gamma)`` (C3);
* a jump of ``p`` at ``c``: ``phi'`` jumps by ``-[p]/gamma``, so ``phi ~ (x - c)^2 ln|x - c|``; a kink
  of ``p``: one order milder (C4).

The method.  The elements and shape functions of :mod:`quasistatic.methods.hp` (hierarchical
Legendre on each element, the tip enrichment ``s ln(s/rho)`` on the last, the transforms by the
Legendre functions of the second kind), on a mesh that adds to the tip grading each breakpoint of
the load and, on both of its sides, nodes graded geometrically toward it with the tip's ratio
(:func:`load_mesh`).  That is the hp-FEM remedy for the ``(x - b) ln|x - b|`` of (C2): exponential
convergence in the degree, the same ladder and estimates as the far field.  At a point force
``phi`` is discontinuous: two vertex unknowns, and the jump condition (C1) (or (C3)) as one more
equation.  ``resolution`` is the degree ``p``.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from numpy.polynomial import legendre as leg

from ..loads import FaceLoad
from ..numerics.linalg import FactoredSystem, equilibrated, solve_equilibrated
from .hp import (
    MERGE,
    RATIO,
    HpSeries,
    TipMesh,
    _enrichment,
    _shape_coefficients,
    element_moments,
    levels_for,
)

#: how far the grading toward a breakpoint goes, relative to the half-gap it starts from: a point
#: force's ``(x - b) ln|x - b|`` (C2) and a pressure jump's ``(x - c)^2 ln|x - c|`` (C4) are
#: resolved to about 1e-12 of the tip slope (docs/loads_constant.md, measured)
FORCE_DEPTH = 1e-10
JUMP_DEPTH = 1e-4
#: a kink of the pressure (its slope jumps): ``phi`` has ``(x - c)^3 ln|x - c|``, milder again
KINK_DEPTH = 1e-2
#: the degree falls by SLOPE per layer toward a breakpoint, down to LOWEST (:func:`degrees`; measured
#: in docs/loads_constant.md: the tip slope's error is unchanged, the unknowns fall by a third)
SLOPE = 1
LOWEST = 4


def _graded(centre: float, width: float, depth: float, direction: float) -> np.ndarray:
    """Distances ``centre + direction * width q^k``, ``k = 0..K`` with ``q^K <= depth``."""
    k = np.arange(math.ceil(math.log(depth) / math.log(RATIO)) + 1)
    return centre + direction * width * RATIO ** k


def breakpoints(load: FaceLoad) -> list[tuple[float, str]]:
    """The load's breakpoints on ``0 <= x < 1`` (``a = 1``) and their kinds: ``force`` (a point
    force), ``jump`` (the pressure jumps) or ``kink`` (its slope does).  ``x = 0`` is one only for
    a force there or a profile whose slope there is not zero (``p(|x|)`` then has a kink)."""
    out: dict[float, str] = {}
    for b, _ in load.point_forces(1.0):
        out[b] = "force"
    pieces = [] if load.point_forces(1.0) else load.pieces(1.0)
    ends = {}
    for lo, hi, p_lo, p_hi in pieces:
        ends.setdefault(lo, []).append(("start", p_lo))
        ends.setdefault(hi, []).append(("end", p_hi))
    for t, sides in ends.items():
        if not 0.0 <= t < 1.0 or t in out:
            continue
        left = [p for side, p in sides if side == "end"]
        right = [p for side, p in sides if side == "start"]
        if t == 0.0:
            lo, hi, p_lo, p_hi = pieces[0]
            if p_hi != p_lo:
                out[0.0] = "kink"
            continue
        left_p = left[0] if left else 0.0
        right_p = right[0] if right else 0.0
        out[t] = "jump" if left_p != right_p else "kink"
    return sorted(out.items())


def load_mesh(levels: int, breaks: list[tuple[float, str]]) -> tuple[np.ndarray, np.ndarray]:
    """The nodes as distances ``1 - x`` from the tip, descending from 1 (``x = 0``) to 0, and each
    element's layer: the tip grading :func:`quasistatic.methods.hp.tip_distances` on ``levels``
    levels, each breakpoint, and on each side of it nodes graded toward it from half the gap to
    its neighbours (:func:`_graded`).  An element of a breakpoint's grading has layer ``j`` if it
    lies ``j`` layers inside the grading (0: the outermost, the largest); the others have no layer
    (``inf``): :func:`degrees` gives the layers a degree falling linearly toward the breakpoint."""
    nodes = list(np.concatenate([RATIO ** np.arange(levels + 1), [0.0]]))
    for x_b, _ in breaks:
        d_b = 1.0 - x_b
        if min(abs(d_b - n) for n in nodes) > MERGE:
            nodes.append(d_b)
    base = np.array(sorted(set(nodes), reverse=True))
    extra, zones = [], []
    for x_b, kind in breaks:
        d_b = 1.0 - x_b
        j = int(np.argmin(np.abs(base - d_b)))
        depth = FORCE_DEPTH if kind == "force" else (JUMP_DEPTH if kind == "jump" else KINK_DEPTH)
        for side, neighbour in ((+1.0, j - 1), (-1.0, j + 1)):        # toward the centre, toward the tip
            if 0 <= neighbour < base.size:
                width = 0.5 * abs(base[neighbour] - d_b)
                graded = _graded(d_b, width, depth, side)
                extra.append(graded)
                zones.append((d_b, side, width, graded.size - 1))
    dist = np.array(sorted(set(np.concatenate([base, *extra]) if extra else base), reverse=True))
    layer = np.full(dist.size - 1, np.inf)
    for d_b, side, width, top in zones:
        far = np.where(side > 0, dist[:-1] - d_b, d_b - dist[1:])     # the element's end away from b
        near = np.where(side > 0, dist[1:] - d_b, d_b - dist[:-1])
        inside = (near >= -1e-300) & (far <= width * (1.0 + 1e-12)) & (far > 0.0)
        j = np.rint(np.log(far[inside] / width) / math.log(RATIO))
        layer[inside] = np.minimum(layer[inside], j)
    return dist, layer


def degrees(p: int, layer: np.ndarray) -> np.ndarray:
    """Each element's degree: ``p``, and on a breakpoint's grading ``max(LOWEST, p - SLOPE j)`` on
    layer ``j`` (the linear degree vector of hp-FEM on geometric meshes: the small elements next to
    a breakpoint need lower degrees than the large ones, whose neighbours carry ``p``)."""
    out = np.full(layer.size, p, dtype=int)
    graded = np.isfinite(layer)
    out[graded] = np.maximum(min(LOWEST, p), p - SLOPE * layer[graded].astype(int))
    out[-1] = p                                                      # the tip's element, with its enrichment
    return out


def _forces_at_nodes(dist: np.ndarray, load: FaceLoad) -> list[tuple[int, float]]:
    """``(node, P)`` of each point force (``P`` per face at ``+b``, per unit load factor)."""
    out = []
    for b, force in load.point_forces(1.0):
        j = int(np.argmin(np.abs(dist - (1.0 - b))))
        out.append((j, force))
    return out


def _dofs(deg: np.ndarray, forces: list[tuple[int, float]]) -> tuple[np.ndarray, list]:
    """Global index of each element's local shape functions, ``(elements, max degree + 1)``
    (``-1``: ``phi(0) = 0``, or a bubble above the element's degree), and per force ``(node, left
    unknown, right unknown)``.  The vertex of node ``j >= 1`` is unknown ``j - 1`` (so the tip's is
    ``elements - 1``, as in :mod:`quasistatic.methods.hp`); a force's right-hand limit (and
    ``phi(0+)`` for a force at the centre) follows the vertices; the bubbles after them; the tip
    enrichment last."""
    elements = deg.size
    right = {j: j - 1 for j in range(elements + 1)}
    right[0] = -1
    jumps = []
    extra = elements
    for j, _ in forces:
        right[j] = extra
        jumps.append((j, j - 1 if j > 0 else None, extra))
        extra += 1
    out = np.full((elements, int(deg.max()) + 1), -1, dtype=int)
    first = extra + np.concatenate([[0], np.cumsum(deg - 1)[:-1]])
    for e in range(elements):
        out[e, 0] = right[e]
        out[e, 1] = e
        out[e, 2:deg[e] + 1] = first[e] + np.arange(deg[e] - 1)
    return out, jumps


@lru_cache(maxsize=64)
def _local_rows(degree: int, points: int) -> tuple[np.ndarray, np.ndarray]:
    """The ``points`` Gauss nodes on the reference element and the local shape functions' slopes
    there (rows: nodes, columns: shape functions of ``degree``); per degree, not per element."""
    local = leg.leggauss(points)[0]
    slopes = leg.legvander(local, degree - 1) @ leg.legder(_shape_coefficients(degree), axis=0)
    for a in (local, slopes):
        a.flags.writeable = False
    return local, slopes


def assemble(p: int, levels: int, load: FaceLoad) -> tuple:
    """``(A1, A0, rhs, dist, dofs)``: ``(gamma A1 + zeta A0) c = rhs`` collocates (3.41) with the
    load on its right at the Gauss points (as many per element as its degree, :func:`degrees`;
    one more on the last, for the tip enrichment) and, per point force, its jump condition
    (C1)/(C3) (a row of ``A1``: the condition is ``gamma`` times a jump)."""
    dist, layer = load_mesh(levels, breakpoints(load))
    deg = degrees(p, layer)
    mesh = TipMesh(dist)
    ne = dist.size - 1
    dm, h = mesh.dm, mesh.h
    count = deg.copy()
    count[-1] += 1
    local = [_local_rows(int(d), int(c))[0] for d, c in zip(deg, count, strict=True)]
    r = np.concatenate([dm[e] - h[e] * local[e] for e in range(ne)])
    forces = _forces_at_nodes(dist, load)
    dofs, jumps = _dofs(deg, forces)
    points = r.size
    n = points + len(jumps)
    a1 = np.zeros((n, n), order="F")                # the LU's layout: no copy at the end
    a0 = np.zeros((n, n), order="F")
    moments = {}                                                  # per element, (points, degree + 1)
    for d in np.unique(deg):
        idx = np.nonzero(deg == d)[0]
        for e, m in zip(idx, element_moments(r, dm[idx], h[idx], int(d)), strict=True):
            moments[e] = m
    offsets = np.concatenate([[0], np.cumsum(count)])
    for e in range(ne):
        shape = _shape_coefficients(int(deg[e]))
        cols = dofs[e, :deg[e] + 1]
        keep = cols >= 0
        rows = slice(offsets[e], offsets[e + 1])
        dvals = _local_rows(int(deg[e]), int(count[e]))[1]
        a1[rows, cols[keep]] += dvals[:, keep] / h[e]
        block = (moments[e] @ shape) / np.pi
        a0[:points, cols[keep]] += block[:, keep]
    _, a1[:points, -1], a0[:points, -1] = _enrichment(r, 2.0 * h[-1])
    rhs = np.zeros(n)
    rhs[:points] = -load.pressure(1.0, 1.0 - r) if not forces else 0.0
    for row, ((j, left, right), (_, force)) in enumerate(zip(jumps, forces, strict=True), start=points):
        if left is None:                               # the centre: phi(0+) - phi(0-) = 2 phi(0+)
            a1[row, right] = 2.0
        else:
            a1[row, right], a1[row, left] = 1.0, -1.0
        rhs[row] = -force
    pad = np.full((ne, p + 1), -1, dtype=int)
    pad[:, :dofs.shape[1]] = dofs
    return np.asfortranarray(a1), np.asfortranarray(a0), rhs, dist, pad


def solve_under_load(p: int, gamma: float, zeta: float, load: FaceLoad, factor: float = 1.0,
                     levels: int | None = None) -> tuple[HpSeries, FactoredSystem]:
    """``(series, system)`` of (3.41) under ``factor`` times ``load`` (at ``a = 1``: scaled, the
    pressure in units of ``E``, a force in units of ``E a``) at degree ``p``; the tip grading on
    ``levels`` levels (default: the far field's, :func:`quasistatic.methods.hp.levels_for`).
    Equilibrated as :func:`quasistatic.methods.hp.solve_hp`."""
    if gamma <= 0.0:
        raise ValueError("the hp face-load method needs gamma0 > 0 (LEFM has the closed forms of quasistatic.loads)")
    a1, a0, rhs, dist, dofs = assemble(p, levels_for(gamma / zeta) if levels is None else levels, load)
    system = equilibrated(gamma * a1 + zeta * a0)
    raw = solve_equilibrated(system, factor * rhs)
    return HpSeries(raw, dist, dofs, p), system


#: the tip element's enrichment ``s ln(s/rho)`` in :func:`load_work`: geometric sub-intervals toward
#: the tip (ratio 1/10, down to 1e-16 of the element) with Gauss-Legendre on each
TIP_CUTS = 10.0 ** -np.arange(17.0)


def load_work(rep: HpSeries, load: FaceLoad) -> float:
    """The work of ``load`` (per unit factor, on the scaled crack) on the faces' opening ``u2`` of
    ``rep``, both faces (docs/loads.md (L14); docs/loads_constant.md (C5)): ``(4P or 2P) u2(b)``
    for forces ``P`` per face at ``+-b`` (or at the centre), ``u2`` continuous there (C1); for a
    pressure ``4 int_0^1 p u2 dt = -4 int_0^1 Pi phi dt`` by parts (``u2' = phi``, ``u2(1) = 0``,
    ``Pi(t) = int_0^t p``, piecewise quadratic), by Gauss-Legendre on each element (exact for the
    polynomial part: the mesh of ``rep``'s own load has a node at each breakpoint; another load's
    breakpoints are cut at too, so that the cross work of two loads (Q30) is as exact) and on
    geometric sub-intervals of the tip's element for its enrichment."""
    forces = load.point_forces(1.0)
    if forces:
        return float(sum((4.0 if b > 0.0 else 2.0) * force * float(rep.opening(np.array(b))) for b, force in forces))
    g, w = leg.leggauss(rep.p + 4)
    nodes = np.sort(rep.nodes[rep.nodes < 1.0])
    tip = nodes[-1]
    breaks = [v for lo, hi, _, _ in load.pieces(1.0) for v in (lo, hi) if 0.0 < v < 1.0]
    cuts = np.unique(np.concatenate([nodes, breaks, 1.0 - (1.0 - tip) * TIP_CUTS, [1.0]]))
    lo, hi = cuts[:-1, None], cuts[1:, None]
    t = 0.5 * (lo + hi) + 0.5 * (hi - lo) * g
    vals = load.pressure_integral(1.0, t.ravel()) * rep.slope(t.ravel())
    return float(-4.0 * np.sum(0.5 * (hi - lo) * w * vals.reshape(t.shape)))

