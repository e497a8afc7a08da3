"""HDF5 histories: SIGKILL at random moments, resume bit for bit, bad files, --force."""

import os
import shutil
import signal
import subprocess
import sys
import time

import h5py
import numpy as np
import pytest

from propagate.drivers.run import resume, simulate
from propagate.files.history import FORMAT_VERSION, PROFILE_FIELDS, STEP_FIELDS, HistoryError, load
from propagate.scene import parse_scene
from tests.propagate import forked_cli
from tests.propagate.scenes import CCTS, LONG


def cli(*args, timeout=300):
    return forked_cli.run(*args, timeout=timeout)


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    d = tmp_path_factory.mktemp("ref")
    scene = d / "long.toml"
    scene.write_text(LONG)
    out = d / "ref.h5"
    hist = simulate(parse_scene(LONG), out=str(out))
    return scene, hist


def _stored_steps(path) -> int:
    """Rows stored so far, in the file and the journal records that continue it (what the readers
    see), counted cheaply: the polling must keep up with the run."""
    from propagate.files import journal
    try:
        with h5py.File(path, "r", locking=False) as f:
            n, journal_id = int(f["steps/step"].shape[0]), f.attrs.get("journal_id")
    except (OSError, KeyError):
        return 0
    for n0, batch, _, _ in journal.read(str(path), journal_id.decode() if isinstance(journal_id, bytes) else journal_id):
        if n0 == n:
            n += len(batch["step"])
    return n


def _assert_same(a, b):
    assert len(a) == len(b)
    for k in STEP_FIELDS:
        assert np.array_equal(a.steps[k], b.steps[k]), k
    for k in PROFILE_FIELDS:
        assert np.array_equal(a.profiles[k], b.profiles[k], equal_nan=True), k
    assert [e.as_dict() for e in a.events] == [e.as_dict() for e in b.events]


def test_history_layout_has_units_and_format(reference):
    _, hist = reference
    assert hist.complete and hist.meta["format"] == "propagate-history"
    assert "[material]" in hist.meta["scene"] and hist.meta["created"].endswith("+00:00")


@pytest.mark.slow
@pytest.mark.parametrize("seed,batch", [(1, 1), (2, 3), (3, 16)])
def test_sigkill_leaves_plain_h5py_file_with_complete_steps_and_resume_is_bit_for_bit(
        reference, tmp_path, seed, batch):
    """Killed anywhere (during a step's compute, a journal append or a fold); the file opens with
    plain h5py and holds a prefix of the run, and with its journal whole batches of
    ``--flush-steps`` rows (the time limit set out of reach), equal to the uninterrupted run's;
    --resume folds the journal and recomputes the lost batch bit for bit."""
    scene, ref = reference
    out = tmp_path / "run.h5"
    rng = np.random.default_rng(seed)
    proc = subprocess.Popen([sys.executable, "-m", "propagate.cli", "run", str(scene), "--out", str(out),
                             "--quiet", "--flush-steps", str(batch), "--flush-seconds", "1e6"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    # a random point inside the run: once a random number of steps is stored, plus a random
    # fraction of a step's time (so the kill lands anywhere in a step's compute or write)
    # (a step takes about 2 ms now that a batch is a journal append, so the target leaves the
    # last 40 steps for the polling's latency and the random delay below)
    target = int(rng.integers(1, len(ref) - 40))
    deadline = time.time() + 120
    while time.time() < deadline and proc.poll() is None:
        if out.exists() and _stored_steps(out) >= target:
            break
        time.sleep(0.002)
    time.sleep(float(rng.uniform(0.0, 0.02)))
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    with h5py.File(out, "r") as f:                      # plain h5py, no special flags
        m = f["steps/step"].shape[0]
        assert np.array_equal(f["steps/step"][...], np.arange(m))
        for k in STEP_FIELDS:
            assert f["steps"][k].shape == (m,)
        assert f["profiles/opening"].shape[0] == m
        assert np.all(f["events"]["step"][...] < m)
        for k in STEP_FIELDS:                           # what is there equals the uninterrupted run
            assert np.array_equal(f["steps"][k][...], ref.steps[k][:m]), k
    stored = load(str(out))                             # the file and its journal
    n = len(stored)
    assert m <= n and m % batch == 0
    for k in STEP_FIELDS:
        assert np.array_equal(stored.steps[k], ref.steps[k][:n]), k
    assert 0 < n < len(ref), "kill landed outside the run; widen the scene"
    assert n % batch == 0, (n, batch)                    # the batch of the kill is lost, whole
    p = cli("run", "--resume", str(out), "--quiet")
    assert p.returncode == 0, p.stderr
    _assert_same(load(str(out)), ref)
    assert not os.path.exists(str(out) + ".shadow")


def test_existing_file_is_not_overwritten_without_force(tmp_path):
    scene = tmp_path / "s.toml"
    scene.write_text(CCTS)
    out = tmp_path / "h.h5"
    out.write_bytes(b"precious")
    p = cli("run", str(scene), "--out", str(out), "--quiet")
    assert p.returncode == 2 and "--force" in p.stderr and "Traceback" not in p.stderr
    assert out.read_bytes() == b"precious"
    p = cli("run", str(scene), "--out", str(out), "--quiet", "--force")
    assert p.returncode == 0 and load(str(out)).complete


def _bad_files(tmp_path):
    good = tmp_path / "good.h5"
    simulate(parse_scene(CCTS), out=str(good))
    trunc = tmp_path / "trunc.h5"
    data = good.read_bytes()
    trunc.write_bytes(data[: len(data) // 2])
    text = tmp_path / "text.h5"
    text.write_text("not hdf5 at all")
    other = tmp_path / "other.h5"
    with h5py.File(other, "w") as f:
        f["x"] = np.arange(3)
    wrong = tmp_path / "wrong.h5"
    with h5py.File(wrong, "w") as f:
        f.attrs["format"] = "something-else"
    newer = tmp_path / "newer.h5"
    newer.write_bytes(data)
    with h5py.File(newer, "r+") as f:
        f.attrs["format_version"] = 99
    older = tmp_path / "older.h5"            # version 1 logged Irwin's flux for every model
    older.write_bytes(data)
    with h5py.File(older, "r+") as f:
        f.attrs["format_version"] = 1
    return {"older": (older, "predates the energy fields"), "truncated": (trunc, "corrupt or truncated"), "not hdf5": (text, "not an HDF5 file"),
            "other": (other, "not a propagate history"), "wrong format": (wrong, "not a propagate history"),
            "newer": (newer, "newer"), "missing": (tmp_path / "nope.h5", "not found")}


@pytest.mark.slow
def test_bad_history_files_give_clear_errors(tmp_path):
    for name, (path, needle) in _bad_files(tmp_path).items():
        with pytest.raises(HistoryError, match=needle):
            load(str(path))
        before = path.read_bytes() if path.exists() else None
        for args in (("info", str(path)), ("run", "--resume", str(path), "--quiet")):
            p = cli(*args)
            assert p.returncode == 2, (name, args, p.stderr)
            assert needle in p.stderr and "Traceback" not in p.stderr, (name, p.stderr)
        assert (path.read_bytes() if path.exists() else None) == before


def test_info_json_summary(tmp_path):
    out = tmp_path / "h.h5"
    simulate(parse_scene(CCTS), out=str(out))
    import json
    p = cli("info", str(out), "--json")
    assert p.returncode == 0
    s = json.loads(p.stdout)
    assert s["complete"] is True and s["format_version"] == FORMAT_VERSION and s["steps"] == len(load(str(out)))


def _as_format_2(f, steps: int | None = None) -> None:
    """Turn an open history into the previous format: events without times (only those before
    ``steps``, if given), format_version 2."""
    ev = f["events"][...]
    names = [n for n in ev.dtype.names if n != "time"]
    keep = ev if steps is None else ev[ev["step"] < steps]
    del f["events"]
    f.create_dataset("events", data=keep[names], maxshape=(None,), chunks=(64,))
    f.attrs["format_version"] = 2


def test_format_version_2_history_still_reads_with_event_times_nan(tmp_path):
    """A version-2 file (events without a time column) reads back with the same steps and events."""
    import h5py

    out = tmp_path / "h.h5"
    h3 = simulate(parse_scene(CCTS), out=str(out))
    with h5py.File(out, "r+") as f:
        _as_format_2(f)
    h2 = load(str(out))
    assert [(e.kind, e.step, e.load) for e in h2.events] == [(e.kind, e.step, e.load) for e in h3.events]
    assert all(np.isnan(e.time) for e in h2.events) and len(h2) == len(h3)


_NO_SPACE_CHECK = """
import os, sys
import propagate.files.shadowfile as sf
sf.ShadowedFile._check_space = lambda self, reserve: None      # let HDF5 itself hit ENOSPC
from propagate.drivers.run import simulate
from propagate.scene import load_scene
try:
    simulate(load_scene(sys.argv[1]), out=sys.argv[2], flush=(4, 1e6))
except sf.WriteError as exc:
    print(exc, file=sys.stderr)
    sys.stderr.flush()
    os._exit(4)
os._exit(0)
"""


@pytest.mark.slow
@pytest.mark.parametrize("space_check", [True, False], ids=["refused-before-writing", "hdf5-hits-enospc"])
def test_full_disk_keeps_the_last_good_file_exit_4_and_resume_completes_bit_for_bit(small_fs, tmp_path,
                                                                                     space_check):
    import shutil
    scene = tmp_path / "long.toml"
    scene.write_text(LONG.replace("da = 0.004", "da = 0.001").replace("profile_points = 41", "profile_points = 201"))
    ref = simulate(parse_scene(scene.read_text()))
    out = small_fs / "h.h5"
    if space_check:
        p = cli("run", str(scene), "--out", str(out), "--quiet", "--flush-steps", "4")
    else:
        p = subprocess.run([sys.executable, "-c", _NO_SPACE_CHECK, str(scene), str(out)], capture_output=True,
                           text=True, timeout=300, check=False)
    assert p.returncode == 4, p.stderr
    assert "Traceback" not in p.stderr and len(p.stderr.strip().splitlines()) == 1
    assert "space" in p.stderr
    hist = load(str(out))                                 # the committed file is whole
    n = len(hist)
    assert 0 < n < len(ref)
    for k in STEP_FIELDS:
        assert np.array_equal(hist.steps[k], ref.steps[k][:n]), k
    for k in PROFILE_FIELDS:
        assert np.array_equal(hist.profiles[k], ref.profiles[k][:n], equal_nan=True), k
    moved = tmp_path / "h.h5"                             # free space: continue elsewhere
    shutil.copy(out, moved)
    assert cli("run", "--resume", str(moved), "--quiet").returncode == 0
    _assert_same(load(str(moved)), ref)


@pytest.mark.slow
def test_a_second_writer_is_refused_naming_the_live_one_and_the_history_is_unchanged(reference, tmp_path):
    """--resume and --force of a history whose run is alive, and a second start, exit 2 naming the
    live process; the live run then finishes with exactly its own steps."""
    scene, ref = reference
    out = tmp_path / "run.h5"
    proc = subprocess.Popen([sys.executable, "-m", "propagate.cli", "run", str(scene), "--out", str(out),
                             "--quiet", "--flush-steps", "4"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while time.time() < deadline and proc.poll() is None and _stored_steps(out) < 8:
        time.sleep(0.005)
    assert proc.poll() is None, "the run ended before a second writer could try"
    # held (alive, its lock kept) while the second writers try: the run is quicker than their start-up
    os.kill(proc.pid, signal.SIGSTOP)
    try:
        for args in (["--resume", str(out)], [str(scene), "--out", str(out), "--force"]):
            p = cli("run", *args, "--quiet")
            assert p.returncode == 2, p.stderr
            assert f"process {proc.pid}" in p.stderr and len(p.stderr.strip().splitlines()) == 1
    finally:
        os.kill(proc.pid, signal.SIGCONT)
    proc.wait(timeout=300)
    assert proc.returncode == 0
    _assert_same(load(str(out)), ref)
    assert not os.path.exists(str(out) + ".lock")


#: HDF5's datatype message of an IEEE little-endian double (class 1 version 1, size 8, offset 0,
#: precision 64, exponent at 52 of 11 bits, mantissa at 0 of 52, bias 1023): the format's spec
F64_MESSAGE = bytes([0x11, 0x20, 0x3f, 0x00, 8, 0, 0, 0, 0, 0, 64, 0, 52, 11, 0, 52, 0xff, 3, 0, 0])


def _damage_bytes(path, how, dataset="steps/load"):
    """Damage ``path`` where h5py cannot: every double's type (its bit offset), or the address of
    the first chunk of ``dataset`` (of its data, if contiguous)."""
    import struct

    import h5py
    data = bytearray(path.read_bytes())
    if how == "damaged float types":          # found by the fuzz: HDF5's conversion of new rows crashed
        at = [i for i in range(len(data)) if data.startswith(F64_MESSAGE, i)]
        assert at, "no double's type message found"
        for i in at:
            data[i + 9] ^= 0xFF                   # the offset's high byte: 0xFF00 bits
    else:                                         # found by the fuzz: "addr overflow" when resumed (chunked)
        with h5py.File(path, "r") as f:
            d = f[dataset]
            infos = []
            if d.chunks is None:
                address = d.id.get_offset()
            else:
                d.id.chunk_iter(infos.append)
                address = infos[0].byte_offset
        i = data.find(struct.pack("<Q", address))
        data[i:i + 8] = struct.pack("<Q", len(data) + 2**20)
    path.write_bytes(bytes(data))


def _craft(path, how, other):
    import h5py
    if how in ("damaged float types", "chunk beyond the end"):
        _damage_bytes(path, how)
        return
    with h5py.File(path, "r+") as f:
        if how == "external link":
            with h5py.File(other, "w") as g:
                g.create_dataset("load", data=np.zeros(3), maxshape=(None,), chunks=True)
            del f["steps/load"]
            f["steps/load"] = h5py.ExternalLink(str(other), "load")
        elif how == "soft link":
            del f["steps/load"]
            f["steps/load"] = h5py.SoftLink("/steps/half_length")
        elif how == "external storage":
            raw = other.with_suffix(".bin")
            raw.write_bytes(np.zeros(f["steps/load"].shape[0]).tobytes())
            n = f["steps/load"].shape[0]
            del f["steps/load"]
            f.create_dataset("steps/load", shape=(n,), dtype="f8", external=[(str(raw), 0, 8 * n)])
        elif how == "2-D step array":
            v = f["steps/load"][...]
            del f["steps/load"]
            f.create_dataset("steps/load", data=np.c_[v, v], maxshape=(None, 2), chunks=True)
        elif how == "float step counter":          # found by the hypothesis fuzz: used as an index
            v = f["steps/load_index"][...]
            del f["steps/load_index"]
            f.create_dataset("steps/load_index", data=v.astype("f4"), maxshape=(None,), chunks=True)
        elif how == "string data":
            n = f["steps/load"].shape[0]
            del f["steps/load"]
            f.create_dataset("steps/load", data=np.array(["x"] * n, dtype=object), dtype=h5py.string_dtype(),
                             maxshape=(None,), chunks=True)
        elif how == "unchunked":
            v = f["steps/load"][...]
            del f["steps/load"]
            f.create_dataset("steps/load", data=v)
        elif how == "profile width":
            v = f["profiles/opening"][...]
            del f["profiles/opening"]
            f.create_dataset("profiles/opening", data=v[:, :-1], maxshape=(None, v.shape[1] - 1), chunks=True)
        elif how == "missing scene":
            del f.attrs["scene"]
        elif how == "scene not text":
            f.attrs["scene"] = np.arange(3)
        elif how == "rows not the scene's":
            f["steps/half_length"][0] = 7.0
        elif how == "virtual dataset":
            with h5py.File(other, "w") as g:
                g.create_dataset("load", data=np.zeros(f["steps/load"].shape[0]))
            n = f["steps/load"].shape[0]
            layout = h5py.VirtualLayout(shape=(n,), dtype="f8")
            layout[:] = h5py.VirtualSource(str(other), "load", shape=(n,))
            del f["steps/load"]
            f.create_virtual_dataset("steps/load", layout)
        elif how == "missing column":
            del f["steps/ended"]
        elif how in ("format_version inf", "format_version 2.5"):
            f.attrs["format_version"] = float("inf") if how.endswith("inf") else 2.5
        elif how == "wall_time_s text":
            f.attrs["wall_time_s"] = "yesterday"
        elif how == "fixed-size events":
            ev = f["events"][...]
            del f["events"]
            f.create_dataset("events", data=ev)
        elif how == "declared 1e9 rows":
            del f["steps/radiated" if "steps/radiated" in f else "steps/load"]
            f.create_dataset("steps/load" if "steps/load" not in f else "steps/tip_stress_x", shape=(10**9,),
                             maxshape=(None,), chunks=(256,), dtype="f8")


@pytest.fixture(scope="module")
def resumable(tmp_path_factory):
    """A history of the first 5 of 61 steps, as a killed run leaves it."""
    path = tmp_path_factory.mktemp("resumable") / "h.h5"
    simulate(parse_scene(CCTS.replace("stop = 0.02\nsteps = 21", "stop = 0.02\nsteps = 61")), out=str(path))
    with h5py.File(path, "r+") as f:
        for d in f["steps"].values():
            d.resize((5,))
        for k in PROFILE_FIELDS:
            f["profiles"][k].resize((5, f["profiles"][k].shape[1]))
        f["profiles/step"].resize((5,))
        ev = f["events"][...]
        f["events"].resize((int(np.count_nonzero(ev["step"] < 5)),))
    return path


@pytest.mark.parametrize("how", ["external link", "soft link", "external storage", "2-D step array", "string data",
                                 "unchunked", "profile width", "missing scene", "scene not text",
                                 "rows not the scene's", "virtual dataset", "missing column", "format_version inf",
                                 "format_version 2.5", "wall_time_s text", "fixed-size events", "declared 1e9 rows",
                                 "float step counter", "damaged float types", "chunk beyond the end"])
def test_crafted_histories_are_refused_by_readers_and_resume_and_nothing_is_written(tmp_path, resumable, how):
    path = tmp_path / "h.h5"
    shutil.copy(resumable, path)
    other = tmp_path / "other.h5"
    _craft(path, how, other)
    before = path.read_bytes()
    other_before = other.read_bytes() if other.exists() else None
    commands = [["run", "--resume", str(path), "--quiet"]]
    if how != "rows not the scene's":              # a reader may show such a file; --resume refuses it
        commands.append(["info", str(path)])
    for args in commands:
        p = cli(*args)
        assert p.returncode == 2, (how, args, p.stderr)
        assert "Traceback" not in p.stderr and len(p.stderr.strip().splitlines()) == 1, p.stderr
    assert path.read_bytes() == before
    assert (other.read_bytes() if other.exists() else None) == other_before


def test_a_format_2_history_resumes_to_the_same_steps(tmp_path):
    """A history of the previous format (events without times, no newer columns) continues."""
    import h5py
    out = tmp_path / "h.h5"
    ref = simulate(parse_scene(CCTS), out=str(out))
    with h5py.File(out, "r+") as f:
        _as_format_2(f, steps=5)
        f.attrs["complete"] = False
        for d in f["steps"].values():
            d.resize((5,))
        for k in PROFILE_FIELDS:
            f["profiles"][k].resize((5, f["profiles"][k].shape[1]))
        f["profiles/step"].resize((5,))
    got = resume(str(out))
    assert len(got) == len(ref)
    for k in STEP_FIELDS:
        assert np.array_equal(got.steps[k], ref.steps[k]), k
    assert [(e.kind, e.step) for e in got.events] == [(e.kind, e.step) for e in ref.events]


@pytest.mark.parametrize("command", [["info"], ["export", "--csv", "OUT.csv"], ["plot"], ["replay", "--rrd", "OUT.rrd"],
                                     ["run", "--resume"]])
def test_a_fifo_in_place_of_a_history_is_refused_without_blocking(tmp_path, command):
    fifo = tmp_path / "h.h5"
    os.mkfifo(fifo)
    args = [a.replace("OUT", str(tmp_path / "out")) for a in command]
    p = cli(*args[:1], *((["--resume", str(fifo)] + args[2:]) if args[0] == "run" else [str(fifo), *args[1:]]),
            timeout=60)
    assert p.returncode == 2, p.stderr
    assert "not a regular file" in p.stderr and len(p.stderr.strip().splitlines()) == 1, p.stderr


@pytest.mark.slow
@pytest.mark.parametrize("handle", ["h5py", "xarray"])
def test_a_reader_holding_the_live_history_open_in_its_process_still_reads_it_whole(tmp_path, handle):
    # the writer alternates the path between two inodes; HDF5 shares the metadata of an inode this
    # process already has open, so a load through the path mixed old metadata with new data
    import h5py
    scene = tmp_path / "long.toml"
    scene.write_text(LONG)
    out = tmp_path / "live.h5"
    proc = subprocess.Popen([sys.executable, "-m", "propagate.cli", "run", str(scene), "--out", str(out),
                             "--quiet", "--flush-steps", "1"], stdout=subprocess.DEVNULL)
    while not out.exists() and proc.poll() is None:
        time.sleep(0.01)
    held = None
    for _ in range(200):
        # the held handle only has to occupy an inode the writer will alternate to.  Opening it can meet
        # the spare copy mid-update (a handle open across transactions may: docs/guide/files.md);
        # h5netcdf reads metadata lazily during the open, so that open is retried, not what is tested
        try:
            if handle == "h5py":
                held = h5py.File(out, "r", locking=False)
            else:
                import xarray as xr
                held = xr.open_dataset(out, group="steps", engine="h5netcdf", phony_dims="sort")
            break
        except (OSError, RuntimeError, KeyError):
            time.sleep(0.01)
    assert held is not None
    reads = 0
    try:
        while proc.poll() is None or reads == 0:
            hist = load(str(out))                    # a HistoryError here is the defect
            assert np.array_equal(hist.steps["step"], np.arange(len(hist)))
            reads += 1
            time.sleep(0.02)
    finally:
        held.close()
        proc.wait(timeout=300)
    assert proc.returncode == 0 and reads >= 1
