"""Figures fit for a paper (issue 30): units on the axes (scaled ones as '/ E'), no label printed
over another, no flat panel with a warning, and LEFM's R-curve drawn under a surface model's."""

import math
import warnings
from pathlib import Path

import numpy as np
import pytest

from propagate.drivers.run import simulate
from propagate.scene import load_scene
from propagate.views.plots import _label, history_figures

ROOT = Path(__file__).resolve().parents[3]


@pytest.mark.parametrize("kind, scaled, physical", [
    ("stress", "q / E", "q [GPa]"), ("length", "q [nm]", "q [nm]"), ("energy/area", "q / (E nm)", "q [GPa nm]"),
    ("energy/thickness", "q / (E nm^2)", "q [GPa nm^2]"), ("1", "q", "q"), ("time", "q", "q [ps]")])
def test_axis_labels_name_the_unit_and_scaled_stresses_as_over_e(kind, scaled, physical):
    assert _label("q", kind, {"stress": "1", "length": "nm", "time": "1"}) == scaled
    assert _label("q", kind, {"stress": "GPa", "length": "nm", "time": "ps"}) == physical


@pytest.fixture(scope="module")
def energy_run():
    scene = load_scene(str(ROOT / "runs" / "nano_energy.toml")).replace({"numerics.tip_states": "interpolated"})
    return scene, simulate(scene)


def test_coinciding_events_get_one_label_and_no_figure_warns(energy_run):
    scene, hist = energy_run
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        figs = history_figures(hist, gamma1=scene.gamma1, title=scene.name)
    ax = figs["r_curve"].axes[0]
    texts = [t.get_text() for t in ax.texts]
    places = {}
    for ev in hist.events:
        if ev.kind in ("initiation", "unstable_growth", "arrest", "max_half_length", "restart"):
            places.setdefault(ev.half_length, set()).add(ev.kind)
    assert len(texts) == len(places)
    assert any(" + " in t for t in texts) == any(len(k) > 1 for k in places.values())
    # the constant model's second profile panel: gamma0 u2,11 in stress units, not a flat zero
    prof = figs["profiles"].axes[1]
    assert "gamma0 u2,11" in prof.get_ylabel() and prof.get_ylabel().endswith("/ E")
    assert any(np.nanmax(np.abs(line.get_ydata())) > 0 for line in prof.lines)


def test_the_r_curve_carries_lefms_closed_form_critical_load(energy_run):
    scene, hist = energy_run
    ax = history_figures(hist, title=scene.name)["r_curve"].axes[0]
    (line,) = [ln for ln in ax.lines if ln.get_label().startswith("LEFM")]
    a, f = line.get_data()
    want = np.sqrt(2.0 * scene.resistance * scene.E / ((1.0 - scene.nu**2) * math.pi * a))
    assert np.allclose(f, want, rtol=1e-13)


def test_a_dynamic_r_curve_carries_the_quasi_static_path_and_lefms_closed_form():
    """runs/nano_dynamic.toml (constant tension, dynamic): the static critical load is the
    quasi-static path, and LEFM's critical load at the same resistance is Griffith's closed form,
    below the tensioned crack's at every length it grew to (tension shields under the far field)."""
    scene = load_scene(str(ROOT / "runs" / "nano_dynamic.toml"))
    hist = simulate(scene)
    ax = history_figures(hist, title=scene.name)["r_curve"].axes[0]
    (qs,) = [ln for ln in ax.lines if "quasi-static path" in ln.get_label()]
    (lefm,) = [ln for ln in ax.lines if ln.get_label().startswith("LEFM")]
    a, f = lefm.get_data()
    assert np.allclose(f, np.sqrt(2.0 * scene.resistance * scene.E / ((1.0 - scene.nu**2) * math.pi * a)), rtol=1e-13)
    assert np.array_equal(qs.get_ydata(), hist.steps["critical_load"])
    assert np.all(f[hist.steps["half_length"] > scene.a0] < qs.get_ydata()[hist.steps["half_length"] > scene.a0])


def test_plot_help_lists_every_figure_plot_history_may_write(capsys):
    from propagate.cli import main
    from propagate.views.plots import HISTORY_FIGURES
    with pytest.raises(SystemExit):
        main(["plot", "--help"])
    text = capsys.readouterr().out
    assert all(name in text for name in HISTORY_FIGURES)


def test_the_time_figure_of_a_freund_run_carries_the_closed_form_through_the_runs_last_point():
    """Freund's t(a) (a massless LEFM tip, 1 - v/c_R, a held load) drawn on time.png ends on the
    run's last output, to rounding (the run matches it to 5e-16, tests/propagate/drivers/test_dynamics.py);
    the dissipation figure shows the radiated energy beside the (zero) dissipated."""
    from propagate import Simulation
    sim = Simulation(str(ROOT / "runs" / "glass_freund.toml"))
    hist = sim.run()
    ax = sim.plot("time").axes[0]
    (line,) = [ln for ln in ax.lines if ln.get_label().startswith("Freund")]
    t, a = line.get_data()                                  # time on the abscissa
    assert a[-1] == hist.steps["half_length"][-1]
    assert t[-1] == pytest.approx(hist.steps["time"][-1], rel=1e-12)
    labels = [ln.get_label() for ln in sim.plot("dissipation").axes[0].lines]
    assert any("radiated" in lab for lab in labels) and any("dissipated" in lab for lab in labels)
