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

# %%
# The stress of the row
# ---------------------
# ``sigma22`` of the first step that grew, solved again with the cotangent kernel of the row
# (docs/collinear.md, (Q12)): the field repeats with the period, and the ligaments between the
# cracks and their images carry the load.
import matplotlib.pyplot as plt
import numpy as np

grew = int(np.argmax(history.steps["grew"]))
field = sim.field(grew, extent=2.0, points=160)
fig, ax = plt.subplots(figsize=(6.4, 3.4), constrained_layout=True)
mesh = ax.pcolormesh(field["x"], field["y"], field["sigma22"], cmap="viridis", shading="auto",
                     vmin=0.0, vmax=float(np.nanpercentile(field["sigma22"], 99)))
ax.set_aspect("equal")
ax.set_xlabel("x [nm]")
ax.set_ylabel("y [nm]")
fig.colorbar(mesh, ax=ax, label="sigma22 / E")
print(f"step {grew}: load {field.attrs['load']:.5g} E, largest error estimate "
      f"{float(field['sigma_error'].max()):.1e} E")
