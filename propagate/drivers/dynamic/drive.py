"""What drives the tip in a dynamic run: the tip state at ``(a, t)`` and the load it is taken at.

The driver asks every criterion question as ``criterion.X(*drive.at(a, t))``; the drive answers from
the tip-state interpolants in ``a`` and the load history in ``t``.

* :class:`PatternDrive`: one load pattern times the factor ``sigma(t)``.  The unit-load state at ``a``
  and ``sigma(t)``: every quantity is a scaling of the unit one (the static problem is linear).
* :class:`PartsDrive`: ``[[load.parts]]``, each pattern ``j`` with its own factor ``F_j(t)``.  One
  interpolant per part; the state at ``(a, t)`` is the parts' unit states combined at ``F(t) / E``
  in units of ``E`` (:func:`~propagate.physics.combined_tips.combined_tip`), and the criterion is
  evaluated at ``sigma = E``.  ``G = E a u^2`` with ``u = sum_j (F_j / E) alpha_j(a)`` (L17); on a
  piece where every ``F_j`` is linear in ``t`` so is ``u``, and the time growth starts at a fixed
  length is exact (docs/dynamics.md (D15)).

Both give the row's load (:meth:`factor`: ``sigma``, or the lead part's factor), its critical load
(with the other parts at their factors at ``t``), the instant the criterion or ``stop.large_strain``
is first met on an arrested piece, and the energies of the budget: under parts each part's work
conjugate ``D_j = sum_k C_jk(a) F_k / E`` from the parts' cross works (D16).
"""

from __future__ import annotations

import math

import numpy as np

from ...physics.combined_tips import (
    admissible_faces,
    amplitudes,
    combined_profiles,
    combined_tip,
    critical_factor,
)


class PatternDrive:
    """One pattern: ``interp`` the unit-load tip states in ``a``, ``load`` the factor ``sigma(t)``."""

    parts = False

    def __init__(self, sim, interp):
        self.sim, self.interp, self.load = sim, interp, sim.load

    def at(self, a: float, t: float) -> tuple:
        """``(TipState, sigma)``: the criterion's arguments at ``(a, t)``."""
        return self.interp.tip_state(a), self.load(t)

    def factor(self, t: float) -> float:
        """The row's ``load``: ``sigma(t)``."""
        return self.load(t)

    def load_rate(self, t: float) -> float:
        """The row's ``load_rate``: ``d sigma / dt``."""
        return self.load.rate(t)

    def scale(self) -> float:
        """The largest load factor of the run (the integrator's energy scale)."""
        return float(np.max(self.load.values))

    def critical(self, ts, t: float) -> float:
        """The critical load at the state ``ts``."""
        return self.sim.criterion.critical_load(ts)

    def row_state(self, a: float, t: float) -> tuple:
        """``(TipState, sigma, profiles, s)``: the row's state, its unit profiles and their factor ``s``."""
        ts, sigma = self.at(a, t)
        return ts, sigma, self.sim.unit_profile(a), sigma / self.sim.scene.E

    def first_growth(self, a: float, t0: float, t1: float, initiated: bool) -> tuple[float | None, float]:
        """``(start, critical)`` on the arrested piece ``[t0, t1]`` at length ``a``: the first time the
        criterion holds, or None.  At an arrest the load equals the critical load and is falling or
        held: growth restarts only where it rises through it (or at the start of the run)."""
        ts = self.interp.tip_state(a)
        sigma_c = self.sim.criterion.critical_load(ts)
        hit = self.load.first_reaching(sigma_c, t0, t1) if math.isfinite(sigma_c) else None
        if hit is not None and (hit > t0 or self.load.rate(t0) > 0 or not initiated):
            return hit, sigma_c
        return None, sigma_c

    def first_strain(self, a: float, t0: float, t1: float, limit: float) -> float | None:
        """The first time on ``[t0, t1]`` the strain ``stop.large_strain`` judges reaches ``limit`` at ``a``."""
        sim = self.sim
        ts = self.interp.tip_state(a)
        unit = sim.criterion.strain(ts, sim.scene.E)
        if unit <= 0:
            return None
        hit = self.load.first_reaching(limit / unit * sim.scene.E, t0, t1)
        return hit if hit is not None and self.load(hit) > 0 else None

    def conjugate(self, ts, sigma: float) -> float:
        """The load's conjugate displacement ``D`` at the factor ``sigma`` (dimensional), with
        ``W = sigma D`` the work of the load (docs/loads.md (L14)-(L15)): the crack volume ``Delta V``
        under the far field (a length^2), the opening at the forces ``2 u2(b)`` under wedge forces."""
        return sigma / self.sim.scene.E * ts.a * ts.a * ts.work1

    def complementary_rate(self, ts, sigma: float, t: float, rate) -> float:
        """``D dsigma/dt``, the integrand of the complementary work (``rate`` the factor's rate)."""
        return self.conjugate(ts, sigma) * rate

    def stored(self, ts, sigma: float, t: float) -> float:
        """``sigma D / 2`` (Clapeyron; as if loaded from zero at the run's start)."""
        return 0.5 * sigma * self.conjugate(ts, sigma)

    def energies(self, ts, sigma: float, t: float, q: float) -> tuple[float, float, float]:
        """``(work, stored, error)`` of the budget (D11)-(D12): ``sigma D - Q``, ``sigma D / 2`` (NaN where
        the model stores none) and the error the conjugate's estimate adds."""
        dv = self.conjugate(ts, sigma)
        stored = 0.5 * sigma * dv if self.sim.stores_energy else math.nan
        s = sigma / self.sim.scene.E
        return sigma * dv - q, stored, 1.5 * abs(sigma * s) * ts.a * ts.a * ts.work_error

    def complementary(self, a: float, t0: float, t1: float) -> float:
        """``int D dsigma`` over ``[t0, t1]`` at the fixed length ``a`` (``D`` linear in ``sigma``)."""
        ts = self.interp.tip_state(a)
        s0, s1 = self.load(t0), self.load(t1)
        return a * a * ts.work1 / self.sim.scene.E * 0.5 * (s1 * s1 - s0 * s0)


class PartsDrive:
    """``[[load.parts]]``: ``interps`` one unit-load interpolant per part, ``history`` the parts'
    factors :class:`~propagate.scene.loading.PartsHistory`."""

    parts = True

    def __init__(self, sim, interps: list, history, works=None):
        self.sim, self.interps, self.history = sim, interps, history
        self.model, self.E, self.lead = sim.scene.model, sim.scene.E, history.lead
        #: the parts' cross works C(a) (:class:`~propagate.physics.part_works.PartWorks`); None where the
        #: several-crack solver that takes them has not the model (Steigmann-Ogden)
        self.works = works

    def units(self, a: float) -> list:
        return [it.tip_state(a) for it in self.interps]

    def at(self, a: float, t: float) -> tuple:
        """``(TipState in units of E, E)`` at ``(a, t)`` (module docstring)."""
        return combined_tip(self.model, self.units(a), self.history(t) / self.E, self.lead), self.E

    def factor(self, t: float) -> float:
        """The row's ``load``: the lead part's factor."""
        return float(self.history.parts[self.lead](t))

    def load_rate(self, t: float) -> float:
        """The row's ``load_rate``: the lead part's factor's rate."""
        return self.history.parts[self.lead].rate(t)

    def scale(self) -> float:
        return self.history.largest()

    def critical(self, ts, t: float) -> float:
        """The lead part's factor at which ``G = R`` at ``ts.a``, the others at their factors at ``t`` (L17)."""
        units = self.units(ts.a)
        return critical_factor(amplitudes(self.model, units), self.history(t) / self.E, self.lead, self.E, ts.a,
                               self.sim.criterion.resistance)

    def row_state(self, a: float, t: float) -> tuple:
        """The row's state with the faces judged on the summed opening, its profiles, and ``s = 1``
        (the profiles are summed at the factors in units of ``E``)."""
        s = self.history(t) / self.E
        ts = combined_tip(self.model, self.units(a), s, self.lead)
        prof = combined_profiles(s, self.sim.unit_profiles(a), ts.slope1)
        return admissible_faces(ts, self.sim.x, prof), self.E, prof, 1.0

    def first_growth(self, a: float, t0: float, t1: float, initiated: bool) -> tuple[float | None, float]:
        """As :meth:`PatternDrive.first_growth`: ``G = E a u^2 >= R`` where ``u = alpha . F / E`` reaches
        ``sqrt(R / (E a))`` on the opening branch, linear in ``t`` on each piece (D15)."""
        units = self.units(a)
        alpha = amplitudes(self.model, units)
        root = math.sqrt(self.sim.criterion.resistance / (self.E * a))
        sigma_c = critical_factor(alpha, self.history(t0) / self.E, self.lead, self.E, a,
                                  self.sim.criterion.resistance)
        hit = self.history.first_reaching(alpha / self.E, root, t0, t1)
        if hit is not None and (hit > t0 or float(alpha @ self.history.rate(t0)) > 0 or not initiated):
            return hit, critical_factor(alpha, self.history(hit) / self.E, self.lead, self.E, a,
                                        self.sim.criterion.resistance)
        return None, sigma_c

    def first_strain(self, a: float, t0: float, t1: float, limit: float) -> float | None:
        """The first time on ``[t0, t1]`` that ``stop.large_strain``'s strain reaches ``limit``: each of
        ``|u1,1(1)|``, ``|u2,1(1)|`` and the one-sided slopes at the forces is ``|w . F(t)| / E``."""
        units = self.units(a)
        rows = [[ts.strain1 for ts in units], [ts.slope1 for ts in units]]
        sides = [np.ravel(np.asarray(ts.face_sides1, dtype=float)) for ts in units]
        rows += np.array(sides).T.tolist()
        w = np.array(rows) / self.E
        hit = self.history.first_magnitude_reaching(w, limit, t0, t1)
        return hit if hit is not None and np.any(self.history(hit) != 0.0) else None

    def conjugates(self, a: float, t: float) -> np.ndarray:
        """Each part's work conjugate ``D_j = sum_k C_jk(a) F_k(t) / E`` (D16); zero without ``C``."""
        if self.works is None:
            return np.zeros(len(self.interps))
        return self.works.at(a) @ (self.history(t) / self.E)

    def complementary_rate(self, ts, sigma: float, t: float, rate) -> float:
        """``D . dF/dt`` (D16)."""
        return float(self.conjugates(ts.a, t) @ rate)

    def stored(self, ts, sigma: float, t: float) -> float:
        """``F . D / 2 = F C F / (2 E)`` (D16)."""
        return 0.5 * float(self.history(t) @ self.conjugates(ts.a, t))

    def energies(self, ts, sigma: float, t: float, q: float) -> tuple[float, float, float]:
        """``(F . D - Q, F . D / 2, error)`` with the cross works (D16), the error from their estimate
        (``|F| dC |F| / E`` in each); NaN without ``C``: the budget is then the released energy's."""
        if self.works is None:
            return math.nan, math.nan, 0.0
        f = self.history(t)
        fd = float(f @ self.conjugates(ts.a, t))
        return fd - q, 0.5 * fd, 1.5 * self.works.error * float(np.abs(f).sum()) ** 2 / self.E

    def complementary(self, a: float, t0: float, t1: float) -> float:
        """``int D . dF`` over ``[t0, t1]`` at the fixed length ``a``: ``(F1 C F1 - F0 C F0) / (2 E)`` (D16)."""
        if self.works is None:
            return 0.0
        c, f0, f1 = self.works.at(a), self.history(t0), self.history(t1)
        return 0.5 * float(f1 @ c @ f1 - f0 @ c @ f0) / self.E
