"""The constant-tension model under face loads (issue 26; docs/loads_constant.md): hp collocation
graded to the load's breakpoints, against the far field, the local analysis (C1)-(C3), Betti's
theorem, the compliance ``G`` at fixed body loads (C5), LEFM's closed forms as ``gamma0 -> 0`` and
QUADPACK's residual."""

import itertools
import math

import numpy as np
import pytest

from quasistatic import solve
from quasistatic.loads import Patch, Profile, Remote, Wedge
from quasistatic.methods import hp, hpload

NU = 0.3
ZETA = 1.0 / (2.0 * (1.0 - NU * NU))
GAMMA = 0.05
LOADS = {"wedge": Wedge(position=0.4), "centre": Wedge(position=0.0), "patch": Patch(extent=0.5),
         "profile": Profile(x=(0.0, 0.3, 0.8), p=(1.0, -0.5, 0.2))}


def series(load, p=20, gamma=GAMMA, levels=None):
    return hpload.solve_under_load(p, gamma, ZETA, load, levels=levels)[0]


def _integral_of_opening(rep, c):
    """``int_0^c u2`` by 40-point Gauss-Legendre on each element (the opening is a polynomial and
    the tip's ``s^2 ln s`` there), independent of the series' own closed-form integrals."""
    cuts = np.unique(np.concatenate([[0.0, c], (1.0 - rep.dist)[(1.0 - rep.dist) < c]]))
    g, w = np.polynomial.legendre.leggauss(40)
    return sum(0.5 * (hi - lo) * np.sum(w * rep.opening(0.5 * (lo + hi) + 0.5 * (hi - lo) * g))
               for lo, hi in itertools.pairwise(cuts))


def test_a_pressure_on_the_whole_crack_is_the_far_field_solve():
    remote, _ = hp.solve_hp(20, GAMMA, ZETA, 1.0)
    for load in (Patch(extent=1.0), Patch(extent=3.0), Remote(), Profile(x=(0.0, 5.0), p=(1.0, 1.0))):
        rep = series(load)
        assert rep.tip_slope == pytest.approx(remote.tip_slope, rel=1e-13)
        assert rep.crack_volume == pytest.approx(remote.crack_volume, rel=1e-13)


@pytest.mark.parametrize("name", list(LOADS))
def test_the_tip_slope_converges_exponentially_in_the_degree_and_the_estimate_bounds_its_error(name):
    """Against a reference three degrees higher on a tip grading four levels deeper: the changes
    per step of 4 in the degree fall by at least 10 until the floor near 1e-11, and ``solve``'s
    estimate at tol 1e-9 bounds the true error."""
    load = LOADS[name]
    ref = series(load, p=28, levels=hp.levels_for(GAMMA / ZETA) + 4).tip_slope
    errors = [abs(series(load, p).tip_slope - ref) / abs(ref) for p in (8, 12, 16)]
    assert errors[1] < errors[0] / 10 and (errors[2] < errors[1] / 10 or errors[2] < 1e-11)
    sol = solve("constant", nu=NU, sigma=1.0, gamma0=GAMMA, load=load, tol=1e-9)
    true = abs(sol.tip_slope - ref)
    assert true <= sol.error_estimates["tip_slope"] + 1e-13 * abs(ref)
    assert sol.error_estimates["tip_slope"] <= 1e-9 * abs(sol.tip_slope)


@pytest.mark.parametrize("b", [0.4, 0.0])
def test_the_slope_jumps_by_the_force_over_the_tension_at_a_wedge_force(b):
    """(C1)/(C3): ``gamma [phi]_b = -P`` (``P = 1/2`` per face at ``+-b``; ``1`` at the centre),
    read from the series' one-sided limits a hair either side of the node."""
    rep = series(Wedge(position=b))
    eps = 1e-13
    if b > 0:
        jump = rep.slope(np.array(b + eps)) - rep.slope(np.array(b - eps))
        assert GAMMA * jump == pytest.approx(-0.5, rel=1e-9)
    else:
        assert rep.slope(np.array(eps)) == pytest.approx(-1.0 / (2.0 * GAMMA), rel=1e-9)


def test_the_slope_near_a_wedge_force_follows_the_local_log_term():
    """(C2): ``phi(b + d) = phi(b+) + c d ln d + c' d + O(d^2 ln^2 d)`` with ``c = zeta [phi] / (pi gamma)``,
    so the difference quotients ``q(d) = (phi(b + d) - phi(b+)) / d`` at two distances give
    ``c = (q(d1) - q(d2)) / ln(d1/d2)`` up to ``O(d ln^2 d)``."""
    b = 0.4
    rep = series(Wedge(position=b), p=24)
    c = ZETA * (-0.5 / GAMMA) / (math.pi * GAMMA)
    base = float(rep.slope(np.array(b + 1e-15)))

    def q(d):
        return (float(rep.slope(np.array(b + d))) - base) / d
    for d1, d2 in ((1e-5, 1e-6), (1e-6, 1e-7)):
        assert (q(d1) - q(d2)) / math.log(d1 / d2) == pytest.approx(c, rel=1e-3)


def test_betti_a_wedge_force_and_a_pressure_do_equal_work_on_each_other():
    """Reciprocity per face: the forces ``1/2`` at ``+-b`` on the patch's opening, ``u2_P(b)``,
    equal the patch's pressure on the wedge's opening, ``2 int_0^c u2_W``."""
    b, c = 0.4, 0.6
    wedge, patch = series(Wedge(position=b)), series(Patch(extent=c))
    w_ab = float(patch.opening(np.array(b)))
    w_ba = 2.0 * _integral_of_opening(wedge, c)
    assert w_ab == pytest.approx(w_ba, rel=1e-10)


@pytest.mark.parametrize("load", [Wedge(position=0.4), Wedge(position=0.0), Patch(extent=0.5), Patch(extent=3.0),
                                  Profile(x=(0.0, 0.5, 1.2), p=(1.0, 0.5, -0.2))],
                         ids=["wedge", "centre", "patch", "whole", "profile"])
def test_the_release_rate_by_compliance_at_fixed_body_loads_is_gamma0_phi1_squared(load):
    """(C5): ``G = (1/4) dW/da`` at fixed body loads (``W`` the work of the loads on both faces, a
    fourth-order difference in ``a`` of dimensional solves, ``E = F = 1``) equals (E3)
    ``gamma0 phi(1)^2`` per tip, the identity issue 11 proved for the far field."""
    g0, a, h = 0.05, 1.0, 1e-3

    def work(a):
        unit, scale = load.scaled(a)
        rep = hpload.solve_under_load(20, g0 / a, ZETA, unit, factor=scale)[0]
        if isinstance(load, Wedge):
            return 2.0 * a * float(rep.opening(np.array(load.position / a)))     # 2 F u2(b), u2 = a u2*
        pieces = load.pieces(a)
        total = 0.0
        for lo, hi, p_lo, p_hi in pieces:
            g, w = np.polynomial.legendre.leggauss(40)
            cuts = np.unique(np.concatenate([[lo, hi], (1.0 - rep.dist)[((1.0 - rep.dist) > lo)
                                                                          & ((1.0 - rep.dist) < hi)]]))
            for t0, t1 in itertools.pairwise(cuts):
                t = 0.5 * (t0 + t1) + 0.5 * (t1 - t0) * g
                pressure = p_lo + (p_hi - p_lo) * (t - lo) / (hi - lo)
                total += 0.5 * (t1 - t0) * np.sum(w * pressure * rep.opening(t))
        return 4.0 * a * a * total                                               # 2 faces, |x| < a
    w = [work(a + k * h) for k in (-2, -1, 1, 2)]
    dw = (w[0] - 8.0 * w[1] + 8.0 * w[2] - w[3]) / (12.0 * h)
    unit, scale = load.scaled(a)
    rep = hpload.solve_under_load(20, g0 / a, ZETA, unit, factor=scale)[0]
    assert 0.25 * dw == pytest.approx(g0 * rep.tip_slope**2, rel=1e-9)
    # the method's own W (the dynamic budget's), by parts on phi, against this test's route through u2
    assert a * a * scale * hpload.load_work(rep, unit) == pytest.approx(work(a), rel=1e-12)


def test_as_the_tension_vanishes_the_volume_tends_to_lefm_like_gamma_log_gamma():
    """The crack volume under a patch against LEFM's (L10): the relative difference falls with
    ``gamma0`` (like ``gamma0 ln(1/gamma0)``, the tip layer's)."""
    load = Patch(extent=0.6)
    lefm = load.volume(1.0, NU)
    diffs = []
    for g in (1e-2, 1e-3, 1e-4):
        sol = solve("constant", nu=NU, sigma=1.0, gamma0=g, load=load, tol=1e-9)
        diffs.append(abs(sol.crack_volume - lefm) / lefm)
    for (g1, d1), (g2, d2) in zip(zip((1e-2, 1e-3), diffs[:-1], strict=True),
                                  zip((1e-3, 1e-4), diffs[1:], strict=True), strict=True):
        ratio = d1 / d2
        assert 0.6 * (g1 * math.log(1 / g1)) / (g2 * math.log(1 / g2)) < ratio < 1.5 * g1 / g2


@pytest.mark.parametrize("name", ["patch", "profile"])
def test_the_equation_holds_by_quadpack_at_points_off_the_breakpoints(name):
    sol = solve("constant", nu=NU, sigma=1.0, gamma0=GAMMA, load=LOADS[name], tol=1e-10)
    far = solve("constant", nu=NU, sigma=1.0, gamma0=GAMMA, method="hp", tol=1e-10)
    # QUADPACK's own floor: the far field's residual by the same quadrature
    assert sol.residual < 10.0 * max(far.residual, 1e-10)


def test_the_face_strain_under_the_whole_crack_pressure_is_the_far_fields_less_its_own_strain():
    """With ``p = 1`` on the whole crack the faces carry the far field's cracked-body part; the
    uncracked body's strain ``u1,1 = -nu (1 + nu) sigma`` (plane strain) is what differs."""
    x = np.array([0.1, 0.5, 0.9])
    load = solve("constant", nu=NU, sigma=1.0, gamma0=GAMMA, load=Patch(extent=2.0), tol=1e-10)
    far = solve("constant", nu=NU, sigma=1.0, gamma0=GAMMA, method="hp", tol=1e-10)
    assert np.allclose(load.face_strain(x) - NU * (1.0 + NU), far.face_strain(x), rtol=1e-9, atol=1e-12)
    assert np.allclose(load.stress_ahead(1.0 + x) + 1.0, far.stress_ahead(1.0 + x), rtol=1e-8)


def test_solve_names_the_method_and_refuses_what_it_does_not_solve_under_a_load():
    sol = solve("constant", nu=NU, sigma=1.0, gamma0=GAMMA, load=Wedge(position=0.2))
    assert sol.method == "hp" and "breakpoints" in sol.choices[0] and not sol.warnings
    assert "wedge" in sol.summary()["load"]
    for kw, match in (({"model": "curvature", "gamma1": 0.01}, "load"), ({"method": "spectral"}, "method"),
                      ({"gamma0": 0.0}, "gamma0")):
        args = {"model": "constant", "nu": NU, "sigma": 1.0, "gamma0": GAMMA, "load": Wedge(position=0.2)}
        args.update(kw)
        with pytest.raises(ValueError, match=match):
            solve(args.pop("model"), **args)


def test_the_size_effect_table_of_the_docs_is_what_its_script_computes():
    """docs/loads_constant.md quotes ``a*/c`` at ``Lambda = 5`` for ``gamma0/(E c) = 0, 0.01, 0.05, 0.2``;
    docs/scripts/size_effect.py recomputes them (brentq on direct solves)."""
    import importlib.util
    import re
    from pathlib import Path
    root = Path(__file__).resolve().parents[3]
    spec = importlib.util.spec_from_file_location("size_effect", root / "docs" / "scripts" / "size_effect.py")
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    row = re.search(r"^\| 5 \| ([\d.]+) \| ([\d.]+) \| ([\d.]+) \| ([\d.]+) \|$",
                    (root / "docs" / "loads_constant.md").read_text(), re.MULTILINE)
    assert row
    for quoted, number in zip(row.groups(), (0.0, 0.01, 0.05, 0.2), strict=True):
        assert f"{script.arrest_length(5.0, number):.4f}" == quoted


@pytest.mark.parametrize("b", [0.0, 0.3])
def test_the_series_slopes_either_side_of_a_force_jump_by_p_over_gamma0_and_are_one_value_elsewhere(b):
    """``HpSeries.slope_sides``: across a wedge force ``P`` (per face) ``gamma0 [phi] = -P`` (C1), each
    side the limit of ``phi`` there (one ulp away: the grading's smallest element is 1e-12); at the
    centre ``phi(0-) = -phi(0+) = P / (2 gamma0)`` (C3); off the forces ``phi`` twice."""
    sol = solve("constant", nu=NU, sigma=1.0, gamma0=GAMMA, load=Wedge(position=b), tol=1e-10)
    rep = sol.representation
    (_, p), = Wedge(position=b).point_forces(1.0)
    left, right = rep.slope_sides(b)
    assert GAMMA * (right - left) == pytest.approx(-p, rel=1e-12)
    if b == 0.0:
        assert left == pytest.approx(-right, rel=1e-15) and right == pytest.approx(-p / (2 * GAMMA), rel=1e-12)
    else:
        beside = [float(sol.slope(np.array(np.nextafter(b, d)))) for d in (-np.inf, np.inf)]
        np.testing.assert_allclose([left, right], beside, rtol=1e-12)
    here = float(sol.slope(np.array(0.55)))
    assert rep.slope_sides(0.55) == (here, here)


#: loads on a crack of half-length 1.5 (body units), for the cross works of (Q30)/(D16)
CROSS = {"remote": Remote(), "wedge": Wedge(position=0.4), "centre": Wedge(position=0.0),
         "patch": Patch(extent=0.5), "linear": Profile(x=(0.0, 5.0), p=(0.0, -1.0)),
         "profile": Profile(x=(0.0, 1.0, 2.0), p=(1.0, 0.0, -1.0))}


def test_the_cross_works_of_two_loads_by_load_work_are_symmetric_as_bettis_theorem_says():
    """(D16): ``s_j W(rep_k, unit_j) = s_k W(rep_j, unit_k)`` for every pair, each part solved on its
    own mesh (graded to its own breakpoints), to 1e-10; the work of a load on its own opening is
    its ``load_work``.  ``load_work`` cuts at the other load's breakpoints: without them a patch's
    pressure step inside another mesh's element was off by 3e-5."""
    a = 1.5
    sols = {}
    for name, pattern in CROSS.items():
        unit, scale = pattern.scaled(a)
        sols[name] = (unit, scale, solve("constant", nu=0.25, sigma=scale, gamma0=0.05 / a, load=unit, tol=1e-10))
    for name in ("wedge", "patch", "profile"):
        unit, scale, sol = sols[name]
        assert scale * hpload.load_work(sol.representation, unit) == pytest.approx(sol.load_work, rel=1e-14)
    for j, k in itertools.combinations(CROSS, 2):
        (uj, sj, solj), (uk, sk, solk) = sols[j], sols[k]
        c_jk = sj * hpload.load_work(solk.representation, uj)
        c_kj = sk * hpload.load_work(solj.representation, uk)
        assert c_jk == pytest.approx(c_kj, rel=1e-10), (j, k)
