"""The disk level of the parameter-free parts (quasistatic.numerics.partscache): what is read back is what
was computed, bit for bit; damaged, foreign or unwritable caches cost time, never correctness."""

import numpy as np
import pytest

from quasistatic.methods import hp, hpcurvature, spectral
from quasistatic.numerics import partscache

CASES = [(hp.parts, (4, 8)), (hpcurvature.parts, (4, 8)), (spectral.galerkin_parts, (16,))]


def _flat(value):
    if isinstance(value, tuple):
        return [a for v in value for a in _flat(v)]
    return [value]


@pytest.fixture
def cache_dir(tmp_path, monkeypatch):
    monkeypatch.setenv(partscache.ENV, str(tmp_path / "cache"))
    monkeypatch.setattr(partscache, "_pruned", False)
    for fn, _ in CASES:
        fn.cache_clear()
    yield tmp_path / "cache"
    for fn, _ in CASES:
        fn.cache_clear()


def _files(root):
    return sorted(root.rglob("*.npz")) if root.exists() else []


@pytest.mark.parametrize("fn,args", CASES)
def test_loaded_parts_are_the_computed_ones_bit_for_bit_layout_included_and_read_only(cache_dir, fn, args):
    computed = fn(*args)
    assert len(_files(cache_dir)) == 1
    fn.cache_clear()
    loaded = fn(*args)
    assert loaded is not computed
    a, b = _flat(computed), _flat(loaded)
    assert len(a) == len(b)
    for u, v in zip(a, b):
        assert u.dtype == v.dtype and u.shape == v.shape and u.tobytes(order="A") == v.tobytes(order="A")
        assert u.flags.f_contiguous == v.flags.f_contiguous and not v.flags.writeable


def test_a_damaged_file_is_recomputed_and_replaced(cache_dir):
    fn, args = CASES[1]
    good = _flat(fn(*args))
    (path,) = _files(cache_dir)
    path.write_bytes(b"not an npz file")
    fn.cache_clear()
    again = _flat(fn(*args))
    assert all(u.tobytes() == v.tobytes() for u, v in zip(good, again))
    assert partscache._load(path) is not None               # replaced by a whole file


def test_the_off_switch_and_an_unwritable_directory_leave_the_memory_level_alone(tmp_path, monkeypatch):
    fn, args = CASES[2]
    ref = _flat(fn.__wrapped__.__wrapped__(*args))
    for value in ("off", str(tmp_path / "a-file")):
        (tmp_path / "a-file").write_text("in the way")
        monkeypatch.setenv(partscache.ENV, value)
        fn.cache_clear()
        got = _flat(fn(*args))
        assert all(u.tobytes() == v.tobytes() for u, v in zip(ref, got))
    assert not list(tmp_path.rglob("*.npz"))
    fn.cache_clear()


def test_only_the_cache_s_own_directories_of_another_version_are_removed(cache_dir):
    # a digest directory this cache made (marked) goes; a folder it did not make stays, even one
    # whose name looks like a digest (a user's NANOFRACTURE_CACHE=. must not lose a thesis)
    stale = cache_dir / ("0" * 20)
    stale.mkdir(parents=True)
    (stale / partscache.MARKER).write_text("")
    (stale / "hp.parts-x.npz").write_bytes(b"old")
    foreign = cache_dir / "0123456789abcdef0123"
    foreign.mkdir()
    (foreign / "chapter1.tex").write_text("keep me")
    keep = cache_dir / "not-a-digest"
    keep.mkdir()
    fn, args = CASES[0]
    fn(*args)
    assert not stale.exists() and keep.exists()
    assert (foreign / "chapter1.tex").read_text() == "keep me"
    assert [p.parent.name for p in _files(cache_dir)] == [partscache.source_digest()]
    assert (cache_dir / partscache.source_digest() / partscache.MARKER).is_file()
    assert (cache_dir / partscache.source_digest()).stat().st_mode & 0o777 == 0o700


def _damage(kind: str, path):
    data = path.read_bytes()
    if kind == "truncated":
        path.write_bytes(data[: len(data) // 2])
    elif kind == "empty":
        path.write_bytes(b"")
    elif kind == "not-a-zip":
        path.write_bytes(b"PK\x03\x04 but nothing of a zip after it")
    elif kind == "bad-crc":
        i = len(data) // 2
        path.write_bytes(data[:i] + bytes([data[i] ^ 0xFF]) + data[i + 1:])
    elif kind in ("scaled", "wrong-shape"):
        with np.load(path) as npz:
            arrays = {k: npz[k] for k in npz.files}
        name = next(k for k in arrays if not k.startswith("__") and arrays[k].dtype.kind == "f")
        arrays[name] = arrays[name] * 1.001 if kind == "scaled" else arrays[name].ravel()[:3].copy()
        np.savez(path, **arrays)                 # the stored digest is the old one
    elif kind == "fifo":
        path.unlink()
        import os
        os.mkfifo(path)


@pytest.mark.parametrize("kind", ["truncated", "empty", "not-a-zip", "bad-crc", "scaled", "wrong-shape", "fifo"])
def test_any_damaged_file_is_removed_and_recomputed_bit_for_bit(cache_dir, kind):
    fn, args = CASES[1]
    good = _flat(fn(*args))
    (path,) = _files(cache_dir)
    _damage(kind, path)
    fn.cache_clear()
    again = _flat(fn(*args))                     # neither an exception nor a hang
    assert all(u.tobytes() == v.tobytes() for u, v in zip(good, again))
    assert path.is_file() and partscache._load(path) is not None      # replaced by a whole file


@pytest.mark.skipif(__import__("os").geteuid() != 0, reason="making another user's file needs root")
def test_another_user_s_directory_or_file_is_not_used(cache_dir):
    # another local user who made the cache directory first could store any numbers there (with a
    # digest to match): such a directory or file is not read, and the numbers are computed
    import os
    fn, args = CASES[1]
    good = _flat(fn(*args))
    (path,) = _files(cache_dir)
    with np.load(path) as npz:
        arrays = {k: npz[k] for k in npz.files}
    spec = str(arrays.pop("__spec__"))
    arrays.pop("__digest__")
    name = next(k for k in arrays if arrays[k].dtype.kind == "f")
    arrays[name] = arrays[name] * 1.001
    np.savez(path, __spec__=np.array(spec), __digest__=np.array(partscache._arrays_digest(spec, arrays)), **arrays)
    for owned in (path, path.parent):
        os.chown(owned, 65534, 65534)
        fn.cache_clear()
        again = _flat(fn(*args))
        assert all(u.tobytes() == v.tobytes() for u, v in zip(good, again))
        os.chown(owned, 0, 0)
    # the foreign file in the cache's own directory was removed and the computed arrays stored
    assert all(u.tobytes() == v.tobytes() for u, v in zip(good, _flat(partscache._load(path))))


def test_a_solve_reads_the_same_numbers_from_the_disk_level(cache_dir):
    from quasistatic import solve
    kw = {"nu": 0.33, "sigma": 0.02, "gamma0": 1e-4, "method": "hp", "terms": 12}
    first = solve("constant", **kw)
    hp.parts.cache_clear()
    second = solve("constant", **kw)
    assert first.tip_values == second.tip_values
    assert np.array_equal(first.opening(np.linspace(0, 1, 7)), second.opening(np.linspace(0, 1, 7)))
