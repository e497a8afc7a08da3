"""The dynamic driver (Chapter V): :class:`DynamicSimulation`, the state it carries between output
rows (:mod:`~propagate.drivers.dynamic.state`), what drives the tip (one load pattern, or load
parts: :mod:`~propagate.drivers.dynamic.drive`), its integration in time
(:mod:`~propagate.drivers.dynamic.integration`), its events (:mod:`~propagate.drivers.dynamic.events`)
and its rows with the energy budget (:mod:`~propagate.drivers.dynamic.rows`)."""

from .simulation import DynamicSimulation
from .state import DynState, state_from_history

__all__ = ["DynState", "DynamicSimulation", "state_from_history"]
