"""Several cracks under a load made of parts (``[[load.parts]]`` on ``[[crack]]`` entries; issues 26 and
27, docs/collinear_loads.md (Q27)): each tip's ``G`` and the lead part's critical factor against a
direct solve of the summed load, one crack in a list against the single crack's loop, a uniform
compressive part against the far field's shifted critical load, the example, resume and refusals."""

import math
import shutil
from pathlib import Path

import numpy as np
import pytest

from propagate.cli import main
from propagate.drivers.run import simulate
from propagate.physics.collinear_parts import CombinedCollinearTips
from propagate.physics.collinear_tips import CollinearTips
from propagate.scene import parse_scene
from quasistatic.collinear import solve_collinear
from quasistatic.loads import Profile
from quasistatic.models.line_loads import LineLoad, from_pattern

from .refused import refused_in_one_line
from .resumed import cut_resume_and_compare

ROOT = Path(__file__).resolve().parents[3]

#: a pair in a residual field (compressive beyond |x| = 3.2, held) with a wedge at each centre (held)
#: and the far field ramped (the lead part)
PAIR = """
name = "pair parts"
[material]
E = 1.0
nu = 0.33
[surface]
model = "lefm"
[[crack]]
centre = -1.3
a0 = 1.0
[[crack]]
centre = 1.3
a0 = 1.0
[cracks]
da = 0.02
coalescence_gap = 0.02
[[load.parts]]
pattern = "profile"
x = [0.0, 2.6, 3.2, 10.0]
p = [0.0, 0.0, -1.0, -1.0]
hold = 0.1
[[load.parts]]
pattern = "wedge"
position = 0.2
hold = 0.01
[[load.parts]]
pattern = "remote"
start = 0.0
stop = 0.1
steps = 41
[criterion]
kind = "energy"
rho_Gc = 0.0015
gamma_s = 0.0005
[stop]
max_half_length = 4.0
[numerics]
tol = 1e-8
"""

TENSION = PAIR.replace('model = "lefm"', 'model = "constant"\ngamma0 = 0.05')
#: tips grown by different amounts: every crack's loads are off its centre
ENDS = [(-2.34, -0.28), (0.26, 2.42)]
#: the far field as a pressure on every face (body coordinates over L = 1)
EVERYWHERE = LineLoad(pieces=((-100.0, 100.0, 1.0, 1.0),))


def summed(scene, k: int, lead: float) -> LineLoad:
    """The parts at level ``k`` (the lead at ``lead``) as one line load over ``E`` (the far field a pressure)."""
    forces, pieces = [], []
    for j, (pattern, factors) in enumerate(scene.load_parts):
        f = (lead if j == scene.lead_part else factors[k]) / scene.E
        unit = EVERYWHERE if pattern.kind == "remote" else from_pattern(pattern, scene.layout.centres, 1.0)
        forces += [(x, f * p) for x, p in unit.forces]
        pieces += [(lo, hi, f * p0, f * p1) for lo, hi, p0, p1 in unit.pieces]
    return LineLoad(tuple(forces), tuple(pieces))


def direct(scene, ends, load: LineLoad):
    sol = solve_collinear(scene.model, centres=[0.5 * (lo + hi) for lo, hi in ends],
                          half_lengths=[0.5 * (hi - lo) for lo, hi in ends], nu=scene.nu, sigma=0.0, load=load,
                          gamma0=scene.gamma0 / scene.E, tol=1e-10)
    return sol, np.array([t.energy_release_rate for t in sol.tips]) * scene.E


@pytest.mark.parametrize("text", [PAIR, TENSION], ids=["lefm", "constant"])
def test_each_tips_g_and_critical_factor_are_a_direct_solve_of_the_summed_load(text):
    """(Q27) at a configuration whose loads are off every crack's centre: the parts' amplitudes
    summed per tip give the ``G`` of one solve of the summed line load (forces, the residual's pieces
    and the far field as a pressure on every face), within both estimates; and at each tip's
    critical lead factor that solve's ``G`` at that tip is ``R``."""
    scene = parse_scene(text)
    tips = CombinedCollinearTips(scene)
    k, lead = 30, 0.05
    state = tips.state(ENDS, k)
    g = state.release_rates(lead, scene.E)
    sol, g_direct = direct(scene, ENDS, summed(scene, k, lead))
    bound = 2.0 * (state.g_error + np.array([t.energy_release_rate_error for t in sol.tips]) * scene.E / g_direct)
    assert np.all(np.abs(g / g_direct - 1.0) <= np.maximum(bound, 1e-12)), (g, g_direct)
    assert np.all(np.abs(g / g_direct - 1.0) < 1e-7)
    R = 2.0 * (0.0015 + 0.0005)
    critical = state.critical_loads(R, scene.E)
    assert np.all(np.isfinite(critical)) and np.all(critical > 0.0)
    for i in (0, 3):                                          # an outer and an inner tip
        _, g_at = direct(scene, ENDS, summed(scene, k, critical[i]))
        assert g_at[i] == pytest.approx(R, rel=1e-7), i


def test_the_faces_kinks_of_the_parts_are_one_solve_of_the_summed_load():
    """(Q28) for parts: the faces' slopes either side of every wedge force, each part's taken at all
    the parts' forces (the profile's and the far field's are continuous there) and summed with the
    factors, are those of one solve of the summed line load (at tol 1e-10).  Their difference follows
    the parts' tol (measured: 5e-8 at the scene's 1e-8, 1.1e-9 at 1e-10), so the parts are solved at
    1e-10 here and agree to 1e-8."""
    from quasistatic.collinear_solution import slope_limits
    scene = parse_scene(TENSION.replace("tol = 1e-8", "tol = 1e-10"))
    tips = CombinedCollinearTips(scene)
    k, lead = 30, 0.05
    assert tips.kink_points.size == 4 and all(p.kink_points is tips.kink_points for p in tips.parts)
    kinks = tips.state(ENDS, k).face_kinks(lead, scene.E)
    sol, _ = direct(scene, ENDS, summed(scene, k, lead))
    want = np.abs(slope_limits(sol.rep, tips.kink_points)).max(axis=1)
    np.testing.assert_allclose(kinks, want, rtol=1e-8)
    assert np.all(kinks > 0.0)


def one_crack(text: str) -> str:
    return text.replace("[crack]\na0 = 1.0\nda = 0.01\n", "[[crack]]\ncentre = 0.0\na0 = 1.0\n[cracks]\nda = 0.01\n")


SINGLE = """
name = "one"
[material]
E = 1.0
nu = 0.25
[surface]
model = "constant"
gamma0 = 0.05
[crack]
a0 = 1.0
da = 0.01
[[load.parts]]
pattern = "profile"
x = [0.0, 1.2, 1.5, 4.0]
p = [0.0, 0.0, -1.0, -1.0]
hold = 0.05
[[load.parts]]
pattern = "remote"
start = 0.0
stop = 0.1
steps = 21
[criterion]
kind = "energy"
rho_Gc = 0.0
gamma_s = 0.001
[stop]
max_half_length = 1.5
[numerics]
tol = 1e-8
"""


@pytest.mark.parametrize("model", ["lefm", "constant"])
def test_one_crack_in_a_list_is_the_single_cracks_parts_loop(model):
    """One crack as a ``[[crack]]`` entry is solved by the collinear methods (isolated closed forms and
    a correction, or hp on meshes graded to the breakpoints) and combined per tip (Q27); the single
    crack's loop solves the symmetric problem and combines (L17): the same events at the same steps,
    and the same critical loads and ``G`` within the tolerances."""
    text = SINGLE if model == "constant" else SINGLE.replace('model = "constant"\ngamma0 = 0.05', 'model = "lefm"')
    single, listed = simulate(parse_scene(text)), simulate(parse_scene(one_crack(text)))
    assert len(single) == len(listed) > 20
    assert [(e.kind, e.step) for e in single.events] == [(e.kind, e.step) for e in listed.events]
    assert "arrest" in [e.kind for e in listed.events]
    a, b = single.steps, listed.steps
    assert np.array_equal(a["half_length"], b["half_length"])
    rel = 1e-12 if model == "lefm" else 1e-7
    assert np.allclose(a["critical_load"], b["critical_load"], rtol=rel, atol=0.0)
    assert np.allclose(a["energy_release_rate"], b["energy_release_rate"], rtol=2 * rel, atol=1e-300)


#: two wedges on faces of small tension: one held at +-0.4, one ramped at the centre
KINKED_PARTS = SINGLE.replace("gamma0 = 0.05", "gamma0 = 0.01").replace("""pattern = "profile"
x = [0.0, 1.2, 1.5, 4.0]
p = [0.0, 0.0, -1.0, -1.0]
hold = 0.05""", """pattern = "wedge"
position = 0.4
hold = 0.004""").replace("""pattern = "remote"
start = 0.0
stop = 0.1
steps = 21""", """pattern = "wedge"
position = 0.0
start = 0.0
stop = 0.01
steps = 21""").replace("[stop]\n", "[stop]\nlarge_strain = 0.21\n")


def test_the_kink_of_parts_is_the_sum_of_their_one_sided_slopes_for_one_crack_as_for_a_listed_one():
    """(Q28) for one crack under parts: each part's one-sided slopes at every part's forces, summed
    with the factors.  The single crack's loop (``face_sides1`` on the half crack's hp series) and one
    crack as a ``[[crack]]`` entry (``slope_limits`` on the whole crack's meshes) agree to 1e-7 at every
    level, and report ``large_strain`` at the same level: the first where the centre's kink ``F/(2
    gamma0)`` (C3) passes 0.21, F = 0.0045.  (The single crack summed the parts' kink magnitudes
    before: 0.227 at F = 0.0025, four levels early here, and blind to a part without forces, whose
    slope at another part's force adds to the kink there.)"""
    scene = parse_scene(KINKED_PARTS)
    single, listed = simulate(scene), simulate(parse_scene(one_crack(KINKED_PARTS)))
    ours, theirs = ([e for e in h.events if e.kind == "large_strain"] for h in (listed, single))
    assert len(ours) == len(theirs) == 1 and ours[0].step == theirs[0].step
    assert ours[0].load == theirs[0].load == pytest.approx(0.0045, rel=1e-12)
    assert "at the wedge force at x = 0 " in ours[0].message
    from propagate.physics.combined_tips import CombinedTips
    tips, listed_tips = CombinedTips(scene), CombinedCollinearTips(parse_scene(one_crack(KINKED_PARTS)))
    for k in (0, 4, 9, 20):
        kink = listed_tips.state([(-1.0, 1.0)], k).face_kinks(float(scene.loads[k]), scene.E).max()
        assert tips.state(1.0, k)[0].face_slope1 == pytest.approx(float(kink), rel=1e-7), k
    assert tips.state(1.0, 9)[0].face_slope1 == pytest.approx(0.0045 / 0.02, rel=1e-9)


def test_a_uniform_compressive_part_shifts_the_far_fields_critical_load_by_its_hold(tmp_path):
    """A pressure ``-P`` on every face held beside the ramped far field is the far field ``sigma - P``
    (their sum on the faces), so the lead factor's critical load is the far field's plus ``P``, tip by
    tip; below it the summed amplitude closes every tip: interpenetration events, and ``G = 0``."""
    held = 0.02
    body = PAIR[:PAIR.index("[[load.parts]]")] + "{load}" + PAIR[PAIR.index("[criterion]"):]
    text = body.format(load=f"""[[load.parts]]
pattern = "profile"
x = [0.0, 50.0]
p = [-1.0, -1.0]
hold = {held}
[[load.parts]]
pattern = "remote"
start = 0.0
stop = 0.1
steps = 41
""").replace("max_half_length = 4.0", 'max_half_length = 4.0\non_inadmissible = "continue"')
    parts = parse_scene(text)
    far = parse_scene(body.format(load="[load]\nstart = 0.0\nstop = 0.1\nsteps = 41\n"))
    state = CombinedCollinearTips(parts).state(ENDS, 0)
    alone = CollinearTips(far).state(ENDS)
    R = 2.0 * (0.0015 + 0.0005)
    assert np.allclose(state.critical_loads(R, 1.0), alone.critical_loads(R, 1.0) + held, rtol=1e-12, atol=0.0)
    assert np.all(state.release_rates(0.5 * held, 1.0) == 0.0)
    assert any("interpenetrate" in n and "closes it" in n for n in CombinedCollinearTips(parts).state(ENDS, 0).notes)
    path = tmp_path / "parts.h5"
    hist, ref = simulate(parts, out=str(path)), simulate(far)
    assert hist.first_event("initiation").load == pytest.approx(ref.first_event("initiation").load + held, rel=1e-12)
    # judged at every level (the summed load changes with it), not only once per configuration; at the
    # level where the parts cancel (the lead at the hold) nothing closes: their rounding is no event
    closed = {e.step for e in hist.events if e.kind == "interpenetration"}
    assert closed == set(np.flatnonzero(hist.steps["load"] < held - 1e-12))
    assert not any(e.kind == "inaccurate" for e in hist.events)
    assert np.all(hist.steps["energy_release_rate"][hist.steps["load"] <= held] == 0.0)
    cut_resume_and_compare(path, hist, keep=4)                 # inside the closed levels


def test_the_example_pair_links_up_arrests_in_the_compressive_zone_and_resumes_bit_for_bit(tmp_path):
    """``runs/pair_residual_remote.toml``: the inner tips initiate (in the residual field's stress-free
    zone, at the far field's critical load of the pair alone), the cracks coalesce, the merged crack
    arrests in the compressive zone and grows a little at every later level (a rising R-curve); a cut
    history resumes to the uninterrupted run bit for bit."""
    path = tmp_path / "full.h5"
    text = (ROOT / "runs" / "pair_residual_remote.toml").read_text().replace("max_half_length = 4.0", "max_half_length = 3.2")
    full = simulate(parse_scene(text), out=str(path))
    kinds = [e.kind for e in full.events]
    pair = parse_scene(text[:text.index("\n[[load.parts]]") + 1] + "[load]\nstart = 0.0\nstop = 0.1\nsteps = 41\n"
                       + text[text.index("[criterion]"):])
    alone = CollinearTips(pair).state([(-2.3, -0.3), (0.3, 2.3)]).critical_loads(2.0 * (0.0015 + 0.0005), 1.0)
    assert full.events[0].load == pytest.approx(float(alone.min()), rel=1e-12)
    assert kinds[:2] == ["initiation", "unstable_growth"] and "coalescence" in kinds and kinds.count("arrest") >= 2
    s = full.steps
    at_arrest = [s["half_length"][e.step] for e in full.events if e.kind == "arrest"]
    assert all(a > 2.5 for a in at_arrest) and np.all(np.diff(at_arrest) >= 0.0)
    # after the merge one crack |x| < a: the single crack's superposed closed form (L17) with (6.2), (L4),
    # K = F sqrt(pi a) + 0.1 k1_res(a) sqrt(a), at every row to 1e-10
    merged = int(full.first_event("coalescence").step) + 1
    residual = Profile(x=(0.0, 2.6, 3.2, 10.0), p=(0.0, 0.0, -1.0, -1.0))
    k_crit = math.sqrt(2.0 * (0.0015 + 0.0005) / (1.0 - 0.33**2))
    for a, crit in zip(s["half_length"][merged:], s["critical_load"][merged:], strict=True):
        assert crit == pytest.approx((k_crit - 0.1 * residual.k1(a) * math.sqrt(a)) / math.sqrt(math.pi * a), rel=1e-10)
    part = tmp_path / "part.h5"
    shutil.copy(path, part)
    cut_resume_and_compare(part, full, keep=len(full) // 2, profiles=("crack_opening",))


BAD = [
    ("a wedge off a crack", ("position = 0.2", "position = 1.0"), "load.parts[1].position"),
    ("a dynamic pair's part with a quasi-static ramp",
     [("[stop]", '[dynamics]\nmode = "dynamic"\ndensity = 1.0\nmobility = 1.0\nkinetics = "linear"\n[stop]'),
      ("da = 0.02\n", ""), ("start = 0.0\nstop = 0.1\nsteps = 41", "times = [0.0, 1.0]\nvalues = [0.0, 0.1]"),
      ("hold = 0.01", "start = 0.0\nstop = 0.01\nsteps = 3")],
     "load.parts[1].stop is a key of the quasi-static ramp"),
]


@pytest.mark.parametrize("name,edit,needle", BAD, ids=[b[0] for b in BAD])
def test_bad_parts_on_several_cracks_exit_2_in_one_line_naming_the_key(tmp_path, name, edit, needle):
    text = PAIR
    for old, new in edit if isinstance(edit, list) else [edit]:
        assert old in text, old
        text = text.replace(old, new, 1)
    refused_in_one_line(tmp_path, text, needle)


@pytest.mark.parametrize("text", [PAIR, SINGLE], ids=["pair", "one crack"])
def test_the_field_of_a_load_made_of_parts_is_refused_in_one_line(tmp_path, capsys, text):
    """A step's stored load is the lead part's factor; the field of the lead alone would be another
    problem's: ``propagate field`` exits 2 in one line naming load.parts."""
    scene = tmp_path / "s.toml"
    scene.write_text(text.replace("max_half_length = 4.0", "max_half_length = 1.1").replace(
        "max_half_length = 1.5", "max_half_length = 1.05"))
    assert main(["run", str(scene), "--out", str(tmp_path / "h.h5"), "--quiet"]) in (0, 1)
    capsys.readouterr()
    code = main(["field", str(tmp_path / "h.h5"), "--step", "0", "--netcdf", str(tmp_path / "f.nc")])
    err = capsys.readouterr().err
    assert code == 2 and len(err.strip().splitlines()) == 1 and "load.parts" in err, err
    assert not (tmp_path / "f.nc").exists()


ROW = """
name = "row parts"
[material]
E = 1.0
nu = 0.25
[crack]
a0 = 1.0
da = 0.02
row = "periodic"
period = 4.0
[[load.parts]]
pattern = "wedge"
position = 0.0
hold = 0.01
[[load.parts]]
pattern = "remote"
start = 0.0
stop = 0.05
steps = 26
[criterion]
kind = "griffith"
gamma_s = 0.001
[stop]
max_half_length = 1.9
"""


def test_a_row_under_a_held_centre_wedge_and_the_ramped_far_field_has_the_superposed_closed_forms():
    """A periodic row of period ``W``: ``K = F_w / sqrt((W/2) sin(2 pi a/W)) + sigma sqrt(W tan(pi a/W))``
    ((Q24) and Irwin's width correction, docs/collinear.md), so at every row the far field's
    critical load with the wedge held is ``(K_c - F_w k_w(a)) / k_sigma(a)``, ``K_c^2 = 2 gamma_s/(1 - nu^2)``,
    to 1e-10 (the wedge's share ``F_w k_w`` is below ``K_c``: the row initiates on the far field and runs)."""
    hist = simulate(parse_scene(ROW))
    s, W = hist.steps, 4.0
    k_c = math.sqrt(2.0 * 0.001 / (1.0 - 0.25**2))
    for a, crit in zip(s["half_length"], s["critical_load"], strict=True):
        k_w = 1.0 / math.sqrt(0.5 * W * math.sin(2.0 * math.pi * a / W))
        k_s = math.sqrt(W * math.tan(math.pi * a / W))
        assert crit == pytest.approx((k_c - 0.01 * k_w) / k_s, rel=1e-10)
    assert [e.kind for e in hist.events][:2] == ["initiation", "unstable_growth"]
