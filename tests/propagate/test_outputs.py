"""Regression tests of what a user sees: scenes changed through the API, admissibility judged at
the actual load, bounded resolutions, one overwrite policy, versions and clean errors."""

import dataclasses
import json
import math
import subprocess
import sys

import numpy as np
import pytest

from propagate.cli import main
from propagate.drivers.run import resume, simulate
from propagate.files.history import load
from propagate.scene import SceneError, parse_scene
from tests.propagate.scenes import CCTS, SINGULAR


def cli(*args):
    return subprocess.run([sys.executable, "-m", "propagate.cli", *args], capture_output=True, check=False,
                          text=True, timeout=300)


def test_scene_replace_regenerates_text_so_history_and_resume_use_the_new_parameters(tmp_path):
    base = parse_scene(CCTS)
    new = base.replace({"surface.gamma0": 0.2})
    assert new.gamma0 == 0.2 and parse_scene(new.text).gamma0 == 0.2
    assert base.replace(surface={"gamma0": 0.2}).text == new.text
    direct = simulate(new)
    out = tmp_path / "h.h5"
    simulate(new, out=str(out))
    stored = load(str(out))
    assert parse_scene(stored.scene_text).gamma0 == 0.2
    assert np.array_equal(stored.steps["dissipation_total"], direct.steps["dissipation_total"])
    # resume from a cut file continues with the new parameters
    import h5py
    with h5py.File(out, "r+") as f:
        for d in f["steps"].values():
            d.resize((3,))
        for k in ("opening", "face_x1", "curvature", "stress_ahead"):
            f["profiles"][k].resize((3, f["profiles"][k].shape[1]))
        ev = f["events"][...]
        f["events"].resize((int(np.count_nonzero(ev["step"] < 3)),))
    got = resume(str(out))
    assert np.array_equal(got.steps["dissipation_total"], direct.steps["dissipation_total"])


def test_dataclasses_replace_is_refused_naming_the_field_and_scene_from_dict_validates():
    base = parse_scene(CCTS)
    with pytest.raises(SceneError, match="gamma0.*Scene.replace"):
        simulate(dataclasses.replace(base, gamma0=0.2))
    with pytest.raises(SceneError, match="surface.gamma0"):
        base.replace({"surface.gamma0": -1.0})
    import tomllib
    raw = tomllib.loads(CCTS)
    assert type(base).from_dict(raw).gamma0 == base.gamma0


def test_printed_scene_is_not_inadmissible_at_zero_load_and_quotes_the_opening_at_the_actual_load():
    text = SINGULAR.replace("values = [0.02]", "values = [0.0, 0.02]")
    h = simulate(parse_scene(text))
    ev = h.first_event("interpenetration")
    assert ev is not None and ev.load == 0.02 and ev.step > 0
    assert "at load 0.02" in ev.message
    u2 = float(ev.message.split("u2 = ")[1].split(" <")[0])
    step0 = h.steps["load"] == 0.0
    assert np.all(h.profiles["opening"][step0] == 0.0)
    first = int(np.nonzero(h.steps["load"] > 0)[0][0])
    # the quoted opening is the dimensional minimum at that load (the stored profile is coarser)
    assert u2 < 0 and u2 <= np.min(h.profiles["opening"][first]) * (1 - 1e-9) + 1e-15


@pytest.mark.slow
def test_unreachable_scheduler_leaves_no_file_so_the_retry_is_not_refused(tmp_path):
    from tests.propagate.studies.test_sweep import SMALL
    (tmp_path / "s.toml").write_text(SMALL)
    out = tmp_path / "r.h5"
    p = cli("sweep", str(tmp_path / "s.toml"), "--out", str(out), "--scheduler", "tcp://127.0.0.1:1",
            "--connect-timeout", "2", "--quiet")
    assert p.returncode == 2 and "--scheduler" in p.stderr and len(p.stderr.strip().splitlines()) == 1
    assert sorted(x.name for x in tmp_path.iterdir()) == ["s.toml"]


def test_opening_is_zero_outside_the_crack():
    from quasistatic import solve
    for model, kw in (("lefm", {}), ("constant", {"gamma0": 0.1}), ("curvature", {"gamma0": 0.1, "gamma1": 1.0})):
        sol = solve(model, nu=0.33, sigma=0.02, **kw)
        assert np.all(sol.opening([-3.0, -1.0, 1.0, 2.0]) == 0.0), model
        assert sol.opening([0.0])[0] > 0


@pytest.mark.parametrize("args,needle", [
    (["replay", "H5", "--rrd", "EXISTING.rrd"], "--force"),
    (["plot", "H5", "--out", "PLOTS"], "--force"),
    (["run", "SCENE", "--out", "x.txt"], ".h5"),
])
def test_one_overwrite_and_suffix_policy_for_every_output(tmp_path, args, needle, capsys):
    scene = tmp_path / "s.toml"
    scene.write_text(CCTS)
    h5 = tmp_path / "h.h5"
    simulate(parse_scene(CCTS), out=str(h5))
    (tmp_path / "EXISTING.rrd").write_bytes(b"keep")
    (tmp_path / "PLOTS").mkdir()
    (tmp_path / "PLOTS" / "profiles.png").write_bytes(b"keep")
    sub = {"H5": str(h5), "SCENE": str(scene), "EXISTING.rrd": str(tmp_path / "EXISTING.rrd"),
           "PLOTS": str(tmp_path / "PLOTS"), "x.txt": str(tmp_path / "x.txt")}
    code = main([sub.get(a, a) for a in args] + (["--quiet"] if args[0] == "run" else []))
    err = capsys.readouterr().err
    assert code == 2 and needle in err and len(err.strip().splitlines()) == 1, err
    assert (tmp_path / "EXISTING.rrd").read_bytes() == b"keep"
    assert (tmp_path / "PLOTS" / "profiles.png").read_bytes() == b"keep"
    assert not (tmp_path / "x.txt").exists()
    if args[0] in ("replay", "plot"):
        assert main([sub.get(a, a) for a in args] + ["--force"]) == 0


def test_version_grammar_and_internal_errors_have_their_own_exit_code(tmp_path, capsys, monkeypatch):
    p = cli("--version")
    assert p.returncode == 0 and "nanofracture" in p.stdout
    scene = tmp_path / "s.toml"
    scene.write_text(CCTS.replace("steps = 21", "steps = 2.5"))
    assert main(["run", str(scene), "--quiet"]) == 2
    assert "must be an integer" in capsys.readouterr().err
    import propagate.cli as c

    def boom(args):
        raise RuntimeError("simulated bug")
    monkeypatch.setattr(c, "cmd_info", boom)
    parser = c.build_parser()
    monkeypatch.setattr(c, "build_parser", lambda: parser)
    for action in parser._subparsers._group_actions[0].choices.values():
        if action.prog.endswith("info"):
            action.set_defaults(func=boom)
    assert main(["info", "x.h5"]) == c.INTERNAL_ERROR
    err = capsys.readouterr().err
    assert "internal error: RuntimeError: simulated bug" in err and len(err.strip().splitlines()) == 1


def test_xarray_opens_steps_and_profiles_with_named_shared_dimensions_and_cf_units(tmp_path):
    """h5netcdf reads the HDF5 dimension scales: named dims and coordinates, parseable units from
    the scene's [units], booleans as booleans; to_xarray and export --netcdf agree with it."""
    xr = pytest.importorskip("xarray")
    pytest.importorskip("h5netcdf")
    from tests.propagate.drivers.test_dynamics import GLASS
    out = tmp_path / "g.h5"
    hist = simulate(parse_scene(GLASS.replace("outputs = 101", "outputs = 11")), out=str(out))
    steps = xr.open_dataset(out, group="steps", engine="h5netcdf", phony_dims="sort")
    prof = xr.open_dataset(out, group="profiles", engine="h5netcdf", phony_dims="sort")
    assert set(steps.dims) == {"step"} and np.array_equal(steps["step"], hist.steps["step"])
    assert steps["load"].attrs["units"] == "Pa" and steps["half_length"].attrs["units"] == "m"
    assert steps["driving_force"].attrs["units"] == "Pa m" and steps["work"].attrs["units"] == "Pa m2"
    assert steps["speed"].attrs["units"] == "m s-1" and steps["time"].attrs["units"] == "s"
    assert steps["moving"].dtype == bool and "long_name" in steps["load"].attrs
    assert prof["opening"].dims == ("step", "x") and prof["stress_ahead"].dims == ("step", "ahead_r")
    assert np.array_equal(prof["opening"].values, hist.profiles["opening"])
    ds = load(str(out)).to_xarray()
    assert np.array_equal(ds["opening"].values, prof["opening"].values)
    # time is a coordinate of a dynamic run (issue 30), with its units: the profiles index by it
    assert "time" in ds.coords and ds["time"].attrs["units"] == "s"
    by_time = ds.swap_dims(step="time")
    assert np.array_equal(by_time["half_length"].values, hist.steps["half_length"])
    assert by_time["opening"].dims == ("time", "x")
    assert ds["load"].attrs["units"] == "Pa" and "scene" in ds.attrs
    nc = tmp_path / "g.nc"
    assert main(["export", str(out), "--netcdf", str(nc)]) == 0
    back = xr.open_dataset(nc, engine="h5netcdf")
    assert np.array_equal(back["half_length"].values, hist.steps["half_length"])


def test_export_csv_has_units_in_the_header_and_round_trips_the_steps(tmp_path):
    import csv
    out = tmp_path / "h.h5"
    hist = simulate(parse_scene(CCTS), out=str(out))
    path = tmp_path / "h.csv"
    assert main(["export", str(out), "--csv", str(path)]) == 0
    with open(path) as fh:
        rows = list(csv.reader(fh))
    header = rows[0]
    assert header[0] == "step" and "load [1]" in header
    col = header.index("load [1]")
    assert np.array_equal([float(r[col]) for r in rows[1:]], hist.steps["load"])
    assert main(["export", str(out), "--csv", str(path)]) == 2       # exists: --force needed


def test_export_and_field_take_one_format_their_usage_says_so_and_both_are_refused_in_one_line(tmp_path):
    out = tmp_path / "h.h5"
    simulate(parse_scene(CCTS), out=str(out))
    usage = cli("export", "--help").stdout
    assert "[--csv OUT.csv | --netcdf OUT.nc]" in " ".join(usage.split())
    assert "[--step STEP | --time TIME]" in " ".join(cli("field", "--help").stdout.split())
    p = cli("export", str(out), "--csv", str(tmp_path / "a.csv"), "--netcdf", str(tmp_path / "a.nc"))
    assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1
    assert "--csv" in p.stderr and "--netcdf" in p.stderr and "Traceback" not in p.stderr
    assert not (tmp_path / "a.csv").exists() and not (tmp_path / "a.nc").exists()


def test_history_carries_provenance_units_and_notes(tmp_path):
    out = tmp_path / "h.h5"
    simulate(parse_scene(CCTS.replace("[material]", '[units]\nlength = "nm"\n\n[material]')), out=str(out))
    meta = load(str(out)).meta
    for k in ("software_version", "numpy_version", "scipy_version", "h5py_version", "rerun_version",
              "platform", "command_line", "git_revision", "wall_time_s"):
        assert k in meta, k
    assert meta["units_length"] == "nm" and meta["units_stress"] == "1" and meta["wall_time_s"] > 0
    assert load(str(out)).notes == [n for n in parse_scene(CCTS).notes]
    p = cli("info", str(out), "--json")
    info = json.loads(p.stdout)
    assert info["units_length"] == "nm" and info["git_revision"]


def test_to_dataframe_has_the_steps_indexed_by_step_with_units():
    pytest.importorskip("pandas")
    hist = simulate(parse_scene(CCTS))
    df = hist.to_dataframe()
    assert list(df.index) == list(hist.steps["step"]) and df["grew"].dtype == bool
    assert math.isclose(df["load"].iloc[-1], hist.steps["load"][-1]) and df.attrs["units"]["load"] == "1"


@pytest.mark.parametrize("command", [["export", "--csv"], ["plot"], ["info"]])
def test_a_history_whose_format_attribute_is_an_array_is_refused_in_one_line(tmp_path, command):
    """Found by the crafted-history fuzzing: a root ``format`` holding an array made the sweep check
    compare an array with a string (exit 3, an internal error); it is a damaged history: exit 2."""
    import h5py
    path = tmp_path / "h.h5"
    simulate(parse_scene(CCTS), out=str(path))
    with h5py.File(path, "r+") as f:
        f.attrs["format"] = np.array([0, 1, 2])
    before = path.read_bytes()
    extra = [str(tmp_path / "o.csv")] if command[0] == "export" else []
    p = cli(command[0], str(path), *command[1:], *extra)
    assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1 and "Traceback" not in p.stderr
    assert path.read_bytes() == before and not (tmp_path / "o.csv").exists()
