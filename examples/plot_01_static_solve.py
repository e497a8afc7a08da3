"""
A static solve and the accuracy it carries
==========================================

The static problem at a fixed crack: the curvature-dependent surface tension (3.61) with the sign
the jump momentum balance linearises to (``formulation="consistent"``). Every solution says
which method and resolution ``auto`` picked, and carries an error estimate and a condition
number. Lengths are scaled by the half-length ``a`` and stresses by ``E`` (2.7).
"""

import numpy as np

from quasistatic import solve

sol = solve("curvature", nu=0.33, sigma=0.02, gamma0=0.1, gamma1=1.0)
print(f"method {sol.method}, resolution {sol.resolution}")
print(f"tip curvature u2,11(1) = {sol.tip_curvature:.12f} +- {sol.error_estimate:.1e}")
print(f"condition number {sol.condition_number:.1e}; what auto chose: {sol.choices}")
print(f"warnings: {sol.warnings or 'none'}")

# %%
# The opening, the face tractions and the stress ahead of the tip:
figure = sol.plot()

# %%
# The estimate against the truth
# ------------------------------
# At a fixed number of terms the estimate comes from two coarser solves. Against a solve at 1024
# terms, taken as the truth, it bounds the error at every resolution, and both fall like ``K^-4``
# (the solution is not analytic at the tips).
import matplotlib.pyplot as plt

truth = sol.resolve(1024).tip_curvature
terms = [8, 16, 32, 64, 128]
solves = [sol.resolve(k) for k in terms]
error = [abs(s.tip_curvature - truth) for s in solves]
estimate = [s.error_estimate for s in solves]
fig, ax = plt.subplots(figsize=(5, 3.6), constrained_layout=True)
ax.loglog(terms, error, "o-", label="error against K = 1024")
ax.loglog(terms, estimate, "s--", label="error estimate")
slope = 0.5 * estimate[0] * (np.array(terms) / terms[0]) ** -4.0
ax.loglog(terms, slope, "k:", label="K^-4")
ax.set_xlabel("terms K")
ax.set_ylabel("|error| of u2,11(1) (scaled)")
ax.legend(frameon=False)

# %%
# The field in the plane
# ----------------------
# For LEFM and constant tension the displacement and stress are known everywhere, each point with
# an error estimate (docs/planefield.md). Here ``sigma22 / E`` about a crack with tension.
tension = solve("constant", nu=0.3, sigma=0.02, gamma0=0.05, tol=1e-10)
x, y = np.meshgrid(np.linspace(-2.0, 2.0, 241), np.linspace(-1.2, 1.2, 145))
field = tension.field(x, y)
fig, ax = plt.subplots(figsize=(6, 3.4), constrained_layout=True)
sigma22 = field.sigma[..., 1, 1]
mesh = ax.pcolormesh(x, y, sigma22, cmap="viridis", vmin=0.0, vmax=0.08, shading="auto")
ax.plot([-1, 1], [0, 0], "w", lw=2)
ax.set_aspect("equal")
ax.set_xlabel("x / a")
ax.set_ylabel("y / a")
fig.colorbar(mesh, ax=ax, label="sigma22 / E")
print(f"largest error estimate on the grid: {np.nanmax(field.sigma_error):.1e}")
