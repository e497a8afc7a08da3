"""A damaged HDF5 file must get an answer, not crash the program.

The HDF5 library trusts the addresses and sizes in a file's metadata: a few flipped bytes in an
object header or an attribute's message can make it read through a wild pointer (a segmentation
fault) or loop for ever; no Python handler catches either, and ``propagate info`` or a test
process would end without a word.  So before a file of unknown origin is read in this process,
its metadata is read once in a forked child (:func:`check_hdf5_survives`): every link (no soft or
external one followed), every attribute's value, every dataset's type, shape, creation
properties and chunk index (the chunks' addresses), and each dataset's first element (through
its type conversion, where a damaged type's bit fields crash, and its filters; the other chunks'
data is gzip's to refuse, with an exception).  The child's death by a signal, or a walk that
does not end within :data:`PROBE_SECONDS`, becomes an ``OSError`` here, which the readers
report as a damaged file in one line.

The probe costs some 40 ms (measured on a small history: 28 ms of walk, most of it h5py's
reading of attributes, and the fork), and about as much for a history of any length: its
datasets' chunk indices are read, and one chunk of each.  A file is probed once per process
while it is unchanged.  Where ``os.fork`` is missing (Windows), nothing is probed.  h5py takes
its global lock around a fork, so that the child never inherits it held by another thread.
"""

from __future__ import annotations

import faulthandler
import os
import select
import signal
import time

#: a probe that has not ended after this many seconds is stopped, and the file taken as damaged:
#: HDF5 can loop for ever on a damaged address, and the walk of a sound history of any length
#: takes milliseconds (its chunk indices, not its chunks)
PROBE_SECONDS = 10.0


def objects(f):
    """Every object of the open file ``f`` reached through hard links, as ``(path, link, obj)``; a
    soft or external link is yielded with ``obj = None`` and not followed."""
    import h5py

    def walk(group, where):
        for name in group:
            link = group.get(name, getlink=True)
            if not isinstance(link, h5py.HardLink):
                yield f"{where}{name}", link, None
                continue
            obj = group[name]
            yield f"{where}{name}", link, obj
            if isinstance(obj, h5py.Group):
                yield from walk(obj, f"{where}{name}/")
    yield from walk(f, "/")


def read_metadata(f) -> None:
    """Read every piece of ``f``'s metadata that a reader of this program's files touches."""
    import h5py
    for obj in [f, *(obj for _, _, obj in objects(f) if obj is not None)]:
        list(obj.attrs.values())
        if isinstance(obj, h5py.Dataset):
            _ = (obj.dtype, obj.shape, obj.maxshape, obj.compression, obj.external, obj.is_virtual)
            if obj.chunks is not None:
                obj.id.chunk_iter(lambda info: None)
            if obj.size:
                obj[(0,) * obj.ndim]                    # the type conversion, and one chunk's filters


def _walk(path: str) -> None:
    import h5py
    with h5py.File(path, "r", locking=False) as f:
        read_metadata(f)


def check_hdf5_survives(path: str, seconds: float | None = None) -> None:
    """Read ``path``'s metadata in a forked child; ``OSError`` if the HDF5 library crashed there
    or did not end within ``seconds`` (:data:`PROBE_SECONDS` by default).

    A Python exception in the child (a damaged structure that HDF5 reports) is not reported: the
    caller's own read meets it and says what it is."""
    if not hasattr(os, "fork"):
        return
    key = _key(path)
    if key not in _VERDICTS:
        if len(_VERDICTS) >= 256:                            # a live reader of a growing file
            _VERDICTS.clear()
        _VERDICTS[key] = _probe(path, PROBE_SECONDS if seconds is None else seconds)
    if _VERDICTS[key] is not None:
        raise OSError(_VERDICTS[key])


def vouch(path: str) -> None:
    """The file at ``path``, as it is now, was written by this process through h5py
    (:class:`~propagate.files.shadowfile.ShadowedFile`: a new file's image, or a transaction's
    copy once it was read back): it needs no probe while it is unchanged.
    A run that writes a history and then reads it back (``simulate(scene, out=...)``) is spared
    the probe of its own file (a tenth of the read-back of a 20,000-row history)."""
    _VERDICTS[_key(path)] = None


def _key(path: str) -> tuple:
    st = os.stat(path)
    return os.path.abspath(path), st.st_ino, st.st_mtime_ns, st.st_size


#: each probed file's verdict (``None``, or why it is damaged), by path, inode, modification time
#: and size: a file is walked once however many readers ask
_VERDICTS: dict[tuple, str | None] = {}


def _probe(path: str, seconds: float) -> str | None:
    pid = os.fork()
    if pid == 0:                                             # the child: walk, then leave at once
        code = 1                                             # an exception: the caller's read meets it
        try:
            faulthandler.disable()                           # a crash report is not the user's
            os.dup2(os.open(os.devnull, os.O_WRONLY), 2)
            _walk(path)
            code = 0
        finally:
            os._exit(code)
    status = _wait(pid, seconds)
    if status is None:
        return (f"the HDF5 library did not end reading its metadata in {seconds:g} s: the file is "
                "damaged (or its storage very slow)")
    if os.WIFSIGNALED(status):
        name = signal.Signals(os.WTERMSIG(status)).name
        return f"the HDF5 library crashed ({name}) reading its metadata: the file is damaged"
    return None


def _wait(pid: int, seconds: float) -> int | None:
    """The child's wait status, or ``None`` (and the child killed) after ``seconds``.  Waits on a
    pidfd where Linux has one (no polling), else polls every 2 ms."""
    try:
        fd = os.pidfd_open(pid)
    except (AttributeError, OSError):
        fd = None
    if fd is not None:
        try:
            ready = select.select([fd], [], [], seconds)[0]
        finally:
            os.close(fd)
        done = bool(ready)
    else:
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            reaped, status = os.waitpid(pid, os.WNOHANG)
            if reaped:
                return status
            time.sleep(0.002)
        done = False
    if not done:
        os.kill(pid, signal.SIGKILL)
        os.waitpid(pid, 0)
        return None
    return os.waitpid(pid, 0)[1]


def unsafe_object(f, size: int, budget: int) -> str | None:
    """The first object of the open file ``f`` (of ``size`` bytes) that this program never writes
    and must not follow or write into, said in words; ``None`` if there is none.

    Refused: external and soft links, virtual datasets and external storage (a crafted file could
    make a resume write into another file, or a reader read one); a dataset declaring more than
    ``budget`` bytes (its reading would allocate what the file never held); a chunk said to lie
    beyond the end of the file (a damaged address, which HDF5 meets only when a resume writes
    there: "addr overflow"); and a stored type that is not the one h5py makes of its NumPy dtype
    (a damaged type message reads back as the same dtype, but HDF5's conversion of new rows into
    it runs off its buffer).  Reads the chunk indices, not the chunks."""
    import math

    import h5py
    for where, link, obj in objects(f):
        if obj is None:
            return f"{where} is a {type(link).__name__}"
        if isinstance(obj, h5py.Group):
            continue
        if not isinstance(obj, h5py.Dataset):
            return f"{where} is not a dataset"
        if obj.external:
            return f"{where} keeps its data in external files"
        if obj.is_virtual:
            return f"{where} is a virtual dataset (it maps other files)"
        if math.prod(obj.shape) * obj.dtype.itemsize > budget:
            return f"{where} declares shape {obj.shape}, implausible for a file of {size} bytes"
        if _chunk_beyond_end(obj, size):
            return f"{where} has a chunk beyond the end of the file (a damaged address)"
        if not _stored_type_is_standard(obj):
            return f"{where} stores {obj.dtype} in a nonstandard layout (a damaged type message)"
    return None


def _chunk_beyond_end(d, size: int) -> bool:
    """Whether a chunk of ``d`` is said to end past ``size`` bytes (HDF5 itself refuses to open a
    contiguous dataset whose data would: "invalid dataset size, likely file corruption")."""
    if d.chunks is None:
        return False
    ends = []
    d.id.chunk_iter(lambda info: ends.append(info.byte_offset + info.size))
    return bool(ends) and max(ends) > size


def _stored_type_is_standard(d) -> bool:
    import h5py
    try:
        return d.id.get_type().equal(h5py.h5t.py_create(d.dtype, logical=True))
    except (TypeError, ValueError):
        return False
