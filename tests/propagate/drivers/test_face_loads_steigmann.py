"""Growth of a Steigmann-Ogden crack under face loads fixed in the body (issue 26;
docs/loads_steigmann.md): both drivers against direct solves of the static problem, and the refusal
of a face load without bending."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from propagate.drivers.run import simulate
from propagate.scene import SceneError, parse_scene
from quasistatic.loads import Wedge
from quasistatic.solve import solve_steigmann_ogden
from tests.propagate.drivers.refused import refused_in_one_line

NU, GAMMA0, BENDING, R = 0.25, 0.05, 0.01, 0.002
WEDGE = f"""
name = "so_wedge"
[material]
E = 1.0
nu = {NU}
[crack]
a0 = 1.0
da = 0.02
[surface]
model = "steigmann-ogden"
gamma0 = {GAMMA0}
bending = {BENDING}
[load]
pattern = "wedge"
position = 0.0
start = 0.04
stop = 0.1
steps = 4
[criterion]
kind = "energy"
gamma_s = 0.001
rho_Gc = 0.0
[numerics]
tol = 1e-6
[stop]
max_half_length = 2.0
"""


def release_rate(a: float, F: float, tol: float = 1e-8) -> float:
    """``G`` per tip of centre forces ``F`` on the crack ``|x| < a`` (``E = 1``): the scaled solve at
    ``sigma = F / a`` with ``gamma0 / a``, ``chi / a^3``, times ``a`` (2.7)."""
    sol = solve_steigmann_ogden(nu=NU, sigma=F / a, gamma0=GAMMA0 / a, bending=BENDING / a**3,
                                load=Wedge(position=0.0), tol=tol)
    return a * sol.energy_release_rate


def test_a_wedge_loaded_steigmann_ogden_crack_arrests_where_a_direct_solve_meets_the_resistance():
    """Stable growth at each level, arresting within one increment beyond the root of ``G(a) = R``
    (brentq on direct solves at ``tol = 1e-9``); each row's ``G`` is the direct solve's within the
    row's estimate.  The bending-stiff faces carry the centre forces toward the tips, as a beam carries
    a load to its supports: the crack arrests far beyond LEFM's length (L13) (``G`` is 1.8 times
    LEFM's at ``a = 1`` here, docs/loads_steigmann.md), where under the far field the same faces
    shield the tips."""
    hist = simulate(parse_scene(WEDGE))
    s = hist.steps
    arrests = [e for e in hist.events if e.kind == "arrest"]
    assert len(arrests) >= 2 and s["admissible"].all()
    for ev in arrests[:2]:
        a_star = brentq(lambda a, F=ev.load: release_rate(a, F, tol=1e-6) - R, ev.half_length - 0.04,
                        ev.half_length + 0.01, xtol=1e-8)
        assert a_star <= ev.half_length < a_star + 0.02 + 1e-9
        lefm = (1.0 - NU**2) * ev.load**2 / (2.0 * math.pi * R / 2.0)
        assert ev.half_length > 1.2 * lefm
    for i in (0, len(hist) // 2, len(hist) - 1):
        a, F = float(s["half_length"][i]), float(s["load"][i])
        assert float(s["energy_release_rate"][i]) == pytest.approx(
            release_rate(a, F), rel=float(s["relative_error_estimate"][i]) + 1e-9)


def test_without_bending_a_wedge_on_steigmann_ogden_faces_is_refused_naming_surface_bending(tmp_path):
    with pytest.raises(SceneError, match="surface.bending must be > 0 under load.pattern"):
        parse_scene(WEDGE.replace(f"bending = {BENDING}", "stretching = 0.1"))
    refused_in_one_line(tmp_path, WEDGE.replace(f"bending = {BENDING}", "stretching = 0.1"), "surface.bending")




DYNAMIC = WEDGE.replace("da = 0.02\n", "").replace("start = 0.04\nstop = 0.1\nsteps = 4", "times = [0.0, 8.0]\nvalues = [0.1, 0.1]").replace(
    "[stop]", "[dynamics]\nmode = \"dynamic\"\ndensity = 1.0\ntip_mass = 1.0\nkinetics = \"rate-independent\"\n"
    "outputs = 9\n[stop]")


def test_a_held_wedge_drives_a_massive_steigmann_ogden_tip_with_its_energy_budget_closed():
    """The dynamic driver under a held centre wedge: it initiates at the direct solve's critical load
    ``sqrt(R / G(a0, F=1))`` (within the interpolants' estimate), and the budget (D13) closes within
    its estimate at every row, with Clapeyron's ``stored = W / 2`` (no far field: (O5))."""
    hist = simulate(parse_scene(DYNAMIC))
    s = hist.steps
    init = hist.first_event("initiation")
    assert float(init.message.split("critical load ")[1].split(",")[0]) == pytest.approx(
        math.sqrt(R / release_rate(1.0, 1.0)), rel=1e-6)
    assert np.all(np.abs(s["budget_residual"]) <= s["budget_error"])
    assert np.all(np.isfinite(s["stored"])) and float(s["half_length"][-1]) > 1.03


def test_without_bending_a_pressure_is_taken_and_criterion_ccts_refused_naming_why(tmp_path):
    """(O7): Gurtin-Murdoch faces (``surface.bending = 0``, ``C_s > 0``) take a pressure patch with the
    energy criterion; with ``ccts`` the scene is refused (the tip stress is log-infinite)."""
    text = WEDGE.replace(f"bending = {BENDING}", "stretching = 0.1").replace(
        'pattern = "wedge"\nposition = 0.0', 'pattern = "pressure"\nextent = 0.5')
    assert parse_scene(text).face_load.kind == "pressure"
    ccts = text.replace('kind = "energy"\ngamma_s = 0.001\nrho_Gc = 0.0', 'kind = "ccts"\nsigma_crit = 0.01\nrho_Gc = 0.0\n'
                        'gamma_s = 0.001\nstress = "face"')
    with pytest.raises(SceneError, match="without bending"):
        parse_scene(ccts)
    refused_in_one_line(tmp_path, ccts, "surface.bending = 0")
