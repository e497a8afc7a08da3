"""A file whose metadata crashes or hangs the HDF5 library gets one line and exit 2, and the
process that asked lives on (propagate/files/probe.py).

The damaged file is found, not stored: a byte of an attribute message is flipped, and plain
h5py in a forked child of the test (the oracle, which knows nothing of the probe) says whether
reading the attributes dies by a signal.  Which byte does so is HDF5's own business, so the
search looks at every byte of the first attribute message, and the test is skipped if the
installed HDF5 survives them all."""

from __future__ import annotations

import faulthandler
import os
import pathlib
import signal
import time

import h5py
import numpy as np
import pytest

from propagate.cli import main
from propagate.files import probe


def _dies_reading_attributes(path: pathlib.Path, seconds: float = 2.0) -> bool:
    """Whether plain h5py, reading the root attributes in a forked child, dies by a signal."""
    pid = os.fork()
    if pid == 0:
        try:
            faulthandler.disable()
            os.dup2(os.open(os.devnull, os.O_WRONLY), 2)
            with h5py.File(path, "r") as f:
                dict(f.attrs)
        finally:
            os._exit(0)
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        done, status = os.waitpid(pid, os.WNOHANG)
        if done:
            return os.WIFSIGNALED(status)
        time.sleep(0.002)
    os.kill(pid, signal.SIGKILL)
    os.waitpid(pid, 0)
    return False                                  # a hang: not what this search looks for


@pytest.fixture(scope="module")
def crashing(tmp_path_factory) -> pathlib.Path:
    """A small HDF5 file with a history's root attributes, one byte flipped so that HDF5 crashes."""
    d = tmp_path_factory.mktemp("probe")
    sound = d / "sound.h5"
    with h5py.File(sound, "w") as f:
        f.attrs["format"] = "propagate-history"
        f.attrs["format_version"] = 5
        f.attrs["scene"] = "[crack]\n"
        f.create_group("steps").create_dataset("step", data=np.arange(8), maxshape=(None,), chunks=(256,))
    data = bytearray(sound.read_bytes())
    start = data.find(b"format")
    for offset in range(start - 16, start + 48):
        flipped = bytearray(data)
        flipped[offset] ^= 0xFF
        path = d / f"flip{offset}.h5"
        path.write_bytes(bytes(flipped))
        if _dies_reading_attributes(path):
            return path
        path.unlink()
    pytest.skip("the installed HDF5 survives every flipped byte of the attribute message")


@pytest.mark.parametrize("command", [["info"], ["info", "--json"], ["export", "--csv"], ["run", "--resume"],
                                     ["plot"]])
def test_a_file_that_crashes_hdf5_gets_one_line_and_exit_2_and_this_process_lives(crashing, tmp_path, capsys,
                                                                                 command):
    before = crashing.read_bytes()
    args = [command[0], *(["--resume"] if command[0] == "run" else []), str(crashing),
            *[c for c in command[1:] if c != "--resume"]]
    if command[0] == "export":
        args.append(str(tmp_path / "out.csv"))
    if command[0] == "plot":
        args += ["--out", str(tmp_path / "plots")]
    code = main(args)
    err = capsys.readouterr().err
    assert code == 2, err
    assert len(err.strip().splitlines()) == 1 and "crashed (SIGSEGV)" in err and "damaged" in err, err
    assert crashing.read_bytes() == before
    assert not (tmp_path / "out.csv").exists() and not (tmp_path / "plots").exists()


def test_a_walk_that_dies_or_never_ends_is_a_damaged_file_and_a_sound_one_passes(tmp_path, monkeypatch):
    path = tmp_path / "h.h5"
    with h5py.File(path, "w") as f:
        f.attrs["a"] = 1
    probe.check_hdf5_survives(str(path))                  # the sound file: no error
    monkeypatch.setattr(probe, "_VERDICTS", {})
    monkeypatch.setattr(probe, "_walk", lambda p: os.kill(os.getpid(), signal.SIGABRT))
    with pytest.raises(OSError, match="crashed \\(SIGABRT\\)"):
        probe.check_hdf5_survives(str(path))
    monkeypatch.setattr(probe, "_VERDICTS", {})
    monkeypatch.setattr(probe, "_walk", lambda p: time.sleep(30))
    t0 = time.monotonic()
    with pytest.raises(OSError, match="did not end .* in 0.5 s"):
        probe.check_hdf5_survives(str(path), seconds=0.5)
    assert time.monotonic() - t0 < 5                  # the hung child was stopped, not waited for
    monkeypatch.setattr(probe, "_VERDICTS", {})
    monkeypatch.setattr(probe, "_walk", lambda p: 1 / 0)
    probe.check_hdf5_survives(str(path))                  # an exception is the caller's read's to meet


def test_a_file_is_walked_once_until_it_changes(tmp_path, monkeypatch):
    path = tmp_path / "h.h5"
    with h5py.File(path, "w") as f:
        f.attrs["a"] = 1
    walks = []
    monkeypatch.setattr(probe, "_VERDICTS", {})
    monkeypatch.setattr(probe, "_probe", lambda p, s: walks.append(p))
    for _ in range(3):
        probe.check_hdf5_survives(str(path))
    assert len(walks) == 1
    with h5py.File(path, "a") as f:
        f.attrs["b"] = np.arange(100)
    probe.check_hdf5_survives(str(path))
    assert len(walks) == 2


def test_a_process_that_ran_numbas_parallel_loops_still_probes_a_sound_file_as_sound(tmp_path, monkeypatch):
    # GNU OpenMP terminates a forked child that runs parallel work after its parent did (the
    # command-line field does): the probe's child runs none, so its verdict stays the file's
    from numba import njit, prange

    @njit(parallel=True)
    def total(x):
        s = 0.0
        for i in prange(x.size):
            s += x[i]
        return s
    assert total(np.ones(10_000)) == 10_000.0
    path = tmp_path / "h.h5"
    with h5py.File(path, "w") as f:
        f.attrs["format"] = "propagate-history"
        f.create_dataset("x", data=np.arange(300.0), chunks=(256,), maxshape=(None,))
    monkeypatch.setattr(probe, "_VERDICTS", {})
    probe.check_hdf5_survives(str(path))
    assert list(probe._VERDICTS.values()) == [None]


def test_a_history_this_process_wrote_is_read_back_unprobed_and_probed_once_another_changed_it(tmp_path,
                                                                                                monkeypatch):
    """simulate(out=...) reads its own file back: written here through h5py and read back by the
    transaction, it is vouched for (probe.vouch) and not walked; once another writer touched it,
    it is probed again."""
    from propagate.drivers.run import simulate
    from propagate.files.history import load
    from propagate.scene import parse_scene
    from tests.propagate.scenes import CCTS
    walks = []
    monkeypatch.setattr(probe, "_VERDICTS", {})
    monkeypatch.setattr(probe, "_probe", lambda p, s: walks.append(p))
    out = tmp_path / "h.h5"
    hist = simulate(parse_scene(CCTS), out=str(out))
    assert walks == [] and len(hist) > 1
    with h5py.File(out, "a") as f:
        f.attrs["note"] = "touched by another writer"
    load(str(out))
    assert walks == [str(out)]
