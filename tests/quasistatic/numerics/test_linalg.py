"""The dense solves: condition numbers against LAPACK's gecon and the exact norm, and results
that do not depend on where in memory the arrays happen to lie."""

import numpy as np
import pytest
from scipy.linalg import lapack

from quasistatic import solve
from quasistatic.numerics import linalg
from quasistatic.numerics.linalg import FactoredSystem


@pytest.mark.parametrize("compiled", [True, False])
@pytest.mark.parametrize("n", [2, 7, 32, 128])
def test_condition_number_is_gecons_estimate_and_bounded_by_the_exact_norm(n, compiled):
    rng = np.random.default_rng(n)
    for _ in range(5):
        a = rng.standard_normal((n, n)) + np.diag(rng.uniform(-3, 3, n))
        with linalg.kernels(compiled):
            f = FactoredSystem(a)
        rcond, _ = lapack.dgecon(f.lu, f.norm1, norm="1")
        exact = np.linalg.norm(a, 1) * np.linalg.norm(np.linalg.inv(a), 1)
        assert abs(f.condition_number * rcond - 1.0) < 1e-10
        assert f.condition_number <= exact * (1 + 1e-12) and f.condition_number >= exact / 3


def test_factors_solutions_and_condition_numbers_are_the_same_at_every_memory_offset():
    rng = np.random.default_rng(5)
    a = rng.standard_normal((96, 96))
    b = rng.standard_normal(96)
    seen = set()
    for off in range(12):
        buf = np.empty(a.size + off + 8)
        view = buf[off:off + a.size].reshape(a.shape)
        view[...] = a
        junk = [np.empty(k) for k in range(off)]          # shift later allocations too
        f = FactoredSystem(view)
        seen.add((f.lu.tobytes(), f.solve(b).tobytes(), f.condition_number))
        del junk
    assert len(seen) == 1


def test_quasistatic_solve_is_the_function_after_the_submodule_is_imported():
    """Importing ``quasistatic.solve`` (the module, as sweeps do for check_arguments) must not
    shadow the package's ``solve`` function (the names load lazily)."""
    import subprocess
    import sys
    code = ("from quasistatic.solve import check_arguments\n"
            "from quasistatic import solve\n"
            "assert callable(solve) and solve('lefm', nu=0.3, sigma=0.1).model == 'lefm'\n")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False)
    assert p.returncode == 0, p.stderr


@pytest.mark.parametrize("order", ["C", "F"])
def test_compiled_equilibration_is_the_numpy_forms_products_bit_for_bit(order):
    # the scales and the scaled matrix (hence getrf's factors) are the same products, so equal to the
    # last bit; the 1-norm is a sum in another order
    rng = np.random.default_rng(3)
    a = rng.standard_normal((90, 90)) * np.logspace(-8, 8, 90)[:, None] * np.logspace(4, -4, 90)
    a = np.asarray(a, order=order)
    with linalg.kernels(True):
        c = linalg.equilibrated(a)
    with linalg.kernels(False):
        p = linalg.equilibrated(a)
    assert c.row_scale.tobytes() == p.row_scale.tobytes() and c.col_scale.tobytes() == p.col_scale.tobytes()
    assert np.asarray(c.lu).tobytes() == np.asarray(p.lu).tobytes() and np.array_equal(c.piv, p.piv)
    assert c.norm1 == pytest.approx(p.norm1, rel=1e-14)
    b = rng.standard_normal(90)
    assert np.allclose(linalg.solve_equilibrated(c, b), np.linalg.solve(a, b), rtol=1e-8, atol=0)


@pytest.mark.parametrize("model,kw", [("curvature", {"gamma0": 0.1, "gamma1": 1.0}), ("constant", {"gamma0": 0.1}),
                                      ("curvature", {"gamma0": 0.1, "gamma1": 1e-3}),
                                      ("constant", {"gamma0": 1e-4})])
def test_lapack_only_and_compiled_kernels_agree_to_rounding(model, kw):
    a = solve(model, nu=0.33, sigma=0.02, **kw)
    with linalg.kernels(False):
        b = solve(model, nu=0.33, sigma=0.02, **kw)
    assert a.resolution == b.resolution and a.method == b.method
    for k, v in a.tip_values.items():
        assert b.tip_values[k] == pytest.approx(v, rel=1e-11, abs=1e-300), k
    assert b.condition_number == pytest.approx(a.condition_number, rel=1e-8)


@pytest.mark.parametrize("case", ["'curvature', '--gamma0', '0.1', '--gamma1', '1'",
                                  "'constant', '--gamma0', '1e-4'",                       # hp
                                  "'curvature', '--gamma0', '1e-4', '--gamma1', '1e-4'"])  # hp
def test_propagate_solve_runs_without_numba_unless_asked(case):
    code = (f"import sys; from propagate.cli import main; main(['solve', '--model', {case}, '--nu', '0.33', "
            "'--sigma', '0.02', '--json']); "
            "print('numba' in sys.modules, file=sys.stderr)")
    import os
    import subprocess
    import sys
    env = {k: v for k, v in os.environ.items() if k != linalg.ENV}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=False)
    assert out.returncode == 0 and out.stderr.strip().endswith("False"), out.stderr
    assert '"method": "' + ("hp" if "1e-4" in case else "galerkin") in out.stdout, out.stdout[:300]
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False,
                         env=dict(env, **{linalg.ENV: "1"}))
    assert out.returncode == 0 and out.stderr.strip().endswith("True"), out.stderr
    bad = subprocess.run([sys.executable, "-m", "propagate.cli", "solve", "--model", "lefm", "--nu", "0.3",
                          "--sigma", "0.01"], capture_output=True, text=True, check=False,
                         env=dict(env, **{linalg.ENV: "yes"}))
    assert bad.returncode == 2 and linalg.ENV in bad.stderr and "Traceback" not in bad.stderr
