"""The ``propagate`` command line.

Exit codes: 0 success; 1 a run stopped by an admissibility event; 2 bad input
(the message names the flag or key); 3 an internal error (one line; ``-v`` for the
traceback); 4 a file could not be written (full disk, I/O error: a history keeps every step
before, and ``--resume`` continues; no partial output is left); 130 interrupted.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import sys

from .files.writefailure import no_room

EXAMPLES = {
    "solve": "example:\n  propagate solve --model curvature --nu 0.33 --sigma 0.02 --gamma0 0.1 --gamma1 1 --json",
    "run": "examples:\n  propagate run runs/nano_ccts.toml --out runs/nano_ccts.h5\n"
           "  propagate run --resume runs/nano_ccts.h5\n"
           "  propagate run runs/glass_freund.toml --out runs/glass_freund.h5   # dynamic",
    "info": "example:\n  propagate info runs/nano_ccts.h5 --json",
    "replay": "example:\n  propagate replay runs/nano_ccts.h5 --rrd runs/nano_ccts.rrd --spawn",
    "sweep": "example:\n  propagate sweep runs/admissibility.toml --out runs/admissibility.h5",
    "bench": "example:\n  propagate bench --out bench-out",
    "field": "examples:\n  propagate run runs/patch_constant.toml --out patch.h5\n"
             "  propagate field patch.h5 --step 30 --vtk field.vtu\n"
             "  propagate field patch.h5 --step 30 --netcdf field.nc --extent 2 --points 300\n",
    "export": "examples:\n  propagate export sweep.h5 --netcdf sweep.nc --grid\n  propagate export runs/nano_ccts.h5 --csv runs/nano_ccts.csv\n"
              "  propagate export runs/nano_ccts.h5 --netcdf runs/nano_ccts.nc",
    "plot": "examples:\n  propagate plot runs/nano_ccts.h5 --out runs/nano_ccts_plots\n"
            "  propagate plot runs/admissibility.h5 --output min_opening --x gamma0 --y gamma1",
}


INTERNAL_ERROR = 3
WRITE_FAILED = 4


def _write_failed(message: str) -> None:
    """Report a failed write (one line) and exit with :data:`WRITE_FAILED` at once: HDF5 may hold
    the failed file open, and its exit handlers must not run over it."""
    import os
    print(message, file=sys.stderr)
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(WRITE_FAILED)


def _write_failed_of(command: str, what: str, exc: BaseException, path: str, resume: str) -> None:
    """:func:`_write_failed` for a history or results file: how to go on depends on whether
    ``path`` holds anything yet (continue with ``resume``) or not (run it again), and on whether
    the disk was full (free space first) or not (a failing storage, or a damaged file that the
    layout check passed: the failure says which part of the file)."""
    import os
    then = f"continue with: {resume}" if os.path.exists(path) else "run it again"
    first = "free space" if no_room(exc) else f"the disk was not full: check the storage and the file (propagate info {path})"
    _write_failed(f"propagate {command}: could not write {what}: {exc} ({first}, then {then})")


def _quiet_unraisable() -> None:
    """HDF5 objects that h5py releases after a write found no room report it by printing
    "Exception ignored in ..." (the write itself has failed and is reported as one line): those
    reports are dropped; any other goes to Python's own hook."""
    if getattr(sys.unraisablehook, "propagate_quiet", False):
        return                                  # installed already (main called again in-process)
    default = sys.unraisablehook

    def hook(unraisable):
        if unraisable.exc_value is not None and no_room(unraisable.exc_value):
            return
        if isinstance(unraisable.exc_value, KeyboardInterrupt):
            SWALLOWED_INTERRUPTS.append(unraisable.exc_value)      # main() ends the command with 130
            return
        default(unraisable)
    hook.propagate_quiet = True
    sys.unraisablehook = hook


#: Ctrl-C or SIGTERM that arrived while Python ran a callback it cannot raise from (a weakref's
#: during garbage collection): Python only prints those; the command is ended as interrupted instead
SWALLOWED_INTERRUPTS: list = []


class InputError(Exception):
    """Bad input from the user: printed as one line, exit code 2."""


def _json_value(v):
    """JSON has no infinity or NaN: they are written as ``null``; numpy scalars and arrays (a
    history's attributes) as the numbers and lists they hold, bytes as text, anything else by name."""
    import numpy as np
    if isinstance(v, np.generic):
        v = v.item()
    elif isinstance(v, np.ndarray):
        return [_json_value(x) for x in v.tolist()]
    elif isinstance(v, bytes):
        return v.decode("utf-8", "replace")
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if v is None or isinstance(v, (bool, int, float, str, list, dict, tuple)):
        return v
    return str(v)


def _print_table(rows: dict) -> None:
    width = max(len(k) for k in rows)
    for k, v in rows.items():
        if isinstance(v, list):
            v = "; ".join(v) if v else "none"
        elif isinstance(v, float):
            v = f"{v:.10g}"
        print(f"{k:<{width}}  {v}")


def cmd_solve(args) -> int:
    import warnings

    from quasistatic import SolutionWarning, solve
    from quasistatic.numerics import linalg

    warnings.simplefilter("ignore", SolutionWarning)        # the table and JSON list the warnings
    # one solve in a new process: LAPACK-only kernels, since numba's start-up (0.35 s) would cost
    # more than the solve (quasistatic.numerics.linalg; NANOFRACTURE_COMPILED=1 keeps the compiled ones)
    with linalg.one_shot():
        return _solve_and_print(args, solve)


def _solve_and_print(args, solve) -> int:
    if args.model != "perturbation" and args.phi0 is not None:
        raise InputError("--phi0 is the constant Phi0 of (2.51) for --model perturbation only")
    if args.model != "steigmann-ogden" and (args.stretching is not None or args.bending is not None):
        raise InputError("--stretching and --bending are parameters of --model steigmann-ogden")
    try:
        if args.model == "perturbation":
            from quasistatic.models.perturbation import solve_perturbation
            if args.gamma1 or args.method != "auto" or args.terms or args.nodes or args.tol:
                raise ValueError("--model perturbation (Chapter IV, closed form) takes --nu, --sigma, "
                                 "--gamma0 and --phi0 only")
            sol = solve_perturbation(args.nu, args.sigma, args.gamma0, args.phi0 or 0.0)
        elif args.model == "steigmann-ogden":
            from quasistatic.solve import solve_steigmann_ogden
            if args.gamma1 or args.nodes or args.method not in ("auto", "spectral", "galerkin"):
                raise ValueError("--model steigmann-ogden takes --gamma0, --stretching, --bending and "
                                 "--method auto|spectral|galerkin (--terms or --tol)")
            sol = solve_steigmann_ogden(nu=args.nu, sigma=args.sigma, gamma0=args.gamma0,
                                        stretching=args.stretching or 0.0, bending=args.bending or 0.0,
                                        terms=args.terms, tol=args.tol,
                                        method="spectral" if args.method == "auto" else args.method)
        else:
            sol = solve(args.model, nu=args.nu, sigma=args.sigma, gamma0=args.gamma0,
                        gamma1=args.gamma1, formulation=args.formulation, method=args.method,
                        nodes=args.nodes, terms=args.terms, tol=args.tol)
    except ValueError as exc:
        raise InputError(str(exc)) from None
    out = sol.summary() if args.model == "steigmann-ogden" else sol.summary(residual=args.residual)
    if getattr(sol, "method", "") == "spline":
        out["centre_load"] = sol.centre_load
    if args.json:
        print(json.dumps({k: _json_value(v) for k, v in out.items()}))
    else:
        _print_table(out)
    return 0


def _print_history(summary: dict, as_json: bool) -> None:
    if as_json:
        print(json.dumps({k: _json_value(v) for k, v in summary.items()}, default=_json_value))
        return
    _print_table({k: v for k, v in summary.items() if k != "events"})
    print("events:" if summary["events"] else "events: none")
    for ev in summary["events"]:
        when = f"t = {ev['time']:.8g}  " if "time" in ev else ""
        print(f"  step {ev['step']:>5}  {ev['kind']:<18} {when}a = {ev['half_length']:.8g}  "
              f"load = {ev['load']:.8g}  {ev['message']}")




def _check_output(flag: str, path: str, suffix: str | tuple, force: bool | None = None) -> None:
    """One policy for every file a command writes: the suffix names the format, the directory
    exists and is writable, and an existing file is replaced only with ``--force``."""
    import os

    from .files.sidefiles import SideFileError, check_side_file
    suffixes = (suffix,) if isinstance(suffix, str) else suffix
    if not path.endswith(suffixes):
        raise InputError(f"{flag} {path}: the file name must end in {' or '.join(suffixes)}")
    _check_name_length(flag, path)
    try:
        check_side_file(path)            # a link or a foreign file is not written through, even with --force
    except SideFileError as exc:
        raise InputError(f"{flag} {exc}") from None
    if force is not None and os.path.exists(path) and not force:
        raise InputError(f"{flag} {path} exists; nothing was overwritten (use --force to replace it)")
    parent = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(parent):
        raise InputError(f"{flag} {path}: directory {parent} does not exist")
    if not os.access(parent, os.W_OK):
        raise InputError(f"{flag} {path}: directory {parent} is not writable")


def _check_name_length(flag: str, path: str) -> None:
    """The file name, with the longest companion suffix (:data:`propagate.files.sidefiles.SUFFIXES`),
    within the file system's limit."""
    import os

    from .files.sidefiles import SUFFIXES
    side = max(len(s) for s in SUFFIXES)
    parent = os.path.dirname(os.path.abspath(path)) or "."
    try:
        limit = os.pathconf(parent, "PC_NAME_MAX")
    except (OSError, ValueError):
        limit = 255
    name = len(os.fsencode(os.path.basename(path)))
    if name + side > limit:
        raise InputError(f"{flag}: the file name is {name} bytes; with the {side}-byte suffix of the files "
                         f"written beside it the file system here takes at most {limit - side}")


def _probe_writable(flag: str, path: str) -> None:
    """Fail early, with exit code 2, if ``path``'s directory does not take new files."""
    import os
    import tempfile
    try:
        fd, probe = tempfile.mkstemp(prefix=".propagate-probe-", dir=os.path.dirname(os.path.abspath(path)))
    except OSError as exc:
        raise InputError(f"{flag} {path}: cannot create files there ({exc.strerror})") from None
    os.close(fd)
    os.remove(probe)


def _check_exaggeration(value) -> None:
    if value is not None and not (math.isfinite(value) and value > 0):
        raise InputError(f"--exaggeration must be a positive number, got {value}")


def _load_history(path: str):
    from .files.history import HistoryError, load
    try:
        return load(path)
    except HistoryError as exc:
        raise InputError(str(exc)) from None


def _rerun_observers(args, scene):
    if not args.rerun:
        return ()
    from .views.replay import RerunLogger, scene_exaggeration
    _check_output("--rerun", args.rerun, ".rrd", force=args.force)
    _probe_writable("--rerun", args.rerun)
    _check_exaggeration(args.exaggeration)
    factor = args.exaggeration or (scene_exaggeration(scene) if scene is not None else 1.0)
    return (RerunLogger(args.rerun, factor, dynamic=scene is not None and scene.mode == "dynamic"),)


def cmd_replay(args) -> int:
    import os

    from .views.replay import default_exaggeration, replay

    hist = _load_history(args.history)
    rrd = args.rrd or os.path.splitext(args.history)[0] + ".rrd"
    _check_output("--rrd", rrd, ".rrd", force=args.force)
    _check_exaggeration(args.exaggeration)
    factor = args.exaggeration or default_exaggeration(hist)
    from .views.bodyfield import FieldError
    try:
        replay(hist, rrd, factor, stress_map=args.stress_map)
    except FieldError as exc:
        raise InputError(f"--stress-map: {exc}") from None
    print(f"wrote {rrd} ({len(hist)} steps, vertical exaggeration x{factor:g})")
    if args.spawn:
        import shutil
        import subprocess
        viewer = shutil.which("rerun")
        if viewer and (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
            subprocess.Popen([viewer, rrd], start_new_session=True)
            print("opened the rerun viewer")
        else:
            print(f"no viewer can start here (no display); open the recording with: rerun {rrd}")
    return 0


def cmd_plot(args) -> int:
    import os

    from .files.outputs import all_or_none
    from .files.sidefiles import SideFileError
    from .scene import parse_scene
    from .studies.sweep import SweepError, load_results
    from .views.plots import (
        HISTORY_FIGURES,
        PlotError,
        plot_history,
        plot_sweep,
        sweep_figure_names,
    )

    src = args.history
    out = args.out or os.path.splitext(src)[0] + "_plots"

    def check_out(names) -> None:
        """After the arguments: the directory, and only the figures this command would write."""
        if os.path.exists(out) and not os.path.isdir(out):
            raise InputError(f"--out {out} exists and is not a directory")
        if os.path.isdir(out) and not args.force:
            taken = [n for n in names if os.path.exists(os.path.join(out, n))]
            if taken:
                raise InputError(f"--out {out} already holds {taken[0]}" + (f" and {len(taken) - 1} more" if len(taken) > 1
                                 else "") + " of these figures; nothing was overwritten (use --force to replace them)")
        parent = os.path.dirname(os.path.abspath(out))
        if not os.path.isdir(parent) or not os.access(parent, os.W_OK):
            raise InputError(f"--out {out}: directory {parent} is missing or not writable")
    if _is_sweep(src):
        try:
            res = load_results(src)
        except SweepError as exc:
            raise InputError(str(exc)) from None
        names = list(res["inputs"])
        x = args.x or names[0]
        y = args.y or (names[1] if len(names) > 1 else None)
        output = args.output or "admissible"
        if y is None or x not in names or y not in names or x == y:
            raise InputError(f"--x/--y must name two different swept parameters ({', '.join(names)})")
        numeric = [k for k, v in res["outputs"].items() if not isinstance(v, list)]
        if output not in numeric:
            raise InputError(f"--output must be one of {', '.join(numeric)}; got {output!r}")
        check_out(sweep_figure_names(res, output, x, y))
        try:
            with all_or_none(out):
                paths = plot_sweep(res, out, output, x, y)
        except (PlotError, SideFileError) as exc:
            raise InputError(str(exc)) from None
    else:
        hist = _load_history(src)
        scene = parse_scene(hist.scene_text)
        check_out(HISTORY_FIGURES)
        try:
            with all_or_none(out):
                paths = plot_history(hist, out, gamma1=scene.gamma1, title=scene.name)
        except SideFileError as exc:
            raise InputError(f"--out {exc}") from None
    for path in paths:
        print(path)
    return 0


@contextlib.contextmanager
def _terminate_as_interrupt():
    """SIGTERM handled as Ctrl-C (main thread only): the command's own interrupt handling then
    ends it with its message and exit code 130, not a silent death by the signal."""
    import signal
    import threading
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    received = []

    def interrupt(signum, frame):
        received.append(signum)
        raise KeyboardInterrupt
    previous = signal.signal(signal.SIGTERM, interrupt)
    try:
        yield
        # a KeyboardInterrupt raised while Python ran a callback it cannot propagate from (a
        # weakref's, during garbage collection) is only printed: the request still ends the command
        if received:
            raise KeyboardInterrupt
    finally:
        signal.signal(signal.SIGTERM, previous)


def cmd_sweep(args) -> int:
    import os

    from .files.locking import FileLocked
    from .files.sidefiles import SideFileError
    from .files.writefailure import WriteError
    from .studies.sweep import SweepError, load_sweep, run_sweep

    if args.workers is not None and not 1 <= args.workers <= 256:
        raise InputError(f"--workers must be in 1..256, got {args.workers}")
    if not (math.isfinite(args.connect_timeout) and args.connect_timeout > 0):
        raise InputError(f"--connect-timeout must be a number of seconds > 0, got {args.connect_timeout}")
    if args.workers is not None and args.scheduler:
        raise InputError("--workers sizes the local cluster; with --scheduler the cluster is given")
    if args.scheduler is not None:
        import re
        if not re.fullmatch(r"tcp://[A-Za-z0-9.\-\[\]:]+:\d{1,5}", args.scheduler):
            raise InputError(f"--scheduler must be tcp://HOST:PORT (a running dask scheduler), got "
                             f"{args.scheduler!r}")
        host = args.scheduler[len("tcp://"):].rsplit(":", 1)[0]
        if not host.startswith("[") and (len(host) > 253 or any(not 1 <= len(label) <= 63
                                                                for label in host.split("."))):
            raise InputError(f"--scheduler {args.scheduler}: the host name is not one (labels of 1 to 63 "
                             "characters, at most 253 in all)")
    if not 1 <= args.max_points <= 10**9:
        raise InputError(f"--max-points must be in 1..10^9, got {args.max_points}")
    try:
        sweep = load_sweep(args.sweep, max_points=args.max_points)
        if not args.resume:
            if os.path.exists(args.out) and not args.force:
                raise InputError(f"--out {args.out} exists; nothing was overwritten (use --force to "
                                 "replace it, or --resume to continue it)")
            from .files.outputs import HISTORY_SUFFIXES
            _check_output("--out", args.out, HISTORY_SUFFIXES)
        if not args.quiet and not args.resume:
            from .studies.sweep import estimate_seconds
            workers = args.workers or (os.cpu_count() or 1)
            print(f"{len(sweep.points)} points; about {estimate_seconds(sweep, workers):.0f} s on "
                  f"{'the scheduler' if args.scheduler else f'{workers} local workers'} (a rough estimate)",
                  file=sys.stderr)
        with _terminate_as_interrupt():
            res = run_sweep(sweep, args.out, scheduler=args.scheduler, workers=args.workers,
                            resume=args.resume, force=args.force, progress=not args.quiet,
                            connect_timeout=args.connect_timeout)
    except KeyboardInterrupt:
        if os.path.exists(args.out):
            print(f"propagate sweep: interrupted; {args.out} holds every finished point (continue with: "
                  f"propagate sweep {args.sweep} --out {args.out} --resume)", file=sys.stderr)
        else:
            print("propagate sweep: interrupted before the results file was written; nothing was written",
                  file=sys.stderr)
        return 130
    except (SweepError, FileLocked, SideFileError) as exc:
        raise InputError(str(exc)) from None
    except WriteError as exc:
        _write_failed_of("sweep", "the results", exc, args.out, "--resume")
    except OSError as exc:
        if args.scheduler:
            raise InputError(f"--scheduler {args.scheduler}: cannot connect ({exc})") from None
        raise
    failed = sum(1 for e in res["error"] if e)
    done = int(res["done"].sum())
    print(f"{args.out}: {done} of {res['done'].size} points done, {failed} failed")
    if done < res["done"].size:
        print(f"propagate sweep: {res['done'].size - done} points were not evaluated (continue with: propagate "
              f"sweep {args.sweep} --out {args.out} --resume)", file=sys.stderr)
        return 1
    return 0


def cmd_bench(args) -> int:
    import os

    from .studies.bench import markdown, run_bench, write

    out = args.out
    parent = os.path.dirname(os.path.abspath(out))
    if (os.path.exists(out) and not os.path.isdir(out)) or not os.path.isdir(parent) \
            or not os.access(parent, os.W_OK):
        raise InputError(f"--out {out}: must be a directory (or a new one) in a writable place")
    result = run_bench(progress=not args.quiet)
    print(markdown(result))
    for p in write(result, out):
        print(p)
    return 0


def cmd_run(args) -> int:
    import os

    from .drivers.run import resume, simulate
    from .files.history import HistoryError
    from .files.locking import FileLocked
    from .files.sidefiles import SideFileError
    from .files.writefailure import WriteError
    from .scene import SceneError, load_scene

    progress = not (args.quiet or args.json)
    if args.flush_steps is not None and not 1 <= args.flush_steps <= 100000:
        raise InputError(f"--flush-steps must be an integer in 1..100000, got {args.flush_steps}")
    if args.flush_seconds is not None and not (math.isfinite(args.flush_seconds) and args.flush_seconds > 0):
        raise InputError(f"--flush-seconds must be a number > 0, got {args.flush_seconds}")
    flush = (args.flush_steps, args.flush_seconds)
    try:
        if args.resume:
            if args.scene or args.out:
                raise InputError("--resume FILE continues the run stored in FILE: give no SCENE and no --out")
            hist = resume(args.resume, progress=progress, observers=_rerun_observers(args, None), flush=flush)
            out = args.resume
        else:
            if not args.scene:
                raise InputError("give a SCENE file (or --resume FILE)")
            scene = load_scene(args.scene)
            out = args.out
            if out:
                from .files.outputs import history_output_problem
                problem = history_output_problem(out, args.force, label="--out", force_hint="--force",
                                                 resume_hint="--resume to continue it")
                if problem:
                    raise InputError(problem)
                _check_name_length("--out", out)
            observers = _rerun_observers(args, scene)
            if out:
                _probe_writable("--out", out)
            hist = simulate(scene, progress=progress, out=out, force=args.force, observers=observers,
                            flush=flush)
    except (SceneError, HistoryError, FileLocked, SideFileError) as exc:
        raise InputError(str(exc)) from None
    except FileExistsError:
        raise InputError(f"--out {args.out} exists (another run created it meanwhile); nothing was "
                         "overwritten") from None
    except WriteError as exc:
        where = args.resume or args.out
        _write_failed_of("run", "the history", exc, where, f"propagate run --resume {where}")
    except OSError as exc:
        where = args.resume or args.out
        if not (args.rerun and exc.filename == args.rerun and no_room(exc)):
            raise
        if where and os.path.exists(where):
            _write_failed(f"propagate run: could not write the recording {args.rerun}: no space left on the "
                          f"device (the partial recording was removed); {where} holds the run: write the "
                          f"recording again with: propagate replay {where} --rrd {args.rerun}")
        _write_failed(f"propagate run: could not write the recording {args.rerun}: {exc.strerror}; nothing "
                      "was written: free space and run it again")
    except KeyboardInterrupt:
        where = args.resume or args.out
        if where and not os.path.exists(where):
            print(f"propagate run: interrupted before the first step was written; nothing was written "
                  f"({where} does not exist)", file=sys.stderr)
        elif where:
            print(f"propagate run: interrupted; {where} holds every completed step "
                  f"(continue with: propagate run --resume {where})", file=sys.stderr)
        else:
            print("propagate run: interrupted", file=sys.stderr)
        return 130
    summary = hist.summary()
    if out:
        summary["history"] = out
    _print_history(summary, args.json)
    if hist.stopped_by_admissibility:
        last = hist.events[-1] if hist.events else None
        print("propagate run: stopped by an admissibility event"
              + (f" ({last.kind} at a = {last.half_length:.8g}: {last.message})" if last else ""),
              file=sys.stderr)
        return 1
    return 0


def _is_sweep(path: str) -> bool:
    import os

    import h5py

    from .files.probe import check_hdf5_survives
    if not os.path.isfile(path):
        return False
    try:
        check_hdf5_survives(path)
        with h5py.File(path, "r") as f:
            fmt = f.attrs.get("format")
    except (OSError, KeyError, ValueError, TypeError, RuntimeError):
        return False                            # not a readable sweep: the history reader says what it is
    # a crafted file's attribute can be anything (an array compared with == is no answer)
    return isinstance(fmt, (str, bytes)) and fmt in ("propagate-sweep", b"propagate-sweep")


def _export_sweep(args) -> int:
    """``propagate export SWEEP``: one row per point (CSV), or an xarray Dataset on ``point`` (or
    unstacked to the grid's axes with ``--grid``) in NetCDF."""
    from .files.outputs import write_bytes_whole, written_whole
    from .studies.sweep import SweepError, load_results, sweep_dataset
    flag, path = ("--csv", args.csv) if args.csv else ("--netcdf", args.netcdf)
    _check_output(flag, path, ".csv" if args.csv else (".nc", ".nc4"), force=args.force)
    try:
        res = load_results(args.history)
        ds = sweep_dataset(res, grid=args.grid and not args.csv)
    except SweepError as exc:
        raise InputError(str(exc) + (" (--grid)" if args.grid else "")) from None
    except ImportError as exc:
        raise InputError(f"exporting a sweep needs xarray ({exc}); pip install xarray h5netcdf") from None
    if args.csv:
        df = ds.to_dataframe()
        df.columns = [f"{c} [{ds[c].attrs['units']}]" if ds[c].attrs.get("units") else c for c in df.columns]
        with written_whole(path) as tmp:
            df.to_csv(tmp)
        print(f"wrote {path} ({len(df)} points x {len(df.columns)} columns; units in the header)")
    else:
        write_bytes_whole(path, [ds.to_netcdf(engine="h5netcdf")])
        dims = ", ".join(f"{k} {v}" for k, v in ds.sizes.items())
        print(f"wrote {path} ({dims}; open with xarray.open_dataset)")
    return 0


def cmd_export(args) -> int:
    from .files.outputs import write_bytes_whole, written_whole
    if bool(args.csv) == bool(args.netcdf):
        raise InputError("give one of --csv OUT.csv (the per-step table) or --netcdf OUT.nc (steps and profiles)")
    if _is_sweep(args.history):
        return _export_sweep(args)
    if args.grid:
        raise InputError("--grid unstacks a sweep's points to its varied axes; this is a history")
    hist = _load_history(args.history)
    if args.csv:
        _check_output("--csv", args.csv, ".csv", force=args.force)
        df = hist.to_dataframe()
        units = df.attrs["units"]
        df.columns = [f"{c} [{units[c]}]" for c in df.columns]
        with written_whole(args.csv) as tmp:
            df.to_csv(tmp)
        print(f"wrote {args.csv} ({len(df)} steps x {len(df.columns)} columns; units in the header)")
    else:
        _check_output("--netcdf", args.netcdf, (".nc", ".nc4"), force=args.force)
        try:
            ds = hist.to_xarray()
        except ImportError as exc:
            raise InputError(f"--netcdf needs xarray and h5netcdf ({exc}); pip install xarray h5netcdf") from None
        # encoded in memory, then written whole: HDF5 never meets a full disk itself
        write_bytes_whole(args.netcdf, [ds.to_netcdf(engine="h5netcdf")])
        print(f"wrote {args.netcdf} ({len(hist)} steps; open with xarray.open_dataset)")
    return 0


def cmd_field(args) -> int:
    """``propagate field``: the field of a stored step on a grid, to VTK or NetCDF (:mod:`propagate.views.bodyfield`)."""
    import numpy as np

    from .files.outputs import write_bytes_whole, written_whole
    from .scene import parse_scene
    from .views import bodyfield
    if bool(args.vtk) == bool(args.netcdf):
        raise InputError("give one of --vtk OUT.vtu (ParaView) or --netcdf OUT.nc (xarray)")
    if (args.step is None) == (args.time is None):
        raise InputError("give one of --step N (a stored step) or --time T (the stored step nearest T, dynamic runs)")
    if args.vtk:
        _check_output("--vtk", args.vtk, ".vtu", force=args.force)
    else:
        _check_output("--netcdf", args.netcdf, (".nc", ".nc4"), force=args.force)
    hist = _load_history(args.history)
    if not len(hist):
        raise InputError(f"{args.history} holds no step")
    steps = hist.steps
    if args.time is not None:
        if "time" not in steps:
            raise InputError("--time is for dynamic histories; this one is quasi-static (use --step N)")
        row = int(np.argmin(np.abs(np.asarray(steps["time"]) - args.time)))
    else:
        if not 0 <= args.step < len(hist):
            raise InputError(f"--step {args.step}: this history holds steps 0..{len(hist) - 1}")
        row = args.step
    scene = parse_scene(hist.scene_text, source=args.history)
    a, load = float(steps["half_length"][row]), float(steps["load"][row])
    try:
        values = bodyfield.evaluate_step(scene, steps, row, args.extent, args.points)
    except bodyfield.FieldError as exc:
        raise InputError(str(exc)) from None
    units = {"length": hist.meta.get("units_length", "1"), "stress": hist.meta.get("units_stress", "1")}
    what = f"step {row} (a = {a:.8g}, load = {load:.8g}" + (f", t = {float(steps['time'][row]):.8g})"
                                                             if "time" in steps else ")")
    sol = values["solution"]
    attrs = {"history": args.history, "step": row, "half_length": a, "load": load, "model": scene.model,
             "method": sol.method, "resolution": sol.resolution, "source": "propagate field"}
    if args.vtk:
        try:
            mesh = bodyfield.vtk_mesh(values)
        except ImportError as exc:
            raise InputError(f"--vtk needs meshio ({exc}); pip install meshio (the analysis extra)") from None
        with written_whole(args.vtk) as tmp:
            mesh.write(tmp, file_format="vtu")
        out = args.vtk
    else:
        try:
            ds = bodyfield.to_xarray(values, units, attrs)
        except ImportError as exc:
            raise InputError(f"--netcdf needs xarray and h5netcdf ({exc}); pip install xarray h5netcdf") from None
        write_bytes_whole(args.netcdf, [ds.to_netcdf(engine="h5netcdf")])
        out = args.netcdf
    err = float(np.nanmax(values["sigma_error"]))
    print(f"wrote {out}: the field of {what}, {values['x'].size} x {values['y'].size} points, "
          f"{scene.model} by {sol.method} at resolution {sol.resolution}; largest stress error estimate {err:.2e}")
    return 0


def cmd_info(args) -> int:
    hist = _load_history(args.history)
    summary = hist.summary()
    summary["complete"] = hist.complete
    import numpy as np

    from .scene import parse_scene
    scene = parse_scene(hist.scene_text, source=args.history)
    summary.update({"name": scene.name, "mode": scene.mode, "criterion": scene.criterion, "model": scene.model,
                    "material": f"E = {scene.E:g}, nu = {scene.nu:g}",
                    "growth_increments": int(np.count_nonzero(hist.steps["grew"])) if len(hist) else 0})
    for k in ("format_version", "software_version", "created", "git_revision", "wall_time_s",
              "units_length", "units_stress", "units_time", "command_line"):
        summary[k] = hist.meta.get(k)
    summary["format_version"] = int(summary["format_version"])
    _print_history(summary, args.json)
    return 0


class Parser(argparse.ArgumentParser):
    """argparse with one-line errors (exit code 2) instead of a usage block."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def _command(sub, name: str, help: str, description: str) -> argparse.ArgumentParser:
    """A subcommand with its example as the epilog."""
    return sub.add_parser(name, help=help, description=description, epilog=EXAMPLES[name],
                          formatter_class=argparse.RawDescriptionHelpFormatter)


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(
        prog="propagate",
        description="Mode-I crack growth with nanoscale surface tension (Sendova 2008).",
        epilog="exit codes: 0 success; 1 a run stopped by an admissibility event; 2 bad input (the "
               "message names the flag or key; nothing is written); 3 internal error; 4 a file could not be "
               "written (full disk; a history keeps its last good state and --resume continues; no partial "
               "output is left); 130 interrupted")
    from .version import __version__
    parser.add_argument("--version", action="version", version=f"propagate (nanofracture) {__version__}")
    parser.add_argument("-v", "--verbose", action="store_true",
                        help="log what the program chooses and does (logging, INFO), and on an internal "
                             "error print the traceback")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=Parser)

    p = _command(sub, "solve", help="solve the static problem at a fixed crack (scaled units)",
                       description="Solve the static problem at a fixed crack length in scaled "
                                   "units (E = 1, half-length 1).")
    p.add_argument("--model", required=True,
                   choices=("lefm", "constant", "curvature", "perturbation", "steigmann-ogden"),
                   help="perturbation: Chapter IV's zero-order profile (4.26)2, closed form; "
                        "steigmann-ogden: faces with a stored surface energy (docs/steigmann_ogden.md)")
    p.add_argument("--nu", required=True, type=float, help="Poisson's ratio, -1 < nu < 0.5")
    p.add_argument("--sigma", required=True, type=float, help="far-field tension / E")
    p.add_argument("--gamma0", type=float, default=0.0, help="gamma0 / (E a) (default 0)")
    p.add_argument("--gamma1", type=float, default=0.0, help="gamma1 / (E a^2) (default 0)")
    p.add_argument("--phi0", type=float, help="Phi0 / E of (2.51), --model perturbation (default 0)")
    p.add_argument("--stretching", type=float, help="C_s / (E a), --model steigmann-ogden (default 0)")
    p.add_argument("--bending", type=float, help="chi / (E a^3), --model steigmann-ogden (default 0)")
    p.add_argument("--formulation", choices=("consistent", "printed"), default="consistent",
                   help="shear face condition of model curvature (default consistent)")
    p.add_argument("--method", default="auto",
                   help="auto (default), closed-form, chebyshev, spectral, galerkin, spline, hp (graded mesh: "
                        "constant, and curvature with the consistent formulation)")
    res = p.add_mutually_exclusive_group()
    res.add_argument("--nodes", type=int, help="spline intervals N on [0, 1] (method spline)")
    res.add_argument("--terms", type=int, help="series unknowns (chebyshev, spectral, galerkin), or the degree (hp)")
    p.add_argument("--tol", type=float, help="relative tolerance on the tip quantity (default 1e-10 "
                   "unless --terms/--nodes; the chebyshev and spline methods default to terms 400, nodes 30)")
    p.add_argument("--residual", action="store_true",
                   help="also check the equation's residual by an independent quadrature (QUADPACK, "
                        "about 0.5 s)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=cmd_solve)

    p = _command(sub, "run", help="run a growth simulation described by a scene file",
                       description="Run a growth simulation described by a TOML scene: the quasi-static "
                                   "loop over load levels (default), or with dynamics.mode = \"dynamic\" "
                                   "the tip equation of motion in time (docs/dynamics.md); with --out the "
                                   "history is written to HDF5 as it goes.")
    p.add_argument("scene", nargs="?", help="scene file (TOML), see runs/")
    p.add_argument("--out", help="history file to write (HDF5); never overwritten without --force")
    p.add_argument("--force", action="store_true", help="replace an existing --out file")
    p.add_argument("--resume", metavar="H5", help="continue the run stored in this history file")
    p.add_argument("--rerun", metavar="OUT.rrd", help="also write a rerun recording while running")
    p.add_argument("--exaggeration", type=float,
                   help="vertical exaggeration of the faces in the recording (default: a power of ten "
                        "from the LEFM opening)")
    p.add_argument("--flush-steps", type=int, metavar="N",
                   help="rows per history write, one record of the journal NAME.journal (default: the scene's "
                        "output.flush_steps, 64)")
    p.add_argument("--flush-seconds", type=float, metavar="T",
                   help="longest time between history writes, and between folds of the journal into the HDF5 "
                        "file (default: output.flush_seconds, 2 s); a kill loses at most the unwritten batch, "
                        "which --resume recomputes")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    p.set_defaults(func=cmd_run)

    p = _command(sub, "replay", help="build a rerun recording from a history",
                       description="Build a rerun recording (.rrd) of the crack faces, tips, stress ahead "
                                   "of the tip, scalar histories and events from a history file.")
    p.add_argument("history", help="history file (HDF5)")
    p.add_argument("--rrd", help="recording to write (default: the history's name with .rrd)")
    p.add_argument("--spawn", action="store_true", help="open the rerun viewer on the recording")
    p.add_argument("--force", action="store_true", help="replace an existing recording")
    p.add_argument("--exaggeration", type=float,
                   help="vertical exaggeration of the faces (default: a power of ten from the data)")
    p.add_argument("--stress-map", action="store_true",
                   help="also the sigma22 map of each step, as an image (LEFM and the constant model; each "
                        "step is solved again)")
    p.set_defaults(func=cmd_replay)

    p = _command(sub, "sweep", help="run a parameter sweep on Dask",
                       description="Run every point of a sweep file (static solves or growth runs) on "
                                   "Dask and store inputs and outputs in one HDF5 file.")
    p.add_argument("sweep", help="sweep file (TOML), see runs/")
    p.add_argument("--out", required=True, help="results file (HDF5)")
    p.add_argument("--scheduler", metavar="ADDRESS", help="existing Dask scheduler, e.g. tcp://host:8786 "
                   "(trusted: it receives and returns pickled data)")
    p.add_argument("--connect-timeout", type=float, default=20.0, metavar="S",
                   help="seconds to wait for --scheduler (default 20)")
    p.add_argument("--workers", type=int, help="workers of the local cluster (default: this machine's cores)")
    p.add_argument("--resume", action="store_true", help="continue --out, skipping stored points")
    p.add_argument("--max-points", type=int, default=100_000, metavar="N",
                   help="refuse sweeps with more points than this (default 100000)")
    p.add_argument("--force", action="store_true", help="replace an existing --out file")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_sweep)

    p = _command(sub, "plot", help="write PNG figures of a history or heat maps of a sweep",
                       description="Write PNG figures of a history:\n"
                                   "  profiles.png        the opening and the faces' curvature term at selected steps\n"
                                   "  r_curve.png         the critical load against length, the run's path, LEFM's\n"
                                   "  half_length.png     half-length against load (not for one held load)\n"
                                   "  dissipation.png     the running dissipation against half-length\n"
                                   "  release_rate.png    G and the energy flux into the tip\n"
                                   "  stress_intensity.png  K / (sigma sqrt(pi a)), where it varies\n"
                                   "  driving_force.png   against the resistance (energy, griffith), or\n"
                                   "  tip_stress.png      against its threshold (ccts)\n"
                                   "  time.png, energy.png  dynamic runs: a, v/c_R, load and the energy budget in time\n"
                                   "Several cracks: profiles.png (every crack), dissipation.png, and per tip\n"
                                   "  tip_positions.png, tip_release_rates.png, tip_critical_loads.png\n"
                                   "Of a sweep: one heat map of --output over --x and --y per value of the other\n"
                                   "swept parameters.  Only figures that would be replaced need --force.")
    p.add_argument("history", help="history or sweep results file (HDF5)")
    p.add_argument("--out", help="directory for the PNGs (default: NAME_plots beside the file)")
    p.add_argument("--output", help="sweep: the output to map (default admissible)")
    p.add_argument("--x", help="sweep: swept parameter on the horizontal axis (default: the first)")
    p.add_argument("--y", help="sweep: swept parameter on the vertical axis (default: the second)")
    p.add_argument("--force", action="store_true", help="replace the figures of the same names already in --out")
    p.set_defaults(func=cmd_plot)

    p = _command(sub, "bench", help="measure speed and accuracy of every static method",
                       description="Benchmark every model, formulation and method: resolution, error of "
                                   "the tip quantity against the best converged value, error estimate, "
                                   "median warm time per solve; and Table 3.2 against the exact solution.")
    p.add_argument("--out", default="bench-out", help="directory for bench.md, bench.json, bench.png")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_bench)

    p = _command(sub, "export", help="export a history or a sweep to CSV or NetCDF (one of them)",
                       description="Write a history's per-step table to CSV (units in the header) or the "
                                   "whole history (steps, profiles, scene, events) to NetCDF for xarray; or a "
                                   "sweep's points (inputs and outputs on one point dimension, units and "
                                   "long names) to CSV or NetCDF.  Give one of --csv and --netcdf.")
    p.add_argument("history", help="history file or sweep results file (HDF5)")
    fmt = p.add_mutually_exclusive_group()
    fmt.add_argument("--csv", metavar="OUT.csv", help="the per-step table (a sweep: one row per point)")
    fmt.add_argument("--netcdf", metavar="OUT.nc", help="steps and profiles with named dimensions (a sweep: on point)")
    p.add_argument("--grid", action="store_true", help="a product sweep's NetCDF unstacked to its varied axes")
    p.add_argument("--force", action="store_true", help="replace an existing output file")
    p.set_defaults(func=cmd_export)

    p = _command(sub, "field", help="write the displacement and stress field of a stored step (VTK, NetCDF)",
                       description="Solve the static problem of one stored step again and write its field on a "
                                   "grid around the crack, refined toward the tips: VTK for ParaView (u, sigma, von "
                                   "Mises, hydrostatic stress, error estimates) or NetCDF with x, y dimensions and "
                                   "units.  LEFM and the constant model (docs/planefield.md).")
    p.add_argument("history", help="history file (HDF5)")
    which = p.add_mutually_exclusive_group()
    which.add_argument("--step", type=int, help="the stored step (0-based row)")
    which.add_argument("--time", type=float, help="dynamic runs: the stored step nearest this time")
    fmt = p.add_mutually_exclusive_group()
    fmt.add_argument("--vtk", metavar="OUT.vtu", help="VTK unstructured grid for ParaView")
    fmt.add_argument("--netcdf", metavar="OUT.nc", help="NetCDF with named x, y dimensions")
    p.add_argument("--extent", type=float, default=3.0, help="half-width of the grid over the half-length (default 3)")
    p.add_argument("--points", type=int, default=200, help="grid points per side (default 200, at most 1500)")
    p.add_argument("--force", action="store_true", help="replace an existing output file")
    p.set_defaults(func=cmd_field)

    p = _command(sub, "info", help="summarise a history file",
                       description="Print the summary of a history file written by propagate run.")
    p.add_argument("history", help="history file (HDF5)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=cmd_info)
    return parser


def main(argv=None) -> int:
    import logging

    from quasistatic.numerics.blas import set_environment_default
    from quasistatic.numerics.linalg import compiled
    try:
        set_environment_default()
        compiled()                   # NANOFRACTURE_COMPILED, checked before any work
    except ValueError as exc:
        print(f"propagate: error: {exc}", file=sys.stderr)
        return 2
    parser = build_parser()
    args = parser.parse_args(argv)
    # the level is the handler's too: libraries that set their own loggers' levels (distributed
    # logs its cluster's start and stop at INFO) are then quiet unless --verbose
    level = logging.INFO if args.verbose else logging.WARNING
    handler = logging.StreamHandler()
    handler.setLevel(level)
    handler.setFormatter(logging.Formatter("propagate: %(name)s: %(message)s"))
    logging.basicConfig(level=level, handlers=[handler])
    _quiet_unraisable()
    SWALLOWED_INTERRUPTS.clear()
    try:
        rc = args.func(args)
        if SWALLOWED_INTERRUPTS and rc == 0:
            raise KeyboardInterrupt
        return rc
    except InputError as exc:
        print(f"propagate {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"propagate {args.command}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # the reader went away (`propagate info h.h5 | head`): not an error of ours; silence the
        # interpreter's own complaint when it flushes stdout at exit
        import os
        try:
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        except (AttributeError, OSError, ValueError):       # not a real file descriptor
            pass
        return 141
    except Exception as exc:                                # noqa: BLE001 - the top-level guard
        if no_room(exc):
            what = getattr(exc, "filename", None) or "its output"
            _write_failed(f"propagate {args.command}: could not write {what}: no space left on the device; "
                          "nothing partial was left behind: free space and run it again")
        if args.verbose:
            import traceback
            traceback.print_exc()
        print(f"propagate {args.command}: internal error: {type(exc).__name__}: {exc} (a bug: please "
              "report it with the command line; -v shows the traceback)", file=sys.stderr)
        return INTERNAL_ERROR


if __name__ == "__main__":
    sys.exit(main())
