"""Weighted Chebyshev method for (3.61): independent checks of the exact solution."""

import numpy as np
import pytest

from quasistatic import solve
from quasistatic.residual import residual_at

PARAMS = [(0.05, 0.9, 0.01), (0.1, 1.0, 0.02), (0.2, 1.1, 0.04)]


@pytest.mark.parametrize("formulation", ["printed", "consistent"])
@pytest.mark.parametrize("g0,g1,sigma", PARAMS)
def test_collocation_and_galerkin_agree_on_tip_curvature(formulation, g0, g1, sigma):
    kw = dict(nu=0.33, sigma=sigma, gamma0=g0, gamma1=g1, formulation=formulation)
    a = solve("curvature", method="spectral", terms=256, **kw)
    b = solve("curvature", method="galerkin", terms=256, **kw)
    assert abs(a.tip_curvature - b.tip_curvature) < 1e-10 * abs(a.tip_curvature)
    assert abs(a.tip_stress - b.tip_stress) < 1e-10 * abs(a.tip_stress)
    # b0 converges only at second order: the two agree within their own estimates
    assert abs(a.b0 - b.b0) <= a.error_estimates["b0"] + b.error_estimates["b0"]


@pytest.mark.parametrize("formulation", ["printed", "consistent"])
def test_residual_by_quadpack_vanishes_with_resolution(formulation):
    res = []
    for k in (16, 256):
        sol = solve("curvature", nu=0.33, sigma=0.02, gamma0=0.1, gamma1=1.0,
                    formulation=formulation, terms=k)
        res.append(sol.residual)
    assert res[1] < res[0] / 100 and res[1] < 1e-7


def test_boundary_conditions_and_symmetry_built_in():
    sol = solve("curvature", nu=0.33, sigma=0.02, gamma0=0.1, gamma1=1.0, terms=32)
    x = np.linspace(0.0, 1.0, 11)
    assert abs(sol.slope(np.array(1.0))) < 1e-15 and abs(sol.slope(np.array(-1.0))) < 1e-15
    assert np.allclose(sol.slope(-x), -sol.slope(x), atol=1e-16)
    assert abs(sol.opening(np.array(1.0))) < 1e-15
    # the derivatives are consistent with one another (centred differences)
    xi, e = np.linspace(-0.9, 0.9, 7), 1e-6
    assert np.allclose((sol.slope(xi + e) - sol.slope(xi - e)) / (2 * e), sol.curvature(xi), atol=1e-8)
    assert np.allclose((sol.curvature(xi + e) - sol.curvature(xi - e)) / (2 * e),
                       sol.representation.shear(xi), atol=1e-7)


def test_tip_curvature_converges_at_fourth_order_b0_at_second():
    kw = dict(nu=0.33, sigma=0.02, gamma0=0.1, gamma1=1.0, formulation="printed")
    q = {k: solve("curvature", terms=k, **kw) for k in (16, 32, 64, 1024)}
    e = {k: abs(q[k].tip_curvature - q[1024].tip_curvature) for k in (16, 32, 64)}
    assert 12 < e[16] / e[32] < 20 and 12 < e[32] / e[64] < 20
    eb = {k: abs(q[k].b0 - q[1024].b0) for k in (16, 32, 64)}
    assert 3 < eb[16] / eb[32] < 5 and 3 < eb[32] / eb[64] < 5


def test_stress_ahead_has_the_reported_intensity():
    sol = solve("curvature", nu=0.33, sigma=0.02, gamma0=0.1, gamma1=1.0, terms=128)
    r = np.array([1e-4, 1e-5])
    k = sol.stress_ahead(1 + r) * np.sqrt(2 * np.pi * r)
    assert abs(k[1] - sol.stress_intensity) < abs(k[0] - sol.stress_intensity)
    assert abs(k[1] - sol.stress_intensity) < 2e-2 * abs(sol.stress_intensity)


def test_printed_exact_solution_interpenetrates_at_table_3_2_parameters():
    for g0, g1 in [(0.05, 0.9), (0.1, 1.0), (0.2, 1.1)]:
        sol = solve("curvature", nu=0.33, sigma=0.02, gamma0=g0, gamma1=g1, formulation="printed")
        assert not sol.admissible and sol.min_opening < 0 and "interpenetrate" in sol.admissibility_reason


def test_consistent_solution_opens_at_table_3_2_parameters():
    for g0, g1 in [(0.05, 0.9), (0.1, 1.0), (0.2, 1.1)]:
        sol = solve("curvature", nu=0.33, sigma=0.02, gamma0=g0, gamma1=g1)
        assert sol.admissible and sol.min_opening >= 0 and sol.tip_curvature > 0


def test_error_estimate_bounds_true_error_in_tol_mode():
    for formulation in ("printed", "consistent"):
        for g0, g1, sigma in PARAMS:
            kw = dict(nu=0.33, sigma=sigma, gamma0=g0, gamma1=g1, formulation=formulation)
            sol = solve("curvature", tol=1e-8, **kw)
            ref = solve("curvature", terms=1024, **kw)
            err = abs(sol.tip_curvature - ref.tip_curvature)
            assert err <= sol.error_estimate <= 1e-8 * abs(sol.tip_curvature)


def test_face_strain_from_equation_agrees_with_direct_hilbert_sum_inside():
    from quasistatic import fields
    sol = solve("curvature", nu=0.33, sigma=0.02, gamma0=0.1, gamma1=1.0, terms=512)
    x = np.linspace(-0.9, 0.9, 7)
    args = (sol.model, sol.params, sol.sign, sol.representation, x)
    assert np.allclose(fields.shear_hilbert(*args, faces=True), fields.shear_hilbert(*args), atol=1e-7)


def test_face_displacement_derivative_is_face_strain():
    from quasistatic import fields
    sol = solve("curvature", nu=0.33, sigma=0.02, gamma0=0.1, gamma1=1.0, terms=64)
    x, e = np.linspace(-0.95, 0.95, 7), 1e-6
    u = lambda t: fields.face_displacement(sol.model, sol.params, sol.sign, sol.representation, t)  # noqa: E731
    assert np.allclose((u(x + e) - u(x - e)) / (2 * e), sol.face_strain(x), atol=1e-8)
