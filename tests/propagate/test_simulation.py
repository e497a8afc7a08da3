"""propagate.Simulation (issue 30, item 1): one object from a scene, a file or a dict, the same
run as the command line's, its figures as matplotlib objects, short reprs and out= rules."""

import tomllib

import numpy as np
import pytest

import propagate
from propagate import Simulation
from propagate.drivers.run import simulate
from propagate.files.history import STEP_FIELDS, load
from propagate.scene import parse_scene
from tests.propagate.scenes import GRIFFITH


def test_a_dict_with_numpy_numbers_gives_the_scene_of_the_same_plain_numbers():
    plain = tomllib.loads(GRIFFITH)
    mixed = tomllib.loads(GRIFFITH)
    mixed["material"]["E"] = np.float64(2.0)
    mixed["crack"]["a0"] = np.float32(1.0)
    mixed["load"]["steps"] = np.int64(41)
    a, b = Simulation(plain).scene, Simulation(mixed).scene
    assert (a.E, a.a0, len(a.loads)) == (b.E, b.a0, len(b.loads)) == (2.0, 1.0, 41)


def test_run_gives_the_history_of_simulate_bit_for_bit_and_keeps_it():
    sim = Simulation(parse_scene(GRIFFITH))
    with pytest.raises(RuntimeError, match=r"run\(\)"):
        _ = sim.history
    hist = sim.run()
    ref = simulate(parse_scene(GRIFFITH))
    assert sim.history is hist
    for k in STEP_FIELDS:
        assert np.array_equal(hist.steps[k], ref.steps[k]), k


def test_changes_at_construction_are_the_scenes_replace():
    sim = Simulation(parse_scene(GRIFFITH), criterion={"gamma_s": 0.02})
    assert sim.scene.gamma_s == 0.02


def test_plot_returns_the_figures_propagate_plot_writes(tmp_path):
    from matplotlib.figure import Figure

    from propagate.views.plots import plot_history
    sim = Simulation(parse_scene(GRIFFITH))
    sim.run()
    figures = sim.plot()
    files = plot_history(sim.history, str(tmp_path))
    assert sorted(figures) == sorted(p.rsplit("/", 1)[1][:-4] for p in files)
    assert isinstance(sim.plot("r_curve"), Figure)
    with pytest.raises(ValueError, match="kind must be one of"):
        sim.plot("nonsense")


def test_out_follows_the_command_lines_rules_and_names_force_true(tmp_path):
    sim = Simulation(parse_scene(GRIFFITH))
    with pytest.raises(ValueError, match=r"must end in \.h5"):
        sim.run(out=tmp_path / "x.nc")
    assert not (tmp_path / "x.nc").exists()
    sim.run(out=tmp_path / "h.h5")
    assert len(load(str(tmp_path / "h.h5"))) == len(sim.history)
    with pytest.raises(ValueError, match=r"force=True"):
        sim.run(out=tmp_path / "h.h5")
    with pytest.raises(ValueError, match=r"force=True"):
        propagate.simulate(parse_scene(GRIFFITH), out=str(tmp_path / "h.h5"))
    sim.run(out=tmp_path / "h.h5", force=True)


def test_reprs_are_one_short_line():
    sim = Simulation(parse_scene(GRIFFITH))
    assert "not run" in repr(sim)
    sim.run()
    for obj in (sim, sim.scene, sim.history):
        text = repr(obj)
        assert "\n" not in text and len(text) < 200, text
    assert "initiation" in repr(sim.history) and "steps" in repr(sim.history)
