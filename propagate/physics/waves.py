"""Elastic wave speeds of the bulk (plane strain) and Freund's crack-speed factor.

The static solver treats the bulk as quasi-static; that holds while the crack
speed ``v`` is small against the Rayleigh speed ``c_R``.  Speeds are in the
scene's length / time units: ``E`` in stress units and the density in mass per
volume of the same system (``E / rho`` is a squared speed).  Derivation and
references: ``docs/dynamics.md`` (D9)-(D10).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from scipy.optimize import brentq


def rayleigh_function(xi: float, k2: float) -> float:
    """Rayleigh's function ``R(xi) = (2 - xi^2)^2 - 4 sqrt(1 - xi^2) sqrt(1 - k2 xi^2)``.

    ``xi = c / c_s``, ``k2 = (c_s / c_d)^2``; its root in ``(0, 1)`` is ``c_R / c_s`` (D9).
    """
    x2 = xi * xi
    return (2.0 - x2) ** 2 - 4.0 * math.sqrt(1.0 - x2) * math.sqrt(1.0 - k2 * x2)


@dataclass(frozen=True)
class WaveSpeeds:
    """Dilatational ``c_d``, shear ``c_s`` and Rayleigh ``c_R`` speeds (plane strain)."""

    c_d: float
    c_s: float
    c_R: float

    @property
    def rayleigh_ratio(self) -> float:
        """``c_R / c_s``, a function of ``nu`` only (0.9194 at ``nu = 0.25``)."""
        return self.c_R / self.c_s


def wave_speeds(E: float, nu: float, density: float) -> WaveSpeeds:
    """Wave speeds of an isotropic solid in plane strain.

    ``mu = E / (2 (1 + nu))``, ``lambda + 2 mu = E (1 - nu) / ((1 + nu)(1 - 2 nu))``,
    ``c_s = sqrt(mu / rho)``, ``c_d = sqrt((lambda + 2 mu) / rho)``; ``c_R`` the root of
    :func:`rayleigh_function` in ``(0, 1) c_s``, found by ``brentq`` to machine precision.
    """
    if not (E > 0 and density > 0 and -1.0 < nu < 0.5):
        raise ValueError(f"wave_speeds needs E > 0, density > 0 and -1 < nu < 0.5; got "
                         f"E={E!r}, nu={nu!r}, density={density!r}")
    mu = E / (2.0 * (1.0 + nu))
    m = E * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu))
    c_s, c_d = math.sqrt(mu / density), math.sqrt(m / density)
    k2 = (c_s / c_d) ** 2
    # R(xi) ~ -2 (1 - k2) xi^2 near 0 and R(1) = 1: R / xi^2 changes sign once in (0, 1)
    def reduced(xi: float) -> float:
        return rayleigh_function(xi, k2) / (xi * xi)
    xi = brentq(reduced, 1e-6, 1.0 - 1e-15, xtol=1e-15, rtol=1e-15)
    return WaveSpeeds(c_d=c_d, c_s=c_s, c_R=xi * c_s)


def freund_factor(v: float, c_R: float) -> float:
    """Freund's universal factor to the accuracy of his approximation, ``g(v) = 1 - v / c_R``:
    ``G_dynamic = g(v) G_static(a, sigma)`` for a crack in a large body (Freund 1990, (7.4.9));
    clipped at 0 for ``v >= c_R``."""
    return max(0.0, 1.0 - v / c_R)
