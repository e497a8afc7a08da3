"""Loads made of parts (``[[load.parts]]``, issue 26; docs/loads.md (L17)): a residual stress held
while the far field is ramped, against LEFM's superposed closed forms and, with surface tension,
against a direct solve of the summed pressure; the lead part's critical load; resume; bad input."""

import math
import os
import shutil

import numpy as np
import pytest

from propagate.cli import main
from propagate.drivers.run import simulate
from propagate.scene import SceneError, parse_scene
from quasistatic import solve
from quasistatic.loads import Profile

from .resumed import cut_resume_and_compare

NU, GAMMA_S, HELD = 0.25, 0.001, 0.05
#: the residual stress of the uncracked body: none on the initial crack, compressive beyond x = 1.5
RESIDUAL = Profile(x=(0.0, 1.2, 1.5, 4.0), p=(0.0, 0.0, -1.0, -1.0))

PARTS = f"""
name = "parts"
[material]
E = 1.0
nu = {NU}
[crack]
a0 = 1.0
da = 0.01
[[load.parts]]
pattern = "profile"
x = [0.0, 1.2, 1.5, 4.0]
p = [0.0, 0.0, -1.0, -1.0]
hold = {HELD}
[[load.parts]]
pattern = "remote"
start = 0.0
stop = 0.1
steps = 21
[criterion]
kind = "griffith"
gamma_s = {GAMMA_S}
[stop]
max_half_length = 3.0
"""

CONSTANT = PARTS.replace("[crack]", '[surface]\nmodel = "constant"\ngamma0 = 0.05\n[crack]').replace(
    'kind = "griffith"', 'kind = "energy"\nrho_Gc = 0.0').replace("max_half_length = 3.0", "max_half_length = 1.6")


def test_lefm_parts_give_the_superposed_intensity_and_the_lead_parts_critical_load_at_every_row():
    """(L17) in LEFM: ``K = lambda sqrt(pi a) + F_res k1_res(a) sqrt(a)`` ((6.2), (L4)), ``G = (1 - nu^2) K^2``,
    and the remote factor at which ``G = 2 gamma_s`` with the residual held, at every row to 1e-12.
    The crack runs at initiation (the residual zone is not reached) and arrests in the compressive
    zone at every later level (a rising R-curve)."""
    hist = simulate(parse_scene(PARTS.replace("max_half_length = 3.0", "max_half_length = 2.2")))
    s = hist.steps
    k_crit = math.sqrt(2.0 * GAMMA_S / (1.0 - NU * NU))
    for a, lam, g, crit in zip(s["half_length"], s["load"], s["energy_release_rate"], s["critical_load"], strict=True):
        k_res = HELD * RESIDUAL.k1(a) * math.sqrt(a)
        k = lam * math.sqrt(math.pi * a) + k_res
        assert g == pytest.approx((1.0 - NU * NU) * k * k, rel=1e-12, abs=1e-18)
        assert crit == pytest.approx((k_crit - k_res) / math.sqrt(math.pi * a), rel=1e-12)
    kinds = [e.kind for e in hist.events]
    assert kinds[:2] == ["initiation", "unstable_growth"] and kinds.count("arrest") >= 4
    assert all(e.half_length > 1.2 for e in hist.events if e.kind == "arrest")


def _rows_match_the_summed_pressure(hist, rows, direct) -> None:
    """At ``rows`` of ``hist``, ``G`` at the row's load and ``R`` at its critical load equal
    ``direct(a, unit, scale)`` (``(G of the scaled solve, its relative estimate)``) for the summed
    pressure as one profile (the far field is a pressure on the whole crack), within both estimates."""
    s = hist.steps
    for i in rows:
        a = float(s["half_length"][i])
        for lam, g_run in ((float(s["load"][i]), float(s["energy_release_rate"][i])),
                           (float(s["critical_load"][i]), 2.0 * GAMMA_S)):
            summed = Profile(x=(*RESIDUAL.x, 100.0), p=tuple(lam + HELD * p for p in (*RESIDUAL.p, -1.0)))
            g, rel = direct(a, *summed.scaled(a))
            assert a * g == pytest.approx(g_run, rel=2.0 * float(s["relative_error_estimate"][i]) + rel)


def test_tensioned_parts_equal_a_direct_solve_of_the_summed_pressure_within_the_estimate():
    """Constant tension: each part is solved once per length and combined by (L17); a second route
    solves the summed pressure (the far field is a pressure on the whole crack) as one profile.
    They agree within the run's own error estimate, and ``G`` at the reported critical load is ``R``."""
    hist = simulate(parse_scene(CONSTANT))

    def direct(a, unit, scale):
        sol = solve("constant", nu=NU, sigma=scale, gamma0=0.05 / a, load=unit, tol=1e-12)
        return sol.energy_release_rate, 1e-11
    _rows_match_the_summed_pressure(hist, (5, len(hist) // 2, len(hist) - 1), direct)


STEIGMANN = CONSTANT.replace('model = "constant"\ngamma0 = 0.05', 'model = "steigmann-ogden"\ngamma0 = 0.05\nbending = 0.01'
                             ).replace("[stop]", "[numerics]\ntol = 1e-6\n[stop]").replace("max_half_length = 1.6",
                                                                                          "max_half_length = 1.3")


def test_bending_stiff_parts_equal_a_direct_solve_of_the_summed_pressure_within_the_estimate():
    """Steigmann-Ogden faces without stretching: ``G = chi phi'(1)^2``, the square of one amplitude
    (L17).  As for constant tension, the combined parts agree with a direct solve of the summed
    pressure within the run's estimate, at the row's load and at its critical load (``G = R``)."""
    from quasistatic.solve import solve_steigmann_ogden
    hist = simulate(parse_scene(STEIGMANN))
    assert len(hist) > 10
    # the faces carry all of G into the tip (S11): the bulk's flux is 0 without stretching
    assert np.all(hist.steps["tip_energy_flux"] == 0.0)

    def direct(a, unit, scale):
        sol = solve_steigmann_ogden(nu=NU, sigma=scale, gamma0=0.05 / a, bending=0.01 / a**3, load=unit, tol=1e-9)
        return sol.energy_release_rate, sol.error_estimates["energy_release_rate"] / abs(sol.energy_release_rate)
    _rows_match_the_summed_pressure(hist, (3, len(hist) // 2, len(hist) - 1), direct)


def test_a_part_held_at_zero_changes_nothing():
    """A wedge held at 0 beside the ramped far field: every row is the far-field scene's."""
    text = PARTS.replace('pattern = "profile"\nx = [0.0, 1.2, 1.5, 4.0]\np = [0.0, 0.0, -1.0, -1.0]\nhold = 0.05',
                         'pattern = "wedge"\nposition = 0.5\nhold = 0.0')
    alone = PARTS.split("[[load.parts]]")[0] + "[load]" + PARTS.split("[[load.parts]]")[2]
    a, b = simulate(parse_scene(text)).steps, simulate(parse_scene(alone)).steps
    assert len(a["load"]) == len(b["load"])
    for k in ("half_length", "load", "critical_load", "energy_release_rate", "grew", "dissipation_total"):
        assert np.allclose(a[k], b[k], rtol=1e-12, atol=0.0), k


def test_a_run_with_parts_resumes_bit_for_bit(tmp_path):
    path = tmp_path / "full.h5"
    text = PARTS.replace("max_half_length = 3.0", "max_half_length = 1.6")
    full = simulate(parse_scene(text), out=str(path))
    part = tmp_path / "part.h5"
    shutil.copy(path, part)
    cut_resume_and_compare(part, full, keep=len(full) // 2, profiles=("opening", "stress_ahead"))


BAD = [
    ("a dynamic run over a part's breakpoint",
     [("[stop]", '[dynamics]\nmode = "dynamic"\ndensity = 1.0\nmobility = 1.0\nkinetics = "linear"\n[stop]'),
      ("da = 0.01\n", ""), ("start = 0.0\nstop = 0.1\nsteps = 21", "times = [0.0, 1.0]\nvalues = [0.0, 0.1]")],
     "load.parts[0].x: a breakpoint at x = 1.2 lies between crack.a0"),
    ("a history in time", ("start = 0.0\nstop = 0.1\nsteps = 21", "times = [0.0, 1.0]\nvalues = [0.0, 0.1]"),
     "load.parts[1].times"),
    ("levels that differ", ("hold = 0.05", "values = [0.0, 0.05]"), "load.parts[1].values"),
    ("no history", ("start = 0.0\nstop = 0.1\nsteps = 21", "hold = 0.1"), "load.parts"),
    ("held and ramped", ("hold = 0.05", "hold = 0.05\nvalues = [0.05]"), "load.parts[0]"),
    ("a key of [load]", ("[[load.parts]]\npattern = \"profile\"", "[load]\nsteps = 3\n[[load.parts]]\npattern = \"profile\""),
     "load.steps"),
    ("an unknown key", ("hold = 0.05", "hold = 0.05\nfactor = 2"), "load.parts[0].factor"),
    ("a missing pattern key", ('x = [0.0, 1.2, 1.5, 4.0]\np = [0.0, 0.0, -1.0, -1.0]\n', ""), "load.parts[0].x"),
    ("a negative hold", ("hold = 0.05", "hold = -0.05"), "load.parts[0].hold"),
    ("a model without a stored energy", ("[crack]", '[surface]\nmodel = "curvature"\ngamma0 = 0.01\ngamma1 = 0.001\n[crack]'),
     "load.parts: combinations are solved for"),
    ("faces that stretch", [("[crack]", '[surface]\nmodel = "steigmann-ogden"\nbending = 0.01\nstretching = 0.1\n[crack]'),
                            ('kind = "griffith"', 'kind = "energy"\nrho_Gc = 0.0')],
     "surface.stretching = 0"),
]


@pytest.mark.parametrize("name,edit,needle", BAD, ids=[b[0] for b in BAD])
def test_bad_parts_exit_2_with_one_line_naming_the_key_and_write_nothing(tmp_path, capsys, name, edit, needle):
    text = PARTS
    for old, new in edit if isinstance(edit, list) else [edit]:
        assert old in text, old
        text = text.replace(old, new, 1)
    if name == "a model without a stored energy":
        text = text.replace('kind = "griffith"', 'kind = "energy"\nrho_Gc = 0.0')
    scene = tmp_path / "scene.toml"
    scene.write_text(text)
    with pytest.raises(SceneError, match=needle.replace("[", r"\[").replace("]", r"\]")):
        parse_scene(text)
    code = main(["run", str(scene), "--out", str(tmp_path / "h.h5"), "--quiet"])
    err = capsys.readouterr().err
    assert code == 2 and len(err.strip().splitlines()) == 1, err
    assert sorted(os.listdir(tmp_path)) == ["scene.toml"]
