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


def write_bytes_whole(path: str, chunks) -> None:
    """Write ``chunks`` (bytes-like objects, in order) to ``path``, whole or not at all."""
    with written_whole(path) as tmp:
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW | os.O_CLOEXEC, 0o644)
        try:
            for chunk in chunks:
                view = memoryview(chunk).cast("B")
                while view:
                    view = view[os.write(fd, view):]
        finally:
            os.close(fd)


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
