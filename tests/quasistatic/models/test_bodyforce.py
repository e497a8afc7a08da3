"""The mutual body-force model (3.105)-(3.110): closed forms, a second route, convergence."""

import math

import numpy as np
import pytest
from scipy import integrate

from quasistatic import solve
from quasistatic.models import bodyforce as bf
from quasistatic.potentials import crack_line_kernel, make_potential

NU, SIGMA = 0.3, 0.01
ZETA1 = 1.0 / (2.0 * (1.0 - NU**2))


@pytest.fixture(scope="module")
def expo():
    return make_potential({"kind": "exponential", "epsilon": 1e-3, "length": 0.05, "density": 30.0})


@pytest.fixture(scope="module")
def body(expo):
    return bf.from_potential(expo, NU, 1.0, 1.0)


@pytest.mark.parametrize("lam", [0.3, -0.5, 0.9 * 2 * ZETA1 / math.pi])
def test_rank_one_kernel_closed_form_P14(lam):
    # zeta1 H[phi] + lam int u2 = -sigma: u2 = sigma sqrt(1-x^2) / (zeta1 (1 - lam pi / (2 zeta1)))
    sol = solve("lefm", nu=NU, sigma=SIGMA, body_force=bf.rank_one(lam), terms=4)
    assert sol.stress_intensity_ratio == pytest.approx(1.0 / (1.0 - lam * math.pi / (2 * ZETA1)), rel=1e-12)
    x = np.linspace(-0.9, 0.9, 7)
    expect = SIGMA * np.sqrt(1 - x**2) / (ZETA1 * (1 - lam * math.pi / (2 * ZETA1)))
    assert np.allclose(sol.opening(x), expect, rtol=1e-12)


def test_rank_one_kernel_is_singular_at_2_zeta1_over_pi():
    from quasistatic import SolutionWarning
    with pytest.warns(SolutionWarning, match="near-singular"):
        near = solve("lefm", nu=NU, sigma=SIGMA, body_force=bf.rank_one(2 * ZETA1 / math.pi * (1 - 1e-9)), terms=4)
    assert near.near_singular and not near.admissible
    far = solve("lefm", nu=NU, sigma=SIGMA, body_force=bf.rank_one(0.1), terms=4)
    assert near.condition_number > 1e7 * far.condition_number


@pytest.mark.parametrize("model, kw, method", [
    ("constant", {"gamma0": 0.1}, "spectral"), ("constant", {"gamma0": 0.1}, "chebyshev"),
    ("curvature", {"gamma0": 0.1, "gamma1": 0.01}, "galerkin"),
    ("curvature", {"gamma0": 0.1, "gamma1": 0.01, "formulation": "printed"}, "spectral"),
])
def test_body_force_switched_off_recovers_the_model_exactly(model, kw, method):
    a = solve(model, nu=NU, sigma=SIGMA, method=method, terms=16, body_force=bf.rank_one(0.0), **kw)
    b = solve(model, nu=NU, sigma=SIGMA, method=method, terms=16, **kw)
    x = np.linspace(-1, 1, 9)
    assert np.array_equal(a.opening(x), b.opening(x))
    assert a.tip_slope == b.tip_slope and a.tip_curvature == b.tip_curvature


def test_kelvin_mirror_route_equals_lame_route_for_z(expo):
    # z at the line from the radial force f = -2 Theta' of a gap element, integrated against the
    # kernels of (3.99) with the derived constants, equals kappa (two independent routes, P10-P12)
    c = bf.kernel_constants(NU, "derived")
    ell, n2e = 0.05, 900 * 1e-3
    from scipy.special import k0
    for s in (0.03, 0.1, 0.3):
        def integrand(R, beta, s=s):
            xi, t = s + R * math.cos(beta), R * math.sin(beta)     # source point, polar about (s, 0)
            rho = math.hypot(xi, t)
            f = 4 * n2e * (rho / ell) * k0(rho / ell)              # -2 Theta'(rho) for the exponential
            k1, k2 = bf.line_kernels(s - xi, t, c)
            return R * f * (xi / rho * k1 + t / rho * k2)
        val, _ = integrate.dblquad(integrand, 0.0, math.pi, 0.0, s + 1.5, epsabs=1e-12, epsrel=1e-9)
        assert val == pytest.approx(float(crack_line_kernel(expo, NU, np.array([s]))[0]), rel=2e-5)


def test_printed_constants_of_3_95_fail_layer_equilibrium_derived_satisfy_it():
    # a force layer at the edge carries its load: int k2(X, t) dX = 1 for every t
    for which, expect in (("derived", True), ("printed", False)):
        c = bf.kernel_constants(NU, which)
        val, _ = integrate.quad(lambda X, c=c: float(bf.line_kernels(X, 0.2, c)[1]), -np.inf, np.inf)
        assert (abs(val - 1.0) < 1e-9) is expect


def test_conjecture_1_square_root_singularity_persists_with_a_potential(body):
    # gamma~ = 0: the solution keeps a nonzero square-root term, converged in the resolution
    vals = [solve("lefm", nu=NU, sigma=SIGMA, terms=k, body_force=body).stress_intensity_ratio for k in (8, 16, 32)]
    assert abs(vals[-1] - vals[-2]) < 1e-8 and vals[-1] > 1.0
    sol = solve("lefm", nu=NU, sigma=SIGMA, tol=1e-8, body_force=body)
    assert sol.error_estimate < 1e-8 * sol.stress_intensity_ratio


def test_curvature_body_force_two_methods_agree_and_converge(body):
    kw = {"nu": NU, "sigma": SIGMA, "gamma0": 0.1, "gamma1": 0.01, "body_force": body}
    g = solve("curvature", method="galerkin", tol=1e-8, **kw)
    c = solve("curvature", method="spectral", tol=1e-8, **kw)
    assert g.tip_curvature == pytest.approx(c.tip_curvature, rel=1e-7)
    assert g.error_estimate < 1e-8 * abs(g.tip_curvature)
    # Conjecture 2: phi' bounded at the tips (a finite tip curvature), phi(1) = 0
    assert math.isfinite(g.tip_curvature) and g.tip_slope == 0.0


def test_body_force_solution_refuses_what_is_not_derived(body):
    sol = solve("curvature", nu=NU, sigma=SIGMA, gamma0=0.1, gamma1=0.01, terms=8, body_force=body)
    for call in (lambda: sol.energy_release_rate, lambda: sol.stress_ahead(1.5), lambda: sol.face_strain(0.5)):
        with pytest.raises(NotImplementedError, match="body-force model"):
            call()
    with pytest.raises(ValueError, match="method"):
        solve("curvature", nu=NU, sigma=SIGMA, gamma0=0.1, gamma1=0.01, method="spline", body_force=body)


@pytest.mark.parametrize("model, kw, method, sizes, order", [
    ("curvature", {"gamma0": 0.1, "gamma1": 0.01}, "galerkin", (16, 32, 64, 128), 4.0),
    ("constant", {"gamma0": 0.1}, "chebyshev", (32, 64, 128, 256), 2.0),
])
def test_observed_convergence_orders_with_the_body_force_match_the_models_without(body, model, kw, method,
                                                                                  sizes, order):
    key = "tip_curvature" if model == "curvature" else "tip_slope"
    vals = [solve(model, nu=NU, sigma=SIGMA, terms=k, method=method, body_force=body, **kw).tip_values[key]
            for k in sizes]
    d = np.abs(np.diff(vals))
    observed = np.log2(d[:-1] / d[1:])
    assert np.all(np.abs(observed - order) < 0.5), observed


def test_the_kernel_evaluated_in_blocks_equals_the_kernel_at_each_point_alone(body, monkeypatch):
    """The interpolant is evaluated in blocks of points (bounded memory); the blocks change nothing:
    the same values, bit for bit, as one point at a time."""
    s = np.linspace(-1.9, 1.9, 1001)
    whole = body.kernel(s)
    one_by_one = np.array([body.kernel(np.array([v]))[0] for v in s[::50]])
    monkeypatch.setattr(type(body.kernel), "BLOCK", 7)
    assert np.array_equal(body.kernel(s), whole)
    assert np.array_equal(whole[::50], one_by_one)
    assert np.array_equal(body.kernel(s.reshape(7, 143)), whole.reshape(7, 143))
