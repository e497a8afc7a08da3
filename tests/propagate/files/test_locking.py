"""The writer lock and the files beside a history: one holder at a time, whatever the order of
opens, locks and releases in three processes; nothing written through a planted link."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

from propagate.files.locking import FileLocked, WriterLock
from propagate.files.shadowfile import ShadowedFile
from propagate.files.sidefiles import SideFileError
from tests.propagate import forked_cli

ROLE = r'''
import fcntl, os, sys, time
from pathlib import Path
from propagate.files.locking import FileLocked, WriterLock
role, path, sync = sys.argv[1], sys.argv[2], Path(sys.argv[3])

def mark(name):
    (sync / name).write_text("")

def wait(name):
    while not (sync / name).exists():
        time.sleep(0.005)

if role == "B":
    real = fcntl.flock
    def paused(fd, op):                  # B has opened NAME.lock: it waits here, before flock
        fcntl.flock = real
        mark("B-opened")
        wait("B-go")
        return real(fd, op)
    fcntl.flock = paused
lock = WriterLock(path)
try:
    lock.acquire()
    print("held", flush=True)
except FileLocked:
    print("refused", flush=True)
    sys.exit(0)
if role == "A":
    mark("A-held")
    wait("A-release")
    lock.release()
    mark("A-released")
else:
    mark(role + "-result")
    wait("done")
'''


def _start(role: str, path: Path, sync: Path) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-c", ROLE, role, str(path), str(sync)], stdout=subprocess.PIPE,
                            text=True)


def _wait(sync: Path, name: str, timeout: float = 20.0) -> None:
    end = time.monotonic() + timeout
    while not (sync / name).exists():
        assert time.monotonic() < end, f"{name} never came"
        time.sleep(0.005)


def test_three_processes_never_hold_the_lock_at_once(tmp_path):
    # A holds; B opens NAME.lock and pauses before flock; A releases (removing NAME.lock); C takes a
    # new NAME.lock; then B locks the removed inode.  Only one of B and C may go on as the holder.
    path, sync = tmp_path / "run.h5", tmp_path / "sync"
    sync.mkdir()
    a = _start("A", path, sync)
    _wait(sync, "A-held")
    b = _start("B", path, sync)
    _wait(sync, "B-opened")
    (sync / "A-release").write_text("")
    _wait(sync, "A-released")
    c = _start("C", path, sync)
    assert c.stdout.readline().strip() == "held"
    (sync / "B-go").write_text("")
    b_says = b.stdout.readline().strip()
    (sync / "done").write_text("")
    for p in (a, b, c):
        p.wait(timeout=20)
    assert a.returncode == b.returncode == c.returncode == 0
    assert b_says == "refused", "B and C both held the lock"


def test_a_released_lock_is_taken_again_and_refuses_a_second_writer(tmp_path):
    path = str(tmp_path / "run.h5")
    with WriterLock(path), pytest.raises(FileLocked, match="being written by process"):
        WriterLock(path).acquire()
    assert not os.path.exists(path + ".lock")
    with WriterLock(path) as again:
        assert again.held


def test_a_symlinked_lock_file_is_refused_and_its_target_untouched(tmp_path):
    target = tmp_path / "chapter1.tex"
    target.write_text("my thesis")
    path = tmp_path / "run.h5"
    os.symlink(target, str(path) + ".lock")
    with pytest.raises(SideFileError, match="symbolic link"):
        WriterLock(str(path)).acquire()
    assert target.read_text() == "my thesis"


def test_a_dangling_symlinked_shadow_is_refused_and_nothing_is_created_at_its_target(tmp_path):
    target = tmp_path / "elsewhere" / "x.h5"
    path = tmp_path / "run.h5"
    os.symlink(target, str(path) + ".shadow")
    with pytest.raises(SideFileError, match="symbolic link"):
        ShadowedFile(str(path)).create(lambda f: None)
    assert not target.exists() and not target.parent.exists()
    assert not path.exists()


def test_a_fifo_beside_the_history_is_refused(tmp_path):
    path = tmp_path / "run.h5"
    os.mkfifo(str(path) + ".prev")
    with pytest.raises(SideFileError, match="not a regular file"):
        ShadowedFile(str(path)).create(lambda f: None)


def cli(*args, timeout=300):
    return forked_cli.run(*args, timeout=timeout)


def test_rerun_output_is_not_replaced_without_force(tmp_path):
    from tests.propagate.scenes import CCTS
    scene = tmp_path / "s.toml"
    scene.write_text(CCTS)
    rrd = tmp_path / "old.rrd"
    rrd.write_bytes(b"a recording to keep")
    p = cli("run", str(scene), "--out", str(tmp_path / "h.h5"), "--rerun", str(rrd), "--quiet")
    assert p.returncode == 2, p.stderr
    assert "--rerun" in p.stderr and "--force" in p.stderr and len(p.stderr.strip().splitlines()) == 1
    assert rrd.read_bytes() == b"a recording to keep" and not (tmp_path / "h.h5").exists()


def test_a_planted_lock_link_ends_the_run_with_exit_2_and_one_line(tmp_path):
    from tests.propagate.scenes import CCTS
    scene = tmp_path / "s.toml"
    scene.write_text(CCTS)
    target = tmp_path / "mine.txt"
    target.write_text("keep")
    out = tmp_path / "h.h5"
    os.symlink(target, str(out) + ".lock")
    p = cli("run", str(scene), "--out", str(out), "--quiet")
    assert p.returncode == 2, p.stderr
    assert "symbolic link" in p.stderr and len(p.stderr.strip().splitlines()) == 1
    assert target.read_text() == "keep" and not out.exists()


@pytest.mark.slow
def test_resumes_started_around_the_end_of_a_live_run_corrupt_no_history(tmp_path):
    # a resume that reads the file before it holds the lock continues from a state the live run
    # has moved past: duplicated rows and events.  20 resumes started at spread-out moments of a
    # live run's life: each is refused, or continues the finished file; every file is the reference
    # (the deterministic check of the order is test_a_resume_reads_the_history_only_while_it_holds_the_lock)
    import random

    from propagate.drivers.run import simulate
    from propagate.files.history import load
    from propagate.scene import parse_scene
    from tests.propagate.files.test_history import _assert_same
    from tests.propagate.scenes import CCTS
    scene = tmp_path / "s.toml"
    scene.write_text(CCTS)
    ref = simulate(parse_scene(CCTS))
    t0 = time.monotonic()
    first = cli("run", str(scene), "--out", str(tmp_path / "timing.h5"), "--quiet", "--flush-steps", "1")
    duration = time.monotonic() - t0
    assert first.returncode == 0, first.stderr
    rng = random.Random(25)
    outcomes = []
    for i in range(20):
        out = tmp_path / f"r{i}.h5"
        run = forked_cli.start("run", str(scene), "--out", str(out), "--quiet", "--flush-steps", "1")
        time.sleep(rng.uniform(0.0, duration))
        again = cli("run", "--resume", str(out), "--quiet")
        done = run.wait(timeout=300)
        assert done.returncode == 0, done.stderr
        assert again.returncode in (0, 2), again.stderr
        outcomes.append(again.returncode)
        _assert_same(load(str(out)), ref)
        assert not os.path.exists(str(out) + ".lock")
    assert len(outcomes) == 20


def test_a_resume_reads_the_history_only_while_it_holds_the_lock(tmp_path, monkeypatch):
    # the order that makes a resume racing a finishing run safe: lock first, read under it.  The
    # read is watched from a second open file of NAME.lock, whose flock must then be refused
    import fcntl

    from propagate.drivers import run
    from propagate.files.history import load
    from propagate.scene import parse_scene
    from tests.propagate.scenes import CCTS
    out = str(tmp_path / "h.h5")
    run.simulate(parse_scene(CCTS), out=out)
    held_at_read = []

    def watched(path):
        fd = os.open(path + ".lock", os.O_RDWR | os.O_CREAT)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            held_at_read.append(False)
            fcntl.flock(fd, fcntl.LOCK_UN)
        except BlockingIOError:
            held_at_read.append(True)
        finally:
            os.close(fd)
        return load(path)
    monkeypatch.setattr(run, "load", watched)
    run.resume(out)
    assert held_at_read and all(held_at_read), held_at_read
