"""Several cracks on one line and the periodic row (issue 27): each truth independent of the solvers.

Closed forms (docs/collinear.md): two equal collinear cracks (Q7, elliptic integrals), the
periodic row (Q8), and for any cracks the Westergaard function ``sigma P(z)/sqrt(Q(z))`` with its
closure conditions integrated by mpmath's tanh-sinh quadrature (Q9).  Limits: one crack, cracks far
apart, the row as its period grows.  Identities: Betti reciprocity, each tip's ``G`` by the
compliance of that tip's advance alone (Q6), a row's cell doubled, and the residual by QUADPACK.
"""

from __future__ import annotations

import math

import mpmath
import numpy as np
import pytest
from scipy.special import ellipe, ellipkm1

from quasistatic import solve
from quasistatic.collinear import solve_collinear
from quasistatic.methods import collinear_lefm
from quasistatic.models.cracks import collinear

NU = 0.3
ZETA1 = 1.0 / (2.0 * (1.0 - NU * NU))
SIGMA = 0.01
GAMMA0 = 0.05


def two_equal_cracks(b: float, c: float) -> tuple[float, float]:
    """(Q7): ``K`` at the inner tips ``|x| = b`` and outer tips ``|x| = c`` of the cracks
    ``b < |x| < c`` (Tada, Paris and Irwin 5.2; the Westergaard function
    ``sigma (z^2 - lambda^2)/sqrt((z^2 - b^2)(z^2 - c^2))``, ``lambda^2 = c^2 E(k)/K(k)``)."""
    k2 = 1.0 - (b / c) ** 2
    ratio = ellipe(k2) / ellipkm1((b / c) ** 2)      # K(k2) from 1 - k2, exact as b -> 0
    k = math.sqrt(k2)
    outer = SIGMA * math.sqrt(math.pi * c) * (1.0 - ratio) / k
    inner = SIGMA * math.sqrt(math.pi * c) * (ratio - (b / c) ** 2) / (k * math.sqrt(b / c))
    return inner, outer


def westergaard(ends: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """(Q9): ``|K|`` at the left and right tip of each crack ``[l_j, r_j]`` under ``sigma``, from
    ``Z = sigma P(z)/sqrt(Q(z))``, ``Q = prod (z - l_j)(z - r_j)``, ``P`` monic of degree ``n`` with
    ``p_{n-1} = -sum(ends)/2`` (``Z = sigma + O(z^-2)``) and the others from the closure of cracks
    ``1..n-1``, ``int_{l_j}^{r_j} P/sqrt|Q| = 0``; ``|K| = sigma sqrt(2 pi) |P(t)| / sqrt|Q'(t)|``."""
    mpmath.mp.dps = 30
    n = len(ends)
    pts = [mpmath.mpf(e) for pair in ends for e in pair]
    qabs = lambda x: mpmath.sqrt(abs(mpmath.fprod(x - p for p in pts)))
    lead = -sum(pts) / 2
    rows, rhs = [], []
    for lo, hi in ends[:-1]:
        moment = lambda j, lo=lo, hi=hi: mpmath.quad(lambda x: x**j / qabs(x), [lo, hi])
        rows.append([moment(j) for j in range(n - 1)])
        rhs.append(-(moment(n) + lead * moment(n - 1)))
    coef = list(mpmath.lu_solve(mpmath.matrix(rows), mpmath.matrix(rhs))) if n > 1 else []
    poly = lambda x: x**n + lead * x ** (n - 1) + sum(c * x**j for j, c in enumerate(coef))
    out = []
    for j, (lo, hi) in enumerate(ends):
        ks = []
        for t in (lo, hi):
            dq = mpmath.fprod(t - p for p in pts if p != t)
            ks.append(float(SIGMA * mpmath.sqrt(2 * mpmath.pi) * abs(poly(mpmath.mpf(t))) / mpmath.sqrt(abs(dq))))
        out.append(tuple(ks))
    return out


def k_of(sol) -> list[float]:
    return [t.stress_intensity for t in sol.tips]


@pytest.mark.parametrize("b", [0.5, 0.1, 0.01])
def test_two_equal_cracks_match_the_elliptic_closed_form_at_both_tips(b):
    c = 1.0 + b
    sol = solve_collinear("lefm", centres=[-(b + c) / 2, (b + c) / 2], half_lengths=[(c - b) / 2] * 2,
                          nu=NU, sigma=SIGMA, tol=1e-11)
    inner, outer = two_equal_cracks(b, c)
    np.testing.assert_allclose(k_of(sol), [outer, inner, inner, outer], rtol=1e-10)
    for t in sol.tips:
        assert t.energy_release_rate_error <= 1e-10 * t.energy_release_rate
    # the inner tips are amplified, more as the ligament closes
    assert inner > outer > SIGMA * math.sqrt(math.pi * (c - b) / 2)


@pytest.mark.parametrize("a, period", [(0.5, 3.0), (1.0, 3.0), (1.4, 3.0)])
def test_periodic_row_matches_the_tangent_formula(a, period):
    sol = solve_collinear("lefm", centres=[0.0], half_lengths=[a], period=period, nu=NU, sigma=SIGMA, tol=1e-12)
    exact = SIGMA * math.sqrt(period * math.tan(math.pi * a / period))            # (Q8)
    np.testing.assert_allclose(k_of(sol), [exact, exact], rtol=1e-11)


def test_asymmetric_cracks_match_the_westergaard_function_by_mpmath():
    ends = [(-3.0, -1.2), (-0.9, 0.3), (0.5, 2.5)]
    sol = solve_collinear("lefm", centres=[0.5 * (lo + hi) for lo, hi in ends],
                          half_lengths=[0.5 * (hi - lo) for lo, hi in ends], nu=NU, sigma=SIGMA, tol=1e-11)
    exact = [k for pair in westergaard(ends) for k in pair]
    np.testing.assert_allclose(k_of(sol), exact, rtol=1e-10)
    assert all(k > 0 for k in k_of(sol))
    assert sol.residual() < 1e-9


def test_one_crack_is_the_single_crack_of_both_models():
    lefm = solve_collinear("lefm", centres=[0.0], half_lengths=[1.0], nu=NU, sigma=SIGMA)
    np.testing.assert_allclose(k_of(lefm), [SIGMA * math.sqrt(math.pi)] * 2, rtol=1e-14)
    one = solve("constant", nu=NU, sigma=SIGMA, gamma0=GAMMA0, method="hp", tol=1e-11)
    many = solve_collinear("constant", centres=[0.0], half_lengths=[1.0], nu=NU, sigma=SIGMA, gamma0=GAMMA0, tol=1e-11)
    tips = many.tips
    np.testing.assert_allclose([tips[0].tip_slope, tips[1].tip_slope], [-one.tip_slope, one.tip_slope], rtol=1e-10)
    np.testing.assert_allclose(many.crack_volume(0), one.crack_volume, rtol=1e-10)
    np.testing.assert_allclose(tips[1].energy_release_rate, one.energy_release_rate, rtol=1e-9)


def test_a_moved_and_stretched_crack_obeys_the_scaling_2_7():
    """Crack ``|x - 3| <= 2`` with ``gamma0`` is the unit crack with ``gamma0 / 2``, its slope the same
    function of ``(x - 3)/2`` and its volume 4 times."""
    one = solve_collinear("constant", centres=[0.0], half_lengths=[1.0], nu=NU, sigma=SIGMA, gamma0=GAMMA0 / 2,
                          tol=1e-11)
    big = solve_collinear("constant", centres=[3.0], half_lengths=[2.0], nu=NU, sigma=SIGMA, gamma0=GAMMA0,
                          tol=1e-11)
    np.testing.assert_allclose(big.tips[1].tip_slope, one.tips[1].tip_slope, rtol=1e-10)
    np.testing.assert_allclose(big.crack_volume(0), 4.0 * one.crack_volume(0), rtol=1e-10)
    x = np.array([-0.7, 0.1, 0.95])
    np.testing.assert_allclose(big.opening(0, 3.0 + 2.0 * x), 2.0 * one.opening(0, x), rtol=1e-9)


@pytest.mark.parametrize("model", ["lefm", "constant"])
def test_cracks_far_apart_behave_as_single_cracks(model):
    """At centre distance ``d`` the interaction is ``O((a/d)^2)`` (a neighbour's field decays like a
    dipole's)."""
    gamma0 = GAMMA0 if model == "constant" else 0.0
    one = solve_collinear(model, centres=[0.0], half_lengths=[1.0], nu=NU, sigma=SIGMA, gamma0=gamma0)
    changes = []
    for d in (20.0, 40.0):
        pair = solve_collinear(model, centres=[0.0, d], half_lengths=[1.0, 1.0], nu=NU, sigma=SIGMA, gamma0=gamma0)
        changes.append(abs(pair.tips[1].energy_release_rate / one.tips[1].energy_release_rate - 1.0))
    assert changes[0] < 5.0 / 20.0**2
    np.testing.assert_allclose(changes[0] / changes[1], 4.0, rtol=0.1)


@pytest.mark.parametrize("model", ["lefm", "constant"])
def test_the_row_tends_to_the_single_crack_as_its_period_grows(model):
    gamma0 = GAMMA0 if model == "constant" else 0.0
    one = solve_collinear(model, centres=[0.0], half_lengths=[1.0], nu=NU, sigma=SIGMA, gamma0=gamma0)
    changes = [abs(solve_collinear(model, centres=[0.0], half_lengths=[1.0], period=w, nu=NU, sigma=SIGMA,
                                   gamma0=gamma0).tips[1].energy_release_rate / one.tips[1].energy_release_rate - 1)
               for w in (20.0, 40.0)]
    np.testing.assert_allclose(changes[0] / changes[1], 4.0, rtol=0.1)


@pytest.mark.parametrize("model", ["lefm", "constant"])
def test_a_row_with_its_cell_doubled_is_the_same_row(model):
    gamma0 = GAMMA0 if model == "constant" else 0.0
    one = solve_collinear(model, centres=[0.0], half_lengths=[1.0], period=4.0, nu=NU, sigma=SIGMA,
                          gamma0=gamma0, tol=1e-11)
    two = solve_collinear(model, centres=[-1.0, 3.0], half_lengths=[1.0, 1.0], period=8.0, nu=NU, sigma=SIGMA,
                          gamma0=gamma0, tol=1e-11)
    g1 = [t.energy_release_rate for t in one.tips]
    np.testing.assert_allclose([t.energy_release_rate for t in two.tips], g1 * 2, rtol=1e-10)
    assert two.residual() < 1e-8


@pytest.mark.parametrize("model", ["lefm", "constant"])
def test_betti_reciprocity_between_two_cracks(model):
    """A unit pressure on crack 0 opens crack 1 by the volume that a unit pressure on crack 1 opens
    crack 0 (the operator is symmetric: the surface energy is a quadratic form)."""
    gamma0 = GAMMA0 if model == "constant" else 0.0
    kw = {"centres": [-1.3, 1.2], "half_lengths": [1.0, 0.8], "nu": NU, "sigma": 1.0, "gamma0": gamma0, "tol": 1e-11}
    on0 = solve_collinear(model, pressures=[1.0, 0.0], **kw)
    on1 = solve_collinear(model, pressures=[0.0, 1.0], **kw)
    assert on0.crack_volume(1) > 0.0            # the tension ahead of a pressurised crack opens its neighbour
    np.testing.assert_allclose(on0.crack_volume(1), on1.crack_volume(0), rtol=1e-10)


@pytest.mark.parametrize("model", ["lefm", "constant"])
def test_each_tips_g_is_the_compliance_of_its_own_advance(model):
    """(Q6): ``G_tip = (sigma/2) d(sum Delta V)/dl`` at fixed load, ``l`` the advance of that tip
    alone, by fourth-order central differences of whole solves."""
    gamma0 = GAMMA0 if model == "constant" else 0.0
    base = collinear([-1.3, 1.2], [1.0, 0.8])
    kw = {"nu": NU, "sigma": SIGMA, "gamma0": gamma0, "tol": 1e-12}
    sol = solve_collinear(model, cracks=base, **kw)
    h = 1e-3
    for tip in [(0, 0), (0, 1), (1, 0), (1, 1)]:
        vols = []
        for step in (-2, -1, 1, 2):
            moved = solve_collinear(model, cracks=base.with_tips({tip: step * h}), **kw)
            vols.append(moved.crack_volume(0) + moved.crack_volume(1))
        dv = (vols[0] - 8 * vols[1] + 8 * vols[2] - vols[3]) / (12 * h)
        np.testing.assert_allclose(0.5 * SIGMA * dv, sol.energy_release_rate(*tip), rtol=2e-9)


def test_lefm_convergence_slows_like_the_square_root_of_the_gap_and_the_estimate_sees_it():
    """As the ligament ``g`` between two equal cracks closes, the terms per crack needed for 1e-8
    grow like ``sqrt(a/g)``; at every gap the returned estimate bounds the error against (Q7)."""
    needed = []
    for b in (1e-2, 1e-3):
        c = 1.0 + b
        sol = solve_collinear("lefm", centres=[-(b + c) / 2, (b + c) / 2], half_lengths=[(c - b) / 2] * 2,
                              nu=NU, sigma=SIGMA, tol=1e-8)
        inner, _ = two_equal_cracks(b, c)
        tip = sol.tips[1]
        assert abs(tip.stress_intensity / inner - 1.0) * 2.0 <= max(tip.energy_release_rate_error
                                                                     / tip.energy_release_rate, 1e-14)
        assert tip.energy_release_rate_error <= 1e-8 * tip.energy_release_rate
        needed.append(sol.resolution)
    assert needed[1] > needed[0]
    # at a fixed resolution the error grows as the gap closes
    errs = []
    for b in (1e-1, 1e-2, 1e-3):
        c = 1.0 + b
        rep, _ = collinear_lefm.solve(collinear([-(b + c) / 2, (b + c) / 2], [(c - b) / 2] * 2), 32, ZETA1,
                                      [SIGMA, SIGMA])
        errs.append(abs(rep.stress_intensity(0, 1) / two_equal_cracks(b, c)[0] - 1.0))
    assert errs[0] < errs[1] < errs[2]


def test_constant_tension_converges_uniformly_as_the_gap_closes():
    """Tension keeps the slope bounded, so a neighbour's tip is only a logarithm across the ligament
    and the graded mesh resolves it: degree 20 is within 1e-10 of 24 at gaps from 1e-1 to 1e-6."""
    for gap in (1e-1, 1e-3, 1e-6):
        geometry = {"centres": [-1 - gap / 2, 1 + gap / 2], "half_lengths": [1.0, 1.0], "nu": NU, "sigma": SIGMA,
                        "gamma0": GAMMA0}
        fine = solve_collinear("constant", resolution=24, **geometry).tips[1].tip_slope
        coarse = solve_collinear("constant", resolution=20, **geometry).tips[1].tip_slope
        assert abs(coarse / fine - 1.0) < 1e-10


def test_the_inner_tips_are_amplified_in_both_models():
    """Each crack's tip toward its neighbour releases more than its outer tip, with and without
    tension (the near tip of a pair sees the neighbour's tensile field)."""
    geometry = {"centres": [-1.1, 1.1], "half_lengths": [1.0, 1.0], "nu": NU, "sigma": SIGMA}
    for model, gamma0 in (("lefm", 0.0), ("constant", GAMMA0)):
        tips = solve_collinear(model, gamma0=gamma0, **geometry).tips
        assert tips[1].energy_release_rate > tips[0].energy_release_rate
        np.testing.assert_allclose(tips[1].energy_release_rate, tips[2].energy_release_rate, rtol=1e-12)


@pytest.mark.parametrize("kw, key", [
    ({"centres": [], "half_lengths": []}, "at least one crack"),
    ({"centres": [0.0, 1.5], "half_lengths": [1.0, 1.0]}, "overlap"),
    ({"centres": [0.0, 2.0], "half_lengths": [1.0, 1.0]}, "touch"),
    ({"centres": [0.0], "half_lengths": [-1.0]}, "half_length must be > 0"),
    ({"centres": [0.0], "half_lengths": [1.0], "period": 2.0}, "period must be larger"),
    ({"centres": [0.0], "half_lengths": [1.0], "pressures": [1.0, 2.0]}, "pressures"),
])
def test_bad_geometry_is_refused_naming_the_key(kw, key):
    with pytest.raises(ValueError, match=key):
        solve_collinear("lefm", nu=NU, sigma=SIGMA, **kw)


def test_the_volume_a_merge_adds_falls_like_one_over_log_gap_in_lefm_and_stays_finite_with_tension():
    """Two equal cracks with a ligament ``g`` against the crack they merge into (outer tips at
    ``+-c``): LEFM's ``V_merged - V_pair`` times ``ln(16 c/g)`` is nearly constant (it vanishes only
    like ``1/ln(a/g)``: (Q7)'s ``lambda^2 = c^2 E/K`` with ``K ~ ln(4c/b)``); with tension it tends to a
    finite jump (the strings hold the touching tips shut), the same at ``g = 1e-3`` and ``1e-4``."""
    c = 2.2
    jumps = {}
    for model, gamma0 in (("lefm", 0.0), ("constant", 0.05)):
        kw = {"nu": 0.25, "sigma": 1.0, "gamma0": gamma0, "tol": 1e-9}
        merged = solve_collinear(model, centres=[0.0], half_lengths=[c], **kw).crack_volume(0)
        rows = []
        for g in (1e-2, 1e-3, 1e-4):
            b = g / 2
            pair = solve_collinear(model, centres=[-(b + c) / 2, (b + c) / 2], half_lengths=[(c - b) / 2] * 2, **kw)
            rows.append((merged - pair.crack_volume(0) - pair.crack_volume(1)) / merged)
        jumps[model] = rows
    lefm = np.array(jumps["lefm"]) * np.log(16 * c / np.array([1e-2, 1e-3, 1e-4]))
    assert np.ptp(lefm) / lefm.mean() < 0.05 and jumps["lefm"][2] < jumps["lefm"][0]
    tension = jumps["constant"]
    assert abs(tension[2] / tension[1] - 1.0) < 2e-3 and tension[2] > 0.4
