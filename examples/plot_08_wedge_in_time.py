"""
A held wedge in time, and loads made of parts
=============================================

``runs/wedge_dynamic.toml``: opposite point forces ``F = 0.1`` at the centre of the faces, held
from ``t = 0``, and a tip with a mass. The tip accelerates, runs past the static arrest length
(L13) and stops where the energy it released has all gone into new surface,

    c ln(a / a0) = R (a - a0),   c = (1 - nu^2) F^2 / (pi E)           (docs/loads.md, (L16))

The energy budget counts the work of the forces on the opening where they act, regularised
(L15): LEFM's opening there is log-infinite.
"""

from pathlib import Path

import numpy as np
from scipy.optimize import brentq

from propagate import Simulation

# the example scenes: runs/ beside examples/, where the gallery runs this script
RUNS = Path("../runs") if Path("../runs").is_dir() else Path("runs")

sim = Simulation(RUNS / "wedge_dynamic.toml")
history = sim.run()
scene = sim.scene
stop = history.first_event("arrest")
force = scene.load_history.values[0]
c, R = (1 - scene.nu**2) * force**2 / (np.pi * scene.E), 2 * scene.gamma_s
root = brentq(lambda a: c * np.log(a / scene.a0) - R * (a - scene.a0), 1.0001 * scene.a0, 10 * scene.a0)
print(f"stops at a = {stop.half_length:.8f} (t = {stop.time:.2f}); (L16): {root:.8f}; "
      f"static arrest (L13): {c / R:.4f}")
print(f"largest |budget residual| {np.max(np.abs(history.steps['budget_residual'])):.1e}")

# %%
# Length, speed and load against time:
time = sim.plot("time")

# %%
# A residual stress held while the far field is ramped
# ----------------------------------------------------
# ``runs/residual_remote.toml`` has two ``[[load.parts]]``: a compressive residual zone beyond
# ``|x| = 1.5``, held, and the far field, ramped (the lead part, whose factor is the load level).
# The problem is linear in the face tractions, so each part is solved once per length and the
# parts are summed (docs/loads.md, (L17)). The crack runs at initiation and then arrests in the
# compressive zone at every level: a rising R-curve.
parts = Simulation(RUNS / "residual_remote.toml")
parts.run()
print([(e.kind, round(e.half_length, 3), round(e.load, 4)) for e in parts.history.events if e.kind == "arrest"])
r_curve = parts.plot("r_curve")
