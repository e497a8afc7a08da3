"""Solution.plot (issue 30): a figure of the solution's own numbers, for every model."""

import matplotlib
import numpy as np
import pytest

from quasistatic import solve

matplotlib.use("Agg")


@pytest.mark.parametrize("model, kw", [("lefm", {}), ("constant", {"gamma0": 0.05}),
                                       ("curvature", {"gamma0": 0.1, "gamma1": 0.01})])
def test_solution_plot_draws_the_opening_tractions_and_stress_ahead_of_the_solution(model, kw):
    sol = solve(model, nu=0.3, sigma=0.02, **kw)
    fig = sol.plot(points=101)
    left, mid, right = fig.axes[:3]
    x, u2 = left.lines[0].get_data()
    assert np.array_equal(u2, sol.opening(x))
    r, s22 = right.lines[0].get_data()
    assert np.allclose(s22, np.abs(sol.stress_ahead(1.0 + r)), rtol=1e-14)
    if model != "lefm":
        xm, t22 = mid.lines[0].get_data()
        assert np.array_equal(t22, sol.face_traction(xm).sigma22)
    assert sol.method in fig._suptitle.get_text()
