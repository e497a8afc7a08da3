"""The loop's event logic with criteria whose answers are known in closed form, and exit codes."""

import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from propagate.cli import main
from propagate.drivers.levels import QuasiStaticSimulation
from propagate.files.history import MemoryWriter, load
from propagate.physics.criteria import CriticalTipStress
from propagate.scene import parse_scene
from tests.propagate.scenes import CCTS, LONG, SINGULAR


class RCurve(CriticalTipStress):
    """A rising resistance: the critical load grows like (a / a0)^2, so growth is stable."""

    def critical_load(self, ts):
        return 0.01 * (ts.a / self.scene.a0) ** 2

    def holds(self, ts, sigma):
        return sigma >= self.critical_load(ts)


def test_stable_growth_and_arrest_at_closed_form_lengths():
    text = CCTS.replace("start = 0.0\nstop = 0.02\nsteps = 21", "values = [0.005, 0.0125, 0.015]") \
        .replace("max_half_length = 1.1", "max_half_length = 2.0")
    sim = QuasiStaticSimulation(parse_scene(text), MemoryWriter())
    sim.criterion = RCurve(sim.scene)
    sim.writer.start(sim.scene, sim.axes())
    sim.run()
    events = sim.writer.events
    arrests = [e for e in events if e.kind == "arrest"]
    # at load L the crack grows while 0.01 (a/a0)^2 <= L: it arrests at the first a with (a/a0)^2 > L/0.01
    assert len(arrests) == 2
    for ev, load_ in zip(arrests, (0.0125, 0.015)):
        k = next(k for k in range(1000) if 0.01 * (1.0 + k * 0.01) ** 2 > load_)
        assert ev.half_length == 1.0 + k * 0.01 and ev.load == load_
    assert [round(e.half_length, 12) for e in arrests] == [1.12, 1.23]
    assert [e.kind for e in events].count("stable_growth") == 2
    assert "unstable_growth" not in [e.kind for e in events]
    init = next(e for e in events if e.kind == "initiation")
    assert init.load == 0.01 and init.half_length == 1.0     # located exactly between 0.005 and 0.0121


def test_growth_with_negative_excess_under_ccts_is_an_entropy_violation():
    text = CCTS.replace("rho_Gc = 0.09", "rho_Gc = 5.0")
    from propagate.drivers.run import simulate
    h = simulate(parse_scene(text))
    viol = [e for e in h.events if e.kind == "entropy_violation"]
    assert viol and all(h.steps["dissipation"][e.step] < 0 for e in viol)
    assert len(viol) == int(h.steps["grew"].sum())


def test_run_stopped_by_admissibility_exits_1_with_message(tmp_path, capsys):
    scene = tmp_path / "s.toml"
    scene.write_text(SINGULAR.replace('on_inadmissible = "continue"', 'on_inadmissible = "stop"'))
    out = tmp_path / "h.h5"
    assert main(["run", str(scene), "--out", str(out), "--quiet"]) == 1
    err = capsys.readouterr().err
    assert "stopped by an admissibility event" in err and "interpenetration" in err
    assert load(str(out)).stopped_by_admissibility


@pytest.mark.slow
def test_sigint_exits_130_and_history_is_resumable(tmp_path):
    scene = tmp_path / "long.toml"
    scene.write_text(LONG)
    out = tmp_path / "h.h5"
    proc = subprocess.Popen([sys.executable, "-m", "propagate.cli", "run", str(scene), "--out", str(out),
                             "--quiet"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    while time.time() < deadline and proc.poll() is None:     # interrupt a run in progress
        if out.exists() and len(load(str(out))) >= 20:
            break
        time.sleep(0.005)
    assert proc.poll() is None, "the run ended before it could be interrupted"
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "Traceback" not in err and "--resume" in err
    assert len(err.strip().splitlines()) == 1, err                 # one message, not two
    n = len(load(str(out)))
    assert n > 0 and not os.path.exists(str(out) + ".prev")
    p = subprocess.run([sys.executable, "-m", "propagate.cli", "run", "--resume", str(out), "--quiet"],
                       capture_output=True, text=True, timeout=300, check=False)
    assert p.returncode == 0 and load(str(out)).complete and len(load(str(out))) > n


@pytest.mark.parametrize("command", ["solve", "run", "info", "replay", "plot", "sweep", "bench", "export"])
def test_every_subcommand_has_help_with_an_example(command, capsys):
    with pytest.raises(SystemExit) as exc:
        main([command, "--help"])
    assert exc.value.code == 0
    assert "example" in capsys.readouterr().out


def test_growth_over_decades_records_inaccurate_steps_where_tol_is_missed():
    """From 1 nm to 10 um the scaled parameters fall like 1/a and 1/a^2 (docs/guide/limits.md): hp on the
    graded mesh meets tol to about 5 um (gamma1 ~ 4e-8); beyond, the conditioning floor (cond ~
    zeta1 / (zeta2 gamma1)) and each step is recorded as inaccurate."""
    text = SINGULAR.replace('formulation = "printed"\n', "").replace("gamma0 = 1.0", "gamma0 = 0.1") \
        .replace("da = 0.01", "da = 600.0").replace("max_half_length = 1.6", "max_half_length = 10000.0") \
        .replace("terms = 64", "tol = 1e-8")
    from propagate.drivers.run import simulate
    h = simulate(parse_scene(text))
    a = h.steps["half_length"]
    assert a[-1] > 9000
    bad = sorted({e.half_length for e in h.events if e.kind == "inaccurate"})
    assert bad and 3000 < bad[0] < 8000 and np.all(np.diff(a) >= 0)
    ok = h.steps["relative_error_estimate"][a < 3000]
    assert np.all(ok <= 1e-8)
