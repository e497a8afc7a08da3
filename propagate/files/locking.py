"""One writer per file: an exclusive ``flock`` on ``NAME.lock`` for the life of a writer.

The history (or sweep results) file itself is replaced atomically at every transaction, so
the lock lives on a companion file.  It records the writer's process id and start time; the
kernel releases the lock when the process ends (even by SIGKILL), so a stale lock file is simply
taken over.  A second writer (``--resume`` or ``--force`` of a live run, or two starts at once) is
refused with :class:`FileLocked`, naming the live one.

A writer removes the lock file as it lets go.  A process that opened the file just before that
would otherwise lock the removed inode while a third one creates and locks a new ``NAME.lock``:
two holders of "the" lock.  So after ``flock`` succeeds the lock is kept only if ``NAME.lock``
still names the inode that was locked; otherwise it is let go and taken again.  The lock file is
opened with ``O_NOFOLLOW`` and must be a regular file of this user
(:mod:`propagate.files.sidefiles`).
"""

from __future__ import annotations

import contextlib
import datetime
import errno
import fcntl
import os
import stat
from typing import Self

from .sidefiles import SideFileError, check_side_file

#: how often the lock is taken again when its file was replaced meanwhile (each retry follows
#: another process's release: a few at most)
RETRIES = 100


class FileLocked(ValueError):
    """Another live process writes the file; the message names it."""


class WriterLock:
    """``with WriterLock(path): ...`` or ``acquire()`` / ``release()``."""

    def __init__(self, path: str):
        self.path = path
        self.lock_path = path + ".lock"
        self._fd: int | None = None

    @property
    def held(self) -> bool:
        return self._fd is not None

    def _open(self) -> int:
        check_side_file(self.lock_path)
        try:
            fd = os.open(self.lock_path, os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW | os.O_CLOEXEC, 0o644)
        except OSError as exc:
            if exc.errno == errno.ELOOP:
                raise SideFileError(f"{self.lock_path} is a symbolic link: refused, nothing was written") from None
            raise
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode) or st.st_uid != os.geteuid():
            os.close(fd)
            check_side_file(self.lock_path)         # names what is wrong with it
            raise SideFileError(f"{self.lock_path} is not a regular file of this user: refused")
        return fd

    def acquire(self) -> None:
        for _ in range(RETRIES):
            fd = self._open()
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                try:
                    holder = os.read(fd, 200).decode(errors="replace").strip() or "another process"
                finally:
                    os.close(fd)
                raise FileLocked(f"{self.path} is being written by {holder}; wait for it to finish or stop "
                                 "it (nothing was changed)") from None
            if self._still_named(fd):
                break
            os.close(fd)                           # a released lock's file: take the new one
        else:
            raise FileLocked(f"{self.path}: its lock file {self.lock_path} kept being replaced "
                             f"({RETRIES} tries); nothing was changed")
        started = datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds")
        try:
            os.ftruncate(fd, 0)
            os.write(fd, f"process {os.getpid()} (since {started})".encode())
        except OSError as exc:              # a full disk: let go, leaving no lock file behind
            with contextlib.suppress(OSError):
                os.unlink(self.lock_path)
            os.close(fd)
            from .writefailure import WriteError, no_room
            raise WriteError(f"cannot write the lock file {self.lock_path} ({exc.strerror}); "
                             "nothing was changed", full=no_room(exc)) from None
        self._fd = fd

    def _still_named(self, fd: int) -> bool:
        """Whether ``NAME.lock`` is still the inode ``fd`` locked (a releasing writer removes it)."""
        try:
            now = os.stat(self.lock_path, follow_symlinks=False)
        except FileNotFoundError:
            return False
        mine = os.fstat(fd)
        return (now.st_dev, now.st_ino) == (mine.st_dev, mine.st_ino)

    def release(self) -> None:
        if self._fd is None:
            return
        try:
            os.unlink(self.lock_path)              # while still locked: see the module docstring
        except OSError:
            pass
        os.close(self._fd)                         # closing releases the flock
        self._fd = None

    def __enter__(self) -> Self:
        self.acquire()
        return self

    def __exit__(self, *exc) -> None:
        self.release()
