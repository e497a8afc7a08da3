"""The compliance energy release rate (docs/energy.md, (E1)), shared by every model.

At fixed far-field load the work-conjugate of ``sigma`` is the crack's volume change ``Delta V``
(both faces), and ``G = (sigma / 4) d Delta V / da`` per tip.  With
``Delta V = a^2 V*(gamma0/(E a), gamma1/(E a^2))`` (the scaling (2.7)),
``G* = (sigma / 4) (2 V* + dV*/dt)`` where ``t`` runs along ``(gamma0 e^-t, gamma1 e^-2t)``.
"""

from __future__ import annotations


def compliance_release_rate(sigma: float, volume: float, volume_rate: float) -> float:
    """``G* = (sigma / 4)(2 V* + dV*/dt)`` (E1): per tip, units ``E a``; ``volume`` is ``Delta V*``
    at load ``sigma`` and ``volume_rate`` its derivative along the growth path."""
    return 0.25 * sigma * (2.0 * volume + volume_rate)
