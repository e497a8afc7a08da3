"""Hypothesis fuzzing of scenes and sweep files with the values that used to end in tracebacks:
huge integers, 1e308, 1e-308, NaN, dates, inline tables, mixed lists, empty and binary files.
Every answer is a run (exit 0 or 1) or one clear line with exit code 2 and no file written;
never a traceback or an internal error."""

import datetime
import math
import os
import tempfile

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from propagate.cli import main
from propagate.studies.sweep import Sweep, SweepError
from tests.propagate.scenes import CCTS
from tests.propagate.studies.test_sweep import SMALL

BAD_VALUES = st.one_of(
    st.just(10**400), st.just(-(10**400)), st.just(1e308), st.just(-1e308), st.just(1e-308), st.just(float("nan")),
    st.just(float("inf")), st.just(datetime.date(1979, 5, 27)), st.just({"a": 1}), st.just([1, "a"]), st.just([]),
    st.just(""), st.just(True), st.integers(-10**6, 10**6), st.floats(allow_nan=False, allow_infinity=False),
    st.text(max_size=5))
SCENE_KEYS = [("material", "E"), ("material", "nu"), ("surface", "gamma0"), ("surface", "gamma1"), ("crack", "a0"),
              ("crack", "da"), ("load", "start"), ("load", "stop"), ("load", "steps"), ("criterion", "sigma_crit"),
              ("stop", "max_half_length"), ("stop", "max_steps"), ("numerics", "tol"), ("output", "profile_points")]


def _toml(v) -> str:
    from propagate.scene import dump_toml
    if isinstance(v, datetime.date):
        return v.isoformat()
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{k} = {_toml(x)}" for k, x in v.items()) + " }"
    if isinstance(v, list):
        return "[" + ", ".join(_toml(x) for x in v) + "]"
    if isinstance(v, float) and math.isnan(v):
        return "nan"
    return dump_toml({"x": v}).split(" = ", 1)[1].strip()


def _set(text: str, section: str, key: str, value: str) -> str:
    lines, out, current, done = text.splitlines(), [], "", False
    for line in lines:
        if line.startswith("["):
            if current == section and not done:
                out.append(f"{key} = {value}")
                done = True
            current = line.strip("[] ")
        if current == section and line.split("=")[0].strip() == key:
            line, done = f"{key} = {value}", True
        out.append(line)
    if not done:
        out += [f"[{section}]", f"{key} = {value}"] if current != section else [f"{key} = {value}"]
    return "\n".join(out) + "\n"


@pytest.mark.slow
@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(where=st.sampled_from(SCENE_KEYS), value=BAD_VALUES)
def test_fuzzed_scene_values_get_a_run_or_one_line_exit_2(capsys, where, value):
    # a valid value may ask for much work (load.steps = 900000, da = 1e-6): max_steps bounds every
    # run but the one whose max_steps is fuzzed, where the three load levels and da bound it
    base = _set(CCTS.replace("steps = 21", "steps = 3"), "stop", "max_steps", "40")
    text = _set(base, *where, _toml(value))
    with tempfile.TemporaryDirectory() as tmp:
        scene = os.path.join(tmp, "s.toml")
        with open(scene, "w") as fh:
            fh.write(text)
        out = os.path.join(tmp, "h.h5")
        code = main(["run", scene, "--out", out, "--quiet"])
        err = capsys.readouterr().err
        assert code in (0, 1, 2), (where, value, err)
        assert "Traceback" not in err and "internal error" not in err, (where, value, err)
        if code == 2:
            assert len(err.strip().splitlines()) == 1, err
            assert sorted(os.listdir(tmp)) == ["s.toml"], os.listdir(tmp)


@pytest.mark.parametrize("content", [b"", b"\x00\xff\xfe binary", b"E = ", b"[material]\nE = 1\n"])
def test_empty_binary_and_truncated_scene_files_exit_2(tmp_path, capsys, content):
    path = tmp_path / "s.toml"
    path.write_bytes(content)
    assert main(["run", str(path), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err


@settings(max_examples=150, deadline=None)
@given(key=st.sampled_from(["nu", "sigma", "gamma0", "gamma1", "tol", "terms", "method", "formulation", "potato"]),
       value=BAD_VALUES, in_vary=st.booleans())
def test_fuzzed_sweep_files_are_accepted_or_refused_with_a_sweep_error(key, value, in_vary):
    if in_vary:
        text = SMALL.replace("[vary]", f"[vary]\n{key} = {_toml(value if isinstance(value, list) else [value])}")
        text = text.replace(f"\n{key} = 0.33\n", "\n") if key == "nu" else text
    else:
        text = SMALL.replace("[base]", f"[base]\n{key} = {_toml(value)}")
    try:
        Sweep(text)
    except SweepError as exc:
        assert str(exc) and "\n" not in str(exc).strip()
    except Exception as exc:
        if "TOML" in type(exc).__name__ or "Decode" in type(exc).__name__:
            return
        raise
