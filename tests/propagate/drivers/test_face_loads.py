"""Growth under face loads fixed in the body (issue 26): stable growth and arrest where the driving
force falls with length, against the closed-form arrest lengths of LEFM (docs/loads.md, (L13))."""

import math
import subprocess
import sys

import numpy as np
import pytest

from propagate.drivers.run import simulate
from propagate.scene import SceneError, parse_scene

WEDGE = """
name = "wedge"
[material]
E = 1.0
nu = 0.25
[crack]
a0 = 1.0
da = 0.01
[load]
pattern = "wedge"
position = 0.0
start = 0.0
stop = 0.14
steps = 15
[criterion]
kind = "griffith"
gamma_s = 0.001
[stop]
max_half_length = 3.0
"""


def arrest_length_at_centre_forces(F, nu=0.25, E=1.0, gamma_s=0.001):
    """(L13): ``G = (1 - nu^2) F^2 / (pi E a) = 2 gamma_s`` at ``a = (1 - nu^2) F^2 / (2 pi E gamma_s)``."""
    return (1.0 - nu * nu) * F * F / (2.0 * math.pi * E * gamma_s)


def test_a_wedge_loaded_crack_grows_stably_and_arrests_at_the_closed_form_length_at_each_load():
    hist = simulate(parse_scene(WEDGE))
    s = hist.steps
    kinds = [e.kind for e in hist.events]
    assert "unstable_growth" not in kinds and kinds.count("arrest") >= 4
    init = hist.first_event("initiation")
    assert init.load == pytest.approx(math.sqrt(2.0 * math.pi * 0.001 / (1 - 0.25**2)), rel=1e-12)
    # at every load level after initiation the crack ends within one increment above the arrest length
    checked = 0
    for ev in hist.events:
        if ev.kind == "arrest":
            a_star = arrest_length_at_centre_forces(ev.load)
            assert a_star <= ev.half_length < a_star + 0.01 + 1e-12, (ev.load, ev.half_length, a_star)
            checked += 1
    assert checked >= 4
    # the R-curve: the critical load rises with length (stable), and no entropy violation is reported
    grew = s["grew"].astype(bool)
    assert np.all(np.diff(s["critical_load"][grew]) >= -1e-15)
    assert "entropy_violation" not in kinds
    # the G column is Irwin's for K = F / sqrt(pi a)
    a, F = s["half_length"], s["load"]
    assert np.allclose(s["energy_release_rate"], (1 - 0.25**2) * F**2 / (math.pi * a), rtol=1e-13)


def test_a_remote_load_on_the_same_crack_runs_away_at_initiation():
    text = WEDGE.replace('pattern = "wedge"\nposition = 0.0\n', "")
    hist = simulate(parse_scene(text))
    kinds = [e.kind for e in hist.events]
    assert "unstable_growth" in kinds and "arrest" not in kinds


def test_a_pressure_patch_within_the_crack_gives_stable_growth_with_arrest_where_k_meets_the_toughness():
    """``K = 2 F sqrt(a/pi) arcsin(c/a)`` falls with ``a`` once ``a`` is a little beyond ``c``; the
    arrest length at each load is the root of ``G(a) = 2 gamma_s``, found by brentq here."""
    from scipy.optimize import brentq
    c = 0.8
    text = WEDGE.replace('pattern = "wedge"\nposition = 0.0', f'pattern = "pressure"\nextent = {c}').replace(
        "stop = 0.14\nsteps = 15", "stop = 0.09\nsteps = 10")
    hist = simulate(parse_scene(text))
    arrests = [e for e in hist.events if e.kind == "arrest"]
    assert arrests
    for ev in arrests:
        def excess(a, F=ev.load):
            k = 2.0 * F * math.sqrt(a / math.pi) * math.asin(min(c / a, 1.0))
            return (1 - 0.25**2) * k * k - 2.0 * 0.001
        a_star = brentq(excess, ev.half_length - 0.02, 5.0)
        assert a_star <= ev.half_length < a_star + 0.01 + 1e-12


def test_a_compressive_residual_zone_arrests_a_crack_that_the_same_opening_load_alone_would_run():
    """A profile that opens near the centre and closes beyond ``x = 1.2``: the crack arrests where
    ``G(a) = 2 gamma_s`` (brentq on (L4)), although under the opening part alone it would run."""
    from scipy.optimize import brentq

    from quasistatic.loads import Profile
    table = 'x = [0.0, 1.2, 1.5, 4.0]\np = [1.0, 1.0, -1.0, -1.0]'
    text = WEDGE.replace('pattern = "wedge"\nposition = 0.0', f'pattern = "profile"\n{table}').replace(
        "start = 0.0\nstop = 0.14\nsteps = 15", "values = [0.06, 0.08]")
    hist = simulate(parse_scene(text))
    kinds = [e.kind for e in hist.events]
    # it runs at initiation (K is constant while the tip is in the opening zone), then arrests in
    # the compressive zone at the same load: unstable growth, then arrest
    assert kinds.index("unstable_growth") < kinds.index("arrest") and hist.steps["admissible"].all()
    prof = Profile(x=(0.0, 1.2, 1.5, 4.0), p=(1.0, 1.0, -1.0, -1.0))
    F = float(hist.steps["load"][-1])
    a_star = brentq(lambda a: (1 - 0.25**2) * (F * prof.k1(a)) ** 2 * a - 2.0 * 0.001, 1.3, 1.9)
    assert a_star <= hist.final_half_length < a_star + 0.01 + 1e-12
    opening_only = text.replace("p = [1.0, 1.0, -1.0, -1.0]", "p = [1.0, 1.0, 1.0, 1.0]")
    assert simulate(parse_scene(opening_only)).final_half_length == pytest.approx(3.0)


@pytest.mark.parametrize("change, key", [
    ('position = 0.0', "load.position"),                                           # negative, below
    ("", "load.position"),                                                        # missing
    ('position = 1.5', "load.position"),                                          # beyond a0
])
def test_bad_wedge_keys_are_refused_naming_the_key(change, key):
    text = WEDGE.replace("position = 0.0", change)
    if change == 'position = 0.0':
        text = WEDGE.replace("position = 0.0", "position = -0.1")
    with pytest.raises(SceneError, match=key):
        parse_scene(text)


@pytest.mark.parametrize("keys, key", [
    ('pattern = "pressure"\nextent = 0.0', "load.extent"),
    ('pattern = "pressure"', "load.extent"),
    ('pattern = "profile"\nx = [0.0]\np = [1.0]', "load.x"),
    ('pattern = "profile"\nx = [0.0, 2.0, 1.0]\np = [1.0, 1.0, 1.0]', "load.x"),
    ('pattern = "profile"\nx = [0.0, nan]\np = [1.0, 1.0]', "load.x"),
    ('pattern = "profile"\nx = [0.5, 1.0]\np = [1.0, 1.0]', "load.x"),
    ('pattern = "profile"\nx = [0.0, 1.0]', "load.p"),
    ('pattern = "pressure"\nextent = 0.5\nposition = 0.1', "load.position"),
    ('pattern = "tsunami"', "load.pattern"),
])
def test_bad_pattern_keys_are_refused_naming_the_key(keys, key):
    text = WEDGE.replace('pattern = "wedge"\nposition = 0.0', keys)
    with pytest.raises(SceneError, match=key):
        parse_scene(text)


@pytest.mark.parametrize("change, key", [
    ([("[crack]", "[surface]\nmodel = \"curvature\"\ngamma0 = 0.01\ngamma1 = 0.001\n[crack]"),
      ('kind = "griffith"\ngamma_s = 0.001', 'kind = "energy"\nrho_Gc = 0.001\ngamma_s = 0.001')], "curvature"),
    ([("[crack]", "[surface]\nmodel = \"constant\"\ngamma0 = 0.01\n[numerics]\nmethod = \"spectral\"\n[crack]"),
      ('kind = "griffith"\ngamma_s = 0.001', 'kind = "energy"\nrho_Gc = 0.001\ngamma_s = 0.001')], "hp"),
])
def test_patterns_the_models_do_not_solve_are_refused_for_now(change, key):
    text = WEDGE
    for old, new in change:
        text = text.replace(old, new)
    with pytest.raises(SceneError, match=f"load.pattern.*{key}|numerics.method.*{key}"):
        parse_scene(text)


CONSTANT_PATCH = WEDGE.replace('pattern = "wedge"\nposition = 0.0', 'pattern = "pressure"\nextent = 0.8').replace(
    "[crack]", "[surface]\nmodel = \"constant\"\ngamma0 = 0.05\n[crack]").replace(
    'kind = "griffith"\ngamma_s = 0.001', 'kind = "energy"\nrho_Gc = 0.0\ngamma_s = 0.001').replace(
    "stop = 0.14\nsteps = 15", "stop = 0.1\nsteps = 11")


def constant_patch_release_rate(a, F, c=0.8, gamma0=0.05, nu=0.25):
    """``G = (F/E)^2 E a gamma0* phi*(1)^2`` (E3) from a direct solve on the scaled crack (E = 1)."""
    from quasistatic import solve
    from quasistatic.loads import Patch
    sol = solve("constant", nu=nu, sigma=1.0, gamma0=gamma0 / a, load=Patch(extent=c / a), tol=1e-11)
    return F * F * a * sol.energy_release_rate


def test_surface_tension_arrests_a_patch_loaded_crack_where_its_release_rate_meets_the_resistance():
    """The constant model under a pressure on ``|x| < 0.8`` (issue 26): stable growth and arrest at
    each load, at the root of ``G(a) = 2 gamma_s`` found by brentq on direct solves.  The arrest
    lengths lie beyond LEFM's: the tensioned faces carry the central pressure toward the tips
    (G is 4-9 % above LEFM's here, docs/loads_constant.md), where under the far field they shield."""
    from scipy.optimize import brentq
    hist = simulate(parse_scene(CONSTANT_PATCH))
    arrests = [e for e in hist.events if e.kind == "arrest"]
    assert len(arrests) >= 2 and hist.steps["admissible"].all()
    for ev in arrests:
        a_star = brentq(lambda a, F=ev.load: constant_patch_release_rate(a, F) - 0.002, ev.half_length - 0.02,
                        ev.half_length + 0.02, xtol=1e-12)
        assert a_star <= ev.half_length < a_star + 0.01 + 1e-9
        lefm = brentq(lambda a, F=ev.load: (1 - 0.25**2) * (2 * F * math.sqrt(a / math.pi)
                                                             * math.asin(min(0.8 / a, 1.0))) ** 2 - 0.002, 0.8, 20.0)
        assert ev.half_length > lefm + 0.01


def test_the_face_u1_of_the_constant_model_under_a_load_is_the_integral_of_its_face_strain():
    """(C6) against a QUADPACK integral of :meth:`FaceLoadSolution.face_strain` from the centre (both
    at unit load factor, units of ``a``)."""
    from scipy import integrate

    from propagate.physics.tipstates import StaticTips
    from quasistatic import solve
    scene = parse_scene(CONSTANT_PATCH)
    a = 1.3
    _, prof = StaticTips(scene).state(a)
    unit, scale = scene.face_load.scaled(a)
    sol = solve("constant", nu=0.25, sigma=scale, gamma0=0.05 / a, load=unit, tol=1e-11)
    x = StaticTips(scene).x
    for i in (len(x) // 2 + 7, len(x) // 2 + 40, len(x) - 20):
        want = integrate.quad(lambda t: float(sol.face_strain(np.array(t))), 0.0, x[i], points=[0.8 / a],
                              epsabs=1e-12, limit=200)[0]
        assert prof["u1"][i] == pytest.approx(want, rel=1e-7, abs=1e-10)


def test_a_wedge_force_on_a_tensioned_face_is_reported_as_a_large_strain_where_its_kink_exceeds_the_limit():
    """(C3): at centre forces the faces kink by ``F / (2 gamma0)``; with ``gamma0 = 0.01`` that is
    0.5 at the first load 0.01, beyond ``stop.large_strain = 0.05``: the run says so."""
    text = WEDGE.replace("[crack]", "[surface]\nmodel = \"constant\"\ngamma0 = 0.01\n[crack]").replace(
        'kind = "griffith"\ngamma_s = 0.001', 'kind = "energy"\nrho_Gc = 0.0\ngamma_s = 0.001').replace(
        "stop = 0.14\nsteps = 15", "stop = 0.02\nsteps = 3")
    hist = simulate(parse_scene(text))
    strained = [e for e in hist.events if e.kind == "large_strain"]
    assert strained and "face slope 0.5 at the wedge forces" in strained[0].message


def test_the_command_line_refuses_a_negative_position_with_one_line_and_exit_2(tmp_path):
    f = tmp_path / "w.toml"
    f.write_text(WEDGE.replace("position = 0.0", "position = -1.0"))
    p = subprocess.run([sys.executable, "-m", "propagate.cli", "run", str(f), "--quiet"], capture_output=True,
                       text=True, check=False, timeout=120)
    assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1 and "load.position" in p.stderr


CURVATURE_PATCH = CONSTANT_PATCH.replace('model = "constant"\ngamma0 = 0.05', 'model = "curvature"\ngamma0 = 0.001\ngamma1 = 0.0001').replace(
    "rho_Gc = 0.0\ngamma_s = 0.001", "rho_Gc = 0.0015\ngamma_s = 0.0005").replace("stop = 0.1\nsteps = 11", "stop = 0.01\nsteps = 3").replace(
    "max_half_length = 3.0", "max_half_length = 1.2").replace("da = 0.01", "da = 0.05")


def test_the_curvature_model_grows_under_a_patch_on_the_driving_force_of_a_direct_solve():
    """The curvature model under a pressure on ``|x| < 0.8`` (docs/loads_curvature.md): every row's
    driving force is (5.25) with the bulk flux (E8) of a direct solve at that length, to the run's
    estimate; the surface working uses the tip curvature and the face strain of (K3)."""
    from quasistatic import solve
    from quasistatic.loads import Patch
    scene = parse_scene(CURVATURE_PATCH)
    hist = simulate(scene)
    s = hist.steps
    assert hist.first_event("initiation") is not None
    for i in (0, len(hist) // 2, len(hist) - 1):
        a, F = float(s["half_length"][i]), float(s["load"][i])
        sol = solve("curvature", nu=0.25, sigma=1.0, gamma0=0.001 / a, gamma1=0.0001 / a**2,
                    load=Patch(extent=0.8 / a), tol=1e-11)
        f = 0.001 + F * (0.0001 * sol.tip_curvature / a + 0.001 * sol.tip_face_strain)     # (5.25) first order
        driving = 2.0 * f + F * F * a * sol.tip_energy_flux
        assert float(s["driving_force"][i]) == pytest.approx(driving, rel=10.0 * float(s["relative_error_estimate"][i]) + 1e-12)
