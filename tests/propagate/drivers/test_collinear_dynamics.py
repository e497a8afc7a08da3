"""Several cracks in time (issue 27, "Dynamics"): one equation of motion per tip, against the
single-crack dynamic driver (an independent code: interpolants in a, not solves per evaluation),
the energy budget through a coalescence, resume bit for bit, and what is refused."""

from __future__ import annotations

import numpy as np
import pytest

from propagate import simulate
from propagate.scene import parse_scene
from tests.propagate.drivers.resumed import cut_resume_and_compare

DYNAMIC = """
name = "{name}"
[material]
E = 1.0
nu = 0.25
{cracks}
[load]
rate = 0.001
duration = {duration}
[criterion]
kind = "griffith"
gamma_s = 0.001
[stop]
max_half_length = {top}
[dynamics]
mode = "dynamic"
density = 1.0
mobility = 10.0
outputs = {outputs}
[output]
profile_points = 11
"""


#: two equal cracks that grow into each other and merge
MERGING = """
[[crack]]
centre = -1.2
a0 = 1.0
[[crack]]
centre = 1.2
a0 = 1.0
[cracks]
coalescence_gap = 0.05
"""


def scene(cracks: str, name: str = "dyn", duration: float = 60.0, top: float = 3.0, outputs: int = 31) -> str:
    return DYNAMIC.format(name=name, cracks=cracks, duration=duration, top=top, outputs=outputs)


def test_cracks_far_apart_move_as_the_single_crack_of_the_one_crack_driver():
    """Each crack of a pair ``d`` apart moves as one crack does, up to the interaction ``O(d^-2)``;
    the single crack is run by the one-crack dynamic driver (tip-state interpolants in a)."""
    single = simulate(parse_scene(scene("[crack]\na0 = 1.0\n", duration=45.0, top=1.6)))
    t, a = single.steps["time"], single.steps["half_length"]
    start = single.first_event("initiation").time
    changes, delays = [], []
    for d in (20.0, 40.0):
        pair = simulate(parse_scene(scene(f"[[crack]]\ncentre = 0.0\na0 = 1.0\n[[crack]]\ncentre = {d}\na0 = 1.0\n",
                                          duration=45.0, top=1.6)))
        s = pair.steps
        n = min(len(pair), len(single)) - 1
        assert np.array_equal(s["time"][:n], t[:n]) and a[n - 1] > 1.3
        changes.append(np.max(np.abs(s["crack_half_length"][:n, 0] - a[:n]) / a[:n]))
        delays.append(start - pair.first_event("initiation").time)
    assert changes[0] < 5e-3 and delays[0] > 0.0          # the neighbour helps: it starts earlier
    np.testing.assert_allclose([changes[0] / changes[1], delays[0] / delays[1]], [4.0, 4.0], rtol=0.1)


@pytest.fixture(scope="module")
def merged():
    return simulate(parse_scene(scene(MERGING)))


def test_the_budget_closes_through_a_coalescence_and_the_merge_energy_is_the_volume_jump(merged):
    """``work - stored`` (the volumes) against the tips' motion and ``G`` (Q6) to the integrator's
    tolerance, with the merge's ``(sigma/2) (V_merged - V_pair)`` counted: recomputed here from two
    static solves of the symmetric pair at the event (inner tips +-gap/2, outer tips from the event)."""
    from quasistatic.collinear import solve_collinear
    s = merged.steps
    assert np.all(np.abs(s["budget_residual"]) <= s["budget_error"] + 1e-12 * np.abs(s["work"]))
    ev = merged.first_event("coalescence")
    lo, hi = (float(v) for v in ev.message.split("one crack from ")[1].split(";")[0].split(" to "))
    g = 0.05
    kw = {"nu": 0.25, "sigma": ev.load, "tol": 1e-10}
    one = solve_collinear("lefm", centres=[0.5 * (lo + hi)], half_lengths=[0.5 * (hi - lo)], **kw)
    pair = solve_collinear("lefm", centres=[0.5 * (lo - g / 2), 0.5 * (hi + g / 2)],
                           half_lengths=[0.5 * (-g / 2 - lo), 0.5 * (hi - g / 2)], **kw)
    jump = 0.5 * ev.load * (one.crack_volume(0) - pair.crack_volume(0) - pair.crack_volume(1))
    np.testing.assert_allclose(float(s["coalescence_energy"][-1]), jump, rtol=1e-8)
    assert jump > 0.0


def test_a_cut_dynamic_history_of_several_cracks_resumes_bit_for_bit(tmp_path):
    path = tmp_path / "dyn.h5"
    (tmp_path / "dyn.toml").write_text(scene(MERGING, outputs=21))
    full = simulate(str(tmp_path / "dyn.toml"), out=str(path))
    cut_resume_and_compare(path, full, int(full.first_event("initiation").step) + 2)


MASS = "mobility = 10.0\ntip_mass = 0.5\nsurface_density = 0.1"


def test_massive_tips_far_apart_move_as_the_one_crack_drivers_massive_tip():
    """With a tip mass and a surface mass the speeds are states (D6); each crack of a pair ``d``
    apart still moves as the one-crack driver's single crack (its own code: interpolants in a and
    one (a, v) state), to ``O(d^-2)``; and the budget closes with the tips' kinetic energy in it."""
    single = simulate(parse_scene(scene("[crack]\na0 = 1.0\n", duration=45.0, top=1.6).replace("mobility = 10.0", MASS)))
    a = single.steps["half_length"]
    changes = []
    for d in (20.0, 40.0):
        pair = simulate(parse_scene(scene(f"[[crack]]\ncentre = 0.0\na0 = 1.0\n[[crack]]\ncentre = {d}\na0 = 1.0\n",
                                          duration=45.0, top=1.6).replace("mobility = 10.0", MASS)))
        s = pair.steps
        n = min(len(pair), len(single)) - 1
        assert a[n - 1] > 1.1 and np.all(s["kinetic_energy"][:n] >= 0.0) and s["kinetic_energy"][n - 1] > 0.0
        changes.append(np.max(np.abs(s["crack_half_length"][:n, 0] - a[:n]) / a[:n]))
        assert np.all(np.abs(s["budget_residual"]) <= s["budget_error"] + 1e-12 * np.abs(s["work"]))
    assert changes[0] < 5e-3
    np.testing.assert_allclose(changes[0] / changes[1], 4.0, rtol=0.15)


def test_massive_tips_coast_past_g_equal_r_and_arrest_where_their_speed_vanishes(tmp_path):
    """Unloading a pair of massive tips: each stops where its speed reaches 0, later than its G
    falls to R (inertia); the arrest is that instant, between two outputs, with every tip's G below R
    there; the run resumes bit for bit from a row where some tips still coast."""
    text = unloading(1e-9).replace("mobility = 50.0", "mobility = 50.0\ntip_mass = 2.0")
    path = tmp_path / "m.h5"
    (tmp_path / "m.toml").write_text(text)
    run = simulate(str(tmp_path / "m.toml"), out=str(path))
    massless = simulate(parse_scene(unloading(1e-9)))
    arrest, early = run.first_event("arrest"), massless.first_event("arrest")
    assert arrest is not None and arrest.time > early.time
    assert not np.any(np.isclose(run.steps["time"], arrest.time, rtol=1e-6, atol=0.0))
    from quasistatic.collinear import solve_collinear
    tips = [float(v) for v in arrest.message.split("tips at ")[1].split(", ")]
    static = solve_collinear("lefm", centres=[0.5 * (tips[0] + tips[1]), 0.5 * (tips[2] + tips[3])],
                             half_lengths=[0.5 * (tips[1] - tips[0]), 0.5 * (tips[3] - tips[2])], nu=0.25,
                             sigma=arrest.load, tol=1e-12)
    assert max(t.energy_release_rate for t in static.tips) < 2.0 * 0.001
    s = run.steps
    assert np.all(np.abs(s["budget_residual"]) <= s["budget_error"] + 1e-12 * np.abs(s["work"]))
    grew = s["tip_grew"].astype(bool)
    cut_resume_and_compare(path, run, int(np.flatnonzero(grew.any(axis=1) & ~grew.all(axis=1))[0]) + 1)


def test_the_meeting_tips_kinetic_energy_is_counted_at_a_merge():
    """Two massive cracks that coalesce: the budget still closes after the merge, where the two
    meeting tips' kinetic energy leaves with them (into coalescence_energy, with the cut ligament's)."""
    run = simulate(parse_scene(scene(MERGING).replace("mobility = 10.0", MASS)))
    merge = run.first_event("coalescence")
    assert merge is not None and "kinetic energy" in merge.message
    impact = float(merge.message.split("kinetic energy ")[1].split(" ")[0])
    assert impact > 0.0
    s = run.steps
    assert np.all(np.abs(s["budget_residual"]) <= s["budget_error"] + 1e-12 * np.abs(s["work"]))


def test_a_row_of_two_cracks_per_cell_closes_both_ligaments_together_and_separates():
    """In a row of two cracks per cell each crack faces the other on both sides, and the two
    ligaments close at the same instant: the first merges them, the second (already at the gap)
    cuts the body through: one coalescence and a separation at one step, the run ended there, the
    budget closed."""
    text = scene("""
[[crack]]
centre = -1.0
a0 = 0.6
[[crack]]
centre = 1.0
a0 = 0.4
[cracks]
period = 4.0
coalescence_gap = 0.1
""", duration=80.0, outputs=21)
    hist = simulate(parse_scene(text))
    kinds = [(e.step, e.kind) for e in hist.events]
    last = len(hist) - 1
    assert (last, "coalescence") in kinds and (last, "separation") in kinds and bool(hist.steps["ended"][-1])
    s = hist.steps
    assert np.all(np.abs(s["budget_residual"]) <= s["budget_error"] + 1e-12 * np.abs(s["work"]))


UNLOADED = """
[[crack]]
centre = -3.0
a0 = 1.0
[[crack]]
centre = 3.0
a0 = 0.8
"""


def unloading(rtol: float, outputs: int = 31) -> str:
    """Two unequal LEFM cracks (every tip different) loaded to 0.03 and unloaded: the tips stop one
    by one while the load falls."""
    return (scene(UNLOADED, name="unload", outputs=outputs)
            .replace("rate = 0.001\nduration = 60.0", "times = [0.0, 30.0, 60.0]\nvalues = [0.0, 0.03, 0.0]")
            .replace("mobility = 10.0", f"mobility = 50.0\nrtol = {rtol}"))


def test_the_arrest_of_several_tips_is_located_where_the_last_moving_tips_g_is_the_resistance():
    """Each tip stops at its own terminal event (its G falling to R, the speed continued smoothly below
    R inside the step), so the arrest falls between output times and is located, not reported at the
    next output: its time agrees at rtol 1e-6 and 1e-11 to 1e-9, and an independent static solve at
    the tips it records, at the load of that instant, gives the largest G equal to R."""
    from quasistatic.collinear import solve_collinear
    runs = [simulate(parse_scene(unloading(rtol))) for rtol in (1e-6, 1e-11)]
    arrests = [r.first_event("arrest") for r in runs]
    assert all(a is not None for a in arrests)
    np.testing.assert_allclose(arrests[0].time, arrests[1].time, rtol=1e-9)
    outputs = runs[1].steps["time"]
    assert not np.any(np.isclose(outputs, arrests[1].time, rtol=1e-6, atol=0.0))    # between two rows
    tips = [float(v) for v in arrests[1].message.split("tips at ")[1].split(", ")]
    static = solve_collinear("lefm", centres=[0.5 * (tips[0] + tips[1]), 0.5 * (tips[2] + tips[3])],
                             half_lengths=[0.5 * (tips[1] - tips[0]), 0.5 * (tips[3] - tips[2])], nu=0.25,
                             sigma=arrests[1].load, tol=1e-12)
    g = np.array([t.energy_release_rate for t in static.tips])
    resistance = 2.0 * 0.001                                  # Griffith's 2 gamma_s
    np.testing.assert_allclose(g.max(), resistance, rtol=1e-8)
    assert np.all(g <= resistance * (1.0 + 1e-8))
    # the tips start and stop at their own times: rows with all four moving, and rows with only some
    moving = runs[1].steps["tip_grew"].astype(bool).sum(axis=1)
    assert np.any(moving == 4) and np.any((moving > 0) & (moving < 4))


def test_a_dynamic_history_cut_while_some_tips_have_stopped_resumes_bit_for_bit(tmp_path):
    """Which tips move is part of the state (each row's tip_grew): a history cut after the first tip
    stopped and before the arrest continues as the whole run did."""
    path = tmp_path / "u.h5"
    (tmp_path / "u.toml").write_text(unloading(1e-8))
    full = simulate(str(tmp_path / "u.toml"), out=str(path))
    grew = full.steps["tip_grew"].astype(bool)
    keep = int(np.flatnonzero(grew.any(axis=1) & ~grew.all(axis=1))[0]) + 1    # some stopped, some not
    cut_resume_and_compare(path, full, keep)


def test_a_merge_past_max_half_length_ends_the_run_there():
    """A coalescence can make a crack longer than stop.max_half_length at once; its stop event, which
    waits for the largest half-length to cross the stop, would never fire, and the merged crack ran
    on unbounded.  It ends the run at the merge."""
    run = simulate(parse_scene(scene("""
[[crack]]
centre = -2.0
a0 = 1.0
[[crack]]
centre = 2.5
a0 = 0.8
""").replace("rate = 0.001\nduration = 60.0", "times = [0.0, 30.0, 60.0]\nvalues = [0.0, 0.034, 0.0]")
            .replace("mobility = 10.0", "mobility = 200.0")))
    kinds = [e.kind for e in run.events]
    assert kinds[-2:] == ["coalescence", "max_half_length"]
    assert run.events[-1].time == run.events[-2].time == run.steps["time"][-1]
    assert float(np.nanmax(run.steps["crack_half_length"][-1])) == run.events[-1].half_length > 3.0


TENSIONED = DYNAMIC.replace("[criterion]\nkind = \"griffith\"\ngamma_s = 0.001",
                            "[surface]\nmodel = \"constant\"\ngamma0 = 0.05\n[criterion]\nkind = \"energy\"\n"
                            "rho_Gc = 0.0\ngamma_s = {gamma_s}")


@pytest.mark.parametrize("gamma_s, moving", [(0.0005, False), (0.00005, True)], ids=["frozen", "moving"])
def test_the_large_strain_event_of_one_listed_crack_is_the_one_crack_drivers_in_time(gamma_s, moving):
    """``large_strain`` of several cracks in time: the first instant a tip's ``|u2,1| = (sigma/E) |phi_T|``
    passes ``stop.large_strain``, exact in time, once; before initiation (the frozen configuration, the
    load's linear pieces) and while the tips move (an event of the integration). One crack given as a
    ``[[crack]]`` entry with a ``[cracks]`` table runs the several-crack driver; the one-crack driver
    (tip-state interpolants in ``a``) is the independent truth: the same instant to 1e-9."""
    text = lambda cracks: TENSIONED.format(name="strained", cracks=cracks, duration=30.0, top=1.6, outputs=31,
                                           gamma_s=gamma_s)
    single = simulate(parse_scene(text("[crack]\na0 = 1.0\n")))
    listed = simulate(parse_scene(text("[[crack]]\ncentre = 0.0\na0 = 1.0\n[cracks]\ncoalescence_gap = 0.001\n")))
    ours, theirs = ([e for e in h.events if e.kind == "large_strain"] for h in (listed, single))
    assert len(ours) == len(theirs) == 1 and "crack 0" in ours[0].message
    assert ours[0].time == pytest.approx(theirs[0].time, rel=1e-9)
    assert (ours[0].time > listed.first_event("initiation").time) == moving


@pytest.mark.parametrize("keep", [4, 10], ids=["before the strain event", "after it"])
def test_a_tensioned_dynamic_history_cut_around_its_large_strain_event_resumes_bit_for_bit(tmp_path, keep):
    """The event is recorded once: a run resumed after it does not record it again, one resumed
    before it records it at the same instant."""
    listed = "[[crack]]\ncentre = 0.0\na0 = 1.0\n[cracks]\ncoalescence_gap = 0.001\n"
    text = TENSIONED.format(name="strained", cracks=listed, duration=12.0, top=3.0, outputs=13, gamma_s=0.00005)
    path = tmp_path / "full.h5"
    full = simulate(parse_scene(text), out=str(path))
    assert [e.kind for e in full.events].count("large_strain") == 1
    assert full.first_event("large_strain").step in range(4, 10)
    cut_resume_and_compare(path, full, keep=keep)


#: the pair's inner faces under a compressive profile (|x| < 0.8): the linear solution interpenetrates there
SQUEEZED = scene(MERGING, duration=30.0, top=1.03, outputs=11).replace(
    "[load]\n", '[load]\npattern = "profile"\nx = [0.0, 0.8, 1.0, 10.0]\np = [-3.0, -3.0, 1.0, 1.0]\n')


@pytest.mark.parametrize("policy", ["stop", "continue"])
def test_a_dynamic_pair_whose_faces_interpenetrate_says_so_once_and_stops_unless_told_to_go_on(tmp_path, policy):
    """The dynamic driver of several cracks judges every output row's configuration, as the
    quasi-static loop judges every step's (before, an inadmissible state was only a 0 in the
    ``admissible`` column): an ``interpenetration`` event at the first loaded output, once in the run;
    ``stop.on_inadmissible = "stop"`` ends the run there, ``"continue"`` goes on; a cut run resumes
    bit for bit without a second event."""
    text = SQUEEZED.replace("[stop]\n", f'[stop]\non_inadmissible = "{policy}"\n')
    path = tmp_path / "h.h5"
    hist = simulate(parse_scene(text), out=str(path))
    events = [e for e in hist.events if e.kind == "interpenetration"]
    assert len(events) == 1 and events[0].step == 1 and "crack" in events[0].message
    assert hist.steps["admissible"][1] == 0
    if policy == "stop":
        assert len(hist) == 2 and hist.stopped_by_admissibility
    else:
        assert len(hist) > 4 and not hist.stopped_by_admissibility and hist.first_event("initiation") is not None
        cut_resume_and_compare(path, hist, keep=3)
