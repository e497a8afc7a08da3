"""Property-based tests (hypothesis) over the API's parameter space."""

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from quasistatic import solve

nus = st.floats(min_value=0.0, max_value=0.45)
gammas = st.floats(min_value=0.01, max_value=10.0)
sigmas = st.floats(min_value=1e-4, max_value=0.1)
formulations = st.sampled_from(["consistent", "printed"])
SETTINGS = settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@SETTINGS
@given(nu=nus, g0=gammas, g1=gammas, s=sigmas, f=formulations, scale=st.floats(0.1, 10.0))
def test_linear_in_sigma(nu, g0, g1, s, f, scale):
    a = solve("curvature", nu=nu, sigma=s, gamma0=g0, gamma1=g1, formulation=f, terms=32)
    b = solve("curvature", nu=nu, sigma=s * scale, gamma0=g0, gamma1=g1, formulation=f, terms=32)
    x = np.linspace(-0.95, 0.95, 9)
    assert np.allclose(b.slope(x), scale * a.slope(x), rtol=1e-9, atol=1e-14 * scale * s)
    assert np.isclose(b.tip_curvature, scale * a.tip_curvature, rtol=1e-9, atol=1e-300)


@SETTINGS
@given(nu=nus, g0=gammas, g1=gammas, s=sigmas, f=formulations)
def test_odd_slope_even_opening_zero_at_tips(nu, g0, g1, s, f):
    sol = solve("curvature", nu=nu, sigma=s, gamma0=g0, gamma1=g1, formulation=f, terms=32)
    x = np.linspace(0.0, 1.0, 11)
    assert np.allclose(sol.slope(-x), -sol.slope(x), atol=1e-15 * max(1.0, abs(sol.tip_curvature)))
    assert np.allclose(sol.opening(-x), sol.opening(x), rtol=1e-12, atol=1e-18)
    assert abs(sol.opening(np.array(1.0))) < 1e-14 * max(abs(sol.opening_center), 1e-300) + 1e-300


@SETTINGS
@given(a=st.floats(0.5, 1000.0), g0=st.floats(0.01, 10.0), g1=st.floats(0.01, 10.0),
       E=st.floats(1.0, 1e3), s=st.floats(1e-4, 0.05))
def test_dimensional_growth_solve_equals_scaled_solve(a, g0, g1, E, s):
    """The growth loop's solve at half-length a (dimensional) is the scaled solve (README, Scaling)."""
    from propagate.drivers.levels import QuasiStaticSimulation
    from propagate.scene import parse_scene
    text = f"""
[material]
E = {E!r}
nu = 0.3
[surface]
model = "curvature"
gamma0 = {g0 * E * a!r}
gamma1 = {g1 * E * a * a!r}
[crack]
a0 = {a!r}
da = {0.01 * a!r}
[load]
values = [{s * E!r}]
[criterion]
kind = "ccts"
sigma_crit = 1.0
[stop]
max_half_length = {2 * a!r}
[numerics]
terms = 32
"""
    sim = QuasiStaticSimulation(parse_scene(text))
    ts, _ = sim._state(0, 0)
    direct = solve("curvature", nu=0.3, sigma=1.0, gamma0=g0, gamma1=g1, terms=32)
    assert np.isclose(ts.t1, direct.tip_stress, rtol=1e-7)
    assert np.isclose(ts.kappa1, direct.tip_curvature, rtol=1e-7)


@SETTINGS
@given(nu=nus, g0=gammas, g1=gammas, s=sigmas, f=formulations)
def test_admissibility_flag_agrees_with_profile(nu, g0, g1, s, f):
    sol = solve("curvature", nu=nu, sigma=s, gamma0=g0, gamma1=g1, formulation=f, terms=64)
    x = np.linspace(-0.999, 0.999, 2001)
    u2 = sol.opening(x)
    negative = u2.min() < -1e-9 * np.abs(u2).max() or sol.tip_curvature < 0
    if not sol.near_singular:
        assert sol.admissible == (not negative)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(nu=nus, g0=st.floats(0.05, 5.0), g1=st.floats(0.1, 5.0), s=sigmas, f=formulations,
       method=st.sampled_from(["spectral", "galerkin"]))
def test_error_estimate_bounds_error_against_finer_solve(nu, g0, g1, s, f, method):
    kw = {"nu": nu, "sigma": s, "gamma0": g0, "gamma1": g1, "formulation": f}
    sol = solve("curvature", method=method, terms=32, **kw)
    fine = solve("curvature", method="spectral", terms=1024, **kw)
    if not (sol.near_singular or fine.near_singular):
        assert abs(sol.tip_curvature - fine.tip_curvature) <= sol.error_estimate


@settings(max_examples=60, deadline=None)
@given(g=st.floats(0.01, 10.0), s=sigmas, nu=nus)
def test_constant_model_estimate_bounds_error(g, s, nu):
    sol = solve("constant", nu=nu, sigma=s, gamma0=g, terms=32, method="spectral")
    fine = solve("constant", nu=nu, sigma=s, gamma0=g, terms=256, method="spectral")
    assert abs(sol.tip_slope - fine.tip_slope) <= sol.error_estimate


@settings(max_examples=30, deadline=None)
@given(g=st.floats(1e-4, 0.05), s=sigmas, nu=nus)
def test_hp_estimate_bounds_error(g, s, nu):
    sol = solve("constant", nu=nu, sigma=s, gamma0=g, terms=16, method="hp")
    fine = solve("constant", nu=nu, sigma=s, gamma0=g, terms=40, method="hp")
    assert abs(sol.tip_slope - fine.tip_slope) <= sol.error_estimate + fine.error_estimate
