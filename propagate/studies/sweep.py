"""Parameter sweeps on Dask: many static solves or growth runs, one HDF5 result file.

A sweep file (TOML) names what each point is and what varies::

    kind = "solve"                 # "solve": a static problem; "growth": a scene
    combine = "product"            # "product" (grid) or "zip" (equal-length lists)
    batch = 50                     # at most this many points per Dask task (optional; the last are smaller)
    flush_seconds = 1.0            # finished points are written together at most this often
    [base]                         # solve: the keyword arguments of quasistatic.solve
    model = "curvature"            # growth: scene = "nano_ccts.toml" (relative to the sweep file)
    nu = 0.33
    sigma = 0.02
    tol = 1e-6
    [vary]                         # solve: solve() keywords; growth: dotted scene keys "surface.gamma0"
    gamma0 = { log = [0.001, 10.0, 50] }       # log range: start, stop, count
    gamma1 = { linear = [0.1, 2.0, 20] }       # linear range: start, stop, count
    formulation = ["consistent", "printed"]    # explicit list

Each point is solved on Dask (``dask.distributed``): a ``LocalCluster`` on this
machine's cores by default, or an existing scheduler (``--scheduler
tcp://host:port``), unchanged, in tasks of ``batch`` consecutive points, smaller toward the end
(:func:`guided_batches`).  Results are written by this process only, the finished tasks together
every ``flush_seconds``, as :class:`~propagate.files.shadowfile.ShadowedFile` transactions:

* root attributes ``format = "propagate-sweep"``, ``format_version``, ``sweep`` (text), ``kind``;
* ``/inputs/<name>``: the varied values per point;
* ``/outputs/<name>``: one value per point (NaN until done), ``/outputs/done``,
  ``/outputs/error`` (the message of a failed point, empty otherwise), and a text
  column: ``/outputs/warnings`` (solves) or ``/outputs/events`` (growth runs);
* ``/runs/<index>`` (growth): each point's history (``steps/*`` and ``events``).

A failed point records its error and the sweep goes on; an interrupted sweep
resumes (``--resume``) and skips the points already stored.
"""

from __future__ import annotations

import functools
import itertools
import json
import logging
import math
import os
import time
import tomllib
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from ..scene import Scene

FORMAT = "propagate-sweep"
FORMAT_VERSION = 2   # 2: tip_energy_flux of the model's own near-tip field, energy_release_rate

SOLVE_OUTPUTS = ("tip_slope", "tip_curvature", "tip_stress", "b0", "stress_intensity", "tip_energy_flux",
                 "energy_release_rate", "min_opening", "admissible", "near_singular", "condition_number", "error_estimate",
                 "resolution")
GROWTH_OUTPUTS = ("initiation_load", "instability_load", "final_half_length", "dissipation_total",
                  "max_tip_energy_flux", "stopped_by_admissibility", "steps")
#: the per-point text column of each kind of sweep
TEXT_OUTPUT = {"solve": "warnings", "growth": "events"}
#: (long_name, units) of every dataset of a sweep file (issue 30).  Solve sweeps are scaled (2.7):
#: lengths by a, stresses by E; growth sweeps are in the base scene's units (load: stress, ...)
DESCRIPTIONS = {
    "model": ("surface model", ""), "formulation": ("shear face condition (curvature model)", ""),
    "method": ("static method", ""), "nu": ("Poisson's ratio", "1"), "sigma": ("far-field tension sigma / E", "1"),
    "gamma0": ("surface tension gamma0 / (E a)", "1"), "gamma1": ("curvature coefficient gamma1 / (E a^2)", "1"),
    "tol": ("relative tolerance", "1"), "terms": ("series resolution", "1"), "nodes": ("spline resolution", "1"),
    "tip_slope": ("tip slope u2,1(a)", "1"), "tip_curvature": ("tip curvature a u2,11(a)", "1"),
    "tip_stress": ("face-side tip stress (6.5) / E", "1"), "b0": ("coefficient b0 of a^2 u2,111 ~ b0 (1 - x)^-1/2", "1"),
    "stress_intensity": ("K_I / (E sqrt(a))", "1"), "tip_energy_flux": ("energy flux into one tip / (E a)", "1"),
    "energy_release_rate": ("compliance G per tip / (E a) (E1)", "1"),
    "min_opening": ("smallest opening u2 / a", "1"), "admissible": ("the faces do not interpenetrate", "1"),
    "near_singular": ("the operator is near-singular (Theorem 2)", "1"), "condition_number": ("condition number", "1"),
    "error_estimate": ("error estimate of the primary tip quantity (absolute)", "1"),
    "resolution": ("resolution chosen", "1"),
    "initiation_load": ("load at initiation", "stress"), "instability_load": ("load at the first unstable growth", "stress"),
    "final_half_length": ("half-length at the end of the run", "length"),
    "dissipation_total": ("dissipation per tip, running total", "energy/thickness"),
    "max_tip_energy_flux": ("largest energy flux into a tip", "energy/area"),
    "stopped_by_admissibility": ("the run was stopped by an admissibility event", "1"), "steps": ("steps", "1"),
    "warnings": ("the solve's warnings", ""), "events": ("the run's events", ""),
    "done": ("the point was evaluated", "1"), "error": ("why the point failed (empty: it did not)", ""),
}


def describe(name: str) -> tuple[str, str]:
    """``(long_name, units)`` of a sweep dataset; a growth sweep's scene key is its own name."""
    return DESCRIPTIONS.get(name, (name, ""))
MAX_POINTS = 100_000     #: points a sweep may have unless --max-points raises it
FLUSH_SECONDS = 1.0      #: finished batches are written together at most this often
SOLVE_KEYS = ("model", "nu", "sigma", "gamma0", "gamma1", "formulation", "method", "nodes", "terms", "tol")


class SweepError(ValueError):
    """A sweep file that cannot run; the message names the key."""


def _values(name: str, spec) -> list:
    if isinstance(spec, list):
        if not spec:
            raise SweepError(f"vary.{name} must not be empty")
        for i, v in enumerate(spec):
            if isinstance(v, bool) or not isinstance(v, (int, float, str)):
                raise SweepError(f"vary.{name}[{i}] must be a number or a string, got {type(v).__name__} {v!r}")
            if isinstance(v, float) and not math.isfinite(v):
                raise SweepError(f"vary.{name}[{i}] must be finite, got {v!r}")
        if len({type(v) is str for v in spec}) > 1:
            raise SweepError(f"vary.{name} mixes numbers and strings; give one kind")
        return spec
    if isinstance(spec, dict) and len(spec) == 1:
        (kind, args), = spec.items()
        if kind not in ("log", "linear"):
            raise SweepError(f"vary.{name}: use a list, {{ linear = [start, stop, count] }} or "
                             f"{{ log = [start, stop, count] }}; got {kind!r}")
        if (not isinstance(args, list) or len(args) != 3
                or not all(isinstance(a, (int, float)) and not isinstance(a, bool) for a in args)
                or not isinstance(args[2], int) or not all(math.isfinite(a) for a in args)):
            raise SweepError(f"vary.{name}.{kind} must be [start, stop, count] with a whole count")
        start, stop, count = args
        if not 1 <= count <= 100000:
            raise SweepError(f"vary.{name}.{kind}: count must be in 1..100000, got {count}")
        if kind == "log":
            if start <= 0 or stop <= 0:
                raise SweepError(f"vary.{name}.log needs start, stop > 0")
            return list(np.geomspace(start, stop, count))
        return list(np.linspace(start, stop, count))
    raise SweepError(f"vary.{name}: use a list, {{ linear = [start, stop, count] }} or "
                     "{ log = [start, stop, count] }")


class Sweep:
    """A validated sweep: its points and how to evaluate one."""

    def __init__(self, text: str, source: str = "sweep", base_dir: str = ".", max_points: int = MAX_POINTS):
        try:
            raw = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise SweepError(f"{source}: not valid TOML: {exc}") from None
        unknown = set(raw) - {"kind", "combine", "batch", "base", "vary", "name", "flush_seconds"}
        if unknown:
            raise SweepError(f"unknown key {min(unknown)!r} (allowed: kind, combine, batch, flush_seconds, "
                             "name, base, vary)")
        self.flush_seconds = raw.get("flush_seconds", FLUSH_SECONDS)
        if (isinstance(self.flush_seconds, bool) or not isinstance(self.flush_seconds, (int, float))
                or not (math.isfinite(self.flush_seconds) and 0 < self.flush_seconds <= 3600)):
            raise SweepError(f"flush_seconds must be a number of seconds in (0, 3600], got {self.flush_seconds!r}")
        self.text, self.kind = text, raw.get("kind")
        if self.kind not in ("solve", "growth"):
            raise SweepError(f"kind must be 'solve' or 'growth', got {self.kind!r}")
        self.combine = raw.get("combine", "product")
        if self.combine not in ("product", "zip"):
            raise SweepError(f"combine must be 'product' or 'zip', got {self.combine!r}")
        self.batch = raw.get("batch", 25)
        if isinstance(self.batch, bool) or not isinstance(self.batch, int) or not 1 <= self.batch <= 10000:
            raise SweepError(f"batch must be an integer in 1..10000, got {self.batch!r}")
        base, vary = raw.get("base"), raw.get("vary")
        if not isinstance(base, dict):
            raise SweepError("missing table [base]")
        if not isinstance(vary, dict) or not vary:
            raise SweepError("missing table [vary] (what the sweep varies)")
        self.base = dict(base)
        self.names = list(vary)
        lists = [_values(k, v) for k, v in vary.items()]
        if self.combine == "zip" and len({len(v) for v in lists}) != 1:
            raise SweepError("combine = 'zip' needs every vary list to have the same length")
        count = math.prod(len(v) for v in lists) if self.combine == "product" else len(lists[0])
        if count > max_points:
            raise SweepError(f"the sweep has {count} points, more than the limit {max_points} (raise it with "
                             "--max-points if you mean it)")
        if self.combine == "zip":
            self.points = [dict(zip(self.names, vals, strict=True)) for vals in zip(*lists, strict=True)]
        else:
            self.points = [dict(zip(self.names, vals, strict=True)) for vals in itertools.product(*lists)]
        if self.kind == "solve":
            for k in list(self.base) + self.names:
                if k not in SOLVE_KEYS:
                    raise SweepError(f"{k!r} is not a parameter of quasistatic.solve "
                                     f"(allowed: {', '.join(SOLVE_KEYS)})")
            if "model" not in self.base and "model" not in self.names:
                raise SweepError("missing key base.model")
            self.outputs = SOLVE_OUTPUTS
            # every point is checked by solve()'s own rules before anything runs
            from quasistatic.solve import check_arguments
            for i, p in enumerate(self.points):
                kw = {**self.base, **p}
                model = kw.pop("model")
                try:
                    check_arguments(model, **kw)
                except (ValueError, TypeError, ArithmeticError) as exc:
                    raise SweepError(f"point {i} {p}: {exc}") from None
        else:
            scene = self.base.get("scene")
            if not isinstance(scene, str) or set(self.base) - {"scene"}:
                raise SweepError("a growth sweep's [base] holds only scene = \"FILE.toml\"")
            path = scene if os.path.isabs(scene) else os.path.join(base_dir, scene)
            from ..scene import SceneError, parse_scene, read_text
            try:
                self.scene_text = read_text(path)
                parse_scene(self.scene_text, source=path)
            except SceneError as exc:
                raise SweepError(f"base.scene: {exc}") from None
            for k in self.names:
                if k.count(".") != 1:
                    raise SweepError(f"vary.{k}: growth sweeps vary dotted scene keys like 'surface.gamma0'")
            self.outputs = GROWTH_OUTPUTS
            # every point must be a valid scene before anything runs
            for p in self.points:
                try:
                    point_scene(self.scene_text, p)
                except SweepError:
                    raise
                except Exception as exc:                       # noqa: BLE001 - reported with the key
                    raise SweepError(f"point {p}: {exc}") from None


def point_scene(text: str, point: dict) -> Scene:
    """The scene of one growth point: the base scene with the dotted keys replaced (validated)."""
    from ..scene import SceneError, parse_scene
    try:
        return parse_scene(text, source="sweep scene").replace(dict(point))
    except SceneError as exc:
        raise SweepError(f"point {point}: {exc}") from None


def evaluate_solve(base: dict, point: dict) -> dict:
    """One static point: its outputs and its warnings as text (the Python warnings are the same)."""
    import warnings

    from quasistatic import SolutionWarning, solve
    kw = {**base, **{k: (v.item() if isinstance(v, np.generic) else v) for k, v in point.items()}}
    model = kw.pop("model")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SolutionWarning)
        sol = solve(model, **kw)
    out = {k: getattr(sol, k) for k in SOLVE_OUTPUTS if k not in ("min_opening", "admissible")}
    out["min_opening"] = sol.min_opening
    out["admissible"] = sol.admissible
    text = "; ".join(sol.warnings)
    return {"outputs": {k: float(v) for k, v in out.items()}, "text": text}


def evaluate_growth(scene_text: str, point: dict) -> dict:
    from ..drivers.run import simulate
    scene = point_scene(scene_text, point)
    hist = simulate(scene)
    s = hist.summary()
    out = {k: (float("nan") if s.get(k) is None else float(s[k])) for k in GROWTH_OUTPUTS}
    events = [e.as_dict() for e in hist.events]
    text = "; ".join(f"{e['kind']} (a = {e['half_length']:.6g}, load = {e['load']:.6g})" for e in events)
    return {"outputs": out, "steps": hist.steps, "events": events, "text": text, "scene": scene.text}


def warm_worker() -> None:
    """A worker's start-up before the first batch: its imports, the BLAS pin and the first dispatch
    of every numba kernel a solve may call (the LU kernels, the equilibration, the hp methods'
    Legendre functions; about 1 s together), so that they are paid while the cluster starts and not
    by the first batch that needs them, which would then finish late and leave the other workers
    idle at the end."""
    from quasistatic.numerics.blas import pin_blas_threads
    pin_blas_threads()
    from quasistatic import solve
    solve("curvature", nu=0.3, sigma=0.01, gamma0=0.1, gamma1=1.0, terms=4, method="galerkin")
    solve("constant", nu=0.3, sigma=0.01, gamma0=1e-3, terms=4, method="hp")


@functools.cache
def code_digest() -> str:
    """A digest of the sources that compute a point (``quasistatic``, ``propagate``) and of the numpy
    version: a worker with another digest could store other numbers for the same point."""
    from pathlib import Path

    from quasistatic.numerics.partscache import source_digest, tree_digest
    return tree_digest(Path(__file__).resolve().parent.parent, source_digest())


def _start_workers(client, timeout: float) -> None:
    """Wait for a worker and warm every one (:func:`warm_worker`), and every one that joins later
    (:class:`~propagate.studies.latejoin.WarmOnJoin`); a worker that does not come, fails as it
    starts, or runs other sources (:func:`code_digest`) is :class:`SweepError`: nothing is
    evaluated, and the sweep says so."""
    try:
        client.wait_for_workers(1, timeout=timeout)
    except TimeoutError:
        raise SweepError(f"no worker started within {timeout:g} s; nothing was evaluated") from None
    here = code_digest()
    for address, there in client.run(code_digest).items():
        if there != here:
            raise SweepError(f"the worker at {address} runs other sources than this process (digest {there}, "
                             f"here {here}): every host needs the same nanofracture and numpy; nothing was "
                             "evaluated")
    failures = [why for why in client.run(_failure_of, warm_worker).values() if why]
    if failures:
        n = len(failures)
        raise SweepError(f"{n} worker{'s' if n > 1 else ''} failed as {'they' if n > 1 else 'it'} started "
                         f"({failures[0]}); nothing was evaluated")
    from .latejoin import WarmOnJoin
    client.register_plugin(WarmOnJoin(warm_worker))     # and every worker that joins later


def _failure_of(start) -> str | None:
    """Run ``start()`` on a worker: what it raised, as text, or None (returned, not raised, so
    that the worker does not also log it as a failed run)."""
    try:
        start()
    except Exception as exc:  # noqa: BLE001 - whatever a worker raised, named in the message
        return f"{type(exc).__name__}: {exc}"
    return None


def guided_batches(todo: list, size: int, workers: int) -> list[list]:
    """Consecutive runs of ``todo`` as Dask tasks: ``size`` points each (the sweep's ``batch``) until
    the points left, divided over twice the workers, are fewer; then that share (guided
    self-scheduling, at least 1 point).  The last tasks are small, so the workers finish within
    a small batch of each other instead of one idling while another runs a whole one (the points
    of a grid often cost more toward its end: 20x from the first batch to the last in
    ``propagate bench``'s sweep)."""
    out, j, n = [], 0, len(todo)
    share = 2 * max(1, workers)
    while j < n:
        step = min(size, max(1, math.ceil((n - j) / share)))
        out.append(todo[j:j + step])
        j += step
    return out


def evaluate_batch(sweep_kind: str, payload, batch: list, digest: str | None = None) -> list:
    """Evaluate a batch of points on a worker (BLAS pinned there too, :mod:`quasistatic.numerics.blas`).

    ``digest``: the client's :func:`code_digest`; a worker whose sources differ (one that joined a
    cluster after the sweep's start check) raises :class:`SweepError` and evaluates nothing."""
    if digest is not None and code_digest() != digest:
        raise SweepError(f"a worker that joined during the sweep runs other sources (digest {code_digest()}, "
                         f"the sweep's {digest}): every host needs the same nanofracture and numpy; the "
                         "finished points are stored (continue with --resume)")
    from quasistatic.numerics.blas import pin_blas_threads
    pin_blas_threads()
    return _evaluate(sweep_kind, payload, batch)


def _evaluate(sweep_kind: str, payload, batch: list) -> list:
    """Evaluate ``[(index, point), ...]``; a failing point returns its error, the rest go on."""
    results = []
    for index, point in batch:
        try:
            if sweep_kind == "solve":
                results.append((index, evaluate_solve(payload, point), ""))
            else:
                results.append((index, evaluate_growth(payload, point), ""))
        except Exception as exc:                               # noqa: BLE001 - recorded per point
            results.append((index, None, f"{type(exc).__name__}: {exc}"))
    return results


# ------------------------------------------------------------------- results file
def _build(f, sweep: Sweep) -> None:
    import datetime

    import h5py

    from ..files.history import provenance
    f.attrs.update(format=FORMAT, format_version=FORMAT_VERSION, sweep=sweep.text, kind=sweep.kind,
                   varied=json.dumps(sweep.names),
                   created=datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"), **provenance())
    f.attrs["Conventions"] = "CF-1.8"
    n = len(sweep.points)
    # one dimension for every dataset of both groups: xarray (h5netcdf) opens the inputs and the
    # outputs on the same `point`, not on two phony dimensions
    point = f.create_dataset("point", data=np.arange(n, dtype="i8"))
    point.make_scale("point")
    point.attrs["long_name"] = "sweep point (row of the grid)"

    def made(ds, name):
        ds.dims[0].attach_scale(point)
        long_name, units = describe(name)
        ds.attrs["long_name"] = long_name
        if units:
            ds.attrs["units"] = units
    g = f.create_group("inputs")
    for name in sweep.names:
        vals = [p[name] for p in sweep.points]
        if all(isinstance(v, str) for v in vals):
            made(g.create_dataset(name, data=np.array(vals, dtype=object), dtype=h5py.string_dtype()), name)
        else:
            made(g.create_dataset(name, data=np.array(vals, dtype=float)), name)
    o = f.create_group("outputs")
    for name in sweep.outputs:
        made(o.create_dataset(name, data=np.full(n, np.nan)), name)
    made(o.create_dataset(TEXT_OUTPUT[sweep.kind], data=np.array([""] * n, dtype=object),
                          dtype=h5py.string_dtype()), TEXT_OUTPUT[sweep.kind])
    made(o.create_dataset("done", data=np.zeros(n, dtype="i1")), "done")
    made(o.create_dataset("error", data=np.array([""] * n, dtype=object), dtype=h5py.string_dtype()), "error")
    f.create_group("runs")


def _storer(sweep: Sweep, rows: list):
    """The transaction that stores finished points ``(index, result, error)``: for each output
    dataset one write of the slab spanning their indices (read first only where the rows leave gaps
    in it, as batches finishing out of order do), and each growth point's history as its own
    group.  The rows are tabulated here, once; the change returned is applied twice (to the shadow
    and to the file, :class:`~propagate.files.shadowfile.ShadowedFile`) and only writes."""
    import h5py
    rows = sorted(rows, key=lambda r: r[0])
    idx = np.array([r[0] for r in rows])
    lo, hi = int(idx[0]), int(idx[-1]) + 1
    ok = [r for r in rows if r[1] is not None]
    at = np.array([i for i, _, _ in ok], dtype=int) - lo
    table = np.array([[r["outputs"][name] for name in sweep.outputs] for _, r, _ in ok],
                     dtype=float).reshape(len(ok), len(sweep.outputs))
    texts = np.array([r["text"] for _, r, _ in ok], dtype=object)
    errors = np.array([e for _, _, e in rows], dtype=object)
    every = idx - lo

    def put(o, name, values, where, kind=float):
        """One slab write of ``values`` at the slab positions ``where`` (read first if they leave gaps)."""
        ds = o[name]
        slab = np.empty(hi - lo, dtype=kind) if len(where) == hi - lo else ds[lo:hi].astype(kind)
        slab[where] = values
        ds[lo:hi] = slab

    def change(f) -> None:
        o = f["outputs"]
        for k, name in enumerate(sweep.outputs):
            put(o, name, table[:, k], at)
        put(o, TEXT_OUTPUT[sweep.kind], texts, at, object)
        put(o, "error", errors, every, object)
        put(o, "done", 1, every, "i1")
        if sweep.kind == "growth":
            dt = np.dtype([("step", "i8"), ("kind", h5py.string_dtype()), ("half_length", "f8"),
                           ("load", "f8"), ("message", h5py.string_dtype())])
            for index, result, _ in ok:
                g = f["runs"].create_group(str(index))
                g.attrs["scene"] = result["scene"]             # the point's own validated scene
                for k, v in result["steps"].items():
                    g.create_dataset(f"steps/{k}", data=v)
                g.create_dataset("events", data=np.array(
                    [(e["step"], e["kind"], e["half_length"], e["load"], e["message"])
                     for e in result["events"]], dtype=dt))
    return change, _room(hi - lo, len(sweep.outputs), texts, errors, ok)


def _store(file, sweep: Sweep, rows: list) -> None:
    """One transaction that stores finished points, reserving the room it may take."""
    change, room = _storer(sweep, rows)
    file.transaction(change, reserve=room)


def _room(span: int, outputs: int, texts, errors, ok) -> int:
    """What a store of these points may add to the file, in bytes: the raw slabs and texts, and
    each growth point's arrays, three times over (chunk allocation, metadata), plus 256 KiB."""
    raw = 8 * span * (outputs + 3) + sum(len(str(t)) + len(str(e)) for t, e in zip(texts, errors, strict=False))
    for _, result, _ in ok:
        raw += sum(np.asarray(v).nbytes for v in result.get("steps", {}).values())
        raw += sum(len(e["message"]) + 64 for e in result.get("events", ()))
    return 3 * raw + 2**18


def load_results(path: str) -> dict:
    """Read a sweep file: ``{"inputs": {...}, "outputs": {...}, "done", "error", "kind", "sweep"}``."""
    if not os.path.exists(path):
        raise SweepError(f"sweep results not found: {path}")

    def read(f):
        fmt = f.attrs.get("format")
        if fmt != FORMAT:
            raise SweepError(f"{path}: not a propagate sweep (format = {fmt!r})")
        if int(f.attrs.get("format_version", -1)) > FORMAT_VERSION:
            raise SweepError(f"{path}: sweep format_version is newer than this program reads")
        size = os.path.getsize(path)
        problem = unsafe_object(f, size, DECLARED_PER_BYTE * size + DECLARED_SLACK)
        if problem is not None:
            raise SweepError(f"{path}: not a sweep results file this program wrote ({problem}); nothing was changed")
        inputs = {}
        order = json.loads(f.attrs.get("varied", "[]")) or sorted(f["inputs"])
        for k in order:
            v = f["inputs"][k][...]
            inputs[k] = np.array([x.decode() if isinstance(x, bytes) else x for x in v]) \
                if v.dtype == object else v
        outputs = {}
        for k, d in f["outputs"].items():
            if k in ("done", "error"):
                continue
            v = d[...]
            outputs[k] = [e.decode() if isinstance(e, bytes) else e for e in v] if v.dtype == object else v
        done = f["outputs/done"][...].astype(bool)
        error = [e.decode() if isinstance(e, bytes) else e for e in f["outputs/error"][...]]
        runs = sorted(int(k) for k in f["runs"])
        return {"inputs": inputs, "outputs": outputs, "done": done, "error": error,
                "kind": f.attrs["kind"], "sweep": f.attrs["sweep"], "runs": runs,
                "format_version": int(f.attrs.get("format_version", -1))}

    from ..files.history import DECLARED_PER_BYTE, DECLARED_SLACK
    from ..files.probe import unsafe_object
    from ..files.shadowfile import read_consistent
    try:
        return read_consistent(path, read)
    except SweepError:
        raise
    except (OSError, KeyError, ValueError, TypeError, RuntimeError) as exc:
        raise SweepError(f"{path}: not a readable sweep results file ({exc})") from None


def sweep_dataset(results: dict, grid: bool = False):
    """A sweep's results (:func:`load_results`) as an ``xarray.Dataset`` on one ``point`` dimension:
    the varied inputs as coordinates, the outputs, ``done`` and ``error`` as variables, each with
    ``long_name`` and ``units`` (:data:`DESCRIPTIONS`).  With ``grid`` a product sweep is unstacked to
    its varied axes (``ds.sel(gamma0=..., formulation=...)``); a zip sweep has no grid to unstack."""
    import tomllib

    import xarray as xr
    n = len(results["done"])
    coords, data = {}, {}
    for name, v in results["inputs"].items():
        long_name, units = describe(name)
        coords[name] = ("point", np.asarray(v), {"long_name": long_name, **({"units": units} if units else {})})
    outputs = dict(results["outputs"], done=results["done"].astype(bool), error=results["error"])
    for name, v in outputs.items():
        long_name, units = describe(name)
        arr = np.asarray(v, dtype=object if isinstance(v, list) else None)
        if arr.dtype == object:
            arr = arr.astype(str)
        data[name] = ("point", arr, {"long_name": long_name, **({"units": units} if units else {})})
    meta = tomllib.loads(results["sweep"])
    ds = xr.Dataset(data, coords=dict(coords, point=("point", np.arange(n))),
                    attrs={"kind": results["kind"], "sweep": results["sweep"], "Conventions": "CF-1.8",
                           "combine": meta.get("combine", "product")})
    if grid:
        if meta.get("combine", "product") != "product":
            raise SweepError("a zip sweep has no grid to unstack (combine = 'zip'); its points are the rows")
        ds = ds.drop_vars("point").set_index(point=list(results["inputs"])).unstack("point")
    return ds


def run_sweep(sweep: Sweep, out: str, *, scheduler: str | None = None, workers: int | None = None,
              resume: bool = False, force: bool = False, progress: bool = True,
              connect_timeout: float = 20.0) -> dict:
    """Evaluate every point not yet stored in ``out`` on Dask; return :func:`load_results`."""

    from ..files.locking import WriterLock
    lock = WriterLock(out)
    lock.acquire()                      # FileLocked: a live sweep writes this file
    try:
        return _run_sweep(sweep, out, scheduler, workers, resume, force, progress, connect_timeout)
    finally:
        lock.release()


def _run_sweep(sweep, out, scheduler, workers, resume, force, progress, connect_timeout) -> dict:
    from dask.distributed import Client, LocalCluster, as_completed
    t_start = time.perf_counter()

    from ..files.shadowfile import ShadowedFile
    file = ShadowedFile(out)
    if resume:
        stored = load_results(out)
        if stored["sweep"] != sweep.text:
            raise SweepError(f"{out} was written by a different sweep file; nothing was changed")
        if stored["format_version"] < FORMAT_VERSION:
            raise SweepError(f"{out}: sweep format_version {stored['format_version']} predates version "
                             f"{FORMAT_VERSION} (its tip_energy_flux is Irwin's value); nothing was changed: "
                             "run the sweep again with --force")
        todo = [i for i in range(len(sweep.points)) if not stored["done"][i]]
    else:
        if os.path.exists(out) and not force:
            raise FileExistsError(out)
        todo = list(range(len(sweep.points)))
    payload = sweep.base if sweep.kind == "solve" else sweep.scene_text
    cluster = None
    bar = None
    try:
        if scheduler:
            client = Client(scheduler, timeout=f"{connect_timeout}s")
        else:
            import dask
            # distributed's nannies start workers with MALLOC_TRIM_THRESHOLD_ set; setting it (to any
            # value) switches off glibc's dynamic mmap threshold, so every array over 128 KiB is
            # mmapped and unmapped again: the solves here run 1.5x slower (propagate bench). The
            # workers get the BLAS settings only (one thread each, as quasistatic.numerics.blas pins too).
            environ = {"OMP_NUM_THREADS": 1, "MKL_NUM_THREADS": 1, "OPENBLAS_NUM_THREADS": 1}
            # the workers' statistical profiler (a stack sample every 10 ms) and GIL monitor (every
            # 1 ms) take the GIL from the solves; nothing here reads them.  With the client and the
            # scheduler in this process on the workers' cores, their diagnostics cost the workers too:
            # the event-loop tick (every 20 ms), the system monitor (500 ms) and work stealing (the
            # scheduler queues tasks and hands them to idle workers: nothing to steal) took 4 % of a
            # core in the scheduler and 2 % in each idle worker; 1 % and 0.4 % without (measured)
            quiet = {"distributed.nanny.pre-spawn-environ": environ, "distributed.worker.profile.enabled": False,
                     "distributed.admin.system-monitor.gil.enabled": False,
                     "distributed.admin.tick.interval": "1s", "distributed.admin.system-monitor.interval": "5s",
                     "distributed.scheduler.work-stealing": False,
                     "distributed.worker.memory.monitor-interval": "1s"}
            with dask.config.set(quiet):
                # the workers' own logs (their complaints about a scheduler that went away as an
                # interrupted sweep closes) would reach the terminal past the one-line report:
                # shown only with --verbose
                verbose = logging.getLogger().getEffectiveLevel() <= logging.INFO
                cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1,
                                       processes=True, dashboard_address="127.0.0.1:0",
                                       silence_logs=logging.WARNING if verbose else logging.CRITICAL)
            client = Client(cluster)
        # the results file is created (or reopened) only once the cluster answers and its workers
        # have started: a sweep that cannot start leaves nothing behind, and its retry is not refused
        _start_workers(client, connect_timeout)
        if resume:
            file.reopen()
        else:
            file.create(lambda f: _build(f, sweep))
        if progress:
            from tqdm import tqdm
            bar = tqdm(total=len(sweep.points), initial=len(sweep.points) - len(todo), unit="point", disable=None)
        batches = [[(i, sweep.points[i]) for i in chunk]
                   for chunk in guided_batches(todo, sweep.batch, len(client.scheduler_info()["workers"]))]
        t_ready = time.perf_counter()
        with client:
            # one graph update for every task (a submit each cost the scheduler an update_graph)
            futures = client.map(evaluate_batch, [sweep.kind] * len(batches), [payload] * len(batches), batches,
                                 [code_digest()] * len(batches), pure=False)
            # finished batches are stored together, every FLUSH_SECONDS (and at the end): the
            # client's writes then take a small share of a core the workers also need
            pending, last = [], time.monotonic()
            try:
                # (results gathered by the event loop as the tasks finish: no synchronous
                # round trip into it per task).  The finished ones are stored once flush_seconds
                # have passed, whether or not another task finishes meanwhile: a point that waited
                # for the next task's end (minutes, in a growth sweep) was lost to a kill
                finished = as_completed(futures, with_results=True)
                while not finished.is_empty():
                    if finished.has_ready():
                        _, done = next(finished)        # raises a task's error, as iteration did
                        pending += done
                        if bar is not None:
                            bar.update(len(done))
                    else:
                        time.sleep(POLL_SECONDS)
                    if pending and time.monotonic() - last >= sweep.flush_seconds:
                        batch, pending = pending, []   # a store that fails is not tried again
                        _store(file, sweep, batch)
                        last = time.monotonic()
            except BaseException:
                client.cancel(futures)
                raise
            finally:
                if pending:                 # an interrupt or an error still stores what finished
                    _store(file, sweep, pending)
        t_done = time.perf_counter()
    except BaseException:
        # a failed sweep is reported as one line: the cluster's complaints about the tasks cut
        # short as it closes are not
        logging.getLogger("distributed").setLevel(logging.CRITICAL)
        raise
    finally:
        if bar is not None:
            bar.close()
        if cluster is not None:
            cluster.close()
        file.close()
    results = load_results(out)
    # wall time of the start-up (cluster, file) and of the evaluation itself (submit to last store)
    results["timing"] = {"startup_s": t_ready - t_start, "evaluate_s": t_done - t_ready}
    return results


def load_sweep(path: str, max_points: int = MAX_POINTS) -> Sweep:
    from ..scene import SceneError, read_text
    try:
        text = read_text(path, "sweep")
    except SceneError as exc:
        raise SweepError(str(exc)) from None
    return Sweep(text, source=path, base_dir=os.path.dirname(os.path.abspath(path)), max_points=max_points)


#: how often the client looks for finished tasks while none is ready (seconds): the stores keep
#: to flush_seconds within this
POLL_SECONDS = 0.02

#: what a sweep pays before its first point: the local cluster's start and each worker's imports
#: (measured with propagate bench: 2-4 s here)
STARTUP_S = 3.0
#: the share of a core a local worker spends solving (the client, the scheduler and the stores take
#: the rest: measured in the bench's sweep rows, 0.7-0.85 on two workers)
WORKER_SHARE = 0.8


def estimate_seconds(sweep: Sweep, workers: int, sample: int | None = None) -> float:
    """The sweep's wall time, printed before it starts (issue 29): one point evaluated here first,
    untimed (imports, compiled kernels: what every worker pays once, added to :data:`STARTUP_S`),
    then ``sample`` points spread over the grid (8 for solves, 2 for growth runs), solves once to
    fill the parts cache with their resolutions (a worker meets each resolution once and then reuses
    it for thousands of points), and timed; their mean per point, times the points, over the workers
    at :data:`WORKER_SHARE` of a core each.  (It timed the first, cold points before, and was 10 to 40
    times too high.)"""
    import time
    sample = sample or (8 if sweep.kind == "solve" else 2)
    step = max(1, len(sweep.points) // sample)
    points = sweep.points[step // 2::step][:sample] or sweep.points[:1]
    payload = sweep.base if sweep.kind == "solve" else sweep.scene_text
    t0 = time.perf_counter()
    _evaluate(sweep.kind, payload, [(0, points[0])])
    cold = time.perf_counter() - t0
    if sweep.kind == "solve":
        _evaluate(sweep.kind, payload, list(enumerate(points)))     # each point's own parts, cached
    t1 = time.perf_counter()
    _evaluate(sweep.kind, payload, list(enumerate(points)))
    warm = (time.perf_counter() - t1) / len(points)
    return STARTUP_S + cold + warm * len(sweep.points) / (max(workers, 1) * WORKER_SHARE)
