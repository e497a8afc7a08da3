"""A closed HDF5 file that survives a kill at any moment: updates go through a shadow copy.

The file ``NAME.h5`` has a shadow ``NAME.h5.shadow`` with the same content.  A
transaction is applied to the shadow (open, change, close); the shadow then
atomically replaces ``NAME.h5`` (the old file stays reachable under
``NAME.h5.prev`` by a hard link) and the same transaction is applied to the old
file, which becomes the next shadow.  ``NAME.h5`` is therefore always a closed,
consistent file holding every transaction up to the last or the last-but-one,
and opens with plain ``h5py.File(path)`` (HDF5's SWMR mode would leave
consistency flags that a plain open refuses after a kill).
"""

from __future__ import annotations

import os
import shutil
from collections.abc import Callable

import h5py


class ShadowedFile:
    """Transactions on ``path`` that a SIGKILL cannot leave half done."""

    def __init__(self, path: str):
        self.path = path
        self.shadow = path + ".shadow"
        self.prev = path + ".prev"

    def _clean(self) -> None:
        for stale in (self.shadow, self.prev, self.path + ".new"):
            if os.path.exists(stale):
                os.remove(stale)

    def create(self, build: Callable[[h5py.File], None]) -> None:
        """Write a new file with ``build(f)`` (replacing ``path`` only once it is complete)."""
        self._clean()
        with h5py.File(self.shadow, "w") as f:
            build(f)
        shutil.copyfile(self.shadow, self.path + ".new")
        os.replace(self.path + ".new", self.path)

    def reopen(self, repair: Callable[[h5py.File], None] | None = None) -> None:
        """Continue an existing file; ``repair(f)`` may first drop incomplete records."""
        self._clean()
        if repair is not None:
            with h5py.File(self.path, "r+") as f:
                repair(f)
        shutil.copyfile(self.path, self.shadow)

    def transaction(self, change: Callable[[h5py.File], None]) -> None:
        """Apply ``change(f)`` to the file, atomically."""
        with h5py.File(self.shadow, "r+") as f:
            change(f)
        os.link(self.path, self.prev)
        os.replace(self.shadow, self.path)
        with h5py.File(self.prev, "r+") as f:
            change(f)
        os.replace(self.prev, self.shadow)

    def close(self) -> None:
        if os.path.exists(self.shadow):
            os.remove(self.shadow)
