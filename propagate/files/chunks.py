"""The profile datasets' HDF5 chunks, compressed once and ahead of the fold (issue 29, item 1).

A fold writes its batch into two copies of the history, the shadow and the file
(:mod:`propagate.files.shadowfile`); through HDF5's filter pipeline each copy compresses every
chunk again, and the main loop waits for both.  :class:`ChunkEncoder` instead encodes each chunk
of ``PROFILE_CHUNK`` rows as the datasets' filters would (byte shuffle, then deflate: the zlib
stream of HDF5's ``H5Z_deflate``) in a background thread as soon as its rows are journaled.
``zlib`` releases the GIL, so on a second core the compression overlaps the run. The fold then
writes the ready bytes into both copies (``write_direct_chunk``). Only the last, partial chunk of
a fold is encoded at the fold. It is encoded again, filled, by the next one, as HDF5 rewrites a
partial chunk.

What a reader gets is unchanged: the same datasets, filters and values. The fold's read-back check
(:meth:`~propagate.files.history.HDF5Writer.fold`) decodes through HDF5's own filters.
"""

from __future__ import annotations

import zlib
from concurrent.futures import Future, ThreadPoolExecutor

import numpy as np

#: the deflate level of the profile datasets (``compression_opts``)
LEVEL = 4


def shuffled(rows: np.ndarray, chunk_rows: int) -> bytes:
    """One chunk's bytes through HDF5's shuffle filter: ``rows`` (at most ``chunk_rows`` of them,
    float64) padded with zeros to a full chunk, then byte ``k`` of every element, byte ``k + 1``, ..."""
    full = np.zeros((chunk_rows, *rows.shape[1:]), dtype="<f8")
    full[:rows.shape[0]] = rows
    return np.ascontiguousarray(full.reshape(-1).view(np.uint8).reshape(-1, 8).T).tobytes()


def deflated(data: bytes) -> bytes:
    """HDF5's deflate filter (``H5Z_deflate``: a zlib stream); ``zlib`` releases the GIL."""
    return zlib.compress(data, LEVEL)


def encode(rows: np.ndarray, chunk_rows: int) -> bytes:
    """One chunk as HDF5 stores it with the shuffle and deflate filters."""
    return deflated(shuffled(rows, chunk_rows))


class ChunkEncoder:
    """Rows of each profile dataset, encoded into chunks as they come (module docstring)."""

    def __init__(self, chunk_rows: int):
        self.chunk_rows = chunk_rows
        self._pool: ThreadPoolExecutor | None = None
        self._first: dict[str, int] = {}          # row of each dataset's open chunk
        self._open: dict[str, list] = {}           # its rows so far
        self._ready: dict[str, list[tuple[int, Future]]] = {}

    def start(self, name: str, rows: int, tail: np.ndarray | None = None) -> None:
        """Dataset ``name`` holds ``rows`` rows in the file; ``tail`` are those of its last, partial
        chunk (read back on a resume)."""
        first = rows - rows % self.chunk_rows
        self._first[name] = first
        self._open[name] = [tail] if tail is not None and tail.shape[0] else []
        self._ready[name] = []

    def add(self, name: str, values: np.ndarray) -> None:
        """Journaled rows of ``name``: each chunk they complete goes to the background thread."""
        if name not in self._first:
            self.start(name, 0)
        self._open[name].append(np.asarray(values, dtype=float))
        held = sum(v.shape[0] for v in self._open[name])
        while held >= self.chunk_rows:
            rows = np.concatenate(self._open[name])
            chunk, rest = rows[:self.chunk_rows], rows[self.chunk_rows:]
            if self._pool is None:
                self._pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="chunk-encoder")
            # the shuffle here (numpy, under the GIL: cheap), the deflate in the thread (without it)
            self._ready[name].append((self._first[name], self._pool.submit(deflated, shuffled(chunk, self.chunk_rows))))
            self._first[name] += self.chunk_rows
            self._open[name] = [rest] if rest.shape[0] else []
            held -= self.chunk_rows

    def take(self, name: str) -> list[tuple[int, bytes]]:
        """The encoded chunks of ``name`` since the last fold, as ``(first row, bytes)``: the
        finished ones and the open chunk (encoded now; it stays open for the next fold)."""
        out = [(row, fut.result()) for row, fut in self._ready[name]]
        self._ready[name] = []
        if self._open[name]:
            out.append((self._first[name], encode(np.concatenate(self._open[name]), self.chunk_rows)))
        return out

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True)
            self._pool = None
