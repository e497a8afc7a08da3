"""Far-field load histories in time: piecewise linear through given points.

``sigma(t)`` is linear between the points ``(t_i, sigma_i)`` (ramps, holds,
unloading, cycles) and undefined outside ``[t_0, t_end]``.  The dynamic driver
integrates between consecutive points, where ``sigma`` is smooth, so that its
integrator keeps its order across the kinks.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, eq=False)
class LoadHistory:
    """``sigma(t)`` through ``times`` (strictly increasing) and ``values`` (>= 0), scene units."""

    times: np.ndarray
    values: np.ndarray

    @classmethod
    def ramp(cls, start: float, rate: float, duration: float) -> LoadHistory:
        """``sigma = start + rate t`` on ``[0, duration]``."""
        return cls(np.array([0.0, duration]), np.array([start, start + rate * duration]))

    @property
    def start(self) -> float:
        return float(self.times[0])

    @property
    def end(self) -> float:
        return float(self.times[-1])

    def __call__(self, t: float) -> float:
        """``sigma(t)``."""
        return float(np.interp(t, self.times, self.values))

    def segment(self, t: float) -> int:
        """Index ``i`` of the piece ``[t_i, t_{i+1}]`` holding ``t`` (the later piece at a point)."""
        return int(min(max(np.searchsorted(self.times, t, side="right") - 1, 0), self.times.size - 2))

    def rate(self, t: float) -> float:
        """``d sigma / dt`` on the piece holding ``t``."""
        i = self.segment(t)
        return float((self.values[i + 1] - self.values[i]) / (self.times[i + 1] - self.times[i]))

    def breakpoints(self, t0: float, t1: float) -> np.ndarray:
        """``t0``, the points strictly inside ``(t0, t1)``, and ``t1``: the pieces to integrate over."""
        inner = self.times[(self.times > t0) & (self.times < t1)]
        return np.concatenate([[t0], inner, [t1]])

    def first_reaching(self, level: float, t0: float, t1: float) -> float | None:
        """The first ``t`` in ``[t0, t1]`` with ``sigma(t) >= level`` (exact: linear pieces), or None."""
        cuts = self.breakpoints(t0, t1)
        for lo, hi in itertools.pairwise(cuts):
            s_lo, s_hi = self(lo), self(hi)
            if s_lo >= level:
                return float(lo)
            if s_hi >= level:
                return float(lo + (level - s_lo) / (s_hi - s_lo) * (hi - lo))
        return None


@dataclass(frozen=True, eq=False)
class PartsHistory:
    """The factor histories ``F_j(t)`` of a load made of parts (``[[load.parts]]`` in a dynamic run),
    each a :class:`LoadHistory` over the same span; ``lead`` the part whose factor is the run's load.

    Between the union of the parts' points every ``F_j`` is linear, so any fixed linear combination
    ``w . F(t)`` is too, and the first time it reaches a level is exact (:meth:`first_reaching`)."""

    parts: tuple
    lead: int = 0

    @property
    def start(self) -> float:
        return self.parts[self.lead].start

    @property
    def end(self) -> float:
        return self.parts[self.lead].end

    @property
    def times(self) -> np.ndarray:
        """Every part's points, merged."""
        return np.unique(np.concatenate([p.times for p in self.parts]))

    def __call__(self, t: float) -> np.ndarray:
        """``F(t)``, one factor per part."""
        return np.array([p(t) for p in self.parts])

    def rate(self, t: float) -> np.ndarray:
        """``dF/dt`` on the piece of the merged points holding ``t``."""
        times = self.times
        i = int(min(max(np.searchsorted(times, t, side="right") - 1, 0), times.size - 2))
        lo, hi = float(times[i]), float(times[i + 1])
        return (self(hi) - self(lo)) / (hi - lo)

    def breakpoints(self, t0: float, t1: float) -> np.ndarray:
        """``t0``, every part's points strictly inside ``(t0, t1)``, and ``t1``."""
        times = self.times
        return np.concatenate([[t0], times[(times > t0) & (times < t1)], [t1]])

    def largest(self) -> float:
        """The largest ``sum_j |F_j|`` over the points (a scale of the load)."""
        return float(max(np.abs(self(t)).sum() for t in self.times))

    def first_reaching(self, weights: np.ndarray, level: float, t0: float, t1: float) -> float | None:
        """The first ``t`` in ``[t0, t1]`` where ``max_i weights_i . F(t) >= level`` (``weights`` of shape
        ``(m, parts)``), exact on the linear pieces, or None."""
        w = np.atleast_2d(np.asarray(weights, dtype=float))
        if w.shape[0] == 0:
            return None
        for lo, hi in itertools.pairwise(self.breakpoints(t0, t1)):
            c_lo, c_hi = w @ self(lo), w @ self(hi)
            if np.any(c_lo >= level):
                return float(lo)
            up = c_hi >= level
            if np.any(up):
                frac = (level - c_lo[up]) / (c_hi[up] - c_lo[up])
                return float(lo + float(np.min(frac)) * (hi - lo))
        return None

    def first_magnitude_reaching(self, weights: np.ndarray, level: float, t0: float, t1: float) -> float | None:
        """The first ``t`` in ``[t0, t1]`` where ``max_i |weights_i . F(t)| >= level``, exact on the
        linear pieces (:meth:`first_reaching` of ``+-weights``), or None."""
        w = np.atleast_2d(np.asarray(weights, dtype=float))
        return self.first_reaching(np.vstack([w, -w]), level, t0, t1)
