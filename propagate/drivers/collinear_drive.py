"""What drives the tips of several cracks in time: one load pattern times ``sigma(t)``, or a load made
of parts, each with its own factor ``F_j(t)`` (issues 26 and 27; docs/collinear_loads.md (Q29)).

:class:`~propagate.drivers.collinear_dynamic.CollinearDynamicSimulation` asks the drive for the row's
load, the configuration's state at an instant, each tip's ``G`` from the unit rates the integrator
keeps, the strain ``stop.large_strain`` judges, and, while no tip moves, the instant a tip starts.

* :class:`PatternDrive`: ``G_i = (sigma/E)^2 g1_i E L`` (Q6), every answer a scaling of the unit one.
* :class:`PartsDrive`: ``G_i = E L u_i^2`` with ``u_i = sum_j (F_j / E) alpha_ji`` (Q27) where it opens
  the tip, else 0.  Between the merged points of the parts' histories every ``F_j`` is linear in
  ``t``, so on a frozen configuration each ``u_i`` is too, and the instant a tip starts is exact; so
  is ``large_strain`` (the tips' slopes and the one-sided slopes at the forces are linear in ``F``).
  Each part's work conjugate is ``D_j = sum_k C_jk F_k / E`` with ``C`` the parts' cross works (Q30):
  the budget is Clapeyron's, ``work = F . D - int D . dF`` and ``stored = F . D / 2``, as for one pattern.
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from ..physics.collinear_parts import CombinedCollinearTips
from ..physics.collinear_tips import CollinearTips
from ..scene.loading import PartsHistory

#: a held or falling piece starts a tip only above its level by more than the solves' error
ABOVE = 1e-6


def make_drive(scene):
    """The scene's drive: :class:`PartsDrive` under ``[[load.parts]]``, else :class:`PatternDrive`."""
    return PartsDrive(scene) if scene.load_parts is not None else PatternDrive(scene)


class PatternDrive:
    """One pattern: ``CollinearTips`` at unit load, scaled by ``sigma(t)``."""

    parts = False

    def __init__(self, scene):
        self.scene, self.E = scene, scene.E
        self.tips = CollinearTips(scene)
        self.load = scene.load_history

    def factor(self, t: float) -> float:
        """The row's ``load``: ``sigma(t)``."""
        return self.load(t)

    def loaded(self, t: float) -> bool:
        return self.load(t) != 0.0

    def state(self, ends, t: float):
        """The configuration's state; its methods take the load :meth:`factor` ``(t)``."""
        return self.tips.state(ends)

    def rates(self, ends, resolution: int) -> tuple:
        return self.tips.rates(ends, resolution)

    def forces(self, rates: tuple, t: float) -> tuple[np.ndarray, float]:
        """``(G per tip, D)`` from the unit ``rates`` at ``t``: ``D`` the load's work conjugate."""
        g1, conjugate1, _ = rates
        s = self.load(t) / self.E
        return s * s * g1 * self.E * self.tips.length, s * float(conjugate1.sum())

    def strain(self, rates: tuple, t: float) -> float:
        """The largest strain ``stop.large_strain`` judges at ``t``."""
        return abs(self.load(t) / self.E) * float(np.max(rates[2]))

    def strains(self, rates: tuple, t: float) -> np.ndarray:
        """Each tip's ``|u2,1|``, then each force's kink, at ``t`` (for the event's message)."""
        return rates[2] * abs(self.load(t)) / self.E

    def rate(self, t: float) -> float:
        """The factor's rate in the complementary work's integrand ``D ds/dt``."""
        return self.load.rate(t)

    def load_rate(self, t: float) -> float:
        return self.load.rate(t)

    def complementary(self, state, t0: float, t1: float) -> float:
        """``int D dsigma`` over ``[t0, t1]`` on a frozen configuration (``D = (s/E) D1``)."""
        s0, s1 = self.load(t0), self.load(t1)
        return 0.5 * float(state.conjugate1.sum()) * (s1 * s1 - s0 * s0) / self.E

    def stored(self, state, t: float) -> float:
        """``sigma D / 2`` at ``t`` on the configuration ``state`` (as if loaded from zero)."""
        s = self.load(t)
        return 0.5 * (s / self.E) * s * float(state.conjugate1.sum())

    def first_start(self, state, resistance: float, t0: float, t1: float) -> tuple[float | None, float]:
        """``(t_c, critical)`` on a frozen configuration: the first time a tip's criterion holds (or
        None) and the load there."""
        sigma_c = float(np.min(state.critical_loads(resistance, self.E)))
        for lo, hi in itertools.pairwise(self.load.breakpoints(t0, t1)):
            if self.load(hi) <= self.load(lo):
                if self.load(lo) > sigma_c * (1.0 + ABOVE):
                    return float(lo), sigma_c
                continue
            found = self.load.first_reaching(sigma_c, lo, hi)
            if found is not None:
                return found, sigma_c
        return None, sigma_c

    def starting(self, state, resistance: float, critical: float, t: float) -> np.ndarray:
        """The tips that start at ``t``: those whose ``G`` is ``R`` now, and under a load held above it
        (from the start) every tip past it (a stopped tip's start fires only as its ``G`` rises through ``R``)."""
        return state.critical_loads(resistance, self.E) <= max(critical, self.load(t)) * (1.0 + 1e-12)

    def state_strains(self, state, t: float) -> np.ndarray:
        """The frozen configuration's strains at ``t`` (for the event's message)."""
        return state.strains(self.E, self.E) * abs(self.load(t)) / self.E

    def first_strain(self, state, limit: float, t0: float, t1: float) -> float | None:
        """The first time on ``[t0, t1]`` the frozen configuration's strain reaches ``limit``."""
        unit = state.strains(self.E, self.E)      # |u2,1| per tip and per force at the load E
        if unit.max() <= 0.0:
            return None
        t_s = self.load.first_reaching(limit / unit.max() * self.E, t0, t1)
        return t_s if t_s is not None and self.load(t_s) > 0.0 else None


class PartsDrive:
    """``[[load.parts]]``: each part's ``CollinearTips`` at unit load, summed at ``F(t) / E`` (Q27)."""

    parts = True

    def __init__(self, scene):
        self.scene, self.E = scene, scene.E
        self.tips = CombinedCollinearTips(scene)
        self.load = PartsHistory(tuple(self.tips.factors), scene.lead_part)
        self.lead = scene.lead_part

    def factor(self, t: float) -> float:
        """The row's ``load``: the lead part's factor."""
        return float(self.load.parts[self.lead](t))

    def loaded(self, t: float) -> bool:
        return bool(np.any(self.load(t) != 0.0))

    def state(self, ends, t: float):
        return self.tips.state_at(ends, self.load(t))

    def rates(self, ends, resolution: int) -> tuple:
        return self.tips.signed_rates(ends, resolution)

    def forces(self, rates: tuple, t: float) -> tuple[np.ndarray, np.ndarray]:
        """``(G per tip, D per part)``: ``G = E L u^2`` where ``u`` opens the tip (Q27), ``D = C F / E`` (Q30)."""
        s = self.load(t) / self.E
        u = np.maximum(s @ rates[0], 0.0)
        return u * u * self.E * self.tips.length, rates[3] @ s

    def strains(self, rates: tuple, t: float) -> np.ndarray:
        s = self.load(t) / self.E
        _, slopes, limits, _ = rates
        kinks = np.abs(np.tensordot(s, limits, axes=1)).max(axis=1, initial=0.0) if limits.shape[1] else np.zeros(0)
        return np.concatenate([np.abs(s @ slopes), kinks])

    def strain(self, rates: tuple, t: float) -> float:
        return float(np.max(self.strains(rates, t)))

    def rate(self, t: float) -> np.ndarray:
        """``dF/dt``: the complementary work's integrand is ``D . dF/dt``."""
        return self.load.rate(t)

    def load_rate(self, t: float) -> float:
        return self.load.parts[self.lead].rate(t)

    def complementary(self, state, t0: float, t1: float) -> float:
        """``int D . dF`` over ``[t0, t1]`` on a frozen configuration: ``C`` symmetric makes it
        ``(F1 C F1 - F0 C F0) / (2 E)`` (Q30)."""
        f0, f1 = self.load(t0), self.load(t1)
        return 0.5 * float(f1 @ state.works @ f1 - f0 @ state.works @ f0) / self.E

    def stored(self, state, t: float) -> float:
        """``F . D / 2 = F C F / (2 E)`` at ``t`` (Q30)."""
        f = self.load(t)
        return 0.5 * float(f @ state.works @ f) / self.E

    def first_start(self, state, resistance: float, t0: float, t1: float) -> tuple[float | None, float]:
        """As :meth:`PatternDrive.first_start`: the first time a tip's ``u_i`` reaches ``sqrt(R/(E L))``
        rising (or stands above it by more than the solves' error on a piece where it does not rise);
        the lead factor at which that tip's ``G = R`` there (the others at that time's factors)."""
        root = math.sqrt(resistance / (self.E * self.tips.length))
        alpha = state.alpha / self.E
        for lo, hi in itertools.pairwise(self.load.breakpoints(t0, t1)):
            c_lo, c_hi = self.load(lo) @ alpha, self.load(hi) @ alpha
            rising = c_hi > c_lo
            if np.any(~rising & (c_lo > root * (1.0 + ABOVE))):
                return float(lo), self._critical(state, resistance, float(lo))
            up = rising & (c_hi >= root)
            if np.any(up):
                frac = np.where(c_lo[up] >= root, 0.0, (root - c_lo[up]) / (c_hi[up] - c_lo[up]))
                t_c = float(lo + float(frac.min()) * (hi - lo))
                return t_c, self._critical(state, resistance, t_c)
        return None, self._critical(state, resistance, t0)

    def _critical(self, state, resistance: float, t: float) -> float:
        """The smallest of the tips' critical lead factors with the others at their factors at ``t``."""
        return float(np.min(self.tips.state_at(state.cracks, self.load(t)).critical_loads(resistance, self.E)))

    def starting(self, state, resistance: float, critical: float, t: float) -> np.ndarray:
        """The tips whose ``G`` is at least ``R`` (to rounding) at ``t``."""
        now = self.tips.state_at(state.cracks, self.load(t))
        return now.release_rates(self.factor(t), self.E) >= resistance * (1.0 - 1e-12)

    def state_strains(self, state, t: float) -> np.ndarray:
        return self.tips.state_at(state.cracks, self.load(t)).strains(self.factor(t), self.E)

    def first_strain(self, state, limit: float, t0: float, t1: float) -> float | None:
        """The first time on ``[t0, t1]`` any tip's ``|u2,1|`` or any force's one-sided slope reaches
        ``limit``: each is ``|w . F(t)| / E`` (the parts' unit values ``w``)."""
        slopes = np.array([np.nan_to_num([t.tip_slope for t in u.solution.tips], nan=0.0) for u in state.units])
        limits = np.array([np.asarray(u.force_limits1, dtype=float).ravel() for u in state.units])
        w = np.hstack([slopes, limits]).T / self.E
        t_s = self.load.first_magnitude_reaching(w, limit, t0, t1)
        return t_s if t_s is not None and self.loaded(t_s) else None
