"""
A Steigmann–Ogden surface
=========================

``runs/nano_so.toml``: faces with a stretching modulus and a bending rigidity, a surface with a
stored energy (docs/steigmann_ogden.md, (S1)-(S12)). Its compliance ``G`` is the energy released,
which the run's driving-force figure sets against the resistance.
"""

from pathlib import Path

from propagate import Simulation

# the example scenes: runs/ beside examples/, where the gallery runs this script
RUNS = Path("../runs") if Path("../runs").is_dir() else Path("runs")

sim = Simulation(RUNS / "nano_so.toml")
history = sim.run()
print(history)
print(f"initiation at {history.first_event('initiation').load:.8g} (scene units)")

# %%
driving_force = sim.plot("driving_force")

# %%
profiles = sim.plot("profiles")
