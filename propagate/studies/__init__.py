"""Studies over many runs or solves: parameter sweeps on Dask (:mod:`~propagate.studies.sweep`)
and the benchmarks behind ``propagate bench`` (:mod:`~propagate.studies.bench`,
:mod:`~propagate.studies.bench_costs`)."""
