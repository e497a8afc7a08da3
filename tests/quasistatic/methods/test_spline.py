"""Spline collocation (3.70)-(3.72): Table 3.2 and what the method converges to."""

import numpy as np
import pytest

from quasistatic import solve
from quasistatic.tables import TABLE_3_2
from quasistatic.tables import TABLE_3_2_NODES as TABLE_N


def _spline(g0, g1, sigma, n, formulation="printed"):
    return solve("curvature", nu=0.33, sigma=sigma, gamma0=g0, gamma1=g1,
                 formulation=formulation, method="spline", nodes=n)


@pytest.mark.parametrize("g0,g1", sorted(TABLE_3_2))
def test_table_3_2_reproduced_at_n30_printed(g0, g1):
    for sigma, value in zip((0.01, 0.02, 0.04), TABLE_3_2[g0, g1]):
        assert round(_spline(g0, g1, sigma, TABLE_N).tip_curvature, 4) == value


def test_n30_is_the_only_n_near_30_that_reproduces_table_3_2():
    def misses(n):
        return sum(round(_spline(g0, g1, s, n).tip_curvature, 4) != v
                   for (g0, g1), vals in TABLE_3_2.items() for s, v in zip((0.01, 0.02, 0.04), vals))
    assert misses(TABLE_N) == 0
    assert all(misses(n) > 0 for n in (28, 29, 31, 32))


def test_spline_boundary_values_and_symmetry():
    sol = _spline(0.1, 1.0, 0.02, 40, formulation="consistent")
    rep = sol.representation
    assert rep.y[0] == 0.0 and rep.y[-1] == 0.0 and rep.z[0] == 0.0 and rep.z[-1] == 0.0
    x = np.linspace(0.01, 0.99, 17)
    assert np.allclose(sol.slope(-x), -sol.slope(x))
    assert abs(sol.opening(np.array(1.0))) < 1e-15


def test_first_interval_residual_grows_like_inverse_h_with_constant_centre_load():
    """The reference README's diagnosis: h * R(h/2) tends to a constant, elsewhere R -> 0."""
    from quasistatic.residual import residual_at
    rows = []
    for n in (20, 40, 80, 160):
        sol = _spline(0.1, 1.0, 0.02, n)
        h = 1.0 / n
        r_first = residual_at(sol.model, sol.params, sol.sign, sol.representation, h / 2, sol._knots)
        r_mid = residual_at(sol.model, sol.params, sol.sign, sol.representation, 0.5 + h / 4, sol._knots)
        rows.append((h, r_first, r_mid, sol.centre_load))
    h_r = np.array([h * r for h, r, _, _ in rows])
    assert np.all(np.abs(np.array([r for _, r, _, _ in rows])) > 1e-3)
    assert abs(rows[-1][1] / rows[-2][1] - 2.0) < 0.1            # grows like 1/h
    assert abs(h_r[-1] - h_r[-2]) < 0.05 * abs(h_r[-1])          # h * residual converges
    loads = np.array([c for *_, c in rows])
    assert abs(loads[-1] - loads[-2]) < 0.05 * abs(loads[-1]) and abs(loads[-1]) > 1e-4
    mids = np.abs([m for _, _, m, _ in rows])
    assert mids[-1] < mids[0] / 4                                # elsewhere the residual -> 0


def test_spline_tip_curvature_converges_at_about_first_order_to_its_own_limit():
    q = {n: _spline(0.1, 1.0, 0.02, n).tip_curvature for n in (40, 80, 160, 320)}
    d1, d2 = q[80] - q[40], q[160] - q[80]
    d3 = q[320] - q[160]
    order = np.log2(d2 / d3)
    assert 0.7 < np.log2(d1 / d2) < 1.5 and 0.7 < order < 1.5


def test_spline_limit_is_not_the_solution_of_3_61():
    spline = _spline(0.1, 1.0, 0.02, 320)
    exact = solve("curvature", nu=0.33, sigma=0.02, gamma0=0.1, gamma1=1.0, formulation="printed")
    # different sign even: Table 3.2 is far from the printed equation's solution
    assert spline.tip_curvature > 0 > exact.tip_curvature


def test_spline_face_displacement_is_the_integral_of_the_face_strain():
    from scipy.integrate import quad

    from quasistatic import fields
    sol = _spline(0.1, 1.0, 0.02, 40, formulation="consistent")
    rep = sol.representation
    x, e = np.linspace(-0.95, 0.95, 7) + 0.003, 1e-6
    u = lambda t: fields.face_displacement(sol.model, sol.params, sol.sign, rep, t)
    assert np.allclose((u(x + e) - u(x - e)) / (2 * e), sol.face_strain(x), atol=1e-7)
    knots = list(np.arange(1, 26) / 40)
    ref = quad(lambda t: float(rep.hilbert_shear(np.array(t))), 0, 0.6333, limit=500, points=knots)[0]
    assert abs(rep.integral_hilbert_shear(np.array(0.6333)) - ref) < 1e-9
