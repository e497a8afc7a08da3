"""The dynamic driver against closed forms: Rayleigh's equation, Freund's t(a), linear kinetics,
arrest, the quasi-static limit, the energy budget, resumption bit for bit, and bad input."""

import math
import os
import shutil
from pathlib import Path

import h5py
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from propagate.cli import main
from propagate.drivers.run import resume, simulate
from propagate.files.history import PROFILE_FIELDS, HistoryError, load
from propagate.physics.kinetics import TipMotion
from propagate.physics.tipstates import StaticTips, TipStateInterpolant
from propagate.physics.waves import rayleigh_function, wave_speeds
from propagate.scene import parse_scene

RUNS = Path(__file__).resolve().parents[3] / "runs"
GLASS = (RUNS / "glass_freund.toml").read_text()
NANO = (RUNS / "nano_dynamic.toml").read_text()

E, NU, RHO, GS = 70e9, 0.22, 2500.0, 4.0


def lefm_scene(dynamics: str, times="[0.0, 2e-5]", values="[5e6, 5e6]", a_max=0.05) -> str:
    return f"""
[material]
E = {E}
nu = {NU}
[crack]
a0 = 0.012
[load]
times = {times}
values = {values}
[criterion]
kind = "griffith"
gamma_s = {GS}
[stop]
max_half_length = {a_max}
[dynamics]
mode = "dynamic"
density = {RHO}
{dynamics}
"""


def k_lefm(sigma: float) -> float:
    """``G = k a`` per tip for LEFM (6.2)-(6.4)."""
    return math.pi * (1 - NU**2) * sigma**2 / E


# ------------------------------------------------------------------ wave speeds
def test_rayleigh_ratio_is_the_root_of_the_rationalised_cubic():
    """c_R/c_s from brentq on R(xi) against numpy's roots of the cubic in xi^2
    (xi^6 - 8 xi^4 + (24 - 16 k^2) xi^2 - 16 (1 - k^2) = 0), and 0.9194 at nu = 1/4 (sqrt(2 - 2/sqrt 3))."""
    assert math.isclose(wave_speeds(1.0, 0.25, 1.0).rayleigh_ratio, math.sqrt(2 - 2 / math.sqrt(3)), rel_tol=1e-14)
    for nu in (-0.5, 0.0, 0.1, 0.25, 0.33, 0.45, 0.49):
        w = wave_speeds(3.0, nu, 2.0)
        k2 = (w.c_s / w.c_d) ** 2
        roots = np.roots([1.0, -8.0, 24.0 - 16.0 * k2, -16.0 * (1.0 - k2)])
        real = roots[(abs(roots.imag) < 1e-12) & (roots.real > 0) & (roots.real < 1)].real
        assert real.size == 1 and math.isclose(w.rayleigh_ratio, math.sqrt(real[0]), rel_tol=1e-12)
        assert abs(rayleigh_function(w.rayleigh_ratio, k2)) < 1e-13
        assert math.isclose(w.c_s, math.sqrt(3.0 / (2 * (1 + nu)) / 2.0), rel_tol=1e-15)


# ------------------------------------------------------------- kinetic relation
@pytest.mark.slow
@settings(max_examples=300, deadline=None)
@given(F=st.floats(0, 1e3), R=st.floats(0, 1e3), M=st.one_of(st.just(math.inf), st.floats(1e-3, 1e6)),
       rho=st.one_of(st.just(0.0), st.floats(1e-6, 1e2)), c_R=st.floats(1e-2, 1e4), freund=st.booleans())
def test_massless_speed_is_the_nonnegative_root_and_dissipation_is_nonnegative(F, R, M, rho, c_R, freund):
    """(D7): v >= 0 always (no healing), net force zero where it moves, D >= 0 (5.11) at every state,
    and the power identity (g F - R) v = D + rho_s v^3 (normal floats: subnormal densities lose digits)."""
    mo = TipMotion(resistance=R, surface_density=rho, mobility=M, c_R=c_R, freund=freund)
    if not (freund or math.isfinite(M) or rho > 0):
        return                                  # rejected by the scene: no speed limit
    v = mo.speed(F)
    assert v >= 0 and mo.dissipation(v) >= 0
    if F <= R:
        assert v == 0
    else:
        scale = F + R + 1e-300
        assert abs(mo.net_force(F, v)) <= 1e-9 * scale
        power = (mo.bulk_factor(v) * F - R) * v
        # below the smallest normal float the two sides are subnormal and keep few digits
        assert math.isclose(power, mo.dissipation(v) + rho * v**3, rel_tol=1e-8,
                            abs_tol=1e-9 * scale * v + np.finfo(float).tiny)


# ---------------------------------------------------------------- closed forms
def test_freund_constant_load_matches_closed_form_t_of_a_at_every_output():
    """t(a) = [a - a0 + a_c ln((a - a_c)/(a0 - a_c))] / c_R (Freund 1990) at every output."""
    c_R = wave_speeds(E, NU, RHO).c_R
    a_c = 2 * GS / k_lefm(5e6)
    h = simulate(parse_scene(lefm_scene('kinetics = "rate-independent"\nbulk_inertia = "freund"\noutputs = 41')))
    a, t = h.steps["half_length"], h.steps["time"]
    exact = (a - 0.012 + a_c * np.log((a - a_c) / (0.012 - a_c))) / c_R
    assert np.max(np.abs(exact - t)) < 1e-12 * t[-1]
    assert h.first_event("max_half_length") is not None
    assert np.all(h.steps["speed"] < c_R) and np.all(np.diff(a) >= 0)
    assert np.allclose(h.steps["speed"][1:], c_R * (1 - a_c / a[1:]), rtol=1e-12)        # (D7)


@pytest.mark.parametrize("integrator,slope", [("RK45", (0.75, 1.1)), ("DOP853", (0.5, 2.5))])
def test_freund_a_of_t_converges_with_rtol_at_the_integrators_tolerance_proportionality(integrator, slope):
    """One output interval (the integrator free to choose its steps): the error of a(t_end) against
    the closed form falls like rtol^p with the method's tolerance proportionality (RK45 about 0.9)."""
    from scipy.optimize import brentq
    c_R = wave_speeds(E, NU, RHO).c_R
    a_c = 2 * GS / k_lefm(5e6)

    def t_of(a):
        return (a - 0.012 + a_c * math.log((a - a_c) / (0.012 - a_c))) / c_R
    a_end = brentq(lambda a: t_of(a) - 1e-5, 0.0121, 0.2, xtol=1e-17, rtol=1e-15)
    rtols = (1e-3, 1e-5, 1e-7) if integrator == "RK45" else (1e-3, 1e-5)
    errors = []
    for rtol in rtols:
        h = simulate(parse_scene(lefm_scene(f'kinetics = "rate-independent"\nbulk_inertia = "freund"\n'
                                            f'rtol = {rtol}\noutputs = 2\nintegrator = "{integrator}"',
                                            times="[0.0, 1e-5]", a_max=0.2)))
        errors.append(abs(h.steps["half_length"][-1] - a_end) / a_end)
        assert errors[-1] < 50 * rtol
    p = np.diff(np.log10(errors)) / np.diff(np.log10(rtols))
    assert np.all((p > slope[0]) & (p < slope[1])), p


def test_linear_kinetics_lefm_constant_load_is_the_exponential_closed_form():
    """Massless, static bulk, D = v^2/M: da/dt = M (k a - R), so a(t) = a* + (a0 - a*) exp(M k t)."""
    M = 1e-2
    h = simulate(parse_scene(lefm_scene(f"mobility = {M}\noutputs = 21\nrtol = 1e-10",
                                        times="[0.0, 2e-2]")))
    k, R = k_lefm(5e6), 2 * GS
    a_star = R / k
    t = h.steps["time"]
    exact = a_star + (0.012 - a_star) * np.exp(M * k * t)
    n = len(h) - (1 if h.first_event("max_half_length") else 0)
    assert n > 5
    assert np.allclose(h.steps["half_length"][:n], exact[:n], rtol=1e-9, atol=0)
    assert np.allclose(h.steps["speed"][:n], M * (k * exact[:n] - R), rtol=1e-8)
    d = h.steps["dissipated"][:n]
    assert np.all(np.diff(d) >= 0) and d[-1] > 0


def test_arrest_on_unloading_where_g_falls_to_the_resistance_and_the_crack_never_shrinks():
    """Load past initiation, unload: a massless tip arrests where G(a, sigma) = 2 gamma_s (LEFM
    closed form G = pi (1 - nu^2) sigma^2 a / E), and restarts nowhere while the load falls."""
    h = simulate(parse_scene(lefm_scene("mobility = 1e-4\noutputs = 81\nrtol = 1e-10", times="[0.0, 1.0, 2.0]",
                                        values="[3.9e6, 4.3e6, 3.0e6]")))
    arrest = h.first_event("arrest")
    init = h.first_event("initiation")
    assert init is not None and arrest is not None and init.time < arrest.time
    assert math.isclose(k_lefm(arrest.load) * arrest.half_length, 2 * GS, rel_tol=1e-8)
    assert math.isclose(init.load, math.sqrt(2 * GS * E / (math.pi * (1 - NU**2) * 0.012)), rel_tol=1e-12)
    a = h.steps["half_length"]
    assert np.all(np.diff(a) >= 0) and np.all(h.steps["speed"] >= 0)
    after = h.steps["time"] > arrest.time
    assert np.all(a[after] == arrest.half_length) and not h.first_event("restart")


def test_zero_mass_large_mobility_recovers_the_quasi_static_loop():
    """Same initiation load as the quasi-static loop (both exact); at every ramp level a(load)
    equals the loop's except at levels inside [sigma_i, sigma_i + gap], where the dynamic crack is
    still running; the gap (load at which it reaches max_half_length, minus sigma_i) falls like
    O(1/M) (the loop jumps there at once)."""
    qs_text = (RUNS / "nano_energy.toml").read_text()
    qs = simulate(parse_scene(qs_text))
    sigma_i = qs.first_event("initiation").load
    levels = qs.steps["load_index"]
    final = qs.summary()["final_half_length"]           # the loop ends at max_half_length
    a_qs = np.array([qs.steps["half_length"][levels == k][-1] + qs.steps["grew"][levels == k][-1] * 0.01
                     if np.any(levels == k) else final for k in range(61)])   # a after growth at each level
    dyn_text = (qs_text.replace("da = 0.01                  # nm, each tip\n", "")
                .replace("start = 0.0\nstop = 0.06\nsteps = 61", "rate = 0.001\nduration = 60.0")
                .replace('max_steps = 2000\non_unstable = "continue"\n', ""))
    gaps = []
    for M in (1e2, 1e3, 1e4):
        h = simulate(parse_scene(dyn_text + f'\n[dynamics]\nmode = "dynamic"\ndensity = 1.0\nmobility = {M}\n'
                                 "outputs = 61\n"))
        assert math.isclose(h.first_event("initiation").load, sigma_i, rel_tol=1e-12)
        gap = h.first_event("max_half_length").load - sigma_i
        gaps.append(gap)
        a_dyn = h.steps["half_length"][:-1]     # row k at load 0.001 k = level k; the last row is the event's
        assert np.allclose(h.steps["load"][:-1], 0.001 * np.arange(len(a_dyn)), rtol=1e-12, atol=1e-15)
        n = min(len(a_dyn), 61)
        differ = np.nonzero(~np.isclose(a_dyn[:n], a_qs[:n], rtol=1e-12))[0]
        assert np.all((0.001 * differ >= sigma_i) & (0.001 * differ <= sigma_i + gap)), (M, differ)
        assert math.isclose(h.steps["half_length"][-1], final, rel_tol=1e-12)
    assert 0 < gaps[2] < gaps[1] < gaps[0] and gaps[0] / gaps[2] > 20


@pytest.mark.parametrize("text", [GLASS, NANO], ids=["glass_freund", "nano_dynamic"])
def test_energy_budget_closes_at_every_output_within_its_estimate(text):
    """work - stored (crack-volume interpolant) = surface + kinetic + kinetic_surface + radiated +
    dissipated (G interpolant and the equation of motion): two routes, at every output."""
    h = simulate(parse_scene(text))
    s = h.steps
    assert np.all(np.abs(s["budget_residual"]) <= s["budget_error"] + 1e-300)
    scale = np.max(np.abs(s["work"]))
    assert np.max(np.abs(s["budget_residual"])) < 1e-8 * scale
    assert np.all(s["dissipated"] >= 0) and np.all(np.diff(s["dissipated"]) >= -1e-15 * scale)
    assert np.all(s["speed"] >= 0) and np.all(np.diff(s["half_length"]) >= 0)


def test_curvature_model_budget_uses_the_supplied_energy_and_stored_is_nan():
    text = NANO.replace('model = "constant"\ngamma0 = 0.1               # E*nm',
                        'model = "curvature"\ngamma0 = 0.1\ngamma1 = 1.0').replace("outputs = 201", "outputs = 41")
    h = simulate(parse_scene(text))
    s = h.steps
    assert np.all(np.isnan(s["stored"]))
    assert np.all(np.abs(s["budget_residual"]) <= s["budget_error"] + 1e-300)


def test_interpolated_tip_state_error_estimate_bounds_the_error_against_direct_solves():
    for text in (NANO, NANO.replace('model = "constant"\ngamma0 = 0.1               # E*nm',
                                    'model = "curvature"\ngamma0 = 0.1\ngamma1 = 1.0')):
        sc = parse_scene(text)
        static = StaticTips(sc)
        it = TipStateInterpolant(static, sc.a0, sc.max_half_length, 1e-9)
        assert it.converged and it.points <= 65
        for a in np.random.default_rng(1).uniform(sc.a0, sc.max_half_length, 5):
            exact, _ = static.state(float(a))
            got = it.tip_state(float(a))
            for name in ("g1", "volume1", "kappa1", "strain1", "f1"):
                assert abs(getattr(got, name) - getattr(exact, name)) <= it.error(name) + 1e-15, (name, a)


# ------------------------------------------------------------------ files
def test_resume_continues_bit_for_bit(tmp_path):
    """A history cut after any complete row (what a kill leaves) and resumed equals the uninterrupted one."""
    full = tmp_path / "full.h5"
    simulate(parse_scene(NANO), out=str(full))
    ref = load(str(full))
    for cut in (1, 60, 120, 150):
        part = tmp_path / f"part{cut}.h5"
        shutil.copy(full, part)
        with h5py.File(part, "r+") as f:
            for d in f["steps"].values():
                d.resize((cut,))
            for k in PROFILE_FIELDS:
                f["profiles"][k].resize((cut, f["profiles"][k].shape[1]))
            ev = f["events"][...]
            f["events"].resize((int(np.count_nonzero(ev["step"] < cut)),))
        got = resume(str(part))
        assert len(got) == len(ref)
        for k, v in ref.steps.items():
            assert np.array_equal(got.steps[k], v, equal_nan=True), (cut, k)
        for k in PROFILE_FIELDS:
            assert np.array_equal(got.profiles[k], ref.profiles[k]), (cut, k)
        assert [e.as_dict() for e in got.events] == [e.as_dict() for e in ref.events]


BAD = [
    ("negative tip mass", ("tip_mass = 0.5", "tip_mass = -0.5"), "dynamics.tip_mass"),
    ("negative surface density", ("surface_density = 0.1", "surface_density = -1"), "dynamics.surface_density"),
    ("zero mobility", ("mobility = 10.0", "mobility = 0.0"), "dynamics.mobility"),
    ("negative density", ("density = 1.0", "density = -1.0"), "dynamics.density"),
    ("times not increasing", ("times = [0.0, 100.0, 200.0]", "times = [0.0, 100.0, 100.0]"), "load.times"),
    ("times and values lengths", ("values = [0.0, 0.05, 0.0]", "values = [0.0, 0.05]"), "load.values"),
    ("threshold above 1", ("outputs = 201", "outputs = 201\nspeed_threshold = 1.5"), "dynamics.speed_threshold"),
    ("threshold zero", ("outputs = 201", "outputs = 201\nspeed_threshold = 0"), "dynamics.speed_threshold"),
    ("da in dynamic mode", ("a0 = 1.0 ", "da = 0.01\na0 = 1.0 "), "crack.da"),
    ("ccts in dynamic mode", ('kind = "energy"\nrho_Gc = 0.0015            # E*nm\ngamma_s = 0.0005           # E*nm',
                              'kind = "ccts"\nstress = "averaged"\ndistance = 0.1\nsigma_crit = 0.1'), "criterion"),
    ("freund off lefm", ("outputs = 201", 'outputs = 201\nbulk_inertia = "freund"'), "dynamics.bulk_inertia"),
    ("missing mobility", ("mobility = 10.0", ""), "dynamics.mobility"),
    ("unbounded speed", (('tip_mass = 0.5\nsurface_density = 0.1      # rho^(sigma) per face\nkinetics = "linear"\n'
                         'mobility = 10.0'), 'kinetics = "rate-independent"'), "rate-independent"),
    ("dynamic key in quasi-static", ('mode = "dynamic"', 'mode = "quasi-static"'), "dynamics."),
    ("negative load", ("values = [0.0, 0.05, 0.0]", "values = [0.0, 0.05, -0.01]"), "load"),
    ("ramp key", ("times = [0.0, 100.0, 200.0]\nvalues = [0.0, 0.05, 0.0]", "start = 0.0\nstop = 1.0\nsteps = 3"),
     "load.stop"),
]


@pytest.mark.parametrize("name,edit,needle", BAD, ids=[b[0] for b in BAD])
def test_bad_dynamic_scene_exit_2_names_the_key_writes_nothing(tmp_path, capsys, name, edit, needle):
    old, new = edit
    text = NANO.replace("tip_mass = 0.5             # rho^(c)", "tip_mass = 0.5").replace(
        "a0 = 1.0                   # nm", "a0 = 1.0 ")
    assert old in text, old
    scene = tmp_path / "scene.toml"
    scene.write_text(text.replace(old, new, 1))
    out = tmp_path / "h.h5"
    code = main(["run", str(scene), "--out", str(out), "--quiet"])
    err = capsys.readouterr().err
    assert code == 2, err
    assert needle in err and len(err.strip().splitlines()) == 1, err
    assert sorted(os.listdir(tmp_path)) == ["scene.toml"]


def test_dynamic_run_ends_at_the_singular_crossing_the_quasi_static_loop_finds():
    """Printed formulation: the determinant-sign tracking (shared with the quasi-static loop) finds
    the crossing of Theorem 2's singular set; the interpolants and the run end there (a pole of
    the driving force), and the inadmissible start is reported at the first row."""
    from propagate.drivers.dynamic import DynamicSimulation
    from tests.propagate.scenes import SINGULAR
    qs = simulate(parse_scene(SINGULAR))
    a_s = next(e for e in qs.events if e.kind == "singular_crossing").half_length
    dyn = (SINGULAR.replace("da = 0.01\n", "").replace("values = [0.02]", "times = [0.0, 1.0]\nvalues = [0.02, 0.02]")
           .replace('kind = "ccts"\nsigma_crit = 1e-9', 'kind = "energy"\nrho_Gc = 0.0\ngamma_s = 0.1')
           + '[dynamics]\nmode = "dynamic"\ndensity = 1.0\nmobility = 10.0\noutputs = 11\n')
    sim = DynamicSimulation(parse_scene(dyn))
    sim.build()
    assert math.isclose(sim.crossing, a_s, rel_tol=1e-12) and sim.interp.a_hi == sim.crossing
    h = simulate(parse_scene(dyn))
    assert [e.kind for e in h.events][:2] == ["initiation", "interpenetration"]    # printed: already at a0
    assert h.steps["half_length"][-1] <= a_s * (1 + 1e-12) and h.steps["ended"][-1] == 1
    stop = simulate(parse_scene(dyn.replace('on_inadmissible = "continue"', 'on_inadmissible = "stop"')))
    assert stop.stopped_by_admissibility and len(stop) == 1


@pytest.mark.slow
def test_sigkill_mid_dynamic_run_then_resume_is_bit_for_bit(tmp_path):
    """A real SIGKILL of ``propagate run`` while it writes rows; the file holds complete rows equal
    to an uninterrupted run's, and ``--resume`` ends with the same arrays, profiles and events."""
    import signal
    import subprocess
    import sys
    import time

    scene = tmp_path / "nano.toml"
    scene.write_text(NANO.replace("outputs = 201", "outputs = 601"))
    ref = simulate(parse_scene(scene.read_text()))
    out = tmp_path / "run.h5"
    proc = subprocess.Popen([sys.executable, "-m", "propagate.cli", "run", str(scene), "--out", str(out),
                             "--quiet"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while time.time() < deadline and proc.poll() is None:
        try:
            if len(load(str(out))) >= 320:                # past initiation (row 260): file and journal
                break
        except (OSError, KeyError, HistoryError):
            pass
        time.sleep(0.005)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    n = len(load(str(out)))
    assert 0 < n < len(ref), "kill landed outside the run"
    got = resume(str(out))
    assert len(got) == len(ref)
    for k, v in ref.steps.items():
        assert np.array_equal(got.steps[k], v, equal_nan=True), k
    for k in PROFILE_FIELDS:
        assert np.array_equal(got.profiles[k], ref.profiles[k]), k
    assert [e.as_dict() for e in got.events] == [e.as_dict() for e in ref.events]


@pytest.mark.parametrize("changes", [{"dynamics.tip_mass": 0.0, "dynamics.surface_density": 0.0},
                                     {"dynamics.tip_mass": 0.0}], ids=["massless", "massless-surface-mass"])
def test_a_massless_tips_arrest_is_located_to_rounding_at_the_default_rtol(changes):
    """Issue 26: the speed is continued smoothly below F = R inside the step that brackets the arrest
    (TipMotion.speed(continued=True)), so the terminal event F = R sits on a smooth dense output:
    the arrest length at rtol 1e-8 (and 1e-6) agrees with rtol 1e-13 to 1e-12 relative.  With the
    speed clamped at zero there, it was off by 5e-9 (9e-10 with surface mass) at 1e-8."""
    from propagate.scene import load_scene
    base = load_scene(str(Path(__file__).resolve().parents[3] / "runs" / "nano_dynamic.toml")).replace(changes)

    def arrest(rtol):
        ev = simulate(base.replace({"dynamics.rtol": rtol})).first_event("arrest")
        return ev.half_length
    ref = arrest(1e-13)
    for rtol in (1e-6, 1e-8):
        assert arrest(rtol) == pytest.approx(ref, rel=1e-12)
