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


def test_the_collinear_rows_measure_each_count_and_the_row_and_render():
    """The rows of `propagate bench` for several cracks (issue 27): one per count and the periodic
    row, each solved to its tol (what it reports is measured, not asserted: timings are not tests)."""
    from propagate.studies.bench_costs import collinear_solves, markdown
    rows = collinear_solves(counts=(1, 2), tol=1e-6)
    assert [(r["model"], r["cracks"]) for r in rows] == [("lefm", 1), ("lefm", 2), ("lefm", "row"),
                                                          ("constant", 1), ("constant", 2), ("constant", "row")]
    assert all(r["warm_s"] > 0 and r["resolution"] > 0 for r in rows)
    text = markdown({**_empty_costs(), "collinear": rows})
    assert "constant, 2 cracks on one line" in text and "a periodic row (period 3)" in text


def test_the_collinear_face_load_rows_meet_their_tol_within_the_estimate_and_render():
    """`propagate bench`'s rows for two cracks under face loads (docs/collinear_loads.md): each solve's
    error against the fine reference is within its estimate (measured; the times are not tested)."""
    from propagate.studies.bench_costs import collinear_face_loads, markdown
    rows = collinear_face_loads(tol=1e-6, repeats=1, models=("lefm",))
    assert [r["load"] for r in rows] == ["wedge forces at c_k +- 0.3", "a pressure on |x - c_k| < 0.5",
                                         "a profile about x = 0"]
    for r in rows:
        assert r["error"] <= r["estimate"] + 1e-14 and r["estimate"] < 1e-6 and r["warm_s"] > 0, r
    text = markdown({**_empty_costs(), "collinear_face_loads": rows})
    assert "| lefm, two cracks under wedge forces at c_k +- 0.3, tol 1e-06: time / the far field's |" in text


def test_the_wedged_collinear_rows_measure_each_count_for_both_models_and_render():
    """`propagate bench`'s rows for n wedged cracks (issues 26 and 27): one per model and count, each
    solved to its tol, against one wedged crack and the far field (measured, not asserted)."""
    from propagate.studies.bench_costs import collinear_wedged, markdown
    rows = collinear_wedged(counts=(1, 2), tol=1e-6, repeats=1)
    assert [(r["model"], r["cracks"]) for r in rows] == [("lefm", 1), ("lefm", 2), ("constant", 1), ("constant", 2)]
    assert all(r["warm_s"] > 0 and r["resolution"] > 0 and r["over_far_field"] > 0 for r in rows)
    assert rows[0]["ratio"] == 1.0
    text = markdown({**_empty_costs(), "collinear_wedged": rows})
    assert "| constant, 2 wedged cracks on one line, tol 1e-06: time / one wedged crack's by the same method |" in text


def test_the_memory_rows_run_both_drivers_to_the_row_counts_asked_and_render():
    """`propagate bench`'s long-run memory rows (issue 29, item 2): a quasi-static and a dynamic
    run per count, each of about that many rows; the figures are measured, not asserted."""
    from propagate.studies.bench_costs import long_run_memory, markdown
    rows = long_run_memory(rows=(60, 120))
    assert [r["mode"] for r in rows] == ["quasi-static", "quasi-static", "dynamic", "dynamic"]
    assert all(50 <= r["rows"] <= 2.5 * n for r, n in zip(rows, (60, 120, 60, 120), strict=True))
    assert all(r["peak_rss_mib"] > 0 and r["wall_s"] > 0 for r in rows)
    text = markdown({"memory": rows, **{k: v for k, v in _empty_costs().items() if k != "memory"}})
    assert "| dynamic run of 120 rows to a history file: peak RSS while it writes |" in text


def _empty_costs() -> dict:
    return {"history_writes": {"steps": 1, "ratio": 1, "with_file_s": 1, "in_memory_s": 1, "size_ratio": 1},
            "sweep": {"points": 1, "one_worker_over_bare": 1, "one_worker_evaluate_over_bare": 1,
                      "workers_2_startup_s": 1, "repeats": 1, "two_workers_speedup": 1,
                      "two_workers_speedup_range": (1, 1), "two_workers_evaluate_speedup": 1,
                      "two_workers_evaluate_speedup_range": (1, 1)},
            "cli": {"solve_json_s": 1, "import_quasistatic_s": 1}, "solve_overhead": [], "blas": [],
            "small_surface": []}


def test_the_series_stress_ahead_rows_time_both_transforms_and_render():
    """`propagate bench`'s rows for (F9): the exact transform against the angle quadrature it replaced
    and against the solve, one row per resolution; what they measure is reported, not asserted,
    except that the two agree to the quadrature's known error (below 1e-7)."""
    from propagate.studies.bench_costs import markdown, series_stress_ahead
    rows = series_stress_ahead(terms=(32, 64), repeats=1)
    assert [r["terms"] for r in rows] == [32, 64]
    assert all(r["exact_s"] > 0 and r["quadrature_s"] > 0 and r["solve_s"] > 0 for r in rows)
    assert all(r["difference"] < 1e-7 for r in rows)
    text = markdown({**_empty_costs(), "series_ahead": rows})
    assert "| stress ahead of the enriched series, K = 64, 40 points:" in text


def test_the_load_parts_in_time_row_counts_both_kinds_of_static_solves_and_renders():
    """`propagate bench`'s row for load parts in time (docs/dynamics.md (D15)-(D16)): the parts' run
    solves each part's tip states and the cross works, the far field alone its tip states only
    (measured; the times are reported, not tested)."""
    from propagate.studies.bench_costs import dynamic_parts, markdown
    (row,) = dynamic_parts(repeats=1, models=("lefm",))
    assert row["tip_state_solves"] > row["alone_solves"] > 0 and row["cross_work_solves"] > 0
    assert row["parts_s"] > 0 and row["alone_s"] > 0
    text = markdown({**_empty_costs(), "dynamic_parts": [row]})
    assert "| dynamic run under two load parts (runs/residual_dynamic.toml, lefm): time / the far field alone" in text
