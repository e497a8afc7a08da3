"""Several LEFM cracks under face loads fixed in the body (issue 27 with issue 26's loads;
docs/collinear_loads.md (Q17)-(Q19)), each truth independent of the superposition it checks:

* a pressure on every face is the far field (the remote solver, another right-hand side);
* a point force's ``K`` at any tip is Rice's weight function (Q18), built from the far field's
  openings differenced in that tip's advance;
* Betti reciprocity of two point forces, on one crack and across the ligament;
* each tip's ``G`` is the compliance of its own advance under a tabulated profile (Q19), by an
  independent quadrature of the work;
* far apart, each crack is the single crack of :mod:`quasistatic.loads` to ``O(d^-2)``;
* as the gap closes the estimate bounds the error against a finer solve, and the residual of the
  correction's equation by QUADPACK is at rounding.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from quasistatic.collinear import solve_collinear
from quasistatic.loads import Patch, Profile, Wedge
from quasistatic.methods import collinear_hpload
from quasistatic.models.cracks import collinear
from quasistatic.models.line_loads import LineLoad, from_pattern

NU = 0.3
CENTRES, HALVES = [-1.5, 1.6], [1.0, 0.8]
ENDS = [(c - a, c + a) for c, a in zip(CENTRES, HALVES, strict=True)]


def loaded(load, ends=ENDS, tol=1e-12, **kw):
    return solve_collinear("lefm", centres=[(lo + hi) / 2 for lo, hi in ends],
                           half_lengths=[(hi - lo) / 2 for lo, hi in ends], nu=NU, sigma=0.0, load=load, tol=tol, **kw)


def remote(ends, tol=1e-13, **kw):
    return solve_collinear("lefm", centres=[(lo + hi) / 2 for lo, hi in ends],
                           half_lengths=[(hi - lo) / 2 for lo, hi in ends], nu=NU, sigma=1.0, tol=tol, **kw)


def moved(tip: tuple, by: float, ends=ENDS) -> list:
    """``ends`` with tip ``(crack, side)`` advanced outward by ``by``."""
    out = [list(e) for e in ends]
    out[tip[0]][tip[1]] += by if tip[1] == 1 else -by
    return [tuple(e) for e in out]


def k_of(sol) -> np.ndarray:
    return np.array([t.stress_intensity for t in sol.tips])


#: cracks whose ``(right - c)/a`` rounds below 1 (a piece cut there once missed sqrt(eps) of K), and a row
ROUNDING, PERIOD = [(-1.8, -0.2), (0.7, 1.9)], 5.0


@pytest.mark.parametrize("ends, period", [(ENDS, None), (ROUNDING, None), (ROUNDING, PERIOD)])
def test_a_pressure_on_every_face_is_the_far_field(ends, period):
    centres = [(lo + hi) / 2 for lo, hi in ends]
    sol = loaded(from_pattern(Patch(extent=5.0), centres), ends, period=period)
    ref = solve_collinear("lefm", centres=centres, half_lengths=[(hi - lo) / 2 for lo, hi in ends], nu=NU,
                          sigma=1.0, tol=1e-13, period=period)
    np.testing.assert_allclose(k_of(sol), k_of(ref), rtol=1e-13)
    for k, (lo, hi) in enumerate(ends):
        x = np.linspace(lo, hi, 9)[1:-1]
        np.testing.assert_allclose(sol.opening(k, x), ref.opening(k, x), rtol=1e-12)
        assert sol.crack_volume(k) == pytest.approx(ref.crack_volume(k), rel=1e-13)


@pytest.mark.parametrize("tip, period", [((0, 1), None), ((1, 0), None), ((0, 0), None), ((1, 1), PERIOD)])
def test_a_point_forces_k_is_rices_weight_function_of_the_far_field(tip, period):
    """(Q18): ``K_T(P at x) = P h_T(x)``, ``h_T = (E'/K_T) du2/dl_T`` of the far field's solution
    (one face, unit sigma), ``du2/dl_T`` by Richardson's central differences; for a row, the row's
    (its images' stresses and the remainder (Q23) against the far field's images and quadrature)."""
    index = 2 * tip[0] + tip[1]
    base = ENDS if period is None else ROUNDING

    def far(ends):
        return solve_collinear("lefm", centres=[(lo + hi) / 2 for lo, hi in ends],
                               half_lengths=[(hi - lo) / 2 for lo, hi in ends], nu=NU, sigma=1.0, tol=1e-13,
                               period=period)
    k_remote = k_of(far(base))[index]

    def slope(x, k, h):
        return (far(moved(tip, h, base)).opening(k, np.array([x]))[0]
                - far(moved(tip, -h, base)).opening(k, np.array([x]))[0]) / (2 * h)
    for k, x in [(0, -1.2), (1, 1.5)]:
        du = (4 * slope(x, k, 5e-4) - slope(x, k, 1e-3)) / 3
        weight = du / (1 - NU**2) / k_remote
        got = k_of(loaded(LineLoad(((x, 1.0),), ()), base, period=period))[index]
        assert got == pytest.approx(weight, rel=1e-10, abs=1e-12)


@pytest.mark.parametrize("a, period", [(1.0, 4.0), (1.0, 2.5), (0.3, 10.0)])
def test_a_row_of_centre_wedged_cracks_is_the_closed_form_from_the_rows_weight_function(a, period):
    """(Q24): ``K = P / sqrt((W/2) sin(2 pi a/W))`` for a force ``P`` at each crack's centre, from Rice's
    weight function of the row's far-field opening ``(2 sigma/E') (W/pi) arccosh(cos(pi x/W)/cos(pi a/W))``
    at ``x = 0`` (``d u2/da = (2 sigma/E') sec(pi a/W)``, ``K = sigma sqrt(W tan(pi a/W))``)."""
    sol = loaded(LineLoad(((0.0, 1.0),), ()), [(-a, a)], period=period)
    want = 1.0 / math.sqrt(0.5 * period * math.sin(2.0 * math.pi * a / period))
    np.testing.assert_allclose(k_of(sol), [want, want], rtol=1e-12)


@pytest.mark.parametrize("x1, x2", [(-1.2, 1.9), (-2.1, -0.9)])
def test_betti_reciprocity_of_two_point_forces(x1, x2):
    k1, k2 = (0 if x < 0 else 1 for x in (x1, x2))
    at2 = loaded(LineLoad(((x1, 1.0),), ())).opening(k2, np.array([x2]))[0]
    at1 = loaded(LineLoad(((x2, 1.0),), ())).opening(k1, np.array([x1]))[0]
    assert at2 == pytest.approx(at1, rel=1e-12)


PROFILE = Profile(x=(0.0, 0.7, 1.4, 3.0), p=(1.0, 0.2, 1.3, -0.4))


def _work(ends, points: int = 120) -> float:
    """``int p u2`` over every face (one face; (Q19)'s ``W/2``) by Gauss-Legendre between the tips
    and the profile's kinks, in ``x = a + (b - a)(1 - cos phi)/2``: the map clusters the points at
    both ends, which smooths the tips' square roots and the kinks' ``(x - b)^2 log|x - b|``
    (measured: 60 and 120 points agree with QUADPACK's 2.6-second integral to 1e-14)."""
    load = from_pattern(PROFILE, CENTRES)
    sol = loaded(load, ends, tol=1e-13)
    g, w = np.polynomial.legendre.leggauss(points)
    phi = 0.5 * math.pi * (g + 1.0)
    total = 0.0
    for k, (lo, hi) in enumerate(ends):
        cuts = sorted({lo, hi} | {b for b in load.breakpoints() if lo < b < hi})
        for a, b in itertools.pairwise(cuts):
            x = a + (b - a) * 0.5 * (1.0 - np.cos(phi))
            total += np.sum(w * (b - a) * 0.25 * math.pi * np.sin(phi) * load.pressure(x) * sol.opening(k, x))
    return total


def test_each_tips_g_is_the_compliance_of_its_own_advance_under_a_profile():
    """(Q19): at fixed loads ``G_T = (1/2) dW/dl_T``, ``W = int p [u2]`` over both faces; the inner
    tip of the left crack, whose advance changes both cracks' openings."""
    tip = (0, 1)
    sol = loaded(from_pattern(PROFILE, CENTRES))
    g = sol.tips[2 * tip[0] + tip[1]].energy_release_rate
    assert _work(ENDS, 60) == pytest.approx(_work(ENDS), rel=1e-13)          # the rule at rounding
    d = lambda h: (_work(moved(tip, h)) - _work(moved(tip, -h))) / (2 * h)
    assert (4 * d(5e-4) - d(1e-3)) / 3 == pytest.approx(g, rel=1e-8)


@pytest.mark.parametrize("pattern", [Wedge(position=0.3), Patch(extent=0.5)])
def test_cracks_far_apart_are_single_cracks_to_order_d_minus_2(pattern):
    """The neighbour's stress is ``O(d^-2)`` (a pair of forces, or a pressure with no net force, on
    a crack), with ``O(d^-3)`` next: the error ratio between ``d`` and ``2d`` tends to 4 like ``1/d``."""
    errors = []
    for d in (40.0, 80.0, 160.0):
        sol = loaded(from_pattern(pattern, [0.0, d]), [(-1.0, 1.0), (d - 1.0, d + 1.0)], tol=1e-12)
        errors.append(abs(sol.tips[1].stress_intensity / pattern.k1(1.0) - 1.0))
    assert errors[0] < 1e-3
    ratios = [errors[0] / errors[1], errors[1] / errors[2]]
    assert ratios[1] == pytest.approx(4.0, rel=0.01)
    assert abs(ratios[1] - 4.0) < 0.6 * abs(ratios[0] - 4.0)


def test_as_the_gap_closes_the_estimate_bounds_the_error_and_the_residual_is_small():
    ends = [(-2.0, -0.005), (0.005, 1.6)]
    load = from_pattern(Wedge(position=0.2), [-1.0, 0.8])
    sol = loaded(load, ends, tol=1e-8)
    fine = loaded(load, ends, resolution=1024, tol=None)
    assert sol.resolution >= 128                                  # the terms grow like sqrt(a/gap)
    for t, f in zip(sol.tips, fine.tips, strict=True):
        assert abs(t.energy_release_rate - f.energy_release_rate) <= t.energy_release_rate_error + 1e-14
        assert t.energy_release_rate_error <= 1e-8 * t.energy_release_rate
    assert loaded(from_pattern(Wedge(position=0.2), CENTRES)).residual() < 1e-9


def test_a_force_on_no_face_loads_nothing_and_an_unloaded_crack_still_feels_its_neighbour():
    sol = loaded(LineLoad(((0.2, 1.0), (-1.2, 1.0)), ()))          # 0.2 lies in the ligament
    alone = loaded(LineLoad(((-1.2, 1.0),), ()))
    np.testing.assert_array_equal(k_of(sol), k_of(alone))
    assert (k_of(sol)[2:] > 0).all()


@pytest.mark.parametrize("pattern", [Wedge(position=0.3), Patch(extent=0.5)])
def test_rices_j_about_every_tip_of_a_face_loaded_pair_is_its_g_and_the_faces_carry_the_load(pattern):
    """(Q25): the field of the isolated parts' potentials and the correction's: J on a circle of radius
    0.2 about each tip (inside it the faces are free) equals that tip's ``G`` (Irwin's of its ``K``),
    and on the faces ``sigma22 = -p`` (NaN at a force); a whole-face pressure's field is the far
    field's less its uniform ``sigma22``."""
    load = from_pattern(pattern, CENTRES)
    sol = loaded(load)
    for t in sol.tips:
        j = sol.j_integral(t.crack, 0 if t.side == "left" else 1, 0.2)
        assert j["total"] == pytest.approx(t.energy_release_rate, rel=1e-12)
    x = np.array([-2.3, -1.7, -1.2, -0.7, 1.0, 1.5, 2.2])
    f = sol.field(x, np.zeros_like(x), estimate=False)
    at_force = np.isin(x, [xf for xf, _ in load.forces])
    np.testing.assert_allclose(f.sigma[~at_force, 1, 1], -load.pressure(x)[~at_force], atol=1e-13)
    assert np.isnan(f.sigma[at_force, 1, 1]).all()
    with pytest.raises(ValueError, match="reaches the face load"):
        sol.j_integral(0, 0, 0.9)                           # the left tip at -2.5: the load starts at -2.0 or -1.8
    whole = loaded(from_pattern(Patch(extent=5.0), CENTRES))
    gx, gy = np.meshgrid(np.linspace(-3.0, 3.0, 7), [0.05, 0.5, 2.0])
    diff = whole.field(gx, gy, estimate=False).sigma - remote(ENDS).field(gx, gy, estimate=False).sigma
    diff[..., 1, 1] += 1.0
    assert np.abs(diff).max() < 1e-12


def test_the_residual_of_a_face_loaded_lefm_row_by_quadpack_is_small_and_falls_with_the_terms():
    """A row's correction equation (Q17) with the remainder (Q3) of the isolated parts taken by QUADPACK
    of their closed-form openings (Q15) against ``R'``, not by the method's sine moments (Q23): its
    residual at points off the collocation points falls with the terms, to below 1e-9 of the
    neighbours' stress at 32 (the remainder alone is about 5e-2 of it at this period).  Wedges: the
    forces' logarithms are what the quadrature must take (a patch measured the same, 1.2e-11)."""
    load = from_pattern(Wedge(position=0.3), CENTRES)
    residuals = [solve_collinear("lefm", centres=CENTRES, half_lengths=HALVES, nu=NU, sigma=0.0, load=load,
                                 resolution=n, period=5.2).residual(3) for n in (8, 32)]
    assert residuals[1] < 1e-9 and residuals[1] < 1e-2 * residuals[0], residuals


@pytest.mark.parametrize("pattern", [Wedge(position=0.3), Patch(extent=0.5)])
def test_a_face_loaded_lefm_rows_field_has_rices_j_equal_to_each_tips_g_and_is_one_field_across_its_switch(pattern):
    """(Q25) on a row: the images at ``0, +-W, +-2W`` by the isolated parts' and the correction's
    potentials, the rest of the cotangent kernel by the correction's nodes and, for the isolated parts,
    by the sine moments of (Q23) against ``R, R', R''`` near the line and the whole kernel beyond
    ``|y| = W``. J about every tip is its ``G`` to 1e-12; the faces carry ``-p``; the field repeats with
    the period and is NaN at the forces' images; the two sides of ``|y| = W`` (two different sums)
    agree to 1e-9; and a whole-face pressure's field is the far-field row's less its uniform ``sigma22``,
    near the line and beyond ``W``."""
    load = from_pattern(pattern, CENTRES)
    period = 6.0
    sol = loaded(load, period=period)
    for t in sol.tips:
        j = sol.j_integral(t.crack, 0 if t.side == "left" else 1, 0.1)
        assert j["total"] == pytest.approx(t.energy_release_rate, rel=1e-12)
    x = np.array([-2.3, -1.9, -0.7, 1.2, 1.7, 2.3])
    np.testing.assert_allclose(sol.field(x, np.zeros_like(x), estimate=False).sigma[:, 1, 1], -load.pressure(x),
                               atol=1e-13)
    shifted = sol.field(np.array([0.3, 6.3, -11.7]), np.array([0.7, 0.7, 0.7]), estimate=False).sigma
    assert np.abs(shifted - shifted[0]).max() < 1e-13
    if load.forces:
        xf = np.array([xf for xf, _ in load.forces]) + period
        assert np.isnan(sol.field(xf, np.zeros_like(xf), estimate=False).sigma[:, 1, 1]).all()
    sides = sol.field(np.array([0.3, 0.3]), np.array([period * (1 - 1e-12), period * (1 + 1e-12)]), estimate=False)
    assert np.abs(sides.sigma[0] - sides.sigma[1]).max() < 1e-9 and np.abs(sides.u[0] - sides.u[1]).max() < 1e-9
    whole = loaded(from_pattern(Patch(extent=2.9), CENTRES), period=period)
    far = remote(ENDS, period=period)
    gx, gy = np.meshgrid(np.linspace(-3.0, 3.0, 7), [0.05, 0.5, 2.0, 7.0])
    diff = whole.field(gx, gy, estimate=False).sigma - far.field(gx, gy, estimate=False).sigma
    diff[..., 1, 1] += 1.0
    assert np.abs(diff).max() < 1e-12


def test_a_far_field_and_a_face_load_given_together_are_refused():
    load = from_pattern(Wedge(position=0.2), CENTRES)
    with pytest.raises(ValueError, match="not two of them"):
        solve_collinear("lefm", centres=CENTRES, half_lengths=HALVES, nu=NU, sigma=1.0, load=load)


# ------------------------------------------------------------------ constant tension (Q20)-(Q21)
GAMMA0 = 0.05


def tension(load, ends=ENDS, tol=1e-10, **kw):
    return solve_collinear("constant", centres=[(lo + hi) / 2 for lo, hi in ends],
                           half_lengths=[(hi - lo) / 2 for lo, hi in ends], nu=NU, sigma=0.0, gamma0=GAMMA0,
                           load=load, tol=tol, **kw)


@pytest.mark.parametrize("pattern", [Wedge(position=0.3), Patch(extent=0.5)])
def test_rices_j_about_every_tip_of_a_tensioned_face_loaded_pair_is_its_g_and_the_faces_carry_the_load(pattern):
    """The constant model's field under a face load: every crack's hp Cauchy integrals (Q11) on the
    meshes graded to the load (a force's jump of ``phi`` lies on an element boundary). ``J_bulk +
    gamma0 phi(r)^2`` on a circle of radius 0.1 about each tip equals that tip's ``G = gamma0 phi_T^2``
    (E3) to 1e-9; on the faces, off the breakpoints, ``sigma22 = -p - gamma0 u2,11`` (the jump momentum
    balance (3.41)) to 1e-7 of the largest load; at a force the field is NaN; and a whole-face
    pressure's field is the far field's less its uniform ``sigma22``."""
    load = from_pattern(pattern, CENTRES)
    sol = tension(load, tol=1e-9)
    for t in sol.tips:
        j = sol.j_integral(t.crack, 0 if t.side == "left" else 1, 0.1)
        assert j["total"] == pytest.approx(t.energy_release_rate, rel=1e-9)
    x = np.array([-2.3, -2.2, -1.9, -1.6, -1.3, -0.9, -0.7, 0.9, 1.2, 1.45, 1.7, 2.05, 2.3])
    f = sol.field(x, np.full(x.size, 1e-12), estimate=False)
    crack = (x > 0).astype(int)
    curvature = np.array([float(sol.rep.curvature(k, np.array(xi))) for k, xi in zip(crack, x, strict=True)])
    np.testing.assert_allclose(f.sigma[:, 1, 1], -load.pressure(x) - GAMMA0 * curvature, atol=1e-7 * load.largest())
    if load.forces:
        xf = np.array([xf for xf, _ in load.forces])
        assert np.isnan(sol.field(xf, np.zeros_like(xf), estimate=False).sigma[:, 1, 1]).all()
    whole = tension(from_pattern(Patch(extent=5.0), CENTRES))
    far = solve_collinear("constant", centres=CENTRES, half_lengths=HALVES, nu=NU, sigma=1.0, gamma0=GAMMA0, tol=1e-10)
    gx, gy = np.meshgrid(np.linspace(-3.0, 3.0, 7), [0.05, 0.5, 2.0])
    diff = whole.field(gx, gy, estimate=False).sigma - far.field(gx, gy, estimate=False).sigma
    diff[..., 1, 1] += 1.0
    assert np.abs(diff).max() < 1e-10


def test_a_tensioned_face_loaded_rows_field_is_periodic_and_has_rices_j_equal_to_each_tips_g():
    """A periodic row of tensioned cracks under a face load (the cell's loads repeat with its cracks):
    the row's cotangent kernel (Q12) on the loaded meshes. J about every tip is its ``G`` to the tol, the
    field repeats with the period, the faces carry ``-p - gamma0 u2,11``, and a whole-face pressure's
    field is the far-field row's less its uniform ``sigma22`` (wedges: the plane's test takes the patch too)."""
    load = from_pattern(Wedge(position=0.3), CENTRES)
    sol = tension(load, tol=1e-9, period=8.0)
    for t in sol.tips:                  # to the solve's tol (measured 5e-11); 200 contour points give 800's J
        j = sol.j_integral(t.crack, 0 if t.side == "left" else 1, 0.1, points=200)
        assert j["total"] == pytest.approx(t.energy_release_rate, rel=1e-9)
    x = np.array([-2.3, -1.9, -0.7, 1.2, 1.7, 2.3])
    f = sol.field(x, np.full(x.size, 1e-12), estimate=False)
    crack = (x > 0).astype(int)
    curvature = np.array([float(sol.rep.curvature(k, np.array(xi))) for k, xi in zip(crack, x, strict=True)])
    np.testing.assert_allclose(f.sigma[:, 1, 1], -load.pressure(x) - GAMMA0 * curvature, atol=1e-7 * load.largest())
    shifted = sol.field(np.array([0.3, 8.3, -15.7]), np.array([0.7, 0.7, 0.7]), estimate=False).sigma
    assert np.abs(shifted - shifted[0]).max() < 1e-12
    whole = tension(from_pattern(Patch(extent=3.9), CENTRES), period=8.0)
    far = solve_collinear("constant", centres=CENTRES, half_lengths=HALVES, nu=NU, sigma=1.0, gamma0=GAMMA0, tol=1e-10,
                          period=8.0)
    gx, gy = np.meshgrid(np.linspace(-3.0, 3.0, 7), [0.05, 0.5, 2.0])
    diff = whole.field(gx, gy, estimate=False).sigma - far.field(gx, gy, estimate=False).sigma
    diff[..., 1, 1] += 1.0
    assert np.abs(diff).max() < 1e-10


def test_tension_under_a_pressure_on_every_face_is_the_far_field():
    """The same meshes (no breakpoint on the faces) and right side; the own blocks are assembled here,
    not scaled from the cached unit crack, so they agree to rounding."""
    sol = tension(from_pattern(Patch(extent=5.0), CENTRES))
    ref = solve_collinear("constant", centres=CENTRES, half_lengths=HALVES, nu=NU, sigma=1.0, gamma0=GAMMA0, tol=1e-10)
    np.testing.assert_allclose([t.tip_slope for t in sol.tips], [t.tip_slope for t in ref.tips], rtol=1e-13)


@pytest.mark.parametrize("pattern", [Wedge(position=0.3), Profile(x=(0.0, 0.4, 0.9), p=(1.0, 1.0, -0.5))])
def test_one_tensioned_crack_is_the_single_cracks_symmetric_hp_solve(pattern):
    """The whole crack with its breakpoints on both halves against :mod:`quasistatic.methods.hpload`'s
    half crack (symmetry, its own mesh and degrees), each within its estimate."""
    from quasistatic import solve
    sol = tension(from_pattern(pattern, [0.0]), [(-1.0, 1.0)])
    one = solve("constant", nu=NU, sigma=1.0, gamma0=GAMMA0, load=pattern, tol=1e-10)
    for t in sol.tips:
        bound = t.energy_release_rate_error + one.error_estimates["energy_release_rate"]
        assert abs(t.energy_release_rate - one.energy_release_rate) <= bound
        assert abs(t.energy_release_rate - one.energy_release_rate) < 1e-9 * one.energy_release_rate
    x = np.array([-0.9, -0.35, 0.1, 0.6])
    np.testing.assert_allclose(sol.opening(0, x), one.opening(np.abs(x)), rtol=1e-8)


@pytest.mark.parametrize("b", [0.0, 0.3, 0.97])
def test_the_faces_slopes_either_side_of_a_force_jump_by_p_over_gamma0_and_are_the_symmetric_solves(b):
    """(Q28) ``slope_limits``: on one crack, the two faces' slopes just left and right of each wedge
    force are the single crack's symmetric hp solve's (its own mesh: the force on the half crack), and
    ``-phi(-x)`` at the mirrored force (``phi`` odd); across each force they jump by ``-P / gamma0``
    (C1); a centre force's are ``-+P / (2 gamma0)`` (C3).  A force 0.03 from the tip sits on the tip
    grading's node (merged within 1e-13): the limits are taken there."""
    from quasistatic import solve
    from quasistatic.collinear_solution import slope_limits
    pattern = Wedge(position=b)
    load = from_pattern(pattern, [0.0])
    sol = tension(load, [(-1.0, 1.0)])
    one = solve("constant", nu=NU, sigma=1.0, gamma0=GAMMA0, load=pattern, tol=1e-10)
    points = [x for x, _ in load.forces]
    limits = slope_limits(sol.rep, points)
    for (x, p), (left, right) in zip(load.forces, limits, strict=True):
        side = [float(one.slope(np.array(np.nextafter(abs(x), d)))) for d in (-np.inf, np.inf)]
        want = side if x > 0 else [-side[1], -side[0]]
        np.testing.assert_allclose([left, right], want, rtol=1e-9)
        assert GAMMA0 * (right - left) == pytest.approx(-p, rel=1e-12)
    if b == 0.0:
        np.testing.assert_allclose(limits[0], [1.0 / (2 * GAMMA0), -1.0 / (2 * GAMMA0)], rtol=1e-12)


def test_the_slope_limits_of_a_wedged_pair_jump_at_each_force_and_are_one_value_elsewhere():
    from quasistatic.collinear_solution import slope_limits
    load = from_pattern(Wedge(position=0.3), CENTRES)
    sol = tension(load)
    limits = slope_limits(sol.rep, [x for x, _ in load.forces])
    np.testing.assert_allclose(GAMMA0 * (limits[:, 1] - limits[:, 0]), [-p for _, p in load.forces], rtol=1e-12)
    inside, between = slope_limits(sol.rep, [-1.0, 0.0])        # on crack 0 off its forces; the ligament
    assert inside[0] == inside[1] == pytest.approx(float(sol.slope(0, np.array([-1.0]))[0]), rel=1e-14)
    assert list(between) == [0.0, 0.0]


def test_a_tensioned_row_under_a_pressure_on_every_face_is_the_far_fields_row_and_obeys_betti():
    centres = [(lo + hi) / 2 for lo, hi in ROUNDING]
    halves = [(hi - lo) / 2 for lo, hi in ROUNDING]
    sol = tension(from_pattern(Patch(extent=5.0), centres), ROUNDING, period=PERIOD)
    ref = solve_collinear("constant", centres=centres, half_lengths=halves, nu=NU, sigma=1.0, gamma0=GAMMA0,
                          tol=1e-10, period=PERIOD)
    np.testing.assert_allclose([t.tip_slope for t in sol.tips], [t.tip_slope for t in ref.tips], rtol=1e-13)
    x1, x2 = -1.2, 1.5
    at2 = tension(LineLoad(((x1, 1.0),), ()), ROUNDING, period=PERIOD).opening(1, np.array([x2]))[0]
    at1 = tension(LineLoad(((x2, 1.0),), ()), ROUNDING, period=PERIOD).opening(0, np.array([x1]))[0]
    assert at2 == pytest.approx(at1, rel=1e-9)


def test_tension_obeys_betti_across_the_ligament_and_carries_each_force_by_the_strings():
    x1, x2 = -1.2, 1.9
    at2 = tension(LineLoad(((x1, 1.0),), ())).opening(1, np.array([x2]))[0]
    sol = tension(LineLoad(((x2, 1.0),), ()))
    assert at2 == pytest.approx(sol.opening(0, np.array([x1]))[0], rel=1e-9)
    # (C1): gamma0 [phi] = -P across the force, and the opening is finite there
    jump = sol.slope(1, np.array([x2 + 1e-13]))[0] - sol.slope(1, np.array([x2 - 1e-13]))[0]
    assert GAMMA0 * jump == pytest.approx(-1.0, rel=1e-9)
    assert np.isfinite(sol.opening(1, np.array([x2]))).all()


def test_each_tensioned_tips_g_is_the_compliance_of_its_own_advance_under_wedges():
    """(Q21): ``G_T = gamma0 phi_T^2`` (E3) against ``(1/2) dW/dl_T``, ``W = sum_f 2 P u2(x_f)`` at fixed
    forces (docs/loads_constant.md (C5)), by Richardson's central differences."""
    load = from_pattern(Wedge(position=0.3), CENTRES)
    tip = (0, 1)
    g = tension(load, tol=1e-9).tips[1].energy_release_rate

    def work(ends):                      # one solve at degree 16 (G to about 1e-10 here)
        geometry = collinear([(lo + hi) / 2 for lo, hi in ends], [(hi - lo) / 2 for lo, hi in ends])
        rep, _ = collinear_hpload.solve(geometry, 16, GAMMA0, 1.0 / (2.0 * (1.0 - NU**2)), load)
        return sum(2.0 * p * rep.opening(0 if x < 0 else 1, np.array([x]))[0] for x, p in load.forces)
    d = lambda h: (work(moved(tip, h)) - work(moved(tip, -h))) / (2 * h)
    assert 0.5 * (4 * d(5e-4) - d(1e-3)) / 3 == pytest.approx(g, rel=1e-7)


@pytest.mark.parametrize("model", ["lefm", "constant"])
def test_a_mirror_symmetric_wedged_pair_has_mirror_symmetric_tips(model):
    """Forces at the cracks' centres ``-1.3`` and ``1.3`` (where ``x - left`` rounds past the centre node;
    a breakpoint there once lost its grading on one side): the outer tips agree, and so do the inner."""
    load = from_pattern(Wedge(position=0.0), [-1.3, 1.3])
    g = [t.energy_release_rate for t in (tension(load, [(-2.3, -0.3), (0.3, 2.3)], tol=1e-8) if model == "constant"
                                        else loaded(load, [(-2.3, -0.3), (0.3, 2.3)], tol=1e-10)).tips]
    assert g[0] == pytest.approx(g[3], rel=1e-9) and g[1] == pytest.approx(g[2], rel=1e-9)
    assert g[1] > g[0]                                  # the inner tips are amplified


def test_faces_closed_by_a_compressive_profile_are_reported_even_with_a_force_on_the_profiles_points():
    """The interpenetration note looks at the finite openings: a force at a profile point (where LEFM's
    opening is infinite) once made every opening look small beside it."""
    closing = LineLoad(((-1.5, 0.2),), ((-2.5, -0.5, -1.0, -1.0),))      # a closing pressure, a force at the centre
    sol = loaded(closing)
    assert "interpenetrate" in sol.interpenetration()
    assert loaded(LineLoad(((-1.5, 0.2),), ())).interpenetration() == ""


#: the loads of the cross-work tests on a pair at -+1.3: the far field, wedges at two positions, a
#: patch and a profile reaching the outer faces
CROSS_CENTRES = (-1.3, 1.3)
CROSS_LOADS = {"remote": None, "wedge": from_pattern(Wedge(position=0.2), CROSS_CENTRES),
               "wedge2": from_pattern(Wedge(position=0.5), CROSS_CENTRES),
               "patch": from_pattern(Patch(extent=0.5), CROSS_CENTRES),
               "profile": from_pattern(Profile(x=(0.0, 1.5, 2.0, 10.0), p=(0.0, 0.0, -1.0, -1.0)), CROSS_CENTRES)}


def _cross(model: str, a: str, b: str, sols: dict) -> tuple[float, float]:
    """``(C_ab, C_ba)``: load ``a`` on ``b``'s opening and ``b`` on ``a``'s, over both cracks (Q30)."""
    from quasistatic.collinear_solution import cross_conjugate
    la, lb = CROSS_LOADS[a], CROSS_LOADS[b]
    c_ab = sum(cross_conjugate(sols[b].rep, model, lb, la, k) for k in range(2))
    c_ba = sum(cross_conjugate(sols[a].rep, model, la, lb, k) for k in range(2))
    return c_ab, c_ba


@pytest.mark.parametrize("model", ["lefm", "constant"])
def test_the_cross_works_of_two_loads_are_symmetric_as_bettis_theorem_says(model, monkeypatch):
    """(Q30): ``int p_a [u_b] + sum P_a [u_b](x_f)`` equals the same with ``a`` and ``b`` exchanged.
    Constant tension (solves at tol 1e-10): every pair within 1e-9.  LEFM: exactly where no pressure
    is integrated against a force's log-infinite opening (to 1e-13); where one is, the integral
    converges to the point evaluation with the Gauss points (``WORK_POINTS`` 96: within 5e-8;
    400: within 2e-10), which is why the parts' cross works take the point evaluation there."""
    import quasistatic.collinear_solution as cs
    kw = {"gamma0": 0.05} if model == "constant" else {}
    sols = {k: solve_collinear(model, centres=list(CROSS_CENTRES), half_lengths=[1.0, 1.0], nu=0.33,
                               sigma=1.0 if v is None else 0.0, load=v, tol=1e-10, **kw) for k, v in CROSS_LOADS.items()}
    singular = {(a, b) for a in ("wedge", "wedge2") for b in ("patch", "profile")}
    for a, b in itertools.combinations(CROSS_LOADS, 2):
        c_ab, c_ba = _cross(model, a, b, sols)
        asym = abs(c_ab - c_ba) / max(abs(c_ab), abs(c_ba))
        if model == "constant":
            assert asym <= 1e-9, (a, b, asym)
        elif (a, b) not in singular:
            assert asym <= 1e-13, (a, b, asym)
        else:
            assert asym <= 5e-8, (a, b, asym)
    if model == "lefm":
        monkeypatch.setattr(cs, "WORK_POINTS", 400)
        for a, b in sorted(singular):
            c_ab, c_ba = _cross(model, a, b, sols)
            assert abs(c_ab - c_ba) <= 2e-10 * abs(c_ab), (a, b)
