"""Several cracks under face loads in time (issues 26 and 27; docs/collinear_loads.md (Q22)): the
load's work conjugate in the energy budget, a far pair of massive tips against (L16)'s closed form of
a wedged crack's stop, and the budget through a coalescence of wedged cracks."""

from __future__ import annotations

import math

import numpy as np
import pytest

from propagate import simulate
from propagate.scene import parse_scene
from tests.propagate.drivers.test_collinear_face_loads import KINKED as QUASI_STATIC_KINKED

SCENE = """
name = "wedged_pair_in_time"
[material]
E = 1.0
nu = 0.25
[[crack]]
centre = {left}
a0 = 1.0
[[crack]]
centre = {right}
a0 = {a1}
[cracks]
coalescence_gap = 0.05
[load]
pattern = "wedge"
position = 0.0
times = [0.0, {duration}]
values = [{force}, {force}]
[criterion]
kind = "griffith"
gamma_s = 0.001
[stop]
max_half_length = 3.0
[dynamics]
mode = "dynamic"
density = 1.0
{tips}
outputs = {outputs}
[output]
profile_points = 11
"""

MASSIVE = 'tip_mass = 1.0\nkinetics = "rate-independent"'


def scene(left=-16000.0, right=16000.0, a1=1.2, force=0.1, duration=150.0, tips=MASSIVE, outputs=31) -> str:
    return SCENE.format(left=left, right=right, a1=a1, force=force, duration=duration, tips=tips, outputs=outputs)


def test_a_far_wedged_pair_of_massive_tips_stops_where_l16_says_for_each_crack():
    """A held force ``F`` at each centre: each crack's tips run past the static arrest and stop where the
    released energy has all gone into surface, ``c ln(a/a0) = R (a - a0)``, ``c = (1 - nu^2) F^2/(pi E)``
    (docs/loads.md (L16)); the neighbour changes that by ``O(d^-2)``: 2e-6 at ``d = 2000``, 8e-9 at 32000
    (measured)."""
    hist = simulate(parse_scene(scene()))
    assert "arrest" in [e.kind for e in hist.events]
    c, r = (1 - 0.25**2) * 0.1**2 / math.pi, 0.002
    for k, a0 in enumerate((1.0, 1.2)):
        from scipy.optimize import brentq
        stop = brentq(lambda a, a0=a0: c * math.log(a / a0) - r * (a - a0), 1.01 * a0, 10.0)
        assert hist.steps["crack_half_length"][-1][k] == pytest.approx(stop, rel=3e-8)
    budget = np.abs(np.asarray(hist.steps["budget_residual"]))
    assert np.all(budget <= np.asarray(hist.steps["budget_error"]))


def test_the_budget_of_two_wedged_cracks_closes_through_their_coalescence():
    """Massless tips under a ramped centre wedge in each of two close cracks: the work of the forces on
    their (regularised) openings (Q22) balances the stored energy, the new surface and the merge."""
    text = scene(left=-1.2, right=1.2, a1=1.0, force=0.16, duration=40.0,
                 tips="mobility = 10.0", outputs=21).replace("values = [0.16, 0.16]", "values = [0.0, 0.16]")
    hist = simulate(parse_scene(text))
    assert "coalescence" in [e.kind for e in hist.events]
    work = np.asarray(hist.steps["work"])
    residual = np.abs(np.asarray(hist.steps["budget_residual"]))
    assert np.all(residual <= np.asarray(hist.steps["budget_error"])) and residual.max() < 1e-8 * work.max()


#: the quasi-static loop's kinked wedge (test_collinear_face_loads.KINKED) ramped in time
KINKED = QUASI_STATIC_KINKED.replace("start = 0.0\nstop = 0.004\nsteps = 8", "times = [0.0, 10.0]\nvalues = [0.0, 0.004]") \
    + '[numerics]\ntol = 1e-10\n[dynamics]\nmode = "dynamic"\ndensity = 1.0\nmobility = 10.0\noutputs = 11\n'


@pytest.mark.parametrize("position", [0.0, 0.4])
def test_the_faces_kink_at_a_wedge_is_a_large_strain_at_the_instant_the_one_crack_driver_finds_it(position):
    """In time, as in load levels (Q28): the first instant the faces' slope at a wedge force passes
    ``stop.large_strain``, exact in time on the frozen configuration's linear load piece, the same to
    1e-9 for one crack given as a ``[[crack]]`` entry and for the one-crack driver (its tip states
    interpolated in ``a``); at the centre ``F / (2 gamma0) = 0.05`` at ``F = 0.001``, ``t = 2.5``."""
    cracks = ("[[crack]]\ncentre = 0.0\na0 = 1.0\n[cracks]\ncoalescence_gap = 0.001", "[crack]\na0 = 1.0")
    listed, single = (simulate(parse_scene(KINKED.format(cracks=c, position=position))) for c in cracks)
    ours, theirs = ([e for e in h.events if e.kind == "large_strain"] for h in (listed, single))
    assert len(ours) == len(theirs) == 1 and "at the wedge force at x = " in ours[0].message
    assert "initiation" not in [e.kind for e in listed.events]          # frozen: the load alone moves
    assert ours[0].time == pytest.approx(theirs[0].time, rel=1e-9)
    if position == 0.0:
        assert ours[0].time == pytest.approx(2.5, rel=1e-12)
