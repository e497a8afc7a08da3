"""Scene files: every bad input gets exit code 2, one clear line naming the problem, no file written."""

import os

import numpy as np
import pytest

from propagate.cli import main
from tests.propagate.scenes import CCTS


def mutate(old, new):
    assert old in CCTS, old
    return CCTS.replace(old, new, 1)


CASES = [
    ("missing section", CCTS.replace("[material]\nE = 1.0\nnu = 0.33\n", ""), "material"),
    ("missing key", mutate("E = 1.0\n", ""), "material.E"),
    ("unknown key", mutate("gamma1 = 1.0", "gamma1 = 1.0\ngamma2 = 3.0"), "surface.gamma2"),
    ("unknown section", CCTS + "\n[extra]\nx = 1\n", "extra"),
    ("wrong type", mutate("E = 1.0", 'E = "one"'), "material.E"),
    ("bool as number", mutate("E = 1.0", "E = true"), "material.E"),
    ("nan", mutate("E = 1.0", "E = nan"), "material.E"),
    ("inf", mutate("da = 0.01", "da = inf"), "crack.da"),
    ("negative length", mutate("a0 = 1.0", "a0 = -1.0"), "crack.a0"),
    ("zero advance", mutate("da = 0.01", "da = 0.0"), "crack.da"),
    ("nu too large", mutate("nu = 0.33", "nu = 0.5"), "material.nu"),
    ("empty ramp", mutate("start = 0.0\nstop = 0.02\nsteps = 21", "values = []"), "load.values"),
    ("non-monotone ramp", mutate("start = 0.0\nstop = 0.02\nsteps = 21", "values = [0.01, 0.005]"),
     "non-decreasing"),
    ("nan in values", mutate("start = 0.0\nstop = 0.02\nsteps = 21", "values = [0.01, nan]"), "load.values[1]"),
    ("reversed ramp", mutate("stop = 0.02", "stop = -0.02"), "load.stop"),
    ("one-level ramp", mutate("steps = 21", "steps = 1"), "load.steps"),
    ("absurd steps", mutate("steps = 21", "steps = 1000000000"), "load.steps"),
    ("absurd max_steps", mutate("max_half_length = 1.1", "max_half_length = 1.1\nmax_steps = 1000000000000"),
     "stop.max_steps"),
    ("ramp and values", mutate("steps = 21", "steps = 21\nvalues = [0.1]"), "not both"),
    ("closing load", mutate("start = 0.0", "start = -0.01"), "load"),
    ("unknown criterion", mutate('kind = "ccts"', 'kind = "magic"'), "criterion.kind"),
    ("ccts on constant", mutate('model = "curvature"', 'model = "constant"').replace("gamma1 = 1.0\n", ""),
     "ccts"),
    ("energy without rho_Gc", mutate('kind = "ccts"\nsigma_crit = 0.003\nrho_Gc = 0.09', 'kind = "energy"'),
     "criterion.rho_Gc"),
    ("sigma_crit under energy", mutate('kind = "ccts"', 'kind = "energy"'), "criterion.sigma_crit"),
    ("max below a0", mutate("max_half_length = 1.1", "max_half_length = 0.5"), "max_half_length"),
    ("bad tol", mutate("tol = 1e-8", "tol = 2.0"), "numerics.tol"),
    ("tol and terms", mutate("tol = 1e-8", "tol = 1e-8\nterms = 32"), "not both"),
    ("bad method", mutate("tol = 1e-8", 'tol = 1e-8\nmethod = "fast"'), "numerics.method"),
    ("method of another model", mutate("tol = 1e-8", 'tol = 1e-8\nmethod = "chebyshev"'), "numerics.method"),
    ("hp with the printed sign", mutate("tol = 1e-8", 'tol = 1e-8\nmethod = "hp"').replace(
        "gamma1 = 1.0", 'gamma1 = 1.0\nformulation = "printed"'), "numerics.method 'hp'"),
    ("nodes without spline", mutate("tol = 1e-8", "nodes = 30"), "numerics.nodes"),
    ("terms with spline", mutate("tol = 1e-8", 'terms = 30\nmethod = "spline"'), "numerics.terms"),
    ("too few nodes", mutate("tol = 1e-8", 'nodes = 3\nmethod = "spline"'), "numerics.nodes"),
    ("resolution the solver refuses", mutate("tol = 1e-8", "terms = 1"), "terms"),
    ("not toml", "this is [not toml", "TOML"),
    ("section as value", "material = 3\n" + CCTS.replace("[material]\nE = 1.0\nnu = 0.33\n", ""), "material"),
    ("profile points", mutate("profile_points = 21", "profile_points = 2"), "output.profile_points"),
    ("averaged without distance", mutate("sigma_crit = 0.003", 'sigma_crit = 0.003\nstress = "averaged"'),
     "criterion.distance"),
    ("zero distance", mutate("sigma_crit = 0.003", 'sigma_crit = 0.003\nstress = "averaged"\ndistance = 0'),
     "criterion.distance"),
    ("negative distance", mutate("sigma_crit = 0.003", 'sigma_crit = 0.003\nstress = "averaged"\ndistance = -1'),
     "criterion.distance"),
    ("distance without averaged", mutate("sigma_crit = 0.003", "sigma_crit = 0.003\ndistance = 0.1"),
     "criterion.distance"),
    ("unknown stress", mutate("sigma_crit = 0.003", 'sigma_crit = 0.003\nstress = "peak"'), "criterion.stress"),
    ("linearisation under ccts", mutate("sigma_crit = 0.003", 'sigma_crit = 0.003\nlinearisation = "full"'),
     "criterion.linearisation"),
    ("bad linearisation", mutate('kind = "ccts"\nsigma_crit = 0.003', 'kind = "energy"\nlinearisation = "second"'),
     "criterion.linearisation"),
    ("zero strain threshold", mutate("max_half_length = 1.1", "max_half_length = 1.1\nlarge_strain = 0"),
     "stop.large_strain"),
    ("negative strain threshold", mutate("max_half_length = 1.1", "max_half_length = 1.1\nlarge_strain = -0.1"),
     "stop.large_strain"),
    # issue 25: inputs that ended in internal errors
    ("a length beyond the solver's range", mutate("a0 = 1.0", "a0 = 1e-200").replace(
        "da = 0.01", "da = 1e-202").replace("max_half_length = 1.1", "max_half_length = 1.1e-200"), "crack.a0"),
    ("nested 5000 deep", "a = " + "[" * 5000 + "]" * 5000 + "\n" + CCTS, "nested too deeply"),
    ("nested tables", "a = " + "{x = " * 3000 + "1" + "}" * 3000 + "\n" + CCTS, "nested too deeply"),
    ("LJ constants that overflow", mutate("gamma0 = 0.1\ngamma1 = 1.0", 'potential = {kind = "lennard-jones", '
                                          "epsilon = 1e300, sigma = 1e-300, density = 1.0}"), "surface.potential.epsilon"),
    ("exponential length that overflows", mutate("gamma0 = 0.1\ngamma1 = 1.0", 'potential = {kind = "exponential", '
                                                 "epsilon = 1.0, length = 1e300, density = 1.0}"),
     "surface.potential.length"),
    ("a boolean density", mutate("gamma0 = 0.1\ngamma1 = 1.0", 'potential = {kind = "lennard-jones", '
                                 "epsilon = 1e-3, sigma = 0.34, density = true}"), "surface.potential.density"),
]


@pytest.mark.parametrize("name,text,needle", CASES, ids=[c[0] for c in CASES])
def test_bad_scene_exit_2_names_problem_writes_nothing(tmp_path, capsys, name, text, needle):
    scene = tmp_path / "scene.toml"
    scene.write_text(text)
    out = tmp_path / "h.h5"
    code = main(["run", str(scene), "--out", str(out), "--quiet"])
    err = capsys.readouterr().err
    assert code == 2, err
    assert needle in err and len(err.strip().splitlines()) == 1
    assert not out.exists() and os.listdir(tmp_path) == ["scene.toml"]


@pytest.mark.parametrize("kind", ["missing", "directory", "binary", "fifo", "device", "huge"])
def test_unreadable_scene_files(tmp_path, capsys, kind):
    path = tmp_path / "s.toml"
    if kind == "directory":
        path.mkdir()
    elif kind == "binary":
        path.write_bytes(b"\xff\xfe\x00\x81")
    elif kind == "fifo":
        os.mkfifo(path)                 # never opened: a read would block
    elif kind == "device":
        path = "/dev/zero"              # never read: it would fill the memory
    elif kind == "huge":
        path.write_text(CCTS + "#" * 2**20)
    assert main(["run", str(path), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "scene" in err and len(err.strip().splitlines()) == 1, err


@pytest.mark.parametrize("where", ["sweep file", "base scene"])
def test_a_fifo_or_device_as_a_sweep_or_its_scene_exits_2(tmp_path, capsys, where):
    sweep = tmp_path / "g.toml"
    if where == "sweep file":
        os.mkfifo(sweep)
    else:
        sweep.write_text('kind = "growth"\n[base]\nscene = "/dev/zero"\n[vary]\n"criterion.sigma_crit" = [0.002]\n')
    assert main(["sweep", str(sweep), "--out", str(tmp_path / "r.h5"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "not a regular file" in err and len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / "r.h5").exists()


@pytest.mark.parametrize("out,needle", [
    ("/nonexistent-dir/h.h5", "does not exist"),
    ("/proc/h.h5", "cannot create"),
    ("DIR", "directory"),
])
def test_unwritable_output_paths(tmp_path, capsys, out, needle):
    scene = tmp_path / "s.toml"
    scene.write_text(CCTS)
    out = str(tmp_path) if out == "DIR" else out
    assert main(["run", str(scene), "--out", out, "--quiet"]) == 2
    assert needle in capsys.readouterr().err


def test_existing_history_survives_a_bad_rerun_path(tmp_path, capsys):
    scene = tmp_path / "s.toml"
    scene.write_text(CCTS)
    out = tmp_path / "h.h5"
    out.write_bytes(b"keep me")
    assert main(["run", str(scene), "--out", str(out), "--force", "--rerun", "/nonexistent/x.rrd",
                 "--quiet"]) == 2
    assert out.read_bytes() == b"keep me"


@pytest.mark.parametrize("seed", range(20))
def test_corrupted_history_bytes_give_clean_answer(tmp_path, capsys, seed):
    from propagate.drivers.run import simulate
    from propagate.scene import parse_scene
    good = tmp_path / "h.h5"
    simulate(parse_scene(CCTS), out=str(good))
    data = bytearray(good.read_bytes())
    rng = np.random.default_rng(seed)
    for i in rng.integers(0, len(data), size=64):
        data[i] ^= 0xFF
    good.write_bytes(bytes(data))
    code = main(["info", str(good)])
    captured = capsys.readouterr()
    assert code in (0, 2)
    assert "Traceback" not in captured.err


@pytest.mark.parametrize("args,needle", [
    (["bench", "--out", "/nonexistent-dir/deeper/out"], "--out"),
    (["sweep", "SWEEP", "--out", "OUT", "--workers", "0"], "--workers"),
    (["sweep", "SWEEP", "--out", "OUT", "--workers", "2", "--scheduler", "tcp://127.0.0.1:1"], "--workers"),
    (["sweep", "SWEEP", "--out", "EXISTING"], "--force"),
    (["sweep", "SWEEP", "--out", "OUT.txt"], ".h5"),
    (["sweep", "missing.toml", "--out", "OUT"], "not found"),
])
def test_bench_and_sweep_bad_flags_exit_2_and_write_nothing(tmp_path, capsys, args, needle):
    sweep = tmp_path / "s.toml"
    sweep.write_text("kind = 'solve'\n[base]\nmodel = 'lefm'\nnu = 0.3\n[vary]\nsigma = [0.01]\n")
    existing = tmp_path / "old.h5"
    existing.write_bytes(b"keep")
    subst = {"SWEEP": str(sweep), "OUT": str(tmp_path / "o.h5"), "OUT.txt": str(tmp_path / "o.txt"),
             "EXISTING": str(existing)}
    code = main([subst.get(a, a) for a in args])
    err = capsys.readouterr().err
    assert code == 2 and needle in err and len(err.strip().splitlines()) == 1
    assert existing.read_bytes() == b"keep"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["old.h5", "s.toml"]


@pytest.mark.parametrize("case", ["out name too long", "rerun name too long", "scheduler label too long",
                                  "density 1e300"])
def test_inputs_that_ended_in_internal_errors_exit_2_in_one_line(tmp_path, capsys, case):
    from pathlib import Path
    scene = tmp_path / "s.toml"
    scene.write_text(CCTS)
    long = str(tmp_path / ("x" * 300))
    args = {"out name too long": ["run", str(scene), "--out", long + ".h5"],
            "rerun name too long": ["run", str(scene), "--out", str(tmp_path / "h.h5"), "--rerun", long + ".rrd"],
            "scheduler label too long": ["sweep", str(Path(__file__).resolve().parents[3] / "runs" / "admissibility.toml"),
                                         "--out", str(tmp_path / "r.h5"), "--scheduler", "tcp://" + "a" * 70 + ".com:8786"],
            "density 1e300": ["run", str(tmp_path / "d.toml")]}[case]
    if case == "density 1e300":
        text = (Path(__file__).resolve().parents[3] / "runs" / "nano_dynamic.toml").read_text()
        (tmp_path / "d.toml").write_text(text.replace("density = 1.0 ", "density = 1e300 "))
    before = sorted(p.name for p in tmp_path.iterdir())
    assert main([*args, "--quiet"]) == 2
    err = capsys.readouterr().err
    needle = {"out name too long": "--out", "rerun name too long": "--rerun", "scheduler label too long": "--scheduler",
              "density 1e300": "dynamics.density"}[case]
    assert needle in err and len(err.strip().splitlines()) == 1, err
    assert sorted(p.name for p in tmp_path.iterdir()) == before


def test_every_unit_known_without_pint_is_a_unit_of_its_key_for_pint():
    from propagate.scene.schema import KNOWN_UNITS, REFERENCE_UNITS, unit_registry
    ureg = unit_registry()
    for key, units in KNOWN_UNITS.items():
        wanted = ureg.parse_units(REFERENCE_UNITS[key]).dimensionality
        for u in units:
            assert ureg.parse_units(u).dimensionality == wanted, (key, u)


@pytest.mark.parametrize("key,value,needle", [("stress", "kg", "not of"), ("length", "nmx", "not a unit"),
                                              ("length", "s", "not of"), ("time", "Pa", "not of")])
def test_unit_strings_of_the_wrong_dimension_or_none_are_refused(tmp_path, capsys, key, value, needle):
    scene = tmp_path / "s.toml"
    scene.write_text(CCTS + f'\n[units]\n{key} = "{value}"\n')
    assert main(["run", str(scene), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert f"units.{key}" in err and needle in err and len(err.strip().splitlines()) == 1, err


def test_unit_strings_that_pint_reads_are_kept_as_given():
    from propagate.scene import parse_scene
    sc = parse_scene(CCTS + '\n[units]\nlength = "nm"\nstress = "N/m**2"\ntime = "year"\n')
    assert sc.units == {"length": "nm", "stress": "N/m**2", "time": "year"}
