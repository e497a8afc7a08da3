"""The documentation site (docs/, Sphinx): it builds with warnings as errors, its gallery runs, and
its pages agree with the program."""

from __future__ import annotations

import os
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
