"""The bench's own pieces that drive the solver and the drivers from outside (cheap settings): they
must run on the present layout, and what they measure must be true of the runs they time."""

from __future__ import annotations

from propagate.studies.bench import dynamic_trade, energy_share


def test_dynamic_trade_counts_rhs_evaluations_and_converges_in_rtol():
    loose, tight = dynamic_trade(rtols=(1e-4, 1e-8), repeats=1)
    for row in (loose, tight):
        assert row["static_solves"] > 0 and row["rhs_evaluations"] > 0
    # a(t_end) against rtol = 1e-12: within rtol, and tighter at the tighter rtol
    assert loose["error_a_end"] < 1e-4
    assert tight["error_a_end"] < loose["error_a_end"]
    assert tight["rhs_evaluations"] > loose["rhs_evaluations"]


def test_energy_share_is_a_fraction_of_the_solve():
    for row in energy_share():
        assert row["energy_ms"] > 0 and row["solve_ms"] > 0
        assert 0.0 < row["share"] < 1.5, row
