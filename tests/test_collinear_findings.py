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


GUIDE = (ROOT / "docs" / "guide" / "cracks.md").read_text()


@pytest.mark.parametrize("scene", ["pair_wedge.toml", "pair_residual.toml"])
def test_the_face_loaded_pairs_link_up_then_arrest_on_the_merged_cracks_closed_form(scene):
    """docs/guide/cracks.md and docs/collinear_loads.md: the pair initiates at its inner tips and links
    up at that load; after the merge every row's critical load is the single crack's closed form under
    the same load (docs/loads.md (L2), (L4), via the figure script), and each arrest stops at the first
    length whose critical load is above the level."""
    hist = simulate(str(ROOT / "runs" / scene))
    kinds = [e.kind for e in hist.events]
    assert kinds[:3] == ["initiation", "unstable_growth", "coalescence"] and "arrest" in kinds
    init = hist.first_event("initiation")
    if scene == "pair_wedge.toml":
        irwin = math.sqrt(math.pi * 1.0 * 0.004 / (1 - 0.33**2))       # one wedged crack, a = 1 nm
        assert "0.0877 E nm" in GUIDE and "Irwin's 0.1188 E nm" in GUIDE and "74 %" in (ROOT / "README.md").read_text()
        assert math.isclose(init.load, 0.0877, abs_tol=5e-5) and math.isclose(irwin, 0.1188, abs_tol=5e-5)
        assert round(100 * init.load / irwin) == 74
    else:
        assert math.isclose(init.load, 0.0317, abs_tol=5e-5)            # the residual field covers both cracks
    merged = int(hist.first_event("coalescence").step) + 1
    half = np.asarray(hist.steps["half_length"])[merged:]
    closed = figures_script().merged_critical_load(scene, half)
    np.testing.assert_allclose(np.asarray(hist.steps["critical_load"])[merged:], closed, rtol=1e-10)
    for e in hist.events:
        if e.kind == "arrest":
            assert hist.steps["critical_load"][e.step] > e.load >= hist.steps["critical_load"][e.step - 1]


def test_surface_tension_delays_the_wedged_pairs_initiation_by_the_quoted_nine_percent():
    """runs/pair_wedge_tension.toml's initiation (docs/collinear_loads.md): the inner tips' critical
    load of one static solve of the scene's initial configuration, against LEFM's."""
    from propagate.physics.collinear_tips import CollinearTips
    from propagate.scene import load_scene
    loads = []
    for name in ("pair_wedge_tension.toml", "pair_wedge.toml"):
        scene = load_scene(str(ROOT / "runs" / name))
        state = CollinearTips(scene).state([(-2.3, -0.3), (0.3, 2.3)])
        loads.append(float(state.critical_loads(0.004, scene.E)[1]))
    doc = (ROOT / "docs" / "collinear_loads.md").read_text()
    assert "from 0.0877 to 0.0957 E nm (9 %)" in doc
    np.testing.assert_allclose(loads, [0.0957, 0.0877], atol=5e-5)
    assert round(100 * (loads[0] / loads[1] - 1)) == 9
