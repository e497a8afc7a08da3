"""The naming both loops of several cracks share (propagate/drivers/collinear_rows.py): a solve
numbers the cracks of the configuration it was given, the history by slot."""

from types import SimpleNamespace

import numpy as np

from propagate.drivers.collinear_rows import problems, slot_named, tip_name

#: three cracks of the initial layout after cracks 0 and 1 merged: slots (0, 3) and (4, 5)
MERGED = ((0, 3), (4, 5))


def test_a_solves_crack_numbers_become_the_slots_that_tip_name_uses():
    assert slot_named("faces of crack 1 interpenetrate: u2 = -1e-3 < 0", MERGED) == \
        "faces of crack 2 interpenetrate: u2 = -1e-3 < 0"
    assert slot_named("faces of crack 0 interpenetrate at its right tip", MERGED) == \
        "faces of crack 0 interpenetrate at its right tip"
    assert tip_name(MERGED, 2).startswith("crack 2 ")              # crack 1 of the solve is slot 2
    assert slot_named("near-singular at nu = 0.33, gamma0 = 1.5", MERGED) == "near-singular at nu = 0.33, gamma0 = 1.5"
    assert slot_named("crack 7 of nothing", MERGED) == "crack 7 of nothing"      # no such crack: left as it is
    assert slot_named("a crack 1.5 long", MERGED) == "a crack 1.5 long"          # a length, not a number


def test_problems_name_the_closed_crack_by_its_slot_and_class_it_an_interpenetration():
    state = SimpleNamespace(notes=["faces of crack 1 interpenetrate: u2 = -2.000e-04 < 0 at x = +3.0000"],
                            g1=np.array([1.0, 1.0, 0.0, 0.0]), g_error=np.zeros(4))
    found, nan = problems(state, 1e-8, MERGED)
    assert found == [("interpenetration", "faces of crack 2 interpenetrate: u2 = -2.000e-04 < 0 at x = +3.0000")]
    assert not nan
    assert problems(state, 1e-8)[0][0][1] == state.notes[0]           # without slots: the solve's words
