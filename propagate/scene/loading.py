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
