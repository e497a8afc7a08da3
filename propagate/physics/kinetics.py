"""The crack-tip equation of motion and its kinetic relation (docs/dynamics.md, (D1)-(D8)).

Per tip, with extension speed ``v >= 0`` (each tip of the straight crack moves by ``v``),
the static driving force ``F(a, sigma)`` (``G``, or the corrected (5.25); per tip) and the
resistance ``R = 2 (rho_Gc + gamma_s)`` of the two new faces (5.25)::

    m dv/dt = g(v) F - R - v / M - rho_s v^2                                         (D6)

``m = rho^(c)`` the tip mass (5.7), ``rho_s = rho^(sigma)`` the surface mass density of one
face (the two new faces take ``rho_s v^2 / 2`` each per unit extension, (5.22)), ``M`` the
mobility of the linear kinetic relation ``D = v^2 / M >= 0`` (D4), and ``g(v) = 1 - v/c_R``
Freund's factor where the bulk's inertia is kept (LEFM), else 1.  With ``m = 0`` (D6) is an
algebraic equation for ``v``, solved in closed form by :meth:`TipMotion.speed` (D7).
Bond breaking is irreversible: the speed is never negative; where the right-hand side would
make it so the tip is arrested and waits for ``g F >= R`` again.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class TipMotion:
    """The parameters of (D6), per tip, in scene units (``mobility = inf``: rate-independent)."""

    resistance: float
    tip_mass: float = 0.0
    surface_density: float = 0.0
    mobility: float = math.inf
    c_R: float = math.inf
    freund: bool = False

    @property
    def massless(self) -> bool:
        return self.tip_mass == 0.0

    def bulk_factor(self, v: float) -> float:
        """``g(v)``: Freund's ``1 - v/c_R`` (clipped at 0) with bulk inertia, else 1."""
        return max(0.0, 1.0 - v / self.c_R) if self.freund else 1.0

    def dissipation(self, v: float) -> float:
        """Fracture dissipation rate per tip (5.10) of the kinetic relation: ``D = v^2 / M >= 0``
        (0 in the rate-independent limit ``M -> inf``)."""
        return v * v / self.mobility if math.isfinite(self.mobility) else 0.0

    def net_force(self, driving: float, v: float) -> float:
        """Right-hand side of (D6): ``g(v) F - R - v/M - rho_s v^2``."""
        drag = v / self.mobility if math.isfinite(self.mobility) else 0.0
        return self.bulk_factor(v) * driving - self.resistance - drag - self.surface_density * v * v

    def speed(self, driving: float, continued: bool = False) -> float:
        """The massless speed (D7): the root ``v >= 0`` of ``net_force(F, v) = 0``, 0 if ``F <= R``.

        ``rho_s v^2 + b v - (F - R) = 0`` with ``b = F/c_R (Freund) + 1/M``; the positive root in
        the cancellation-free form ``2 (F - R) / (b + sqrt(b^2 + 4 rho_s (F - R)))``.
        ``continued``: the same root continued smoothly below ``F = R`` (negative), where the
        integrator's last step before an arrest evaluates it: the right-hand side then has no kink
        inside that step, and the arrest (a terminal event at ``F = R``) is located on a smooth
        dense output (issue 26); no state past the event is kept.
        """
        excess = driving - self.resistance
        if excess <= 0.0 and not (continued and excess > -self.resistance):
            return 0.0
        drag = 1.0 / self.mobility if math.isfinite(self.mobility) else 0.0
        if self.freund and self.surface_density == 0.0:
            # c_R (F - R) / (F + c_R/M): no F/c_R to underflow; at most c_R (g >= 0)
            return min(self.c_R, self.c_R * excess / (driving + self.c_R * drag))
        b = (driving / self.c_R if self.freund else 0.0) + drag
        if self.surface_density == 0.0:
            return excess / b if b > 0.0 else math.inf
        # continued below F = R the discriminant stays positive near the arrest; far below (never
        # reached by a step that ends at the arrest event) it is held at 0
        v = 2.0 * excess / (b + math.sqrt(max(b * b + 4.0 * self.surface_density * excess, 0.0)))
        return min(v, self.c_R) if self.freund else v
