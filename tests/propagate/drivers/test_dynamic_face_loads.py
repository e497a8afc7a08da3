"""The dynamic driver under face loads fixed in the body (issue 26; docs/loads.md (L14)-(L16)):
the arrest of a massive tip against the energy balance of a held wedge, massless arrests where
``G = R`` exactly, the budget with the work of the loads, solved profiles, resume, and refusals."""

import math
import shutil

import numpy as np
import pytest
from scipy.optimize import brentq

from propagate.drivers.run import simulate
from propagate.scene import SceneError, parse_scene
from quasistatic import solve
from quasistatic.loads import Patch, Wedge

from .resumed import cut_resume_and_compare

NU, GAMMA_S = 0.25, 0.001


def wedge_scene(position=0.0, times="[0.0, 200.0]", values="[0.1, 0.1]", dynamics="tip_mass = 1.0\n"
                'kinetics = "rate-independent"', outputs=41, a_max=3.0) -> str:
    return f"""
name = "dynamic_wedge"
[material]
E = 1.0
nu = {NU}
[crack]
a0 = 1.0
[load]
pattern = "wedge"
position = {position}
times = {times}
values = {values}
[criterion]
kind = "griffith"
gamma_s = {GAMMA_S}
[stop]
max_half_length = {a_max}
[dynamics]
mode = "dynamic"
density = 1.0
outputs = {outputs}
{dynamics}
"""


CONSTANT_PATCH = """
name = "dynamic_patch"
[material]
E = 1.0
nu = 0.3
[surface]
model = "constant"
gamma0 = 0.05
[crack]
a0 = 1.0
[load]
pattern = "pressure"
extent = 0.5
times = [0.0, 50.0, 150.0]
values = [0.0, 0.12, 0.0]
[criterion]
kind = "energy"
rho_Gc = 0.001
gamma_s = 0.0005
[stop]
max_half_length = 3.0
[dynamics]
mode = "dynamic"
density = 1.0
kinetics = "linear"
mobility = 10.0
outputs = 31
"""


def test_a_massive_tip_under_a_held_centre_wedge_stops_where_the_energy_balance_closes():
    """(L16): rate-independent kinetics, static bulk, tip mass ``m``: ``m dv/dt = G - R`` per tip, so
    the tip stops (``v = 0``) where ``int_{a0}^{a} (G - R) da = 0``; with ``G = c / a``,
    ``c = (1 - nu^2) F^2 / (pi E)`` (L2), that is ``c ln(a / a0) = R (a - a0)``, past the static
    arrest ``c / R`` (L13).  At the default rtol the event's length is the root to 1e-8."""
    hist = simulate(parse_scene(wedge_scene()))
    ev = hist.first_event("arrest")
    c, R = (1.0 - NU * NU) * 0.01 / math.pi, 2.0 * GAMMA_S
    root = brentq(lambda a: c * math.log(a) - R * (a - 1.0), 1.0 + 1e-6, 3.0, xtol=1e-15, rtol=1e-15)
    assert ev is not None and root > 1.4 * (c / R)
    assert ev.half_length == pytest.approx(root, rel=1e-8)
    s = hist.steps
    assert np.all(np.abs(s["budget_residual"]) <= s["budget_error"])
    # at rest again all the work released went into the new surfaces: W - U = 2 R (a - a0)
    assert s["work"][-1] - s["stored"][-1] == pytest.approx(2.0 * R * (ev.half_length - 1.0), rel=1e-8)


def test_a_massless_tip_under_a_falling_wedge_force_arrests_where_g_meets_the_resistance_exactly():
    """Linear kinetics, forces at ``+-0.4`` ramped up and down: the arrest is the terminal event
    ``G = R`` on a smooth dense output, so the recorded ``(a, F)`` gives Irwin's ``G`` of (L2) equal
    to ``R`` to rounding, and the arrest length is the same at rtol 1e-6 and 1e-10 to 1e-12."""
    def run(rtol):
        text = wedge_scene(position=0.4, times="[0.0, 50.0, 150.0]", values="[0.0, 0.12, 0.0]",
                           dynamics=f'kinetics = "linear"\nmobility = 10.0\nrtol = {rtol}', outputs=31)
        return simulate(parse_scene(text))
    hist = run(1e-10)
    ev = hist.first_event("arrest")
    b, a, F = 0.4, ev.half_length, ev.load
    g = (1.0 - NU * NU) * F * F * a / (math.pi * (a * a - b * b))
    assert g == pytest.approx(2.0 * GAMMA_S, rel=1e-12)
    assert run(1e-6).first_event("arrest").half_length == pytest.approx(a, rel=1e-12)
    s = hist.steps
    assert np.all(np.abs(s["budget_residual"]) <= s["budget_error"])


def test_profiles_under_an_off_centre_wedge_are_solved_at_each_output_not_interpolated():
    """The forces at ``b = 0.4`` move along the scaled faces as the crack grows, so each row's
    opening is the closed form (L7) at that row's length, however far it lies from the
    interpolants' nodes."""
    text = wedge_scene(position=0.4, times="[0.0, 50.0, 150.0]", values="[0.0, 0.12, 0.0]",
                       dynamics='kinetics = "linear"\nmobility = 10.0', outputs=11)
    hist = simulate(parse_scene(text))
    x = hist.profiles["x"]
    load = Wedge(position=0.4)
    for i in range(len(hist)):
        a, F = hist.steps["half_length"][i], hist.steps["load"][i]
        expected = a * F * load.opening(a, x, NU)
        got = hist.profiles["opening"][i]
        fin = np.isfinite(expected)
        assert np.allclose(got[fin], expected[fin], rtol=1e-13, atol=0.0)


def test_the_constant_models_budget_under_a_patch_closes_with_the_work_of_the_pressure():
    """The budget's two sides come from different fields: ``work - stored`` from the pressure's work
    on the opening (L14), ``2 int G v dt`` from the tip slope (E3).  They agree at every output
    within the budget's estimate; the massless arrest is where a direct solve's ``G`` is ``R``."""
    hist = simulate(parse_scene(CONSTANT_PATCH))
    s = hist.steps
    assert np.all(np.abs(s["budget_residual"]) <= s["budget_error"])
    assert np.max(s["work"]) > 1e3 * np.max(np.abs(s["budget_residual"]))
    ev = hist.first_event("arrest")
    a, F = ev.half_length, ev.load
    sol = solve("constant", nu=0.3, sigma=1.0, gamma0=0.05 / a, load=Patch(extent=0.5 / a), tol=1e-11)
    assert F * F * a * sol.energy_release_rate == pytest.approx(2.0 * 0.0015, rel=1e-8)


def test_a_massive_tip_of_the_constant_model_under_a_centre_wedge_spends_the_work_on_new_surface():
    """Constant tension under centre forces: the budget's ``work - stored`` is ``2 F u2(0)`` of the hp
    opening (C5), the tip's motion ``G = gamma0 phi(1)^2`` (E3).  At every output they agree within
    the estimate, and at rest the released energy is the new surface's, ``2 R (a - a0)``."""
    text = wedge_scene().replace("[crack]", '[surface]\nmodel = "constant"\ngamma0 = 0.05\n[crack]').replace(
        'kind = "griffith"', 'kind = "energy"\nrho_Gc = 0.0')
    hist = simulate(parse_scene(text))
    s, ev = hist.steps, hist.first_event("arrest")
    assert np.all(np.abs(s["budget_residual"]) <= s["budget_error"])
    assert s["work"][-1] - s["stored"][-1] == pytest.approx(4.0 * GAMMA_S * (ev.half_length - 1.0), rel=1e-8)


def test_a_dynamic_wedge_run_resumes_bit_for_bit(tmp_path):
    text = wedge_scene(position=0.4, times="[0.0, 50.0, 150.0]", values="[0.0, 0.12, 0.0]",
                       dynamics='kinetics = "linear"\nmobility = 10.0', outputs=21)
    path = tmp_path / "full.h5"
    full = simulate(parse_scene(text), out=str(path))
    part = tmp_path / "part.h5"
    shutil.copy(path, part)
    cut_resume_and_compare(part, full, keep=12, profiles=("opening", "stress_ahead"))


@pytest.mark.parametrize("pattern, key", [('pattern = "pressure"\nextent = 1.5', "load.extent"),
                                          ('pattern = "profile"\nx = [0.0, 0.5, 2.0]\np = [1.0, 1.0, 0.0]', "load.x")])
def test_a_breakpoint_on_the_tips_path_is_refused_in_the_dynamic_driver_naming_the_key(pattern, key):
    """The tip states are interpolated in ``a``; where a tip crosses a breakpoint they are not smooth
    (``dK/da`` of (L3) is infinite as the tip leaves a patch)."""
    text = wedge_scene().replace('pattern = "wedge"\nposition = 0.0', pattern)
    with pytest.raises(SceneError, match=key) as info:
        parse_scene(text)
    assert "max_half_length" in str(info.value)
    parse_scene(text.replace("max_half_length = 3.0", "max_half_length = 1.4"))


def test_the_curvature_model_initiates_in_time_where_a_direct_solves_driving_force_meets_r():
    """The curvature model under a pressure on the whole crack, in time: it initiates where (5.25)
    with the bulk flux (E8) of a direct solve (K0)-(K3) equals ``R``, and every row's budget
    error is a number that bounds its residual (the model stores no energy: the driving force's
    own estimate, not a compliance ``G``, enters it)."""
    text = CONSTANT_PATCH.replace('model = "constant"\ngamma0 = 0.05', 'model = "curvature"\ngamma0 = 0.001\n'
                                  'gamma1 = 0.0001').replace("extent = 0.5", "extent = 3.0").replace(
        "values = [0.0, 0.12, 0.0]", "values = [0.0, 0.012, 0.0]").replace("max_half_length = 3.0",
                                                                          "max_half_length = 2.0").replace(
        "outputs = 31", "outputs = 11")
    hist = simulate(parse_scene(text))
    ev = hist.first_event("initiation")
    F = ev.load
    sol = solve("curvature", nu=0.3, sigma=1.0, gamma0=0.001, gamma1=0.0001, load=Patch(extent=3.0), tol=1e-11)
    f = 0.001 + F * (0.0001 * sol.tip_curvature + 0.001 * sol.tip_face_strain)
    assert 2.0 * f + F * F * sol.tip_energy_flux == pytest.approx(2.0 * 0.0015, rel=1e-7)
    s = hist.steps
    assert np.all(np.isfinite(s["budget_error"])) and np.all(np.abs(s["budget_residual"]) <= s["budget_error"])


@pytest.mark.parametrize("change, key", [
    (('pattern = "wedge"\nposition = 0.0', 'pattern = "pressure"\nextent = 1.5'), "load.extent"),
    (("[crack]", '[surface]\nmodel = "curvature"\ngamma0 = 0.01\ngamma1 = 0.001\n[crack]'), "load.pattern"),
])
def test_the_command_line_refuses_a_breakpoint_on_the_path_and_a_curvature_wedge_in_one_line_with_exit_2(
        tmp_path, change, key):
    """The two refusals above and in docs/loads_curvature.md (K2), from ``propagate run``: exit code 2,
    one line naming the key, and no history written."""
    from tests.propagate.drivers.refused import refused_in_one_line
    text = wedge_scene().replace(*change)
    if "curvature" in change[1]:
        text = text.replace('kind = "griffith"\ngamma_s = 0.001', 'kind = "energy"\nrho_Gc = 0.001\ngamma_s = 0.001')
    refused_in_one_line(tmp_path, text, key)
