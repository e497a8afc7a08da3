"""Growth loop: initiation, instability and dissipation against independent truths."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from propagate.growth import simulate
from propagate.scene import parse_scene
from quasistatic import singular_points, solve

from .scenes import CCTS, ENERGY, GRIFFITH, SINGULAR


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


def test_energy_dissipation_non_negative_and_matches_driving_force():
    sc = parse_scene(ENERGY)
    h = simulate(sc)
    s = h.steps
    g = s["grew"] == 1
    assert g.any() and np.all(s["dissipation"][g] >= 0)
    assert np.allclose(s["dissipation"][g], 2 * (s["driving_force"][g] - sc.resistance) * sc.da)


def test_energy_initiation_load_solves_driving_force_equation_independently():
    sc = parse_scene(ENERGY)
    h = simulate(sc)
    load = h.first_event("initiation").load

    def excess(sigma):
        sol = solve("curvature", nu=0.33, sigma=sigma, gamma0=0.1, gamma1=1.0, method="galerkin", terms=256)
        gamma_hat = 0.1 + 1.0 * sol.tip_curvature
        strain = float(sol.face_strain(np.array(1.0)))
        return gamma_hat * math.hypot(1 + strain, sol.tip_slope) - sc.resistance

    assert abs(load - brentq(excess, 1e-4, 0.05, xtol=1e-14)) < 1e-8 * load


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


def test_printed_interpenetration_stops_run_by_default():
    text = SINGULAR.replace('on_inadmissible = "continue"', 'on_inadmissible = "stop"')
    h = simulate(parse_scene(text))
    assert h.stopped_by_admissibility
    assert h.events[-1].kind in ("interpenetration", "singular_crossing", "near_singular")
