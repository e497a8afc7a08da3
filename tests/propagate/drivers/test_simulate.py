"""Growth loop: initiation, instability and dissipation against independent truths."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from propagate.drivers.run import simulate
from propagate.scene import parse_scene
from quasistatic import singular_points, solve
from tests.propagate.scenes import (
    CCTS,
    ENERGY,
    ENERGY_FULL,
    ENERGY_FULL_TEXT,
    ENERGY_TEXT,
    GRIFFITH,
    SINGULAR,
)


def test_lefm_griffith_initiates_at_closed_form_load_and_is_unstable_at_once():
    h = simulate(parse_scene(GRIFFITH))
    E, nu, gs, a0 = 2.0, 0.25, 0.01, 1.0
    sigma_c = math.sqrt(2 * gs * E / ((1 - nu**2) * math.pi * a0))
    init = h.first_event("initiation")
    assert init is not None and abs(init.load - sigma_c) < 1e-12 * sigma_c
    unstable = h.first_event("unstable_growth")
    assert unstable is not None and unstable.step == init.step + 1
    assert h.steps["load"][unstable.step] == h.steps["load"][init.step]
    assert h.summary()["notes"] and "lefm" in h.summary()["notes"][0]


def test_curvature_ccts_initiation_load_equals_independent_static_solve():
    h = simulate(parse_scene(CCTS))
    # independent: a different method at a physical load, then linearity
    sol = solve("curvature", nu=0.33, sigma=0.01, gamma0=0.1, gamma1=1.0, method="galerkin", terms=256)
    expected = 0.003 * 0.01 / abs(sol.tip_stress)
    assert abs(h.first_event("initiation").load - expected) < 1e-8 * expected
    assert abs(h.steps["critical_load"][0] - expected) < 1e-8 * expected


@pytest.mark.parametrize("text", [CCTS, ENERGY])
def test_dissipation_zero_before_initiation_and_total_is_sum(text):
    h = simulate(parse_scene(text))
    s = h.steps
    first = int(np.argmax(s["grew"]))
    assert s["grew"][first] == 1
    assert np.all(s["dissipation"][:first] == 0) and np.all(s["dissipation_total"][:first] == 0)
    assert np.allclose(np.cumsum(s["dissipation"]), s["dissipation_total"], rtol=1e-14, atol=0)
    assert np.all(s["dissipation"][s["grew"] == 0] == 0)


@pytest.mark.parametrize("text", [ENERGY, ENERGY_FULL])
def test_energy_dissipation_is_the_trapezoidal_integral_of_the_excess(text):
    sc = parse_scene(text)
    h = simulate(sc)
    s = h.steps
    g = np.nonzero(s["grew"] == 1)[0]
    assert g.size and np.all(s["dissipation"][g] >= 0)
    excess = s["driving_force"] - 2 * sc.resistance       # per tip, two faces
    for i in g:
        if i + 1 < len(h) and s["load"][i + 1] == s["load"][i]:
            assert math.isclose(s["dissipation"][i], 0.5 * (excess[i] + excess[i + 1]) * sc.da, rel_tol=1e-12)
    assert np.allclose(s["dissipation_body_total"], 2 * s["dissipation_total"], rtol=0, atol=0)


def test_lefm_dissipation_is_the_exact_integral_of_g_minus_resistance():
    sc = parse_scene(GRIFFITH)
    h = simulate(sc)
    s = h.steps
    for i in np.nonzero(s["grew"] == 1)[0]:
        a, sig = s["half_length"][i], s["load"][i]
        c = math.pi * (1 - sc.nu**2) * sig**2 / sc.E           # G = c a
        exact = c * ((a + sc.da) ** 2 - a**2) / 2 - 2 * sc.gamma_s * sc.da
        assert math.isclose(s["dissipation"][i], exact, rel_tol=1e-12)


def test_instability_load_is_the_exact_critical_load_at_the_first_unstable_length():
    h = simulate(parse_scene(GRIFFITH))
    ev = h.first_event("unstable_growth")
    sigma_c = math.sqrt(2 * 0.01 * 2.0 / ((1 - 0.25**2) * math.pi * ev.half_length))
    assert ev.half_length == 1.0 and math.isclose(h.summary()["instability_load"], sigma_c, rel_tol=1e-13)
    assert h.summary()["instability_load"] < h.steps["load"][ev.step]        # not the ramp level


@pytest.mark.parametrize("text", [ENERGY, ENERGY_FULL, ENERGY_TEXT, ENERGY_FULL_TEXT])
def test_energy_initiation_load_solves_driving_force_equation_independently(text):
    sc = parse_scene(text)
    h = simulate(sc)
    load = h.first_event("initiation").load

    def excess(sigma):
        sol = solve("curvature", nu=0.33, sigma=sigma, gamma0=0.1, gamma1=1.0, method="galerkin", terms=256)
        strain = float(sol.face_strain(np.array(1.0)))
        # per face; the bulk flux (E8) per tip is shared by the two faces
        flux = sol.tip_energy_flux / 2 if sc.bulk_flux == "included" else 0.0
        if sc.linearisation == "first-order":
            return 0.1 + 1.0 * sol.tip_curvature + 0.1 * strain + flux - sc.resistance
        gamma_hat = 0.1 + 1.0 * sol.tip_curvature
        return gamma_hat * math.hypot(1 + strain, sol.tip_slope) + flux - sc.resistance

    assert abs(load - brentq(excess, 1e-4, 0.05, xtol=1e-14)) < 1e-8 * load


def test_full_and_first_order_energy_criteria_differ_by_about_ten_percent():
    full = simulate(parse_scene(ENERGY_FULL)).first_event("initiation").load
    first = simulate(parse_scene(ENERGY)).first_event("initiation").load
    assert 0.05 < (first - full) / full < 0.2


def test_singular_crossing_reported_at_half_length_from_singular_points():
    h = simulate(parse_scene(SINGULAR))
    crossings = [e for e in h.events if e.kind == "singular_crossing"]
    assert crossings, [e.kind for e in h.events]

    # independent: along a -> (gamma0/a, gamma1/a^2) find where gamma0* hits a singular point
    def gap(a, i):
        pts = singular_points(1.0 / a**2, 0.33, (0.0, 5.0))
        return 1.0 / a - pts[i]

    expected = []
    for i in range(3):
        lo, hi = 1.0, 1.6
        if gap(lo, i) * gap(hi, i) < 0:
            expected.append(brentq(gap, lo, hi, args=(i,), xtol=1e-13))
    assert len(crossings) == len(expected) >= 1
    for ev, a_s in zip(crossings, sorted(expected)):
        assert abs(ev.half_length - a_s) < 1e-7 * a_s


ISSUE_25_POLE = """
[material]
E = 1.0
nu = 0.41
[surface]
model = "curvature"
formulation = "printed"
gamma0 = 0.3
gamma1 = 0.05
[crack]
a0 = 1.0
da = 0.003
[load]
values = [0.02]
[criterion]
kind = "ccts"
sigma_crit = 1e-9
[stop]
max_half_length = 1.012
on_inadmissible = "continue"
large_strain = 1e9
"""


def test_a_step_of_0_003_a_over_the_pole_near_1_004_fires_singular_crossing_at_the_root():
    """Issue 25's case: at a = 1 the operator is not flagged near-singular (condition 8.7e3), and
    one growth step 1.003 -> 1.006 passes the pole of the crack volume.  The crossing is reported
    there, at the root of gamma0/a = singular point of (gamma1/a^2, nu) found independently."""
    h = simulate(parse_scene(ISSUE_25_POLE))
    crossings = [e for e in h.events if e.kind == "singular_crossing"]
    assert len(crossings) == 1, [e.kind for e in h.events]

    def gap(a):
        return 0.3 / a - min(singular_points(0.05 / a**2, 0.41, (0.25, 0.35)), key=lambda g: abs(g - 0.3 / a))
    a_s = brentq(gap, 1.003, 1.006, xtol=1e-13)
    assert 1.003 < crossings[0].half_length < 1.006
    assert abs(crossings[0].half_length - a_s) < 1e-7 * a_s


def test_printed_interpenetration_stops_run_by_default():
    text = SINGULAR.replace('on_inadmissible = "continue"', 'on_inadmissible = "stop"')
    h = simulate(parse_scene(text))
    assert h.stopped_by_admissibility
    assert h.events[-1].kind in ("interpenetration", "singular_crossing", "near_singular")


AVERAGED_LEFM = GRIFFITH.replace('kind = "griffith"\ngamma_s = 0.01',
                                 'kind = "ccts"\nstress = "averaged"\ndistance = 0.05\nsigma_crit = 0.5')


def test_averaged_ccts_lefm_initiates_at_the_closed_form_of_the_griffith_field():
    h = simulate(parse_scene(AVERAGED_LEFM))
    a, d = 1.0, 0.05
    expected = 0.5 * d / math.sqrt(2 * a * d + d * d)      # mean of sigma x / sqrt(x^2 - a^2) over (a, a + d)
    assert math.isclose(h.first_event("initiation").load, expected, rel_tol=1e-13)
    assert h.summary()["notes"][0].startswith("model auto: picked 'lefm'")


@pytest.mark.parametrize("model,extra", [("constant", "gamma0 = 0.1"), ("curvature", "gamma0 = 0.1\ngamma1 = 1.0")])
def test_averaged_ccts_initiation_load_equals_quadrature_of_the_static_stress_ahead(model, extra):
    text = AVERAGED_LEFM.replace("[crack]", f'[surface]\nmodel = "{model}"\n{extra}\n[crack]') \
        .replace("sigma_crit = 0.5", "sigma_crit = 0.2")
    h = simulate(parse_scene(text))
    kw = {"gamma0": 0.05} if model == "constant" else {"gamma0": 0.05, "gamma1": 0.5}   # / (E a), E = 2
    sol = solve(model, nu=0.25, sigma=1.0, terms=512 if model == "curvature" else 64, **kw)
    from scipy.integrate import quad
    mean = quad(lambda x: float(sol.stress_ahead(np.array(x))), 1, 1.05, limit=200, epsrel=1e-11)[0] / 0.05
    load = h.first_event("initiation").load
    rel = abs(load - 0.2 / mean) / load      # dimensional mean ahead = sigma * mean (E cancels)
    assert rel <= max(h.steps["relative_error_estimate"][0], 1e-10), (rel, h.steps["relative_error_estimate"][0])


def test_energy_on_constant_tension_uses_g_equal_to_gamma0_tip_slope_squared():
    text = ENERGY.replace('model = "curvature"\ngamma0 = 0.1\ngamma1 = 1.0', 'model = "constant"\ngamma0 = 0.1') \
        .replace("stop = 0.03\nsteps = 31", "stop = 0.6\nsteps = 31")
    sc = parse_scene(text)
    h = simulate(sc)
    sol = solve("constant", nu=0.33, sigma=1.0, gamma0=0.1)        # a0 = 1, E = 1
    expected = math.sqrt(2 * sc.resistance / (0.1 * sol.tip_slope**2))   # G = sigma^2 gamma0 phi(1)^2
    assert math.isclose(h.first_event("initiation").load, expected, rel_tol=1e-9)
    assert np.allclose(h.steps["driving_force"], h.steps["energy_release_rate"], rtol=0, atol=0)


def test_large_strain_event_once_when_the_tip_strain_passes_the_threshold():
    h = simulate(parse_scene(ENERGY.replace("[stop]", "[stop]\nlarge_strain = 0.1")))
    ev = [e for e in h.events if e.kind == "large_strain"]
    assert len(ev) == 1
    s = h.steps["tip_strain"]
    first = int(np.argmax(s > 0.1))
    assert ev[0].step == first and np.all(s[:first] <= 0.1)


def test_lefm_tip_stress_is_zero_at_zero_load_not_nan():
    h = simulate(parse_scene(GRIFFITH))
    assert h.steps["load"][0] == 0.0 and h.steps["tip_stress"][0] == 0.0
    assert np.all(np.isfinite(h.steps["tip_energy_flux"]))
