"""One LEFM crack under a load that is not even (docs/collinear_loads.md (Q13)-(Q16)), against truths
that do not use the closed forms: QUADPACK of the defining integrals, the even patterns' own closed
forms of :mod:`quasistatic.loads`, and a point force as the limit of a narrowing pressure."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate

from quasistatic.loads import Patch, Profile, Wedge
from quasistatic.methods import isolated_lefm as iso
from quasistatic.models.cracks import Crack
from quasistatic.models.line_loads import LineLoad, LocalLoad, from_pattern

NU = 0.3
#: an off-centre ramp, and a load that reaches the right tip
PIECES = [(-0.3, 0.8, 0.7, -1.2), (0.2, 1.0, 0.4, 2.0)]
#: distances beyond a tip (over a), both sides of the switch to Gauss-Legendre at FAR
DELTAS = [1e-6, 1e-3, 0.1, 1.0, 1.99, 2.01, 5.0, 50.0]


def _p(piece):
    lo, hi, p_lo, p_hi = piece
    return lambda t: p_lo + (p_hi - p_lo) * (t - lo) / (hi - lo)


def _quad(f, lo, hi, points=None):
    return integrate.quad(f, lo, hi, points=points, epsabs=1e-15, epsrel=1e-13, limit=400)[0]


@pytest.mark.parametrize("piece", PIECES)
@pytest.mark.parametrize("side", [0, 1])
def test_the_stress_beyond_a_tip_is_quadpacks_integral(piece, side):
    p, lo, hi = _p(piece), piece[0], piece[1]
    load = LocalLoad((), (piece,))
    for d in DELTAS:
        s = 1.0 + d if side == 1 else -(1.0 + d)
        root = math.sqrt(d * (2.0 + d))                  # sqrt(s^2 - 1) from the distance
        truth = _quad(lambda t, s=s: p(t) * math.sqrt(1.0 - t * t) / (s - t), lo, hi) / (math.pi * math.copysign(root, s))
        got = iso.stress_beyond(load, 1.0, np.array([d]), side)[0]
        assert got == pytest.approx(truth, rel=1e-12, abs=1e-15), d


@pytest.mark.parametrize("piece", PIECES)
def test_the_intensities_are_quadpacks_weighted_integrals(piece):
    p, lo, hi, a = _p(piece), piece[0], piece[1], 1.7
    load = LocalLoad((), (piece,))
    right = math.sqrt(a / math.pi) * _quad(lambda t: p(t) * math.sqrt((1 + t) / (1 - t)), lo, hi)
    left = math.sqrt(a / math.pi) * _quad(lambda t: p(t) * math.sqrt((1 - t) / (1 + t)), lo, hi)
    assert iso.stress_intensity(load, a, 1) == pytest.approx(right, rel=1e-12)
    assert iso.stress_intensity(load, a, 0) == pytest.approx(left, rel=1e-12)


@pytest.mark.parametrize("piece", PIECES)
def test_the_opening_is_quadpacks_arccosh_integral_and_the_volume_its_integral(piece):
    p, lo, hi, a = _p(piece), piece[0], piece[1], 1.7
    load = LocalLoad((), (piece,))
    for x in (-0.999, -0.95, -0.3, 0.1, 0.5, 0.8, 0.9999):
        inner = [x] if lo < x < hi else None
        truth = 2 * (1 - NU**2) / math.pi * a * _quad(lambda t, x=x: p(t) * math.acosh((1 - x * t) / abs(x - t)), lo, hi, inner)
        assert iso.opening(load, a, np.array([x]), NU)[0] == pytest.approx(truth, rel=1e-11, abs=1e-14)
    volume = 2 * a * _quad(lambda x: iso.opening(load, a, np.array([x]), NU)[0], -1, 1, [lo, hi])
    assert iso.volume(load, a, NU) == pytest.approx(volume, rel=1e-10)


@pytest.mark.parametrize("pattern", [Wedge(position=0.4), Wedge(position=0.0), Patch(extent=0.6),
                                     Profile(x=(0.0, 0.5, 1.5), p=(1.0, -0.3, 0.8))])
def test_even_loads_give_the_single_cracks_closed_forms(pattern):
    a = 1.2
    share = from_pattern(pattern, [0.0]).on(Crack(0.0, a))
    for side in (0, 1):
        assert iso.stress_intensity(share, a, side) == pytest.approx(pattern.k1(a) * math.sqrt(a), rel=1e-13)
    x = np.array([-0.93, -0.45, 0.12, 0.61, 0.97])
    np.testing.assert_allclose(iso.opening(share, a, x, NU), a * pattern.opening(a, x, NU), rtol=1e-9, atol=1e-14)
    beyond = np.array([1.01, 1.5, 4.0])
    np.testing.assert_allclose(iso.stress_beyond(share, a, beyond - 1.0, 1), pattern.stress_ahead(a, beyond),
                               rtol=1e-10)
    assert iso.volume(share, a, NU) == pytest.approx(a * a * pattern.volume(a, NU), rel=1e-12)


def test_a_point_force_is_the_limit_of_a_narrowing_pressure():
    """A pressure ``P/(2 eps)`` on ``|t - t_f| < eps`` tends to the force ``P`` like ``eps^2``: the
    forces' own formulas against the pieces', each already checked by quadrature."""
    t_f, force, a = 0.35, 0.8, 1.3
    point = LocalLoad(((t_f, force),), ())
    x = np.array([-0.8, 0.0, 0.7])
    errors = []
    for eps in (0.02, 0.01):
        patch = LocalLoad((), ((t_f - eps, t_f + eps, force / (2 * eps * a), force / (2 * eps * a)),))
        got = [iso.stress_intensity(point, a, 1), iso.stress_intensity(point, a, 0), iso.volume(point, a, NU),
               *iso.stress_beyond(point, a, np.array([0.01, 0.5]), 0), *iso.opening(point, a, x, NU)]
        want = [iso.stress_intensity(patch, a, 1), iso.stress_intensity(patch, a, 0), iso.volume(patch, a, NU),
                *iso.stress_beyond(patch, a, np.array([0.01, 0.5]), 0), *iso.opening(patch, a, x, NU)]
        errors.append(np.abs(np.array(got) - np.array(want)) / np.abs(np.array(want)))
    assert errors[0].max() < 1e-3
    np.testing.assert_allclose(errors[0] / errors[1], 4.0, rtol=0.05)       # second order in eps


def test_the_stress_beyond_a_tip_is_the_openings_positive_kernel_so_no_neighbour_is_shielded():
    """(Q26): ``sigma22(x) = (zeta1/pi) int u2(t)/(t - x)^2 dt`` off the crack, with (Q15)'s opening
    integrated by QUADPACK; positive wherever the faces are open."""
    load = LocalLoad(((-0.55, 0.3),), (PIECES[1],))             # an opening load off the centre
    assert (iso.opening(load, 1.0, np.linspace(-0.99, 0.99, 41), NU) > 0.0).all()
    zeta1 = 1.0 / (2.0 * (1.0 - NU**2))
    for side, x in ((1, 1.3), (0, -1.05), (1, 3.0)):
        kernel = lambda t, x=x: iso.opening(load, 1.0, np.array([t]), NU)[0] / (t - x) ** 2
        truth = zeta1 / math.pi * _quad(kernel, -1.0, 1.0, [-0.55, PIECES[1][0]])
        got = iso.stress_beyond(load, 1.0, np.array([abs(x) - 1.0]), side)[0]
        assert got == pytest.approx(truth, rel=1e-9) and got > 0.0


def test_a_line_load_acts_only_on_the_faces_it_covers():
    load = LineLoad(((0.5, 1.0), (3.0, 2.0)), ((-2.0, 0.0, 1.0, 3.0),))
    share = load.on(Crack(-0.5, 1.0))            # the faces -1.5 .. 0.5: the force at 0.5 is on the tip
    assert share.forces == ()
    (lo, hi, p_lo, p_hi), = share.pieces
    assert (lo, hi) == (-1.0, 0.5) and p_lo == pytest.approx(1.5) and p_hi == pytest.approx(3.0)
    assert load.on(Crack(3.0, 0.5)).forces == ((0.0, 2.0),)
    assert load.on(Crack(10.0, 1.0)).empty


def test_patches_of_neighbouring_cracks_join_into_one_pressure():
    load = from_pattern(Patch(extent=1.0), [-0.8, 0.8, 5.0])
    assert load.pieces == ((-1.8, 1.8, 1.0, 1.0), (4.0, 6.0, 1.0, 1.0))
