"""Steigmann-Ogden faces: reciprocity, the energy identity, limits, a second method, orders."""

import math

import numpy as np
import pytest
from scipy import integrate

from quasistatic import solve
from quasistatic.methods.steigmann_series import _hilbert_matrix, solve_series
from quasistatic.models.steigmann_ogden import check_parameters
from quasistatic.reciprocity import reciprocity
from quasistatic.solve import solve_steigmann_ogden

SETS = [
    {"gamma0": 0.1, "stretching": 0.0, "bending": 0.01},
    {"gamma0": 0.1, "stretching": 0.1, "bending": 0.01},
    {"gamma0": 0.05, "stretching": 0.3, "bending": 0.003},
    {"gamma0": 0.1, "stretching": 0.1, "bending": 0.0},
]


def test_hilbert_transform_of_chebyshev_polynomials_S8_matches_quadpack():
    theta = np.array([0.3, 1.1, 2.0])
    h = _hilbert_matrix(tuple(theta), 7)
    for n in (1, 4, 7):
        for j, x in enumerate(np.cos(theta)):
            v, _ = integrate.quad(lambda r, n=n: math.cos(n * math.acos(r)), -1, 1, weight="cauchy", wvar=x)
            assert h[j, n] == pytest.approx(v / math.pi, abs=1e-13)


@pytest.mark.parametrize("method", ["spectral", "galerkin"])
@pytest.mark.parametrize("kw", SETS)
def test_reciprocity_holds_to_solver_accuracy(kw, method):
    # the energy issue's Betti diagnostic: int p_A u_B = int p_B u_A for two face pressures
    rec = reciprocity("steigmann-ogden", nu=0.3, method=method, terms=64, **kw)
    assert rec.asymmetry < 1e-7 and rec.asymmetry <= 10 * rec.error_estimate + 1e-12
    # the dissertation's curvature tension at the same gamma0 is not reciprocal (docs/energy.md)
    assert reciprocity("curvature", nu=0.3, gamma0=0.1, gamma1=0.01).asymmetry > 1e-3


@pytest.mark.parametrize("nu", [0.0, 0.3, 0.45])
@pytest.mark.parametrize("kw", SETS[:3])
def test_release_rate_equals_bulk_flux_plus_surface_flux_S11(nu, kw):
    sol = solve_steigmann_ogden(nu=nu, sigma=0.01, tol=1e-9, **kw)
    total = sol.tip_energy_flux + sol.surface_flux
    assert sol.energy_release_rate == pytest.approx(total, rel=2e-6)
    if kw["stretching"] and nu:
        # the compliance rate alone (E1) misses the work of the far-field stretch of the faces (S10)
        assert abs(sol.tip_values["compliance_release_rate"] - total) > 1e-4 * total


def _release_rate_by_finite_differences(nu, sigma, g0, cs, chi, k, h=1e-5) -> float:
    """(S10) by a central difference in ``a`` of the potential's ``a``-dependent parts, dimensional:
    ``Delta V(a)`` and ``int w`` over the faces of problems resolved at ``a (1 +- h)``."""
    def released_energy_terms(a):
        rep = solve_series(check_parameters(nu, sigma, g0 / a, cs / a, chi / a**3), k)[0]
        return a * a * rep.crack_volume, a * math.pi * rep.d[0] / 2.0

    (v1, j1), (v0, j0) = released_energy_terms(1 + h), released_energy_terms(1 - h)
    w_far = -nu * (1 + nu) * sigma
    return sigma / 4 * (v1 - v0) / (2 * h) - 0.5 * cs * w_far * (j1 - j0) / (2 * h)


def test_release_rate_tangent_equals_finite_differences_of_resolved_problems():
    nu, sigma, g0, cs, chi, k = 0.3, 0.01, 0.1, 0.1, 0.01, 64
    sol = solve_steigmann_ogden(nu=nu, sigma=sigma, gamma0=g0, stretching=cs, bending=chi, terms=k)
    assert sol.energy_release_rate == pytest.approx(_release_rate_by_finite_differences(nu, sigma, g0, cs, chi, k),
                                                    rel=1e-8)


def test_without_stretching_and_bending_it_is_the_constant_tension_model():
    so = solve_steigmann_ogden(nu=0.3, sigma=0.01, gamma0=0.1, tol=1e-8)
    const = solve("constant", nu=0.3, sigma=0.01, gamma0=0.1, tol=1e-11)
    assert so.tip_slope == pytest.approx(const.tip_slope, abs=4 * so.error_estimate + 1e-12)
    assert so.energy_release_rate == pytest.approx(const.energy_release_rate, rel=1e-5)


def test_gurtin_murdoch_case_two_methods_agree_within_their_estimates():
    kw = {"nu": 0.3, "sigma": 0.01, "gamma0": 0.1, "stretching": 0.1}
    a = solve_steigmann_ogden(**kw)
    b = solve_steigmann_ogden(method="galerkin", **kw)
    assert abs(a.tip_slope - b.tip_slope) <= 2 * (a.error_estimate + b.error_estimate)
    assert a.energy_release_rate == pytest.approx(b.energy_release_rate, rel=1e-8)


def test_bending_case_two_methods_agree():
    kw = {"nu": 0.3, "sigma": 0.01, "gamma0": 0.1, "stretching": 0.1, "bending": 0.01}
    a, b = solve_steigmann_ogden(**kw), solve_steigmann_ogden(method="galerkin", **kw)
    assert a.tip_curvature == pytest.approx(b.tip_curvature, rel=1e-9)
    assert a.tip_slope == 0.0 and abs(a.representation.face_strain(1.0)) < 1e-12       # (S3)


def test_all_surface_parameters_to_zero_recover_lefm():
    lefm = 0.01 / (1 / (2 * (1 - 0.3**2)))
    gaps = []
    for eps in (1e-1, 1e-2, 1e-3):
        sol = solve_steigmann_ogden(nu=0.3, sigma=0.01, gamma0=eps, stretching=eps, bending=eps**3, terms=128)
        gaps.append(abs(float(sol.opening(0.0)) - lefm) / lefm)
    assert gaps[0] > gaps[1] > gaps[2] and gaps[2] < 0.03


def test_observed_convergence_orders():
    def diffs(kw, key):
        vals = [solve_steigmann_ogden(nu=0.3, sigma=0.01, terms=k, **kw).tip_values[key] for k in (8, 16, 32, 64)]
        d = np.abs(np.diff(vals))
        return np.log2(d[:-1] / d[1:])
    assert np.all(diffs(SETS[1], "tip_curvature") > 3.0)            # measured about 4
    assert np.all(np.abs(diffs(SETS[3], "tip_slope") - 2.0) < 0.5)   # log-singular, like (3.52)


def test_conditioning_over_the_parameter_plane_has_no_singular_set():
    conds = []
    for cs in np.geomspace(1e-3, 10, 5):
        for chi in np.geomspace(1e-5, 1, 5):
            sol = solve_steigmann_ogden(nu=0.3, sigma=0.01, gamma0=0.1, stretching=cs, bending=chi, terms=32)
            conds.append(sol.condition_number)
            assert sol.admissible, (cs, chi)
    assert max(conds) < 1e12


@pytest.mark.parametrize("kw, key", [({"stretching": -1.0}, "stretching"), ({"bending": math.nan}, "bending"),
                                     ({"gamma0": 0.0}, "gamma0")])
def test_bad_parameters_name_the_key(kw, key):
    args = {"nu": 0.3, "sigma": 0.01, "gamma0": 0.1, **kw}
    with pytest.raises(ValueError, match=key):
        solve_steigmann_ogden(**args)


@pytest.mark.parametrize("nu", [0.0, 0.3])
def test_gurtin_murdoch_energy_identity_holds_within_the_estimates(nu):
    # chi = 0: phi(1) != 0 and phi' is log-singular, so everything converges like K^-2; the released
    # energy still equals the bulk flux plus the strings' flux gamma0 phi(1)^2 within the estimates
    sol = solve_steigmann_ogden(nu=nu, sigma=0.01, gamma0=0.1, stretching=0.1, terms=256)
    e = sol.error_estimates
    gap = abs(sol.energy_release_rate - sol.tip_energy_flux - sol.surface_flux)
    assert gap <= e["energy_release_rate"] + e["tip_energy_flux"] + e["surface_flux"]
    assert gap < 1e-3 * sol.energy_release_rate


def test_large_stretching_moduli_make_g_negative_under_tension_by_finite_differences_and_say_so():
    # G of (S10) against a central difference of the dimensional energy terms in a (as above), at the
    # parameters of issue 25 where the new faces' pre-strain energy outweighs the compliance part
    nu, sigma, g0, cs, chi, k = 0.45, 1.0, 1.0, 10.0, 0.1, 64
    sol = solve_steigmann_ogden(nu=nu, sigma=sigma, gamma0=g0, stretching=cs, bending=chi, terms=k)
    fd = _release_rate_by_finite_differences(nu, sigma, g0, cs, chi, k)
    assert sol.energy_release_rate == pytest.approx(fd, rel=1e-7)
    assert sol.energy_release_rate == pytest.approx(-0.0271, abs=5e-5)
    assert sol.tip_values["compliance_release_rate"] > 0.3
    assert any("G = " in w and "<= 0 under tension" in w for w in sol.warnings)
    assert not any("<= 0 under tension" in w for w in solve_steigmann_ogden(nu=0.3, sigma=0.01, gamma0=0.1,
                                                                             stretching=0.1, bending=0.01).warnings)
