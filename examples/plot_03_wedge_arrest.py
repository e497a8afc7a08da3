"""
Stable growth and arrest under wedge forces
===========================================

``runs/wedge_lefm.toml``: opposite point forces ``F`` at the centre of the faces, fixed in the
body. ``K = F / sqrt(pi a)`` falls as the crack grows, so under a rising ``F`` the crack grows to
the arrest length

    a*(F) = (1 - nu^2) F^2 / (2 pi E gamma_s)                          (docs/loads.md, (L13))

at each level and waits for the next. The run's arrests are compared with (L13).
"""

from pathlib import Path

import numpy as np

from propagate import Simulation

# the example scenes: runs/ beside examples/, where the gallery runs this script
RUNS = Path("../runs") if Path("../runs").is_dir() else Path("runs")

sim = Simulation(RUNS / "wedge_lefm.toml")
history = sim.run()
scene = sim.scene
arrests = [e for e in history.events if e.kind == "arrest"]
for e in arrests:
    exact = (1 - scene.nu**2) * e.load**2 / (2 * np.pi * scene.E * scene.gamma_s)
    beyond = (e.half_length - exact) / scene.da
    print(f"F = {e.load:.3f}: arrest at a = {e.half_length:.3f}, (L13) a* = {exact:.4f}, "
          f"{beyond:.2f} da beyond it")

# %%
# The R-curve: the critical load rises with the length (stable growth), and the run's path steps
# along it.
r_curve = sim.plot("r_curve")

# %%
# A residual stress that arrests a running crack
# ----------------------------------------------
# ``runs/residual_arrest.toml``: an opening pressure up to ``x = 1.2`` and a compressive zone
# beyond ``1.5``, given as a tabulated face pressure. The crack runs at initiation and arrests in
# the compressive zone.
residual = Simulation(RUNS / "residual_arrest.toml")
residual.run()
print([(e.kind, round(e.half_length, 3)) for e in residual.history.events][:4])
residual_curve = residual.plot("r_curve")
