"""``propagate bench``: where the time goes around the solver, as ratios in one run.

Each measurement is a ratio of two timings taken in the same run on this machine (medians of
repeated warm calls where a call is short): the share of a growth run spent writing its
history, a sweep against a bare in-process loop and one worker against two, BLAS threads with
the other core idle and busy, ``solve`` against the LAPACK factorisations it needs, the start-up
of ``propagate solve --json``, and the small-surface-parameter regimes (what they cost and
whether ``tol`` is met).
"""

from __future__ import annotations

import contextlib
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from unittest import mock

import numpy as np

RUNS = os.path.join(os.path.dirname(__file__), "..", "..", "runs")


def _median_time(fn, repeats: int = 3) -> float:
    ts = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t)
    return float(np.median(ts))


def history_writes(repeats: int = 3) -> dict:
    """A growth run (runs/nano_ccts.toml) into a history file against the same run in memory,
    and the file's size against a copy rewritten in one pass (``h5py`` ``copy``)."""
    import h5py

    from ..drivers.run import simulate
    from ..scene import load_scene
    scene = load_scene(os.path.join(RUNS, "nano_ccts.toml"))
    simulate(scene)                                   # warm: caches, numba, imports
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "h.h5")
        t_file = _median_time(lambda: simulate(scene, out=out, force=True), repeats)
        t_mem = _median_time(lambda: simulate(scene), repeats)
        packed = os.path.join(tmp, "packed.h5")
        with h5py.File(out, "r") as src, h5py.File(packed, "w") as dst:
            for k, v in src.attrs.items():
                dst.attrs[k] = v
            for k in src:
                src.copy(k, dst)
        size, size_packed = os.path.getsize(out), os.path.getsize(packed)
        steps = len(simulate(scene))
    return {"steps": steps, "with_file_s": t_file, "in_memory_s": t_mem, "ratio": t_file / t_mem,
            "file_bytes": size, "repacked_bytes": size_packed, "size_ratio": size / size_packed}


_SWEEP = """kind = "solve"
batch = 40
[base]
model = "curvature"
nu = 0.33
sigma = 0.02
tol = 1e-8
[vary]
gamma0 = { log = [0.01, 10.0, 40] }
gamma1 = { log = [0.01, 10.0, 40] }
"""


def sweep_scaling(repeats: int = 3) -> dict:
    """1600 curvature solves: a bare in-process loop, then the sweep on 1 and on 2 local workers,
    ``repeats`` times in alternation (1, 2, 1, 2, ...): on this noisy 2-core machine one pair's
    ratio moves by +-10 %, so the medians of the pairs' ratios are reported, with their range."""
    from .sweep import Sweep, estimate_seconds, evaluate_solve
    sweep = Sweep(_SWEEP)
    estimate = estimate_seconds(sweep, 2)
    for point in sweep.points[:20]:
        evaluate_solve(sweep.base, point)
    t0 = time.perf_counter()
    for point in sweep.points:
        evaluate_solve(sweep.base, point)
    bare = time.perf_counter() - t0
    out = {"points": len(sweep.points), "bare_loop_s": bare, "repeats": repeats}
    runs = {1: [], 2: []}
    with tempfile.TemporaryDirectory() as tmp:
        for rep in range(repeats):
            for workers in (1, 2):
                runs[workers].append(_timed_sweep(sweep, os.path.join(tmp, f"s{workers}_{rep}.h5"), workers))
    for workers, rows in runs.items():
        out[f"workers_{workers}_s"] = statistics.median(r[0] for r in rows)
        out[f"workers_{workers}_evaluate_s"] = statistics.median(r[1] for r in rows)
        out[f"workers_{workers}_startup_s"] = statistics.median(r[2] for r in rows)
    out["one_worker_over_bare"] = out["workers_1_s"] / bare
    out["one_worker_evaluate_over_bare"] = out["workers_1_evaluate_s"] / bare
    for name, col in (("two_workers_speedup", 0), ("two_workers_evaluate_speedup", 1)):
        ratios = [a[col] / b[col] for a, b in zip(runs[1], runs[2])]
        out[name] = statistics.median(ratios)
        out[name + "_range"] = (min(ratios), max(ratios))
    out["estimate_2_s"] = estimate
    out["estimate_over_actual"] = estimate / out["workers_2_s"]
    out["long"] = long_sweep_scaling()
    return out


def _timed_sweep(sweep, path: str, workers: int) -> tuple:
    """``(wall, evaluation, start-up)`` seconds of one sweep on ``workers`` local workers."""
    from .sweep import run_sweep
    t0 = time.perf_counter()
    res = run_sweep(sweep, path, workers=workers, progress=False)
    return time.perf_counter() - t0, res["timing"]["evaluate_s"], res["timing"]["startup_s"]


def long_sweep_scaling() -> dict:
    """runs/admissibility.toml (5000 solves, about 15 s on one worker) on 1 and on 2 workers, one
    pair: the fixed costs of a sweep (start-up, each worker's first solves at every resolution)
    weigh less than in :func:`sweep_scaling`'s 1600 solves."""
    from .sweep import estimate_seconds, load_sweep
    sweep = load_sweep(os.path.join(RUNS, "admissibility.toml"))
    estimate = {workers: estimate_seconds(sweep, workers) for workers in (1, 2)}
    with tempfile.TemporaryDirectory() as tmp:
        t = {workers: _timed_sweep(sweep, os.path.join(tmp, f"a{workers}.h5"), workers) for workers in (1, 2)}
    return {"points": len(sweep.points), "workers_1_s": t[1][0], "workers_2_s": t[2][0],
            "speedup": t[1][0] / t[2][0], "evaluate_speedup": t[1][1] / t[2][1],
            "estimate_over_actual": {w: estimate[w] / t[w][0] for w in (1, 2)}}


@contextlib.contextmanager
def _busy_core():
    """Keep one core busy with a spinning process for the duration."""
    proc = subprocess.Popen([sys.executable, "-c", "while True: pass"])
    try:
        time.sleep(0.3)
        yield
    finally:
        proc.kill()
        proc.wait()


def blas_threads(sizes=(256, 512, 1024)) -> list[dict]:
    """LU of a K x K matrix with 1 and 2 BLAS threads, the other core idle and busy."""
    import scipy.linalg as sla
    from threadpoolctl import threadpool_limits

    from quasistatic.numerics.blas import pin_blas_threads
    rows = []
    rng = np.random.default_rng(0)
    for load in ("idle", "busy"):
        with _busy_core() if load == "busy" else contextlib.nullcontext():
            for k in sizes:
                a = rng.standard_normal((k, k))
                times = {}
                for threads in (1, 2):
                    with threadpool_limits(threads, user_api="blas"):
                        reps = max(3, int(200 / (k / 256) ** 3))
                        sla.lu_factor(a)
                        times[threads] = _median_time(lambda a=a: sla.lu_factor(a), reps)
                rows.append({"load": load, "K": k, "one_thread_ms": 1e3 * times[1],
                             "two_threads_ms": 1e3 * times[2], "two_over_one": times[2] / times[1]})
    pin_blas_threads()
    return rows


def solve_overhead(sizes=(16, 32)) -> list[dict]:
    """A warm ``solve`` (curvature, galerkin, fixed K: it also solves K/2 and K/4 for the
    estimate) against the LU factorisations of those three systems."""
    import scipy.linalg as sla

    from quasistatic import solve
    rows = []
    rng = np.random.default_rng(1)
    for k in sizes:
        kw = {"nu": 0.33, "sigma": 0.02, "gamma0": 0.1, "gamma1": 1.0, "method": "galerkin", "terms": k}
        solve("curvature", **kw)
        t_solve = _median_time(lambda kw=kw: solve("curvature", **kw), 201)
        mats = [rng.standard_normal((m, m)) for m in (k, k // 2, k // 4)]
        t_lu = _median_time(lambda mats=mats: [sla.lu_factor(m) for m in mats], 201)
        rows.append({"K": k, "solve_ms": 1e3 * t_solve, "lapack_floor_ms": 1e3 * t_lu, "ratio": t_solve / t_lu})
    return rows


def cli_solve_wall(repeats: int = 3) -> dict:
    """Wall time of ``propagate solve ... --json`` (a new process: imports included)."""
    cmd = [sys.executable, "-m", "propagate.cli", "solve", "--model", "curvature", "--nu", "0.33",
           "--sigma", "0.02", "--gamma0", "0.1", "--gamma1", "1", "--json"]
    t = _median_time(lambda: subprocess.run(cmd, capture_output=True, check=True), repeats)
    imports = _median_time(lambda: subprocess.run([sys.executable, "-c", "import quasistatic.solve"],
                                                  capture_output=True, check=True), repeats)
    return {"solve_json_s": t, "import_quasistatic_s": imports}


def small_surface(tol: float = 1e-10) -> list[dict]:
    """Cold and warm time, method, resolution and whether ``tol`` is met as the surface parameters
    fall; at ``gamma1 = 1e-4`` also the weighted Galerkin series at its cap (the method ``auto``
    picked there before the curvature model's hp method).  Cold is a first solve with the parts
    cache's disk level off (:mod:`quasistatic.numerics.partscache`): a process's first solve ever."""
    from quasistatic import solve
    from quasistatic.numerics import partscache
    rows = []
    cases = [("constant", v, "auto") for v in (0.1, 0.01, 1e-3, 1e-4)]
    cases += [("curvature", v, "auto") for v in (1e-2, 1e-3, 1e-4, 1e-5)] + [("curvature", 1e-4, "galerkin")]
    for model, v, method in cases:
        kw = {"nu": 0.33, "sigma": 0.02, "tol": tol if model == "constant" else 1e-8, "method": method}
        kw.update({"gamma0": v} if model == "constant" else {"gamma0": 0.1, "gamma1": v})
        with mock.patch.dict(os.environ, {partscache.ENV: "off"}):
            t0 = time.perf_counter()
            sol = solve(model, **kw)
            cold = time.perf_counter() - t0
        warm = _median_time(lambda m=model, kw=kw: solve(m, **kw), 3)
        rel = sol.error_estimate / abs(sol.tip_slope if model == "constant" else sol.tip_curvature)
        rows.append({"model": model, "parameter": "gamma0" if model == "constant" else "gamma1", "value": v,
                     "tol": kw["tol"], "met": bool(rel <= kw["tol"]), "relative_estimate": rel,
                     "method": sol.method, "resolution": sol.resolution, "cold_s": cold, "warm_s": warm})
    return rows


def face_load_solves(tol: float = 1e-10) -> list[dict]:
    """The constant model under face loads (issue 26, :mod:`quasistatic.methods.hpload`) against the
    far field at the same ``tol`` (``gamma0 = 0.05``, ``nu = 0.3``, warm medians): the degree and the
    unknowns ``solve`` settles on, the time ratio, and the convergence in the degree, as the tip
    slope's relative error at ``p = 8, 12, 16, 20`` against ``p = 28`` on a tip grading four levels
    deeper (exponential: each step of 4 should divide it by 10 or more, down to about 1e-11)."""
    from quasistatic import solve
    from quasistatic.loads import Patch, Profile, Remote, Wedge
    from quasistatic.methods import hp, hpload
    nu, gamma0 = 0.3, 0.05
    zeta = 1.0 / (2.0 * (1.0 - nu * nu))
    far = {"nu": nu, "sigma": 1.0, "gamma0": gamma0, "tol": tol}
    base = _median_time(lambda: solve("constant", method="hp", **far), 5)
    rows = []
    for name, load in (("far field (pressure on the whole crack)", Remote()), ("wedge forces at x = +-0.4", Wedge(position=0.4)),
                       ("wedge force at the centre", Wedge(position=0.0)), ("pressure on |x| < 0.5", Patch(extent=0.5)),
                       ("tabulated pressure (3 points)", Profile(x=(0.0, 0.3, 0.8), p=(1.0, -0.5, 0.2)))):
        kw = dict(far, load=load) if load.kind != "remote" else dict(far, method="hp")
        sol = solve("constant", **kw)
        warm = _median_time(lambda kw=kw: solve("constant", **kw), 3)
        ref = hpload.solve_under_load(28, gamma0, zeta, load, levels=hp.levels_for(gamma0 / zeta) + 4)[0].tip_slope
        errors = [abs(hpload.solve_under_load(p, gamma0, zeta, load)[0].tip_slope - ref) / abs(ref)
                  for p in (8, 12, 16, 20)]
        rows.append({"model": "constant", "load": name, "degree": sol.resolution,
                     "unknowns": int(sol.representation.raw.size), "warm_s": warm, "ratio": warm / base,
                     "errors": errors, "estimate": sol.error_estimate / abs(sol.tip_slope), "tol": tol})
    return rows + curvature_face_load_solves() + steigmann_face_load_solves()


def curvature_face_load_solves(tol: float = 1e-9) -> list[dict]:
    """The curvature model (consistent) under face pressures (docs/loads_curvature.md) against the far
    field by the same hp method at the same ``tol`` (``gamma0 = 0.1``, ``gamma1 = 0.001``, ``nu = 0.3``,
    warm medians), with the tip curvature's relative error at ``p = 8, 12, 16, 20`` against ``p = 28``."""
    from quasistatic import solve
    from quasistatic.loads import Patch, Profile
    from quasistatic.methods import hpcurvature
    from quasistatic.models.parameters import validate
    nu, gamma0, gamma1 = 0.3, 0.1, 0.001
    far = {"nu": nu, "sigma": 1.0, "gamma0": gamma0, "gamma1": gamma1, "tol": tol}
    prm = validate("curvature", **{k: far[k] for k in ("nu", "sigma", "gamma0", "gamma1")})
    base = _median_time(lambda: solve("curvature", method="hp", **far), 5)
    rows = []
    for name, load in (("pressure on the whole crack", Patch(extent=3.0)), ("pressure on |x| < 0.5", Patch(extent=0.5)),
                       ("tabulated pressure (3 points)", Profile(x=(0.0, 0.3, 0.8), p=(1.0, -0.5, 0.2)))):
        sol = solve("curvature", load=load, **far)
        warm = _median_time(lambda load=load: solve("curvature", load=load, **far), 3)

        def at(p, load=load):
            return hpcurvature.solve_hp_curvature_under_load(p, prm.zeta1, prm.zeta2, gamma0, gamma1, load, 1.0)[0]
        ref = at(28).tip_curvature
        errors = [abs(at(p).tip_curvature - ref) / abs(ref) for p in (8, 12, 16, 20)]
        rows.append({"model": "curvature", "load": name, "degree": sol.resolution,
                     "unknowns": int(sol.representation.raw.size), "warm_s": warm, "ratio": warm / base,
                     "errors": errors, "estimate": sol.error_estimate / abs(sol.tip_curvature), "tol": tol})
    return rows


def steigmann_face_load_solves(tol: float = 1e-8) -> list[dict]:
    """The Steigmann-Ogden faces under face loads (docs/loads_steigmann.md, (O6)) against their far
    field at the same ``tol`` (``gamma0 = 0.1``, ``chi = 0.01``, ``C_s = 0``, ``nu = 0.3``, warm
    medians), with the tip curvature's relative error at ``K = 32, 64, 128, 256`` terms against 1024
    (algebraic: ``K^-3`` at a force, ``K^-3.5`` to ``K^-4`` at a pressure step)."""
    from quasistatic.loads import Patch, Profile, Wedge
    from quasistatic.methods import steigmann_load
    from quasistatic.models.steigmann_ogden import check_parameters
    from quasistatic.solve import solve_steigmann_ogden
    far = {"nu": 0.3, "sigma": 1.0, "gamma0": 0.1, "bending": 0.01, "tol": tol}
    prm = check_parameters(0.3, 1.0, 0.1, 0.0, 0.01)
    base = _median_time(lambda: solve_steigmann_ogden(**far), 5)
    rows = []
    for name, load in (("wedge forces at x = +-0.4", Wedge(position=0.4)), ("wedge force at the centre", Wedge(position=0.0)),
                       ("pressure on |x| < 0.5", Patch(extent=0.5)),
                       ("tabulated pressure (3 points)", Profile(x=(0.0, 0.3, 0.8), p=(1.0, -0.5, 0.2)))):
        sol = solve_steigmann_ogden(load=load, **far)
        warm = _median_time(lambda load=load: solve_steigmann_ogden(load=load, **far), 3)

        def at(k, load=load):
            return steigmann_load.solve_series_under_load(prm, k, load)[0].tip_curvature
        ref = at(1024)
        errors = [abs(at(k) - ref) / abs(ref) for k in (32, 64, 128, 256)]
        rows.append({"model": "steigmann-ogden", "load": name, "degree": sol.resolution, "resolution": "terms",
                     "at": "K = 32, 64, 128, 256", "unknowns": int(sol.representation.raw.size), "warm_s": warm,
                     "ratio": warm / base, "errors": errors, "estimate": sol.error_estimate / abs(sol.tip_curvature),
                     "tol": tol})
    return rows


def field_grid(n: int = 400, repeats: int = 3) -> list[dict]:
    """``Solution.field`` on an ``n x n`` grid over ``[-2, 2]^2`` (issue 28, :mod:`quasistatic.planefield`),
    warm medians: LEFM (closed form), the constant model (hp, ``gamma0 = 0.05``, ``tol = 1e-10``), and
    the faces with shear (docs/planefield.md (F10)-(F14)): the curvature model's series in both signs
    (``gamma0 = 0.1``, ``gamma1 = 0.05``, default ``tol``) and the Steigmann-Ogden series
    (``C_s = 0.1``, ``chi = 0.01``); without and with the error estimate (which solves and
    evaluates once more at a coarser resolution); and the cost per point over a grid a quarter the
    size, to see it grow with the points alone.  The body-force model (docs/planefield.md (F19)-(F22))
    with a Lennard-Jones potential of range 0.05 ``a`` (reach 0.125 ``a``), and with an exponential one of
    the same range, whose reach of 2.2 ``a`` puts every point in the direct sum (one repeat: about 10 s)."""
    from quasistatic import solve
    from quasistatic.models.bodyforce import from_potential
    from quasistatic.potentials import make_potential
    from quasistatic.solve import solve_steigmann_ogden
    x, y = np.meshgrid(np.linspace(-2.0, 2.0, n), np.linspace(-2.0, 2.0, n))
    xs, ys = x[: n // 2, : n // 2], y[: n // 2, : n // 2]
    rows = []
    shear = {"nu": 0.3, "sigma": 1.0, "gamma0": 0.1}
    lj = from_potential(make_potential({"kind": "lennard-jones", "epsilon": 1e-3, "sigma": 0.05, "density": 30.0}),
                        0.3, 1.0, 1.0)
    expo = from_potential(make_potential({"kind": "exponential", "epsilon": 1e-3, "length": 0.05, "density": 30.0}),
                          0.3, 1.0, 1.0)
    cases = (("lefm", solve("lefm", nu=0.3, sigma=1.0), repeats),
             ("constant (hp)", solve("constant", nu=0.3, sigma=1.0, gamma0=0.05, method="hp", tol=1e-10), repeats),
             ("curvature, consistent (galerkin)", solve("curvature", gamma1=0.05, **shear), repeats),
             ("curvature, printed (galerkin)", solve("curvature", gamma1=0.05, formulation="printed", **shear), repeats),
             ("steigmann-ogden (spectral)", solve_steigmann_ogden(stretching=0.1, bending=0.01, **shear), repeats),
             ("lefm + Lennard-Jones body force (weighted)", solve("lefm", nu=0.3, sigma=1.0, body_force=lj), repeats),
             ("curvature + Lennard-Jones body force (galerkin)", solve("curvature", gamma1=0.05, body_force=lj, **shear),
              repeats),
             ("lefm + exponential body force (weighted)", solve("lefm", nu=0.3, sigma=1.0, body_force=expo), 1))
    for name, sol, reps in cases:
        sol.field(xs, ys, estimate=False)
        t = _median_time(lambda s=sol: s.field(x, y, estimate=False), reps)
        small = _median_time(lambda s=sol: s.field(xs, ys, estimate=False), reps)
        with_est = _median_time(lambda s=sol: s.field(x, y), reps) if name != "lefm" else t
        rows.append({"model": name, "n": n, "warm_s": t, "with_estimate_s": with_est,
                     "per_point_ratio": (t / x.size) / (small / xs.size)})
    return rows


def series_stress_ahead(terms=(64, 128, 256), points: int = 40, repeats: int = 5) -> list[dict]:
    """The stress ahead of the constant model's enriched series at the ``points`` distances a growth
    step stores (docs/planefield.md (F9), issue 28): the exact transform (Legendre projection and
    Q_k, the projection redone each call, as for a new solve) against the angle quadrature it
    replaced (:func:`quasistatic.fields.hilbert_outside_by_quadrature`) and against the solve itself,
    warm medians; and the largest relative difference of the two in ``sigma22``."""
    from quasistatic import solve
    from quasistatic.fields import hilbert_outside_by_quadrature
    x = 1.0 + np.geomspace(1e-4, 1.0, points)
    rows = []
    for k in terms:
        kw = {"nu": 0.3, "sigma": 0.02, "gamma0": 0.1, "method": "spectral", "terms": k}
        sol = solve("constant", **kw)
        rep, zeta1 = sol.representation, sol.params.zeta1

        def exact(rep=rep):
            rep.__dict__.pop("legendre_coefficients", None)
            return rep.hilbert_slope_outside(x)
        exact()
        t_exact = _median_time(exact, repeats)
        t_old = _median_time(lambda rep=rep: hilbert_outside_by_quadrature(rep, x), repeats)
        t_solve = _median_time(lambda kw=kw: solve("constant", **kw), repeats)
        s_new, s_old = 0.02 + zeta1 * exact(), 0.02 + zeta1 * hilbert_outside_by_quadrature(rep, x)
        rows.append({"terms": k, "points": points, "exact_s": t_exact, "quadrature_s": t_old, "solve_s": t_solve,
                     "difference": float(np.max(np.abs(s_new / s_old - 1.0)))})
    return rows


def collinear_solves(counts=(1, 2, 4, 8), tol: float = 1e-8) -> list[dict]:
    """``n`` equal cracks on one line (issue 27, :mod:`quasistatic.collinear`; half-length 1, centres
    3 apart, ``nu = 0.3``) against one crack by the same method at the same ``tol``, warm medians,
    for LEFM (weighted Chebyshev) and the constant model (hp, ``gamma0 = 0.05``): the time ratio and
    that ratio over ``n^2`` (the target: at most about 1, dense coupling); and the periodic row
    (period 3) against one crack."""
    from quasistatic import solve
    from quasistatic.collinear import solve_collinear
    rows = []
    for model, gamma0 in (("lefm", 0.0), ("constant", 0.05)):
        kw = {"nu": 0.3, "sigma": 1.0, "gamma0": gamma0, "tol": tol}
        base = _median_time(lambda kw=kw, m=model: solve_collinear(m, centres=[0.0], half_lengths=[1.0], **kw), 5)
        one = ({"method": "hp", "gamma0": gamma0, "tol": tol} if model == "constant" else {})
        single = _median_time(lambda one=one, m=model: solve(m, nu=0.3, sigma=1.0, **one), 5)
        for n in counts:
            centres = [3.0 * i for i in range(n)]
            call = (lambda c=centres, kw=kw, m=model: solve_collinear(m, centres=c, half_lengths=[1.0] * len(c), **kw))
            sol = call()
            t = _median_time(call, 3)
            rows.append({"model": model, "cracks": n, "warm_s": t, "ratio": t / base, "over_n2": t / base / n**2,
                         "resolution": sol.resolution, "tol": tol, "over_solve": t / single})
        row = (lambda kw=kw, m=model: solve_collinear(m, centres=[0.0], half_lengths=[1.0], period=3.0, **kw))
        sol = row()
        t = _median_time(row, 3)
        rows.append({"model": model, "cracks": "row", "warm_s": t, "ratio": t / base, "over_n2": math.nan,
                     "resolution": sol.resolution, "tol": tol, "over_solve": t / single})
    return rows


def collinear_wedged(counts=(1, 2, 4, 8), tol: float = 1e-8, repeats: int = 3) -> list[dict]:
    """``n`` equal cracks on one line as in :func:`collinear_solves` (half-length 1, centres 3 apart,
    ``nu = 0.3``), each wedged at its centre +- 0.3 (docs/collinear_loads.md), against one wedged crack by
    the same method at the same ``tol``, warm medians, for LEFM and the constant model (``gamma0 =
    0.05``): the time ratio over ``n^2`` (issue 27's target, at most about 1), and the time over the far
    field's on the same ``n`` cracks (issue 26's 2x for a point force)."""
    from quasistatic.collinear import solve_collinear
    from quasistatic.loads import Wedge
    from quasistatic.models.line_loads import from_pattern
    rows = []
    for model, gamma0 in (("lefm", 0.0), ("constant", 0.05)):
        base = None
        for n in counts:
            kw = {"centres": [3.0 * i for i in range(n)], "half_lengths": [1.0] * n, "nu": 0.3, "gamma0": gamma0,
                  "tol": tol}
            load = from_pattern(Wedge(position=0.3), kw["centres"])
            call = (lambda kw=kw, m=model, load=load: solve_collinear(m, sigma=0.0, load=load, **kw))
            far = (lambda kw=kw, m=model: solve_collinear(m, sigma=1.0, **kw))
            sol = call()
            far()
            t, t_far = _median_time(call, repeats), _median_time(far, repeats)
            base = t if base is None else base
            rows.append({"model": model, "cracks": n, "warm_s": t, "ratio": t / base, "over_n2": t / base / n**2,
                         "over_far_field": t / t_far, "resolution": sol.resolution, "tol": tol})
    return rows


#: the fine resolutions the face-load rows' errors are measured against (terms per crack; hp degree)
FACE_LOAD_REFERENCES = {"lefm": 1024, "constant": 28}


def collinear_face_loads(tol: float = 1e-8, repeats: int = 3, models: tuple = ("lefm", "constant")) -> list[dict]:
    """Two cracks (centres -1.5 and 1.6, half-lengths 1 and 0.8, ``nu = 0.3``) under face loads fixed in
    the body (docs/collinear_loads.md): wedge forces at each centre +- 0.3, a pressure on
    ``|x - c_k| < 0.5``, and for LEFM a profile about ``x = 0``; time over the far field's by the same
    model at the same ``tol`` (warm medians), the resolution the tol loop settles on, the largest tip
    ``G`` estimate and its error against a solve at a fixed fine resolution (:data:`FACE_LOAD_REFERENCES`)."""
    from quasistatic.collinear import solve_collinear
    from quasistatic.loads import Patch, Profile, Wedge
    from quasistatic.models.line_loads import from_pattern
    centres, halves = [-1.5, 1.6], [1.0, 0.8]
    patterns = {"wedge forces at c_k +- 0.3": Wedge(position=0.3), "a pressure on |x - c_k| < 0.5": Patch(extent=0.5),
                "a profile about x = 0": Profile(x=(0.0, 0.7, 1.4, 3.0), p=(1.0, 0.2, 1.3, -0.4))}
    rows = []
    for model, gamma0 in (m for m in (("lefm", 0.0), ("constant", 0.05)) if m[0] in models):
        kw = {"centres": centres, "half_lengths": halves, "nu": 0.3, "gamma0": gamma0}
        remote = (lambda kw=kw, m=model: solve_collinear(m, sigma=1.0, tol=tol, **kw))
        remote()
        base = _median_time(remote, repeats)
        for name, pattern in patterns.items():
            if model == "constant" and name.startswith("a profile"):
                continue
            load = from_pattern(pattern, centres)
            call = (lambda kw=kw, m=model, load=load: solve_collinear(m, sigma=0.0, load=load, tol=tol, **kw))
            sol = call()
            t = _median_time(call, repeats)
            fine = solve_collinear(model, sigma=0.0, load=load, tol=None, resolution=FACE_LOAD_REFERENCES[model], **kw)
            error = max(abs(a.energy_release_rate / b.energy_release_rate - 1.0) for a, b in zip(sol.tips, fine.tips, strict=True))
            estimate = max(t_.energy_release_rate_error / t_.energy_release_rate for t_ in sol.tips)
            rows.append({"model": model, "load": name, "tol": tol, "warm_s": t, "ratio": t / base,
                         "resolution": sol.resolution, "error": error, "estimate": estimate})
    return rows


_DYNAMIC_CRACKS = """
name = "bench_cracks_in_time"
[material]
E = 1.0
nu = 0.25
{cracks}
[load]
rate = 0.001
duration = 45.0
[criterion]
kind = "griffith"
gamma_s = 0.001
[stop]
max_half_length = 1.6
[dynamics]
mode = "dynamic"
density = 1.0
mobility = 10.0
outputs = 31
[output]
profile_points = 11
"""


def collinear_dynamics(counts=(1, 2, 4), repeats: int = 3) -> list[dict]:
    """The dynamic driver of several cracks (issue 27, one equation of motion per tip;
    propagate/drivers/collinear_dynamic.py): ``n`` equal LEFM cracks 20 apart under a ramped far
    field, each growing as one crack does, 31 outputs, warm medians; ``n = 1`` is a one-entry
    ``[[crack]]`` list, which the one-crack driver runs on its tip-state interpolants.  The time
    against one crack's and that ratio over ``n^2``: each evaluation of the equations of motion
    asks the static problem of all the cracks (a cache keeps the last configurations)."""
    from propagate.drivers.run import simulate
    from propagate.scene import parse_scene
    rows, base = [], None
    for n in counts:
        cracks = "".join(f"[[crack]]\ncentre = {20.0 * i}\na0 = 1.0\n" for i in range(n))
        scene = parse_scene(_DYNAMIC_CRACKS.format(cracks=cracks))
        hist = simulate(scene)
        t = _median_time(lambda sc=scene: simulate(sc), repeats)
        base = t if base is None else base
        rows.append({"cracks": n, "outputs": len(hist), "warm_s": t, "ratio": t / base, "over_n2": t / base / n**2})
    return rows


def dynamic_parts(repeats: int = 3, models: tuple = ("lefm", "constant")) -> list[dict]:
    """Load parts in time (docs/dynamics.md (D15)-(D16)): runs/residual_dynamic.toml (a held residual
    and a far field raised then unloaded), LEFM and with constant tension, against the far field
    alone with the same history (one pattern): warm medians, their ratio, and the static solves of
    each (the parts' tip-state interpolants, and the solves of their cross works C(a))."""
    import re

    from propagate.drivers.dynamic import DynamicSimulation
    from propagate.scene import load_scene, parse_scene
    base = load_scene(os.path.join(RUNS, "residual_dynamic.toml"))
    history = "\n".join(re.search(rf"^{k} = \[.*\]$", base.text, re.MULTILINE).group(0) for k in ("times", "values"))
    alone_text = re.sub(r"^\[\[load\.parts\]\].*?(?=^\[criterion\])", f"[load]\npattern = \"remote\"\n{history}\n\n",
                        base.text, flags=re.DOTALL | re.MULTILINE)
    rows = []
    for model in models:
        edit = {} if model == "lefm" else {"surface.model": "constant", "surface.gamma0": 0.05,
                                           "criterion.kind": "energy", "criterion.rho_Gc": 0.0}
        parts, alone = base, parse_scene(alone_text)
        if edit:
            parts, alone = parts.replace(edit), alone.replace(edit)

        def run(scene):
            sim = DynamicSimulation(scene)
            sim.run()
            works = getattr(sim.drive, "works", None)
            return sim, sum(it.points for it in sim.interps), works.solves if works is not None else 0
        _, solves, cross = run(parts)
        _, alone_solves, _ = run(alone)
        t_parts = _median_time(lambda sc=parts: run(sc), repeats)
        t_alone = _median_time(lambda sc=alone: run(sc), repeats)
        rows.append({"model": model, "parts_s": t_parts, "alone_s": t_alone, "ratio": t_parts / t_alone,
                     "tip_state_solves": solves, "cross_work_solves": cross, "alone_solves": alone_solves})
    return rows


def interpolated_growth(increments=(100, 1000, 10000)) -> list[dict]:
    """A quasi-static growth run (runs/nano_energy.toml, the constant model) with its tip states
    solved at every half-length (``numerics.tip_states = "direct"``) and interpolated in ``a``
    (``"interpolated"``, issue 29), for growth paths of about 100, 1,000 and 10,000 increments
    (``crack.da`` chosen so): static solves per run, run time, and the largest relative difference
    of the energy release rate between the two loops."""
    from propagate.drivers.run import simulate
    from propagate.physics.tipstates import StaticTips
    from propagate.scene import load_scene
    original = StaticTips.state
    calls = [0]

    def counted(self, a):
        calls[0] += 1
        return original(self, a)
    base = load_scene(os.path.join(RUNS, "nano_energy.toml"))
    rows = []
    for n in increments:
        da = (base.max_half_length - base.a0) / n
        out = {}
        for mode in ("direct", "interpolated"):
            scene = base.replace({"numerics.tip_states": mode, "crack.da": da, "stop.max_steps": 4 * n + 1000})
            calls[0] = 0
            with mock.patch.object(StaticTips, "state", counted):
                t = time.perf_counter()
                hist = simulate(scene)
                out[mode] = (time.perf_counter() - t, calls[0], hist)
        g_d, g_i = (out[m][2].steps["energy_release_rate"] for m in ("direct", "interpolated"))
        k = min(g_d.size, g_i.size)
        diff = float(np.max(np.abs(g_d[:k] - g_i[:k]) / np.maximum(np.abs(g_d[:k]), 1e-300)))
        rows.append({"increments": n, "steps": int(g_i.size), "direct_s": out["direct"][0],
                     "interpolated_s": out["interpolated"][0], "direct_solves": out["direct"][1],
                     "interpolated_solves": out["interpolated"][1], "largest_relative_difference": diff,
                     "same_length": bool(g_d.size == g_i.size)})
    return rows


def long_run_memory(rows=(1000, 10000, 100000)) -> list[dict]:
    """Resident memory of long runs written to a history file (issue 29, item 2), for both drivers:
    a quasi-static run (runs/nano_energy.toml on interpolated tip states, ``crack.da`` chosen for
    about 10^3, 10^4 and 10^5 rows) and a dynamic one (runs/nano_dynamic.toml with that many
    outputs), both with 21 profile points and the default flushes; the peak RSS sampled every 20 ms
    while the run writes (up to the read-back of the finished file, which holds every row by
    design), and the time."""
    out = []
    for mode, make in _long_scenes():
        _peak_rss(make(50))                                 # warm: the imports and compiled kernels first
        out += [{"mode": mode, **_peak_rss(make(n))} for n in rows]
    return out


def _long_scenes():
    """The two long runs of issue 29: a quasi-static one (runs/nano_energy.toml on interpolated tip
    states, ``crack.da`` for ``n`` rows) and a dynamic one (runs/nano_dynamic.toml with ``n``
    outputs), both with 21 profile points."""
    from propagate.scene import load_scene
    energy = load_scene(os.path.join(RUNS, "nano_energy.toml"))
    dynamic = load_scene(os.path.join(RUNS, "nano_dynamic.toml"))

    def quasi_static(n):
        return energy.replace({"numerics.tip_states": "interpolated", "crack.da": (energy.max_half_length - energy.a0) / n,
                               "stop.max_steps": 2 * n + 1000, "output.profile_points": 21})

    def in_time(n):
        return dynamic.replace({"dynamics.outputs": n, "output.profile_points": 21})
    return (("quasi-static", quasi_static), ("dynamic", in_time))


def history_write_scaling(rows: int = 20000, pairs: int = 3) -> list[dict]:
    """Issue 29, item 1: each long run of :func:`_long_scenes` to a history file, with
    ``--flush-steps 8`` and with the defaults, against the same run in memory: ``pairs`` alternating
    pairs (in memory, then to a file; each pair's ratio, so that the host's drift cancels), their
    median ratio and range; in the last file run the journal appends timed one by one (their mean
    in the first and the last quarter) and the folds into the HDF5 file counted and timed
    (propagate/files/journal.py).  Both paths are warmed first, so no timed run pays imports."""
    from propagate.drivers.run import simulate
    from propagate.files import journal, shadowfile
    out = []

    def timed(log, func):
        def wrapper(self, *args, **kw):
            t0 = time.perf_counter()
            result = func(self, *args, **kw)
            log.append(time.perf_counter() - t0)
            return result
        return wrapper
    for mode, make in _long_scenes():
        simulate(make(50))
        with tempfile.TemporaryDirectory() as tmp:
            simulate(make(50), out=os.path.join(tmp, "h.h5"))
        scene = make(rows)
        for flush in (8, None):
            run = scene.replace({"output.flush_steps": flush}) if flush else scene
            memory, wall, n = [], [], 0
            for _ in range(pairs):
                appends, folds = [], []
                t = time.perf_counter()
                n = len(simulate(scene))
                memory.append(time.perf_counter() - t)
                with tempfile.TemporaryDirectory() as tmp, \
                        mock.patch.object(journal.Journal, "append", timed(appends, journal.Journal.append)), \
                        mock.patch.object(shadowfile.ShadowedFile, "transaction",
                                          timed(folds, shadowfile.ShadowedFile.transaction)):
                    t = time.perf_counter()
                    simulate(run, out=os.path.join(tmp, "h.h5"))
                    wall.append(time.perf_counter() - t)
            ratios = [w / m for w, m in zip(wall, memory, strict=True)]
            q = max(len(appends) // 4, 1)
            out.append({"mode": mode, "rows": n, "flush_steps": flush or "default",
                        "in_memory_s": statistics.median(memory), "with_file_s": statistics.median(wall),
                        "ratio": statistics.median(ratios), "ratio_range": (min(ratios), max(ratios)),
                        "pairs": pairs, "appends": len(appends),
                        "first_quarter_ms": 1e3 * statistics.fmean(appends[:q]),
                        "last_quarter_ms": 1e3 * statistics.fmean(appends[-q:]),
                        "folds": len(folds), "folds_s": sum(folds)})
    return out


def history_read_probe(rows: tuple = (1000, 20000), repeats: int = 5) -> list[dict]:
    """The probe of a history of unknown origin (propagate/files/probe.py: its metadata walked in
    a forked child before this process reads it) against the read itself, for histories of
    ``rows`` rows of :func:`_long_scenes`' quasi-static run: medians, the verdict cleared before
    each probe and kept for each load."""
    from propagate.drivers.run import simulate
    from propagate.files import probe
    from propagate.files.history import load
    make = _long_scenes()[0][1]
    out = []
    with tempfile.TemporaryDirectory() as tmp:
        for n in rows:
            path = os.path.join(tmp, f"h{n}.h5")
            simulate(make(n), out=path)

            def probed(path=path):
                probe._VERDICTS.clear()
                probe.check_hdf5_survives(path)
            probed()
            t_probe = _median_time(probed, repeats)
            t_load = _median_time(lambda path=path: load(path), repeats)
            out.append({"rows": n, "probe_s": t_probe, "load_s": t_load, "ratio": t_probe / t_load})
    return out


def _peak_rss(scene) -> dict:
    """Run ``scene`` to a history file in a temporary folder, sampling the RSS every 20 ms until the
    run asks to read the finished file back."""
    import threading

    import psutil

    from propagate.drivers import run as run_module
    proc = psutil.Process()
    peak, running = [proc.memory_info().rss], [True]
    start_rss = peak[0]

    def watch():
        while running[0]:
            peak[0] = max(peak[0], proc.memory_info().rss)
            time.sleep(0.02)
    original = run_module.load

    def stop_then_load(path):
        running[0] = False
        return original(path)
    thread = threading.Thread(target=watch, daemon=True)
    thread.start()
    with tempfile.TemporaryDirectory() as tmp, mock.patch.object(run_module, "load", stop_then_load):
        t = time.perf_counter()
        hist = run_module.simulate(scene, out=os.path.join(tmp, "h.h5"))
        wall = time.perf_counter() - t
    running[0] = False
    thread.join()
    return {"rows": len(hist), "wall_s": wall, "peak_rss_mib": peak[0] / 2**20, "growth_mib": (peak[0] - start_rss) / 2**20}


def numba_gains(repeats: int = 5) -> list[dict]:
    """What numba buys, warm (compiled on a first call), as medians in this run: the body-force
    kernel of a Lennard-Jones potential at the 800 points its interpolant needs, against the same
    quadrature vectorised in numpy; and the Hager condition estimate of a K = 32 system against
    the same algorithm calling LAPACK ``getrs`` from Python (the previous implementation)."""
    from quasistatic.numerics.linalg import FactoredSystem, hager_lapack
    from quasistatic.potentials import (
        crack_line_kernel,
        crack_line_kernel_reference,
        make_potential,
    )
    lj = make_potential({"kind": "lennard-jones", "epsilon": 1.654e-3, "sigma": 0.3405, "density": 26.70})
    s = np.linspace(0.0, 10.0, 800)
    crack_line_kernel(lj, 0.254, s)
    t_nb = _median_time(lambda: crack_line_kernel(lj, 0.254, s), repeats)
    t_np = _median_time(lambda: crack_line_kernel_reference(lj, 0.254, s), repeats)
    rng = np.random.default_rng(2)
    sys_ = FactoredSystem(rng.standard_normal((32, 32)))
    sys_.inverse_norm1()

    def python_hager():
        return hager_lapack(sys_.lu, sys_.piv)

    t_h_nb = _median_time(lambda: [sys_.inverse_norm1() for _ in range(200)], repeats) / 200
    t_h_py = _median_time(lambda: [python_hager() for _ in range(200)], repeats) / 200
    return [{"what": "body-force kernel (Lennard-Jones, 800 points)", "numba_s": t_nb, "numpy_s": t_np,
             "gain": t_np / t_nb},
            {"what": "Hager condition estimate, K = 32", "numba_s": t_h_nb, "numpy_s": t_h_py,
             "gain": t_h_py / t_h_nb}]


def run_costs() -> dict:
    # the short, sensitive timings first: the sweep's cluster and the busy-core spinner of the
    # BLAS rows leave the machine noisier for a while after them
    solve_rows, small = solve_overhead(), small_surface()
    return {"solve_overhead": solve_rows, "small_surface": small, "face_loads": face_load_solves(),
            "field": field_grid(), "series_ahead": series_stress_ahead(), "collinear": collinear_solves(),
            "collinear_face_loads": collinear_face_loads(), "collinear_wedged": collinear_wedged(), "collinear_dynamics": collinear_dynamics(), "dynamic_parts": dynamic_parts(), "interpolated_growth": interpolated_growth(), "memory": long_run_memory(), "write_scaling": history_write_scaling(), "read_probe": history_read_probe(),
            "numba": numba_gains(),
            "history_writes": history_writes(), "sweep": sweep_scaling(), "blas": blas_threads(),
            "cli": cli_solve_wall()}


def markdown(c: dict) -> str:
    h, s, cli = c["history_writes"], c["sweep"], c["cli"]
    lines = ["", "Costs around the solver (ratios within this run):", "",
             "| what | measured |", "|---|---|",
             (f"| growth run (runs/nano_ccts.toml, {h['steps']} steps) with its history file / in memory | "
              f"{h['ratio']:.2f}x ({h['with_file_s']:.2f} s / {h['in_memory_s']:.2f} s); file "
              f"{h['size_ratio']:.2f}x a repacked copy |"),
             (f"| sweep of {s['points']} solves: 1 worker / bare in-process loop, end to end / evaluation only | "
              f"{s['one_worker_over_bare']:.2f}x / {s['one_worker_evaluate_over_bare']:.2f}x |"),
             (f"| sweep: 2 workers speed-up over 1, end to end / evaluation only (submit to last store; the "
              f"cluster and worker start-up, {s['workers_2_startup_s']:.1f} s, excluded); median of "
              f"{s['repeats']} alternating pairs (range) | {s['two_workers_speedup']:.2f}x "
              f"({s['two_workers_speedup_range'][0]:.2f}-{s['two_workers_speedup_range'][1]:.2f}) / "
              f"{s['two_workers_evaluate_speedup']:.2f}x ({s['two_workers_evaluate_speedup_range'][0]:.2f}-"
              f"{s['two_workers_evaluate_speedup_range'][1]:.2f}) |")]
    if "estimate_over_actual" in s:
        lines.append(f"| the sweep's printed time estimate / its wall time, {s['points']} solves on 2 workers "
                     f"(issue 29: within 2x) | {s['estimate_over_actual']:.2f} |")
    if "long" in s and "estimate_over_actual" in s["long"]:
        e = s["long"]["estimate_over_actual"]
        lines.append(f"| the same for runs/admissibility.toml ({s['long']['points']} solves), 1 / 2 workers | "
                     f"{e[1]:.2f} / {e[2]:.2f} |")
    if "long" in s:
        g = s["long"]
        lines.append(f"| sweep of {g['points']} solves (runs/admissibility.toml, {g['workers_1_s']:.0f} s on 1 worker): "
                     f"2 workers over 1, end to end / evaluation only, one pair | {g['speedup']:.2f}x / "
                     f"{g['evaluate_speedup']:.2f}x |")
    for r in c["solve_overhead"]:
        lines.append(f"| `solve` at K = {r['K']} / its LAPACK factorisations (K, K/2, K/4) | {r['ratio']:.1f}x "
                     f"({r['solve_ms']:.3f} ms / {r['lapack_floor_ms']:.3f} ms) |")
    lines.append(f"| `propagate solve --json`, new process | {cli['solve_json_s']:.2f} s (of which "
                 f"`import quasistatic.solve` {cli['import_quasistatic_s']:.2f} s) |")
    for r in c["blas"]:
        lines.append(f"| LU at K = {r['K']}, other core {r['load']}: 2 BLAS threads / 1 (the solver pins 1: "
                     f"quasistatic.numerics.blas) | {r['two_over_one']:.2f}x |")
    for r in c["small_surface"]:
        lines.append(f"| {r['model']}, {r['parameter']} = {r['value']:g}, tol {r['tol']:g} | "
                     f"{'met' if r['met'] else 'NOT met'} (estimate {r['relative_estimate']:.1e}), "
                     f"method {r['method']} at resolution {r['resolution']}, cold {1e3 * r['cold_s']:.0f} ms, "
                     f"warm {1e3 * r['warm_s']:.1f} ms |")
    for r in c.get("face_loads", []):
        errs = ", ".join(f"{e:.0e}" for e in r["errors"])
        lines.append(f"| {r.get('model', 'constant')} model under {r['load']}, tol {r['tol']:g}: time / the far field's | "
                     f"{r['ratio']:.1f}x ({1e3 * r['warm_s']:.1f} ms, {r.get('resolution', 'degree')} {r['degree']}, "
                     f"{r['unknowns']} unknowns; error at {r.get('at', 'p = 8, 12, 16, 20')}: {errs}; "
                     f"estimate {r['estimate']:.0e}) |")
    for r in c.get("field", []):
        lines.append(f"| `Solution.field` on a {r['n']} x {r['n']} grid, {r['model']} (target 0.5 s) | "
                     f"{r['warm_s']:.2f} s warm ({r['with_estimate_s']:.2f} s with the error estimate); per point "
                     f"{r['per_point_ratio']:.2f}x that of a grid a quarter the size |")
    for r in c.get("series_ahead", []):
        lines.append(f"| stress ahead of the enriched series, K = {r['terms']}, {r['points']} points: exact (F9) / the "
                     f"angle quadrature it replaced / the solve | {1e3 * r['exact_s']:.2f} / {1e3 * r['quadrature_s']:.2f}"
                     f" / {1e3 * r['solve_s']:.2f} ms ({r['exact_s'] / r['quadrature_s']:.2f}x the quadrature); "
                     f"sigma22 differs by {r['difference']:.1e} (the quadrature's error) |")
    for r in c.get("collinear", []):
        what = ("a periodic row (period 3)" if r["cracks"] == "row" else
                f"{r['cracks']} crack{'s' if r['cracks'] != 1 else ''} on one line")
        tail = "" if r["cracks"] == "row" else f", {r['over_n2']:.2f} n^2 (target <= about 1)"
        lines.append(f"| {r['model']}, {what}, tol {r['tol']:g}: time / one crack's by the same method | "
                     f"{r['ratio']:.1f}x{tail}; {r['over_solve']:.1f}x the symmetric single-crack `solve` "
                     f"({1e3 * r['warm_s']:.1f} ms, resolution {r['resolution']}) |")
    for r in c.get("collinear_face_loads", []):
        lines.append(f"| {r['model']}, two cracks under {r['load']}, tol {r['tol']:g}: time / the far field's | "
                     f"{r['ratio']:.1f}x ({1e3 * r['warm_s']:.1f} ms, resolution {r['resolution']}; G's error "
                     f"{r['error']:.0e} against a fine solve, estimate {r['estimate']:.0e}) |")
    for r in c.get("collinear_wedged", []):
        lines.append(f"| {r['model']}, {r['cracks']} wedged crack{'s' if r['cracks'] != 1 else ''} on one line, tol "
                     f"{r['tol']:g}: time / one wedged crack's by the same method | {r['ratio']:.1f}x, {r['over_n2']:.2f} "
                     f"n^2 (target <= about 1); {r['over_far_field']:.1f}x the far field's on the same cracks "
                     f"({1e3 * r['warm_s']:.1f} ms, resolution {r['resolution']}) |")
    for r in c.get("interpolated_growth", []):
        lines.append(f"| quasi-static run of {r['steps']} steps (runs/nano_energy.toml, {r['increments']} increments): "
                     f"tip states interpolated in a / solved at every a | {r['interpolated_s']:.2f} s / "
                     f"{r['direct_s']:.2f} s, {r['interpolated_solves']} / {r['direct_solves']} static solves; "
                     f"G differs by at most {r['largest_relative_difference']:.1e} relative |")
    for r in c.get("collinear_dynamics", []):
        lines.append(f"| dynamic run of {r['cracks']} LEFM crack(s) 20 apart, {r['outputs']} outputs: time / one crack's | "
                     f"{r['ratio']:.1f}x ({r['warm_s']:.2f} s; {r['over_n2']:.2f}x n^2) |")
    for r in c.get("dynamic_parts", []):
        lines.append(f"| dynamic run under two load parts (runs/residual_dynamic.toml, {r['model']}): time / the far "
                     f"field alone with the same history | {r['ratio']:.1f}x ({r['parts_s']:.2f} s / {r['alone_s']:.2f} s); "
                     f"static solves {r['tip_state_solves']} (tip states) + {r['cross_work_solves']} (cross works) / "
                     f"{r['alone_solves']} |")
    for r in c.get("write_scaling", []):
        lo, hi = r.get("ratio_range", (r["ratio"], r["ratio"]))
        lines.append(f"| {r['mode']} run of {r['rows']} rows, flush_steps {r['flush_steps']}: time to a history file / "
                     f"in memory (target 1.2x), median of {r.get('pairs', 1)} alternating pairs (range) | "
                     f"{r['ratio']:.2f}x ({lo:.2f}-{hi:.2f}; {r['with_file_s']:.2f} s / {r['in_memory_s']:.2f} s); "
                     f"{r['appends']} journal appends of {r['first_quarter_ms']:.3f} ms in the first quarter, "
                     f"{r['last_quarter_ms']:.3f} ms in the last; {r['folds']} folds into the file, {r['folds_s']:.2f} s |")
    for r in c.get("read_probe", []):
        lines.append(f"| reading a history of {r['rows']} rows: the damaged-file probe (a forked child walks its "
                     f"metadata) / the read | {r['ratio']:.2f}x ({1e3 * r['probe_s']:.0f} ms / "
                     f"{1e3 * r['load_s']:.0f} ms); once per process and file version, none for a file the "
                     "process wrote |")
    for r in c.get("memory", []):
        lines.append(f"| {r.get('mode', 'quasi-static')} run of {r['rows']} rows to a history file: peak RSS while it writes | "
                     f"{r['peak_rss_mib']:.0f} MiB (+{r['growth_mib']:.0f} MiB over the start), {r['wall_s']:.1f} s |")
    for r in c.get("numba", []):
        lines.append(f"| numba: {r['what']}, compiled / Python+numpy | {r['gain']:.1f}x faster "
                     f"({1e3 * r['numba_s']:.3f} ms / {1e3 * r['numpy_s']:.3f} ms) |")
    return "\n".join(lines) + "\n"
