"""Parameter-free discretisation parts kept on disk, shared between processes.

The parts of a discretisation that depend on its resolution only (the hp methods' collocation
matrices per mesh and degree, the weighted Galerkin matrices per number of terms) are cached in
memory per process (``functools.lru_cache``).  A new process (``propagate solve``, every worker of
a sweep) would build them again: about 0.2 s per worker for ``propagate bench``'s sweep, which two
workers pay each.  :func:`persistent` adds a second level: a miss in memory reads the arrays from
``<cache dir>/<key>.npz`` when present, else computes and writes them there.

* Key: the function and its arguments, in a directory named by a digest of every source file of
  the package and of the numpy version, so that a changed discretisation never meets old arrays;
  the directories of other digests are removed before a process first writes.
* Directory: ``NANOFRACTURE_CACHE``; else ``$XDG_CACHE_HOME/nanofracture`` or
  ``~/.cache/nanofracture``.  ``NANOFRACTURE_CACHE=off`` switches the disk level off.
* Only results of at most :data:`MAX_BYTES` are written.  Writes go to a temporary file and are
  renamed into place, so readers see a whole file or none.  A file that cannot be read (truncated,
  foreign) is recomputed and replaced; a directory that cannot be written leaves the memory level
  alone.  The arrays are read with ``allow_pickle=False``.
* The loaded arrays are the computed ones bit for bit, layout included, and read-only (tested).
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
import tempfile
from pathlib import Path

import numpy as np

ENV = "NANOFRACTURE_CACHE"
#: results larger than this are kept in memory only (the Galerkin parts at 1024 terms are 25 MB)
MAX_BYTES = 16 * 2**20
_digest: str | None = None


def directory() -> Path | None:
    """The cache directory, or None where the disk level is off."""
    raw = os.environ.get(ENV, "").strip()
    if raw.lower() in ("off", "0", "none"):
        return None
    if raw:
        return Path(raw)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "nanofracture"


def source_digest() -> str:
    """A digest of the ``quasistatic`` package's source files, in every folder, and of the numpy
    version (part of every key)."""
    global _digest
    if _digest is None:
        h = hashlib.sha256(np.__version__.encode())
        package = Path(__file__).resolve().parent.parent
        for path in sorted(package.rglob("*.py")):
            h.update(path.relative_to(package).as_posix().encode())
            h.update(path.read_bytes())
        _digest = h.hexdigest()[:20]
    return _digest


def _flatten(value, prefix: str, out: dict):
    """The arrays of a (nested) tuple as ``out[name]``; returned, the tuple's shape with the names
    in place of the arrays (nested lists, stored as JSON)."""
    if isinstance(value, tuple):
        return [_flatten(v, f"{prefix}{i}_", out) for i, v in enumerate(value)]
    name = prefix.rstrip("_") or "a"
    out[name] = np.asarray(value)
    return name


def _unflatten(shape, arrays):
    """The inverse of :func:`_flatten`: the (nested) tuple of read-only arrays."""
    if isinstance(shape, list):
        return tuple(_unflatten(v, arrays) for v in shape)
    arr = arrays[shape]
    arr.flags.writeable = False
    return arr


def _path(fn, args: tuple) -> Path | None:
    """``<cache dir>/<source digest>/<module>.<function>-<hash of the arguments>.npz``."""
    root = directory()
    if root is None:
        return None
    key = f"{fn.__module__}.{fn.__qualname__}{args!r}"
    name = f"{fn.__module__.rsplit('.', 1)[-1]}.{fn.__qualname__}-{hashlib.sha256(key.encode()).hexdigest()[:32]}"
    return root / source_digest() / f"{name}.npz"


_pruned = False


def _prune(root: Path) -> None:
    """Remove the directories of other source digests (arrays of another version of the code),
    once per process, before the first write."""
    global _pruned
    if _pruned:
        return
    _pruned = True
    import shutil
    try:
        for old in root.iterdir():
            if old.is_dir() and old.name != source_digest() and len(old.name) == 20 and all(
                    c in "0123456789abcdef" for c in old.name):
                shutil.rmtree(old, ignore_errors=True)
    except OSError:
        return


def _load(path: Path):
    try:
        with np.load(path, allow_pickle=False) as data:
            arrays = {k: data[k] for k in data.files}
        shape = json.loads(str(arrays.pop("__spec__")))
        return _unflatten(shape, arrays)
    except (OSError, ValueError, KeyError, IndexError, EOFError):
        return None


def _save(path: Path, value) -> None:
    arrays: dict = {}
    spec = json.dumps(_flatten(value, "", arrays))
    if sum(a.nbytes for a in arrays.values()) > MAX_BYTES:
        return
    try:
        _prune(path.parent.parent)
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".part-", suffix=".npz")
        try:
            with os.fdopen(fd, "wb") as f:
                np.savez(f, __spec__=np.array(spec), **arrays)
            os.replace(tmp, path)
        except BaseException:
            os.unlink(tmp)
            raise
    except OSError:
        return


def persistent(maxsize: int):
    """``functools.lru_cache(maxsize)`` with the disk level of this module beneath it, for
    functions of hashable arguments that return an array or a (nested) tuple of arrays."""
    def decorate(fn):
        @functools.lru_cache(maxsize=maxsize)
        @functools.wraps(fn)
        def cached(*args):
            path = _path(fn, args)
            if path is not None and path.exists():
                value = _load(path)
                if value is not None:
                    return value
            value = fn(*args)
            if path is not None:
                _save(path, value)
            return value
        return cached
    return decorate
