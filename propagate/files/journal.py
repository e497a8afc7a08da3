"""The journal of a history being written: the batches since the last fold into the HDF5 file.

A write transaction of the HDF5 file (:class:`~propagate.files.shadowfile.ShadowedFile`) opens,
changes and closes two copies, some 10 ms whatever it adds.  So the batches of ``--flush-steps``
rows are appended to ``NAME.journal`` instead, one record each, and folded into ``NAME.h5`` in one
transaction at most every ``--flush-seconds`` (and at the end).  A record is::

    magic "NFJ1" | first step n0 (uint64) | rows (uint32) | header bytes (uint32) |
    payload bytes (uint64) | CRC-32 of header and payload (uint32) | header (JSON) | payload

The header names each step column and profile with its dtype and shape, holds the batch's events,
the run's wall time and the history's ``journal_id`` (a random id the HDF5 file carries, so a
journal left by another run of the same name is never read as this one's).  The payload is the
columns' raw bytes, read back with ``numpy.frombuffer`` (nothing is unpickled).

What a kill leaves: the HDF5 file is whole (its transactions are atomic) and the journal's records
are whole up to, at most, a torn last one, which fails its length or CRC and is ignored.  A reader
(:func:`records`) takes the file's rows and then the journal's records that continue them
(``n0`` equal to the rows it has), so it sees a prefix of the run; ``--resume`` folds those
records into the file first.  A record that fails to append (a full disk) is cut off again.
"""

from __future__ import annotations

import contextlib
import json
import os
import struct
import zlib
from functools import lru_cache

import numpy as np

from .sidefiles import check_side_file

MAGIC = b"NFJ1"
HEAD = struct.Struct("<4sQIIQI")
#: the largest header and payload a record may claim (a damaged length is not trusted further)
MAX_HEADER, MAX_PAYLOAD = 2**24, 2**34


def journal_path(path: str) -> str:
    return path + ".journal"


def encode(n0: int, batch: dict, wall: float, journal_id: str) -> bytes:
    """One record of ``batch`` (:func:`propagate.files.history._batch`) starting at step ``n0``."""
    parts, specs = [], {"steps": [], "profiles": []}
    for key in ("steps", "profiles"):
        for name, values in batch[key].items():
            arr = np.ascontiguousarray(values)
            specs[key].append((name, arr.dtype.str, arr.shape))
            parts.append(arr.tobytes())
    events = []
    if batch["events"] is not None:
        for r in batch["events"]:
            events.append([int(r["step"]), str(r["kind"]), float(r["half_length"]), float(r["load"]),
                           str(r["message"]), float(r["time"])])
    header = (f'{{"id": {json.dumps(journal_id)}, "wall": {json.dumps(float(wall))}, "events": {json.dumps(events)}, '
              f'"steps": {_specs(tuple(specs["steps"]))}, "profiles": {_specs(tuple(specs["profiles"]))}}}').encode()
    payload = b"".join(parts)
    rows = len(batch["step"])
    return HEAD.pack(MAGIC, int(n0), rows, len(header), len(payload), zlib.crc32(header + payload)) + header + payload


@lru_cache(maxsize=64)
def _specs(specs: tuple) -> str:
    """The JSON of the columns' names, dtypes and shapes (the same for every batch of a run's size)."""
    return json.dumps([[name, dtype, list(shape)] for name, dtype, shape in specs])


def _arrays(specs: list, payload: bytes, offset: int) -> tuple[dict, int]:
    out = {}
    for name, dtype, shape in specs:
        dt = np.dtype(dtype)
        if dt.kind not in "biuf" or dt.hasobject:
            raise ValueError(f"journal column {name!r} has dtype {dtype!r}")
        count = int(np.prod(shape)) if shape else 1
        size = count * dt.itemsize
        if offset + size > len(payload):
            raise ValueError("journal record shorter than its header says")
        out[str(name)] = np.frombuffer(payload, dtype=dt, count=count, offset=offset).reshape(shape).copy()
        offset += size
    return out, offset


def decode(data: bytes, journal_id: str) -> list[tuple[int, dict, list, float]]:
    """The whole records of this run at the start of ``data``: ``(n0, batch, events, wall)`` each
    (``batch`` with ``steps``, ``profiles`` and ``step``; ``events`` as rows of ``(step, kind,
    half_length, load, message, time)``).  Reading stops at the first record that is torn, damaged
    or another run's."""
    out, pos = [], 0
    while pos + HEAD.size <= len(data):
        magic, n0, rows, hlen, plen, crc = HEAD.unpack_from(data, pos)
        start = pos + HEAD.size
        if magic != MAGIC or hlen > MAX_HEADER or plen > MAX_PAYLOAD or start + hlen + plen > len(data):
            break
        header, payload = data[start:start + hlen], data[start + hlen:start + hlen + plen]
        if zlib.crc32(header + payload) != crc:
            break
        try:
            head = json.loads(header.decode())
            if head.get("id") != journal_id:
                break
            steps, offset = _arrays(head["steps"], payload, 0)
            profiles, _ = _arrays(head["profiles"], payload, offset)
            if any(len(v) != rows for v in (*steps.values(), *profiles.values())) or "step" not in steps:
                break
            events = [tuple(e) for e in head["events"]]
            wall = float(head["wall"])
        except (ValueError, KeyError, TypeError, UnicodeDecodeError):
            break
        out.append((int(n0), {"steps": steps, "profiles": profiles, "step": steps["step"]}, events, wall))
        pos = start + hlen + plen
    return out


def read(path: str, journal_id: str | None) -> list:
    """:func:`decode` of the journal beside the history ``path`` (none: no journal, or a file that
    has no ``journal_id``).  Only a regular file is read; a link is not followed."""
    jp = journal_path(path)
    if journal_id is None:
        return []
    try:
        fd = os.open(jp, os.O_RDONLY | os.O_NOFOLLOW | getattr(os, "O_NONBLOCK", 0))
    except (FileNotFoundError, OSError):
        return []
    with os.fdopen(fd, "rb") as fh:
        import stat
        if not stat.S_ISREG(os.fstat(fh.fileno()).st_mode):
            return []
        data = fh.read()
    return decode(data, journal_id)


class Journal:
    """Appends records to the journal beside ``path``; :meth:`reset` empties it after a fold.  The
    journal stays open between appends (opened without following a link, checked first)."""

    def __init__(self, path: str, journal_id: str):
        self.path = journal_path(path)
        self.journal_id = journal_id
        self._fd: int | None = None

    def _open(self) -> int:
        if self._fd is None:
            check_side_file(self.path)
            self._fd = os.open(self.path, os.O_WRONLY | os.O_CREAT | os.O_APPEND | os.O_NOFOLLOW, 0o644)
        return self._fd

    def append(self, n0: int, batch: dict) -> None:
        """Append one record of ``batch`` (with its ``wall`` time); on a failure (a full disk) the
        journal is cut back to what it held and the ``OSError`` raised."""
        record = encode(n0, batch, batch["wall"], self.journal_id)
        fd = self._open()
        size = os.fstat(fd).st_size
        try:
            view = memoryview(record)
            while view:
                written = os.write(fd, view)
                view = view[written:]
        except OSError:
            with contextlib.suppress(OSError):
                os.ftruncate(fd, size)
            raise

    def reset(self) -> None:
        """Remove the journal (its records are in the HDF5 file now)."""
        self.close()
        check_side_file(self.path)
        with contextlib.suppress(FileNotFoundError):
            os.remove(self.path)

    def close(self) -> None:
        if self._fd is not None:
            os.close(self._fd)
            self._fd = None
