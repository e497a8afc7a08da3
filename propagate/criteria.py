"""Growth criteria: critical crack-tip stress (6.5), energy (5.25), Griffith (6.4).

Each criterion asks a :class:`TipState` (the static solution at one
half-length for unit scaled load, ``sigma / E = 1``) questions; the static
problem is linear in ``sigma``, so every answer at load ``sigma`` is a scaling
of the unit one and the critical load at fixed length is exact.

Dimensional conventions (the scene's units): ``sigma`` and stresses in units
of ``E``'s unit; ``a`` a length; ``gamma0``, ``rho_Gc``, ``gamma_s`` and the
driving force are energies per area (force per length); dissipation is an
energy per unit thickness.

* ``ccts``: ``sigma22(1, 0) = -gamma0 u2,11(1, 0)`` (6.5), dimensionally
  ``sigma * tip_stress*``; grows when it (``tensile``) or its magnitude
  (``absolute``) reaches ``sigma_crit``.
* ``energy``: (5.24)-(5.25) with ``j = 1`` (plane strain).  At the tip the
  conormal ``nu`` of the current face is its unit tangent ``F e1 / ||F e1||``
  and ``P_k = e1 (x) e1``, so ``||P_k F^T nu|| = ||F e1|| = sqrt((1 + u1,1)^2 + u2,1^2)``.
  With ``gamma^ = gamma0 + gamma1 u2,11`` at the tip, the driving force is
  ``f = gamma^ ||F e1||`` against ``R = rho_Gc + gamma_s``.  The dissipation of one
  increment ``da`` is ``2 (f - R) da`` per tip (two faces), (5.10), (5.23).
* ``griffith``: LEFM ``G = (1 - nu^2) K_I^2 / E`` with ``K_I = sigma sqrt(pi a)``
  (6.2), (6.4), against ``2 gamma_s`` (two new faces per unit extension); the
  dissipation of an increment is ``(G - 2 gamma_s) da`` per tip.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq


@dataclass(frozen=True)
class TipState:
    """Unit-load (``sigma/E = 1``) tip quantities of the static solution at half-length ``a``.

    Scaled (2.7): ``t1`` tip stress / E, ``kappa1`` = ``u2,11(1)`` in units of ``1/a``,
    ``strain1`` = ``u1,1`` at the tip, ``slope1`` = ``u2,1(1)``, ``k1`` the mode-I
    intensity / (E sqrt(a)); ``kappa_error`` and ``strain_error`` the solver's error
    estimates of ``kappa1`` and ``strain1``.
    """

    a: float
    t1: float
    kappa1: float
    strain1: float
    slope1: float
    k1: float
    kappa_error: float
    strain_error: float
    condition_number: float
    resolution: int
    method: str
    admissible: bool
    reason: str
    near_singular: bool


class Criterion:
    """Base: the questions the growth loop asks."""

    kind = ""

    def __init__(self, scene):
        self.scene = scene

    def driving_force(self, ts: TipState, sigma) -> float | np.ndarray:
        """(5.25) right-hand side ``gamma^ ||F e1||`` (energy per area); ``sigma`` may be an array."""
        sc, s = self.scene, np.asarray(sigma, dtype=float) / self.scene.E
        gamma_hat = sc.gamma0 + sc.gamma1 * ts.kappa1 * s / ts.a
        f = gamma_hat * np.hypot(1.0 + s * ts.strain1, s * ts.slope1)
        return float(f) if f.ndim == 0 else f

    def excess(self, ts: TipState, sigma: float) -> float:
        """Driving force minus resistance, per unit extension per face."""
        return self.driving_force(ts, sigma) - self.scene.resistance

    def dissipation(self, ts: TipState, sigma: float) -> float:
        """Dissipation of one increment ``da`` at one tip: ``2 (f - R) da``."""
        return 2.0 * self.excess(ts, sigma) * self.scene.da

    def relative_error(self, ts: TipState, sigma: float) -> float:
        """Relative error estimate of the quantity this criterion compares (first order in
        the solver's estimates of ``kappa1`` and ``strain1``)."""
        sc, s = self.scene, sigma / self.scene.E
        norm = math.hypot(1.0 + s * ts.strain1, s * ts.slope1)
        gamma_hat = sc.gamma0 + sc.gamma1 * ts.kappa1 * s / ts.a
        df = (sc.gamma1 * s / ts.a * norm * ts.kappa_error
              + abs(gamma_hat) * s * abs(1.0 + s * ts.strain1) / norm * ts.strain_error)
        f = abs(gamma_hat * norm)
        return float(df / f) if f > 0 else 0.0

    def tip_stress(self, ts: TipState, sigma: float) -> float:
        return float(sigma * ts.t1)

    def energy_flux(self, ts: TipState, sigma: float) -> float:
        """Energy flux into the tip from the square-root singular part, ``(1-nu^2) K^2 / E``."""
        s = sigma / self.scene.E
        return float((1.0 - self.scene.nu**2) * (s * ts.k1) ** 2 * self.scene.E * ts.a)


class CriticalTipStress(Criterion):
    kind = "ccts"

    def relative_error(self, ts: TipState, sigma: float) -> float:
        return float(ts.kappa_error / abs(ts.kappa1)) if ts.kappa1 else 0.0

    def holds(self, ts: TipState, sigma: float) -> bool:
        t = self.tip_stress(ts, sigma)
        value = t if self.scene.reading == "tensile" else abs(t)
        return value >= self.scene.sigma_crit

    def critical_load(self, ts: TipState) -> float:
        t1 = ts.t1 if self.scene.reading == "tensile" else abs(ts.t1)
        return self.scene.sigma_crit / t1 if t1 > 0 else math.inf


class EnergyInequality(Criterion):
    kind = "energy"

    def holds(self, ts: TipState, sigma: float) -> bool:
        return self.excess(ts, sigma) >= 0.0

    def critical_load(self, ts: TipState, sigma_max: float | None = None) -> float:
        """Smallest ``sigma >= 0`` with ``f(sigma) = R`` (``f`` is a product of an affine
        function and the root of a quadratic: found by a scan and ``brentq``)."""
        if self.excess(ts, 0.0) >= 0.0:
            return 0.0
        top = 10.0 * (sigma_max or float(np.max(self.scene.loads)) or self.scene.E)
        grid = np.linspace(0.0, top, 2001)
        hit = np.nonzero(self.excess(ts, grid) >= 0.0)[0]
        if hit.size == 0:
            return math.inf
        i = int(hit[0])
        return float(brentq(lambda s: self.excess(ts, s), grid[i - 1], grid[i], xtol=1e-15, rtol=1e-14))


class Griffith(Criterion):
    kind = "griffith"

    def relative_error(self, ts: TipState, sigma: float) -> float:
        return 0.0          # closed form

    def driving_force(self, ts: TipState, sigma: float) -> float:
        """The LEFM energy release rate ``G`` (6.4)."""
        return self.energy_flux(ts, sigma)

    def excess(self, ts: TipState, sigma: float) -> float:
        return self.driving_force(ts, sigma) - 2.0 * self.scene.gamma_s

    def dissipation(self, ts: TipState, sigma: float) -> float:
        return self.excess(ts, sigma) * self.scene.da

    def holds(self, ts: TipState, sigma: float) -> bool:
        return self.excess(ts, sigma) >= 0.0

    def critical_load(self, ts: TipState) -> float:
        sc = self.scene
        return float(math.sqrt(2.0 * sc.gamma_s * sc.E / ((1.0 - sc.nu**2) * ts.k1**2 * ts.a)))


def make_criterion(scene) -> Criterion:
    return {"ccts": CriticalTipStress, "energy": EnergyInequality, "griffith": Griffith}[scene.criterion](scene)
