"""The history reader and writers under the path the README's examples use
(``from propagate.history import load``); the code is :mod:`propagate.files.history`."""

from .files.history import (
    DYNAMIC_FIELDS,
    FORMAT_VERSION,
    PROFILE_FIELDS,
    STEP_FIELDS,
    Event,
    HDF5Writer,
    History,
    HistoryError,
    MemoryWriter,
    load,
)

__all__ = ["DYNAMIC_FIELDS", "FORMAT_VERSION", "PROFILE_FIELDS", "STEP_FIELDS", "Event", "HDF5Writer",
           "History", "HistoryError", "MemoryWriter", "load"]
