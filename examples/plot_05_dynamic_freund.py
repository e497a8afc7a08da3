"""
Dynamic growth: Freund's equation of motion
===========================================

``runs/glass_freund.toml``: a crack in glass (SI units) under a held remote stress, whose tip
moves by Freund's equation of motion ``G (1 - v/c_R) = 2 gamma_s`` (docs/dynamics.md). The length
against time is compared with Freund's closed form, and every output row carries the energy
budget of the body.
"""

from pathlib import Path

import numpy as np

from propagate import Simulation

# the example scenes: runs/ beside examples/, where the gallery runs this script
RUNS = Path("../runs") if Path("../runs").is_dir() else Path("runs")

sim = Simulation(RUNS / "glass_freund.toml")
history = sim.run()
steps = history.steps
print(history)
a, t, v = steps["half_length"][-1], steps["time"][-1], steps["speed_ratio"][-1]
print(f"v / c_R reaches {v:.3f} at a = {a:.4g} m, t = {t:.4g} s")
print(f"largest |budget residual| {np.max(np.abs(steps['budget_residual'])):.1e} J/m, "
      f"against an estimate of {np.max(steps['budget_error']):.1e}")

# %%
# Length, speed and load against time, with Freund's closed form ``t(a)``:
time = sim.plot("time")

# %%
# The energy budget: work of the load, stored energy, dissipated and radiated energy.
energy = sim.plot("energy")
