"""Parameter-free discretisation parts kept on disk, shared between processes.

The parts of a discretisation that depend on its resolution only (the hp methods' collocation
matrices per mesh and degree, the weighted Galerkin matrices per number of terms) are cached in
memory per process (``functools.lru_cache``).  A new process (``propagate solve``, every worker of
a sweep) would build them again: about 0.2 s per worker for ``propagate bench``'s sweep, which two
workers pay each.  :func:`persistent` adds a second level: a miss in memory reads the arrays from
``<cache dir>/<key>.npz`` when present, else computes and writes them there.

* Key: the function and its arguments, in a directory named by a digest of every source file of
  the package and of the numpy version, so that a changed discretisation never meets old arrays;
  the directories of other digests that this cache made (marked by :data:`MARKER`) are removed
  before a process first writes, and nothing else is.
* Directory: ``NANOFRACTURE_CACHE``; else ``$XDG_CACHE_HOME/nanofracture`` or
  ``~/.cache/nanofracture``.  ``NANOFRACTURE_CACHE=off`` switches the disk level off.  The
  directories are made ``0700``; a directory or file that is a link, or another user's, is not
  used (the disk level is then off for it: another user could have put any numbers there).
* Only results of at most :data:`MAX_BYTES` are written, each with a digest of its arrays.
  Writes go to a temporary file and are renamed into place, so readers see a whole file or none.
  A file that cannot be used, whatever the damage (truncated, empty, not a zip, a bad CRC, wrong
  shapes or dtypes, a digest that does not match, not a regular file), is removed and recomputed;
  a directory that cannot be written leaves the memory level alone.  The arrays are read with
  ``allow_pickle=False``, from the file's bytes read whole (a FIFO in its place is never opened).
* The loaded arrays are the computed ones bit for bit, layout included, and read-only (tested).
"""

from __future__ import annotations

import functools
import hashlib
import io
import json
import os
import stat
import tempfile
from pathlib import Path

import numpy as np

ENV = "NANOFRACTURE_CACHE"
#: results larger than this are kept in memory only (the Galerkin parts at 1024 terms are 25 MB)
MAX_BYTES = 16 * 2**20
#: the file that marks a directory as made by this cache (only such directories are ever pruned)
MARKER = ".nanofracture-parts-cache"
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
        _digest = tree_digest(Path(__file__).resolve().parent.parent, np.__version__)
    return _digest


def tree_digest(package: Path, seed: str) -> str:
    """A digest of ``seed`` and of every ``*.py`` file under ``package`` (names and bytes)."""
    h = hashlib.sha256(seed.encode())
    for path in sorted(package.rglob("*.py")):
        h.update(path.relative_to(package).as_posix().encode())
        h.update(path.read_bytes())
    return h.hexdigest()[:20]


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


def _own(path: Path, kind: int) -> bool:
    """Whether ``path`` is a ``kind`` (``stat.S_IFDIR`` or ``S_IFREG``) of this user, not a link."""
    try:
        st = os.lstat(path)
    except OSError:
        return False
    return stat.S_IFMT(st.st_mode) == kind and st.st_uid == os.geteuid()


def _directory_for(path: Path) -> bool:
    """Make (``0700``, marked) or check the cache directory and the digest directory of ``path``;
    False where either is a link or another user's (then nothing is read or written there)."""
    for d in (path.parent.parent, path.parent):
        try:
            d.mkdir(mode=0o700, exist_ok=True)
        except OSError:
            return False
        if not _own(d, stat.S_IFDIR):
            return False
    marker = path.parent / MARKER
    if not marker.exists():
        try:
            marker.write_text("made by quasistatic.numerics.partscache; removed with its arrays\n")
        except OSError:
            return False
    return True


_pruned = False


def _prune(root: Path) -> None:
    """Remove the directories of other source digests that this cache made (they hold :data:`MARKER`
    and are this user's), once per process, before the first write; nothing else is touched."""
    global _pruned
    if _pruned:
        return
    _pruned = True
    import shutil
    try:
        for old in root.iterdir():
            if (old.name != source_digest() and _own(old, stat.S_IFDIR)
                    and _own(old / MARKER, stat.S_IFREG)):
                shutil.rmtree(old, ignore_errors=True)
    except OSError:
        return


def _arrays_digest(spec: str, arrays: dict) -> str:
    """A digest of the arrays (names, dtypes, shapes, values in index order) and of their tuple's shape."""
    h = hashlib.sha256(spec.encode())
    for name in sorted(arrays):
        a = arrays[name]
        h.update(f"{name}:{a.dtype.str}:{a.shape}".encode())
        h.update(np.ascontiguousarray(a).tobytes())
    return h.hexdigest()


def _load(path: Path):
    """The cached value, or None (then the file, if any, is removed: it is recomputed)."""
    if not os.path.lexists(path):
        return None
    value = None
    if _own(path, stat.S_IFREG) and _own(path.parent, stat.S_IFDIR):
        try:
            with open(path, "rb") as fh:
                data = fh.read()
            with np.load(io.BytesIO(data), allow_pickle=False) as npz:
                arrays = {k: npz[k] for k in npz.files}
            spec, digest = str(arrays.pop("__spec__")), str(arrays.pop("__digest__"))
            if digest == _arrays_digest(spec, arrays):
                value = _unflatten(json.loads(spec), arrays)
        except Exception:                                   # noqa: BLE001 - any damage: recompute
            value = None
    if value is None and _own(path.parent, stat.S_IFDIR):
        try:
            os.unlink(path)
        except OSError:
            pass
    return value


def _save(path: Path, value) -> None:
    arrays: dict = {}
    spec = json.dumps(_flatten(value, "", arrays))
    if sum(a.nbytes for a in arrays.values()) > MAX_BYTES:
        return
    try:
        if not _directory_for(path):
            return
        _prune(path.parent.parent)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".part-", suffix=".npz")
        try:
            with os.fdopen(fd, "wb") as f:
                np.savez(f, __spec__=np.array(spec), __digest__=np.array(_arrays_digest(spec, arrays)), **arrays)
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
            if path is not None:
                value = _load(path)
                if value is not None:
                    return value
            value = fn(*args)
            if path is not None:
                _save(path, value)
            return value
        return cached
    return decorate
