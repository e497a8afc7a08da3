"""Sphinx configuration of the nanofracture site.

Build it with ``python3 -m sphinx -W -b html docs docs/_build/html`` (tests/test_docs_site.py does,
with warnings as errors).  The pages are the Markdown of this folder (read by MyST), the API
reference is generated from the docstrings (autodoc, autosummary, numpydoc), and the gallery is
executed from ``examples/`` by sphinx-gallery.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "docs"))     # scrapers.py, the gallery's figure scraper
# figures are drawn off screen
os.environ.setdefault("MPLBACKEND", "Agg")

from propagate.version import __version__

project = "nanofracture"
author = "the nanofracture developers"
copyright = "2026, the nanofracture developers"
release = version = __version__

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
    "sphinx_gallery.gen_gallery",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "scripts", "bench.md", "gallery/*.ipynb", "gallery/*.py", "gallery/*.zip",
                    "gallery/*.md5", "gallery/*.json"]

# Markdown: the derivation pages write their equations as code, the guide links pages by file
myst_heading_anchors = 3
myst_enable_extensions = ["colon_fence"]

# API reference: one page per public name, from its numpy-style docstring
autosummary_generate = True
autodoc_default_options = {"members": True, "inherited-members": False, "show-inheritance": False}
autodoc_typehints = "none"
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False



# The gallery: each script in examples/ runs a scene of runs/ and draws its figures
sphinx_gallery_conf = {
    "examples_dirs": str(ROOT / "examples"),
    "gallery_dirs": "gallery",
    "filename_pattern": r"/plot_",
    "abort_on_example_error": True,
    "download_all_examples": False,
    "write_computation_times": False,
    "within_subsection_order": "FileNameSortKey",
    "image_scrapers": ("scrapers.held_figures", "matplotlib"),
    "reset_modules": ("matplotlib",),
    "show_signature": False,
    "capture_repr": (),
}

html_theme = "pydata_sphinx_theme"
html_title = "nanofracture"
html_theme_options = {
    "navigation_depth": 2,
    "header_links_before_dropdown": 4,
    "show_toc_level": 2,
    "secondary_sidebar_items": ["page-toc"],
    "footer_start": ["copyright"],
    "footer_end": [],
}
html_show_sourcelink = False
html_static_path: list[str] = []
