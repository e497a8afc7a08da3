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


def test_the_arrays_of_another_version_of_the_code_are_removed_before_the_first_write(cache_dir):
    stale = cache_dir / ("0" * 20)
    stale.mkdir(parents=True)
    (stale / "hp.parts-x.npz").write_bytes(b"old")
    keep = cache_dir / "not-a-digest"
    keep.mkdir()
    fn, args = CASES[0]
    fn(*args)
    assert not stale.exists() and keep.exists()
    assert [p.parent.name for p in _files(cache_dir)] == [partscache.source_digest()]


def test_a_solve_reads_the_same_numbers_from_the_disk_level(cache_dir):
    from quasistatic import solve
    kw = {"nu": 0.33, "sigma": 0.02, "gamma0": 1e-4, "method": "hp", "terms": 12}
    first = solve("constant", **kw)
    hp.parts.cache_clear()
    second = solve("constant", **kw)
    assert first.tip_values == second.tip_values
    assert np.array_equal(first.opening(np.linspace(0, 1, 7)), second.opening(np.linspace(0, 1, 7)))
