"""Constant surface tension on several cracks of one line under face loads fixed in the body, by hp
collocation on meshes graded to every tip and to the load's breakpoints (issues 26 and 27;
docs/collinear_loads.md, (Q20)-(Q21)).

The equation on crack ``k`` is (Q0) with the load on its right, ``gamma0 phi' + zeta1 sum_m H_m[phi_m]
= -p(x) - sum_f P_f delta(x - x_f)``.  Its local behaviour at a breakpoint is the single crack's
(docs/loads_constant.md (C1)-(C4)), which does not use the symmetry: at a force the string carries
it, ``gamma0 [phi] = -P`` (C1), with ``(x - x_f) ln|x - x_f|`` on both sides; at a pressure jump
``(x - c)^2 ln|x - c|``; at a kink one order milder.  So, as in :mod:`quasistatic.methods.hpload`:

* each crack's mesh is :func:`quasistatic.methods.collinear_hp.crack_mesh` (both halves graded to
  their tips) with every breakpoint on its faces added as a node, and on both sides of it nodes
  graded geometrically toward it from half the gap to its neighbours, down to ``FORCE_DEPTH``,
  ``JUMP_DEPTH`` or ``KINK_DEPTH`` of that width;
* at a force ``phi`` has two vertex unknowns and the jump condition (C1) is one more equation;
* the degree falls toward a breakpoint by one per layer of its grading, down to 4, as for one crack
  (:func:`quasistatic.methods.hpload.degrees`: the small elements there need less);
* every node is kept as a distance from its own half's tip, so that the tip elements keep their digits.

Everything else is :mod:`~quasistatic.methods.collinear_hp`'s: the degree ``p`` on the other elements,
the tip enrichments, the closure ``int phi = 0`` per crack, and the transforms by Legendre functions of
the second kind, now with the loaded meshes' own unknowns, and for a periodic row the images at
``+-W, +-2W`` and the remainder (Q3).  The far field's right side is replaced by ``-p`` at the
collocation points.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.polynomial import legendre as leg

from ..models.cracks import Collinear, Crack
from ..models.line_loads import LineLoad
from ..numerics.linalg import FactoredSystem, equilibrated, solve_equilibrated
from .collinear_hp import (
    Assembly,
    CrackMesh,
    HpCracks,
    _collocation,
    _own,
    _remainder_block,
    _transforms,
    crack_mesh,
    scatter,
)
from .collinear_lefm import IMAGES
from .hp import levels_for, tip_distances
from .hpload import FORCE_DEPTH, JUMP_DEPTH, KINK_DEPTH, LOWEST, MERGE, RATIO, SLOPE

DEPTHS = {"force": FORCE_DEPTH, "jump": JUMP_DEPTH, "kink": KINK_DEPTH}


def breakpoints(crack: Crack, load: LineLoad) -> list[tuple[float, str, float]]:
    """``(x, kind, P)`` of the load's breakpoints strictly inside ``crack``, left to right: point
    forces (``P`` their force), and the pieces' ends where the pressure jumps or its slope does."""
    out = {x: ("force", p) for x, p in load.forces if crack.left < x < crack.right and p}
    ends = {v for lo, hi, _, _ in load.pieces for v in (lo, hi) if crack.left < v < crack.right}
    for x in ends:
        if x in out:
            continue
        sides = [_one_side(load, x, from_left) for from_left in (True, False)]
        if sides[0][0] != sides[1][0]:
            out[x] = ("jump", 0.0)
        elif sides[0][1] != sides[1][1]:
            out[x] = ("kink", 0.0)
    return [(x, kind, p) for x, (kind, p) in sorted(out.items())]


def _one_side(load: LineLoad, x: float, from_left: bool) -> tuple[float, float]:
    """The pressure and its slope at ``x`` from the left (the pieces with ``lo < x <= hi``) or the right."""
    value = slope = 0.0
    for lo, hi, p_lo, p_hi in load.pieces:
        if (lo < x <= hi) if from_left else (lo <= x < hi):
            s = (p_hi - p_lo) / (hi - lo)
            value, slope = value + p_lo + s * (x - lo), slope + s
    return value, slope


@dataclass(frozen=True)
class LoadedMesh:
    """One crack's mesh (a :class:`~quasistatic.methods.collinear_hp.CrackMesh`), its nodes as
    distances from the left and the right tip (each half ascending from its tip, the centre in both),
    and ``(node, P)`` of its forces (nodes numbered left to right, 0 the left tip)."""

    mesh: CrackMesh
    left: np.ndarray
    right: np.ndarray
    forces: tuple
    #: per element, how many layers inside a breakpoint's grading it lies (0 the outermost; ``inf``
    #: outside every grading)
    layers: np.ndarray = None

    def degrees(self, p: int) -> np.ndarray:
        """Each element's degree: ``p``, and ``max(LOWEST, p - SLOPE j)`` on layer ``j`` of a breakpoint's
        grading (as for one crack, :func:`quasistatic.methods.hpload.degrees`); the tip elements ``p``."""
        out = np.full(self.layers.size, p, dtype=int)
        graded = np.isfinite(self.layers)
        out[graded] = np.maximum(min(LOWEST, p), p - SLOPE * self.layers[graded].astype(int))
        out[0] = out[-1] = p
        return out


def loaded_mesh(crack: Crack, levels: int, breaks: list) -> LoadedMesh:
    """The tip grading of :func:`~quasistatic.methods.collinear_hp.crack_mesh` on ``levels`` levels,
    the breakpoints ``breaks`` and the gradings toward them (module docstring)."""
    a = crack.half_length
    halves = [set(a * tip_distances(levels)), set(a * tip_distances(levels))]       # from the left, right tip

    def to_half(x: float) -> tuple[int, float]:
        """The half and the distance from its tip; within ``MERGE a`` of a tip grading's node (the
        centre among them), that node."""
        h, d = (0, x - crack.left) if x <= crack.centre else (1, crack.right - x)
        near = min(halves[h], key=lambda n: abs(n - d))
        return (h, near) if abs(near - d) <= MERGE * a else (h, d)

    for x, _, _ in breaks:
        h, d = to_half(x)
        halves[h].add(d)
    base = np.array(sorted([crack.left + d for d in halves[0]] + [crack.right - d for d in halves[1] if d < a]))
    zones = []
    for x, kind, _ in breaks:
        h, d = to_half(x)
        j = int(np.argmin(np.abs(base - (crack.left + d if h == 0 else crack.right - d))))
        for side, neighbour in ((-1.0, j - 1), (1.0, j + 1)):
            width = 0.5 * abs(base[neighbour] - x)
            zones.append((x, side, width))
            steps = np.arange(int(np.ceil(np.log(DEPTHS[kind]) / np.log(RATIO))) + 1)
            toward_tip = side < 0.0 if h == 0 else side > 0.0               # the side nearer this half's tip
            graded = d + (-1.0 if toward_tip else 1.0) * width * RATIO**steps
            halves[h].update(graded[graded <= a])
            halves[1 - h].update(2.0 * a - graded[graded > a])              # past the centre: the other half
    cleaned = []
    for half in halves:
        d = np.array(sorted(half))
        keep = np.concatenate([[True], np.diff(d) > MERGE * a])
        d = d[keep]
        d[0], d[-1] = 0.0, a
        cleaned.append(d)
    dl, dr = cleaned
    mesh = _mesh_of(crack, dl, dr, levels)
    nodes_x = np.concatenate([crack.left + dl, (crack.right - dr[::-1])[1:]])
    forces = tuple((int(np.argmin(np.abs(nodes_x - x))), p) for x, kind, p in breaks if kind == "force")
    return LoadedMesh(mesh, dl, dr, forces, _layers(nodes_x, zones))


def _layers(nodes_x: np.ndarray, zones: list) -> np.ndarray:
    """Each element's layer in the gradings ``zones`` ``(breakpoint, side, width)``: ``j`` where its end
    away from the breakpoint lies ``width q^j`` from it (the smallest over the zones), else ``inf``."""
    layer = np.full(nodes_x.size - 1, np.inf)
    lo, hi = nodes_x[:-1], nodes_x[1:]
    for b, side, width in zones:
        far, near = (hi - b, lo - b) if side > 0 else (b - lo, b - hi)
        inside = (near >= -1e-12 * width) & (far <= width * (1.0 + 1e-9)) & (far > 0.0)
        j = np.rint(np.log(far[inside] / width) / np.log(RATIO))
        layer[inside] = np.minimum(layer[inside], j)
    return layer


def _mesh_of(crack: Crack, dl: np.ndarray, dr: np.ndarray, levels: int) -> CrackMesh:
    """Elements left to right: the left half's from its tip distances ``dl``, the right half's from ``dr``."""
    if dl.size == dr.size and np.array_equal(dl, dr) and np.array_equal(dl, crack.half_length * tip_distances(levels)[::-1]):
        return crack_mesh(crack.left, crack.right, levels)             # no breakpoint: today's mesh, bit for bit
    dist = dr[::-1]
    nl, nr = dl.size - 1, dr.size - 1
    return CrackMesh(anchor=np.concatenate([np.full(nl, crack.left), np.full(nr, crack.right)]),
                     toward=np.concatenate([np.ones(nl), -np.ones(nr)]),
                     dm=np.concatenate([0.5 * (dl[:-1] + dl[1:]), 0.5 * (dist[:-1] + dist[1:])]),
                     h=np.concatenate([0.5 * (dl[1:] - dl[:-1]), 0.5 * (dist[:-1] - dist[1:])]), levels=levels)


def _dofs(degrees: np.ndarray, p: int, forces: tuple) -> tuple[np.ndarray, list, int]:
    """Each element's shape functions -> the crack's unknowns, ``(elements, p + 1)`` (``-1``: a bubble
    above the element's degree): vertices ``0..elements``, one more vertex per force (the right-hand
    limit at its node), each element's ``degree - 1`` bubbles, the two tips' enrichments last; per force
    ``(left unknown, right unknown, P)``; and the count."""
    elements = degrees.size
    out = np.full((elements, p + 1), -1, dtype=int)
    out[:, 0] = np.arange(elements)
    out[:, 1] = np.arange(1, elements + 1)
    jumps = []
    for f, (node, force) in enumerate(forces):
        out[node, 0] = elements + 1 + f
        jumps.append((node, elements + 1 + f, force))
    first = elements + 1 + len(forces) + np.concatenate([[0], np.cumsum(degrees - 1)[:-1]])
    for e in range(elements):
        out[e, 2:degrees[e] + 1] = first[e] + np.arange(degrees[e] - 1)
    return out, jumps, int(elements + 1 + len(forces) + np.sum(degrees - 1) + 2)


def assemble(cracks: Collinear, p: int, eps: float, load: LineLoad) -> tuple[Assembly, np.ndarray, list]:
    """``(assembly, rhs, loaded meshes)``: ``(gamma0 A1 + zeta1 A0) c = rhs`` with rows the
    collocation points of every crack, then the closures, then the forces' jump conditions (C1) (rows
    of ``A1``: ``gamma0`` times a jump)."""
    meshes = []
    for k, c in enumerate(cracks.cracks):
        near = min(eps, *cracks.tip_gaps(k))
        meshes.append(loaded_mesh(c, levels_for(near / c.half_length), breakpoints(c, load)))
    degrees = [m.degrees(p) for m in meshes]
    dofs_of, jumps_of, sizes = zip(*(_dofs(d, p, m.forces) for m, d in zip(meshes, degrees, strict=True)), strict=True)
    offsets = np.concatenate([[0], np.cumsum(sizes)])
    n = int(offsets[-1])
    pts = _collocation([m.mesh for m in meshes], p, degrees)
    nc = pts.r.size
    a1, a0 = np.zeros((n, n)), np.zeros((n, n))
    rhs = np.zeros(n)
    rhs[:nc] = -load.pressure(pts.x)
    everywhere = np.arange(nc)
    row = nc + cracks.count
    shifts = [0.0] if cracks.period is None else [i * cracks.period for i in range(-IMAGES, IMAGES + 1)]
    for m, lm in enumerate(meshes):
        o, size = int(offsets[m]), sizes[m]
        mine = np.nonzero(pts.crack == m)[0]
        _own(a1, a0, lm.mesh, pts, mine, nc + m, o, size, p, dofs_of[m])
        for shift in shifts:                         # the neighbours, and a row's images (the load repeats)
            rows = everywhere[pts.crack != m] if shift == 0.0 else everywhere
            if rows.size:
                _transforms(a0, lm.mesh, pts.take(rows), rows, shift, o, size, p, dofs_of[m])
        if cracks.period is not None:
            block, enr = _remainder_block(pts, lm.mesh, cracks.period, p)
            scatter(a0, everywhere, dofs_of[m], o, block)
            a0[:nc, o + size - 2:o + size] += enr
        for node, right, force in jumps_of[m]:
            a1[row, o + right] += 1.0
            a1[row, o + node] -= 1.0                               # the left element's right vertex
            rhs[row] = -force
            row += 1
    return Assembly(a1, a0, [lm.mesh for lm in meshes], offsets, list(dofs_of), pts), rhs, meshes


class LoadedHpCracks(HpCracks):
    """:class:`~quasistatic.methods.collinear_hp.HpCracks` on the loaded meshes: a point finds its
    element among its half's own tip distances."""

    def __init__(self, cracks: Collinear, asm: Assembly, raw: np.ndarray, p: int, meshes: list):
        super().__init__(cracks, asm, raw, p)
        self._halves = [(m.left, m.right) for m in meshes]

    def _locate(self, k: int, x: np.ndarray) -> tuple:
        mesh, c = self._meshes[k], self.cracks.cracks[k]
        dl, dr = self._halves[k]
        x = np.asarray(x, float).ravel()
        right = x > c.centre
        r = np.where(right, c.right - x, x - c.left)
        jl = np.clip(np.searchsorted(dl, r, side="right") - 1, 0, dl.size - 2)
        jr = np.clip(np.searchsorted(dr, r, side="right") - 1, 0, dr.size - 2)
        e = np.where(right, mesh.elements - 1 - jr, jl)
        s = (x - mesh.middle[e]) / mesh.h[e]
        return e, s, r, right

    def slope_sides(self, k: int, x: float) -> tuple[float, float]:
        """``phi`` on crack ``k`` just left and just right of ``x``: at a node of its mesh (a point
        force's, where ``phi`` jumps by ``-P / gamma0``, (C1)) the end values of the two elements that
        meet there; elsewhere the value at ``x`` twice.  The tip enrichment, which is continuous, is
        the same on both sides."""
        mesh = self._meshes[k]
        e, s, _, _ = self._locate(k, np.array([float(x)]))
        e, s = int(e[0]), float(np.clip(s[0], -1.0, 1.0))
        here = float(self.slope(k, np.array([float(x)]))[0])
        end = mesh.middle[e] + (mesh.h[e] if s > 0.0 else -mesh.h[e])          # the element's nearer end
        lo, hi = (e, e + 1) if s > 0.0 else (e - 1, e)
        # a force within MERGE a of a tip grading's node acts at that node (loaded_mesh); the elements
        # graded toward a force are as small as 1e-12 a, so the node is judged in x, not in s
        if abs(x - end) > 2.0 * MERGE * self.cracks.cracks[k].half_length or lo < 0 or hi >= mesh.elements:
            return here, here
        coef = self._coef[k]
        enrichment = here - float(leg.legval(s, coef[:, e]))
        return (float(coef[:, lo].sum()) + enrichment,                                   # P_n(+1) = 1
                float(coef[:, hi] @ (-1.0) ** np.arange(self.p + 1)) + enrichment)       # P_n(-1) = (-1)^n


def solve(cracks: Collinear, p: int, gamma0: float, zeta1: float,
          load: LineLoad) -> tuple[LoadedHpCracks, FactoredSystem]:
    """(Q20) on every crack at degree ``p`` under ``load`` (per unit factor, scaled); a row's images and
    remainder (Q3) as for the far field, the cell's load repeating with its cracks."""
    asm, rhs, meshes = assemble(cracks, p, gamma0 / zeta1, load)
    system = equilibrated(gamma0 * asm.a1 + zeta1 * asm.a0)
    return LoadedHpCracks(cracks, asm, solve_equilibrated(system, rhs), p, meshes), system
