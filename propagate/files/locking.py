"""One writer per file: an exclusive ``flock`` on ``NAME.lock`` for the life of a writer.

The history (or sweep results) file itself is replaced atomically at every transaction, so
the lock lives on a companion file that stays put.  It records the writer's process id and
start time; the kernel releases the lock when the process ends (even by SIGKILL), so a stale
lock file is simply taken over.  A second writer (``--resume`` or ``--force`` of a live run,
or two starts at once) is refused with :class:`FileLocked`, naming the live one.
"""

from __future__ import annotations

import datetime
import fcntl
import os
from typing import Self


class FileLocked(ValueError):
    """Another live process writes the file; the message names it."""


class WriterLock:
    """``with WriterLock(path): ...`` or ``acquire()`` / ``release()``."""

    def __init__(self, path: str):
        self.path = path
        self.lock_path = path + ".lock"
        self._fd: int | None = None

    def acquire(self) -> None:
        fd = os.open(self.lock_path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            try:
                holder = os.read(fd, 200).decode(errors="replace").strip() or "another process"
            finally:
                os.close(fd)
            raise FileLocked(f"{self.path} is being written by {holder}; wait for it to finish or stop "
                             "it (nothing was changed)") from None
        os.ftruncate(fd, 0)
        started = datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds")
        os.write(fd, f"process {os.getpid()} (since {started})".encode())
        self._fd = fd

    def release(self) -> None:
        if self._fd is None:
            return
        try:
            os.unlink(self.lock_path)
        except OSError:
            pass
        os.close(self._fd)                     # closing releases the flock
        self._fd = None

    def __enter__(self) -> Self:
        self.acquire()
        return self

    def __exit__(self, *exc) -> None:
        self.release()
