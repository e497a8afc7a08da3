"""Numbers the README and the user guide quote, recomputed: each must be what the program gives today.

The long sections of the README are the guide's pages now (docs/guide/), and the bench table is
docs/bench.md, which the speed page includes; ``README`` below is all of that text, the README first.
"""

from __future__ import annotations

import re
import warnings
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
#: the guide's pages by name (docs/guide/models.md is GUIDE["models"])
GUIDE = {p.stem: p.read_text() for p in sorted((ROOT / "docs" / "guide").glob("*.md"))}
README = "\n".join([(ROOT / "README.md").read_text(), *GUIDE.values(), (ROOT / "docs" / "bench.md").read_text()])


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


@pytest.mark.parametrize("scene", ["glass_freund", "nano_dynamic", "wedge_dynamic"])
def test_the_dynamic_examples_budget_residual_is_below_what_the_readme_says(scene):
    from propagate import simulate
    row = next(line for line in README.splitlines() if line.startswith(f"| `runs/{scene}.toml`"))
    bound = float(re.search(r"budget residual below ([\d.e+-]+)", row).group(1))
    s = simulate(str(ROOT / "runs" / f"{scene}.toml")).steps
    assert np.all(np.abs(s["budget_residual"]) < bound)
    assert np.all(np.abs(s["budget_residual"]) <= s["budget_error"])


def _fmt_like(quoted: str, value: float) -> str:
    """``value`` printed with the digits the README gives ``quoted`` (fixed or exponent form)."""
    if "e" in quoted:
        mantissa = quoted.split("e")[0]
        digits = len(mantissa.split(".")[1]) if "." in mantissa else 0
        return f"{value:.{digits}e}".replace("e-0", "e-").replace("e+0", "e+")
    digits = len(quoted.split(".")[1]) if "." in quoted else 0
    return f"{value:.{digits}f}"


def _cell_number(cell: str) -> str | None:
    m = re.match(r"\s*(-?[\d.]+(?:e[-+]?\d+)?)", cell)
    return m.group(1) if m else None


def test_the_model_comparison_table_is_what_model_comparison_gives():
    # docs/guide/models.md, "Comparison on one crack": one row per model, tip fields at sigma = 0.02 E
    from propagate.views.plots import model_comparison
    rows = {r["label"].replace("-", "–"): r for r in model_comparison(0.02)}
    keys = ("tip_slope", "tip_curvature", "tip_stress", "K", "driving_force", "critical_load")
    checked = 0
    for label, row in rows.items():
        readme_label = "Gurtin–Murdoch (`chi = 0`)" if label == "Gurtin–Murdoch" else label
        line = next(ln for ln in GUIDE["models"].splitlines() if ln.startswith(f"| {readme_label} |"))
        cells = [c.strip() for c in line.strip("|").split("|")][1:]
        for key, cell in zip(keys, cells, strict=True):
            quoted = _cell_number(cell)
            if quoted is None or not np.isfinite(row[key]):
                continue
            assert _fmt_like(quoted, row[key]) == quoted, (label, key, row[key], cell)
            checked += 1
    assert checked >= 20


@pytest.mark.slow
def test_the_argon_example_gives_the_surface_parameters_and_growth_load_the_readme_quotes():
    # README: "It gives gamma0 = 0.0255 GPa nm ... gamma1 = 0.00428 GPa nm², and the crack grows at 0.0579 GPa."
    from propagate.drivers.run import simulate
    from propagate.scene import load_scene
    m = re.search(r"It gives `gamma0 = ([\d.]+) GPa nm`.*?`gamma1 = ([\d.]+) GPa nm²`,\s*and the crack grows at "
                  r"([\d.]+) GPa", README, re.DOTALL)
    assert m
    scene = load_scene(str(ROOT / "runs" / "argon_lj.toml"))
    assert _fmt_like(m.group(1), scene.gamma0) == m.group(1)
    assert _fmt_like(m.group(2), scene.gamma1) == m.group(2)
    hist = simulate(scene)
    assert _fmt_like(m.group(3), hist.first_event("initiation").load) == m.group(3)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["nano_so", "nano_energy"])
def test_the_growth_examples_initiate_at_the_loads_the_readme_quotes(name):
    # README: "runs/nano_so.toml ... initiates at `0.0507 E`, against `0.0432 E` for ... runs/nano_energy.toml"
    from propagate.drivers.run import simulate
    from propagate.scene import load_scene
    m = re.search(r"initiates at `([\d.]+) E`, against `([\d.]+) E` for the constant tension", README)
    assert m
    quoted = m.group(1) if name == "nano_so" else m.group(2)
    hist = simulate(load_scene(str(ROOT / "runs" / f"{name}.toml")))
    assert _fmt_like(quoted, hist.first_event("initiation").load) == quoted


def test_the_face_load_examples_arrest_where_the_readme_says():
    # docs/guide/loads.md, "Loads fixed in the body": the wedge's initiation load and arrest lengths, and the
    # residual-stress example's first arrest after its unstable start
    from propagate.drivers.run import simulate
    from propagate.scene import load_scene
    section = GUIDE["loads"]
    init = re.search(r"= ([\d.]+)`\nand arrests at `a = ([\d., ]+)` for", section)
    assert init
    _initiates_and_arrests_as_quoted("wedge_lefm", init.group(1), init.group(2))
    first = re.search(r"then `arrest` at `a = ([\d.]+)`", section).group(1)
    res = simulate(load_scene(str(ROOT / "runs" / "residual_arrest.toml")))
    kinds = [e.kind for e in res.events]
    assert kinds.index("unstable_growth") < kinds.index("arrest")
    assert _fmt_like(first, next(e.half_length for e in res.events if e.kind == "arrest")) == first


def test_the_load_parts_example_initiates_and_arrests_where_the_guide_says():
    # docs/guide/loads.md: runs/residual_remote.toml's initiation load and arrest lengths
    m = re.search(r"runs at Griffith's\nload ([\d.]+) .*?arrests in the compressive zone at\n`a = ([\d., ]+)`",
                  GUIDE["loads"], re.DOTALL)
    assert m
    _initiates_and_arrests_as_quoted("residual_remote", m.group(1), m.group(2))


def test_the_load_parts_example_in_time_starts_and_arrests_where_the_guide_says():
    # docs/guide/loads.md: runs/residual_dynamic.toml's initiation and arrest, each to the digits quoted
    from propagate.drivers.run import simulate
    from propagate.scene import load_scene
    m = re.search(r"starts at `t = ([\d.]+)` \(far field `([\d.]+)`\),.*?arrests during the unloading at "
                  r"`a = ([\d.]+)`, `t = ([\d.]+)`, where\nthe far field `([\d.]+)`", GUIDE["loads"], re.DOTALL)
    assert m
    hist = simulate(load_scene(str(ROOT / "runs" / "residual_dynamic.toml")))
    init, arrest = hist.first_event("initiation"), hist.first_event("arrest")
    got = (init.time, init.load, arrest.half_length, arrest.time, arrest.load)
    assert [_fmt_like(q, v) for q, v in zip(m.groups(), got, strict=True)] == list(m.groups())


def _initiates_and_arrests_as_quoted(scene: str, load: str, lengths: str) -> None:
    """``runs/<scene>.toml`` initiates at the quoted ``load`` and arrests at the quoted ``lengths``
    (a comma-separated list), each to the digits quoted."""
    from propagate.drivers.run import simulate
    from propagate.scene import load_scene
    hist = simulate(load_scene(str(ROOT / "runs" / f"{scene}.toml")))
    assert _fmt_like(load, hist.first_event("initiation").load) == load
    quoted = [q.strip() for q in lengths.split(",")]
    got = [e.half_length for e in hist.events if e.kind == "arrest"]
    assert [_fmt_like(q, a) for q, a in zip(quoted, got, strict=True)] == quoted


def test_the_constant_model_under_a_pressure_patch_arrests_where_the_readme_says_and_beyond_lefm():
    # docs/guide/loads.md, "Loads fixed in the body": runs/patch_constant.toml and the same scene in LEFM
    from propagate.drivers.run import simulate
    from propagate.scene import load_scene, parse_scene
    section = GUIDE["loads"]
    m = re.search(r"arrests at\n`a = ([\d., ]+)` for `F = 0.05 ... 0.08`, where the same scene in LEFM arrests at\n"
                  r"`a = ([\d., ]+)`", section)
    assert m
    text = (ROOT / "runs" / "patch_constant.toml").read_text()
    lefm = (text.replace('model = "constant"', 'model = "lefm"').replace("gamma0 = 0.05\n", "")
            .replace('kind = "energy"', 'kind = "griffith"').replace("rho_Gc = 0.0\n", ""))
    for quoted, hist in ((m.group(1), simulate(load_scene(str(ROOT / "runs" / "patch_constant.toml")))),
                         (m.group(2), simulate(parse_scene(lefm)))):
        quoted = [q.strip() for q in quoted.split(",")]
        got = [e.half_length for e in hist.events if e.kind == "arrest"][:len(quoted)]
        assert [_fmt_like(q, a) for q, a in zip(quoted, got, strict=True)] == quoted


def test_the_spline_centre_load_sequence_and_the_printed_exact_tip_value_are_what_the_readme_says():
    # README, "The spline method solves another problem": centre_load for N = 30...480 at
    # gamma0 = 0.1, gamma1 = 1, sigma = 0.02 (printed), and the exact printed solution's phi'(1)
    from quasistatic import SolutionWarning, solve
    m = re.search(r"converges\s*\(([\d., ]+) for N = 30…480 at `gamma0 = 0.1`", README)
    assert m
    quoted = [q.strip() for q in m.group(1).split(",")]
    kw = {"nu": 0.33, "sigma": 0.02, "gamma0": 0.1, "gamma1": 1.0, "formulation": "printed"}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SolutionWarning)
        got = [solve("curvature", method="spline", nodes=n, **kw).centre_load for n in (30, 60, 120, 240, 480)]
        exact = solve("curvature", tol=1e-10, **kw)
    assert [_fmt_like(q, v) for q, v in zip(quoted, got, strict=True)] == quoted
    tip = re.search(r"`phi'\(1\) = (-?[\d.]+)` \(the faces interpenetrate\)", README).group(1)
    assert _fmt_like(tip, exact.tip_curvature) == tip


@pytest.mark.slow
def test_the_conjecture_numbers_are_what_plot_conjectures_measures(tmp_path):
    # README, "Conjecture 1" and "Conjecture 2": the range of K_I ratios and the tip values phi'(1)
    from propagate.views.plots import plot_conjectures
    data = plot_conjectures(str(tmp_path / "c1.png"), str(tmp_path / "c2.png"))
    lo, hi = re.search(r"- by ([\d.]+)–([\d.]+) for Winkler stiffnesses", README).groups()
    ratios = np.concatenate([np.asarray(v) for v in data["ratio"].values()])
    assert _fmt_like(lo, ratios.min()) == lo and _fmt_like(hi, ratios.max()) == hi
    errors = np.concatenate([np.asarray(v) for v in data["error"].values()])
    assert errors.max() <= 1e-8
    quoted = re.search(r"converges \(([\d.]+) without the body force, ([\d.]+) and ([\d.]+) with two strengths",
                       README).groups()
    values = [v for _, (v, _) in sorted(data["tip_curvature"].items())]
    assert [_fmt_like(q, v) for q, v in zip(quoted, values, strict=True)] == list(quoted)


@pytest.mark.slow
def test_the_growth_table_is_the_ranges_of_the_example_runs_over_their_growth_steps():
    # README, "Along the example runs (growth steps, units E nm)": min - max of G, F, the driving
    # force, the dissipation rate (dissipation / da) and the tip strain over the steps that grew
    from propagate.drivers.run import simulate
    from propagate.scene import load_scene
    columns = ("energy_release_rate", "tip_energy_flux", "driving_force", "dissipation", "tip_strain")
    checked = 0
    for line in README.splitlines():
        m = re.match(r"\| `(\w+)\.toml` .*?\|(.*)\|$", line)
        if not m or m.group(1) not in ("nano_ccts", "nano_energy", "lefm_griffith"):
            continue
        scene = load_scene(str(ROOT / "runs" / f"{m.group(1)}.toml"))
        hist = simulate(scene)
        grew = hist.steps["grew"].astype(bool)
        cells = [c.strip() for c in m.group(2).split("|")]
        for key, cell in zip(columns, cells, strict=True):
            q = re.match(r"(-?[\d.e-]+) – (-?[\d.e-]+)", cell)
            if q is None:                                  # "= `G`" or "—"
                continue
            v = hist.steps[key][grew] / (scene.da if key == "dissipation" else 1.0)
            assert (_fmt_like(q.group(1), v.min()), _fmt_like(q.group(2), v.max())) == q.groups(), (m.group(1), key)
            checked += 1
    assert checked >= 9


def _bench_row(model: str, formulation: str, method: str, resolution: int) -> list[str]:
    bench = (ROOT / "docs" / "bench.md").read_text()
    line = next(ln for ln in bench.splitlines() if ln.startswith(f"| {model} | {formulation} | {method} | {resolution} |"))
    return [c.strip() for c in line.strip("|").split("|")]


def test_the_speed_targets_paragraph_quotes_the_bench_table_it_stands_under():
    """docs/guide/speed.md's "Targets" paragraph is prose about docs/bench.md, which `propagate
    bench --out docs` rewrites: its errors, times, shares and the dynamic run's ratios must be that
    table's, rounded as quoted, or the paragraph has gone stale against a regenerated bench."""
    page = GUIDE["speed"]
    bench = (ROOT / "docs" / "bench.md").read_text()
    m = re.search(r"\((\S+) in ([\d.]+) ms consistent, (\S+) in ([\d.]+) ms printed", page)
    assert m
    for (err, ms), formulation in zip((m.group(1, 2), m.group(3, 4)), ("consistent", "printed"), strict=True):
        row = _bench_row("curvature", formulation, "galerkin", 128)
        assert float(row[4]) < 1e-10 and float(row[6]) < 1.0            # the target itself
        assert _fmt_like(err, float(row[4])) == err and _fmt_like(ms, float(row[6])) == ms, (formulation, row)
    shares = [int(s) for s in re.findall(r": (\d+) %", bench.split("Share of a solve's time", 1)[1].split("\n")[0])]
    lo, hi = re.search(r"the tip flux, (\d+)–(\d+) % of its time", page).groups()
    assert (min(shares), max(shares)) == (int(lo), int(hi))
    ratios = [float(r) for r in re.findall(r"has an error ([\d.e+]+) times smaller", bench)]
    lo, hi = re.search(r"the weighted basis is 1e(\d+)–1e(\d+)\s+times more accurate", page).groups()
    assert [round(np.log10(min(ratios))), round(np.log10(max(ratios)))] == [int(lo), int(hi)]
    dyn = [[c.strip() for c in ln.strip("|").split("|")] for ln in bench.splitlines()
           if re.match(r"\| 1e-0[48] \|", ln)]
    solves = re.search(r"A dynamic run costs (\d+) static solves", page).group(1)
    assert {d[2] for d in dyn} == {solves}
    more = re.search(r"for (\d+) % more right-hand-side evaluations", page).group(1)
    assert round(100 * (int(dyn[1][3]) / int(dyn[0][3]) - 1)) == int(more)
    digits = {"five": 5, "four": 4, "six": 6}[re.search(r"buys (\w+) digits", page).group(1)]
    assert int(np.log10(float(dyn[0][1]) / float(dyn[1][1]))) == digits


def test_the_curvature_flux_is_the_quoted_multiple_of_irwins_value_at_any_parameters():
    """docs/guide/growth.md: the tip flux (E8) over Irwin's ``(1 - nu^2) K^2`` of the same K at
    ``nu = 0.33``: a constant of nu alone, the same at two unrelated parameter sets."""
    from quasistatic import solve
    quoted = re.search(r"at `nu = 0.33` it is `(-[\d.]+)`\s+times the Irwin value", GUIDE["growth"]).group(1)
    for g0, g1 in ((0.1, 1.0), (0.02, 0.05)):
        s = solve("curvature", nu=0.33, sigma=0.02, gamma0=g0, gamma1=g1)
        assert _fmt_like(quoted, s.tip_energy_flux / ((1.0 - 0.33**2) * s.stress_intensity**2)) == quoted


def test_the_dynamic_examples_table_is_what_the_runs_give():
    """docs/guide/dynamics.md's table: the glass run against Freund's closed form t(a) (the quoted
    bound holds and is within 10x of the error, so it says how close), its last speed, length and
    time; the nanoscale run's initiation load, peak speed and arrest length."""
    import math

    from propagate import simulate
    from propagate.physics.waves import wave_speeds
    from propagate.scene import load_scene
    table = GUIDE["dynamics"]
    glass = next(line for line in table.splitlines() if line.startswith("| `runs/glass_freund.toml`"))
    bound = float(re.search(r"closed form to ([\d.e-]+) relative", glass).group(1))
    speed, length, micro = re.search(r"`v/c_R` reaches ([\d.]+) at `a = ([\d.]+) cm` after ([\d.]+) us", glass).groups()
    sc = load_scene(str(ROOT / "runs" / "glass_freund.toml"))
    h = simulate(sc)
    s, ev = h.steps, h.first_event("initiation")
    c_r = wave_speeds(sc.E, sc.nu, sc.dynamics.density).c_R
    a_c = 2.0 * sc.gamma_s * sc.E / ((1.0 - sc.nu**2) * math.pi * float(s["load"][-1]) ** 2)
    moved = s["time"] > ev.time
    a, t = s["half_length"][moved], s["time"][moved]
    exact = ev.time + (a - ev.half_length + a_c * np.log((a - a_c) / (ev.half_length - a_c))) / c_r
    error = float(np.max(np.abs(exact - t) / t))
    assert error <= bound <= 10.0 * error
    assert _fmt_like(speed, float(s["speed_ratio"][-1])) == speed
    assert _fmt_like(length, 100.0 * float(a[-1])) == length and _fmt_like(micro, 1e6 * float(t[-1])) == micro
    nano = next(line for line in table.splitlines() if line.startswith("| `runs/nano_dynamic.toml`"))
    start, peak, stop = re.search(r"critical load ([\d.]+), peaks at `v/c_R = ([\d.]+)`, arrests at `a = ([\d.]+)`",
                                  nano).groups()
    n = simulate(load_scene(str(ROOT / "runs" / "nano_dynamic.toml")))
    assert _fmt_like(start, n.first_event("initiation").load) == start
    assert _fmt_like(peak, float(n.steps["speed_ratio"].max())) == peak
    assert _fmt_like(stop, n.first_event("arrest").half_length) == stop
    wedge = next(line for line in table.splitlines() if line.startswith("| `runs/wedge_dynamic.toml`"))
    static, stops, when, root = re.search(r"arrest length ([\d.]+) \(L13\) and stops at `a = ([\d.]+)` at "
                                          r"`t = ([\d.]+)`, the root of \(L16\) being ([\d.]+)", wedge).groups()
    sc = load_scene(str(ROOT / "runs" / "wedge_dynamic.toml"))
    w = simulate(sc).first_event("arrest")
    c, r = (1.0 - sc.nu**2) * float(sc.load_history.values[0]) ** 2 / (math.pi * sc.E), 2.0 * sc.gamma_s
    from scipy.optimize import brentq
    exact = brentq(lambda x: c * math.log(x / sc.a0) - r * (x - sc.a0), 1.0001 * sc.a0, 10.0 * sc.a0, xtol=1e-14)
    assert _fmt_like(static, c / r) == static and _fmt_like(root, exact) == root
    assert _fmt_like(stops, w.half_length) == stops and _fmt_like(when, w.time) == when


def test_surface_tension_moves_the_patch_arrests_by_the_quoted_percentages():
    """docs/guide/loads.md and the README: the patch's arrest lengths with tension are the quoted
    percentage longer than LEFM's, as computed from the lengths the same page quotes (and the test
    above recomputes)."""
    section = GUIDE["loads"]
    m = re.search(r"arrests at\n`a = ([\d., ]+)` for `F = 0.05 ... 0.08`, where the same scene in LEFM arrests at\n"
                  r"`a = ([\d., ]+)`: (\d+)-(\d+) % longer", section)
    assert m
    tension = np.array([float(v) for v in m.group(1).split(",")])
    lefm = np.array([float(v) for v in m.group(2).split(",")])
    longer = 100.0 * (tension / lefm - 1.0)
    assert (round(longer.min()), round(longer.max())) == (int(m.group(3)), int(m.group(4)))
    assert f"{m.group(3)}-{m.group(4)} % longer than\n  LEFM's" in (ROOT / "README.md").read_text()


def test_the_steigmann_ogden_wedge_example_arrests_where_the_guide_says_and_lefm_where_l13_says():
    # docs/guide/loads.md: runs/wedge_so.toml's arrest lengths, and LEFM's (L13) for the same forces
    import math

    from propagate.drivers.run import simulate
    from propagate.scene import load_scene
    m = re.search(r"It arrests at `a = ([\d., ]+) nm` for `F = 0.04 ... 0.08 E nm`, where LEFM's\nlengths \(L13\) "
                  r"are `([\d., ]+) nm`", GUIDE["loads"])
    assert m
    sc = load_scene(str(ROOT / "runs" / "wedge_so.toml"))
    hist = simulate(sc)
    arrests = [e for e in hist.events if e.kind == "arrest"]
    quoted = [q.strip() for q in m.group(1).split(",")]
    assert [_fmt_like(q, e.half_length) for q, e in zip(quoted, arrests, strict=True)] == quoted
    lefm = [q.strip() for q in m.group(2).split(",")]
    assert [_fmt_like(q, (1 - sc.nu**2) * e.load**2 / (2 * math.pi * sc.E * sc.gamma_s))
            for q, e in zip(lefm, arrests, strict=True)] == lefm


def test_the_wedge_size_effect_table_is_what_its_script_gives_and_the_guide_quotes_its_percentages():
    # docs/loads_steigmann.md's table (docs/scripts/wedge_size_effect.py) and docs/guide/loads.md's percentages
    import importlib.util
    spec = importlib.util.spec_from_file_location("wedge_size_effect", ROOT / "docs" / "scripts" / "wedge_size_effect.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    page = (ROOT / "docs" / "loads_steigmann.md").read_text()
    rows = re.findall(r"^\| ([\d.]+) \| ([\d.]+) \| ([\d.]+) \|$", page, re.MULTILINE)
    assert [float(r[0]) for r in rows] == list(module.SIZES)
    table = module.table()
    for size, constant, so in rows:
        s = float(size)
        assert _fmt_like(constant, table[("constant", s)] / s) == constant
        assert _fmt_like(so, table[("steigmann-ogden", s)] / s) == so
    m = re.search(r"the arrest length is ([\d]+), ([\d]+) and ([\d]+) % beyond LEFM's at\n`a\*_LEFM = 0.5, 1, 2 nm`, "
                  r"against ([\d.]+), ([\d.]+) and ([\d.]+) % for the constant tension alone", GUIDE["loads"])
    assert m
    so_pct = [f"{100 * (float(r[2]) - 1):.0f}" for r in rows]
    constant_pct = [f"{100 * (float(r[1]) - 1):.1f}" for r in rows]
    assert list(m.groups()) == so_pct + constant_pct
    assert f"{so_pct[-1]}-{so_pct[0]} % longer for nanocracks of 2 to 0.5 nm" in " ".join(
        (ROOT / "README.md").read_text().split())
