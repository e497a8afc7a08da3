"""Face loads (issue 26): LEFM's closed forms (L1)-(L12) against independent quadratures, limits
and each other (docs/loads.md)."""

import itertools
import math

import numpy as np
import pytest
from scipy import integrate

from quasistatic import solve
from quasistatic.loads import Patch, Profile, Remote, Wedge, make_load

NU = 0.3
A = 2.0
PROFILE = Profile(x=(0.0, 0.7, 1.5, 2.6), p=(2.0, -1.0, 0.5, 0.25))


def k1_by_quadrature(load, a):
    """``K / (F sqrt a) = (2 / sqrt(pi)) int_0^a p(x) / sqrt(a^2 - x^2) dx`` by QUADPACK's
    algebraic-weight rule (``(a - x)^(-1/2)``), split at the pressure's kinks."""
    def f(x):
        return float(load.pressure(a, np.array([x / a]))[0]) / math.sqrt(a + x)
    cuts = sorted({0.0, a, *[min(v, a) for v in getattr(load, "x", ())], getattr(load, "extent", a)} - {None})
    cuts = [c for c in cuts if c <= a]
    total = 0.0
    for lo, hi in itertools.pairwise(cuts):
        if hi > lo:
            total += integrate.quad(f, lo, hi, weight="alg", wvar=(0.0, -0.5), epsabs=1e-14, epsrel=1e-13)[0] \
                if hi == a else integrate.quad(lambda x: f(x) / math.sqrt(a - x), lo, hi, epsabs=1e-14, epsrel=1e-13)[0]
    return 2.0 / math.sqrt(math.pi) * total


@pytest.mark.parametrize("load", [Patch(extent=0.8), Patch(extent=5.0), PROFILE,
                                  Profile(x=(0.0, 3.0), p=(1.0, 1.0))], ids=["patch", "patch-whole", "profile", "flat"])
def test_k1_of_pressures_equals_the_weighted_integral_by_quadpack(load):
    assert load.k1(A) == pytest.approx(k1_by_quadrature(load, A), rel=1e-12, abs=1e-14)


def test_a_pressure_on_the_whole_crack_and_a_flat_profile_are_the_far_field():
    x = np.linspace(-0.999, 0.999, 9)
    for load in (Patch(extent=A), Patch(extent=3 * A), Profile(x=(0.0, 10.0), p=(1.0, 1.0))):
        assert load.k1(A) == pytest.approx(math.sqrt(math.pi), rel=1e-14)
        assert np.allclose(load.opening(A, x, NU), Remote().opening(A, x, NU), rtol=1e-10, atol=1e-13)
        assert load.volume(A, NU) == pytest.approx(solve("lefm", nu=NU, sigma=1.0).crack_volume, rel=1e-13)
    ahead = 1.0 + np.geomspace(1e-3, 1.0, 5)
    assert np.allclose(Patch(extent=3 * A).stress_ahead(A, ahead) + 1.0, Remote().stress_ahead(A, ahead),
                       rtol=1e-10)


def _narrow(b, w):
    """``F/2`` spread over ``|x - b| < w`` (a profile): the wedge's limit as ``w -> 0``."""
    p = 1.0 / (3.998 * w)              # the plateau and its two short ramps carry F/2 = 1/2 exactly
    return Profile(x=(0.0, b - w, b - 0.999 * w, b + 0.999 * w, b + w, 3.0), p=(0.0, 0.0, p, p, 0.0, 0.0))


@pytest.mark.parametrize("b", [0.3, 1.2])
def test_wedge_forms_are_the_limit_of_a_narrowing_pressure_at_second_order(b):
    """(L2), (L7), (L10)-(L12) against the same quantities of a pressure ``F / (4 w)`` on
    ``|x - b| < w``: the differences fall like ``w^2``."""
    wedge = Wedge(position=b)
    x = np.array([0.05, 0.4, 0.85])
    ahead = np.array([1.01, 1.3])
    gaps = []
    for w in (0.02, 0.01):
        nar = _narrow(b, w)
        gaps.append([abs(nar.k1(A) / wedge.k1(A) - 1.0), abs(nar.volume(A, NU) / wedge.volume(A, NU) - 1.0),
                     np.max(np.abs(nar.opening(A, x, NU) / wedge.opening(A, x, NU) - 1.0)),
                     np.max(np.abs(nar.stress_ahead(A, ahead) / wedge.stress_ahead(A, ahead) - 1.0))])
    gaps = np.array(gaps)
    assert np.all(gaps[1] < 1e-4)
    assert np.all(gaps[0] / gaps[1] > 3.0)           # second order: 4 at halving, up to rounding


@pytest.mark.parametrize("load", [Wedge(position=0.5), Wedge(position=0.0), Patch(extent=0.9), PROFILE],
                         ids=["wedge", "wedge-centre", "patch", "profile"])
def test_the_opening_near_the_tip_gives_the_intensity_k1(load):
    """``u2 ~ (2 K / E') sqrt(2 r / pi)`` at the tip: the opening (L6)/(L7) and ``k1`` (L2)-(L4)
    are independent formulas; the ratio tends to 1 like ``r``."""
    r = np.array([1e-4, 1e-6])
    u = load.opening(A, 1.0 - r, NU)
    est = u / (2.0 * (1.0 - NU**2) * np.sqrt(2.0 * r / math.pi))
    assert abs(est[1] / load.k1(A) - 1.0) < 1e-5
    assert abs(est[1] / load.k1(A) - 1.0) < abs(est[0] / load.k1(A) - 1.0)


@pytest.mark.parametrize("load", [Wedge(position=0.5), Patch(extent=0.9), PROFILE], ids=["wedge", "patch", "profile"])
def test_the_stress_ahead_near_the_tip_gives_the_intensity_k1(load):
    """``sigma22 = K / sqrt(2 pi r) + c0 + O(sqrt r)`` ahead (L12) (``K = F k1 sqrt(a)``; in units of
    ``a``, ``k1 / sqrt(2 pi r*)``): the intensity extrapolated from two distances, against ``k1``."""
    r = np.array([1e-6, 1e-7])
    est = load.stress_ahead(A, 1.0 + r) * np.sqrt(2.0 * math.pi * r)          # k1 + c0 sqrt(2 pi r)
    k = est[1] - (est[0] - est[1]) * np.sqrt(r[1]) / (np.sqrt(r[0]) - np.sqrt(r[1]))
    assert k == pytest.approx(load.k1(A), rel=1e-6)


@pytest.mark.parametrize("load", [Patch(extent=0.9), PROFILE], ids=["patch", "profile"])
def test_the_volume_by_betti_equals_the_integral_of_the_opening(load):
    """(L10) (the reciprocal theorem against the far field) against ``2 int u2`` of (L6), by
    Gauss-Legendre in ``x = sin(theta)``."""
    kinks = sorted({min(v / A, 1.0) for v in (*getattr(load, "x", ()), getattr(load, "extent", A))} | {0.0, 1.0})
    g, w = np.polynomial.legendre.leggauss(60)
    total = 0.0
    for lo, hi in itertools.pairwise(kinks):   # Gauss-Legendre between the kinks
        t = 0.5 * (lo + hi) + 0.5 * (hi - lo) * g
        total += 0.5 * (hi - lo) * float(np.sum(w * load.opening(A, t, NU)))
    assert load.volume(A, NU) == pytest.approx(4.0 * total, rel=1e-6)           # 2 faces x 2 halves


@pytest.mark.parametrize("load", [Patch(extent=0.9), PROFILE, Wedge(position=0.6)], ids=["patch", "profile", "wedge"])
def test_face_u1_has_slope_minus_one_plus_nu_one_minus_two_nu_times_the_pressure(load):
    """(L11): ``u1,1 = -(1 + nu)(1 - 2 nu) p`` on the faces; for the wedge, a jump of
    ``-(1 + nu)(1 - 2 nu) / (2 a)`` at ``b``."""
    c = -(1.0 + NU) * (1.0 - 2.0 * NU)
    if isinstance(load, Wedge):
        b = load.position / A
        jump = load.face_u1(A, np.array([b + 1e-9]), NU) - load.face_u1(A, np.array([b - 1e-9]), NU)
        assert jump[0] == pytest.approx(c / (2.0 * A), rel=1e-12)
        return
    x = np.array([0.1, 0.2, 0.5, 0.6, 0.95])
    h = 1e-6
    slope = (load.face_u1(A, x + h, NU) - load.face_u1(A, x - h, NU)) / (2 * h)
    assert np.allclose(slope, c * load.pressure(A, x), rtol=1e-6, atol=1e-9)


def test_make_load_reads_the_scene_keys():
    assert make_load({}) == Remote()
    assert make_load({"pattern": "wedge", "position": 0.5}) == Wedge(position=0.5)
    assert make_load({"pattern": "pressure", "extent": 0.7}) == Patch(extent=0.7)
    assert make_load({"pattern": "profile", "x": [0, 1], "p": [1, 0]}) == Profile(x=(0.0, 1.0), p=(1.0, 0.0))


@pytest.mark.parametrize("load", [Wedge(position=0.0), Wedge(position=0.8), Patch(extent=0.8), Patch(extent=5.0),
                                  PROFILE], ids=["centre", "wedge", "patch", "patch-whole", "profile"])
def test_the_work_of_each_load_gives_irwins_release_rate_by_compliance(load):
    """(L14)-(L15): ``G = (1/4) dW/da`` at fixed body loads (a fourth-order difference in ``a`` of
    ``W = a^2 work``, ``E = F = 1``) is Irwin's ``(1 - nu^2) K^2`` per tip from (L1)-(L4): the
    regularised opening at point forces, and QUADPACK's double integral of a pressure against (L6)."""
    h = 1e-3
    w = [(A + k * h) ** 2 * load.work(A + k * h, NU) for k in (-2, -1, 1, 2)]
    dw = (w[0] - 8.0 * w[1] + 8.0 * w[2] - w[3]) / (12.0 * h)
    assert 0.25 * dw == pytest.approx((1.0 - NU * NU) * load.k1(A) ** 2 * A, rel=1e-9)


def test_the_work_of_a_wedge_is_the_opening_at_the_forces_less_an_a_independent_logarithm():
    """(L15): ``2 F u2(b)`` of (L7) at ``x = b + d``, plus ``(2 (1 - nu^2) / pi) ln d`` (the
    logarithm in the length unit), tends to ``W`` as ``d -> 0`` (at the rate ``d ln d``); and the
    far field's work is ``sigma Delta V`` (L10)."""
    b, d = 0.8, 1e-9
    load = Wedge(position=b)
    u2 = A * float(load.opening(A, np.array([(b + d) / A]), NU)[0])            # u2 = a u2*, F = E = 1
    regular = 2.0 * u2 + 2.0 * (1.0 - NU * NU) / math.pi * math.log(d)
    assert regular == pytest.approx(A * A * load.work(A, NU), rel=1e-7)
    assert Remote().work(A, NU) == pytest.approx(Remote().volume(A, NU), rel=1e-15)
