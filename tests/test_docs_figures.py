"""Every figure in docs/ has a generator in docs/scripts/regenerate.py (issue 30), and the cheap
ones draw from the current code."""

import importlib.util
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def regenerate():
    spec = importlib.util.spec_from_file_location("regenerate", ROOT / "docs" / "scripts" / "regenerate.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_every_docs_figure_has_a_generator_and_every_generator_a_figure():
    figures = regenerate().FIGURES
    on_disk = {p.name for p in (ROOT / "docs").glob("*.png")}
    assert on_disk == set(figures)
    assert all(getattr(draw, "what", "") for draw in figures.values())


@pytest.mark.parametrize("name", ["wedge_r_curve.png", "field_maps.png"])
def test_a_cheap_generator_draws_its_figure_from_the_current_code(name, tmp_path):
    out = tmp_path / name
    regenerate().FIGURES[name](out)
    assert out.stat().st_size > 10_000
