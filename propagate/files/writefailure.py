"""What a failed write is: :class:`WriteError`, and whether it found no room (:func:`no_room`).

Every writer of a history or a results file (the shadowed transactions, the journal, the lock)
raises :class:`WriteError` with ``full`` judged where the failure was seen, so that the command
line asks for space only when the disk (or the quota) was full.  Imports nothing heavy: the
command line asks :func:`no_room` of any error before h5py is loaded.
"""

from __future__ import annotations

import errno


class WriteError(OSError):
    """A transaction that could not be written (full disk, I/O error); the file is unchanged.

    ``full``: whether the write found no room (a full disk or quota, a file too large), judged
    where it failed (:func:`no_room`), so that the report asks for space only then."""

    def __init__(self, message: str, *, full: bool = False):
        super().__init__(message)
        self.full = full


#: the errors of a write that found no room
NO_ROOM_ERRNOS = frozenset({errno.ENOSPC, errno.EFBIG, getattr(errno, "EDQUOT", 122)})


def no_room(exc: BaseException | None) -> bool:
    """Whether ``exc`` (or what it was raised from) is a write that found no room: one of
    :data:`NO_ROOM_ERRNOS`, or HDF5's text for it (h5py reports some failures as text only)."""
    while exc is not None:
        if isinstance(exc, WriteError):
            return exc.full
        if isinstance(exc, OSError) and exc.errno in NO_ROOM_ERRNOS or "no space left" in str(exc).lower():
            return True
        exc = exc.__cause__ or exc.__context__
    return False
