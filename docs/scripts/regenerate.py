"""Every figure in docs/ from the current code (issue 30): one generator per file.

    python3 docs/scripts/regenerate.py                 # all but bench.png (propagate bench: long)
    python3 docs/scripts/regenerate.py field_maps.png wedge_r_curve.png
    python3 docs/scripts/regenerate.py --list          # the figures and what draws them
    python3 docs/scripts/regenerate.py --bench         # also propagate bench (bench.png, .md, .json)

Each generator is the code path the program itself uses: ``propagate.Simulation(...).plot`` (the
figures of ``propagate plot``), :func:`propagate.views.plots.plot_sweep` on the admissibility sweep,
the plot functions of :mod:`propagate.views.plots`, ``propagate bench`` and the two scripts beside
this one.  ``tests/test_docs_figures.py`` checks that every PNG in docs/ has one.
"""

from __future__ import annotations

import importlib.util
import os
import shutil
import sys
import tempfile
from pathlib import Path

DOCS = Path(__file__).resolve().parents[1]
ROOT = DOCS.parent
RUNS = ROOT / "runs"


def _script(name: str):
    spec = importlib.util.spec_from_file_location(name, Path(__file__).with_name(f"{name}.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _history_figure(scene: str, kind: str):
    def draw(path: Path) -> None:
        from propagate import Simulation
        sim = Simulation(str(RUNS / scene))
        sim.run()
        sim.plot(kind).savefig(path, dpi=110)
    draw.what = f"Simulation('runs/{scene}').run(); .plot('{kind}')"
    return draw


_SWEEP: dict = {}


def _admissibility(output: str, formulation: str):
    def draw(path: Path) -> None:
        from propagate.studies.sweep import load_results, load_sweep, run_sweep
        from propagate.views.plots import plot_sweep
        if "res" not in _SWEEP:
            with tempfile.TemporaryDirectory() as tmp:
                out = os.path.join(tmp, "adm.h5")
                run_sweep(load_sweep(str(RUNS / "admissibility.toml")), out, progress=False)
                _SWEEP["res"] = load_results(out)
        with tempfile.TemporaryDirectory() as tmp:
            for made in plot_sweep(_SWEEP["res"], tmp, output, "gamma0", "gamma1"):
                if made.endswith(f"formulation-{formulation}.png"):
                    shutil.copyfile(made, path)
    draw.what = f"propagate sweep runs/admissibility.toml; plot_sweep(--output {output}), the {formulation} map"
    return draw


def _plots(function: str, *names: str):
    def draw(path: Path) -> None:
        from propagate.views import plots
        getattr(plots, function)(*[str(DOCS / n) for n in names])
    draw.what = f"propagate.views.plots.{function}({', '.join(names)})"
    return draw


def _docs_script(name: str):
    def draw(path: Path) -> None:
        module = _script(name)
        if name in ("size_effect", "wedge_size_effect"):
            module.figure(path, module.table(module.CURVE))
        else:
            module.figure(path)
    draw.what = f"docs/scripts/{name}.py"
    return draw


def _collinear(figure: str):
    def draw(path: Path) -> None:
        _script("collinear_figures").figure(path)
    draw.what = f"docs/scripts/collinear_figures.py {figure}"
    return draw


def _bench(path: Path) -> None:
    from propagate.studies.bench import run_bench, write
    write(run_bench(progress=False), str(DOCS))


_bench.what = "propagate bench --out docs (also bench.md and bench.json)"

#: every PNG in docs/ and what draws it; a generator that writes several files is listed under each
FIGURES = {
    "admissibility_consistent.png": _admissibility("admissible", "consistent"),
    "admissibility_printed.png": _admissibility("admissible", "printed"),
    "singular_set_printed.png": _admissibility("condition_number", "printed"),
    "singular_curves.png": _plots("plot_singular_set", "singular_curves.png"),
    "conjecture1.png": _plots("plot_conjectures", "conjecture1.png", "conjecture2.png"),
    "conjecture2.png": _plots("plot_conjectures", "conjecture1.png", "conjecture2.png"),
    "model_comparison.png": _plots("plot_model_comparison", "model_comparison.png"),
    "dynamic_time.png": _history_figure("nano_dynamic.toml", "time"),
    "dynamic_energy.png": _history_figure("nano_dynamic.toml", "energy"),
    "glass_time.png": _history_figure("glass_freund.toml", "time"),
    "wedge_r_curve.png": _history_figure("wedge_lefm.toml", "r_curve"),
    "residual_r_curve.png": _history_figure("residual_arrest.toml", "r_curve"),
    "residual_remote_r_curve.png": _history_figure("residual_remote.toml", "r_curve"),
    "size_effect.png": _docs_script("size_effect"),
    "wedge_size_effect.png": _docs_script("wedge_size_effect"),
    "wedge_dynamic.png": _docs_script("wedge_dynamic"),
    "field_maps.png": _docs_script("field_maps"),
    "coalescence.png": _collinear("coalescence.png"),
    "row_strip.png": _collinear("row_strip.png"),
    "asymmetric_pair.png": _collinear("asymmetric_pair.png"),
    "pair_field.png": _collinear("pair_field.png"),
    "pair_face_loads.png": _collinear("pair_face_loads.png"),
    "bench.png": _bench,
}


def main(argv: list[str]) -> int:
    if "--list" in argv:
        for name, draw in FIGURES.items():
            print(f"{name:30s} {draw.what}")
        return 0
    names = [a for a in argv if not a.startswith("--")] or [n for n in FIGURES if n != "bench.png" or "--bench" in argv]
    unknown = [n for n in names if n not in FIGURES]
    if unknown:
        print(f"regenerate: unknown figure {unknown[0]!r} (see --list)", file=sys.stderr)
        return 2
    done = set()
    for name in names:
        draw = FIGURES[name]
        if draw.what in done:                  # one call draws several files
            continue
        draw(DOCS / name)
        done.add(draw.what)
        print(f"wrote docs/{name}  ({draw.what})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
