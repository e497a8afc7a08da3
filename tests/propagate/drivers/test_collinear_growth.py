"""Growth of several cracks on one line and of a periodic row (issue 27): the loop against closed
forms (the critical loads of two equal cracks and of the row, a merged crack's Griffith G), each
tip's own criterion, coalescence, separation, a one-crack list against today's scene row for row,
resume bit for bit, the stored layout and bad input."""

from __future__ import annotations

import math
import subprocess
import sys

import h5py
import numpy as np
import pytest
from scipy.special import ellipe, ellipkm1

from propagate import simulate
from propagate.files.history import PROFILE_FIELDS, STEP_FIELDS, load
from propagate.scene import SceneError, parse_scene
from tests.propagate.drivers.resumed import cut_resume_and_compare

NU = 0.25
GAMMA_S = 0.001
RESISTANCE = 2.0 * GAMMA_S           # griffith: G >= 2 gamma_s

BASE = """
name = "pair"
[material]
E = 1.0
nu = 0.25
{cracks}
[load]
start = 0.0
stop = {stop}
steps = {steps}
[criterion]
kind = "griffith"
gamma_s = 0.001
[stop]
max_half_length = {top}
[output]
profile_points = 21
"""

PAIR = """
[[crack]]
centre = -1.2
a0 = 1.0
[[crack]]
centre = 1.2
a0 = 1.0
[cracks]
da = 0.02
"""


def scene(cracks: str, stop: float = 0.06, steps: int = 31, top: float = 3.0) -> str:
    return BASE.format(cracks=cracks, stop=stop, steps=steps, top=top)


def two_equal_inner_k(b: float, c: float) -> float:
    """``K / sigma`` at the inner tips of the cracks ``b < |x| < c`` (tests/quasistatic/test_collinear.py, (Q7))."""
    k2 = 1.0 - (b / c) ** 2
    ratio = ellipe(k2) / ellipkm1((b / c) ** 2)      # K(k2) from 1 - k2, exact as b -> 0
    return math.sqrt(math.pi * c) * (ratio - (b / c) ** 2) / (math.sqrt(k2) * math.sqrt(b / c))


@pytest.fixture(scope="module")
def pair():
    return simulate(parse_scene(scene(PAIR)))


def test_one_crack_in_a_list_is_todays_scene_row_for_row():
    single = simulate(parse_scene(scene("[crack]\na0 = 1.0\nda = 0.02\n", stop=0.06, steps=13)))
    listed = simulate(parse_scene(scene("[[crack]]\ncentre = 0.0\na0 = 1.0\nda = 0.02\n", stop=0.06, steps=13)))
    assert len(single) == len(listed) > 13
    for k in STEP_FIELDS:
        assert np.array_equal(single.steps[k], listed.steps[k], equal_nan=True), k
    for k in PROFILE_FIELDS:
        assert np.array_equal(single.profiles[k], listed.profiles[k], equal_nan=True), k
    assert [e.as_dict() for e in single.events] == [e.as_dict() for e in listed.events]


def test_two_equal_cracks_initiate_at_the_inner_tips_at_the_elliptic_critical_load(pair):
    """Inner tips at ``|x| = b = 0.2``, outer at ``c = 2.2``: ``sigma_c = sqrt(E R / ((1 - nu^2) k^2))``."""
    k = two_equal_inner_k(0.2, 2.2)
    exact = math.sqrt(RESISTANCE / ((1.0 - NU**2) * k * k))
    init = pair.first_event("initiation")
    assert init is not None and "crack 0 right tip, crack 1 left tip" in init.message
    np.testing.assert_allclose(init.load, exact, rtol=1e-9)
    first = int(np.argmax(pair.steps["grew"]))
    assert pair.steps["tip_grew"][first].tolist() == [0, 1, 1, 0]


def test_each_tip_grows_exactly_where_its_own_criterion_holds(pair):
    s = pair.steps
    active = s["tip_active"] == 1
    holds = np.where(active, s["tip_release_rate"] >= RESISTANCE, False)
    room = ~s["ended"].astype(bool) | (s["grew"] == 1)
    assert np.array_equal(s["tip_grew"].astype(bool), holds & room[:, None])
    # an inner tip's criterion holds before the outer one's at every load, until they merge
    before = (s["cracks"] == 2) & (s["load"] > 0)
    assert np.all(s["tip_release_rate"][before, 1] > s["tip_release_rate"][before, 0])


def test_the_merged_crack_is_a_griffith_crack_of_the_merged_length(pair):
    ev = pair.first_event("coalescence")
    assert ev is not None
    s = pair.steps
    i = ev.step + 1
    assert s["cracks"][i] == 1 and s["tip_active"][i].tolist() == [1, 0, 0, 1]
    a = s["crack_half_length"][i, 0]
    griffith = (1.0 - NU**2) * s["load"][i] ** 2 * math.pi * a
    np.testing.assert_allclose(s["tip_release_rate"][i, [0, 3]], [griffith, griffith], rtol=1e-10)
    np.testing.assert_allclose(s["crack_volume"][i, 0], 2 * (1 - NU**2) * s["load"][i] * math.pi * a * a, rtol=1e-10)
    assert np.isnan(s["crack_half_length"][i, 1])


def test_a_periodic_row_initiates_at_the_tangent_formula_and_is_cut_through():
    period = 3.0
    hist = simulate(parse_scene(scene(f"[crack]\na0 = 1.0\nda = 0.02\nrow = \"periodic\"\nperiod = {period}\n")))
    exact = math.sqrt(RESISTANCE / ((1.0 - NU**2) * period * math.tan(math.pi / period)))
    np.testing.assert_allclose(hist.first_event("initiation").load, exact, rtol=1e-9)
    sep = hist.first_event("separation")
    assert sep is not None and bool(hist.steps["ended"][-1]) and sep.step == len(hist) - 1


def test_an_asymmetric_pair_amplifies_every_tip_and_the_long_crack_leads():
    """A long crack beside a short one: collinear neighbours under tension never shield each other
    (every tip's G is above its crack's single-crack Griffith G), the near tips most; the long
    crack's near tip is the first to grow."""
    hist = simulate(parse_scene(scene("""
[[crack]]
centre = -1.5
a0 = 1.0
[[crack]]
centre = 0.9
a0 = 0.4
[cracks]
da = 0.02
""", stop=0.06, steps=61)))
    s = hist.steps
    first = int(np.argmax(s["grew"]))
    assert s["tip_grew"][first, 1] == 1 and s["tip_grew"][first, 2:].tolist() == [0, 0]
    rows = (s["cracks"] == 2) & (s["load"] > 0)
    single = (1.0 - NU**2) * s["load"][rows, None] ** 2 * math.pi * s["crack_half_length"][rows][:, [0, 0, 1, 1]]
    assert np.all(s["tip_release_rate"][rows] > single)
    g = s["tip_release_rate"][rows]
    assert np.all(g[:, 1] > g[:, 0]) and np.all(g[:, 2] > g[:, 3])


@pytest.mark.parametrize("cut", ["before the coalescence", "after the first increment"])
def test_a_cut_history_resumes_to_the_uninterrupted_run_bit_for_bit(tmp_path, cut):
    """Cut three rows before the coalescence, or right after the first increment (the next step's
    unstable-growth test compares with the stored row's smallest critical load)."""
    path = tmp_path / "pair.h5"
    (tmp_path / "pair.toml").write_text(scene(PAIR))
    full = simulate(str(tmp_path / "pair.toml"), out=str(path))
    keep = (int(full.first_event("coalescence").step) - 3 if cut == "before the coalescence"
            else int(full.first_event("initiation").step) + 1)
    cut_resume_and_compare(path, full, keep, profiles=("crack_opening", "crack_x1"), timeout=300)


def test_the_history_names_its_tip_and_crack_dimensions(tmp_path):
    import xarray as xr
    path = tmp_path / "pair.h5"
    hist = simulate(parse_scene(scene(PAIR, steps=11)), out=str(path))
    with xr.open_dataset(path, group="steps", engine="h5netcdf", phony_dims="sort") as ds:
        assert ds["tip_release_rate"].dims == ("step", "tip") and ds.sizes["tip"] == 4
        assert ds["crack_half_length"].dims == ("step", "crack") and ds.sizes["crack"] == 2
    ds = hist.to_xarray()
    assert ds["crack_opening"].dims == ("step", "crack", "x")
    df = hist.to_dataframe()
    assert "tip_release_rate[3]" in df.columns and df.attrs["units"]["tip_position[0]"] == "1"
    assert load(str(path)).meta["format_version"] == 5


def test_the_figures_and_the_recording_of_several_cracks(tmp_path, pair):
    from propagate.views.plots import plot_history
    from propagate.views.replay import replay
    paths = plot_history(pair, str(tmp_path / "plots"))
    names = sorted(p.rsplit("/", 1)[-1] for p in paths)
    assert names == ["dissipation.png", "profiles.png", "tip_critical_loads.png", "tip_positions.png",
                     "tip_release_rates.png"]
    rrd = replay(pair, str(tmp_path / "pair.rrd"))
    assert (tmp_path / "pair.rrd").stat().st_size > 10_000 and rrd.endswith(".rrd")


@pytest.mark.parametrize("cracks, key", [
    ("[[crack]]\ncentre = 0.0\na0 = 1.0\n[[crack]]\ncentre = 1.5\na0 = 1.0\n[cracks]\nda = 0.02\n", "overlap"),
    ("[[crack]]\ncentre = 0.0\na0 = 1.0\n[[crack]]\ncentre = 2.0\na0 = 1.0\n[cracks]\nda = 0.02\n", "touch"),
    ("[crack]\na0 = 1.0\nda = 0.02\nrow = \"periodic\"\nperiod = 2.0\n", "crack.period must be larger"),
    ("[crack]\na0 = 1.0\nda = 0.02\nrow = \"periodic\"\n", "missing key crack.period"),
    ("[[crack]]\ncentre = 0.0\na0 = 1.0\n[[crack]]\ncentre = 3.0\na0 = 1.0\n", "missing key crack[0].da"),
    ("[[crack]]\ncentre = 0.0\na0 = 1.0\nrow = 'periodic'\n[cracks]\nda = 0.02\n", "unknown key crack[0].row"),
    (PAIR.replace("[cracks]", "[cracks]\ncoalescence_gap = 0.4"), "cracks.coalescence_gap"),
])
def test_bad_layouts_are_refused_naming_the_key(cracks, key):
    with pytest.raises(SceneError, match=key.replace("[", r"\[").replace("]", r"\]")):
        parse_scene(scene(cracks))


def test_no_crack_and_a_model_several_cracks_do_not_run_are_refused_in_one_line(tmp_path):
    (tmp_path / "none.toml").write_text("crack = []\n" + scene("").replace('name = "pair"', ""))
    curved = scene(PAIR).replace("[criterion]", "[surface]\nmodel = \"curvature\"\ngamma1 = 0.1\n[criterion]")
    (tmp_path / "curved.toml").write_text(curved.replace('kind = "griffith"', 'kind = "energy"\nrho_Gc = 0.0'))
    for name, needle in (("none.toml", "at least one crack"), ("curved.toml", "surface.model 'curvature'")):
        out = tmp_path / (name + ".h5")
        p = subprocess.run([sys.executable, "-m", "propagate.cli", "run", str(tmp_path / name), "--out", str(out)],
                           capture_output=True, text=True, check=False, timeout=120)
        assert p.returncode == 2 and needle in p.stderr and len(p.stderr.strip().splitlines()) == 1, p.stderr
        assert not out.exists()


def test_a_crafted_collinear_history_whose_tip_columns_are_not_as_wide_as_the_tips_is_refused(tmp_path):
    from propagate.files.history import HistoryError
    path = tmp_path / "pair.h5"
    simulate(parse_scene(scene(PAIR, steps=6)), out=str(path))
    with h5py.File(path, "r+") as f:
        del f["steps/tip_gap"]
        f["steps"].create_dataset("tip_gap", data=np.zeros((6, 3)), maxshape=(None, 3), chunks=(16, 3))
    with pytest.raises(HistoryError, match="tip_gap is not as wide as /steps/tip"):
        load(str(path))


def test_replace_names_one_crack_entry_and_refuses_the_table_key():
    base = parse_scene(scene(PAIR))
    moved = base.replace({"crack[1].a0": 0.8})
    assert moved.layout.a0s == (1.0, 0.8)
    with pytest.raises(SceneError, match=r"name one, e.g. crack\[0\].a0"):
        base.replace({"crack.a0": 0.8})


def test_a_row_of_two_cracks_per_cell_with_their_own_increments_separates():
    """Two cracks per period with different da: each tip's position is X0 -+ advances da of its own
    crack, and the two ligaments (each crack faces the other on both sides) close in one step."""
    hist = simulate(parse_scene(scene("""
[[crack]]
centre = -1.0
a0 = 0.6
da = 0.03
[[crack]]
centre = 1.0
a0 = 0.4
[cracks]
da = 0.02
period = 4.0
""", stop=0.08, steps=41, top=2.0)))
    s = hist.steps
    das = np.array([0.03, 0.03, 0.02, 0.02])
    x0 = np.array([-1.6, -0.4, 0.6, 1.4])
    np.testing.assert_allclose(s["tip_position"], x0 + np.array([-1, 1, -1, 1]) * s["tip_advances"] * das, rtol=0,
                               atol=1e-12)
    last = len(hist) - 1
    kinds = {(e.step, e.kind) for e in hist.events}
    assert (last, "separation") in kinds and bool(s["ended"][-1])


def test_a_tensioned_pairs_tip_strain_is_reported_once_at_the_first_level_it_passes_large_strain():
    """``large_strain`` for several cracks, as for one: at the first level where a tip's ``|u2,1| =
    (F/E) |phi_T|`` (``phi_T`` from one static solve of the initial pair) passes ``stop.large_strain``,
    once, naming that tip; LEFM reports none (its tip strain is not finite)."""
    from quasistatic.collinear import solve_collinear
    text = scene(PAIR, stop=0.03, steps=16).replace(
        '[criterion]\nkind = "griffith"', '[surface]\nmodel = "constant"\ngamma0 = 0.1\n[criterion]\nkind = "energy"\nrho_Gc = 0.0')
    hist = simulate(parse_scene(text))
    strained = [e for e in hist.events if e.kind == "large_strain"]
    sol = solve_collinear("constant", centres=[-1.2, 1.2], half_lengths=[1.0, 1.0], nu=NU, sigma=1.0, gamma0=0.1)
    worst = max(abs(t.tip_slope) for t in sol.tips)
    levels = np.linspace(0.0, 0.03, 16)
    first = int(np.argmax(levels * worst > 0.05))
    assert levels[first] * worst > 0.05 >= levels[first - 1] * worst
    assert len(strained) == 1 and strained[0].load == pytest.approx(levels[first], rel=1e-12)
    assert f"{levels[first] * worst:.3g}" in strained[0].message and "crack" in strained[0].message
    assert not any(e.kind == "large_strain" for e in simulate(parse_scene(scene(PAIR, stop=0.03, steps=16))).events)


def test_a_run_resumed_inside_a_judged_configuration_does_not_judge_it_again(tmp_path):
    """Admissibility is judged once per configuration (here ``tol`` beyond the hp floor: an
    ``inaccurate`` event at the first loaded level, none at the next levels of the same cracks); a
    history cut at such a later level resumes without a second event there, bit for bit."""
    text = scene(PAIR, stop=0.06, steps=13, top=1.1).replace(
        '[criterion]\nkind = "griffith"', '[surface]\nmodel = "constant"\ngamma0 = 0.05\n[criterion]\nkind = "energy"\n'
        'rho_Gc = 0.0').replace("[stop]\n", '[stop]\non_inadmissible = "continue"\n') + "[numerics]\ntol = 1e-12\n"
    path = tmp_path / "full.h5"
    full = simulate(parse_scene(text), out=str(path))
    first = [e.step for e in full.events if e.kind == "inaccurate"][:2]
    assert first[0] == 1 and first[1] > 3
    cut_resume_and_compare(path, full, keep=3)
