"""A full disk on every path that writes: exit 4 and one line, never a signal or an internal error,
and no stray or partial file (issue 25).  The disk is a small tmpfs (root only; skipped
elsewhere), filled so that a given number of bytes is left; each path is tried at several fills,
from none left to enough for part of the work.

The writer's own space check is switched off in half of the runs (``NOCHECK``), so that the
reservation of :mod:`propagate.files.shadowfile` and HDF5 itself meet the full disk."""

import errno
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np
import pytest

from propagate.files import outputs, shadowfile
from propagate.files.history import STEP_FIELDS, _truncate, load
from tests.propagate import forked_cli
from tests.propagate.files.conftest import mount_tmpfs
from tests.propagate.scenes import LONG, SWEEP_SMALL

SWEEP = SWEEP_SMALL

def _patches() -> None:
    """In the CLI's process: the space check off with ``NOCHECK`` (the reservation and HDF5 then
    meet the full disk), and rerun's start room with ``LIVE_START_ROOM``."""
    if os.environ.get("NOCHECK"):
        shadowfile.ShadowedFile._check_space = lambda self, reserve: None
    if os.environ.get("LIVE_START_ROOM"):
        import propagate.views.replay as rp
        rp.LIVE_START_ROOM = int(os.environ["LIVE_START_ROOM"])


#: the CLI in a new interpreter, with the same patches: for the rerun commands, whose Rust logger
#: a process that has used rerun already would hand on to a forked child, and for sweeps, whose
#: Dask cluster hung in a fork of a test process that had run a cluster before (seen here)
WRAP = """
import sys
from tests.propagate.files.test_full_disk import _patches
_patches()
from propagate.cli import main
sys.exit(main(sys.argv[1:]))
"""


def run_cli(*args, env=None, timeout=300):
    if args[0] in ("replay", "sweep") or "--rerun" in args:
        return subprocess.run([sys.executable, "-c", WRAP, *args], capture_output=True, text=True, check=False,
                              timeout=timeout, env={**os.environ, **(env or {})})
    return forked_cli.run(*args, env=env, setup=_patches, timeout=timeout)


@pytest.fixture(scope="module")
def inputs(tmp_path_factory):
    d = tmp_path_factory.mktemp("fd")
    scene = d / "long.toml"
    scene.write_text(LONG.replace("profile_points = 41", "profile_points = 201"))
    (d / "sweep.toml").write_text(SWEEP)
    assert run_cli("run", str(scene), "--out", str(d / "src.h5"), "--quiet").returncode == 0
    # a history of the first rows only, as a killed run leaves it
    part = d / "part.h5"
    shutil.copy(d / "src.h5", part)
    with h5py.File(part, "r+") as f:
        _truncate(f, 30)
    return d


@pytest.fixture
def disk(tmp_path):
    mnt = tmp_path / "disk"
    mounted = []

    def make(size="2M"):
        if mounted:
            subprocess.run(["umount", "-l", str(mnt)], check=False)
        if not mount_tmpfs(mnt, size):
            pytest.skip("cannot mount a size-limited tmpfs here (not root)")
        mounted.append(mnt)
        return mnt
    yield make
    if mounted:
        subprocess.run(["umount", "-l", str(mnt)], check=False)


def fill(mnt, leave: int) -> None:
    free = shutil.disk_usage(mnt).free
    with open(mnt / "filler", "wb") as f:
        f.write(b"\0" * max(0, free - leave))


def stray(mnt, before) -> list:
    return sorted(set(os.listdir(mnt)) - {"filler"} - set(before))


def assert_exit_4_or_done(p):
    lines = p.stderr.strip().splitlines()
    if p.returncode == 0:
        return False
    assert p.returncode == 4, p.stderr
    assert len(lines) == 1 and "Traceback" not in p.stderr and "Exception ignored" not in p.stderr, p.stderr
    assert "space" in lines[0] or "bytes free" in lines[0], lines[0]
    return True


LEAVES = (0, 4096, 40_000, 300_000, 900_000)


@pytest.mark.slow
@pytest.mark.parametrize("nocheck", ["", "1"], ids=["space-check", "reservation-and-hdf5"])
def test_a_history_on_a_full_disk_exits_4_keeping_only_whole_files(inputs, disk, nocheck):
    """Creation, the lock, the journal and the transactions, and a resume: every failure is exit 4
    and one line; only the history is left, whole, with at most its journal (the rows that did not
    fit into the file, which the readers and --resume take): their rows are the reference's."""
    ref = load(str(inputs / "src.h5"))
    failures = 0
    for leave in LEAVES:
        for how in ("create", "resume"):
            mnt = disk()
            out = mnt / "h.h5"
            if how == "resume":
                shutil.copy(inputs / "part.h5", out)
            fill(mnt, leave)
            args = ["run", "--resume", str(out)] if how == "resume" else \
                ["run", str(inputs / "long.toml"), "--out", str(out)]
            p = run_cli(*args, "--quiet", "--flush-steps", "4", env={"NOCHECK": nocheck})
            failures += assert_exit_4_or_done(p)
            assert stray(mnt, []) in ([], ["h.h5"], ["h.h5", "h.h5.journal"]), (how, leave, stray(mnt, []))
            if out.exists():
                hist = load(str(out))
                n = len(hist)
                assert n >= (30 if how == "resume" else 0)
                for k in STEP_FIELDS:
                    assert np.array_equal(hist.steps[k], ref.steps[k][:n]), k
    assert failures >= len(LEAVES)


@pytest.mark.slow
@pytest.mark.parametrize("command", ["replay", "plot", "csv", "netcdf", "sweep", "live-rerun"])
def test_every_output_on_a_full_disk_exits_4_and_leaves_nothing_partial(inputs, disk, command):
    src = str(inputs / "src.h5")
    failures = 0
    for leave in LEAVES:
        mnt = disk("8M" if command == "live-rerun" else "2M")
        fill(mnt, leave)
        env = {}
        if command == "replay":
            args = ["replay", src, "--rrd", str(mnt / "r.rrd")]
        elif command == "plot":
            args = ["plot", src, "--out", str(mnt / "figures")]
        elif command == "csv":
            args = ["export", src, "--csv", str(mnt / "x.csv")]
        elif command == "netcdf":
            args = ["export", src, "--netcdf", str(mnt / "x.nc")]
        elif command == "sweep":
            args = ["sweep", str(inputs / "sweep.toml"), "--out", str(mnt / "s.h5"), "--workers", "1", "--quiet"]
            env = {"NOCHECK": "1" if leave % 2 else ""}
        else:                    # the recording fills the disk while the run goes on elsewhere
            args = ["run", str(inputs / "long.toml"), "--out", str(mnt.parent / f"live{leave}.h5"), "--quiet",
                    "--rerun", str(mnt / "x.rrd")]
            # the start check off where rerun's writer can start (it never returns when its first
            # write fails, rerun-sdk 0.41): the recording then fills the disk mid-run
            env = {"LIVE_START_ROOM": "0"} if leave >= 300_000 else {}
        p = run_cli(*args, env=env)
        if assert_exit_4_or_done(p):
            failures += 1
            left = stray(mnt, [])
            if command == "sweep":
                assert left in ([], ["s.h5"]), left          # a results file holds whole points only
                if left:
                    assert run_cli("info", str(mnt / "s.h5")).returncode in (0, 2)
            else:
                assert left == [], left
        else:
            assert len(stray(mnt, [])) == 1
    assert failures >= 2


def test_a_reservation_that_fails_leaves_the_file_and_its_shadow_as_they_were(tmp_path, monkeypatch):
    """The transaction's first act is the reservation: a full disk there changes nothing."""
    f = shadowfile.ShadowedFile(str(tmp_path / "h.h5"))
    f.create(lambda h: h.create_dataset("x", data=np.arange(3.0), maxshape=(None,)))
    before = (tmp_path / "h.h5").read_bytes(), (tmp_path / "h.h5.shadow").read_bytes()

    def full(path, nbytes):
        raise OSError(errno.ENOSPC, "No space left on device", path)
    monkeypatch.setattr(shadowfile, "_reserve", full)

    def grow(h):
        h["x"].resize(4, axis=0)
    with pytest.raises(shadowfile.WriteError, match="no space left"):
        f.transaction(grow)
    assert ((tmp_path / "h.h5").read_bytes(), (tmp_path / "h.h5.shadow").read_bytes()) == before
    assert sorted(os.listdir(tmp_path)) == ["h.h5", "h.h5.shadow"]


def test_a_created_file_is_built_in_memory_and_reads_back_as_built(tmp_path):
    f = shadowfile.ShadowedFile(str(tmp_path / "h.h5"))
    f.create(lambda h: (h.create_dataset("x", data=np.arange(5.0), maxshape=(None,), chunks=True),
                        h.attrs.__setitem__("k", "v")))
    for name in ("h.h5", "h.h5.shadow"):
        with h5py.File(tmp_path / name, "r") as h:
            assert np.array_equal(h["x"][...], np.arange(5.0)) and h.attrs["k"] == "v"
    f.transaction(lambda h: (h["x"].resize(6, axis=0), h["x"].__setitem__(5, 5.0)))
    with h5py.File(tmp_path / "h.h5", "r") as h:
        assert np.array_equal(h["x"][...], np.arange(6.0))


def test_an_output_that_fails_midway_is_removed_and_named(tmp_path):
    path = tmp_path / "x.nc"

    def chunks():
        yield b"a" * 10
        raise OSError(errno.ENOSPC, "No space left on device")
    with pytest.raises(OSError) as info:
        outputs.write_bytes_whole(str(path), chunks())
    assert info.value.errno == errno.ENOSPC and info.value.filename == str(path)
    assert os.listdir(tmp_path) == []


def test_figures_of_a_failed_plot_are_removed_and_those_there_before_kept(tmp_path):
    d = tmp_path / "figs"
    d.mkdir()
    (d / "old.png").write_bytes(b"x")
    with pytest.raises(OSError), outputs.all_or_none(str(d)):
        (d / "new.png").write_bytes(b"y")
        raise OSError(errno.ENOSPC, "No space left on device")
    assert os.listdir(d) == ["old.png"]
    with pytest.raises(OSError), outputs.all_or_none(str(tmp_path / "made")):
        raise OSError(errno.ENOSPC, "No space left on device")
    assert not (tmp_path / "made").exists()


def test_a_no_room_failure_is_recognised_through_its_causes_and_its_cleanup_report_dropped(capsys):
    from propagate import cli
    from propagate.files.writefailure import WriteError, no_room
    try:
        try:
            raise OSError(errno.ENOSPC, "No space left on device")
        except OSError as inner:
            raise RuntimeError("HDF5 close failed") from inner
    except RuntimeError as exc:
        assert no_room(exc)
    assert not no_room(ValueError("bad"))
    assert no_room(OSError(errno.EDQUOT, "Disk quota exceeded")) and no_room(OSError(errno.EFBIG, "File too large"))
    # a WriteError carries the judgement of the place that saw the failure, whatever its text
    assert no_room(WriteError("only 10 bytes free beside h.h5", full=True))
    assert not no_room(WriteError("writing h.h5.shadow failed (Input/output error)", full=False))
    saved = sys.unraisablehook
    try:
        cli._quiet_unraisable()

        class Unraisable:
            exc_type, exc_value, exc_traceback, err_msg, object = OSError, OSError(28, "No space left"), None, "", None
        sys.unraisablehook(Unraisable)
    finally:
        sys.unraisablehook = saved
    assert "No space" not in capsys.readouterr().err


def _failing_storage() -> None:
    """Every transaction's write fails as a failing disk's would (EIO), with room to spare."""
    shadowfile._apply = lambda path, change, verify: "Input/output error (simulated)"


def test_a_write_that_fails_with_room_on_the_disk_says_so_instead_of_asking_for_space(inputs, tmp_path):
    out = tmp_path / "h.h5"
    p = forked_cli.run("run", str(inputs / "long.toml"), "--out", str(out), "--quiet", "--flush-steps", "4",
                       setup=_failing_storage)
    lines = p.stderr.strip().splitlines()
    assert p.returncode == 4 and len(lines) == 1, p.stderr
    assert "Input/output error" in lines[0] and "the disk was not full: check the storage and the file" in lines[0]
    assert "(free space, then" not in lines[0], lines[0]
    assert f"continue with: propagate run --resume {out}" in lines[0]
    again = forked_cli.run("run", "--resume", str(out), "--quiet")       # the storage mended: nothing lost
    assert again.returncode == 0, again.stderr
    ref = load(str(inputs / "src.h5"))
    hist = load(str(out))
    assert len(hist) == len(ref)
    for k in STEP_FIELDS:
        assert np.array_equal(hist.steps[k], ref.steps[k]), k
