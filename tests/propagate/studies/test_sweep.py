"""Sweeps on Dask: results equal one-by-one solves, kill and resume, a real scheduler, failures."""

import os
import shutil
import signal
import socket
import subprocess
import sys
import time

import h5py
import numpy as np
import pytest

from propagate.studies.sweep import SOLVE_OUTPUTS, Sweep, load_results, load_sweep, run_sweep
from quasistatic import solve
from tests.propagate.scenes import CCTS, SWEEP_SMALL

SMALL = SWEEP_SMALL


def cli(*args, timeout=600):
    return subprocess.run([sys.executable, "-m", "propagate.cli", *args], capture_output=True, check=False,
                          text=True, timeout=timeout)


def _same_file(a, b):
    ra, rb = load_results(str(a)), load_results(str(b))
    for k in ra["inputs"]:
        assert np.array_equal(ra["inputs"][k], rb["inputs"][k])
    for k in ra["outputs"]:
        if isinstance(ra["outputs"][k], list):
            assert ra["outputs"][k] == rb["outputs"][k]
        else:
            assert np.array_equal(ra["outputs"][k], rb["outputs"][k], equal_nan=True), k
    assert ra["error"] == rb["error"] and np.array_equal(ra["done"], rb["done"])
    with h5py.File(a, "r") as fa, h5py.File(b, "r") as fb:
        assert sorted(fa["runs"]) == sorted(fb["runs"])
        for run in fa["runs"]:
            for k in fa[f"runs/{run}/steps"]:
                assert np.array_equal(fa[f"runs/{run}/steps/{k}"][...], fb[f"runs/{run}/steps/{k}"][...])


def test_sweep_results_equal_points_solved_one_by_one(tmp_path):
    sweep = Sweep(SMALL)
    res = run_sweep(sweep, str(tmp_path / "s.h5"), workers=2, progress=False)
    assert res["done"].all() and not any(res["error"])
    for i, p in enumerate(sweep.points):
        sol = solve("curvature", nu=0.33, sigma=0.02, tol=1e-6, **p)
        for k in SOLVE_OUTPUTS:
            assert res["outputs"][k][i] == float(getattr(sol, k)), (k, p)
        assert res["outputs"]["warnings"][i] == "; ".join(sol.warnings)


def test_resume_refuses_a_sweep_file_of_an_older_format_and_changes_nothing(tmp_path):
    sweep_file = tmp_path / "s.toml"
    sweep_file.write_text(SMALL)
    out = tmp_path / "s.h5"
    run_sweep(Sweep(SMALL), str(out), workers=1, progress=False)
    with h5py.File(out, "r+") as f:
        f.attrs["format_version"] = 1
    before = out.read_bytes()
    p = cli("sweep", str(sweep_file), "--out", str(out), "--resume", "--quiet")
    assert p.returncode == 2 and "predates version 2" in p.stderr and "Traceback" not in p.stderr
    assert len(p.stderr.strip().splitlines()) == 1 and out.read_bytes() == before


def test_invalid_points_are_refused_up_front_and_a_point_failing_at_run_time_is_recorded():
    """Points that break solve()'s rules stop the sweep before it starts, naming the point; a point
    that fails while it runs records its error and the batch goes on."""
    from propagate.studies.sweep import SweepError, evaluate_batch
    text = SMALL.replace("[vary]", "[vary]\nnu = [0.3, 0.7]").replace("nu = 0.33\n", "")
    with pytest.raises(SweepError, match=r"point \d+ .*nu must satisfy"):
        Sweep(text)
    sweep = Sweep(SMALL)
    batch = [(0, sweep.points[0]), (1, {**sweep.points[1], "gamma0": "not a number"}), (2, sweep.points[2])]
    out = evaluate_batch("solve", sweep.base, batch)
    assert [i for i, _, _ in out] == [0, 1, 2]
    assert out[1][1] is None and "gamma0" in out[1][2]
    assert out[0][1] is not None and out[2][1] is not None and not out[0][2] and not out[2][2]


@pytest.mark.slow
def test_growth_sweep_stores_each_history_in_its_group(tmp_path):
    (tmp_path / "scene.toml").write_text(CCTS)
    text = """
kind = "growth"
[base]
scene = "scene.toml"
[vary]
"criterion.sigma_crit" = [0.002, 0.003]
"""
    (tmp_path / "g.toml").write_text(text)
    p = cli("sweep", str(tmp_path / "g.toml"), "--out", str(tmp_path / "g.h5"), "--workers", "1", "--quiet")
    assert p.returncode == 0, p.stderr
    # --quiet, not --verbose: the local cluster's start and stop (distributed, INFO) are not shown
    assert "distributed" not in p.stderr, p.stderr
    res = load_results(str(tmp_path / "g.h5"))
    assert res["runs"] == [0, 1]
    from propagate.drivers.run import simulate
    from propagate.scene import parse_scene
    for i, sc in enumerate((0.002, 0.003)):
        h = simulate(parse_scene(CCTS.replace("sigma_crit = 0.003", f"sigma_crit = {sc}")))
        assert res["outputs"]["initiation_load"][i] == h.first_event("initiation").load
        assert res["outputs"]["events"][i].split(" (")[0] == h.events[0].kind
        with h5py.File(tmp_path / "g.h5", "r") as f:
            assert np.array_equal(f[f"runs/{i}/steps/half_length"][...], h.steps["half_length"])
            assert parse_scene(f[f"runs/{i}"].attrs["scene"]).sigma_crit == sc       # the point's scene
            assert f.attrs["git_revision"] and f.attrs["numpy_version"] == np.__version__


@pytest.mark.slow
def test_killed_sweep_resumes_to_same_file_contents(tmp_path):
    big = SMALL.replace("{ log = [0.01, 1.0, 4] }", "{ log = [0.01, 1.0, 40] }").replace(
        "{ linear = [0.5, 2.0, 3] }", "{ linear = [0.5, 2.0, 30] }").replace(
        "batch = 4", "batch = 20\nflush_seconds = 0.05")         # many writes: a kill lands between two
    (tmp_path / "big.toml").write_text(big)
    ref = tmp_path / "ref.h5"
    assert cli("sweep", str(tmp_path / "big.toml"), "--out", str(ref), "--quiet").returncode == 0
    out = tmp_path / "run.h5"
    proc = subprocess.Popen([sys.executable, "-m", "propagate.cli", "sweep", str(tmp_path / "big.toml"),
                             "--out", str(out), "--quiet"], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    deadline = time.time() + 120
    while time.time() < deadline:                       # kill once some, not all, points are stored
        time.sleep(0.05)
        if out.exists():
            try:
                done = load_results(str(out))["done"]
            except Exception:                            # noqa: BLE001, S112 - file being replaced
                continue
            if done.sum() > 0:
                # freeze the sweep where it is (its stores are crash-safe, so the file reads consistent),
                # then kill it: however fast the machine stores, the kill lands mid-sweep
                os.killpg(proc.pid, signal.SIGSTOP)
                break
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    partial = load_results(str(out))["done"].sum()
    assert 0 < partial < 2400
    p = cli("sweep", str(tmp_path / "big.toml"), "--out", str(out), "--resume", "--quiet")
    assert p.returncode == 0, p.stderr
    _same_file(ref, out)


@pytest.mark.slow
def test_sigterm_ends_a_sweep_with_one_line_naming_the_resume_and_exit_130(tmp_path):
    big = SMALL.replace("{ log = [0.01, 1.0, 4] }", "{ log = [0.01, 1.0, 40] }").replace(
        "{ linear = [0.5, 2.0, 3] }", "{ linear = [0.5, 2.0, 30] }").replace(
        "batch = 4", "batch = 20\nflush_seconds = 0.05")
    (tmp_path / "big.toml").write_text(big)
    out = tmp_path / "run.h5"
    proc = subprocess.Popen([sys.executable, "-m", "propagate.cli", "sweep", str(tmp_path / "big.toml"),
                             "--out", str(out), "--quiet", "--workers", "1"], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    while time.time() < deadline and not out.exists():
        time.sleep(0.05)
    time.sleep(0.3)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    last = err.strip().splitlines()[-1]
    assert last.startswith("propagate sweep: interrupted") and "--resume" in last and "Traceback" not in err
    p = cli("sweep", str(tmp_path / "big.toml"), "--out", str(out), "--resume", "--quiet")
    assert p.returncode == 0, p.stderr
    assert load_results(str(out))["done"].all()


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.slow
def test_sweep_on_a_real_scheduler_started_on_localhost(tmp_path):
    port = _free_port()
    dask = shutil.which("dask") or pytest.skip("dask command not installed")
    env = {**os.environ, "DASK_DISTRIBUTED__WORKER__DAEMON": "False"}
    sched = subprocess.Popen([dask, "scheduler", "--host", "127.0.0.1", "--port", str(port),
                              "--no-dashboard"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                             env=env)
    worker = subprocess.Popen([dask, "worker", f"tcp://127.0.0.1:{port}", "--nworkers", "1",
                               "--nthreads", "1", "--no-dashboard"], stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL, env=env)
    try:
        (tmp_path / "s.toml").write_text(SMALL)
        p = cli("sweep", str(tmp_path / "s.toml"), "--out", str(tmp_path / "remote.h5"),
                "--scheduler", f"tcp://127.0.0.1:{port}", "--quiet")
        assert p.returncode == 0, p.stderr
        local = tmp_path / "local.h5"
        run_sweep(Sweep(SMALL), str(local), workers=1, progress=False)
        _same_file(local, tmp_path / "remote.h5")
    finally:
        for proc in (worker, sched):
            proc.terminate()
        for proc in (worker, sched):
            try:
                proc.wait(30)
            except subprocess.TimeoutExpired:       # a worker still reconnecting to a stopped scheduler
                proc.kill()
                proc.wait(30)


@pytest.mark.parametrize("text,needle", [
    ("kind = 'x'\n[base]\nmodel='lefm'\n[vary]\nsigma=[1]", "kind"),
    ("kind = 'solve'\n[base]\nmodel='lefm'\n", "vary"),
    ("kind = 'solve'\n[base]\nmodel='lefm'\n[vary]\npotato=[1]", "potato"),
    ("kind = 'solve'\n[base]\nmodel='lefm'\n[vary]\nsigma={ log = [0, 1, 3] }", "log"),
    ("kind = 'solve'\n[base]\nmodel='lefm'\n[vary]\nsigma=[]", "empty"),
    ("kind = 'solve'\ncombine='zip'\n[base]\nmodel='curvature'\n[vary]\ngamma0=[1,2]\ngamma1=[1]", "zip"),
    ("kind = 'growth'\n[base]\nscene='missing.toml'\n[vary]\n'crack.a0'=[1]", "scene"),
    ("not toml [", "TOML"),
])
def test_bad_sweep_files_exit_2_naming_the_key(tmp_path, text, needle):
    f = tmp_path / "bad.toml"
    f.write_text(text)
    out = tmp_path / "o.h5"
    p = cli("sweep", str(f), "--out", str(out), "--quiet")
    assert p.returncode == 2 and needle in p.stderr and "Traceback" not in p.stderr
    assert not out.exists()


def test_sweep_heat_map_png(tmp_path):
    out = tmp_path / "s.h5"
    run_sweep(Sweep(SMALL), str(out), workers=1, progress=False)
    p = cli("plot", str(out), "--output", "min_opening", "--x", "gamma0", "--y", "gamma1", "--out",
            str(tmp_path / "maps"))
    assert p.returncode == 0, p.stderr
    pngs = sorted(os.listdir(tmp_path / "maps"))
    assert pngs == ["min_opening_formulation-consistent.png", "min_opening_formulation-printed.png"]
    p = cli("plot", str(out), "--output", "nonsense")
    assert p.returncode == 2 and "--output" in p.stderr


def test_a_second_map_of_a_sweep_needs_no_force_and_argument_errors_come_before_file_checks(tmp_path):
    """Issue 30: another output's maps replace nothing, so no --force; the same maps again do, and
    are refused without it, naming the file; a bad --output is named first, even where figures exist."""
    out = tmp_path / "s.h5"
    run_sweep(Sweep(SMALL), str(out), workers=1, progress=False)
    maps = str(tmp_path / "maps")
    assert cli("plot", str(out), "--output", "min_opening", "--out", maps).returncode == 0
    p = cli("plot", str(out), "--output", "tip_slope", "--out", maps)
    assert p.returncode == 0, p.stderr
    assert len(os.listdir(maps)) == 4
    before = {n: os.path.getmtime(os.path.join(maps, n)) for n in os.listdir(maps)}
    p = cli("plot", str(out), "--output", "tip_slope", "--out", maps)
    assert p.returncode == 2 and "tip_slope_formulation" in p.stderr and "--force" in p.stderr
    assert before == {n: os.path.getmtime(os.path.join(maps, n)) for n in os.listdir(maps)}
    p = cli("plot", str(out), "--output", "nonsense", "--out", maps)
    assert p.returncode == 2 and "--output must be one of" in p.stderr


@pytest.mark.slow
def test_results_are_a_function_of_the_point_alone_whatever_the_batching_and_workers(tmp_path):
    """Bit for bit on every dataset: batches of 1 on one worker against batches of 9 on two
    (BLAS pinned to one thread: no reduction order depends on the schedule)."""
    grid = SMALL.replace("{ log = [0.01, 1.0, 4] }", "{ log = [0.001, 10.0, 12] }").replace(
        "{ linear = [0.5, 2.0, 3] }", "{ log = [0.001, 10.0, 10] }")
    a, b = tmp_path / "a.h5", tmp_path / "b.h5"
    run_sweep(Sweep(grid.replace("batch = 4", "batch = 1")), str(a), workers=1, progress=False)
    run_sweep(Sweep(grid.replace("batch = 4", "batch = 9")), str(b), workers=2, progress=False)
    _same_file(a, b)


@pytest.mark.parametrize("text,needle", [
    (SMALL.replace("nu = 0.33", "nu = 0.7"), "nu must satisfy"),
    (SMALL.replace("nu = 0.33", 'nu = "x"'), "nu must be a real number"),
    (SMALL.replace('model = "curvature"', 'model = "potato"'), "model must be one of"),
    (SMALL.replace("tol = 1e-6", "tol = 1e-6\nterms = 16"), "not both"),
    (SMALL.replace('formulation = ["consistent", "printed"]', 'formulation = ["consistent", 3]'), "mixes"),
    (SMALL.replace('formulation = ["consistent", "printed"]', "formulation = [1979-05-27]"), "vary.formulation[0]"),
    (SMALL.replace('formulation = ["consistent", "printed"]', "formulation = [{ a = 1 }]"), "vary.formulation[0]"),
    (SMALL.replace("{ log = [0.01, 1.0, 4] }", "{ log = [0.01, 1.0, 100000] }"), "--max-points"),
])
def test_every_point_is_validated_before_the_sweep_starts(tmp_path, text, needle):
    (tmp_path / "s.toml").write_text(text)
    out = tmp_path / "r.h5"
    p = cli("sweep", str(tmp_path / "s.toml"), "--out", str(out), "--quiet")
    assert p.returncode == 2 and needle in p.stderr and len(p.stderr.strip().splitlines()) == 1, p.stderr
    assert "Traceback" not in p.stderr and not out.exists()


@pytest.mark.parametrize("address", ["foo", "inproc://x", "tls://127.0.0.1:1", "ucx://127.0.0.1:1", ""])
def test_scheduler_addresses_other_than_tcp_host_port_are_refused(tmp_path, address):
    (tmp_path / "s.toml").write_text(SMALL)
    p = cli("sweep", str(tmp_path / "s.toml"), "--out", str(tmp_path / "r.h5"), "--scheduler", address, "--quiet")
    assert p.returncode == 2 and "--scheduler" in p.stderr and len(p.stderr.strip().splitlines()) == 1


@pytest.mark.parametrize("value", ["0", "-1", "1e9", '"soon"', "true"])
def test_sweep_flush_seconds_is_validated(tmp_path, value):
    (tmp_path / "s.toml").write_text(SMALL.replace("batch = 4", f"batch = 4\nflush_seconds = {value}"))
    p = cli("sweep", str(tmp_path / "s.toml"), "--out", str(tmp_path / "r.h5"), "--quiet")
    assert p.returncode == 2 and "flush_seconds" in p.stderr and not (tmp_path / "r.h5").exists()


@pytest.mark.parametrize("n,size,workers", [(1600, 40, 2), (7, 4, 2), (100, 1, 3), (50, 25, 1), (0, 5, 2)])
def test_guided_batches_cover_every_point_once_in_order_and_shrink_toward_the_end(n, size, workers):
    from propagate.studies.sweep import guided_batches
    todo = list(range(3, 3 + n))
    batches = guided_batches(todo, size, workers)
    assert [i for b in batches for i in b] == todo
    assert all(1 <= len(b) <= size for b in batches)
    sizes = [len(b) for b in batches]
    assert sizes == sorted(sizes, reverse=True)
    if n >= 2 * workers * size:
        # full-size tasks first, down to a single point at the end
        assert sizes[-1] == 1 and sizes[0] == size


_BROKEN_WORKERS = """
import sys
import propagate.studies.sweep as sw

def broken_start():
    raise ImportError("numba could not be loaded in the worker")

sw.warm_worker = broken_start           # pickled by value: the workers run this one
from propagate.cli import main
sys.exit(main(sys.argv[1:]))
"""


_OTHER_SOURCES = """
import os
import sys
import propagate.studies.sweep as sw

sw.code_digest = lambda: f"process {os.getpid()}"     # pickled by value: each worker differs from here
from propagate.cli import main
sys.exit(main(sys.argv[1:]))
"""


@pytest.mark.slow
@pytest.mark.parametrize("script, needles", [
    (_BROKEN_WORKERS, ("1 worker failed as it started", "numba")),
    (_OTHER_SOURCES, ("runs other sources", "nothing was evaluated")),
], ids=["failing to start", "other sources"])
def test_a_sweep_whose_workers_cannot_serve_it_says_so_in_one_line_and_writes_nothing(tmp_path, script, needles):
    (tmp_path / "s.toml").write_text(SMALL)
    out = tmp_path / "s.h5"
    p = subprocess.run([sys.executable, "-c", script, "sweep", str(tmp_path / "s.toml"), "--out", str(out),
                        "--workers", "1", "--quiet"], capture_output=True, text=True, check=False, timeout=300)
    assert p.returncode == 2, p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and all(n in lines[0] for n in needles), p.stderr
    assert "0 failed" not in p.stdout + p.stderr
    assert sorted(os.listdir(tmp_path)) == ["s.toml"]


def test_a_batch_handed_to_a_worker_of_other_sources_is_refused_and_one_of_the_same_is_evaluated():
    from propagate.studies.sweep import SweepError, code_digest, evaluate_batch
    sweep = Sweep(SMALL)
    batch = [(0, sweep.points[0])]
    with pytest.raises(SweepError, match="other sources.*--resume"):
        evaluate_batch("solve", sweep.base, batch, "0" * 20)
    (index, result, error), = evaluate_batch("solve", sweep.base, batch, code_digest())
    assert index == 0 and error == "" and result["outputs"]["tip_curvature"] == \
        float(solve("curvature", nu=0.33, sigma=0.02, tol=1e-6, **sweep.points[0]).tip_curvature)


def test_a_sweep_file_opens_in_xarray_on_one_point_dimension_with_units_and_exports(tmp_path):
    """Issue 30: the raw file's inputs and outputs share `point` (HDF5 dimension scales), every
    dataset has long_name (and units where it has a unit), and `propagate export` writes the points
    to CSV, to NetCDF on `point`, and with --grid unstacked to the product grid's varied axes, each
    value the one load_results reads."""
    import xarray as xr
    out = tmp_path / "s.h5"
    run_sweep(Sweep(SMALL), str(out), workers=1, progress=False)
    res = load_results(str(out))
    ins = xr.open_dataset(out, group="inputs", engine="h5netcdf")
    outs = xr.open_dataset(out, group="outputs", engine="h5netcdf")
    assert ins.gamma0.dims == outs.tip_slope.dims == ("point",)
    assert all("long_name" in v.attrs for v in (*ins.data_vars.values(), *outs.data_vars.values()))
    assert outs.energy_release_rate.attrs["units"] == "1" and "E a" in outs.energy_release_rate.attrs["long_name"]
    flat, grid, csv = tmp_path / "p.nc", tmp_path / "g.nc", tmp_path / "p.csv"
    assert cli("export", str(out), "--netcdf", str(flat)).returncode == 0
    p = cli("export", str(out), "--netcdf", str(grid), "--grid")
    assert p.returncode == 0, p.stderr
    assert cli("export", str(out), "--csv", str(csv)).returncode == 0
    ds = xr.open_dataset(flat, engine="h5netcdf")
    assert ds.sizes["point"] == len(res["done"]) and np.array_equal(ds.tip_slope.values, res["outputs"]["tip_slope"],
                                                                      equal_nan=True)
    assert ds.attrs["Conventions"] == "CF-1.8"
    g = xr.open_dataset(grid, engine="h5netcdf")
    assert dict(g.sizes) == {"gamma0": 4, "gamma1": 3, "formulation": 2}
    i = 5
    pick = g.tip_slope.sel(gamma0=res["inputs"]["gamma0"][i], gamma1=res["inputs"]["gamma1"][i],
                           formulation=res["inputs"]["formulation"][i])
    assert float(pick) == res["outputs"]["tip_slope"][i]
    header = csv.read_text().splitlines()[0]
    assert "tip_slope [1]" in header and len(csv.read_text().splitlines()) == len(res["done"]) + 1


def test_a_zip_sweep_has_no_grid_to_unstack(tmp_path):
    text = SMALL.replace('kind = "solve"', 'kind = "solve"\ncombine = "zip"').replace(
        "gamma0 = { log = [0.01, 1.0, 4] }\ngamma1 = { linear = [0.5, 2.0, 3] }\nformulation = [\"consistent\", \"printed\"]",
        "gamma0 = [0.01, 0.1]\ngamma1 = [0.5, 1.0]")
    out = tmp_path / "z.h5"
    run_sweep(Sweep(text), str(out), workers=1, progress=False)
    p = cli("export", str(out), "--netcdf", str(tmp_path / "z.nc"), "--grid")
    assert p.returncode == 2 and "zip" in p.stderr and len(p.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "z.nc").exists()


def test_export_grid_of_a_history_is_refused_in_one_line_naming_the_flag(tmp_path):
    from propagate.drivers.run import simulate
    from propagate.scene import parse_scene
    from tests.propagate.scenes import GRIFFITH
    h5 = tmp_path / "h.h5"
    simulate(parse_scene(GRIFFITH), out=str(h5))
    out = tmp_path / "h.nc"
    out.write_text("keep")
    p = cli("export", str(h5), "--netcdf", str(out), "--grid", "--force")
    assert p.returncode == 2 and "--grid" in p.stderr and len(p.stderr.strip().splitlines()) == 1
    assert out.read_text() == "keep"


@pytest.mark.parametrize("how", ["damaged float types", "data address beyond the end"])
def test_a_damaged_results_file_is_refused_by_resume_and_export_and_left_as_it_was(tmp_path, capsys, how):
    # a resumed sweep writes into the file: a damaged type or chunk address would crash HDF5 there
    # or fail mid-write, as the fuzz found for histories (tests/propagate/files/test_history.py)
    from propagate.cli import main
    from tests.propagate.files.test_history import _damage_bytes
    sweep = tmp_path / "w.toml"
    sweep.write_text('kind = "solve"\n[base]\nmodel = "lefm"\nnu = 0.3\n[vary]\nsigma = [0.01, 0.02, 0.03]\n')
    out = tmp_path / "r.h5"
    run_sweep(load_sweep(str(sweep)), str(out), workers=1, progress=False)
    with h5py.File(out, "r+") as f:                      # one point not done: --resume has work to do
        f["outputs/done"][2] = False
        name = "outputs/energy_release_rate"
    _damage_bytes(out, how, name)
    before = out.read_bytes()
    capsys.readouterr()
    for args in (["sweep", str(sweep), "--out", str(out), "--resume", "--quiet", "--workers", "1"],
                 ["export", str(out), "--csv", str(tmp_path / "r.csv")]):
        code = main(args)
        err = capsys.readouterr().err
        assert code == 2 and len(err.strip().splitlines()) == 1, (args, err)
        # a contiguous dataset's address past the end: HDF5 itself refuses to open it
        assert ("nonstandard layout" if how == "damaged float types" else "likely file corruption") in err, err
    assert out.read_bytes() == before and not (tmp_path / "r.csv").exists()


def _workers_on(address):
    from dask.distributed import Client
    with Client(address, timeout="20s") as c:
        return len(c.scheduler_info()["workers"])


def _warmed_on(address):
    """Whether each worker of the cluster has the sweep's warm-up plugin (WarmOnJoin)."""
    from dask.distributed import Client
    with Client(address, timeout="20s") as c:
        return sorted(c.run(lambda dask_worker: "nanofracture-warm" in dask_worker.plugins).values())


def _stored(out):
    """Points stored so far in a results file being written (0 while it is replaced or absent)."""
    try:
        return int(load_results(str(out))["done"].sum())
    except Exception:                                   # noqa: BLE001 - absent or being replaced
        return 0


#: a worker preload (``dask worker --preload FILE``): while the file ``hold`` exists, a worker evaluates
#: at most ``limit`` points after the file was made (each new file counts afresh) and then waits for
#: its removal before the next, so that a test knows a worker is busy with a task and the sweep is not
#: done; the points' values are untouched
_HOLD_PRELOAD = """
import os
import time

import propagate.studies.sweep as sweep

HOLD, LIMIT = {hold!r}, {limit}
# the worker may import a preload twice: the patch is made once, on the sweep's own function
_solve = getattr(sweep.evaluate_solve, "unheld", sweep.evaluate_solve)
_state = {{"key": None, "count": 0}}


def held(payload, point):
    try:
        st = os.stat(HOLD)
    except FileNotFoundError:
        st = None
    if st is not None:
        key = (st.st_ino, st.st_mtime_ns)
        if key != _state["key"]:
            _state["key"], _state["count"] = key, 0
        _state["count"] += 1
        while _state["count"] > LIMIT and os.path.exists(HOLD):
            time.sleep(0.01)
    return _solve(payload, point)


held.unheld = _solve
sweep.evaluate_solve = held
"""


class HandCluster:
    """A ``dask scheduler`` and ``dask worker`` processes started by hand on this host, as on a
    cluster, each worker with the hold preload (:data:`_HOLD_PRELOAD`) and any other; and the sweep
    client as ``propagate sweep --scheduler``.  ``close`` stops them all."""

    def __init__(self, tmp_path, sweep_text: str):
        self.tmp = tmp_path
        (tmp_path / "big.toml").write_text(sweep_text)
        self.hold = tmp_path / "hold"
        self.preload = tmp_path / "hold_preload.py"
        self.preload.write_text(_HOLD_PRELOAD.format(hold=str(self.hold), limit=30))
        self.dask = shutil.which("dask") or pytest.skip("dask command not installed")
        port = _free_port()
        self.address = f"tcp://127.0.0.1:{port}"
        env = {**os.environ, "DASK_DISTRIBUTED__WORKER__DAEMON": "False"}
        self.quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL, "env": env, "start_new_session": True}
        self.procs = [subprocess.Popen([self.dask, "scheduler", "--host", "127.0.0.1", "--port", str(port),
                                        "--no-dashboard"], **self.quiet)]

    def worker(self, *preloads):
        flags = [f for p in (self.preload, *preloads) for f in ("--preload", str(p))]
        self.procs.append(subprocess.Popen([self.dask, "worker", self.address, "--nworkers", "1", "--nthreads", "1",
                                            "--no-dashboard", *flags], **self.quiet))
        return self.procs[-1]

    def sweep(self, out, *flags):
        return subprocess.Popen([sys.executable, "-m", "propagate.cli", "sweep", str(self.tmp / "big.toml"),
                                 "--out", str(out), "--scheduler", self.address, "--connect-timeout", "120",
                                 "--quiet", *flags], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)

    @staticmethod
    def wait_until(condition, what, seconds=180):
        deadline = time.time() + seconds
        while not condition():
            assert time.time() < deadline, what
            time.sleep(0.05)

    def close(self):
        for proc in reversed(self.procs):
            if proc.poll() is None:
                os.killpg(proc.pid, signal.SIGTERM)
        for proc in self.procs:
            try:
                proc.wait(30)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait(30)


#: 600 points, ten to a task, stored every 0.05 s
HAND_SWEEP = SMALL.replace("{ log = [0.01, 1.0, 4] }", "{ log = [0.01, 1.0, 20] }").replace(
    "{ linear = [0.5, 2.0, 3] }", "{ linear = [0.5, 2.0, 15] }").replace("batch = 4", "batch = 10\nflush_seconds = 0.05")


@pytest.mark.slow
def test_a_cluster_started_by_hand_takes_late_workers_survives_a_killed_one_and_resumes(tmp_path):
    """Issue 29 item 6: a scheduler and workers started by hand, as on a cluster.  The sweep is
    started before any worker; one worker joins, a second joins mid-sweep, the first is killed
    (its nanny too, as a lost host) while it holds a task; the sweep ends with every point equal to
    a local run's.  A second sweep's client is interrupted and resumed against the same cluster.
    The workers hold after 30 points while a ``hold`` file exists (:data:`_HOLD_PRELOAD`), so that
    the kill and the interrupt come mid-sweep however fast or loaded the machine is; meanwhile the
    30 finished points are stored (within flush_seconds, although no other task finishes)."""
    ref = tmp_path / "ref.h5"
    run_sweep(Sweep(HAND_SWEEP), str(ref), workers=1, progress=False)
    n = len(Sweep(HAND_SWEEP).points)
    cluster = HandCluster(tmp_path, HAND_SWEEP)
    wait_until, hold = cluster.wait_until, cluster.hold
    try:
        hold.write_text("")
        out = tmp_path / "cluster.h5"
        client = cluster.sweep(out)                     # no worker yet: the sweep waits for one
        time.sleep(1.0)
        assert client.poll() is None and not out.exists()
        first = cluster.worker()
        wait_until(lambda: _stored(out) == 30, "the first worker's 30 points were not stored")
        cluster.worker()                                # joins mid-sweep
        wait_until(lambda: _workers_on(cluster.address) == 2, "the second worker did not join")
        wait_until(lambda: _warmed_on(cluster.address) == [True, True], "the late worker was not warmed")
        os.killpg(first.pid, signal.SIGKILL)            # the host is lost, nanny and worker, mid-task
        first.wait(30)
        hold.unlink()
        _, err = client.communicate(timeout=300)
        assert client.returncode == 0, err
        _same_file(ref, out)

        hold.write_text("again")                        # a new file: the survivor holds after 30 more
        resumed = tmp_path / "resumed.h5"
        client = cluster.sweep(resumed)
        wait_until(lambda: _stored(resumed) == 30, "the survivor's 30 points were not stored")
        client.send_signal(signal.SIGTERM)
        _, err = client.communicate(timeout=120)
        assert client.returncode == 130, err
        assert _stored(resumed) == 30 < n
        hold.unlink()
        client = cluster.sweep(resumed, "--resume")
        _, err = client.communicate(timeout=300)
        assert client.returncode == 0, err
        _same_file(ref, resumed)
    finally:
        cluster.close()


@pytest.mark.slow
def test_a_worker_of_other_sources_joining_mid_sweep_stops_it_in_one_line_and_a_resume_finishes_it(tmp_path):
    """A worker whose sources differ (a preload changes its digest: :func:`code_digest`) joins after
    the start check: its first task refuses, the sweep stops with exit 2 and one line naming the
    cause and the resume, the finished points are kept; without it, ``--resume`` finishes the sweep
    equal to a local run."""
    ref = tmp_path / "ref.h5"
    run_sweep(Sweep(HAND_SWEEP), str(ref), workers=1, progress=False)
    other = tmp_path / "other_sources.py"
    other.write_text("import propagate.studies.sweep as sweep\nsweep.code_digest = lambda: 'another checkout'\n")
    cluster = HandCluster(tmp_path, HAND_SWEEP)
    try:
        cluster.hold.write_text("")
        out = tmp_path / "cluster.h5"
        client = cluster.sweep(out)
        sound = cluster.worker()
        cluster.wait_until(lambda: _stored(out) == 30, "the first worker's 30 points were not stored")
        cluster.worker(other)                           # joins: takes the next task and refuses it
        _, err = client.communicate(timeout=300)
        lines = err.strip().splitlines()
        assert client.returncode == 2 and len(lines) == 1, err
        assert "runs other sources" in lines[0] and "another checkout" in lines[0] and "--resume" in lines[0]
        assert 30 <= _stored(out) < len(Sweep(HAND_SWEEP).points)
        os.killpg(cluster.procs[-1].pid, signal.SIGKILL)
        cluster.procs[-1].wait(30)
        cluster.hold.unlink()
        client = cluster.sweep(out, "--resume")
        _, err = client.communicate(timeout=300)
        assert client.returncode == 0, err
        _same_file(ref, out)
        assert sound.poll() is None
    finally:
        cluster.close()
