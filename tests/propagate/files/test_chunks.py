"""The profiles' chunks encoded ahead of the fold (issue 29, item 1; propagate/files/chunks.py):
the encoding is HDF5's shuffle and deflate, a history written with it holds the run's profiles bit
for bit through HDF5's own filters over many folds and partial chunks, and a file with another
chunking (an earlier version's) is continued through HDF5's pipeline."""

import zlib
from unittest import mock

import h5py
import numpy as np
import pytest

from propagate.drivers.run import simulate
from propagate.files import chunks, history
from propagate.files.history import PROFILE_CHUNK, load
from propagate.scene import parse_scene
from tests.propagate.scenes import CCTS


@pytest.mark.parametrize("shape", [(256, 7), (100, 7), (256, 3, 5)])
def test_an_encoded_chunk_is_what_hdf5s_filters_make_and_read_back(tmp_path, shape):
    """Both ways: HDF5's stored chunk inflates to :func:`chunks.shuffled` of the rows, and an
    encoded chunk written directly reads back through the filters as the rows (a partial chunk too)."""
    rng = np.random.default_rng(1)
    rows = rng.standard_normal(shape)
    with h5py.File(tmp_path / "a.h5", "w") as f:
        kw = {"chunks": (256, *shape[1:]), "compression": "gzip", "compression_opts": chunks.LEVEL, "shuffle": True}
        piped = f.create_dataset("piped", data=rows, maxshape=(None, *shape[1:]), **kw)
        _, raw = piped.id.read_direct_chunk((0,) * len(shape))
        assert zlib.decompress(raw) == chunks.shuffled(rows, 256)
        direct = f.create_dataset("direct", shape=shape, maxshape=(None, *shape[1:]), dtype="f8", **kw)
        direct.id.write_direct_chunk((0,) * len(shape), chunks.encode(rows, 256))
    with h5py.File(tmp_path / "a.h5", "r") as f:
        assert np.array_equal(f["direct"][...], rows)


def test_a_history_written_over_many_folds_holds_the_profiles_bit_for_bit(tmp_path):
    """A 700-row run (three chunks) folded every 40 rows (so that nearly every fold starts and ends
    inside a chunk) in batches of 3: the file's profiles are the in-memory run's, and the datasets keep their filters."""
    from propagate.studies.bench_costs import _long_scenes
    (_, quasi_static), _ = _long_scenes()
    scene = quasi_static(700).replace({"output.flush_steps": 3})
    ref = simulate(scene)
    out = str(tmp_path / "h.h5")
    with mock.patch.object(history, "FOLD_ROWS", 40):
        simulate(scene, out=out)
    hist = load(out)
    assert len(hist) == len(ref) > 2 * PROFILE_CHUNK
    for name, values in ref.profiles.items():
        assert np.array_equal(hist.profiles[name], values, equal_nan=True), name
    with h5py.File(out, "r") as f:
        d = f["profiles/opening"]
        assert (d.compression, d.compression_opts, d.shuffle, d.chunks[0]) == ("gzip", chunks.LEVEL, True, PROFILE_CHUNK)


def test_a_file_of_another_chunking_is_continued_through_hdf5s_pipeline(tmp_path):
    """A history whose profiles have 16-row chunks (an earlier version's), cut short and resumed: its
    datasets are left to HDF5's filters, and the resumed run holds the profiles bit for bit."""
    scene = parse_scene(CCTS)
    ref = simulate(scene)
    out = str(tmp_path / "h.h5")
    simulate(scene, out=out)
    with h5py.File(out, "r+") as f:
        p = f["profiles"]
        for name in [k for k in history._stored_profiles(f) if k in p]:
            data, attrs = p[name][:10], dict(p[name].attrs)
            dims = [d[0].name if len(d) else None for d in p[name].dims]
            del p[name]
            d = p.create_dataset(name, data=data, maxshape=(None, *data.shape[1:]), chunks=(16, *data.shape[1:]),
                                 compression="gzip", compression_opts=1)
            d.attrs.update(attrs)
            for i, scale in enumerate(dims):
                if scale:
                    d.dims[i].attach_scale(f[scale])
        history._truncate(f, 10)
    import os
    if os.path.exists(out + ".journal"):
        os.remove(out + ".journal")
    for stale in (out + ".shadow",):
        if os.path.exists(stale):
            os.remove(stale)
    from propagate.cli import main
    assert main(["run", "--resume", out, "--quiet"]) == 0
    hist = load(out)
    assert len(hist) == len(ref)
    for name, values in ref.profiles.items():
        assert np.array_equal(hist.profiles[name], values, equal_nan=True), name
    with h5py.File(out, "r") as f:
        assert f["profiles/opening"].chunks[0] == 16
