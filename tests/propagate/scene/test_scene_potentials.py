"""Scenes that start from a pair potential (issue 16): derived parameters, body force, bad input."""

import math

import numpy as np
import pytest

from propagate.drivers.run import simulate
from propagate.scene import SceneError, parse_scene
from quasistatic import solve
from quasistatic.models import bodyforce as bf
from quasistatic.potentials import excess_properties, make_potential
from tests.propagate import forked_cli
from tests.propagate.scenes import CCTS

EXPO = '{kind = "exponential", epsilon = 1e-3, length = 0.05, density = 30.0}'
FROM_POTENTIAL = CCTS.replace("gamma0 = 0.1\ngamma1 = 1.0", f"potential = {EXPO}")


def cli(*args):
    return forked_cli.run(*args)


def test_surface_potential_gives_the_closed_form_gamma0_and_gamma1():
    scene = parse_scene(FROM_POTENTIAL)
    n2e = 900 * 1e-3
    assert scene.gamma0 == pytest.approx(3 * math.pi * n2e * 0.05**4, rel=1e-12)     # (P5)
    assert scene.gamma1 == pytest.approx(4 * math.pi * n2e * 0.05**5, rel=1e-12)     # (P6)
    assert any("(2.61)" in n and "(2.65)" in n for n in scene.notes)
    assert parse_scene(scene.text).gamma0 == scene.gamma0        # the text regenerates the scene


def test_body_force_growth_uses_the_body_force_static_solution(tmp_path):
    text = CCTS.replace('kind = "ccts"\nsigma_crit = 0.003', 'kind = "ccts"\nstress = "face"\nsigma_crit = 0.003')
    text = text.replace("[crack]", f"[body_force]\npotential = {EXPO}\n[crack]")
    text = text.replace("tol = 1e-8", "tol = 1e-6").replace("stop = 0.02\nsteps = 21", "stop = 0.004\nsteps = 3")
    scene = parse_scene(text)
    hist = simulate(scene)
    body = bf.from_potential(make_potential(eval_table(EXPO)), 0.33, 1.0, 1.0)
    ref = solve("curvature", nu=0.33, sigma=1.0, gamma0=0.1, gamma1=1.0, tol=1e-6, body_force=body)
    steps = hist.steps
    # every load level is run: the body-force model's underived energy quantities (NaN by design)
    # are not quantities the ccts criterion rests on, so they raise no inaccurate event
    assert len(steps["load"]) == 3 and steps["load"][-1] == pytest.approx(0.004)
    assert not [e for e in hist.events if e.kind == "inaccurate"], [e.message for e in hist.events]
    last = len(steps["load"]) - 1
    assert steps["tip_stress"][last] == pytest.approx(steps["load"][last] * ref.tip_stress, rel=1e-6)
    assert np.isnan(steps["energy_release_rate"][last])


def eval_table(text):
    import tomllib
    return tomllib.loads(f"t = {text}")["t"]


@pytest.mark.parametrize("table, key", [
    ('{kind = "lennard-jones", epsilon = 1.0, density = 1.0}', "surface.potential.sigma"),
    ('{kind = "lennard-jones", epsilon = 1.0, sigma = 1.0, density = 1.0, cutoff = 1.0}', "surface.potential.cutoff"),
    ('{kind = "yukawa", epsilon = 1.0}', "surface.potential.kind"),
])
def test_bad_potential_exits_2_with_one_line_naming_the_key(tmp_path, table, key):
    path = tmp_path / "bad.toml"
    path.write_text(CCTS.replace("gamma0 = 0.1\ngamma1 = 1.0", f"potential = {table}"))
    p = cli("run", str(path), "--out", str(tmp_path / "bad.h5"))
    assert p.returncode == 2 and key in p.stderr and len(p.stderr.strip().splitlines()) == 1
    assert "Traceback" not in p.stderr and not (tmp_path / "bad.h5").exists()


def test_potential_and_gamma0_together_are_refused():
    with pytest.raises(SceneError, match="not both"):
        parse_scene(CCTS.replace("gamma1 = 1.0", f"potential = {EXPO}"))


def test_body_force_with_the_energy_criterion_is_refused():
    text = CCTS.replace('kind = "ccts"\nsigma_crit = 0.003', 'kind = "energy"').replace(
        "[crack]", f"[body_force]\npotential = {EXPO}\n[crack]")
    with pytest.raises(SceneError, match="body_force.potential"):
        parse_scene(text)


def test_lennard_jones_scene_reports_derived_values():
    from pathlib import Path
    scene = parse_scene(Path(__file__).parents[3].joinpath("runs/argon_lj.toml").read_text())
    ex = excess_properties(make_potential({"kind": "lennard-jones", "epsilon": 1.654e-3, "sigma": 0.3405,
                                           "density": 26.70}))
    assert scene.gamma0 == ex.gamma0.value and scene.gamma1 == ex.gamma1.value
    assert 0.02 < scene.gamma0 < 0.04          # GPa nm = J/m^2: argon's surface energy is a few 10 mJ/m^2
