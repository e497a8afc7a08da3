"""Face loads on cracks of one line, fixed in the body (issue 27 with the loads of issue 26;
docs/collinear_loads.md).

A :class:`LineLoad` is what the load factor multiplies, in body coordinates scaled by the reference
length ``L`` of :mod:`quasistatic.models.cracks`: opposite point forces ``P`` (per unit thickness on
each face, opening) at positions ``x_f``, and linear pressure pieces ``(x_lo, x_hi, p_lo, p_hi)``.
It acts on whatever faces it covers: a force or the part of a piece that lies on no crack loads
nothing (there is no face there), and as the tips advance the faces they open come under the load
that is already in the body there (L0 of docs/loads.md, for every crack).

:meth:`LineLoad.on` gives one crack's share in that crack's own coordinate ``t = (x - c)/a`` on
``[-1, 1]``, which need not be even: a crack whose tips grew by different amounts sees its loads
off-centre (Q5).

The scene's patterns (:mod:`quasistatic.loads`) become line loads by :func:`from_pattern`:

* ``wedge``, ``position = b``: in *every* crack, ``F/2`` at ``c_k +- b`` (``F`` at ``c_k`` for ``b = 0``),
  ``c_k`` the crack's initial centre;
* ``pressure``, ``extent = e``: the pressure ``F`` on the union of the intervals ``|x - c_k| < e``
  (where two cracks' intervals overlap the pressure is ``F``, not ``2F``: one fluid);
* ``profile``: ``F p(|x|)`` about the body's origin ``x = 0``: a residual stress of the uncracked
  body is a field of the body, not of each crack.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..loads import FaceLoad, Patch, Profile, Wedge
from .cracks import Crack


@dataclass(frozen=True)
class LocalLoad:
    """One crack's share of a line load in its coordinate ``t = (x - c)/a``: ``forces`` ``(t, P)``
    (``P`` in units of ``E L``), ``pieces`` ``(t_lo, t_hi, p_lo, p_hi)`` (pressures in units of ``E``)."""

    forces: tuple = ()
    pieces: tuple = ()

    def mirrored(self) -> LocalLoad:
        """The same load seen in ``t -> -t`` (the crack's left tip becomes its right one)."""
        return LocalLoad(tuple((-t, p) for t, p in self.forces),
                         tuple((-hi, -lo, p_hi, p_lo) for lo, hi, p_lo, p_hi in self.pieces))

    @property
    def empty(self) -> bool:
        return not self.forces and not self.pieces


@dataclass(frozen=True)
class LineLoad:
    """Point forces ``forces`` ``(x_f, P)`` and linear pressure pieces ``pieces``
    ``(x_lo, x_hi, p_lo, p_hi)`` on the line, per unit load factor, in body coordinates (module
    docstring).  ``factor_unit``: ``"stress"`` (the factor is a pressure) or ``"force"`` (a force per
    unit thickness), which fixes how the factor scales (:meth:`scale`)."""

    forces: tuple = ()
    pieces: tuple = ()
    factor_unit: str = "stress"
    description: str = ""

    def on(self, crack: Crack) -> LocalLoad:
        """The load on ``crack``'s faces in its coordinate: forces strictly inside it, and every
        piece cut to it (a cut piece ends at the linear interpolant's value)."""
        c, a = crack.centre, crack.half_length
        forces = tuple(((x - c) / a, p) for x, p in self.forces if crack.left < x < crack.right and p)
        pieces = []
        for lo, hi, p_lo, p_hi in self.pieces:
            cut_lo, cut_hi = max(lo, crack.left), min(hi, crack.right)
            if cut_hi <= cut_lo or not (p_lo or p_hi):
                continue
            slope = (p_hi - p_lo) / (hi - lo)
            # a piece cut at a tip ends at t = +-1 exactly: (right - c)/a may round below 1, and the tip's
            # weight sqrt((1 + t)/(1 - t)) would miss sqrt(eps) of K (measured: 1.8e-8)
            t_lo = -1.0 if cut_lo == crack.left else (cut_lo - c) / a
            t_hi = 1.0 if cut_hi == crack.right else (cut_hi - c) / a
            pieces.append((t_lo, t_hi, p_lo + slope * (cut_lo - lo), p_lo + slope * (cut_hi - lo)))
        return LocalLoad(forces, tuple(pieces))

    def scaled(self, factor: float) -> LineLoad:
        """The same load times ``factor`` (every force and pressure)."""
        return LineLoad(tuple((x, factor * p) for x, p in self.forces),
                        tuple((lo, hi, factor * a, factor * b) for lo, hi, a, b in self.pieces),
                        self.factor_unit, self.description)

    def pressure(self, x) -> np.ndarray:
        """The pressure of the pieces at ``x`` (the forces are not a function)."""
        x = np.asarray(x, dtype=float)
        out = np.zeros(x.shape)
        for lo, hi, p_lo, p_hi in self.pieces:
            inside = (x >= lo) & (x <= hi)
            out[inside] = p_lo + (p_hi - p_lo) * (x[inside] - lo) / (hi - lo)
        return out

    def largest(self) -> float:
        """The largest force or pressure magnitude (a scale for residuals)."""
        return max([abs(p) for _, p in self.forces] + [max(abs(a), abs(b)) for _, _, a, b in self.pieces]
                   + [0.0])

    def breakpoints(self) -> tuple[float, ...]:
        """Where the load is not smooth in the body: forces and the pieces' ends."""
        return tuple(sorted({x for x, _ in self.forces} | {v for lo, hi, _, _ in self.pieces for v in (lo, hi)}))


def from_pattern(pattern: FaceLoad, centres, length: float = 1.0) -> LineLoad:
    """The line load of a scene's pattern (module docstring) for cracks whose initial centres are
    ``centres``, in body coordinates over ``length`` (the reference ``L``).  Per unit factor: a force
    ``F = 1`` is ``P = 1/L`` in units of ``E L`` times ``E``, a pressure ``F = 1`` is ``1`` in units
    of ``E`` times ``E``; :mod:`propagate.physics.collinear_tips` multiplies by the factor over ``E``."""
    centres = [float(c) / length for c in centres]
    if isinstance(pattern, Wedge):
        b = pattern.position / length
        forces = [(c + s * b, 0.5 / length) for c in centres for s in (-1.0, 1.0)] if b > 0.0 else \
            [(c, 1.0 / length) for c in centres]
        return LineLoad(tuple(forces), (), "force", pattern.describe())
    if isinstance(pattern, Patch):
        e = pattern.extent / length
        union = []
        for lo, hi in sorted((c - e, c + e) for c in centres):
            if union and lo <= union[-1][1]:
                union[-1] = (union[-1][0], max(union[-1][1], hi))
            else:
                union.append((lo, hi))
        return LineLoad((), tuple((lo, hi, 1.0, 1.0) for lo, hi in union), "stress",
                        f"pressure on |x - c_k| < {pattern.extent:g}")
    if isinstance(pattern, Profile):
        pieces = []
        for x0, x1, p0, p1 in zip(pattern.x[:-1], pattern.x[1:], pattern.p[:-1], pattern.p[1:], strict=True):
            if x1 > x0:
                pieces.append((x0 / length, x1 / length, float(p0), float(p1)))
                pieces.append((-x1 / length, -x0 / length, float(p1), float(p0)))
        return LineLoad((), tuple(sorted(pieces)), "stress", pattern.describe() + " about x = 0")
    raise ValueError(f"load pattern {pattern.kind!r} has no line load (the far field is solved as it stands)")

