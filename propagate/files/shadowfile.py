"""A closed HDF5 file that survives a kill at any moment: updates go through a shadow copy.

The file ``NAME.h5`` has a shadow ``NAME.h5.shadow`` with the same content.  A
transaction is applied to the shadow (open, change, close); the shadow then
atomically replaces ``NAME.h5`` (the old file stays reachable under
``NAME.h5.prev`` by a hard link) and the same transaction is applied to the old
file, which becomes the next shadow.  ``NAME.h5`` is therefore always a closed,
consistent file holding every transaction up to the last or the last-but-one,
and opens with plain ``h5py.File(path)`` (HDF5's SWMR mode would leave
consistency flags that a plain open refuses after a kill).

The writer opens its files without HDF5 file locks: a reader that has ``NAME.h5``
open while the run goes on must not make the next transaction fail.  The inode a
reader opened is modified only after ``NAME.h5`` points elsewhere, so a reader that
copies the file and finds the same inode, size and modification time afterwards
holds a consistent copy (:func:`read_consistent`).

A full disk is met before HDF5 writes anything: HDF5 that runs out of space while it closes a
file can crash the process (a segmentation fault in ``H5Fclose``).  So the space a transaction
may take is first reserved beyond the end of both files (``fallocate`` with
``FALLOC_FL_KEEP_SIZE``, :func:`_reserve`): HDF5's writes then land in blocks the file owns
already, and a disk that cannot hold the reservation fails cleanly, as :class:`WriteError`,
with nothing changed.  What is left of the reservation is given back afterwards.  A new file
is built in memory and written with plain writes (:func:`propagate.files.outputs.write_new`), and copies are plain
copies, so every other write failure is an ordinary ``OSError`` too; each removes its partial
file.
"""

from __future__ import annotations

import contextlib
import errno
import os
import shutil
import signal
import threading
from collections.abc import Callable

import h5py

from .outputs import write_new
from .probe import vouch
from .sidefiles import check_side_files
from .writefailure import WriteError, no_room


@contextlib.contextmanager
def _interrupts_deferred():
    """Hold SIGINT and SIGTERM back (main thread) so that an interrupt leaves no stray file."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    held = {signal.SIGINT, signal.SIGTERM}
    old = signal.pthread_sigmask(signal.SIG_BLOCK, held)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)


#: ``fallocate`` mode bits (linux/falloc.h)
FALLOC_FL_KEEP_SIZE = 0x01
FALLOC_FL_PUNCH_HOLE = 0x02


def _fallocate():
    """libc's ``fallocate(fd, mode, offset, len)``, or None where there is none (not Linux)."""
    import ctypes
    import ctypes.util
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6", use_errno=True)
        fn = libc.fallocate
    except (OSError, AttributeError):
        return None
    fn.argtypes = [ctypes.c_int, ctypes.c_int, ctypes.c_int64, ctypes.c_int64]
    fn.restype = ctypes.c_int
    return fn


_FALLOCATE = _fallocate()


def _reserve(path: str, nbytes: int) -> bool:
    """Own ``nbytes`` more disk blocks beyond the end of ``path`` without changing its size, so that
    the next writes past the end cannot meet a full disk.  ``OSError`` (ENOSPC) if the disk cannot
    hold them; False if the file system cannot reserve (the space check alone then guards)."""
    import ctypes
    if _FALLOCATE is None:
        return False
    fd = os.open(path, os.O_RDWR | os.O_NOFOLLOW | os.O_CLOEXEC)
    try:
        if _FALLOCATE(fd, FALLOC_FL_KEEP_SIZE, os.fstat(fd).st_size, int(nbytes)) == 0:
            return True
        err = ctypes.get_errno()
    finally:
        os.close(fd)
    if err in (errno.EOPNOTSUPP, errno.ENOSYS, errno.EINVAL):
        return False
    raise OSError(err, os.strerror(err), path)


def _release(path: str, nbytes: int) -> None:
    """Give back what is left of a reservation: the blocks beyond the end of ``path``."""
    if _FALLOCATE is None:
        return
    with contextlib.suppress(OSError):
        fd = os.open(path, os.O_RDWR | os.O_NOFOLLOW | os.O_CLOEXEC)
        try:
            _FALLOCATE(fd, FALLOC_FL_PUNCH_HOLE | FALLOC_FL_KEEP_SIZE, os.fstat(fd).st_size, int(nbytes))
        finally:
            os.close(fd)


def _copy_new(src: str, dst: str) -> None:
    """Copy ``src`` to a new file ``dst`` (plain reads and writes: a full disk is an ``OSError``,
    and the partial copy is removed)."""
    with open(src, "rb") as fh:
        write_new(dst, iter(lambda: fh.read(2**22), b""))


def _image(build: Callable[[h5py.File], None]) -> bytes:
    """The bytes of the HDF5 file ``build(f)`` makes, built in memory (HDF5 never meets the disk)."""
    import uuid
    with h5py.File(f"in-memory-{uuid.uuid4().hex}.h5", "w", driver="core", backing_store=False) as f:
        build(f)
        f.flush()
        return f.id.get_file_image()


def _reason(exc: BaseException) -> str:
    text = str(exc)
    if "No space left" in text or getattr(exc, "errno", None) == 28:
        return "no space left on the device"
    return text.split("\n")[0][:200]


def _apply(path: str, change, verify) -> str | None:
    """``change`` the file at ``path`` (and read it back with ``verify``); the reason it failed,
    or None.  h5py reports some write failures only as it releases its objects, by printing
    ("Can't decrement id ref count ... No space left on device") instead of raising: stderr is
    captured meanwhile, such reports count as a failure, and anything else is passed on."""
    import gc
    import io
    import sys
    captured = io.StringIO()
    failure = None
    with contextlib.redirect_stderr(captured):
        try:
            with h5py.File(path, "r+", locking=False) as f:
                change(f)
            if verify is not None:
                with h5py.File(path, "r", locking=False) as f:
                    verify(f)
        except (OSError, RuntimeError, ValueError, KeyError) as exc:
            failure = _reason(exc)
        f = None
        # objects of this transaction are young: collecting generations 0 and 1 releases any in a
        # reference cycle, without the full collection (50-100 ms beside a Dask client's objects)
        gc.collect(1)
    text = captured.getvalue()
    if "write failed" in text or "No space left" in text:
        failure = failure or _reason(OSError(text.strip().splitlines()[-1]))
    elif text:
        sys.stderr.write(text)
    return failure


class ShadowedFile:
    """Transactions on ``path`` that a SIGKILL cannot leave half done."""

    def __init__(self, path: str):
        self.path = path
        self.shadow = path + ".shadow"
        self.prev = path + ".prev"

    def _clean(self) -> None:
        check_side_files(self.path)           # no link or foreign file is followed, removed or written
        for stale in (self.shadow, self.prev, self.path + ".new"):
            if os.path.exists(stale):
                os.remove(stale)

    def create(self, build: Callable[[h5py.File], None]) -> None:
        """Write a new file with ``build(f)`` (replacing ``path`` only once it is complete).  A
        failure to write raises :class:`WriteError` and leaves no shadow or partial copy."""
        self._clean()
        data = _image(build)
        try:
            write_new(self.shadow, [data])
            write_new(self.path + ".new", [data])
            os.replace(self.path + ".new", self.path)
            vouch(self.path)
        except OSError as exc:
            self._discard(self.shadow)
            self._discard(self.path + ".new")
            raise WriteError(f"creating {self.path} failed ({_reason(exc)}; {self._free()} bytes of free "
                             "space left); nothing was written", full=no_room(exc)) from None

    def reopen(self, repair: Callable[[h5py.File], None] | None = None) -> None:
        """Continue an existing file; ``repair(f)`` may first drop incomplete records.  A failure to
        write raises :class:`WriteError` and leaves ``path`` as it was (or repaired) and no shadow."""
        self._clean()
        try:
            if repair is not None:
                reserved = self._reserve_or_refuse(self.path, 2**16)
                failure = _apply(self.path, repair, None)
                _release(self.path, reserved)
                if failure is not None:
                    raise OSError(failure)
            _copy_new(self.path, self.shadow)
        except OSError as exc:
            self._discard(self.shadow)
            raise WriteError(f"preparing {self.path} to continue failed ({_reason(exc)}; {self._free()} "
                             f"bytes of free space left); {self.path} keeps everything written before", full=no_room(exc)) from None

    def transaction(self, change: Callable[[h5py.File], None],
                    verify: Callable[[h5py.File], None] | None = None, reserve: int = 2**20) -> None:
        """Apply ``change(f)`` to the file, atomically; Ctrl-C waits until it is done.

        Before anything is touched, ``reserve`` bytes (what the change may add) are reserved beyond
        the end of both copies, the shadow and the file, which are both changed; the changed shadow
        is closed (HDF5 reports write errors there) and, with ``verify``, read back before it
        replaces the file.  Any failure leaves ``path`` as it was and raises :class:`WriteError`;
        the half-written copy is removed."""
        with _interrupts_deferred():
            self._check_space(reserve)
            self._reserve_or_refuse(self.shadow, reserve)
            try:
                self._reserve_or_refuse(self.path, reserve)
            except WriteError:
                _release(self.shadow, reserve)
                raise
            failure = _apply(self.shadow, change, verify)
            _release(self.shadow, reserve)
            if failure is not None:
                _release(self.path, reserve)
                self._discard(self.shadow)
                raise WriteError(f"writing {self.shadow} failed ({failure}; {self._free()} bytes of free space "
                                 f"left); {self.path} keeps everything written before", full=no_room(OSError(failure)))
            os.link(self.path, self.prev)
            os.replace(self.shadow, self.path)
            vouch(self.path)                    # written here and read back: no probe of it
            failure = _apply(self.prev, change, None)
            _release(self.prev, reserve)
            if failure is not None:
                self._discard(self.prev)
                raise WriteError(f"updating the spare copy {self.prev} failed ({failure}; {self._free()} bytes "
                                 f"of free space left); {self.path} holds everything including the last batch",
                                 full=no_room(OSError(failure)))
            os.replace(self.prev, self.shadow)

    def _reserve_or_refuse(self, path: str, nbytes: int) -> int:
        """:func:`_reserve`, with a full disk as :class:`WriteError` (nothing changed); the bytes reserved."""
        try:
            return nbytes if _reserve(path, nbytes) else 0
        except OSError as exc:
            raise WriteError(f"cannot reserve {nbytes} bytes beside {self.path} ({_reason(exc)}; "
                             f"{self._free()} bytes of free space left); {self.path} keeps everything "
                             "written before", full=no_room(exc)) from None

    def _check_space(self, reserve: int) -> None:
        """Refuse a transaction that could fill the disk: ``2 reserve`` bytes must be free."""
        need = 2 * int(reserve)
        free = shutil.disk_usage(os.path.dirname(os.path.abspath(self.path))).free
        if free < need:
            raise WriteError(f"only {free} bytes free beside {self.path} (a write needs about {need}): "
                             f"{self.path} keeps everything written before", full=True)

    def _free(self) -> int:
        return shutil.disk_usage(os.path.dirname(os.path.abspath(self.path))).free

    @staticmethod
    def _discard(path: str) -> None:
        with contextlib.suppress(OSError):
            os.remove(path)

    def close(self) -> None:
        if os.path.exists(self.shadow):
            os.remove(self.shadow)


def _signature(path: str) -> tuple:
    st = os.stat(path)
    return st.st_ino, st.st_mtime_ns, st.st_size


def read_consistent(path: str, read: Callable[[h5py.File], object], tries: int = 200) -> object:
    """``read(f)`` on ``path`` itself, kept only if no writer touched the file meanwhile.

    A writer never modifies the inode ``path`` names: it changes a shadow and then points
    ``path`` at it; the old inode is changed only after that.  So a read is consistent when the
    inode, size and modification time ``path`` shows are the same before and after it (an inode
    that comes back as ``path`` two transactions later has a new modification time); otherwise
    it is repeated.  Nothing is copied, so a large history that grows while it is read costs one
    read per attempt, and writes come at most every ``flush_seconds``.  Raises whatever ``read``
    or h5py raise on a file that was not being changed, and ``OSError`` if the file's metadata
    crashes the HDF5 library (:func:`propagate.files.probe.check_hdf5_survives`, before any read).
    """
    import time

    from .probe import check_hdf5_survives
    check_hdf5_survives(path)
    last = None
    for _ in range(tries):
        before = _signature(path)
        try:
            with _open_for_reading(path, before[0]) as f:
                result = read(f)
        except _Changed:
            result = _Changed
        except Exception as exc:
            if _signature(path) == before:
                raise
            last, result = exc, _Changed
        if result is not _Changed and _signature(path) == before:
            return result
        time.sleep(0.005)
    raise OSError(f"{path} kept changing while it was read ({tries} attempts)") from last


def _open_in_this_process(inode: int) -> bool:
    """Whether this process holds the inode open through h5py already (an xarray dataset, a
    ``h5py.File`` of the user's, say)."""
    for fid in h5py.h5f.get_obj_ids(types=h5py.h5f.OBJ_FILE):
        try:
            if os.fstat(fid.get_vfd_handle()).st_ino == inode:
                return True
        except (OSError, ValueError, TypeError):
            continue
    return False


def _open_for_reading(path: str, inode: int) -> h5py.File:
    """``path`` for reading, with ``inode`` the inode it named just before (:class:`_Changed` if it
    names another one now).  Without HDF5 file locks (the writer uses none).

    The writer's transactions alternate ``path`` between two inodes, and change the one it does
    not name.  A handle this process kept open on an inode (an xarray dataset, say) keeps HDF5's
    cached metadata of it, which HDF5 shares with a new open of the same inode: a read then mixes
    the old metadata with the new data ("corrupt or truncated").  So where this process holds the
    inode open already, the file is read from a copy of its bytes in memory instead."""
    import io
    if _open_in_this_process(inode):
        with open(path, "rb") as fh:
            if os.fstat(fh.fileno()).st_ino != inode:
                raise _Changed
            return h5py.File(io.BytesIO(fh.read()), "r")
    try:
        f = h5py.File(path, "r", locking=False)
    except OSError as exc:
        if "locking flag" not in str(exc):
            raise
        f = h5py.File(path, "r")
    if os.fstat(f.id.get_vfd_handle()).st_ino != inode:
        f.close()
        raise _Changed
    return f


class _Changed(Exception):
    """The file was replaced or changed while it was being read."""
