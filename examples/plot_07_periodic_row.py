"""
A periodic row standing in for a strip
======================================

``runs/row_strip.toml``: an infinite row of cracks of period ``W``, the classic model of a strip of
width ``W`` with a central crack. In LEFM its stress intensity is
``K = sigma sqrt(W tan(pi a / W))``; the run grows the row until the ligaments close, a
``separation`` event.
"""

from pathlib import Path

from propagate import Simulation

# the example scenes: runs/ beside examples/, where the gallery runs this script
RUNS = Path("../runs") if Path("../runs").is_dir() else Path("runs")

sim = Simulation(RUNS / "row_strip.toml")
history = sim.run()
print(history)
for event in history.events:
    print(f"{event.kind:16s} load = {event.load:.6g}")

# %%
critical_loads = sim.plot("tip_critical_loads")

# %%
profiles = sim.plot("profiles")
