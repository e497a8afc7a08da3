"""Numbers the README quotes, recomputed: each must be what the program gives today."""

from __future__ import annotations

import re
import warnings
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


@pytest.mark.slow
def test_the_admissibility_table_is_what_the_grid_gives():
    # README, "Where the faces open": nu = 0.33, sigma = 0.02, a 50 x 50 log grid in [1e-3, 10], tol 1e-6
    from quasistatic import SolutionWarning, solve
    g = np.geomspace(1e-3, 10.0, 50)
    for formulation in ("consistent", "printed"):
        row = re.search(rf"^\| {formulation} \| ([\d.]+) % of 2500.*?\| (\d+) \| ([\d.]+) \|$", README, re.MULTILINE)
        assert row, formulation
        conds, admissible, near = [], 0, 0
        for g0 in g:
            for g1 in g:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore", SolutionWarning)
                    s = solve("curvature", nu=0.33, sigma=0.02, gamma0=float(g0), gamma1=float(g1),
                              formulation=formulation, tol=1e-6)
                conds.append(s.condition_number)
                admissible += s.admissible
                near += s.near_singular
        assert f"{100.0 * admissible / 2500:g}" == f"{float(row.group(1)):g}", formulation
        assert near == int(row.group(2)), formulation
        assert f"{np.log10(max(conds)):.1f}" == row.group(3), formulation


@pytest.mark.parametrize("scene", ["glass_freund", "nano_dynamic"])
def test_the_dynamic_examples_budget_residual_is_below_what_the_readme_says(scene):
    from propagate import simulate
    row = next(line for line in README.splitlines() if line.startswith(f"| `runs/{scene}.toml`"))
    bound = float(re.search(r"budget residual below ([\d.e+-]+)", row).group(1))
    s = simulate(str(ROOT / "runs" / f"{scene}.toml")).steps
    assert np.all(np.abs(s["budget_residual"]) < bound)
    assert np.all(np.abs(s["budget_residual"]) <= s["budget_error"])
