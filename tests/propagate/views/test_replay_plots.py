"""rerun recordings read back with rerun's own reader; PNG figures."""

import subprocess
import sys

import numpy as np
import pytest

from propagate.drivers.run import simulate
from propagate.files.history import load
from propagate.scene import parse_scene
from tests.propagate.scenes import CCTS, GRIFFITH

PER_STEP = ["/crack/upper", "/crack/lower", "/crack/tips", "/stress/ahead", "/history/half_length",
            "/history/load", "/history/tip_stress", "/history/dissipation_total", "/history/tip_energy_flux"]


def cli(*args):
    return subprocess.run([sys.executable, "-m", "propagate.cli", *args], capture_output=True, check=False, text=True,
                          timeout=300)


def read_rrd(path):
    """entity path -> (steps, list of component columns) by rerun.chunk.RrdReader(...).store()."""
    import rerun.chunk as rc
    out = {}
    for chunk in rc.RrdReader(str(path)).store().stream():
        rb = chunk.to_record_batch()
        names = rb.schema.names
        cols = {n: rb.column(n).to_pylist() for n in names if ":" in n}
        steps = rb.column("step").to_pylist() if "step" in names else [None] * chunk.num_rows
        entry = out.setdefault(chunk.entity_path, {"step": [], **{n: [] for n in cols}})
        entry["step"] += steps
        for n, v in cols.items():
            entry.setdefault(n, []).extend(v)
    return out


@pytest.fixture(scope="module")
def history(tmp_path_factory):
    d = tmp_path_factory.mktemp("rp")
    out = d / "h.h5"
    simulate(parse_scene(CCTS), out=str(out))
    return out, load(str(out))


def test_replay_recording_has_entities_one_row_per_step_and_history_values(history, tmp_path):
    h5, hist = history
    rrd = tmp_path / "r.rrd"
    p = cli("replay", str(h5), "--rrd", str(rrd), "--exaggeration", "100")
    assert p.returncode == 0, p.stderr
    data = read_rrd(rrd)
    n = len(hist)
    for path in PER_STEP:
        assert path in data, sorted(data)
        assert sorted(data[path]["step"]) == list(range(n)), path
    for k in ("half_length", "load", "tip_stress", "dissipation_total", "tip_energy_flux"):
        e = data[f"/history/{k}"]
        vals = np.array([v[0] for v in e["Scalars:scalars"]])[np.argsort(e["step"])]
        assert np.allclose(vals, hist.steps[k], rtol=1e-15, atol=0), k
    up = data["/crack/upper"]
    last = up["LineStrips2D:strips"][int(np.argmax(up["step"]))][0]
    pts = np.array(last)
    assert np.allclose(pts[:, 0], hist.profiles["face_x1"][-1], rtol=1e-6)
    assert np.allclose(pts[:, 1], 100 * hist.profiles["opening"][-1], rtol=1e-6, atol=1e-12)
    kinds = [t[0].split(":")[0] for t in data["/events"]["TextLog:text"]]
    assert kinds == [e.kind for e in hist.events]
    assert "x100" in data["/crack/exaggeration"]["TextDocument:text"][0][0]


def test_live_rerun_recording_matches_replay(tmp_path):
    scene = tmp_path / "s.toml"
    scene.write_text(CCTS)
    live = tmp_path / "live.rrd"
    p = cli("run", str(scene), "--out", str(tmp_path / "h.h5"), "--rerun", str(live), "--quiet",
            "--exaggeration", "10")
    assert p.returncode == 0, p.stderr
    rep = tmp_path / "rep.rrd"
    assert cli("replay", str(tmp_path / "h.h5"), "--rrd", str(rep), "--exaggeration", "10").returncode == 0
    a, b = read_rrd(live), read_rrd(rep)
    for path in PER_STEP:
        assert sorted(a[path]["step"]) == sorted(b[path]["step"])
    assert a["/history/tip_stress"]["Scalars:scalars"] == b["/history/tip_stress"]["Scalars:scalars"]


def test_spawn_without_display_says_how_to_open(history, tmp_path, monkeypatch):
    h5, _ = history
    p = subprocess.run([sys.executable, "-m", "propagate.cli", "replay", str(h5), "--rrd",
                        str(tmp_path / "x.rrd"), "--spawn"], capture_output=True, check=False, text=True,
                       env={k: v for k, v in __import__("os").environ.items()
                            if k not in ("DISPLAY", "WAYLAND_DISPLAY")})
    assert p.returncode == 0 and "rerun " in p.stdout and (tmp_path / "x.rrd").exists()


def _pixels(path):
    import matplotlib.image as mpimg
    return mpimg.imread(str(path))


def test_plots_exist_are_nontrivial_and_differ_between_runs(history, tmp_path):
    h5, _ = history
    other = tmp_path / "g.h5"
    simulate(parse_scene(GRIFFITH), out=str(other))
    outs = []
    for src, d in ((h5, tmp_path / "a"), (other, tmp_path / "b")):
        p = cli("plot", str(src), "--out", str(d))
        assert p.returncode == 0, p.stderr
        outs.append(d)
    for name in ("profiles.png", "half_length.png", "r_curve.png", "release_rate.png", "dissipation.png"):
        a, b = _pixels(outs[0] / name), _pixels(outs[1] / name)
        assert a.std() > 0.01 and b.std() > 0.01, name          # not blank
        assert a.shape != b.shape or not np.array_equal(a, b), name
    # the figure set follows the criterion: the tip stress against its threshold for ccts, the
    # driving force against the resistance for griffith; LEFM draws no (NaN) curvature panel
    assert (outs[0] / "tip_stress.png").exists() and not (outs[0] / "driving_force.png").exists()
    assert (outs[1] / "driving_force.png").exists() and not (outs[1] / "tip_stress.png").exists()
    assert _pixels(outs[1] / "profiles.png").shape[0] < _pixels(outs[0] / "profiles.png").shape[0]
    # no flat figure (issue 30): LEFM's K / (sigma sqrt(pi a)) is identically 1, the curvature model's varies
    assert (outs[0] / "stress_intensity.png").exists() and not (outs[1] / "stress_intensity.png").exists()


def test_profiles_are_drawn_at_the_events_and_titles_are_plain_text(tmp_path):
    from propagate.views.plots import plot_history, selected_steps
    h = simulate(parse_scene(GRIFFITH))
    chosen = set(selected_steps(h).tolist())
    assert {e.step for e in h.events if e.kind in ("initiation", "unstable_growth")} <= chosen
    assert plot_history(h, str(tmp_path), title="$$ a mathtext trap $")         # no ParseException


def test_sweep_heat_map_refuses_categorical_axes_and_draws_booleans_in_two_colours(tmp_path):
    from propagate.views.plots import PlotError, plot_sweep
    res = {"kind": "solve", "inputs": {"gamma0": np.array([0.1, 0.1, 1.0, 1.0]), "gamma1": np.array([0.1, 1.0, 0.1, 1.0]),
                                       "formulation": np.array(["printed"] * 4)},
           "outputs": {"admissible": np.array([1.0, 0.0, 1.0, 1.0]), "tip_curvature": np.array([1.0, 2.0, 3.0, 1e6])}}
    with pytest.raises(PlotError, match="categorical"):
        plot_sweep(res, str(tmp_path), "admissible", "formulation", "gamma1")
    path = plot_sweep(res, str(tmp_path), "admissible", "gamma0", "gamma1")[0]
    img = np.round(_pixels(path)[..., :3] * 255).astype(int)
    colours = {tuple(int(v) for v in c) for c in img.reshape(-1, 3)}
    assert (217, 95, 2) in colours and (27, 158, 119) in colours            # false, true


def test_a_sweep_map_marks_where_auto_switches_method_as_the_solves_themselves_report(tmp_path):
    """The method at each point of a solve sweep, read off the auto rule without solving, is the
    ``Solution.method`` of the solve itself; a map across the switch draws its line and names both
    methods, and a slice with one method draws neither."""
    from propagate.views.plots import auto_methods, plot_sweep
    from quasistatic import solve
    g0, g1 = np.meshgrid([0.01, 0.1, 1.0], [0.001, 0.01, 1.0])
    sweep = 'kind = "solve"\n[base]\nmodel = "curvature"\nnu = 0.33\nsigma = 0.02\ntol = 1e-6\n'
    res = {"kind": "solve", "sweep": sweep,
           "inputs": {"gamma0": g0.ravel(), "gamma1": g1.ravel(), "formulation": np.array(["consistent"] * 9)},
           "outputs": {"condition_number": np.arange(1.0, 10.0)}}
    methods = auto_methods(res)
    truth = [solve("curvature", nu=0.33, sigma=0.02, gamma0=float(a), gamma1=float(b), tol=1e-6).method
             for a, b in zip(g0.ravel(), g1.ravel(), strict=True)]
    assert list(methods) == truth and {"galerkin", "hp"} <= set(truth)
    assert plot_sweep(res, str(tmp_path), "condition_number", "gamma0", "gamma1")      # draws through
    import matplotlib.pyplot as plt

    from propagate.views.plots import _mark_method_switch
    grid = methods.reshape(3, 3).astype(object)
    for chosen, drawn in ((grid, {"galerkin", "hp"}), (np.full((3, 3), "galerkin", dtype=object), set())):
        fig, ax = plt.subplots()
        _mark_method_switch(ax, np.array([0.01, 0.1, 1.0]), np.array([0.001, 0.01, 1.0]), chosen)
        assert {txt.get_text() for txt in ax.texts} == drawn
        assert bool(ax.collections) == bool(drawn)           # the contour between the methods' cells
        plt.close(fig)


@pytest.mark.parametrize("args,needle", [
    (["replay", "missing.h5"], "not found"),
    (["replay", "H5", "--rrd", "/nonexistent/dir/x.rrd"], "does not exist"),
    (["replay", "H5", "--rrd", "x.txt"], ".rrd"),
    (["replay", "H5", "--exaggeration", "-1"], "exaggeration"),
    (["plot", "missing.h5"], "not found"),
])
def test_replay_plot_bad_input_exit_2(history, args, needle):
    h5, _ = history
    p = cli(*[str(h5) if a == "H5" else a for a in args])
    assert p.returncode == 2 and needle in p.stderr and "Traceback" not in p.stderr


def test_singular_set_map_png_marks_the_points_of_singular_points(tmp_path):
    from propagate.views.plots import plot_singular_set
    from quasistatic import singular_points
    path = tmp_path / "s.png"
    found = plot_singular_set(str(path), gamma1_range=(0.5, 2.0), gamma0_max=3.0, count=4, terms=128)
    assert _pixels(path).std() > 0.01
    g1 = min(found)
    assert np.array_equal(found[g1], singular_points(g1, 0.33, (0.0, 3.0), terms=128))
    assert found[1.0 if 1.0 in found else g1].size >= 1


def test_dynamic_recording_has_a_time_timeline_speed_and_energy_series(tmp_path):
    """A dynamic history replays with a real ``time`` timeline whose values are the stored times,
    ``v / c_R`` per output and every finite budget term; its plots include time.png and energy.png."""
    import rerun.chunk as rc

    from propagate.drivers.run import simulate as run
    from tests.propagate.drivers.test_dynamics import NANO
    h5 = tmp_path / "d.h5"
    hist = run(parse_scene(NANO.replace("outputs = 201", "outputs = 21")), out=str(h5))
    rrd = tmp_path / "d.rrd"
    assert cli("replay", str(h5), "--rrd", str(rrd)).returncode == 0
    data = read_rrd(rrd)
    e = data["/history/speed_ratio"]
    vals = np.array([v[0] for v in e["Scalars:scalars"]])[np.argsort(e["step"])]
    assert np.allclose(vals, hist.steps["speed_ratio"], rtol=1e-15, atol=0)
    for k in ("work", "surface_energy", "dissipated", "budget_residual"):
        assert f"/energy/{k}" in data, sorted(data)
    times = []
    for chunk in rc.RrdReader(str(rrd)).store().stream():
        if chunk.entity_path == "/history/speed_ratio":
            rb = chunk.to_record_batch()
            times += [t.total_seconds() if hasattr(t, "total_seconds") else t / 1e9
                      for t in rb.column("time").to_pylist()]
    assert np.allclose(sorted(times), hist.steps["time"], rtol=1e-9, atol=1e-9)
    p = cli("plot", str(h5), "--out", str(tmp_path / "plots"))
    assert p.returncode == 0, p.stderr
    for name in ("time.png", "energy.png"):
        assert _pixels(tmp_path / "plots" / name).std() > 0.01


def test_replay_has_no_wall_clock_the_scene_document_and_the_live_default_exaggeration(history, tmp_path):
    import rerun.chunk as rc
    h5, hist = history
    rrd = tmp_path / "r.rrd"
    assert cli("replay", str(h5), "--rrd", str(rrd)).returncode == 0
    timelines = set()
    for chunk in rc.RrdReader(str(rrd)).store().stream():
        timelines |= {n for n in chunk.to_record_batch().schema.names if ":" not in n}
    assert "log_time" not in timelines and "load" not in timelines and "step" in timelines
    data = read_rrd(rrd)
    assert data["/scene"]["TextDocument:text"][0][0] == hist.scene_text
    for k in ("critical_load", "driving_force"):
        e = data[f"/history/{k}"]
        vals = np.array([v[0] for v in e["Scalars:scalars"]])[np.argsort(e["step"])]
        assert np.allclose(vals, hist.steps[k], rtol=1e-15, atol=0, equal_nan=True), k
    scene = tmp_path / "s.toml"
    scene.write_text(CCTS)
    live = tmp_path / "live.rrd"
    assert cli("run", str(scene), "--rerun", str(live), "--quiet").returncode == 0
    factor = read_rrd(live)["/crack/exaggeration"]["TextDocument:text"][0][0]
    assert factor == data["/crack/exaggeration"]["TextDocument:text"][0][0]


def test_replay_with_stress_maps_logs_one_image_per_step_on_the_runs_colour_scale(tmp_path, history):
    """Issue 28: ``--stress-map`` logs the sigma22 map of every step (LEFM here) at field/sigma22, one
    image per step, the maps changing with the load; a curvature history's too (faces with shear,
    docs/planefield.md (F13)); and a body-force history's (F19)-(F22)."""
    from propagate.views.replay import MAP_POINTS, stress_maps
    h5 = tmp_path / "g.h5"
    hist = simulate(parse_scene(GRIFFITH), out=str(h5))
    rrd = tmp_path / "m.rrd"
    p = cli("replay", str(h5), "--rrd", str(rrd), "--stress-map")
    assert p.returncode == 0, p.stderr
    entry = read_rrd(rrd)["/field/sigma22"]
    assert sorted(entry["step"]) == list(range(len(hist)))
    maps = stress_maps(hist, parse_scene(hist.scene_text))
    assert maps.shape == (len(hist), 2 * MAP_POINTS - 1, 2 * MAP_POINTS, 3) and maps.dtype == np.uint8
    assert len({maps[i].tobytes() for i in range(len(hist))}) > 1          # the maps change with the load
    h5c, curv = history
    p = cli("replay", str(h5c), "--rrd", str(tmp_path / "c.rrd"), "--stress-map")
    assert p.returncode == 0, p.stderr
    assert sorted(read_rrd(tmp_path / "c.rrd")["/field/sigma22"]["step"]) == list(range(len(curv)))
    # the body-force model's too (docs/planefield.md (F19)-(F22))
    from tests.propagate.scene.test_scene_potentials import EXPO
    text = CCTS.replace('kind = "ccts"\nsigma_crit = 0.003', 'kind = "ccts"\nstress = "face"\nsigma_crit = 0.003')
    text = text.replace("[crack]", f"[body_force]\npotential = {EXPO}\n[crack]").replace("tol = 1e-8", "tol = 1e-6")
    body = simulate(parse_scene(text.replace("stop = 0.02\nsteps = 21", "stop = 0.004\nsteps = 2")),
                    out=str(tmp_path / "b.h5"))
    p = cli("replay", str(tmp_path / "b.h5"), "--rrd", str(tmp_path / "b.rrd"), "--stress-map")
    assert p.returncode == 0, p.stderr
    assert sorted(read_rrd(tmp_path / "b.rrd")["/field/sigma22"]["step"]) == list(range(len(body)))


def test_stress_maps_of_several_cracks_and_of_a_row_show_the_ligaments_bright():
    """``replay --stress-map`` of two cracks (issue 27): one image per step on a grid over every tip;
    at the first step of growth the ligament is the brightest on the line and the traction-free faces
    the darkest; a row's maps show the ligaments to the images at both ends."""
    from propagate import simulate
    from propagate.scene import parse_scene
    from propagate.views.replay import stress_maps
    from tests.propagate.drivers.test_collinear_growth import PAIR, scene
    sc = parse_scene(scene(PAIR, steps=6))
    hist = simulate(sc)
    maps = stress_maps(hist, sc, points=21)
    assert maps.shape == (len(hist), 41, 42, 3) and maps.dtype == np.uint8
    first = int(np.argmax(hist.steps["grew"]))                   # still the initial pair, loaded
    middle = maps[first, 20].astype(float).sum(axis=-1)        # the row y = 0
    # the ligament (the two pixels about x = 0) is at the top of the colour scale, the faces at its bottom
    assert middle[20] == middle[21] == middle.max() and middle[15] == middle.min()
    row = parse_scene(scene("[crack]\na0 = 1.0\nda = 0.02\nrow = \"periodic\"\nperiod = 3.0\n", steps=3))
    grown = simulate(row)
    maps = stress_maps(grown, row, points=11)
    loaded = int(np.argmax(grown.steps["load"] > 0))           # the initial row, loaded
    line = maps[loaded, 10].astype(float).sum(axis=-1)         # x over the run's span, tips at +-1
    # the ligaments to the images (1 < |x| < 2) are bright, the faces at the centre the darkest
    assert line[10] == line.min() < min(line[2:6].max(), line[16:20].max())
