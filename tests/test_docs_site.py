"""The documentation site (docs/, Sphinx): it builds with warnings as errors, its gallery runs, and
its pages agree with the program."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
GUIDE = ROOT / "docs" / "guide"


@pytest.mark.slow
def test_the_site_builds_with_warnings_as_errors_and_every_gallery_script_draws(tmp_path):
    """``sphinx -W``: a broken cross-reference, a page in no toctree, a docstring numpydoc cannot
    read, or a gallery script that raises fails the build.  Every script runs (a script whose
    source did not change would otherwise be skipped).  The HTML goes to a temporary folder; the
    generated sources (docs/gallery, docs/api/generated) are the checkout's, and git-ignored."""
    out = tmp_path / "html"
    env = {**os.environ, "MPLBACKEND": "Agg"}
    done = subprocess.run([sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b", "html",
                           "-D", "sphinx_gallery_conf.run_stale_examples=True", "-d", str(tmp_path / "doctrees"), str(ROOT / "docs"), str(out)],
                          check=False, capture_output=True, text=True, env=env, timeout=600)
    assert done.returncode == 0, done.stderr[-4000:]
    for page in ("index", "api/index", "gallery/index", *(f"guide/{p.stem}" for p in GUIDE.glob("*.md"))):
        assert (out / f"{page}.html").is_file(), page
    for name in ("quasistatic.solve", "propagate.Simulation", "quasistatic.collinear.solve_collinear",
                 "propagate.history.History"):
        assert (out / "api" / "generated" / f"{name}.html").is_file(), name
    scripts = sorted((ROOT / "examples").glob("plot_*.py"))
    assert len(scripts) >= 7
    images = {p.name for p in (out / "_images").glob("sphx_glr_*.png")}
    for script in scripts:
        drawn = [n for n in images if n.startswith(f"sphx_glr_{script.stem}_0")]
        assert drawn, f"{script.name} drew no figure"


def _table_first_cells(text: str) -> list[str]:
    return [line.split("|")[1] for line in text.splitlines() if line.startswith("| `")]


def test_every_key_of_the_scene_schema_is_on_the_scene_page():
    """docs/guide/scenes.md lists each key of :data:`propagate.scene.SCHEMA` (the table the
    scene is checked against), so that a new key cannot go undocumented."""
    from propagate.scene import SCHEMA
    cells = _table_first_cells((GUIDE / "scenes.md").read_text())
    named = set()
    for cell in cells:
        ticks = re.findall(r"`([^`]+)`", cell)
        named.update(ticks)
        if "[[crack]]" in ticks:                           # a [[crack]] entry's keys
            named.update(f"crack.{k}" for k in ticks)
    missing = [f"{s}.{k}" if s else k for s, keys in SCHEMA.items() for k in keys
               if (f"{s}.{k}" if s else k) not in named]
    assert not missing, missing


def _numbers(text: str) -> set[str]:
    return set(re.findall(r"(?<![\w.])-?\d+(?:\.\d+)?(?:e-?\d+)?", text))


def test_every_number_of_the_readme_main_results_is_quoted_from_the_guide():
    """The README's "Main results" repeat what the guide pages measure and
    tests/test_readme_numbers.py recomputes; a number found only in the README would go stale."""
    readme = (ROOT / "README.md").read_text()
    section = readme.split("## Main results", 1)[1].split("\n## ", 1)[0]
    guide = "\n".join(p.read_text() for p in GUIDE.glob("*.md"))
    quoted = _numbers(section) - {"1", "2", "3", "5"}    # the "(5.25)", "Table 3.1" kind
    equations = set(re.findall(r"\((\d+\.\d+)\)", section)) | set(re.findall(r"Table (\d\.\d)", section))
    missing = sorted(n for n in quoted - equations if n not in _numbers(guide))
    assert not missing, missing
