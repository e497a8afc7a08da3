"""``propagate bench``: the measured speed/accuracy trade of every static method.

For each model, formulation and method: resolution, error of the tip quantity
against the best converged value, the solver's own error estimate, and the
median warm time of one ``quasistatic.solve`` call (which includes the
coarser companion solve behind the error estimate).  Timings are medians of
repeated warm calls on this machine; ratios are taken within one run.
"""

from __future__ import annotations

import json
import os
import statistics
import time

import numpy as np

from quasistatic import solve

from . import bench_costs
from .bench_costs import run_costs

NU, SIGMA, GAMMA0, GAMMA1 = 0.33, 0.02, 0.1, 1.0

CASES = [
    # (model, formulation, method, resolutions)
    ("curvature", "consistent", "spectral", (8, 16, 32, 64, 128)),
    ("curvature", "consistent", "galerkin", (8, 16, 32, 64, 128)),
    ("curvature", "consistent", "spline", (30, 60, 120, 240)),
    ("curvature", "printed", "spectral", (8, 16, 32, 64, 128)),
    ("curvature", "printed", "galerkin", (8, 16, 32, 64, 128)),
    ("curvature", "printed", "spline", (30, 60, 120, 240)),
    ("constant", "n/a", "spectral", (4, 8, 16, 32, 64)),
    ("constant", "n/a", "chebyshev", (25, 50, 100, 200, 400, 800)),
    ("lefm", "n/a", "closed-form", (0,)),
]


def _kwargs(model, formulation, method, res):
    kw = {"nu": NU, "sigma": SIGMA, "method": method}
    if model != "lefm":
        kw["gamma0"] = GAMMA0
    if model == "curvature":
        kw.update(gamma1=GAMMA1, formulation=formulation)
    if method == "spline":
        kw["nodes"] = res
    elif method != "closed-form":
        kw["terms"] = res
    return kw


def _quantity(sol) -> float:
    return sol.tip_curvature if sol.model == "curvature" else sol.tip_slope


def warm_median(fn, repeats: int = 7, min_time: float = 0.05) -> float:
    """Median seconds per call over ``repeats`` batches, after a warm-up call."""
    fn()
    n, t = 1, 0.0
    while True:
        start = time.perf_counter()
        for _ in range(n):
            fn()
        t = time.perf_counter() - start
        if t >= min_time or n >= 4096:
            break
        n *= 2
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(n):
            fn()
        samples.append((time.perf_counter() - start) / n)
    return statistics.median(samples)


def reference_values() -> dict:
    """Best converged tip quantities: spectral at high resolution."""
    ref = {}
    for formulation in ("consistent", "printed"):
        ref["curvature", formulation] = _quantity(
            solve("curvature", **_kwargs("curvature", formulation, "spectral", 1024)))
    ref["constant", "n/a"] = _quantity(solve("constant", **_kwargs("constant", "n/a", "spectral", 256)))
    ref["lefm", "n/a"] = float("inf")
    return ref


def spline_limit(formulation: str, g0=GAMMA0, g1=GAMMA1, sigma=SIGMA) -> float:
    """The spline method's own limit ``N -> inf`` by first-order Richardson (N = 480, 960)."""
    q = [solve("curvature", nu=NU, sigma=sigma, gamma0=g0, gamma1=g1, formulation=formulation,
               method="spline", nodes=n).tip_curvature for n in (480, 960)]
    return 2 * q[1] - q[0]


def run_bench(progress: bool = True) -> dict:
    ref = reference_values()
    rows = []
    total = sum(len(c[3]) for c in CASES)
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=total + 4, unit="phase", leave=True, disable=None)
        bar.set_description("static methods")
    for model, formulation, method, resolutions in CASES:
        for res in resolutions:
            kw = _kwargs(model, formulation, method, res)
            sol = solve(model, **kw)
            q = _quantity(sol)
            r = ref[model, formulation]
            err = 0.0 if method == "closed-form" else abs(q - r)
            t = warm_median(lambda m=model, k=kw: solve(m, **k))
            rows.append({"model": model, "formulation": formulation, "method": method,
                         "resolution": sol.resolution, "quantity": "tip_curvature" if model == "curvature"
                         else "tip_slope", "value": q, "error": err, "relative_error": err / abs(r)
                         if np.isfinite(r) and r else 0.0, "error_estimate": sol.error_estimate,
                         "time_ms": 1e3 * t, "condition_number": sol.condition_number})
            if bar is not None:
                bar.update()
    phases = {}
    for name, fn in (("Table 3.2", table_3_2_distances), ("energy share", energy_share),
                     ("dynamic run", dynamic_trade), ("costs around the solver", run_costs)):
        if bar is not None:
            bar.set_description(name)
        phases[name] = fn()
        if bar is not None:
            bar.update()
    if bar is not None:
        bar.close()
    return {"parameters": {"nu": NU, "sigma": SIGMA, "gamma0": GAMMA0, "gamma1": GAMMA1},
            "reference": {f"{m}/{f}": v for (m, f), v in ref.items()}, "rows": rows,
            "table_3_2": phases["Table 3.2"], "equal_time": equal_time_ratios(rows),
            "energy_share": phases["energy share"], "dynamic": phases["dynamic run"],
            "costs": phases["costs around the solver"]}


def dynamic_trade(rtols=(1e-4, 1e-6, 1e-8), repeats: int = 3) -> list[dict]:
    """The speed/accuracy trade of a dynamic run (runs/nano_dynamic.toml): for each ``rtol`` the
    error of ``a(t_end)`` against a run at ``rtol = 1e-12``, the static solves per run (the
    interpolants), right-hand-side evaluations, and the median wall time of ``repeats`` warm runs."""
    import os
    import time

    from ..drivers.dynamic import DynamicSimulation
    from ..scene import parse_scene
    path = os.path.join(os.path.dirname(__file__), "..", "..", "runs", "nano_dynamic.toml")
    with open(path) as fh:
        text = fh.read()

    def run(rtol):
        sc = parse_scene(text.replace("outputs = 201", f"outputs = 201\nrtol = {rtol}"))
        sim = DynamicSimulation(sc)
        calls = [0]
        rhs = sim.integrator.rhs

        def counted(t, y, rate):
            calls[0] += 1
            return rhs(t, y, rate)
        sim.integrator.rhs = counted
        t0 = time.perf_counter()
        st = sim.run()
        return st.a, sim.static.solves, calls[0], time.perf_counter() - t0

    ref = run(1e-12)[0]
    out = []
    for rtol in rtols:
        runs = [run(rtol) for _ in range(repeats)]
        a, solves, calls, _ = runs[0]
        out.append({"rtol": rtol, "error_a_end": abs(a - ref) / ref, "static_solves": solves,
                    "rhs_evaluations": calls, "wall_s": float(np.median([r[3] for r in runs]))})
    return out


ENERGY_CASES = [("curvature", "consistent", "galerkin", 128), ("curvature", "consistent", "spline", 30),
                ("constant", "n/a", "spectral", 32)]


def energy_share() -> list[dict]:
    """What the energy quantities (exact tangent, two crack volumes, flux) add to one solve:
    their median warm time at one resolution, times the three resolutions a solve evaluates,
    over the median warm time of the whole solve, in one run."""
    from quasistatic.fields import crack_volume
    from quasistatic.models.compliance import compliance_release_rate
    from quasistatic.models.parameters import shear_sign, validate
    from quasistatic.solve import method_for
    out = []
    for model, formulation, method, res in ENERGY_CASES:
        kw = _kwargs(model, formulation, method, res)
        params = validate(model, NU, SIGMA, kw.get("gamma0", 0.0), kw.get("gamma1", 0.0))
        sign = shear_sign(formulation) if model == "curvature" else -1.0
        disc = method_for(model, method)
        rep, system = disc.discretise(params, sign, res)

        def energy(rep=rep, system=system, disc=disc, params=params, sign=sign):
            tangent = disc.tangent(rep, system, params, sign)
            return compliance_release_rate(params.sigma, crack_volume(rep), crack_volume(tangent))

        t_energy = warm_median(energy)
        t_solve = warm_median(lambda m=model, k=kw: solve(m, **k))
        out.append({"model": model, "method": method, "resolution": res, "energy_ms": 1e3 * t_energy,
                    "solve_ms": 1e3 * t_solve, "share": 3.0 * t_energy / t_solve})
    return out


def table_3_2_distances() -> dict:
    """Distance of Table 3.2 from the printed equation's solution and from the spline limit."""
    from quasistatic.tables import TABLE_3_2
    out = []
    for (g0, g1), values in TABLE_3_2.items():
        for sigma, v in zip((0.01, 0.02, 0.04), values):
            exact = solve("curvature", nu=NU, sigma=sigma, gamma0=g0, gamma1=g1, formulation="printed",
                          terms=512).tip_curvature
            spline30 = solve("curvature", nu=NU, sigma=sigma, gamma0=g0, gamma1=g1,
                             formulation="printed", method="spline", nodes=30).tip_curvature
            out.append({"gamma0": g0, "gamma1": g1, "sigma": sigma, "table": v, "exact_printed": exact,
                        "spline_N30": spline30, "spline_limit": spline_limit("printed", g0, g1, sigma)})
    d_exact = [abs(r["table"] - r["exact_printed"]) / abs(r["table"]) for r in out]
    d_limit = [abs(r["table"] - r["spline_limit"]) / abs(r["table"]) for r in out]
    return {"entries": out, "max_relative_distance_from_exact": max(d_exact),
            "min_relative_distance_from_exact": min(d_exact),
            "max_relative_distance_from_spline_limit": max(d_limit),
            "min_relative_distance_from_spline_limit": min(d_limit)}


def equal_time_ratios(rows: list) -> dict:
    """Error of spectral at the time per solve of the spline at Table 3.2's N = 30."""
    out = {}
    for formulation in ("consistent", "printed"):
        sp = next(r for r in rows if r["formulation"] == formulation and r["method"] == "spline"
                  and r["resolution"] == 30)
        spec = [r for r in rows if r["formulation"] == formulation and r["method"] == "spectral"]
        within = [r for r in spec if r["time_ms"] <= sp["time_ms"]] or spec[:1]
        best = min(within, key=lambda r: r["error"])
        out[formulation] = {"spline_N30_error": sp["error"], "spline_N30_time_ms": sp["time_ms"],
                            "spectral_resolution": best["resolution"], "spectral_error": best["error"],
                            "spectral_time_ms": best["time_ms"],
                            "error_ratio": sp["error"] / max(best["error"], 1e-300)}
    return out


def markdown(result: dict) -> str:
    lines = ["| model | formulation | method | resolution | error | error estimate | time/solve (ms) |",
             "|---|---|---|---|---|---|---|"]
    for r in result["rows"]:
        lines.append(f"| {r['model']} | {r['formulation']} | {r['method']} | {r['resolution']} | "
                     f"{r['relative_error']:.1e} | {r['error_estimate'] / max(abs(r['value']), 1e-300):.1e} | "
                     f"{r['time_ms']:.3f} |")
    t = result["table_3_2"]
    lines += ["", ("Errors and estimates are relative to |tip quantity| (tip_curvature for curvature, "
                   "tip_slope for constant); the spline error is against the exact solution of (3.61)."), "",
              (f"Table 3.2 vs the exact solution of the printed (3.61): relative distance "
               f"{t['min_relative_distance_from_exact']:.2f} to {t['max_relative_distance_from_exact']:.2f}; "
               f"vs the spline method's own limit (N -> inf): "
               f"{t['min_relative_distance_from_spline_limit']:.3f} to "
               f"{t['max_relative_distance_from_spline_limit']:.3f}.")]
    shares = ", ".join(f"{e['model']} {e['method']} {e['resolution']}: {100 * e['share']:.0f} %"
                       for e in result.get("energy_share", []))
    if shares:
        lines.append(f"Share of a solve's time taken by G and the tip flux (tangent and crack volumes at "
                     f"its three resolutions): {shares}.")
    dyn = result.get("dynamic", [])
    if dyn:
        lines += ["", "Dynamic run (runs/nano_dynamic.toml; error of a(t_end) against rtol = 1e-12):", "",
                  "| rtol | relative error of a(t_end) | static solves | RHS evaluations | wall (s, median of 3) |",
                  "|---|---|---|---|---|"]
        lines += [f"| {d['rtol']:.0e} | {d['error_a_end']:.1e} | {d['static_solves']} | {d['rhs_evaluations']} | "
                  f"{d['wall_s']:.3f} |" for d in dyn]
        lines.append("")
    if "costs" in result:
        lines.append(bench_costs.markdown(result["costs"]))
    for f, e in result["equal_time"].items():
        lines.append(f"At the time of the spline at N = 30 ({e['spline_N30_time_ms']:.3f} ms, {f}): spectral "
                     f"K = {e['spectral_resolution']} ({e['spectral_time_ms']:.3f} ms) has an error "
                     f"{e['error_ratio']:.1e} times smaller.")
    return "\n".join(lines) + "\n"


def plot(result: dict, path: str) -> str:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 5))
    groups = {}
    for r in result["rows"]:
        if r["method"] != "closed-form":
            groups.setdefault((r["model"], r["formulation"], r["method"]), []).append(r)
    for (m, f, meth), rs in groups.items():
        ax.loglog([r["time_ms"] for r in rs], [max(r["relative_error"], 1e-17) for r in rs], "o-",
                  label=f"{m} {f if f != 'n/a' else ''} {meth}", ms=4)
    ax.set_xlabel("median warm time per solve (ms)")
    ax.set_ylabel("relative error of the tip quantity")
    ax.set_title("speed/accuracy front\n(nu = 0.33, gamma0 = 0.1, gamma1 = 1, sigma = 0.02)", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def write(result: dict, out_dir: str) -> list[str]:
    os.makedirs(out_dir, exist_ok=True)
    paths = [os.path.join(out_dir, n) for n in ("bench.json", "bench.md", "bench.png")]
    with open(paths[0], "w") as fh:
        json.dump(result, fh, indent=1, default=float)
    with open(paths[1], "w") as fh:
        fh.write(markdown(result))
    plot(result, paths[2])
    return paths
