"""Weighted Chebyshev method for (3.61): independent checks of the exact solution."""

import numpy as np
import pytest

from quasistatic import solve

PARAMS = [(0.05, 0.9, 0.01), (0.1, 1.0, 0.02), (0.2, 1.1, 0.04)]


@pytest.mark.parametrize("formulation", ["printed", "consistent"])
@pytest.mark.parametrize("g0,g1,sigma", PARAMS)
def test_collocation_and_galerkin_agree_on_tip_curvature(formulation, g0, g1, sigma):
    kw = {"nu": 0.33, "sigma": sigma, "gamma0": g0, "gamma1": g1, "formulation": formulation}
    a = solve("curvature", method="spectral", terms=256, **kw)
    b = solve("curvature", method="galerkin", terms=256, **kw)
    assert abs(a.tip_curvature - b.tip_curvature) < 1e-10 * abs(a.tip_curvature)
    assert abs(a.tip_stress - b.tip_stress) < 1e-10 * abs(a.tip_stress)
    assert abs(a.b0 - b.b0) < 1e-10 * abs(a.b0)
    # the direct coefficient sum converges only at second order, the equation form (B0) at fourth
    assert abs(a.representation.b0 - a.b0) > 100 * abs(a.b0 - b.b0)


@pytest.mark.parametrize("method", ["spectral", "galerkin"])
@pytest.mark.parametrize("formulation", ["printed", "consistent"])
def test_residual_by_quadpack_vanishes_with_resolution(formulation, method):
    res = []
    for k in (16, 256):
        sol = solve("curvature", nu=0.33, sigma=0.02, gamma0=0.1, gamma1=1.0,
                    formulation=formulation, terms=k, method=method)
        res.append(sol.residual)
    assert res[1] < res[0] / 100 and res[1] < 1e-7


def test_boundary_conditions_and_symmetry_built_in():
    sol = solve("curvature", nu=0.33, sigma=0.02, gamma0=0.1, gamma1=1.0, terms=32, method="spectral")
    x = np.linspace(0.0, 1.0, 11)
    assert abs(sol.slope(np.array(1.0))) < 1e-15 and abs(sol.slope(np.array(-1.0))) < 1e-15
    assert np.allclose(sol.slope(-x), -sol.slope(x), atol=1e-16)
    assert abs(sol.opening(np.array(1.0))) < 1e-15
    # the derivatives are consistent with one another (centred differences)
    xi, e = np.linspace(-0.9, 0.9, 7), 1e-6
    assert np.allclose((sol.slope(xi + e) - sol.slope(xi - e)) / (2 * e), sol.curvature(xi), atol=1e-8)
    assert np.allclose((sol.curvature(xi + e) - sol.curvature(xi - e)) / (2 * e),
                       sol.representation.shear(xi), atol=1e-7)


@pytest.mark.parametrize("method", ["spectral", "galerkin"])
def test_tip_curvature_and_b0_converge_at_fourth_order_coefficient_sum_at_second(method):
    kw = {"nu": 0.33, "sigma": 0.02, "gamma0": 0.1, "gamma1": 1.0, "formulation": "printed", "method": method}
    q = {k: solve("curvature", terms=k, **kw) for k in (16, 32, 64, 1024)}
    e = {k: abs(q[k].tip_curvature - q[1024].tip_curvature) for k in (16, 32, 64)}
    assert 12 < e[16] / e[32] < 20 and 12 < e[32] / e[64] < 20
    eb = {k: abs(q[k].b0 - q[1024].b0) for k in (16, 32, 64)}
    assert 8 < eb[16] / eb[32] and 8 < eb[32] / eb[64]
    es = {k: abs(q[k].representation.b0 - q[1024].b0) for k in (16, 32, 64)}
    assert 3 < es[16] / es[32] < 5 and 3 < es[32] / es[64] < 5


def test_stress_ahead_has_the_reported_intensity():
    sol = solve("curvature", nu=0.33, sigma=0.02, gamma0=0.1, gamma1=1.0, terms=128, method="spectral")
    r = np.array([1e-4, 1e-5])
    k = sol.stress_ahead(1 + r) * np.sqrt(2 * np.pi * r)
    assert abs(k[1] - sol.stress_intensity) < abs(k[0] - sol.stress_intensity)
    assert abs(k[1] - sol.stress_intensity) < 2e-2 * abs(sol.stress_intensity)


def test_printed_exact_solution_interpenetrates_at_table_3_2_parameters():
    # every (gamma0, gamma1) of Table 3.2; the problem is linear in sigma, so one sigma suffices
    for g0, g1 in [(g0, g1) for g0 in (0.05, 0.1, 0.2) for g1 in (0.9, 1.0, 1.1)]:
        sol = solve("curvature", nu=0.33, sigma=0.02, gamma0=g0, gamma1=g1, formulation="printed")
        assert not sol.admissible and sol.min_opening < 0 and "interpenetrate" in sol.admissibility_reason


def test_consistent_solution_opens_at_table_3_2_parameters():
    for g0, g1 in [(0.05, 0.9), (0.1, 1.0), (0.2, 1.1)]:
        sol = solve("curvature", nu=0.33, sigma=0.02, gamma0=g0, gamma1=g1)
        assert sol.admissible and sol.min_opening >= 0 and sol.tip_curvature > 0


@pytest.mark.parametrize("method", ["spectral", "galerkin"])
def test_error_estimate_bounds_true_error_in_tol_mode(method):
    for formulation in ("printed", "consistent"):
        for g0, g1, sigma in PARAMS:
            kw = {"nu": 0.33, "sigma": sigma, "gamma0": g0, "gamma1": g1, "formulation": formulation}
            sol = solve("curvature", tol=1e-8, method=method, **kw)
            ref = solve("curvature", terms=1024, method="spectral", **kw)
            err = abs(sol.tip_curvature - ref.tip_curvature)
            assert err <= sol.error_estimate <= 1e-8 * abs(sol.tip_curvature)


def test_face_strain_from_equation_agrees_with_direct_hilbert_sum_inside():
    from quasistatic import fields
    sol = solve("curvature", nu=0.33, sigma=0.02, gamma0=0.1, gamma1=1.0, terms=512, method="spectral")
    x = np.linspace(-0.9, 0.9, 7)
    args = (sol.model, sol.params, sol.sign, sol.representation, x)
    assert np.allclose(fields.shear_hilbert(*args, faces=True), fields.shear_hilbert(*args), atol=1e-7)


def test_face_displacement_derivative_is_face_strain():
    from quasistatic import fields
    sol = solve("curvature", nu=0.33, sigma=0.02, gamma0=0.1, gamma1=1.0, terms=64, method="spectral")
    x, e = np.linspace(-0.95, 0.95, 7), 1e-6
    u = lambda t: fields.face_displacement(sol.model, sol.params, sol.sign, sol.representation, t)
    assert np.allclose((u(x + e) - u(x - e)) / (2 * e), sol.face_strain(x), atol=1e-8)


EXTRA_SETS = [  # (nu, gamma0, gamma1): nu from 0 to 0.45, gamma from 0.001 to 10
    (0.0, 0.1, 1.0), (0.1, 0.01, 0.5), (0.2, 1.0, 1.0), (0.25, 0.001, 0.01), (0.3, 0.5, 5.0),
    (0.45, 0.1, 0.1), (0.33, 10.0, 10.0), (0.4, 1.0, 2.0), (0.15, 0.001, 1.0), (0.33, 0.3, 3.0),
    (0.0, 5.0, 10.0), (0.45, 0.01, 10.0),
]
TABLE_SETS = [(0.33, g0, g1) for g0 in (0.05, 0.1, 0.2) for g1 in (0.9, 1.0, 1.1)]


@pytest.mark.parametrize("formulation", ["consistent", "printed"])
@pytest.mark.parametrize("nu,g0,g1", TABLE_SETS + EXTRA_SETS)
def test_two_independent_methods_agree_to_1e10_on_tip_quantities(formulation, nu, g0, g1):
    kw = {"nu": nu, "sigma": 0.02, "gamma0": g0, "gamma1": g1, "formulation": formulation}
    a = solve("curvature", method="spectral", terms=1024, **kw)
    b = solve("curvature", method="galerkin", terms=512, **kw)
    assert not a.near_singular and not b.near_singular
    for q in ("tip_curvature", "tip_stress", "b0", "stress_intensity"):
        va, vb = getattr(a, q), getattr(b, q)
        assert abs(va - vb) <= 1e-10 * abs(va), q
    # the flux (E8) and G are quadratic in the solution: relative difference twice that of b0
    for q in ("tip_energy_flux", "energy_release_rate"):
        va, vb = getattr(a, q), getattr(b, q)
        assert abs(va - vb) <= 2e-10 * abs(va), q
    sa, sb = (float(s.face_strain(np.array(1.0))) for s in (a, b))
    assert abs(sa - sb) <= 1e-10 * max(abs(sa), 1.0)


def test_consistent_formulation_has_no_singular_point_and_opens():
    from quasistatic import singular_points
    for nu in (0.0, 0.2, 0.33, 0.45):
        for g1 in (0.001, 0.01, 0.1, 1.0, 10.0):
            assert singular_points(g1, nu, (0.0, 100.0), formulation="consistent").size == 0
    for nu in (0.0, 0.33, 0.45):
        for g0 in (0.001, 0.1, 1.0, 10.0):
            for g1 in (0.001, 0.1, 1.0, 10.0):
                sol = solve("curvature", nu=nu, sigma=0.02, gamma0=g0, gamma1=g1, tol=1e-6)
                assert sol.admissible and sol.min_opening >= 0 and sol.tip_curvature > 0, (nu, g0, g1)


def test_singular_points_of_printed_formulation_match_readme_and_solver_warns():
    from quasistatic import singular_points
    pts = singular_points(1.0, 0.33, (0.0, 2.0))
    assert pts.size == 2 and 0.7 < pts[0] < 0.72 and 1.62 < pts[1] < 1.64
    finer = singular_points(1.0, 0.33, (0.0, 2.0), terms=256)
    assert np.allclose(pts, finer, atol=1e-8)
    near = solve("curvature", nu=0.33, sigma=0.02, gamma0=float(pts[0]) + 1e-9, gamma1=1.0,
                 formulation="printed", terms=128)
    assert near.near_singular and not near.admissible
    assert any("near-singular" in w for w in near.warnings)
    away = solve("curvature", nu=0.33, sigma=0.02, gamma0=0.4, gamma1=1.0, formulation="printed", terms=128)
    assert not away.near_singular and near.condition_number > 1e4 * away.condition_number


def test_closed_form_hilbert_transform_ahead_equals_graded_quadrature():
    from quasistatic.fields import hilbert_outside_by_quadrature
    for fm in ("consistent", "printed"):
        rep = solve("curvature", nu=0.33, sigma=1.0, gamma0=0.1, gamma1=1.0, formulation=fm).representation
        x = np.array([1 + 1e-8, 1 + 1e-4, 1.01, 1.5, 3.0, -2.0])
        exact, quad = rep.hilbert_slope_outside(x), hilbert_outside_by_quadrature(rep, x)
        assert np.allclose(exact, quad, rtol=1e-12, atol=0)


def test_determinant_sign_changes_exactly_at_the_eigenvalues_of_the_pencil():
    """The public sign tracker (used by the growth loops) flips at the singular points that the
    generalized eigenproblem finds, and nowhere else on the interval."""
    from quasistatic import determinant_sign, singular_points
    pts = singular_points(1.0, 0.33, (0.0, 2.0))
    grid = np.sort(np.concatenate([np.linspace(0.0, 2.0, 41), pts - 1e-7, pts + 1e-7]))
    signs = np.array([determinant_sign(g, 1.0, 0.33, "printed") for g in grid])
    flips = grid[:-1][signs[1:] != signs[:-1]]
    assert flips.size == pts.size
    assert np.allclose(flips, pts - 1e-7, atol=1e-9)
