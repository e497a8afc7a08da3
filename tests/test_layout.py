"""The layout: imports run one way (the import-linter contracts of pyproject.toml), no module takes
part in an import circle, and the one table of models and the one of methods are complete."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import grimp
import pytest

ROOT = Path(__file__).resolve().parents[1]


def import_circles(graph) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan), each sorted."""
    index, low, stack, on, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph.find_modules_directly_imported_by(v):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))
    for m in sorted(graph.modules):
        if m not in index:
            visit(m)
    return out


def test_the_circle_finder_sees_a_circle_through_three_modules():
    g = grimp.ImportGraph()
    for a, b in (("p.a", "p.b"), ("p.b", "p.c"), ("p.c", "p.a"), ("p.c", "p.d")):
        g.add_import(importer=a, imported=b)
    assert import_circles(g) == [["p.a", "p.b", "p.c"]]


def test_no_module_takes_part_in_an_import_circle():
    # every import counts, also those inside functions (grimp reads them all)
    assert import_circles(grimp.build_graph("quasistatic", "propagate")) == []


LINT = "import sys; from importlinter.cli import lint_imports; sys.exit(lint_imports(no_cache=True, no_logo=True))"


def test_the_import_linter_contracts_are_kept():
    p = subprocess.run([sys.executable, "-c", LINT], cwd=ROOT, capture_output=True, text=True, check=False, timeout=120)
    assert p.returncode == 0, p.stdout + p.stderr
    assert "0 broken" in p.stdout


def test_the_contracts_fail_on_an_arrow_back_up(tmp_path):
    # the same contracts on a copy of the tree with one import pointing up: lint-imports must fail
    import shutil
    for pkg in ("quasistatic", "propagate"):
        shutil.copytree(ROOT / pkg, tmp_path / pkg, ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    lefm = tmp_path / "quasistatic" / "models" / "lefm.py"
    lefm.write_text(lefm.read_text() + "\n\ndef _up():\n    from ..solve import solve\n    return solve\n")
    p = subprocess.run([sys.executable, "-c", LINT], cwd=tmp_path, capture_output=True, text=True, check=False, timeout=120,
                       env={"PYTHONPATH": str(tmp_path), "PATH": "/usr/bin:/bin"})
    assert p.returncode != 0, p.stdout
    assert "quasistatic.models.lefm -> quasistatic.solve" in p.stdout


def test_every_model_method_is_in_the_table_with_its_interface():
    from quasistatic.methods import BODY_FORCE_METHODS, METHODS
    from quasistatic.models import MODELS
    from quasistatic.models.parameters import MODELS as NAMES
    assert tuple(MODELS) == NAMES
    for name, model in MODELS.items():
        for table, methods in ((METHODS, model.methods), (BODY_FORCE_METHODS, model.body_force_methods)):
            assert methods[0] == "auto"
            for m in methods[1:]:
                method = table[(name, m)]
                module = method.solver
                assert callable(module.discretise) and callable(module.tangent), (name, m)
    assert {k[0] for k in METHODS} == set(MODELS)


@pytest.mark.parametrize("module", ["quasistatic.models", "quasistatic.numerics.linalg", "quasistatic.methods"])
def test_the_lower_layers_import_without_the_upper_ones(module):
    code = (f"import sys, {module}\n"
            "bad = [m for m in ('quasistatic.solve', 'quasistatic.solution', 'propagate') if m in sys.modules]\n"
            "print(bad)\n")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT)
    assert p.stdout.strip() == "[]"


def test_every_folder_of_the_packages_is_in_the_distribution():
    # a regular (not editable) install takes the packages setuptools finds with pyproject's rule
    import tomllib

    from setuptools import find_packages
    with open(ROOT / "pyproject.toml", "rb") as fh:
        rule = tomllib.load(fh)["tool"]["setuptools"]["packages"]["find"]
    found = set(find_packages(str(ROOT), include=rule["include"]))
    folders = {".".join(p.relative_to(ROOT).parent.parts) for pkg in ("quasistatic", "propagate")
               for p in (ROOT / pkg).rglob("__init__.py")}
    assert found == folders and "quasistatic.methods" in found and "propagate.drivers.dynamic" in found
