"""
Two nanocracks toward coalescence
=================================

``runs/pair_coalescence.toml`` and ``runs/pair_coalescence_lefm.toml``: two 1 nm cracks 0.6 nm
apart on one line, with and without surface tension. Each tip grows by its own criterion; when
the facing tips meet within ``coalescence_gap`` the cracks merge and the run goes on from the
merged configuration (docs/collinear.md, "Coalescence"). Growth is unstable from initiation (the
inner tips' ``G`` rises as the ligament shrinks), so the pair coalesces at its initiation load,
during the ramp level the coalescence event records. Surface tension delays coalescence.
"""

from pathlib import Path

from propagate import Simulation

# the example scenes: runs/ beside examples/, where the gallery runs this script
RUNS = Path("../runs") if Path("../runs").is_dir() else Path("runs")

loads = {}
for name in ("pair_coalescence", "pair_coalescence_lefm"):
    sim = Simulation(RUNS / f"{name}.toml")
    history = sim.run()
    start, merge = history.first_event("initiation"), history.first_event("coalescence")
    loads[name] = start.load
    print(f"{name}: {history}")
    print(f"    initiation at {start.load:.4f} E; coalescence at a = {merge.half_length:.3f}, "
          f"during the level {merge.load:.4f} E")
delay = loads["pair_coalescence"] / loads["pair_coalescence_lefm"] - 1
print(f"surface tension delays coalescence by {100 * delay:.0f} %")

# %%
# Each tip's position against the load, with tension:
tension = Simulation(RUNS / "pair_coalescence.toml")
tension.run()
positions = tension.plot("tip_positions")

# %%
# Each tip's energy release rate: the inner tips lead.
release_rates = tension.plot("tip_release_rates")
