"""The journal of a history being written (issue 29, item 1; propagate/files/journal.py): records
read back as written, a torn or damaged tail is dropped, another run's journal is never read as
this one's, a fold cut short between its commit and the journal's removal reads and resumes right,
and a journal that does not match its file, or a planted link, is refused in one line."""

import os
import shutil

import numpy as np
import pytest

from propagate.drivers.run import simulate
from propagate.files import journal
from propagate.files.history import _batch, load
from propagate.scene import parse_scene
from tests.propagate import forked_cli
from tests.propagate.scenes import CCTS


def cli(*args):
    return forked_cli.run(*args)


def batch(n0: int, rows: int, tips: int = 0) -> dict:
    rng = np.random.default_rng(n0)
    rows_ = [{"step": n0 + i, "load": float(rng.random()), "ended": 0, "tip_active": np.ones(max(tips, 1), np.int8)}
             for i in range(rows)]
    profiles = [{"opening": rng.random((2, 5)), "stress_ahead": rng.random(3)} for _ in range(rows)]

    class Ev:
        def __init__(self, step):
            self.step, self.kind, self.half_length, self.load, self.message, self.time = (
                step, "initiation", 1.5, 0.25, "crit\u00e8re met", float("nan"))
    return _batch(rows_, profiles, [Ev(n0)])


def test_records_read_back_as_written_and_a_torn_or_damaged_tail_is_dropped():
    data = b"".join(journal.encode(n0, batch(n0, 4), wall=0.5 * n0, journal_id="A") for n0 in (0, 4, 8))
    got = journal.decode(data, "A")
    assert [g[0] for g in got] == [0, 4, 8]
    _, b, events, wall = got[1]
    ref = batch(4, 4)
    for k, v in ref["steps"].items():
        assert np.array_equal(b["steps"][k], v) and b["steps"][k].dtype == v.dtype
    for k, v in ref["profiles"].items():
        assert np.array_equal(b["profiles"][k], v)
    assert events[0][0] == 4 and events[0][4] == "crit\u00e8re met" and np.isnan(events[0][5]) and wall == 2.0
    one = len(journal.encode(0, batch(0, 4), 0.0, "A"))
    for cut in range(0, len(data), 97):               # a kill inside any record keeps the whole ones before it
        assert len(journal.decode(data[:cut], "A")) == cut // one
    damaged = bytearray(data)
    damaged[one + 60] ^= 0xFF                          # a flipped byte in the second record
    assert [g[0] for g in journal.decode(bytes(damaged), "A")] == [0]
    assert journal.decode(data, "B") == []             # another run's journal


def _journal_only_copy(tmp, scene, name: str):
    """Write ``scene`` with batches of 3 and keep the journal: the writer is not closed (as after a
    kill), so the file holds the rows of the folds and the journal the rest."""
    from propagate.files import history
    out = str(tmp / name)
    original = history.HDF5Writer.close
    history.HDF5Writer.close = lambda self: (self.flush(), self._journal.close(), self.file.close(),
                                             getattr(self, "_lock", None) and self._lock.release())
    try:
        simulate(scene.replace({"output.flush_steps": 3, "output.flush_seconds": 1e9}), out=out)
    finally:
        history.HDF5Writer.close = original
    return out


def test_readers_take_the_journals_rows_and_resume_folds_them(tmp_path):
    scene = parse_scene(CCTS)
    ref = simulate(scene)
    out = _journal_only_copy(tmp_path, scene, "h.h5")
    assert os.path.exists(out + ".journal")
    import h5py
    with h5py.File(out, "r") as f:                     # plain h5py: the folded rows only
        in_file = f["steps/step"].shape[0]
    hist = load(out)
    assert in_file < len(hist) == len(ref) and hist.file_rows == in_file
    for k in ("load", "half_length", "advances", "ended"):
        assert np.array_equal(hist.steps[k], ref.steps[k]), k
    assert [e.as_dict() for e in hist.events] == [e.as_dict() for e in ref.events]
    # a fold cut short after its commit, before the journal was removed: the records it holds are
    # in the file already, and are not read twice
    folded = str(tmp_path / "f.h5")
    shutil.copy(out, folded)
    shutil.copy(out + ".journal", folded + ".journal")
    p = cli("run", "--resume", folded, "--quiet")
    assert p.returncode == 0, p.stderr
    assert not os.path.exists(folded + ".journal")
    shutil.copy(out + ".journal", folded + ".journal")    # the journal of the folded rows, left over
    again = load(folded)
    assert len(again) == len(ref)
    for k in ("load", "half_length"):
        assert np.array_equal(again.steps[k], ref.steps[k]), k


def test_another_runs_journal_is_ignored_and_removed_by_a_new_run(tmp_path):
    scene = parse_scene(CCTS)
    first = _journal_only_copy(tmp_path, scene, "a.h5")
    out = str(tmp_path / "b.h5")
    short, shorter = scene.replace({"load.steps": 5}), scene.replace({"load.steps": 4})
    simulate(short, out=out)
    shutil.copy(first + ".journal", out + ".journal")   # a journal of another run, under this name
    assert len(load(out)) == len(simulate(short))
    simulate(shorter, out=out, force=True)
    assert not os.path.exists(out + ".journal") and len(load(out)) == len(simulate(shorter))


@pytest.mark.parametrize("how", ["missing column", "other profile width", "other type"])
def test_a_journal_that_does_not_match_its_file_is_refused_in_one_line(tmp_path, how):
    scene = parse_scene(CCTS)
    out = _journal_only_copy(tmp_path, scene, "h.h5")
    hist = load(out)
    records = journal.read(out, hist.meta["journal_id"])
    n0, b, _, wall = records[0]
    if how == "missing column":
        del b["steps"]["load"]
    elif how == "other profile width":
        b["profiles"]["opening"] = b["profiles"]["opening"][:, :-1].copy()
    else:
        b["steps"]["load"] = b["steps"]["load"].astype(np.int64)
    b["events"] = None
    with open(out + ".journal", "wb") as fh:
        fh.write(journal.encode(n0, b, wall, hist.meta["journal_id"]))
    p = cli("info", out)
    assert p.returncode == 2 and "journal" in p.stderr and len(p.stderr.strip().splitlines()) == 1, p.stderr


def test_a_link_planted_as_the_journal_is_refused_and_its_target_untouched(tmp_path):
    target = tmp_path / "precious.txt"
    target.write_text("keep")
    out = tmp_path / "h.h5"
    os.symlink(target, str(out) + ".journal")
    scene = tmp_path / "s.toml"
    scene.write_text(CCTS)
    p = cli("run", str(scene), "--out", str(out), "--quiet")
    assert p.returncode == 2 and "journal" in p.stderr and len(p.stderr.strip().splitlines()) == 1, p.stderr
    assert target.read_text() == "keep"
