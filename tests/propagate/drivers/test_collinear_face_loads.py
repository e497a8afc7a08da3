"""Growth of several LEFM cracks under face loads fixed in the body (issues 26 and 27;
docs/collinear_loads.md): every row's ``G`` against a static solve built here from the physical
forces (the units: a force over ``E L``), stable growth of a far pair against Irwin's wedge closed
form, arrest in a compressive residual zone, resume bit for bit, and the refusals."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

from propagate import simulate
from propagate.scene import SceneError, parse_scene
from quasistatic.collinear import solve_collinear
from quasistatic.loads import Wedge
from quasistatic.models.line_loads import LineLoad
from tests.propagate.drivers.refused import refused_in_one_line
from tests.propagate.drivers.resumed import cut_resume_and_compare

NU, E = 0.25, 2.0
RESISTANCE = 0.002                    # griffith: 2 gamma_s

SCENE = """
name = "pair_faces"
[material]
E = 2.0
nu = 0.25
[[crack]]
centre = {left}
a0 = 1.0
[[crack]]
centre = {right}
a0 = 1.2
[cracks]
da = 0.05
[load]
{pattern}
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

WEDGE = 'pattern = "wedge"\nposition = 0.3'


def scene(pattern: str = WEDGE, left: float = -1.3, right: float = 1.5, stop: float = 0.3, steps: int = 31,
          top: float = 3.0) -> str:
    return SCENE.format(pattern=pattern, left=left, right=right, stop=stop, steps=steps, top=top)


def test_every_rows_release_rates_are_a_direct_solve_of_the_physical_forces():
    """The forces ``F/2`` at each initial centre ``+- 0.3``, over ``E L`` with ``L = 1.2`` (the largest
    ``a0``), at the row's tips: ``G = E L (1 - nu^2) K*^2`` (6.4) with ``K*`` in units ``E sqrt(L)``."""
    hist = simulate(parse_scene(scene(steps=16, stop=0.15)))
    grew = np.flatnonzero(np.asarray(hist.steps["advances"]) > 0)
    assert grew.size > 3                                      # the rows below cover a grown configuration
    length = 1.2
    for i in [0, int(grew[0]), int(grew[-1]), len(hist) - 1]:
        load = float(hist.steps["load"][i])
        if load == 0.0:
            continue
        tips = np.asarray(hist.steps["tip_position"][i])
        active = np.asarray(hist.steps["tip_active"][i]) == 1
        pos = tips[active] / length
        ends = list(zip(pos[0::2], pos[1::2], strict=True))
        forces = tuple((c / length, 0.5 * load / (E * length)) for c0 in (-1.3, 1.5) for c in (c0 - 0.3, c0 + 0.3))
        sol = solve_collinear("lefm", centres=[(lo + hi) / 2 for lo, hi in ends],
                              half_lengths=[(hi - lo) / 2 for lo, hi in ends], nu=NU, sigma=0.0,
                              load=LineLoad(forces, ()), tol=1e-10)
        want = np.array([E * length * (1 - NU**2) * t.stress_intensity ** 2 for t in sol.tips])
        got = np.asarray(hist.steps["tip_release_rate"][i])[active]
        np.testing.assert_allclose(got, want, rtol=1e-8)


def test_tensioned_rows_are_direct_solves_of_the_physical_forces():
    """Constant tension ``gamma0 = 0.02 E L`` (``L = 1.2``) on the wedged pair: the rows' ``G`` are
    ``E L gamma0* phi*^2`` of a direct solve at the row's tips, ``gamma0* = gamma0/(E L)``."""
    text = scene(stop=0.13, steps=2).replace("[criterion]", "[surface]\nmodel = \"constant\"\ngamma0 = 0.048\n[criterion]")
    text = text.replace('kind = "griffith"', 'kind = "energy"\nrho_Gc = 0.0').replace("[output]", "[numerics]\ntol = 1e-4\n[output]")
    hist = simulate(parse_scene(text.replace("max_half_length = 3.0", "max_half_length = 3.0\nmax_steps = 3")))
    length, gamma0 = 1.2, 0.048 / (E * 1.2)
    assert np.asarray(hist.steps["advances"])[-1] > 0                   # the last row is a grown configuration
    for i in (1, len(hist) - 1):
        load = float(hist.steps["load"][i])
        tips = np.asarray(hist.steps["tip_position"][i])
        pos = tips[np.asarray(hist.steps["tip_active"][i]) == 1] / length
        ends = list(zip(pos[0::2], pos[1::2], strict=True))
        forces = tuple((c / length, 0.5 * load / (E * length)) for c0 in (-1.3, 1.5) for c in (c0 - 0.3, c0 + 0.3))
        sol = solve_collinear("constant", centres=[(lo + hi) / 2 for lo, hi in ends],
                              half_lengths=[(hi - lo) / 2 for lo, hi in ends], nu=NU, sigma=0.0, gamma0=gamma0,
                              load=LineLoad(forces, ()), tol=1e-8)
        want = np.array([E * length * t.energy_release_rate for t in sol.tips])
        got = np.asarray(hist.steps["tip_release_rate"][i])[np.asarray(hist.steps["tip_active"][i]) == 1]
        errors = np.asarray(hist.steps["tip_error"][i])[np.asarray(hist.steps["tip_active"][i]) == 1]
        assert np.all(errors < 1e-4)
        assert np.all(np.abs(got / want - 1.0) <= errors + 1e-8)         # within the rows' own estimates


def test_a_far_wedged_pair_grows_stably_along_irwins_closed_form():
    """Far apart (centres 2000 apart) each crack is Irwin's: ``K = F/sqrt(pi a)`` for ``F`` at its centre,
    so the critical load ``sqrt(pi a E R/(1 - nu^2))`` rises with ``a`` and growth is stable: at every
    level the tips stop where that load passes the level, and no ``unstable_growth`` is reported."""
    text = scene('pattern = "wedge"\nposition = 0.0', left=-1000.0, right=1000.0, stop=0.18, steps=19, top=3.0)
    hist = simulate(parse_scene(text))
    kinds = [e.kind for e in hist.events]
    assert "initiation" in kinds and "unstable_growth" not in kinds and "coalescence" not in kinds
    for i in range(len(hist)):
        active = np.asarray(hist.steps["tip_active"][i]) == 1
        half = np.asarray(hist.steps["crack_half_length"][i])
        critical = np.asarray(hist.steps["tip_critical_load"][i])[active]
        a = np.repeat(half, 2)
        np.testing.assert_allclose(critical, np.sqrt(math.pi * a * E * RESISTANCE / (1 - NU**2)), rtol=2e-6)
    final = hist.steps["crack_half_length"][-1]
    load = float(hist.steps["load"][-1])
    irwin = load**2 * (1 - NU**2) / (math.pi * E * RESISTANCE)       # where the critical load meets the last level
    excess = np.asarray(final) - irwin                              # the first length whose critical load is above it
    assert np.all((excess > 0.0) & (excess <= 0.05 + 1e-12)), excess


def test_after_the_merge_the_crack_is_the_single_crack_with_both_wedges():
    """A symmetric wedged pair merges into ``|x| < a`` with ``F`` at ``+-1.3``: the single crack's (L2)
    with factor ``2F``, ``K = 2 F sqrt(a)/sqrt(pi (a^2 - 1.3^2))``, so every later row's critical load
    is ``sqrt(R E/(1 - nu^2)) / (K/F)``."""
    text = scene('pattern = "wedge"\nposition = 0.0', right=1.3, stop=0.25, steps=26, top=2.6).replace("a0 = 1.2", "a0 = 1.0")
    hist = simulate(parse_scene(text))
    merged = int(hist.first_event("coalescence").step) + 1
    assert merged < len(hist) - 3
    half = np.asarray(hist.steps["crack_half_length"])[merged:, 0]
    k = 2.0 * np.sqrt(half) * np.array([Wedge(position=1.3).k1(a) for a in half])
    want = np.sqrt(RESISTANCE * E / (1 - NU**2)) / k
    np.testing.assert_allclose(np.asarray(hist.steps["critical_load"])[merged:], want, rtol=1e-12)


def test_a_pair_in_a_compressive_residual_zone_links_up_then_grows_stably_and_arrests():
    """A residual stress ``+F`` on ``|x| < 2.6`` falling to ``-3F`` beyond 3.2 (the body's, about
    ``x = 0``): the inner tips initiate and link up unstably (the interaction grows as the ligament
    closes), and the merged crack's tips, running into compression, arrest; from there every level
    grows them a little (the critical load rises with length: an R-curve), and they never pass 3.2."""
    profile = 'pattern = "profile"\nx = [0.0, 2.6, 3.2, 10.0]\np = [1.0, 1.0, -3.0, -3.0]'
    hist = simulate(parse_scene(scene(profile, left=-1.3, right=1.5, stop=0.12, steps=25, top=3.5)))
    kinds = [e.kind for e in hist.events]
    assert kinds[:4] == ["initiation", "unstable_growth", "coalescence", "arrest"]
    assert kinds.count("stable_growth") >= 3 and "max_half_length" not in kinds
    arrested = [e.step for e in hist.events if e.kind == "arrest"]
    critical = np.asarray(hist.steps["critical_load"])[arrested]
    assert np.all(np.diff(critical) > 0.0)
    outer = np.asarray(hist.steps["tip_position"][-1])[[0, 3]]
    assert -3.2 < outer[0] and outer[1] < 3.2


def test_a_cut_wedged_history_resumes_bit_for_bit(tmp_path):
    path = tmp_path / "pair.h5"
    (tmp_path / "pair.toml").write_text(scene())
    full = simulate(str(tmp_path / "pair.toml"), out=str(path))
    keep = int(full.first_event("initiation").step) + 2
    cut_resume_and_compare(path, full, keep, profiles=("crack_opening", "crack_x1"), timeout=300)


@pytest.mark.parametrize("change, needle", [
    (lambda s: s.replace("position = 0.3", "position = 1.0"), "below the smallest crack a0 = 1"),
])
def test_what_several_cracks_do_not_take_under_a_face_load_is_refused_naming_the_key(change, needle, tmp_path):
    with pytest.raises(SceneError, match=needle.replace("(", r"\(")):
        parse_scene(change(scene()))
    refused_in_one_line(tmp_path, change(scene()), "load.position")


ROW = """
name = "wedged_row"
[material]
E = 2.0
nu = 0.25
[crack]
a0 = 0.6
da = 0.05
row = "periodic"
period = 4.0
[load]
pattern = "wedge"
position = 0.0
start = 0.07
stop = 0.1
steps = 31
[criterion]
kind = "griffith"
gamma_s = 0.001
[stop]
max_half_length = 3.0
[output]
profile_points = 11
"""


def test_a_row_of_wedged_cracks_follows_the_rows_closed_form_until_the_strip_is_cut():
    """A periodic row (period 4) with a force at each crack's centre: ``K = F / sqrt((W/2) sin(2 pi a/W))``
    (Q24), so every row's critical load is ``sqrt(R E/(1 - nu^2) (W/2) sin(2 pi a/W))``: it rises while
    ``a < W/4`` (stable growth from ``a0 = 0.6``) and falls beyond, where the cracks run through the
    ligaments and the row's cut through (``separation``)."""
    hist = simulate(parse_scene(ROW))
    half = np.asarray(hist.steps["crack_half_length"])[:, 0]
    want = np.sqrt(RESISTANCE * E / (1 - NU**2) * 2.0 * np.sin(2.0 * math.pi * half / 4.0))
    np.testing.assert_allclose(np.asarray(hist.steps["critical_load"]), want, rtol=1e-12)
    kinds = [e.kind for e in hist.events]
    assert "stable_growth" in kinds and "unstable_growth" in kinds
    assert kinds[-1] == "separation"


def test_the_field_of_face_loaded_cracks_and_of_a_face_loaded_row_is_a_direct_solves(tmp_path):
    """`propagate field` re-solves a stored step under the scene's face load (it once solved the far
    field in its place): on the free faces sigma22 is 0, and ahead of a tip it is a direct solve's
    field, for LEFM and with surface tension, on cracks in the plane and on a row."""
    import xarray as xr
    path = tmp_path / "pair.h5"
    hist = simulate(parse_scene(scene(stop=0.1, steps=3)), out=str(path))
    nc = tmp_path / "f.nc"
    p = subprocess.run([sys.executable, "-m", "propagate.cli", "field", str(path), "--step", "2", "--netcdf", str(nc),
                        "--points", "40"], capture_output=True, text=True, check=False, timeout=120)
    assert p.returncode == 0, p.stderr
    load = float(hist.steps["load"][2])
    forces = tuple((c / 1.2, 0.5 * load / (E * 1.2)) for c0 in (-1.3, 1.5) for c in (c0 - 0.3, c0 + 0.3))
    sol = solve_collinear("lefm", centres=[-1.3 / 1.2, 1.5 / 1.2], half_lengths=[1.0 / 1.2, 1.0], nu=NU, sigma=0.0,
                          load=LineLoad(forces, ()), tol=1e-10)
    with xr.open_dataset(nc, engine="h5netcdf") as ds:
        x, y = ds["x"].values, ds["y"].values
        line = int(np.argmin(np.abs(y)))
        ahead = (x > 2.5) & (x < 3.5)
        got = ds["sigma22"].values[line, ahead]
        want = E * sol.field(x[ahead] / 1.2, np.zeros(ahead.sum()), estimate=False).sigma[..., 1, 1]
        assert np.abs(want).max() > 0.01                      # the points ahead of the right tip are stressed
        np.testing.assert_allclose(got, want, rtol=1e-8, atol=1e-12 * np.abs(want).max())
        faces = (x > -2.2) & (x < -0.4) & ~np.isclose(x, -1.6) & ~np.isclose(x, -1.0)
        np.testing.assert_allclose(ds["sigma22"].values[line, faces], 0.0, atol=1e-12)
    tensioned = tmp_path / "tensioned.h5"
    text = scene(stop=0.05, steps=3).replace('[criterion]\nkind = "griffith"\ngamma_s = 0.001',
                                            '[surface]\nmodel = "constant"\ngamma0 = 0.1\n[criterion]\nkind = "energy"\n'
                                            'rho_Gc = 0.0\ngamma_s = 0.001')
    load = float(simulate(parse_scene(text), out=str(tensioned)).steps["load"][2])
    forces = tuple((c / 1.2, 0.5 * load / (E * 1.2)) for c0 in (-1.3, 1.5) for c in (c0 - 0.3, c0 + 0.3))
    p = subprocess.run([sys.executable, "-m", "propagate.cli", "field", str(tensioned), "--step", "2", "--netcdf",
                        str(tmp_path / "t.nc"), "--points", "16"], capture_output=True, text=True, check=False, timeout=120)
    assert p.returncode == 0, p.stderr
    sol = solve_collinear("constant", centres=[-1.3 / 1.2, 1.5 / 1.2], half_lengths=[1.0 / 1.2, 1.0], nu=NU, sigma=0.0,
                          gamma0=0.1 / (E * 1.2), load=LineLoad(forces, ()), tol=1e-8)
    with xr.open_dataset(tmp_path / "t.nc", engine="h5netcdf") as ds:
        x, y = ds["x"].values, ds["y"].values
        ahead = (x > 2.5) & (x < 3.5)
        want = E * sol.field(x[ahead] / 1.2, np.zeros(ahead.sum()), estimate=False).sigma[..., 1, 1]
        np.testing.assert_allclose(ds["sigma22"].values[int(np.argmin(np.abs(y))), ahead], want, rtol=1e-8)
    row = tmp_path / "row.h5"
    steps = simulate(parse_scene(ROW.replace("stop = 0.1\nsteps = 31", "stop = 0.08\nsteps = 2")), out=str(row)).steps
    p = subprocess.run([sys.executable, "-m", "propagate.cli", "field", str(row), "--step", "1", "--netcdf",
                        str(tmp_path / "r.nc"), "--points", "16"], capture_output=True, text=True, check=False, timeout=120)
    assert p.returncode == 0, p.stderr
    a, load = float(steps["half_length"][1]), float(steps["load"][1])
    sol = solve_collinear("lefm", centres=[0.0], half_lengths=[1.0], nu=NU, sigma=0.0, period=4.0 / a,
                          load=LineLoad(((0.0, load / (E * a)),), ()), tol=1e-10)
    with xr.open_dataset(tmp_path / "r.nc", engine="h5netcdf") as ds:
        x, y = ds["x"].values, ds["y"].values
        ahead = (x > a + 0.1) & (x < 4.0 - a - 0.1)
        want = E * sol.field(x[ahead] / a, np.zeros(ahead.sum()), estimate=False).sigma[..., 1, 1]
        np.testing.assert_allclose(ds["sigma22"].values[int(np.argmin(np.abs(y))), ahead], want, rtol=1e-8)


#: one tensioned crack under a wedge, either given as [crack] (the one-crack loop) or as a [[crack]]
#: entry (the several-crack loop); gamma0 = 0.01, so that the faces' kink F/(2 gamma0) passes
#: stop.large_strain = 0.05 long before the tips' strain does
KINKED = """
[material]
E = 1.0
nu = 0.25
[surface]
model = "constant"
gamma0 = 0.01
{cracks}
[load]
pattern = "wedge"
position = {position}
start = 0.0
stop = 0.004
steps = 8
[criterion]
kind = "energy"
rho_Gc = 0.0
gamma_s = 0.001
[stop]
max_half_length = 3.0
large_strain = 0.05
"""
ONE = "[crack]\na0 = 1.0\nda = 0.01"
LISTED = "[[crack]]\ncentre = 0.0\na0 = 1.0\n[cracks]\nda = 0.01\ncoalescence_gap = 0.001"


@pytest.mark.parametrize("position", [0.0, 0.4])
def test_the_faces_kink_at_a_wedge_is_a_large_strain_at_the_level_the_one_crack_loop_finds_it(position):
    """The several-crack loops judge the faces' slopes at the wedge forces, as the one-crack loop does
    (docs/loads_constant.md (C1), (Q28)): one crack given as a ``[[crack]]`` entry reports
    ``large_strain`` at the same level with the same face slope, naming the force's position; at the
    centre the slope is ``F / (2 gamma0)`` (C3), first above 0.05 at the third level, F = 0.004 * 2/7."""
    listed, single = (simulate(parse_scene(KINKED.format(cracks=c, position=position))) for c in (LISTED, ONE))
    ours, theirs = ([e for e in h.events if e.kind == "large_strain"] for h in (listed, single))
    assert len(ours) == len(theirs) == 1 and ours[0].load == theirs[0].load
    assert "at the wedge force at x = " in ours[0].message and "the faces' kink" in ours[0].message
    slope = lambda e: float(e.message.split("face slope ")[1].split()[0])
    assert slope(ours[0]) == slope(theirs[0])
    if position == 0.0:
        from propagate.physics.collinear_tips import CollinearTips
        assert ours[0].load == pytest.approx(0.004 * 2 / 7, rel=1e-15)
        kink = CollinearTips(parse_scene(KINKED.format(cracks=LISTED, position=0.0))).state([(-1.0, 1.0)]).face_kinks
        assert kink(ours[0].load, 1.0) == pytest.approx([ours[0].load / 0.02], rel=1e-12)
