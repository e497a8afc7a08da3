"""Quasi-static growth on tip states interpolated in ``a`` (``numerics.tip_states = "interpolated"``,
issues 26 and 29): the same run as the direct loop to the interpolants' accuracy, with static solves
independent of the number of steps, estimates that carry the interpolation error, and the scenes
whose tip state is not smooth in ``a`` refused."""

from pathlib import Path

import numpy as np
import pytest

from propagate.drivers.run import simulate
from propagate.physics.tipstates import StaticTips
from propagate.scene import SceneError, load_scene

ROOT = Path(__file__).resolve().parents[3]


def run_counted(scene, monkeypatch):
    calls = [0]
    original = StaticTips.state

    def counted(self, a):
        calls[0] += 1
        return original(self, a)
    monkeypatch.setattr(StaticTips, "state", counted)
    hist = simulate(scene)
    monkeypatch.setattr(StaticTips, "state", original)
    return hist, calls[0]


@pytest.mark.parametrize("name", ["nano_energy", "wedge_lefm", "lefm_griffith"])
def test_the_interpolated_loop_is_the_direct_one_to_the_interpolants_accuracy(name, monkeypatch):
    base = load_scene(str(ROOT / "runs" / f"{name}.toml"))
    direct, n_direct = run_counted(base, monkeypatch)
    interp, n_interp = run_counted(base.replace({"numerics.tip_states": "interpolated"}), monkeypatch)
    assert [(e.kind, e.half_length, e.load) for e in interp.events] == \
        [(e.kind, e.half_length, e.load) for e in direct.events]
    g_d, g_i = direct.steps["energy_release_rate"], interp.steps["energy_release_rate"]
    assert g_d.shape == g_i.shape
    assert np.max(np.abs(g_i - g_d)) <= 1e-8 * np.max(np.abs(g_d))
    assert np.allclose(interp.profiles["opening"], direct.profiles["opening"], rtol=1e-7,
                       atol=1e-9 * np.abs(direct.profiles["opening"]).max())
    if name != "wedge_lefm":
        assert n_interp < n_direct


def test_static_solves_do_not_grow_with_the_steps_and_estimates_carry_the_interpolation(monkeypatch):
    base = load_scene(str(ROOT / "runs" / "nano_energy.toml")).replace({"numerics.tip_states": "interpolated"})
    coarse, n_coarse = run_counted(base.replace({"crack.da": 0.02}), monkeypatch)
    fine, n_fine = run_counted(base.replace({"crack.da": 0.002}), monkeypatch)
    assert len(fine) > 4 * len(coarse) and n_fine == n_coarse
    # every row's estimate holds the interpolation error of G (E3) on top of the solver's
    from propagate.drivers.levels import QuasiStaticSimulation
    from propagate.physics.tipstates import INTERPOLATED
    interp = QuasiStaticSimulation(base.replace({"crack.da": 0.02})).interpolant()
    g_max = np.abs(interp.values[:, list(INTERPOLATED).index("g1")]).max()
    assert interp.errors["g1"] > 0
    assert np.all(coarse.steps["relative_error_estimate"] >= interp.errors["g1"] / g_max)


@pytest.mark.parametrize("changes, why", [
    ({"surface.model": "curvature", "surface.gamma1": 0.001, "surface.formulation": "printed"}, "printed"),
    ({"criterion.kind": "ccts", "criterion.sigma_crit": 0.1, "criterion.stress": "averaged",
      "criterion.distance": 0.1, "criterion.rho_Gc": None, "criterion.gamma_s": None}, "averaged"),
    ({"load.pattern": "pressure", "load.extent": 1.2}, "breakpoint at x = 1.2"),
    ({"load.pattern": "wedge", "load.position": 0.5}, "breakpoint at x = 0.5"),
])
def test_scenes_whose_tip_state_is_not_smooth_in_a_refuse_interpolation_naming_the_key(changes, why):
    """Refused when the scene is read: nothing is solved or written."""
    base = load_scene(str(ROOT / "runs" / "nano_energy.toml"))
    changes = {k: v for k, v in changes.items() if v is not None}
    with pytest.raises(SceneError, match=f"numerics.tip_states.*{why}"):
        base.replace({"numerics.tip_states": "interpolated", **changes})


def test_an_interpolant_that_does_not_converge_is_a_scene_error_before_anything_is_written(tmp_path):
    """Centre wedge forces on tensioned faces: the tip state is smooth in a, but the stored curvature
    profile (log-singular at the centre, (C2)) is not interpolated to 1e-9; the run refuses at its
    check, naming the key and the profile, and writes no file."""
    scene = load_scene(str(ROOT / "runs" / "wedge_lefm.toml")).replace(
        {"surface.model": "constant", "surface.gamma0": 1.0, "criterion.kind": "energy", "criterion.rho_Gc": 0.0,
         "numerics.tip_states": "interpolated", "load.steps": 3, "stop.max_half_length": 1.5})
    out = tmp_path / "h.h5"
    with pytest.raises(SceneError, match="numerics.tip_states.*curv"):
        simulate(scene, out=str(out))
    assert not out.exists()


def test_auto_interpolates_a_long_tensioned_run_within_tol_and_says_so(monkeypatch):
    """``numerics.tip_states = "auto"`` (the default) on 1,001 half-lengths of the constant model:
    interpolated, with under half the direct loop's solves, the same events, ``G`` within the two
    runs' estimates at every row, every estimate within ``tol``, and a note saying so."""
    base = load_scene(str(ROOT / "runs" / "nano_energy.toml")).replace({"crack.da": 0.002})
    assert (base.tip_states, base.tip_states_auto) == ("interpolated", True)
    auto, n_auto = run_counted(base, monkeypatch)
    direct, n_direct = run_counted(base.replace({"numerics.tip_states": "direct"}), monkeypatch)
    assert any("tip states interpolated in a" in n for n in auto.notes)
    assert n_auto < n_direct / 2
    assert [(e.kind, e.half_length) for e in auto.events] == [(e.kind, e.half_length) for e in direct.events]
    g_a, g_d = auto.steps["energy_release_rate"], direct.steps["energy_release_rate"]
    bound = (auto.steps["relative_error_estimate"] + direct.steps["relative_error_estimate"]) * np.abs(g_d)
    assert np.all(np.abs(g_a - g_d) <= bound + 1e-15)
    assert np.max(auto.steps["relative_error_estimate"]) <= base.tol


def test_auto_solves_at_every_length_for_lefm_short_runs_and_interpolants_that_miss_tol():
    """LEFM (closed forms) and a run of at most 64 half-lengths are solved directly; where the
    interpolants cannot meet ``tol`` (here 1e-11 against interpolation_tol 1e-9) the run falls back
    to direct solves before it starts, and its notes say why."""
    long_lefm = load_scene(str(ROOT / "runs" / "wedge_lefm.toml"))
    assert long_lefm.tip_states == "direct" and long_lefm.tip_states_auto
    short = load_scene(str(ROOT / "runs" / "nano_energy.toml"))
    assert short.tip_states == "direct"
    tight = short.replace({"crack.da": 0.005, "numerics.tol": 1e-11})
    assert tight.tip_states == "interpolated"
    hist = simulate(tight)
    assert any("solved at every half-length instead" in n for n in hist.notes)
    assert np.max(hist.steps["relative_error_estimate"]) <= 1e-11
