"""The state of a dynamic run between output rows, and how a history's last row determines it."""

from __future__ import annotations

from dataclasses import dataclass

from ...files.history import History


@dataclass
class DynState:
    """The state after output row ``row - 1`` (a history's last row determines it)."""

    row: int
    t: float
    a: float
    v: float = 0.0
    moving: bool = False
    q: float = 0.0                 # complementary work int Delta V dsigma
    released: float = 0.0
    radiated: float = 0.0
    kinetic_surface: float = 0.0
    dissipated: float = 0.0
    h: float = 0.0                 # next first step of solve_ivp (0: its own choice)
    initiated: bool = False
    fast: bool = False
    strained: bool = False
    done: bool = False
    total: float = 0.0             # dissipation_total of the last row (per tip)


#: the energy integrals the integrator carries beside ``a`` (and ``v``), and their history columns
INTEGRALS = ("q", "released", "radiated", "kinetic_surface", "dissipated")
COLUMNS = ("complementary_work", "released", "radiated", "kinetic_surface", "dissipated")


def state_from_history(hist: History, sim) -> DynState:
    """The state after the last complete row of ``hist`` (the run resumes from it); ``sim`` (a
    :class:`~propagate.drivers.dynamic.DynamicSimulation`) gives the initial state of an empty one."""
    s, n = hist.steps, len(hist)
    if n == 0:
        return sim.initial_state()
    kinds = {e.kind for e in hist.events}
    st = DynState(row=n, t=float(s["time"][-1]), a=float(s["half_length"][-1]), v=float(s["speed"][-1]),
                  moving=bool(s["moving"][-1]), h=float(s["next_step"][-1]),
                  initiated="initiation" in kinds, fast="fast_crack" in kinds, strained="large_strain" in kinds,
                  done=bool(s["ended"][-1]), total=float(s["dissipation_total"][-1]))
    for k, col in zip(INTEGRALS, COLUMNS, strict=True):
        setattr(st, k, float(s[col][-1]))
    return st
