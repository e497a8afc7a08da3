"""
Growth under a critical tip stress
==================================

``runs/nano_ccts.toml``: a 1 nm crack whose faces carry curvature-dependent surface tension
grows when the mean stress over 0.25 nm ahead of the tip reaches ``sigma_crit``. Under a uniform
remote load growth is unstable at initiation: the critical load falls with the length.
"""

from pathlib import Path

from propagate import Simulation

# the example scenes: runs/ beside examples/, where the gallery runs this script
RUNS = Path("../runs") if Path("../runs").is_dir() else Path("runs")

sim = Simulation(RUNS / "nano_ccts.toml")
history = sim.run()
print(history)
summary = history.summary()
print(f"initiation at {summary['initiation_load']:.10f} E")
print(f"largest relative error estimate {summary['max_relative_error_estimate']:.1e}")
print(f"resolutions {summary['resolution']}")
for event in history.events:
    print(f"{event.kind:16s} a = {event.half_length:.4g}  load = {event.load:.6g}")

# %%
# The critical load against the length, with LEFM's, and the path the run took:
r_curve = sim.plot("r_curve")

# %%
# The opening and the faces' curvature term at the event steps:
profiles = sim.plot("profiles")
