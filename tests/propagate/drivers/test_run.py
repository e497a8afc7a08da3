"""Resuming a run: the stored scene and the stored rows must agree before a row is added (a scene
edited in the file after its rows were written would continue them with other parameters)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import h5py
import pytest

from propagate.drivers.run import simulate
from propagate.files.history import PROFILE_FIELDS
from propagate.scene import parse_scene
from tests.propagate.scenes import CCTS

RUNS = Path(__file__).resolve().parents[3] / "runs"


def _cut(path, keep: int) -> None:
    """Drop all but the first ``keep`` rows (a run interrupted there), as a kill would."""
    with h5py.File(path, "r+") as f:
        for d in f["steps"].values():
            d.resize((keep,))
        for k in PROFILE_FIELDS:
            f["profiles"][k].resize((keep, f["profiles"][k].shape[1]))
        f["profiles/step"].resize((keep,))
        ev = f["events"][...]
        f["events"].resize((int((ev["step"] < keep).sum()),))


def _edit_scene(path, old: str, new: str) -> None:
    with h5py.File(path, "r+") as f:
        text = f.attrs["scene"]
        assert old in text
        f.attrs["scene"] = text.replace(old, new)


def _resume(path):
    return subprocess.run([sys.executable, "-m", "propagate.cli", "run", "--resume", str(path), "--quiet"],
                          capture_output=True, text=True, check=False, timeout=300)


def _assert_edit_refused(path, old: str, new: str, needle: str) -> None:
    """Edit the stored scene; --resume must refuse in one line naming ``needle``, the file unchanged."""
    _edit_scene(path, old, new)
    before = path.read_bytes()
    p = _resume(path)
    assert p.returncode == 2, p.stderr
    assert needle in p.stderr and "nothing was changed" in p.stderr and len(p.stderr.strip().splitlines()) == 1
    assert path.read_bytes() == before


QUASI_STATIC = CCTS.replace("stop = 0.02\nsteps = 21", "stop = 0.02\nsteps = 61")


@pytest.mark.parametrize("old,new,needle", [
    ("sigma_crit = 0.003", "sigma_crit = 0.0031", "critical_load"),
    ("gamma0 = 0.1", "gamma0 = 0.11", "critical_load"),
    ("nu = 0.33", "nu = 0.3", "critical_load"),
    ("profile_points = 21", "profile_points = 25", "output.profile_points"),
    ("da = 0.01", "da = 0.02", "a0 + advances da"),
])
def test_a_quasi_static_history_whose_scene_was_edited_is_not_resumed(tmp_path, old, new, needle):
    path = tmp_path / "h.h5"
    simulate(parse_scene(QUASI_STATIC), out=str(path))
    _cut(path, 38)                            # the tips have grown since row 33: da shows in the rows
    _assert_edit_refused(path, old, new, needle)


def test_an_unedited_history_still_resumes_to_the_uninterrupted_run(tmp_path):
    from propagate.files.history import load
    from tests.propagate.files.test_history import _assert_same
    path = tmp_path / "h.h5"
    full = simulate(parse_scene(QUASI_STATIC), out=str(path))
    _cut(path, 5)
    assert _resume(path).returncode == 0
    _assert_same(load(str(path)), full)


@pytest.mark.parametrize("old,new,needle", [
    ("outputs = 201", "outputs = 101", "output times"),
    ("mobility = 10.0", "mobility = 12.0", "dissipation_rate"),
    ("density = 1.0", "density = 1.5", "speed_ratio"),
    ("gamma0 = 0.1", "gamma0 = 0.12", "critical_load"),
])
def test_a_dynamic_history_whose_scene_was_edited_is_not_resumed(tmp_path, old, new, needle):
    path = tmp_path / "d.h5"
    simulate(parse_scene((RUNS / "nano_dynamic.toml").read_text()), out=str(path))
    _cut(path, 120)                           # the tip moves at row 119: speed and dissipation > 0
    _assert_edit_refused(path, old, new, needle)


@pytest.mark.parametrize("mode", ["quasi-static", "dynamic"])
def test_a_nan_in_the_criterion_stops_the_run_with_an_inaccurate_event(tmp_path, monkeypatch, mode):
    # NaN compares false with every tolerance: it must not pass the check "estimate > tol" unseen
    from propagate.physics import criteria
    text = QUASI_STATIC if mode == "quasi-static" else (RUNS / "nano_dynamic.toml").read_text()
    real = criteria.Criterion.relative_error

    def nan_beyond(self, ts, sigma):
        return float("nan") if ts.a > (1.02 if mode == "quasi-static" else 1.0001) else real(self, ts, sigma)
    monkeypatch.setattr(criteria.Criterion, "relative_error", nan_beyond)
    monkeypatch.setattr(criteria.CriticalTipStress, "relative_error", nan_beyond)
    hist = simulate(parse_scene(text.replace('on_inadmissible = "stop"', "")))
    last = hist.events[-1]
    assert last.kind == "inaccurate" and "not a number" in last.message, [e.kind for e in hist.events]
    assert hist.stopped_by_admissibility and hist.steps["ended"][-1] == 1


def test_the_dynamic_dissipation_is_the_5_10_dissipation_and_never_decreases():
    # the massive tip of nano_dynamic decelerates after the load peak: (released - surface) / 2 fell
    # there by up to 5e-7; the (5.10) dissipation int D dt cannot
    import numpy as np
    h = simulate(parse_scene((RUNS / "nano_dynamic.toml").read_text()))
    s = h.steps
    assert np.array_equal(s["dissipation_total"], 0.5 * s["dissipated"])
    assert np.all(np.diff(s["dissipation_total"]) >= 0.0) and np.all(s["dissipation"] >= 0.0)
    beyond = 0.5 * (s["released"] - s["surface_energy"])
    assert np.any(np.diff(beyond) < 0.0)           # what the column held before: not a dissipation
    assert np.allclose(np.diff(s["dissipation_total"]), s["dissipation"][1:], rtol=1e-12, atol=1e-18)


def test_a_dynamic_history_of_format_3_is_read_but_not_continued(tmp_path):
    from propagate.files.history import load
    path = tmp_path / "d.h5"
    simulate(parse_scene((RUNS / "nano_dynamic.toml").read_text()), out=str(path))
    _cut(path, 50)
    with h5py.File(path, "r+") as f:
        f.attrs["format_version"] = 3
    assert len(load(str(path))) == 50
    before = path.read_bytes()
    p = _resume(path)
    assert p.returncode == 2 and "format_version 3" in p.stderr and len(p.stderr.strip().splitlines()) == 1
    assert path.read_bytes() == before
