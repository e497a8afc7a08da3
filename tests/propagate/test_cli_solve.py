"""``propagate solve``: JSON contract and bad input (exit code 2, no traceback)."""

import json
import subprocess
import sys

import pytest

from quasistatic import solve
from quasistatic.numerics import linalg
from tests.propagate import forked_cli

JSON_KEYS = {"model", "formulation", "method", "resolution", "nu", "sigma", "gamma0", "gamma1",
             "tip_slope", "tip_curvature", "tip_stress", "opening_center", "min_opening",
             "error_estimate", "condition_number", "elapsed_s", "warnings", "choices", "admissible", "b0",
             "stress_intensity", "tip_energy_flux", "energy_release_rate", "tip_energy_flux_error",
             "energy_release_rate_error"}


def run(*args):
    return forked_cli.run(*args)


def test_solve_json_has_exactly_the_contract_keys_and_matches_api():
    p = run("solve", "--model", "curvature", "--nu", "0.33", "--sigma", "0.02",
            "--gamma0", "0.1", "--gamma1", "1", "--terms", "64", "--json")
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    assert set(out) == JSON_KEYS
    with linalg.kernels(False):                 # propagate solve's kernels (quasistatic.numerics.linalg)
        ref = solve("curvature", nu=0.33, sigma=0.02, gamma0=0.1, gamma1=1.0, terms=64)
    assert out["tip_curvature"] == ref.tip_curvature and out["resolution"] == 64
    assert out["method"] == "galerkin" and out["formulation"] == "consistent"
    assert out["admissible"] is True and out["b0"] == ref.b0 and out["tip_energy_flux"] == ref.tip_energy_flux


def test_solve_residual_only_when_asked_and_infinity_is_json_null():
    """The QUADPACK residual is opt-in (--residual); the constant model's infinite tip stress is
    null in JSON, not the string "inf"."""
    p = run("solve", "--model", "constant", "--nu", "0.33", "--sigma", "0.02", "--gamma0", "0.1", "--json")
    out = json.loads(p.stdout)
    assert "residual" not in out and out["tip_stress"] is None
    p = run("solve", "--model", "constant", "--nu", "0.33", "--sigma", "0.02", "--gamma0", "0.1", "--json",
            "--residual")
    out = json.loads(p.stdout)
    with linalg.kernels(False):
        ref = solve("constant", nu=0.33, sigma=0.02, gamma0=0.1)
    assert out["residual"] == ref.residual and out["residual"] < 1e-8


def test_solve_table_output_is_readable():
    p = run("solve", "--model", "lefm", "--nu", "0.3", "--sigma", "0.01")
    assert p.returncode == 0 and "tip_stress" in p.stdout and "closed-form" in p.stdout


@pytest.mark.parametrize("args,needle", [
    (["--model", "curvature", "--nu", "0.6", "--sigma", "0.01", "--gamma1", "1"], "nu"),
    (["--model", "curvature", "--nu", "0.3", "--sigma", "nan", "--gamma1", "1"], "sigma"),
    (["--model", "curvature", "--nu", "0.3", "--sigma", "0.01", "--gamma0", "-1", "--gamma1", "1"], "gamma0"),
    (["--model", "curvature", "--nu", "0.3", "--sigma", "0.01", "--gamma1", "inf"], "gamma1"),
    (["--model", "constant", "--nu", "0.3", "--sigma", "0.01", "--gamma0", "0.1", "--gamma1", "1"], "gamma1"),
    (["--model", "curvature", "--nu", "0.3", "--sigma", "0.01", "--gamma1", "1", "--method", "spline",
      "--nodes", "3"], "nodes"),
    (["--model", "constant", "--nu", "0.3", "--sigma", "0.01", "--gamma0", "0.1", "--terms", "0"], "terms"),
    (["--model", "curvature", "--nu", "0.3", "--sigma", "0.01", "--gamma1", "1", "--method", "magic"], "method"),
    (["--model", "potato", "--nu", "0.3", "--sigma", "0.01"], "model"),
    (["--model", "curvature", "--nu", "0.3", "--sigma", "0.01", "--gamma1", "1",
      "--formulation", "other"], "formulation"),
])
def test_bad_input_exit_2_one_line_naming_the_parameter(args, needle):
    p = run("solve", *args)
    assert p.returncode == 2
    assert "Traceback" not in p.stderr and needle in p.stderr
    assert len(p.stderr.strip().splitlines()) == 1 and p.stdout == ""


@pytest.mark.parametrize("kwargs,needle", [
    ({"model": "curvature", "nu": -1.0, "sigma": 0.01, "gamma1": 1.0}, "nu"),
    ({"model": "curvature", "nu": 0.5, "sigma": 0.01, "gamma1": 1.0}, "nu"),
    ({"model": "curvature", "nu": 0.3, "sigma": float("inf"), "gamma1": 1.0}, "sigma"),
    ({"model": "curvature", "nu": 0.3, "sigma": 0.01, "gamma1": 1.0, "method": "spline", "nodes": 2}, "nodes"),
    ({"model": "curvature", "nu": 0.3, "sigma": 0.01, "gamma1": 1.0, "terms": 16, "method": "spline"}, "terms"),
    ({"model": "constant", "nu": 0.3, "sigma": 0.01, "gamma0": 0.1, "formulation": "printed"}, "formulation"),
    ({"model": "curvature", "nu": 0.3, "sigma": 0.01, "gamma1": 1.0, "tol": 2.0}, "tol"),
    ({"model": "lefm", "nu": 0.3, "sigma": 0.01, "gamma0": 0.1}, "gamma0"),
])
def test_api_value_error_names_parameter(kwargs, needle):
    model = kwargs.pop("model")
    with pytest.raises(ValueError, match=needle):
        solve(model, **kwargs)


def test_a_closed_pipe_is_exit_141_not_an_internal_error(monkeypatch, capsys):
    # `propagate info h.h5 | head -1`: the reader goes away; the command must not report a bug
    import io

    from propagate import cli

    class Closed(io.StringIO):
        def write(self, text):
            raise BrokenPipeError(32, "Broken pipe")

    monkeypatch.setattr("sys.stdout", Closed())
    code = cli.main(["solve", "--model", "lefm", "--nu", "0.3", "--sigma", "0.01", "--json"])
    assert code == 141
    assert "internal error" not in capsys.readouterr().err


@pytest.mark.parametrize("args, key", [
    (["--model", "steigmann-ogden", "--gamma0", "0.1", "--stretching", "-1"], "stretching"),
    (["--model", "steigmann-ogden", "--gamma0", "0.1", "--method", "spline"], "steigmann-ogden"),
    (["--model", "constant", "--gamma0", "0.1", "--bending", "0.01"], "--bending"),
    (["--model", "lefm", "--phi0", "0.1"], "--phi0"),
])
def test_new_models_bad_input_exits_2_with_one_line_naming_it(args, key):
    p = subprocess.run([sys.executable, "-m", "propagate.cli", "solve", "--nu", "0.3", "--sigma", "0.01", *args],
                       capture_output=True, text=True, check=False)
    assert p.returncode == 2 and key in p.stderr and len(p.stderr.strip().splitlines()) == 1
    assert "Traceback" not in p.stderr and not p.stdout
