"""hp collocation for the curvature model (3.61), consistent sign: closed forms against QUADPACK,
agreement with the weighted Galerkin series, tol at small gamma1, an independent residual, the
energy balance and exponential convergence."""

import itertools
import math
import subprocess
import sys

import numpy as np
import pytest
from scipy import integrate

from quasistatic import solve
from quasistatic.energy import energy_balance
from quasistatic.methods import hpcurvature as H

SQ2 = math.sqrt(2.0)
KW = {"nu": 0.33, "sigma": 0.02, "gamma0": 0.1}


def _hilbert(f, x, breaks=()):
    """(1/pi) PV int_{-1}^{1} f(r)/(r - x) dr by QUADPACK; the endpoint singularities by
    substitution r = +-(1 - u^2)."""
    def piece(a, b, g):
        return integrate.quad(g, a, b, limit=400, epsabs=1e-13, epsrel=1e-12)[0]
    if abs(x) < 1:
        d = 0.5 * (1 - abs(x))
        mid = integrate.quad(f, x - d, x + d, weight="cauchy", wvar=x, limit=400, epsabs=1e-13)[0]
        lo, hi = x - d, x + d
    else:
        mid, lo, hi = 0.0, 0.0, 0.0
    # [-1, lo] and [hi, 1] with r = -1 + u^2 and r = 1 - u^2 (smooth integrands for (1 -+ r)^(-1/2))
    left = piece(0.0, math.sqrt(lo + 1.0), lambda u: f(-1 + u * u) / (-1 + u * u - x) * 2 * u)
    right = piece(0.0, math.sqrt(1.0 - hi), lambda u: f(1 - u * u) / (1 - u * u - x) * 2 * u)
    return (left + mid + right) / math.pi


def _to_tip(f, a):
    """int_a^1 f by QUADPACK with t = 1 - u^2 (smooth for the (1-t)^(k/2) terms of the enrichment)."""
    return integrate.quad(lambda u: f(1 - u * u) * 2 * u, 0, math.sqrt(1 - a), epsabs=1e-15, epsrel=1e-13)[0]


def w(r):
    return (1 - r) ** -0.5 - (1 + r) ** -0.5


def phi_w(r):
    return 8 * SQ2 / 3 * r + 4 / 3 * ((1 - r) ** 1.5 - (1 + r) ** 1.5)


@pytest.mark.parametrize("x", [0.0, 0.3, 0.9, 0.999, 1.3, 4.0])
def test_enrichment_transforms_H3_match_quadpack(x):
    r = np.array(1.0 - x)
    assert float(H.hilbert_w(r)) == pytest.approx(_hilbert(w, x), rel=1e-9, abs=1e-11)
    assert float(H.hilbert_phi_w(r)) == pytest.approx(_hilbert(phi_w, x), rel=1e-9, abs=1e-11)


def test_enrichment_primitives_H2_and_constants_match_quadrature():
    for x in (0.0, 0.4, 0.97):
        r = np.array(1.0 - x)
        assert float(H.phi_w(r)) == pytest.approx(integrate.quad(
            lambda t: integrate.quad(w, 0, t)[0], 0, x)[0] - x * integrate.quad(
            lambda t: (1 - t) * w(t), 0, 1)[0], abs=1e-10)
        assert float(H.dphi_w(r)) == pytest.approx(float(H.dphi_w(np.array(1.0))) + integrate.quad(w, 0, x)[0],
                                                   abs=1e-10)
        assert float(H.opening_w(r)) == pytest.approx(-_to_tip(phi_w, x), abs=1e-14)
        ih = integrate.quad(lambda t: _hilbert(w, t), 0, x, limit=100, epsabs=1e-10)[0] if x else 0.0
        assert float(H.integral_hilbert_w(r)) == pytest.approx(ih, abs=1e-8)
    assert H.W_MOMENT == pytest.approx(_to_tip(lambda t: t * phi_w(t), 0.0), rel=1e-12)
    assert H.W_TIP_CURVATURE == pytest.approx(float(H.dphi_w(np.array(0.0))), rel=1e-14)
    # the tip limits: H[phi_w] is continuous there; H[w] carries -ln(1-x)/(pi sqrt2)
    assert float(H.hilbert_phi_w(np.array(1e-12))) == pytest.approx(H.W_HILBERT_TIP, abs=1e-9)
    d = 1e-12
    assert float(H.hilbert_w(np.array(d))) + math.log(d) / (math.pi * SQ2) == pytest.approx(H.W_SHEAR_TIP, abs=1e-9)


@pytest.mark.parametrize("g1", [0.1, 1e-2])
def test_hp_agrees_with_the_weighted_galerkin_series_where_both_converge(g1):
    g = solve("curvature", gamma1=g1, method="galerkin", tol=1e-11, **KW)
    h = solve("curvature", gamma1=g1, method="hp", tol=1e-11, **KW)
    for key in ("tip_curvature", "b0", "energy_release_rate", "tip_energy_flux", "tip_face_strain"):
        assert h.tip_values[key] == pytest.approx(g.tip_values[key], rel=2e-9), key
    # the fields: the series' converge more slowly than its tip quantities (1024 terms here)
    x = np.array([0.0, 0.3, 0.7, 0.95, 0.999])
    g = solve("curvature", gamma1=g1, method="galerkin", terms=1024, **KW)
    fine = solve("curvature", gamma1=g1, method="hp", terms=32, **KW)
    for field in ("opening", "slope", "curvature", "face_strain"):
        a, b = getattr(fine, field)(x), getattr(g, field)(x)
        assert np.allclose(a, b, rtol=0, atol=1e-9 * np.abs(b).max()), field
    (_, x1h, u2h, _), (_, x1g, u2g, _) = fine.faces(65), g.faces(65)
    assert np.allclose(x1h, x1g, atol=1e-10) and np.allclose(u2h, u2g, atol=1e-12)
    ahead = np.array([1.01, 1.5, 3.0])
    assert np.allclose(fine.stress_ahead(ahead), g.stress_ahead(ahead), rtol=1e-8)
    assert fine.crack_volume == pytest.approx(g.crack_volume, rel=1e-10)


@pytest.mark.parametrize("g1", [1e-4, 1e-5])
def test_tol_1e8_is_met_down_to_gamma1_1e5_and_the_estimate_is_honest(g1):
    sol = solve("curvature", gamma1=g1, tol=1e-8, **KW)
    assert sol.method == "hp" and not [m for m in sol.warnings if "not met" in m or "near-singular" in m]
    assert sol.error_estimate <= 1e-8 * abs(sol.tip_curvature)
    fine = solve("curvature", gamma1=g1, method="hp", terms=36, **KW)
    assert abs(sol.tip_curvature - fine.tip_curvature) <= sol.error_estimate + fine.error_estimate
    # the layer: b0 grows like delta^(-3/2) and phi'(1) like delta^(-1/2) (delta ~ zeta2 gamma1 / gamma0)
    assert sol.representation.dist.size - 1 == H.levels_for(H.layer_width(
        0.5 / (1 - 0.33**2), (1 - 0.66) / (2 * 0.67), 0.1, g1)) + 1


def test_residual_by_quadpack_is_small_outside_and_inside_the_layer():
    sol = solve("curvature", gamma1=1e-3, tol=1e-10, **KW)
    assert sol.method == "hp"
    assert sol.residual < 1e-9                      # (0, 0.3, 0.6, 0.9, 0.99), faces stresses O(0.02)
    # in the layer (width 2.6e-3): the b0 w part of psi through its closed form (tested above
    # against QUADPACK), the rest of the density by QUADPACK
    rep, p, s = sol.representation, sol.params, sol.sign
    e = s * p.zeta2 * p.gamma1

    def regular(t):
        t = np.array(t)
        return float(p.zeta1 * rep.slope(t) + e * (rep.shear(t) - rep.b0 * np.sign(t) * H.w(1 - np.abs(t))))
    for x in (0.998, 0.9999, 0.99999):
        res = (p.gamma0 * float(rep.curvature(np.array(x))) + _hilbert(regular, x)
               + e * rep.b0 * float(H.hilbert_w(np.array(1 - x))) + p.sigma)
        assert abs(res) < 1e-9, (x, res)


def test_exponential_convergence_in_the_degree():
    z1, z2 = 0.5 / (1 - 0.33**2), (1 - 0.66) / (2 * 0.67)
    vals = [H.solve_hp_curvature(p, z1, z2, 0.1, 1e-3, 0.02, -1.0)[0].tip_curvature for p in (6, 10, 14, 18, 30)]
    errs = np.abs(np.array(vals[:-1]) - vals[-1])
    assert np.all(errs[:-1] / errs[1:] > 10), errs          # each +4 in p gains more than a digit


def test_release_rate_and_tip_flux_equal_the_global_energy_balance():
    # gamma1 = 1e-3: the balance's 240-point face rule still resolves the layer
    sol = solve("curvature", gamma1=1e-3, method="hp", terms=24, **KW)
    bal = energy_balance(sol)
    assert abs(sol.tip_energy_flux - bal["tip_flux"]) <= max(bal["error_estimate"], 1e-6 * abs(sol.tip_energy_flux))
    assert bal["volume_term"] == pytest.approx(2 * sol.energy_release_rate, rel=1e-6)


def test_printed_formulation_is_refused_by_name():
    with pytest.raises(ValueError, match="formulation 'consistent' only"):
        solve("curvature", gamma1=1e-3, method="hp", formulation="printed", **KW)
    # and auto keeps the series for the printed sign (its k* oscillations span the crack)
    assert solve("curvature", gamma1=1e-2, formulation="printed", tol=1e-6, **KW).method != "hp"
    out = subprocess.run([sys.executable, "-m", "propagate.cli", "solve", "--model", "curvature", "--method", "hp",
                          "--formulation", "printed", "--nu", "0.33", "--sigma", "0.02", "--gamma0", "0.1",
                          "--gamma1", "0.001"], check=False, capture_output=True, text=True)
    assert out.returncode == 2 and "Traceback" not in out.stderr and "formulation" in out.stderr


def test_values_at_nodes_and_tips_are_the_limits_from_nearby_points():
    sol = solve("curvature", gamma1=1e-3, method="hp", terms=24, **KW)
    rep = sol.representation
    node = 1.0 - rep.dist[3]
    for f in (rep.hilbert_slope, rep.hilbert_shear, rep.integral_hilbert_shear, rep.curvature):
        at, near = f(np.array([node, 1.0])), f(np.array([node - 1e-11, 1.0 - 1e-13]))
        assert np.allclose(at[:1], near[:1], rtol=1e-7), f.__name__
    # at the tip: H[phi] and phi' are finite limits; H[phi''] too (its logs cancel, module docstring)
    assert float(rep.hilbert_slope(np.array(1.0))) == pytest.approx(float(rep.hilbert_slope(np.array(1 - 1e-12))),
                                                                    rel=1e-6)
    # H[phi''] is continuous there (its logs cancel, module docstring) and approaches like d^(1/2) ln d
    tip = float(rep.hilbert_shear(np.array(1.0)))
    gaps = [abs(float(rep.hilbert_shear(np.array(1 - d))) - tip) for d in (1e-6, 1e-8, 1e-10)]
    assert all(5 < a / b < 20 for a, b in itertools.pairwise(gaps)), gaps
