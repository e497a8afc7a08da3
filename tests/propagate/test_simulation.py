"""propagate.Simulation (issue 30, item 1): one object from a scene, a file or a dict, the same
run as the command line's, its figures as matplotlib objects, short reprs and out= rules."""

import tomllib
from pathlib import Path

import numpy as np
import pytest

import propagate
from propagate import Simulation
from propagate.drivers.run import simulate
from propagate.files.history import STEP_FIELDS, load
from propagate.scene import parse_scene
from tests.propagate.scenes import GRIFFITH

ROOT = Path(__file__).resolve().parents[2]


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


def test_field_of_a_step_is_the_static_solutions_field_in_the_scenes_units():
    """Simulation.field(step): the grid Dataset of ``propagate field``; at a point off the crack its
    sigma22 is Solution.field's, scaled by E, at the point scaled by the step's half-length."""
    from quasistatic import solve
    from quasistatic.loads import Patch
    sim = Simulation(str(ROOT / "runs" / "patch_constant.toml"), load={"steps": 7, "stop": 0.06})
    hist = sim.run()
    ds = sim.field(step=-1, points=40)
    row = len(hist) - 1
    a, load = float(hist.steps["half_length"][row]), float(hist.steps["load"][row])
    assert ds.attrs["step"] == row and ds.sigma22.dims == ("y", "x")
    x, y = float(ds.x[5]), float(ds.y[-3])
    sol = solve("constant", nu=0.25, sigma=load, gamma0=0.05 / a, load=Patch(extent=0.8 / a), tol=1e-8)
    want = sol.field(np.array(x / a), np.array(y / a), estimate=False).sigma[1, 1] * sim.scene.E
    assert float(ds.sigma22.sel(x=x, y=y)) == pytest.approx(float(want), rel=1e-6)
    with pytest.raises(IndexError, match="step"):
        sim.field(step=len(hist))


def test_field_of_a_rows_step_is_the_rows_own_solution_repeating_with_the_period():
    """A periodic row (runs/row_strip.toml, W = 4 nm): Simulation.field goes through the stored tips
    to the row's solve (Q12); its sigma22 at a point is that solve's, and one period along, the same."""
    from quasistatic.collinear import solve_collinear
    sim = Simulation(str(ROOT / "runs" / "row_strip.toml"), load={"steps": 3})
    hist = sim.run()
    ds = sim.field(step=1, extent=3.0, points=40)
    cell = solve_collinear("constant", centres=[0.0], half_lengths=[1.0], period=4.0, nu=0.33,
                           sigma=float(hist.steps["load"][1]), gamma0=0.1, tol=1e-8)
    x, y = float(ds.x[4]), float(ds.y[-5])
    here, there = cell.field(np.array([x, x + 4.0]), np.array([y, y]), estimate=False).sigma[..., 1, 1]
    assert float(ds.sigma22.sel(x=x, y=y)) == pytest.approx(float(here), rel=1e-7)
    assert there == pytest.approx(here, rel=1e-12)
