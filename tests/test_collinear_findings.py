"""The numbers docs/collinear.md quotes (issue 27, "Findings"), from the current code: each a
regression of a physical claim whose parts are checked against independent truths in
tests/quasistatic/test_collinear.py."""

import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest

from propagate import simulate

ROOT = Path(__file__).resolve().parents[1]
DOC = (ROOT / "docs" / "collinear.md").read_text()


def figures_script():
    spec = importlib.util.spec_from_file_location("collinear_figures", ROOT / "docs" / "scripts" / "collinear_figures.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_quoted_coalescence_loads_and_amplifications():
    rows = {g: (pair, one) for g, pair, one in figures_script().coalescence_loads((0.0, 0.1, 1.0))}
    quoted = {"LEFM: `0.0317 E`": rows[0.0][0], "`0.0390 E`, 23 % later": rows[0.1][0],
              "`0.0378 -> 0.0432`": (rows[0.0][1], rows[0.1][1])}
    for text in quoted:
        assert text in DOC, text
    np.testing.assert_allclose([rows[0.0][0], rows[0.1][0], rows[0.0][1], rows[0.1][1]],
                               [0.0317, 0.0390, 0.0378, 0.0432], atol=5e-5)
    assert round(100 * (rows[0.1][0] / rows[0.0][0] - 1)) == 23
    # the inner tip's G over one crack's: (one/pair)^2 of the critical loads
    amplification = [(one / pair) ** 2 for pair, one in (rows[0.0], rows[0.1], rows[1.0])]
    np.testing.assert_allclose(amplification, [1.42, 1.23, 1.05], atol=5e-3)


@pytest.mark.parametrize("scene, initiation", [("pair_coalescence.toml", 0.0390), ("pair_coalescence_lefm.toml", 0.0317),
                                               ("row_strip.toml", 0.0399)])
def test_each_example_run_initiates_where_the_docs_say_and_ends_as_they_say(scene, initiation):
    hist = simulate(str(ROOT / "runs" / scene))
    init = hist.first_event("initiation")
    assert math.isclose(init.load, initiation, abs_tol=5e-5)
    kinds = [e.kind for e in hist.events]
    assert "unstable_growth" in kinds
    if scene.startswith("pair"):
        ev = hist.first_event("coalescence")
        # the coalescence happens at the first load level at or above the initiation load
        assert ev.load == hist.steps["load"][init.step]
    else:
        assert kinds[-1] == "separation"
