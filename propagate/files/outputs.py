"""A command's outputs (recordings, tables, NetCDF files, figures) appear whole or not at all.

Each output is written under a temporary name beside its final one and renamed into place only
once it is complete (``os.replace`` is atomic within a directory).  A write that fails (a full
disk, say) removes the temporary file, so a later run is never refused because of a partial
output it finds.  Bytes built in memory (a NetCDF image, a rerun stream) are written with plain
writes, so HDF5 or a foreign sink never meets a full disk itself.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator

from .sidefiles import check_side_file


def _temporary(path: str) -> str:
    """A name beside ``path`` with the same suffix (writers that infer the format from it still do)."""
    head, base = os.path.split(os.path.abspath(path))
    stem, suffix = os.path.splitext(base)
    return os.path.join(head, f".{stem}.{os.getpid()}.partial{suffix}")


@contextlib.contextmanager
def written_whole(path: str) -> Iterator[str]:
    """``with written_whole(path) as tmp:`` write to ``tmp``; on success it becomes ``path``, on any
    error (or interrupt) it is removed and the error passed on.  ``path`` is checked to be absent or
    a regular file of this user (:func:`~propagate.files.sidefiles.check_side_file`)."""
    check_side_file(path)
    tmp = _temporary(path)
    with contextlib.suppress(FileNotFoundError):
        os.remove(tmp)
    try:
        yield tmp
        os.replace(tmp, path)
    except BaseException as exc:
        with contextlib.suppress(OSError):
            os.remove(tmp)
        if isinstance(exc, OSError) and exc.errno is not None:
            raise OSError(exc.errno, exc.strerror, path) from None     # names the output, not tmp
        raise


def write_new(path: str, chunks) -> None:
    """Write ``chunks`` (bytes-like objects, in order) to a new file ``path`` with plain writes (a
    full disk is an ``OSError``), never through a link and never over a file; a failure removes
    what was written."""
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW | os.O_CLOEXEC, 0o644)
    try:
        for chunk in chunks:
            view = memoryview(chunk).cast("B")
            while view:
                view = view[os.write(fd, view):]
    except BaseException:
        os.close(fd)
        with contextlib.suppress(OSError):
            os.remove(path)
        raise
    os.close(fd)


def write_bytes_whole(path: str, chunks) -> None:
    """Write ``chunks`` (bytes-like objects, in order) to ``path``, whole or not at all."""
    with written_whole(path) as tmp:
        write_new(tmp, chunks)


@contextlib.contextmanager
def all_or_none(directory: str) -> Iterator[None]:
    """Files written into ``directory`` inside the block: if anything fails, those that were not
    there before are removed again (and ``directory``, if the block made it).  Each file itself
    should be written with :func:`written_whole`, so a file replaced (``--force``) is whole."""
    made = not os.path.isdir(directory)
    before = set() if made else set(os.listdir(directory))
    try:
        os.makedirs(directory, exist_ok=True)
        yield
    except BaseException:
        with contextlib.suppress(OSError):
            for name in set(os.listdir(directory)) - before:
                with contextlib.suppress(OSError):
                    os.remove(os.path.join(directory, name))
            if made:
                os.rmdir(directory)
        raise


#: file names a history may have: HDF5
HISTORY_SUFFIXES = (".h5", ".hdf5")


def history_output_problem(path: str, force: bool, label: str = "out", force_hint: str = "force=True",
                           resume_hint: str = "resume it") -> str:
    """What keeps ``path`` from taking a new history, as one line starting with ``label`` (the
    flag or argument that named it), or ``""``: a directory, a name that is not HDF5's, an
    existing file without ``force``, a missing or read-only directory.  One policy for
    ``propagate run --out`` and :meth:`propagate.Simulation.run`."""
    if os.path.isdir(path):
        return f"{label} {path} is a directory; give a file name ending in .h5"
    if not path.endswith(HISTORY_SUFFIXES):
        return f"{label} {path}: a history is HDF5, the file name must end in .h5 or .hdf5"
    if os.path.exists(path) and not force:
        return f"{label} {path} exists; nothing was overwritten (use {force_hint} to replace it, or {resume_hint})"
    parent = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(parent):
        return f"{label} {path}: directory {parent} does not exist"
    if not os.access(parent, os.W_OK):
        return f"{label} {path}: directory {parent} is not writable"
    return ""
