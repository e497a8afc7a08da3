"""Loads made of parts in time (``[[load.parts]]`` with ``dynamics.mode = "dynamic"``, issue 26;
docs/dynamics.md (D15)): a held residual stress and a ramped far field against an independent
integration of LEFM's superposed closed form; parts that sum to one pattern against that pattern's
run; the faces' kink of summed wedge parts; resume; refusals."""

import math
import re
import shutil

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from propagate.drivers.run import simulate
from propagate.scene import SceneError, parse_scene
from quasistatic.loads import Profile

from .refused import refused_in_one_line
from .resumed import cut_resume_and_compare
from .test_collinear_face_loads_dynamic import KINKED

NU, GAMMA_S, HELD, MOBILITY = 0.25, 0.001, 0.2, 100.0
#: the residual stress of the uncracked body, compressive and growing with |x| (no breakpoint on the path)
RESIDUAL = Profile(x=(0.0, 5.0), p=(0.0, -1.0))
#: the far field ramped from 0.04 to 0.06, then unloaded to 0.03
TIMES, VALUES = (0.0, 1.0, 2.0), (0.04, 0.06, 0.03)

PARTS = f"""
name = "dynamic_parts"
[material]
E = 1.0
nu = {NU}
[crack]
a0 = 1.0
[[load.parts]]
pattern = "profile"
x = [0.0, 5.0]
p = [0.0, -1.0]
hold = {HELD}
[[load.parts]]
pattern = "remote"
times = {list(TIMES)}
values = {list(VALUES)}
[criterion]
kind = "griffith"
gamma_s = {GAMMA_S}
[dynamics]
mode = "dynamic"
density = 1.0
kinetics = "linear"
mobility = {MOBILITY}
outputs = 41
[stop]
max_half_length = 3.0
"""


def _far_field(t: float) -> float:
    return float(np.interp(t, TIMES, VALUES))


def _release_rate(a: float, t: float) -> float:
    """LEFM's ``G = (1 - nu^2) K^2 / E`` per tip with ``K = F sqrt(pi a) + HELD k1_res(a) sqrt(a)`` ((6.2), (L4), (L17))."""
    k = _far_field(t) * math.sqrt(math.pi * a) + HELD * RESIDUAL.k1(a) * math.sqrt(a)
    return (1.0 - NU * NU) * k * k


def test_a_held_residual_and_a_ramped_far_field_grow_and_arrest_as_the_superposed_closed_form_integrates():
    """Massless tip, linear kinetics: ``da/dt = M (G(a, t) - R)`` per tip while ``G > R`` (D7), with LEFM's
    superposed ``G`` in closed form, integrated here by ``solve_ivp`` at rtol 1e-12 from the initiation
    instant (the far field's ``F_c = (K_c - HELD k1_res sqrt(a0)) / sqrt(pi a0)`` on its linear piece).
    The run's initiation and arrest instants and ``a(t)`` at every output agree to 1e-7; the arrest is
    where ``G`` falls to ``R`` during the unloading; the budget's residual is within its estimate."""
    hist = simulate(parse_scene(PARTS))
    s = hist.steps
    resistance = 2.0 * GAMMA_S
    k_c = math.sqrt(resistance / (1.0 - NU * NU))
    f_c = (k_c - HELD * RESIDUAL.k1(1.0)) / math.sqrt(math.pi)
    t_init = TIMES[0] + (f_c - VALUES[0]) / (VALUES[1] - VALUES[0]) * (TIMES[1] - TIMES[0])
    kinds = [e.kind for e in hist.events]
    assert kinds == ["initiation", "arrest"], kinds
    init, arrest = hist.events
    assert init.time == pytest.approx(t_init, rel=1e-12) and init.load == pytest.approx(f_c, rel=1e-12)

    def rhs(t, y):
        return [MOBILITY * (_release_rate(y[0], t) - resistance)]

    def falls_to_r(t, y):
        return _release_rate(y[0], t) - resistance
    falls_to_r.terminal, falls_to_r.direction = True, -1.0
    ref = solve_ivp(rhs, (t_init, TIMES[-1]), [1.0], method="DOP853", rtol=1e-12, atol=1e-14, events=falls_to_r,
                    dense_output=True, first_step=1e-6)
    t_arrest = float(ref.t_events[0][0])
    a_arrest = float(ref.y_events[0][0][0])
    assert arrest.time == pytest.approx(t_arrest, rel=1e-7)
    assert arrest.half_length == pytest.approx(a_arrest, rel=1e-8)
    for t, a in zip(s["time"], s["half_length"], strict=True):
        expected = 1.0 if t <= t_init else a_arrest if t >= t_arrest else float(ref.sol(t)[0])
        assert a == pytest.approx(expected, rel=1e-7), t
    # the row's G is the closed form's; the critical load the far field's at which G = R, the residual held
    for t, a, g, crit in zip(s["time"], s["half_length"], s["energy_release_rate"], s["critical_load"], strict=True):
        assert g == pytest.approx(_release_rate(a, t), rel=1e-9)
        assert crit == pytest.approx((k_c - HELD * RESIDUAL.k1(a) * math.sqrt(a)) / math.sqrt(math.pi * a), rel=1e-9)
    # Clapeyron's stored energy F C F / (2E) from the parts' cross works (D16), taken by the several-crack
    # solver, against LEFM's single-crack closed forms: C_rr = 2 pi (1 - nu^2) a^2 (L10), C_rp the
    # residual's crack volume, C_pp its work (L14), each times a^2
    for i in (0, len(hist) // 2, len(hist) - 1):
        a, t = float(s["half_length"][i]), float(s["time"][i])
        f = _far_field(t)
        c_rr, c_rp, c_pp = (2.0 * math.pi * (1.0 - NU * NU), RESIDUAL.volume(a, NU), RESIDUAL.work(a, NU))
        stored = 0.5 * a * a * (f * f * c_rr + 2.0 * f * HELD * c_rp + HELD * HELD * c_pp)
        assert s["stored"][i] == pytest.approx(stored, rel=1e-8)
    # work - stored from the compliance checks G from the amplitudes, within its estimate
    residual = np.abs(np.asarray(s["budget_residual"]))
    assert np.all(residual <= np.asarray(s["budget_error"]))


def test_two_far_field_parts_summing_to_one_history_run_as_that_history_does():
    """Linearity (L17): parts ``0.25 F(t)`` held-and-ramped and ``0.75 F(t)`` give the one-pattern run of
    ``F(t)``: the same events, half-lengths, speeds and driving forces to 1e-9 (the one pattern's
    budget is Clapeyron's, the parts' the released energy's: both close)."""
    one = PARTS.split("[[load.parts]]")[0] + f"[load]\npattern = \"remote\"\ntimes = {list(TIMES)}\nvalues = {list(VALUES)}\n" \
        + "[criterion]" + PARTS.split("[criterion]")[1]
    split = one.replace(f'[load]\npattern = "remote"\ntimes = {list(TIMES)}\nvalues = {list(VALUES)}\n',
                        f'[[load.parts]]\npattern = "remote"\ntimes = {list(TIMES)}\nvalues = {[0.25 * v for v in VALUES]}\n'
                        f'[[load.parts]]\npattern = "remote"\ntimes = {list(TIMES)}\nvalues = {[0.75 * v for v in VALUES]}\n')
    a, b = simulate(parse_scene(one)), simulate(parse_scene(split))
    assert [e.kind for e in a.events] == [e.kind for e in b.events] and len(a.events) >= 1
    for ea, eb in zip(a.events, b.events, strict=True):
        assert eb.time == pytest.approx(ea.time, rel=1e-9) and eb.half_length == pytest.approx(ea.half_length, rel=1e-9)
    for k in ("half_length", "speed", "driving_force", "dissipated"):
        assert np.allclose(b.steps[k], a.steps[k], rtol=1e-9, atol=1e-15), k
    # the lead part carries a quarter of the load
    assert np.allclose(b.steps["load"], 0.25 * np.asarray(a.steps["load"]), rtol=1e-15)
    for h in (a, b):
        residual = np.abs(np.asarray(h.steps["budget_residual"]))
        assert np.all(residual <= np.asarray(h.steps["budget_error"]))


@pytest.mark.parametrize("position", [0.0, 0.4])
def test_the_kink_of_two_wedge_parts_at_one_force_is_the_large_strain_of_their_sum(position):
    """Constant tension (Q28): two wedge parts at the same position, ``F/4`` and ``3F/4`` of one ramp,
    kink the faces as the one wedge does; the ``large_strain`` instant on the frozen configuration is
    exact in time, the same to 1e-9, and at the centre ``F / (2 gamma0) = 0.05`` at ``F = 0.001``, ``t = 2.5``."""
    single = KINKED.format(cracks="[crack]\na0 = 1.0", position=position)
    ramp = "times = [0.0, 10.0]\nvalues = [0.0, 0.004]"
    assert ramp in single
    parts = single.replace(f'[load]\npattern = "wedge"\nposition = {position}\n{ramp}',
                           f'[[load.parts]]\npattern = "wedge"\nposition = {position}\ntimes = [0.0, 10.0]\nvalues = [0.0, 0.001]\n'
                           f'[[load.parts]]\npattern = "wedge"\nposition = {position}\ntimes = [0.0, 10.0]\nvalues = [0.0, 0.003]')
    assert parts != single
    ours, theirs = ([e for e in simulate(parse_scene(t)).events if e.kind == "large_strain"] for t in (parts, single))
    assert len(ours) == len(theirs) == 1
    assert ours[0].time == pytest.approx(theirs[0].time, rel=1e-9)
    if position == 0.0:
        assert ours[0].time == pytest.approx(2.5, rel=1e-12)


def test_a_dynamic_run_with_parts_resumes_bit_for_bit(tmp_path):
    path = tmp_path / "full.h5"
    full = simulate(parse_scene(PARTS), out=str(path))
    part = tmp_path / "part.h5"
    shutil.copy(path, part)
    cut_resume_and_compare(part, full, keep=len(full) // 2, profiles=("opening", "stress_ahead"))


def test_a_residual_that_closes_the_faces_alone_is_an_interpenetration_at_the_first_row():
    """The faces are judged on the summed opening at each row: a residual compressive on the initial
    crack with no far field yet closes them (the event names the lead factor, 0)."""
    text = PARTS.replace(f"values = {list(VALUES)}", "values = [0.0, 0.06, 0.03]")
    hist = simulate(parse_scene(text))
    first = hist.events[0]
    assert first.kind == "interpenetration" and first.time == 0.0 and "faces interpenetrate at load 0" in first.message
    assert hist.stopped_by_admissibility


BAD = [
    ("a quasi-static ramp in time", ("hold = 0.2", "start = 0.0\nstop = 0.1\nsteps = 3"), "load.parts[0].stop"),
    ("a history of another span", ("hold = 0.2", "times = [0.0, 1.0]\nvalues = [0.2, 0.2]"),
     "load.parts[1].times: the history spans [0, 2], but the lead part load.parts[0] spans [0, 1]"),
]


@pytest.mark.parametrize("name,edit,needle", BAD, ids=[b[0] for b in BAD])
def test_bad_dynamic_parts_exit_2_in_one_line_naming_the_key(tmp_path, name, edit, needle):
    old, new = edit
    assert old in PARTS
    text = PARTS.replace(old, new, 1)
    with pytest.raises(SceneError, match=needle.replace("[", r"\[").replace("]", r"\]")):
        parse_scene(text)
    refused_in_one_line(tmp_path, text, needle)


def test_the_interpolated_one_sided_slopes_at_the_forces_equal_fresh_solves_within_their_estimate():
    """What the parts' kink sums (``TipState.face_sides1``, at every part's forces) is interpolated in
    ``a`` with the tip states, and checked in their convergence loop: at lengths between the nodes it
    equals a fresh solve within the measured interpolation error and the solves' floor (10 tol, as
    the loop's acceptance)."""
    from propagate.physics.tipstates import StaticTips, TipStateInterpolant
    sc = parse_scene(KINKED.format(cracks="[crack]\na0 = 1.0", position=0.4))
    static = StaticTips(sc)
    static.kink_positions = (0.1, 0.4)          # as two wedge parts share them (CombinedTips)
    it = TipStateInterpolant(static, sc.a0, 2.0, 1e-9)
    assert it.converged and it.sides.shape[1] == 4
    scale = float(np.abs(it.sides).max())
    for a in np.random.default_rng(3).uniform(sc.a0, 2.0, 4):
        exact = np.ravel(static.state(float(a))[0].face_sides1)
        got = np.ravel(it.tip_state(float(a)).face_sides1)
        assert np.max(np.abs(got - exact)) <= it.sides_error + 10.0 * sc.tol * scale, a


#: the scene's crack given as a [[crack]] entry: the several-crack driver, solved at every evaluation
LISTED = "[[crack]]\ncentre = 0.0\na0 = 1.0\n[cracks]\ncoalescence_gap = 0.001"


def test_one_crack_listed_under_parts_in_time_runs_as_the_one_crack_driver():
    """Several cracks in time under parts (docs/collinear_loads.md (Q29)): one crack as a ``[[crack]]``
    entry solves its configuration at every evaluation; the one-crack driver (tip-state interpolants
    in ``a``, itself checked against the closed form above) is the independent route.  The same
    initiation and arrest instants and arrest length, and ``a(t)``, to 1e-7; the budget closes."""
    single = simulate(parse_scene(PARTS))
    listed = simulate(parse_scene(PARTS.replace("[crack]\na0 = 1.0", LISTED)))
    assert [e.kind for e in listed.events] == [e.kind for e in single.events] == ["initiation", "arrest"]
    for ours, theirs in zip(listed.events, single.events, strict=True):
        assert ours.time == pytest.approx(theirs.time, rel=1e-7) and ours.load == pytest.approx(theirs.load, rel=1e-7)
    assert listed.first_event("arrest").half_length == pytest.approx(single.first_event("arrest").half_length, rel=1e-8)
    a_listed = np.asarray(listed.steps["crack_half_length"])[:, 0]
    assert np.allclose(a_listed, single.steps["half_length"], rtol=1e-7, atol=0.0)
    assert np.allclose(listed.steps["critical_load"], single.steps["critical_load"], rtol=1e-7)
    assert np.array_equal(listed.steps["load"], single.steps["load"])
    # both close Clapeyron's budget with the parts' cross works ((Q30); one crack's interpolated in a, (D16))
    for k in ("work", "stored", "complementary_work"):
        assert np.allclose(listed.steps[k], single.steps[k], rtol=1e-7, atol=0.0), k
    residual = np.abs(np.asarray(listed.steps["budget_residual"]))
    assert np.all(residual <= np.asarray(listed.steps["budget_error"]))
    assert residual.max() <= 1e-9 * np.abs(listed.steps["work"]).max()


def _pair_in_parts() -> tuple[str, str]:
    """The merging pair of the several-crack dynamic tests, its far-field ramp ``0.001 t`` as one
    pattern and as two parts ``0.00025 t`` and ``0.00075 t``."""
    from .test_collinear_dynamics import MERGING, scene
    one = scene(MERGING)
    ramp = "[load]\nrate = 0.001\nduration = 60.0"
    assert ramp in one
    parts = one.replace(ramp, "[[load.parts]]\npattern = \"remote\"\nrate = 0.00025\nduration = 60.0\n"
                              "[[load.parts]]\npattern = \"remote\"\nrate = 0.00075\nduration = 60.0")
    return one, parts


def test_a_pair_under_two_parts_of_one_history_grows_and_merges_as_that_history_does(tmp_path):
    """Linearity (Q27) in time: a pair that grows into each other and merges under the far field
    runs alike as two far-field parts of the same history: the same events at the same instants and
    every tip's position to 1e-9, before and after the merge; the parts' work, stored energy (their
    cross works, (Q30)) and the energy cutting the ligament released equal the one pattern's to 1e-9.
    A cut history resumes bit for bit."""
    one, parts = _pair_in_parts()
    path = tmp_path / "parts.h5"
    a, b = simulate(parse_scene(one)), simulate(parse_scene(parts), out=str(path))
    assert [e.kind for e in b.events] == [e.kind for e in a.events] and "coalescence" in [e.kind for e in b.events]
    for ea, eb in zip(a.events, b.events, strict=True):
        assert eb.time == pytest.approx(ea.time, rel=1e-9)
    assert np.allclose(b.steps["tip_position"], a.steps["tip_position"], rtol=1e-9, atol=0.0, equal_nan=True)
    assert np.allclose(b.steps["load"], 0.25 * np.asarray(a.steps["load"]), rtol=1e-15)
    for k in ("work", "stored", "coalescence_energy", "complementary_work"):
        assert np.allclose(b.steps[k], a.steps[k], rtol=1e-9, atol=1e-15), k
    residual = np.abs(np.asarray(b.steps["budget_residual"]))
    assert np.all(residual <= np.asarray(b.steps["budget_error"]))
    cut_resume_and_compare(path, b, keep=len(b) // 2)


def test_a_pair_in_a_held_residual_field_closes_clapeyrons_budget_through_its_merge_with_the_cross_works():
    """(Q30): a merging pair in a residual field held at 0.05 (compressive beyond ``|x| = 2``, where the
    outer tips run after the merge) while the far field is ramped from 0.003.  The budget
    ``work - stored`` from the parts' cross works ``C_jk`` (Clapeyron) against the tips' motion and
    their ``G`` (the amplitudes (Q27)) closes within its estimate at every output, through the merge,
    whose energy ``F C F / (2E)`` after less before is positive.  Its largest residual, 3.5e-9 of the
    work, follows the integrator's ``dynamics.rtol`` (4.7e-11 at rtol 1e-10) and not the solves' tol
    (the same at ``numerics.tol`` 1e-10): the estimate's ``10 rtol`` is what bounds it."""
    from .test_collinear_dynamics import MERGING, scene
    one = scene(MERGING)
    text = one.replace("[load]\nrate = 0.001\nduration = 60.0",
                       "[[load.parts]]\npattern = \"profile\"\nx = [0.0, 2.0, 3.0, 10.0]\np = [0.0, 0.0, -1.0, -1.0]\n"
                       "hold = 0.05\n[[load.parts]]\npattern = \"remote\"\nstart = 0.003\nrate = 0.001\nduration = 60.0")
    assert text != one
    hist = simulate(parse_scene(text))
    s = hist.steps
    assert "coalescence" in [e.kind for e in hist.events] and s["coalescence_energy"][-1] > 0.0
    assert "(F/2) . dD" in hist.first_event("coalescence").message
    residual = np.abs(np.asarray(s["budget_residual"]))
    assert np.all(residual <= np.asarray(s["budget_error"])) and residual.max() > 0.0


@pytest.mark.parametrize("position", [0.0, 0.4])
def test_the_kink_of_two_wedge_parts_on_a_listed_crack_is_the_large_strain_of_their_sum(position):
    """(Q28) in the several-crack driver under parts: two wedge parts at one position, ``F/4`` and
    ``3F/4`` of one ramp, give the one wedge's ``large_strain`` instant (exact on the frozen
    configuration's linear pieces) to 1e-9; at the centre ``t = 2.5`` to 1e-12."""
    single = KINKED.format(cracks=LISTED, position=position)
    ramp = "times = [0.0, 10.0]\nvalues = [0.0, 0.004]"
    parts = single.replace(f'[load]\npattern = "wedge"\nposition = {position}\n{ramp}',
                           f'[[load.parts]]\npattern = "wedge"\nposition = {position}\ntimes = [0.0, 10.0]\nvalues = [0.0, 0.001]\n'
                           f'[[load.parts]]\npattern = "wedge"\nposition = {position}\ntimes = [0.0, 10.0]\nvalues = [0.0, 0.003]')
    assert parts != single
    ours, theirs = ([e for e in simulate(parse_scene(t)).events if e.kind == "large_strain"] for t in (parts, single))
    assert len(ours) == len(theirs) == 1 and "at the wedge force at x = " in ours[0].message
    assert ours[0].time == pytest.approx(theirs[0].time, rel=1e-9)
    if position == 0.0:
        assert ours[0].time == pytest.approx(2.5, rel=1e-12)


#: the residual example with constant surface tension (its parts' cross works by the one-crack hp solves)
TENSIONED_PARTS = PARTS.replace("[crack]", '[surface]\nmodel = "constant"\ngamma0 = 0.05\n[crack]').replace(
    'kind = "griffith"\ngamma_s', 'kind = "energy"\nrho_Gc = 0.0\ngamma_s').replace("max_half_length = 3.0",
                                                                                  "max_half_length = 1.5")


def test_tensioned_parts_in_time_close_clapeyrons_budget_and_match_the_several_crack_drivers_works():
    """(D16) for constant tension: the one-crack driver's cross works ``C(a)`` (each part's one-crack hp
    solve, interpolated in ``a``) close the budget within its estimate while the tip grows and
    arrests, and one crack listed as ``[[crack]]`` (the several-crack driver: collinear hp solves of
    every configuration, (Q30)) has the same work, stored energy and half-lengths to 1e-6."""
    single = simulate(parse_scene(TENSIONED_PARTS))
    listed = simulate(parse_scene(TENSIONED_PARTS.replace("[crack]\na0 = 1.0", LISTED)))
    # the held residual's tip slope is a large strain from the start (reported, not stopping)
    assert [e.kind for e in single.events if e.kind != "large_strain"] == ["initiation", "arrest"]
    assert any(re.search(r"C\(a\), \d+ solves \(one-crack hp\)", n) for n in single.notes)
    for h in (single, listed):
        residual = np.abs(np.asarray(h.steps["budget_residual"]))
        assert np.all(residual <= np.asarray(h.steps["budget_error"]))
    assert np.allclose(np.asarray(listed.steps["crack_half_length"])[:, 0], single.steps["half_length"], rtol=1e-6)
    for k in ("work", "stored"):
        assert np.allclose(listed.steps[k], single.steps[k], rtol=1e-6, atol=0.0), k
