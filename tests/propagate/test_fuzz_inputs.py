"""Hypothesis fuzzing of what issue 25 found by hand: crafted history files, command-line flag values
and pair-potential tables.  Every answer is a result (exit 0 or 1) or one clear line with exit code
2; never a traceback, an internal error (exit 3) or a hang.  The counts are docs/guide/limits.md's."""

from __future__ import annotations

import os
import pathlib
import shutil
import tempfile

import h5py
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from propagate.cli import main
from propagate.drivers.run import simulate
from propagate.scene import parse_scene
from tests.propagate.scenes import CCTS

#: inputs per test (the slow subset runs in CI with the suite)
HISTORIES, FLAGS, POTENTIALS = 300, 300, 300

NUMBERS = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**12, 10**12),
                    st.sampled_from([0, -1, 1e300, -1e300, 1e-300, 10**30]))
ATTR_VALUES = st.one_of(NUMBERS, st.text(max_size=8), st.just(b"\xff\xfe"), st.just(np.arange(3)), st.booleans())


def _main(args: list) -> int:
    """The command's exit code, argparse's own refusals (SystemExit) included."""
    try:
        return main(args)
    except SystemExit as exc:
        return int(exc.code)


def _answer_is_clean(code: int, err: str) -> None:
    assert code in (0, 1, 2, 130, 141), (code, err)
    assert "Traceback" not in err and "internal error" not in err, err
    if code == 2:
        assert len(err.strip().splitlines()) == 1, err


@pytest.fixture(scope="module")
def history(tmp_path_factory) -> str:
    """A small finished history with its last rows dropped (so that --resume has work to do)."""
    path = str(tmp_path_factory.mktemp("fuzz") / "h.h5")
    simulate(parse_scene(CCTS.replace("stop = 0.02\nsteps = 21", "stop = 0.02\nsteps = 41")), out=path)
    with h5py.File(path, "r+") as f:
        for d in f["steps"].values():
            d.resize((8,))
        for k in ("opening", "face_x1", "stress_ahead", "curvature"):
            f["profiles"][k].resize((8, f["profiles"][k].shape[1]))
        f["profiles/step"].resize((8,))
    return path


def _mutate(f, kind: str, name: str, value, size: int) -> None:
    steps = sorted(f["steps"])
    target = steps[hash(name) % len(steps)]
    if kind == "root attribute":
        key = ["format", "format_version", "scene", "mode", "wall_time_s", "units_length", "notes"][size % 7]
        f.attrs[key] = value
    elif kind == "delete a column":
        del f["steps"][target]
    elif kind == "resize a column":
        f["steps"][target].resize((size % 50,))
    elif kind == "retype a column":
        data = f["steps"][target][...]
        del f["steps"][target]
        f.create_dataset(f"steps/{target}", data=data.astype("f4" if size % 2 else "i1"), maxshape=(None,),
                         chunks=True)
    elif kind == "declare a huge column":
        del f["steps"][target]
        f.create_dataset(f"steps/{target}", shape=(10 ** (6 + size % 6),), maxshape=(None,), chunks=(256,),
                         dtype="f8")
    elif kind == "replace the events":
        del f["events"]
        f.create_dataset("events", data=np.zeros(size % 5))
    elif kind == "delete a group":
        del f[["steps", "profiles"][size % 2]]


@pytest.mark.slow
@settings(max_examples=HISTORIES, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(kind=st.sampled_from(["root attribute", "delete a column", "resize a column", "retype a column",
                             "declare a huge column", "replace the events", "delete a group", "flip bytes"]),
       name=st.text(min_size=1, max_size=4), value=ATTR_VALUES, size=st.integers(0, 10**6),
       command=st.sampled_from([["info"], ["info", "--json"], ["run"], ["export", "--csv"]]))
def test_crafted_histories_get_an_answer_or_one_line_exit_2(capsys, history, kind, name, value, size, command):
    capsys.readouterr()
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "h.h5")
        shutil.copy(history, path)
        if kind == "flip bytes":
            data = bytearray(pathlib.Path(path).read_bytes())
            for i in range(1 + size % 16):
                data[(size * 7919 + i * 104729) % len(data)] ^= 0xFF
            pathlib.Path(path).write_bytes(bytes(data))
        else:
            with h5py.File(path, "r+") as f:
                try:
                    _mutate(f, kind, name, value, size)
                except (TypeError, ValueError, OSError, KeyError):
                    return                                # h5py itself refuses that crafting
        args = [command[0], *(["--resume", path] if command[0] == "run" else [path]), *command[1:]]
        if command[0] == "export":
            args.append(os.path.join(tmp, "out.csv"))
        args += ["--quiet"] if command[0] == "run" else []
        _answer_is_clean(_main(args), capsys.readouterr().err)


FLAG_VALUES = st.one_of(st.sampled_from(["0", "-1", "nan", "inf", "1e400", "", "x", "10000000000", "0.5", "2",
                                         "tcp://", "tcp://h:1", "tcp://" + "a" * 70 + ":1"]),
                        st.text(max_size=6))


@pytest.mark.slow
@settings(max_examples=FLAGS, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(case=st.sampled_from([
    ("solve", "--nu"), ("solve", "--sigma"), ("solve", "--gamma0"), ("solve", "--gamma1"), ("solve", "--tol"),
    ("solve", "--terms"), ("solve", "--nodes"), ("solve", "--method"), ("solve", "--formulation"),
    ("solve", "--model"), ("run", "--flush-steps"), ("run", "--flush-seconds"), ("run", "--exaggeration"),
    ("sweep", "--workers"), ("sweep", "--max-points"), ("sweep", "--connect-timeout"), ("sweep", "--scheduler")]),
    value=FLAG_VALUES)
def test_fuzzed_flag_values_get_an_answer_or_one_line_exit_2(capsys, tmp_path, case, value):
    capsys.readouterr()
    command, flag = case
    scene = tmp_path / "s.toml"
    scene.write_text(CCTS.replace("steps = 21", "steps = 2"))
    if command == "solve":
        base = {"--model": "curvature", "--nu": "0.33", "--sigma": "0.02", "--gamma0": "0.1", "--gamma1": "1"}
        base[flag] = value
        args = ["solve", *[x for kv in base.items() for x in kv]]
    elif command == "run":
        args = ["run", str(scene), "--out", str(tmp_path / "h.h5"), flag, value, "--quiet"]
    else:
        sweep = tmp_path / "w.toml"
        sweep.write_text('kind = "solve"\n[base]\nmodel = "lefm"\nnu = 0.3\n[vary]\nsigma = [0.01, 0.02]\n')
        args = ["sweep", str(sweep), "--out", str(tmp_path / "r.h5"), flag, value, "--quiet",
                "--connect-timeout", "2"] if flag != "--connect-timeout" else [
                "sweep", str(sweep), "--out", str(tmp_path / "r.h5"), flag, value, "--quiet"]
        if flag in ("--workers", "--max-points", "--connect-timeout") and value not in ("0", "-1", "nan", "inf",
                                                                                        "1e400", "", "x"):
            return                                        # a sweep that would start a cluster: not fuzzed here
    _answer_is_clean(_main(args), capsys.readouterr().err)


POTENTIAL = st.fixed_dictionaries(
    {"kind": st.sampled_from(["lennard-jones", "morse", "exponential", "x"])},
    optional={k: st.one_of(NUMBERS, st.booleans(), st.text(max_size=3))
              for k in ("epsilon", "sigma", "depth", "alpha", "r_e", "length", "density", "cutoff", "core")})


@pytest.mark.slow
@settings(max_examples=POTENTIALS, deadline=None)
@given(spec=POTENTIAL)
def test_fuzzed_potentials_give_properties_or_a_value_error_naming_the_key(spec):
    from quasistatic.potentials import excess_properties, make_potential
    try:
        ex = excess_properties(make_potential(spec, "surface.potential"))
    except ValueError as exc:
        assert "surface.potential" in str(exc) and "\n" not in str(exc)
        return
    for m in (ex.gamma0, ex.gamma1, ex.phi0):
        assert np.isfinite(m.value), spec
