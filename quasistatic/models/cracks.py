"""Several straight cracks on one line: their geometry and its validation (issue 27).

Lengths are scaled by one reference length ``L`` for all cracks (2.7 with ``a`` replaced by
``L``): crack ``k`` is the slit ``|x - c_k| <= a_k`` of the line ``y = 0``, and ``gamma0`` is
in units of ``E L``.  A single crack with ``c = 0``, ``a = 1`` is the dissertation's slit
``-1 <= X1 <= 1``.

A periodic row repeats one cell ``[-W/2, W/2)`` of cracks with period ``W`` along the line; its
cracks must fit in the cell with room to spare at the cell's ends (a crack reaching the cell's end
would touch its image).

Tips are numbered per crack, left (``tip 0``, at ``c - a``) then right (``tip 1``, at ``c + a``);
``tips()`` lists them crack by crack in that order.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

from .parameters import check_finite


@dataclass(frozen=True)
class Crack:
    """One slit ``|x - centre| <= half_length`` (scaled by ``L``)."""

    centre: float
    half_length: float

    @property
    def left(self) -> float:
        return self.centre - self.half_length

    @property
    def right(self) -> float:
        return self.centre + self.half_length


@dataclass(frozen=True)
class Collinear:
    """Cracks on one line, ordered from left to right, and an optional period ``W`` (the periodic
    row; ``None`` for finitely many cracks in the infinite plane).

    Build with :func:`collinear`, which checks the geometry.
    """

    cracks: tuple[Crack, ...]
    period: float | None = None

    @property
    def count(self) -> int:
        return len(self.cracks)

    def gaps(self) -> list[float]:
        """The ligaments between neighbouring tips, left to right; for a row also the one across
        the cell's end (from the last crack's right tip to the first crack's image)."""
        out = [b.left - a.right for a, b in zip(self.cracks, self.cracks[1:])]
        if self.period is not None:
            out.append(self.cracks[0].left + self.period - self.cracks[-1].right)
        return out

    def tip_gaps(self, k: int) -> tuple[float, float]:
        """The ligament ahead of crack ``k``'s left and right tips (``inf`` where there is none)."""
        gaps = self.gaps()
        n = self.count
        if self.period is not None:
            return gaps[k - 1], gaps[k]
        return (gaps[k - 1] if k > 0 else math.inf), (gaps[k] if k < n - 1 else math.inf)

    def tips(self) -> list[tuple[int, int, float]]:
        """``(crack, side, x)`` of every tip, side 0 the left tip and 1 the right one."""
        return [(k, s, (c.left, c.right)[s]) for k, c in enumerate(self.cracks) for s in (0, 1)]

    def with_tips(self, moves: dict) -> Collinear:
        """The geometry after tip ``(k, side)`` moves outward by ``moves[(k, side)]`` (its own
        advance, negative to retreat); the other tips stay.  Not re-checked."""
        out = []
        for k, c in enumerate(self.cracks):
            left = c.left - moves.get((k, 0), 0.0)
            right = c.right + moves.get((k, 1), 0.0)
            out.append(Crack(0.5 * (left + right), 0.5 * (right - left)))
        return Collinear(tuple(out), self.period)


def collinear(centres, half_lengths, period: float | None = None, *, names: tuple = ("centre", "a0")) -> Collinear:
    """Check and order the cracks ``|x - centres[k]| <= half_lengths[k]``.

    Raises
    ------
    ValueError
        Naming the key (``names``: what the caller calls a crack's centre and half-length, and
        ``period``) and what is allowed: fewer than one crack, a half-length not > 0, cracks that
        overlap or touch (a zero gap), a period not larger than the cell's cracks.
    """
    centre_key, length_key = names
    centres, half_lengths = list(centres), list(half_lengths)
    if len(centres) < 1:
        raise ValueError("crack: at least one crack is needed, got none")
    if len(centres) != len(half_lengths):
        raise ValueError(f"crack: every crack needs a {centre_key} and an {length_key}")
    cracks = []
    for k, (c, a) in enumerate(zip(centres, half_lengths)):
        c = check_finite(f"crack[{k}].{centre_key}", c)
        a = check_finite(f"crack[{k}].{length_key}", a)
        if a <= 0.0:
            raise ValueError(f"crack[{k}].{length_key} must be > 0, got {a!r}")
        cracks.append((c, a, k))
    cracks.sort()
    for (c1, a1, k1), (c2, a2, k2) in itertools.pairwise(cracks):
        gap = (c2 - a2) - (c1 + a1)
        if gap < 0.0:
            raise ValueError(f"crack[{k1}] and crack[{k2}] overlap ({centre_key} +- {length_key}); "
                             "cracks on one line must be disjoint")
        if gap == 0.0:
            raise ValueError(f"crack[{k1}] and crack[{k2}] touch (a zero gap): merge them into one crack")
    out = Collinear(tuple(Crack(c, a) for c, a, _ in cracks), None)
    if period is not None:
        period = check_finite("period", period)
        span = out.cracks[-1].right - out.cracks[0].left
        if not period > span:
            raise ValueError(f"period must be larger than the row's cell of cracks ({span:.6g} "
                             f"from the first left tip to the last right tip), got {period!r}")
        out = Collinear(out.cracks, period)
    return out
