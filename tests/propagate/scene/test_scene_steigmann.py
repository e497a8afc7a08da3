"""Growth with Steigmann-Ogden faces (issue 17): scenes, both loops, bad input."""

import math

import pytest

from propagate.drivers.run import simulate
from propagate.scene import SceneError, parse_scene
from quasistatic.solve import solve_steigmann_ogden
from tests.propagate.scenes import ENERGY

SO = ENERGY.replace('model = "curvature"\ngamma0 = 0.1\ngamma1 = 1.0',
                    'model = "steigmann-ogden"\ngamma0 = 0.1\nstretching = 0.1\nbending = 0.01')
SO = SO.replace("stop = 0.03\nsteps = 31", "stop = 0.08\nsteps = 41").replace("rho_Gc = 0.15\ngamma_s = 0.025",
                                                                   "rho_Gc = 0.0015\ngamma_s = 0.0005")


def test_energy_criterion_initiates_where_released_G_reaches_the_resistance():
    scene = parse_scene(SO)
    hist = simulate(scene)
    init = [e for e in hist.events if e.kind == "initiation"]
    assert init, [e.kind for e in hist.events]
    sol = solve_steigmann_ogden(nu=0.33, sigma=1.0, gamma0=0.1, stretching=0.1, bending=0.01, tol=1e-8)
    expect = math.sqrt(2 * (scene.rho_Gc + scene.gamma_s) / sol.energy_release_rate)
    assert init[0].load == pytest.approx(expect, rel=1e-7)


def test_dynamic_loop_runs_with_steigmann_ogden_and_its_budget_closes():
    text = SO.replace("da = 0.01\n", "").replace("start = 0.0\nstop = 0.08\nsteps = 41",
                                                 "times = [0.0, 100.0]\nvalues = [0.0, 0.08]")
    text += '[dynamics]\nmode = "dynamic"\ndensity = 1.0\ntip_mass = 0.5\nmobility = 10.0\noutputs = 21\n'
    hist = simulate(parse_scene(text))
    steps = hist.steps
    assert max(abs(r) for r in steps["budget_residual"]) <= max(steps["budget_error"]) + 1e-15
    assert steps["half_length"][-1] > 1.0


@pytest.mark.parametrize("change, key", [
    (("stretching = 0.1", "stretching = -0.1"), "surface.stretching"),
    (('model = "steigmann-ogden"', 'model = "constant"'), "surface.stretching"),
    (("bending = 0.01", "bending = 0.01\ngamma1 = 1.0"), "surface.gamma1"),
])
def test_bad_steigmann_ogden_scenes_name_the_key(change, key):
    with pytest.raises(SceneError, match=key.replace(".", r"\.")):
        parse_scene(SO.replace(*change))
