"""Extremes: every number either honest or refused (docs/guide/limits.md)."""

import numpy as np
import pytest

from quasistatic import solve


def _met(sol):
    return not any("not met" in w for w in sol.warnings)


def test_thin_surface_layer_default_tol_threshold():
    # auto picks hp on the graded mesh (quasistatic.methods.hpcurvature): the default tol = 1e-10 is met
    # down to gamma0 = gamma1 = 1e-5; at 1e-6 the estimate stagnates at the conditioning floor
    met = solve("curvature", nu=0.33, sigma=0.02, gamma0=1e-5, gamma1=1e-5)
    assert met.method == "hp" and _met(met)
    low = solve("curvature", nu=0.33, sigma=0.02, gamma0=1e-6, gamma1=1e-6)
    assert not _met(low) and any("stagnates" in w for w in low.warnings)
    # the estimate stays honest where tol is missed
    ref = solve("curvature", nu=0.33, sigma=0.02, gamma0=1e-6, gamma1=1e-6, method="hp", terms=40)
    assert abs(low.tip_curvature - ref.tip_curvature) <= low.error_estimate + ref.error_estimate


def test_constant_enriched_meets_1e10_from_gamma_005_and_auto_hp_below():
    assert _met(solve("constant", nu=0.33, sigma=0.02, gamma0=0.05, method="spectral"))
    assert not _met(solve("constant", nu=0.33, sigma=0.02, gamma0=1e-3, method="spectral"))
    auto = solve("constant", nu=0.33, sigma=0.02, gamma0=1e-3)
    assert auto.method == "hp" and _met(auto)


def test_growth_path_tolerance_limit_in_scaled_parameters():
    # a = 3 um and 5.4 um of the decades run (gamma0 = 0.1, gamma1 = 1 in E nm units)
    ok = solve("curvature", nu=0.33, sigma=1.0, gamma0=0.1 / 3000, gamma1=1.0 / 3000**2, tol=1e-8)
    bad = solve("curvature", nu=0.33, sigma=1.0, gamma0=0.1 / 5400, gamma1=1.0 / 5400**2, tol=1e-8)
    assert _met(ok) and not _met(bad)


def test_surface_dominated_curvature_falls_like_inverse_gamma():
    k = [solve("curvature", nu=0.33, sigma=0.02, gamma0=g, gamma1=g).tip_curvature for g in (10, 100, 1000)]
    assert 9.9 < k[0] / k[1] < 10.1 and 9.99 < k[1] / k[2] < 10.01
    assert solve("curvature", nu=0.33, sigma=0.02, gamma0=1000, gamma1=1000).opening_center < 1e-4


@pytest.mark.parametrize("model,kw", [("lefm", {}), ("constant", {"gamma0": 0.1}),
                                      ("curvature", {"gamma0": 0.1, "gamma1": 1.0})])
def test_zero_load_gives_exactly_zero_solution(model, kw):
    sol = solve(model, nu=0.33, sigma=0.0, **kw)
    x = np.linspace(-0.99, 0.99, 11)
    assert np.all(sol.slope(x) == 0) and np.all(sol.opening(x) == 0) and sol.tip_stress == 0
    assert sol.admissible and sol.error_estimate == 0


@pytest.mark.parametrize("model,kw", [("constant", {"gamma0": 0.1}), ("curvature", {"gamma0": 0.1, "gamma1": 1.0})])
def test_tiny_and_huge_loads_scale_to_rounding(model, kw):
    unit = solve(model, nu=0.33, sigma=1.0, terms=32, **kw)
    for s in (1e-100, 1e-12, 1e12, 1e100):                 # the ends of the admissible range
        sol = solve(model, nu=0.33, sigma=s, terms=32, **kw)
        assert abs(sol.tip_slope - s * unit.tip_slope) <= 1e-14 * abs(s * unit.tip_slope) + 0.0
        if model == "curvature":
            assert abs(sol.tip_curvature - s * unit.tip_curvature) <= 1e-14 * abs(s * unit.tip_curvature)
        # the estimate is a difference of nearly equal numbers: it is exact to eps * |q|
        q = abs(unit.tip_curvature if model == "curvature" else unit.tip_slope)
        assert abs(sol.error_estimate - s * unit.error_estimate) <= 1e-14 * s * q


@pytest.mark.parametrize("name,value", [("sigma", 1e-200), ("sigma", 1e101), ("sigma", 1e308), ("gamma0", 1e150),
                                        ("gamma1", 1e-120)])
def test_scaled_parameters_outside_the_representable_range_are_refused_by_name(name, value):
    kw = {"nu": 0.33, "sigma": 0.02, "gamma0": 0.1, "gamma1": 1.0, name: value}
    with pytest.raises(ValueError, match=f"{name} .scaled. must be 0 or of magnitude"):
        solve("curvature", **kw)


def test_closing_load_is_flagged():
    sol = solve("curvature", nu=0.33, sigma=-0.02, gamma0=0.1, gamma1=1.0)
    assert not sol.admissible and "closing load" in sol.admissibility_reason
    assert any("closing load" in w for w in sol.warnings)


def test_incompressible_limit_tends_to_constant_tension():
    """nu -> 1/2: zeta2 -> 0, the curvature term leaves (3.61)."""
    x = np.linspace(-0.8, 0.8, 9)
    const = solve("constant", nu=0.4999, sigma=0.02, gamma0=0.1)
    d = []
    for nu in (0.49, 0.499, 0.4999):
        sol = solve("curvature", nu=nu, sigma=0.02, gamma0=0.1, gamma1=1.0)
        d.append(np.abs(sol.opening(x) - const.opening(x)).max())
    assert d[0] > d[1] > d[2]
    k = [solve("curvature", nu=nu, sigma=0.02, gamma0=0.1, gamma1=1.0).tip_curvature for nu in (0.49, 0.499, 0.4999)]
    assert k[0] < k[1] < k[2]


def test_auxetic_limit_is_benign():
    sol = solve("curvature", nu=-0.999, sigma=0.02, gamma0=0.1, gamma1=1.0)
    assert _met(sol) and sol.admissible and sol.condition_number < 1e3


def test_condition_number_growth_with_resolution():
    conds = [solve("curvature", nu=0.33, sigma=0.02, gamma0=0.1, gamma1=1.0, method="spectral", terms=k)
             .condition_number for k in (64, 256, 1024)]
    assert conds[2] < 1e4 and conds[1] / conds[0] < 8 and conds[2] / conds[1] < 8
    s = [solve("curvature", nu=0.33, sigma=0.02, gamma0=0.1, gamma1=1.0, method="spline", nodes=n)
         .condition_number for n in (32, 64, 128)]
    assert 4 < s[1] / s[0] < 16 and 4 < s[2] / s[1] < 16


@pytest.mark.parametrize("g1", [0.1, 0.5, 2.0])
def test_solver_reports_near_singularity_next_to_every_singular_curve(g1):
    from quasistatic import singular_points
    pts = singular_points(g1, 0.33, (0.0, 2.0))
    assert pts.size >= 1
    for s in pts:
        sol = solve("curvature", nu=0.33, sigma=0.02, gamma0=float(s) * (1 + 1e-10), gamma1=g1,
                    formulation="printed", terms=256)
        assert sol.near_singular and not sol.admissible, (g1, s)
        mid = solve("curvature", nu=0.33, sigma=0.02, gamma0=float(s) * (1 + 1e-3), gamma1=g1,
                    formulation="printed", terms=256)
        assert not mid.near_singular


def test_tol_loop_stops_where_the_estimate_stagnates_and_the_estimate_still_bounds_the_error():
    """The enriched series at gamma0 = 0.01 cannot reach tol = 1e-10 (the tip expansion's terms grow
    like (zeta/gamma)^k; auto picks hp there): the loop stops doubling once the estimate
    stagnates, says so, and the estimate covers the change to the largest resolution."""
    sol = solve("constant", nu=0.33, sigma=0.02, gamma0=0.01, tol=1e-10, method="spectral")
    assert any("stagnates" in w for w in sol.warnings) and sol.resolution < 1024
    ref = solve("constant", nu=0.33, sigma=0.02, gamma0=0.01, terms=1024, method="spectral")
    assert abs(sol.tip_slope - ref.tip_slope) <= sol.error_estimate


def test_near_singular_and_closing_solutions_raise_a_solution_warning_and_repr_is_short():
    from quasistatic import SolutionWarning, singular_points
    g0 = float(singular_points(1.0, 0.33, (0.0, 1.0))[0])
    with pytest.warns(SolutionWarning, match="near-singular"):
        sol = solve("curvature", nu=0.33, sigma=0.02, gamma0=g0 + 1e-9, gamma1=1.0, formulation="printed", terms=128)
    assert sol.near_singular
    with pytest.warns(SolutionWarning, match="closing"):
        solve("constant", nu=0.33, sigma=-0.02, gamma0=0.1)
    r = repr(solve("curvature", nu=0.33, sigma=0.02, gamma0=0.1, gamma1=1.0))
    assert r.startswith("Solution(model='curvature'") and len(r) < 250 and "tip_curvature=" in r
    faces = solve("lefm", nu=0.3, sigma=0.1).faces(11)
    assert faces.X1.shape == (11,) and faces.x2_lower[5] == -faces.x2_upper[5]
    t = solve("constant", nu=0.3, sigma=0.1, gamma0=0.1).face_traction([0.5])
    assert t.sigma12[0] == 0.0 and t.sigma22 is t[1]


@pytest.mark.parametrize("model,kw", [("curvature", {"gamma0": 0.1, "gamma1": 1.0}), ("constant", {"gamma0": 0.1})])
def test_mean_stress_far_ahead_tends_to_the_far_field_without_warnings(model, kw):
    # sigma22 -> sigma far from the crack; rho = x - sqrt(x^2 - 1) cancelled to 0 at x = 1e8 (log 0)
    import warnings
    sol = solve(model, nu=0.33, sigma=0.02, **kw)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        mean, err = sol.mean_stress_ahead(1e8)
        far = sol.stress_ahead([1e8, 1e12])
    assert np.isfinite(mean) and np.isfinite(err)
    assert abs(mean - 0.02) < 1e-5 and np.allclose(far, 0.02, rtol=1e-9, atol=0)
