"""hp collocation for constant tension (3.41) on the graded mesh: moments, agreement, tol, orders."""

import math

import numpy as np
import pytest
from numpy.polynomial import legendre as leg
from scipy import integrate

from quasistatic import solve
from quasistatic.methods.hp import legendre_q, solve_hp

NU, SIGMA = 0.33, 0.02
ZETA1 = 1.0 / (2.0 * (1.0 - NU**2))


@pytest.mark.parametrize("y", [0.3, -0.99, 0.999, 1.01, 1.3, -3.0, 40.0])
def test_legendre_q_moments_match_quadpack(y):
    q = legendre_q(np.array([y]), 12)[0]
    for k in range(13):
        pk = np.eye(13)[k]
        if abs(y) < 1:
            ref, _ = integrate.quad(lambda s, pk=pk: leg.legval(s, pk), -1, 1, weight="cauchy", wvar=y, limit=200)
        else:
            ref, _ = integrate.quad(lambda s, pk=pk: leg.legval(s, pk) / (s - y), -1, 1, epsabs=1e-15, limit=200)
        assert -2 * q[k] == pytest.approx(ref, abs=1e-12)


@pytest.mark.parametrize("gamma0", [0.1, 0.05])
def test_hp_agrees_with_the_enriched_series_where_both_converge(gamma0):
    e = solve("constant", nu=NU, sigma=SIGMA, gamma0=gamma0, tol=1e-10, method="spectral")
    h = solve("constant", nu=NU, sigma=SIGMA, gamma0=gamma0, tol=1e-10, method="hp")
    assert h.tip_slope == pytest.approx(e.tip_slope, rel=1e-10)
    # tol bounds the tip slope only; the profile is compared where it has converged too
    x = np.linspace(-0.95, 0.95, 9)
    fine = solve("constant", nu=NU, sigma=SIGMA, gamma0=gamma0, terms=32, method="hp")
    assert np.allclose(fine.opening(x), e.opening(x), rtol=1e-13, atol=1e-16)


@pytest.mark.parametrize("gamma0", [1e-2, 1e-3, 1e-4])
def test_tol_1e10_is_met_down_to_gamma0_1e4_and_the_estimate_is_honest(gamma0):
    sol = solve("constant", nu=NU, sigma=SIGMA, gamma0=gamma0, tol=1e-10)
    assert sol.method == "hp" and not [w for w in sol.warnings if "not met" in w]
    assert sol.error_estimate <= 1e-10 * abs(sol.tip_slope)
    # a much finer solve (itself at the rounding floor, so its own estimate counts): the change
    # is within the estimates
    fine = solve("constant", nu=NU, sigma=SIGMA, gamma0=gamma0, terms=36, method="hp")
    assert abs(sol.tip_slope - fine.tip_slope) <= sol.error_estimate + fine.error_estimate


@pytest.mark.parametrize("gamma0", [5e-2, 3e-2, 1e-3, 1e-4, 1e-5, 1e-8])
@pytest.mark.parametrize("tol", [1e-6, 1e-8, 1e-10])
def test_the_geometric_tail_estimate_bounds_the_error_against_a_deeper_finer_solve(gamma0, tol):
    # the truth: degree 36 on a mesh graded three levels deeper than the solver's (so the grading's
    # own error, which no change of the degree shows, is in the comparison); the estimate of the
    # tip slope and of G (compliance, E3) must bound the actual error
    from quasistatic.methods.hp import levels_for
    from quasistatic.solve import _tip_values
    sol = solve("constant", nu=NU, sigma=SIGMA, gamma0=gamma0, tol=tol, method="hp")
    assert not [w for w in sol.warnings if "not met" in w]
    rep, system = solve_hp(36, gamma0, ZETA1, SIGMA, levels=levels_for(gamma0 / ZETA1) + 3)
    truth = _tip_values("constant", sol.params, -1.0, rep, system)
    for k in ("tip_slope", "energy_release_rate"):
        error = abs(sol.tip_values[k] - truth[k])
        assert sol.error_estimates[k] <= tol * abs(truth[k])
        assert error <= sol.error_estimates[k], (k, error, sol.error_estimates[k])


@pytest.mark.parametrize("gamma0", [9e-2, 5e-2, 1e-2, 1e-3, 3e-5, 1e-5])
def test_the_grading_error_lies_below_the_estimates_floor(gamma0):
    # the premise of hp.TAIL_FLOOR: no change of the degree shows the grading's own error, which
    # a mesh three levels deeper measures; it stays below cond eps, a tenth of the floor
    from quasistatic.methods.hp import TAIL_FLOOR, levels_for
    rep, system = solve_hp(32, gamma0, ZETA1, SIGMA)
    deeper, _ = solve_hp(32, gamma0, ZETA1, SIGMA, levels=levels_for(gamma0 / ZETA1) + 3)
    grading = abs(rep.tip_slope - deeper.tip_slope) / abs(deeper.tip_slope)
    assert grading < 0.1 * TAIL_FLOOR * system.condition_number * np.finfo(float).eps, grading


def test_exponential_convergence_in_the_degree():
    vals = [solve_hp(p, 1e-3, ZETA1, SIGMA)[0].tip_slope for p in (6, 10, 14, 18, 30)]
    errs = np.abs(np.array(vals[:-1]) - vals[-1])
    ratios = errs[:-1] / errs[1:]
    assert np.all(ratios > 10), ratios            # each +4 in p gains more than a digit


def test_release_rate_equals_string_flux_E3_and_lefm_limit():
    sol = solve("constant", nu=NU, sigma=SIGMA, gamma0=1e-4, tol=1e-10)
    assert sol.energy_release_rate == pytest.approx(1e-4 * sol.tip_slope**2, rel=1e-8)
    # far from the tips the opening approaches LEFM's as gamma0 -> 0
    lefm = SIGMA / ZETA1 * math.sqrt(1 - 0.5**2)
    assert abs(float(sol.opening(0.5)) - lefm) < 1e-3 * lefm
    assert sol.residual < 1e-8


@pytest.mark.parametrize("gamma0", [1e-12, 1e-90])
def test_below_the_mesh_floor_the_solver_says_tol_is_not_met_instead_of_failing(gamma0):
    # the grading stops at elements of 1e-14 (hp.SMALLEST: the condition number's floor): the
    # grading's error is then not estimated, so the estimate is infinite and the solver says why
    sol = solve("constant", nu=0.0, sigma=0.01, gamma0=gamma0, tol=1e-10)
    assert sol.method == "hp" and any("mesh graded to the tips stops" in w for w in sol.warnings)
    assert math.isfinite(sol.tip_slope) and sol.error_estimate == math.inf


@pytest.mark.parametrize("kmax", [0, 1, 4, 12, 30])
def test_compiled_and_vectorised_legendre_q_are_the_same_arithmetic_bit_for_bit(kmax):
    # the LAPACK-only mode (propagate solve) runs the numpy form: it must give the compiled loops'
    # numbers, on the cut, just off it (forward recurrence) and far off it (Miller)
    from quasistatic.numerics import legendre
    rng = np.random.default_rng(kmax)
    y = np.concatenate([rng.uniform(-1, 1, 60), rng.uniform(1, 1.05, 20), -rng.uniform(1.05, 1.3, 20),
                        10 ** rng.uniform(0.01, 15, 60) * rng.choice([-1, 1], 60), [1.0500001, 2.0, -1e14]])
    a = legendre._compiled()(y, kmax, legendre.FORWARD)
    b = legendre._vectorised(y, kmax, legendre.FORWARD)
    assert a.tobytes() == b.tobytes()


@pytest.mark.parametrize("y", [0.3, 0.999, 1.5, 2.5, 40.0, -0.5, -3.0])
def test_tip_log_moment_matches_quadpack(y):
    from quasistatic.methods.hp import tip_log_moment
    if 0 < y < 1:
        ref = integrate.quad(lambda u: u * math.log(u) if u > 0 else 0.0, 0, 1, weight="cauchy", wvar=y,
                             epsabs=1e-14, limit=200)[0]
    else:
        ref = integrate.quad(lambda u: u * np.log(u) / (u - y), 0, 1, epsabs=1e-15, limit=200)[0]
    assert float(tip_log_moment(np.array([y]))[0]) == pytest.approx(ref, rel=1e-10, abs=1e-13)


def test_last_element_enrichment_transform_slope_and_integrals_match_quadrature():
    from quasistatic.methods.hp import _enrichment
    rho = 1e-3

    def v(t):
        s = 1 - abs(t)
        return np.sign(t) * s * math.log(s / rho) if 0 < s < rho else 0.0
    for x in (0.5, 1 - 0.5e-3, 1 - 2e-3, 1 - 0.9e-3):
        _, dv, hv = _enrichment(np.array([1 - x]), rho)      # (the distance from the tip)
        lo = 1 - rho
        if lo < x:
            near = integrate.quad(v, lo, 1, weight="cauchy", wvar=x, epsabs=1e-16, limit=200)[0]
        else:
            near = integrate.quad(lambda t, x=x: v(t) / (t - x), lo, 1, epsabs=1e-16, limit=200)[0]
        mirror = integrate.quad(lambda t, x=x: v(t) / (t + x), lo, 1, epsabs=1e-16, limit=200)[0]
        assert float(hv[0]) == pytest.approx((near + mirror) / math.pi, rel=1e-9, abs=1e-15)
        if lo < x:
            h = 1e-9
            assert float(dv[0]) == pytest.approx((v(x + h) - v(x - h)) / (2 * h), rel=1e-5)
    sol = solve("constant", nu=NU, sigma=SIGMA, gamma0=1e-3, method="hp", terms=24)
    rep = sol.representation
    assert rep.c_tip != 0.0
    # the crack volume's closed form against QUADPACK of the opening, split at the mesh nodes
    pts = list(rep.nodes[1:-1])
    vol = 2 * integrate.quad(lambda t: float(rep.opening(np.array(t))), 0, 1, points=pts, limit=400,
                             epsabs=1e-15)[0] * 2
    assert sol.crack_volume == pytest.approx(vol, rel=1e-9)


def test_enrichment_makes_the_grading_error_fall_faster_than_the_square_of_the_depth():
    # without it the error of phi(1) fell like 1.5e-3 q^L / eps (docs/hp.md); with it each level
    # (a factor q = 0.15 in q^L) gains more than q^-2 = 44 until rounding
    from quasistatic.methods import hp
    from quasistatic.numerics.linalg import equilibrated, solve_equilibrated

    def tip(levels, p=28):
        a1, a0, nodes, dofs, _ = hp.parts(levels, p)
        raw = solve_equilibrated(equilibrated(1e-4 * a1 + ZETA1 * a0), np.full(a0.shape[0], -SIGMA))
        return hp.HpSeries(raw, nodes, dofs, p).tip_slope
    ref = tip(12)
    errs = [abs(tip(L) / ref - 1) for L in (5, 6, 7)]
    assert errs[0] / errs[1] > 30 and errs[1] / errs[2] > 30, errs


@pytest.mark.parametrize("gamma0", [1e-9, 1e-10])
def test_where_the_condition_number_floors_the_estimate_it_still_bounds_the_error(gamma0):
    # below gamma0 ~ 3e-9 tol = 1e-10 is refused (the estimate stagnates at 10 cond eps), and the
    # estimate that is returned bounds the error against degree 36 three levels deeper
    from quasistatic.methods.hp import levels_for
    from quasistatic.solve import _tip_values
    sol = solve("constant", nu=NU, sigma=SIGMA, gamma0=gamma0, tol=1e-10, method="hp")
    assert any("stagnates" in w for w in sol.warnings) and math.isfinite(sol.error_estimate)
    rep, system = solve_hp(36, gamma0, ZETA1, SIGMA, levels=levels_for(gamma0 / ZETA1) + 3)
    truth = _tip_values("constant", sol.params, -1.0, rep, system)
    for k in ("tip_slope", "energy_release_rate"):
        assert abs(sol.tip_values[k] - truth[k]) <= sol.error_estimates[k], k
    assert sol.error_estimate <= 1e-8 * abs(sol.tip_slope)
