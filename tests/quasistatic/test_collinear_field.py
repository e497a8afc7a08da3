"""The field in the plane of several cracks (docs/collinear.md, "The field", (Q10)-(Q12)): against the
one-crack field of quasistatic.planefield, Rice's J about every tip against that tip's G (a third
route to (Q6)), the stress on the ligament against QUADPACK's integrals of the face data, the
faces' tractions; and for the periodic row, Koiter's closed form, periodicity and the limits."""

import math

import numpy as np
import pytest

from quasistatic import solve
from quasistatic.collinear import solve_collinear
from quasistatic.residual import off_interval

NU = 0.3
PAIR = {"centres": [-1.3, 1.2], "half_lengths": [1.0, 0.8], "nu": NU, "sigma": 0.01}
MODELS = [("lefm", {}), ("constant", {"gamma0": 0.05, "tol": 1e-11})]


@pytest.mark.parametrize("model, kw", MODELS)
def test_one_crack_has_the_one_crack_field_of_planefield(model, kw):
    x, y = np.meshgrid(np.linspace(-2.5, 2.5, 41), np.linspace(-1.5, 1.5, 31) + 1e-3)
    one = solve(model, nu=NU, sigma=1.0, **({"method": "hp"} if model == "constant" else {}), **kw)
    many = solve_collinear(model, centres=[0.0], half_lengths=[1.0], nu=NU, sigma=1.0, **kw)
    a, b = one.field(x, y, estimate=False), many.field(x, y)
    assert np.max(np.abs(a.sigma - b.sigma)) < 1e-12
    assert np.max(np.abs(a.u - b.u)) < 1e-12
    assert np.max(b.sigma_error) < 1e-9


@pytest.mark.parametrize("model, kw", MODELS)
def test_rices_j_about_every_tip_is_that_tips_g(model, kw):
    sol = solve_collinear(model, **PAIR, **kw)
    for t in sol.tips:
        side = 0 if t.side == "left" else 1
        for radius in (0.1, 0.3):
            j = sol.j_integral(t.crack, side, radius)
            np.testing.assert_allclose(j["total"], t.energy_release_rate, rtol=1e-10)
            if model == "constant":
                assert 0.0 < j["faces"] < j["total"]


@pytest.mark.parametrize("model, kw", MODELS)
def test_the_stress_on_the_ligament_is_the_far_field_plus_quadpacks_transforms(model, kw):
    sol = solve_collinear(model, **PAIR, **kw)
    zeta1 = 1.0 / (2.0 * (1.0 - NU * NU))
    xs = np.array([-0.25, 0.05, 0.35])                 # between the tips at -0.3 and 0.4
    field = sol.field(xs, np.zeros_like(xs), estimate=False)
    for x, s22 in zip(xs, field.sigma[..., 1, 1], strict=True):
        h = sum(off_interval(lambda t, k=k: float(sol.slope(k, t)), x, c.left, c.right)
                for k, c in enumerate(sol.cracks.cracks))
        np.testing.assert_allclose(s22, PAIR["sigma"] + zeta1 * h / math.pi, rtol=1e-9)
    assert np.all(field.sigma[..., 0, 1] == 0.0)


def test_lefm_faces_are_traction_free_and_tension_faces_carry_the_strings():
    points = np.array([-1.9, -0.8, 0.6, 1.7])
    lefm = solve_collinear("lefm", **PAIR)
    f = lefm.field(points, np.zeros_like(points), estimate=False)
    assert np.max(np.abs(f.sigma[..., 1, 1])) < 1e-13
    assert f.notes and "upper face" in f.notes[0]
    tension = solve_collinear("constant", gamma0=0.05, tol=1e-11, **PAIR)
    f = tension.field(points, np.zeros_like(points), estimate=False)
    strings = [-0.05 * float(tension.rep.curvature(0 if x < -0.3 else 1, np.array(x))) for x in points]
    np.testing.assert_allclose(f.sigma[..., 1, 1], strings, rtol=1e-8, atol=1e-12)


def test_a_j_contour_through_a_neighbour_is_refused():
    pair = solve_collinear("lefm", **PAIR)
    with pytest.raises(ValueError, match="radius must be in"):
        pair.j_integral(0, 1, 0.8)                      # the ligament ahead is 0.7


# ---------------------------------------------------------------- the periodic row (Q12)
ROW = {"centres": [0.0, 2.6], "half_lengths": [1.0, 0.7], "period": 5.0, "nu": NU, "sigma": 0.02}


def _koiter(z, sigma, a, w):
    """The row of equal cracks ``|x - n W| < a`` in LEFM (Koiter; Tada's handbook): ``Z + sigma =
    sigma sin(pi z/W) / sqrt(sin^2(pi z/W) - sin^2(pi a/W))``, and its derivative."""
    s = np.sin(np.pi * z / w)
    q = math.sin(math.pi * a / w) / s
    root = np.sqrt(1.0 - q * q)
    dq = -q * (np.pi / w) * np.cos(np.pi * z / w) / s
    return sigma * (1.0 / root - 1.0), sigma * q * dq / root**3


def test_a_row_of_equal_lefm_cracks_has_koiters_field_near_the_line_and_far_from_it():
    """Both ways of summing the cotangent kernel, the images with (Q3)'s remainder for ``|y| <= W``
    and the whole kernel beyond, against the closed form: Z and Z' to rounding, at points close to
    a tip, across the switch at ``|y| = W`` and several periods away."""
    from quasistatic.collinear_field import row_potentials
    w, a, sigma = 3.0, 1.0, 0.01
    row = solve_collinear("lefm", centres=[0.0], half_lengths=[a], period=w, nu=NU, sigma=sigma, tol=1e-12)
    z = np.array([0.3 + 0.2j, 1.2 + 0.01j, -2.1 + 0.5j, 0.5 + 1.5j, 4.0 + 2.9j, 1.001 + 1e-4j,
                  0.4 + (w - 1e-9) * 1j, 0.4 + (w + 1e-9) * 1j, 10.3 - 0.2j, -7.7 - 4.0j])
    zv, dz, _ = row_potentials(row.rep, row.zeta1, z, lefm=True)
    closed, dclosed = _koiter(z, sigma, a, w)
    np.testing.assert_allclose(zv, closed, rtol=1e-12, atol=1e-13 * sigma)
    np.testing.assert_allclose(dz, dclosed, rtol=1e-11, atol=1e-12 * sigma)


@pytest.mark.parametrize("model, kw", MODELS)
def test_a_rows_field_is_periodic_opens_its_faces_and_has_rices_j_equal_to_each_tips_g(model, kw):
    """Two unequal cracks per period (every tip different): J about each tip equals its G (a route
    independent of (Q6) and of the closed forms), the upper face's u2 is the solution's opening,
    the field repeats with the period, and W's derivative is Z (complex differences)."""
    row = solve_collinear(model, **ROW, **kw)
    for tip in row.tips:
        for radius in (0.05, 0.2):
            j = row.j_integral(tip.crack, 0 if tip.side == "left" else 1, radius)
            np.testing.assert_allclose(j["total"], tip.energy_release_rate, rtol=1e-9)
    xs = np.array([-0.6, 0.3, 2.2, 2.9])
    faces = row.field(xs, np.full(xs.shape, 1e-14), estimate=False)
    opening = [float(row.opening(0 if x < 1.3 else 1, np.array(x))) for x in xs]
    np.testing.assert_allclose(faces.u[..., 1], opening, rtol=1e-9)
    x, y = np.meshgrid(np.linspace(-2.0, 3.0, 9), np.array([-6.0, -0.7, 0.4, 2.5, 5.1]))
    here, there = row.field(x, y, estimate=False), row.field(x + 2 * ROW["period"], y, estimate=False)
    np.testing.assert_allclose(there.sigma, here.sigma, rtol=0, atol=1e-14)
    from quasistatic.collinear_field import row_potentials
    z = np.array([0.7 + 0.3j, 1.9 + 4.9j, -2.0 + 0.8j])
    h = 1e-3
    zv, _, _ = row_potentials(row.rep, row.zeta1, z, lefm=model == "lefm")
    steps = [row_potentials(row.rep, row.zeta1, z + k * h, lefm=model == "lefm")[2] for k in (-2, -1, 1, 2)]
    derivative = (steps[0] - 8 * steps[1] + 8 * steps[2] - steps[3]) / (12 * h)
    np.testing.assert_allclose(derivative, zv, rtol=1e-8, atol=1e-12)


def test_far_above_a_row_the_stress_is_the_far_field_and_a_long_period_gives_the_finite_pair():
    """``Z -> 0`` as ``|y| -> infinity`` (every crack's slopes integrate to zero), so the stress far
    from the row is the applied one; as ``W`` grows the row's field tends to that of the cell's
    cracks alone, the images' part falling like ``W^-2``."""
    row = solve_collinear("lefm", **ROW)
    far = row.field(np.array([0.3, 1.7]), np.array([40.0, -40.0]), estimate=False)
    np.testing.assert_allclose(far.sigma[..., 1, 1], ROW["sigma"], rtol=1e-12)
    np.testing.assert_allclose(far.sigma[..., 0, 0], 0.0, atol=1e-14)
    x, y = np.array([-0.5, 1.4, 2.0]), np.array([0.3, 0.5, -0.2])
    pair = dict(ROW, period=None)
    alone = solve_collinear("lefm", **pair).field(x, y, estimate=False).sigma
    gaps = []
    for w in (40.0, 80.0):
        rowed = solve_collinear("lefm", **dict(ROW, period=w)).field(x, y, estimate=False).sigma
        gaps.append(np.max(np.abs(rowed - alone)))
    assert 3.5 < gaps[0] / gaps[1] < 4.5
