"""The field in the plane of several cracks (docs/collinear.md, "The field", (Q10)-(Q11)): against the
one-crack field of quasistatic.planefield, Rice's J about every tip against that tip's G (a third
route to (Q6)), the stress on the ligament against QUADPACK's integrals of the face data, and the
faces' tractions."""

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


def test_the_field_of_a_row_and_a_j_contour_through_a_neighbour_are_refused():
    row = solve_collinear("lefm", centres=[0.0], half_lengths=[1.0], period=3.0, nu=NU, sigma=1.0)
    with pytest.raises(ValueError, match="periodic row"):
        row.field(np.zeros(1), np.ones(1))
    pair = solve_collinear("lefm", **PAIR)
    with pytest.raises(ValueError, match="radius must be in"):
        pair.j_integral(0, 1, 0.8)                      # the ligament ahead is 0.7
