"""Constant surface tension: Table 3.1 and the (3.52) erratum."""

import numpy as np
import pytest

from quasistatic import solve
from quasistatic.methods.chebyshev import galerkin_system
from quasistatic.tables import TABLE_3_1


@pytest.mark.parametrize("gamma,sigma", sorted(TABLE_3_1))
def test_table_3_1_reproduced_to_printed_digits(gamma, sigma):
    sol = solve("constant", nu=0.33, sigma=sigma, gamma0=gamma, method="chebyshev", terms=400)
    assert round(sol.tip_slope, 4) == TABLE_3_1[gamma, sigma]
    # the estimate from the (200, 400) pair bounds the distance to a much finer solve
    fine = solve("constant", nu=0.33, sigma=sigma, gamma0=gamma, method="chebyshev", terms=3200)
    assert abs(sol.tip_slope - fine.tip_slope) <= sol.error_estimate


def test_printed_system_3_52_does_not_reproduce_table_3_1():
    zeta = 1 / (2 * (1 - 0.33**2))
    misses = 0
    for (gamma, sigma), value in TABLE_3_1.items():
        a, rhs = galerkin_system(400, gamma, zeta, sigma, printed=True)
        misses += round(np.linalg.solve(a, rhs).sum(), 4) != value
    assert misses == 9


def test_tip_slope_converges_like_inverse_square_of_terms():
    q = {k: solve("constant", nu=0.33, sigma=0.02, gamma0=0.1, method="chebyshev", terms=k).tip_slope
         for k in (100, 200, 400, 3200)}
    e1, e2 = abs(q[100] - q[3200]), abs(q[200] - q[3200])
    assert 3.3 < e1 / e2 < 4.7


def test_residual_by_independent_quadrature_falls_with_terms():
    res = [solve("constant", nu=0.33, sigma=0.02, gamma0=0.1, method="chebyshev", terms=k).residual for k in (100, 400, 1600)]
    assert res[0] > 8 * res[1] > 64 * res[2]
    assert res[2] < 1e-5 * 0.02


def test_approaches_lefm_away_from_tip_as_gamma_vanishes():
    lefm = solve("lefm", nu=0.33, sigma=0.02)
    x = np.linspace(-0.8, 0.8, 9)
    errs = []
    for g in (1e-2, 1e-3, 1e-4):
        sol = solve("constant", nu=0.33, sigma=0.02, gamma0=g, method="chebyshev", terms=800)
        errs.append(np.abs(sol.opening(x) - lefm.opening(x)).max() / lefm.opening_center)
    assert errs[0] > errs[1] > errs[2]
    assert errs[2] < 2e-3


def test_linear_in_sigma_and_odd_with_zero_mean():
    a = solve("constant", nu=0.3, sigma=0.01, gamma0=0.07, method="chebyshev", terms=64)
    b = solve("constant", nu=0.3, sigma=0.03, gamma0=0.07, method="chebyshev", terms=64)
    x = np.linspace(-0.95, 0.95, 21)
    assert np.allclose(3 * a.slope(x), b.slope(x), rtol=1e-12, atol=1e-15)
    assert np.allclose(a.slope(-x), -a.slope(x), atol=1e-15)
    assert abs(a.opening(np.array(1.0))) < 1e-15 and abs(a.opening(np.array(-1.0))) < 1e-15


def test_enriched_spectral_meets_1e10_under_200_unknowns_and_agrees_with_series_extrapolation():
    ref = solve("constant", nu=0.33, sigma=0.02, gamma0=0.1, method="spectral", terms=256)
    sol = solve("constant", nu=0.33, sigma=0.02, gamma0=0.1, method="spectral", terms=64)
    assert sol.resolution + 3 < 200
    assert abs(sol.tip_slope - ref.tip_slope) < 1e-10 * abs(ref.tip_slope)
    # independent: the plain series with Richardson extrapolation in K^-2
    q1, q2 = (solve("constant", nu=0.33, sigma=0.02, gamma0=0.1, method="chebyshev", terms=k).tip_slope
              for k in (1600, 3200))
    assert abs((4 * q2 - q1) / 3 - ref.tip_slope) < 1e-9


def test_enriched_spectral_residual_by_quadpack_and_tol_mode():
    sol = solve("constant", nu=0.33, sigma=0.02, gamma0=0.1, tol=1e-10)
    # the auto pick is a choice, not a warning (issue 30: a clean solve has no warnings)
    assert sol.method == "spectral" and "auto picked" in sol.choices[0] and not sol.warnings
    ref = solve("constant", nu=0.33, sigma=0.02, gamma0=0.1, method="spectral", terms=256)
    assert abs(sol.tip_slope - ref.tip_slope) <= sol.error_estimate <= 1e-10 * abs(sol.tip_slope)
    assert sol.residual < 1e-9


def _cauchy_in_theta(rep, x):
    """``(1/pi) int phi(t)/(t - x) dt`` by a composite 30-point Gauss rule in ``theta`` (``t = cos
    theta``): panels geometric toward both tips down to 1e-12 and 3000 across, fine enough for a
    series of degree 800 and the near pole at ``|x| - 1 = 1e-4``; independent of (F9)."""
    g, w = np.polynomial.legendre.leggauss(30)
    ends = np.geomspace(1e-12, 0.05, 120)
    edges = np.unique(np.concatenate([[0.0, np.pi], ends, np.linspace(0.05, np.pi - 0.05, 3000), np.pi - ends]))
    mid, half = 0.5 * (edges[1:] + edges[:-1]), 0.5 * np.diff(edges)
    th = (mid[:, None] + half[:, None] * g).ravel()
    t = np.cos(th)
    f = rep.slope(t) * np.sin(th) * (half[:, None] * w).ravel()
    return np.array([np.sum(f / (t - xi)) / np.pi for xi in x])


@pytest.mark.parametrize("method, kw", [("spectral", {"tol": 1e-11}), ("chebyshev", {"terms": 400})])
def test_the_stress_ahead_of_both_series_is_their_own_cauchy_integral_and_the_hp_solutions(method, kw):
    """(F9): the polynomial part's transform by Legendre Q_k and the enrichments' by graded
    quadrature, against a fine rule in theta (1e-12 relative in sigma22, from 1e-4 ahead of the tip
    to 100 a; the angle quadrature used before was off by 4e-8 and 5e-9); and the enriched series'
    stress ahead against the hp solution's (another discretisation, with the exact Cauchy integrals
    of docs/planefield.md) to their tolerances."""
    x = np.array([1.0001, 1.001, 1.01, 1.1, 1.5, 3.0, 100.0, -1.3])
    sol = solve("constant", nu=0.3, sigma=0.02, gamma0=0.1, method=method, **kw)
    truth = sol.params.sigma + sol.params.zeta1 * _cauchy_in_theta(sol.representation, np.abs(x))
    np.testing.assert_allclose(sol.stress_ahead(x), truth, rtol=2e-12, atol=0.0)
    if method == "spectral":
        hp = solve("constant", nu=0.3, sigma=0.02, gamma0=0.1, method="hp", tol=1e-11)
        np.testing.assert_allclose(sol.stress_ahead(x), hp.stress_ahead(x), rtol=1e-10)
