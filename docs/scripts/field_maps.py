"""sigma22 and von Mises maps around a tip for the README's model comparison (issue 28; docs/planefield.md).

The far field ``sigma`` on a crack of half-length ``a``, plane strain, ``nu = 0.3``: LEFM; constant
tension ``gamma0 / (E a) = 0.1``; curvature-dependent tension with ``gamma1 / (E a^2) = 0.05`` in
both shear signs (consistent and printed (3.60)); the Steigmann-Ogden surface with ``C_s / (E a) =
0.1``, ``chi / (E a^3) = 0.01``; each at ``gamma0 / (E a) = 0.1``.  Stresses over ``sigma`` with one
colour scale across the models (clipped at 4: the square-root singularities), lengths over ``a``;
the upper and lower faces drawn in the current configuration, their opening exaggerated to be
seen.  Run: ``python3 docs/scripts/field_maps.py`` (about 10 s); writes ``docs/field_maps.png``.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from quasistatic import solve
from quasistatic.solve import solve_steigmann_ogden

NU = 0.3
MODELS = (("LEFM", "lefm", {}), ("constant", "constant", {"gamma0": 0.1}),
          ("curvature, consistent", "curvature", {"gamma0": 0.1, "gamma1": 0.05, "formulation": "consistent"}),
          ("curvature, printed (3.60)", "curvature", {"gamma0": 0.1, "gamma1": 0.05, "formulation": "printed"}),
          ("Steigmann-Ogden", "steigmann-ogden", {"gamma0": 0.1, "stretching": 0.1, "bending": 0.01}))
#: the window about the right tip, over a
WINDOW = (0.55, 1.45, -0.45, 0.45)
#: the opening drawn this many times its size (the solution is linear in sigma/E)
EXAGGERATE = 0.05


def maps(n: int = 241) -> list[dict]:
    x0, x1, y0, y1 = WINDOW
    gx, gy = np.meshgrid(np.linspace(x0, x1, n), np.linspace(y0, y1, n))
    out = []
    for label, model, kw in MODELS:
        if model == "steigmann-ogden":
            sol = solve_steigmann_ogden(nu=NU, sigma=1.0, **kw)
        else:
            sol = solve(model, nu=NU, sigma=1.0, **({"tol": 1e-10 if model == "constant" else 1e-8}
                                                     if model != "lefm" else {}), **kw)
        f = sol.field(gx, gy, estimate=False)
        xs = np.linspace(x0, 1.0, 200)
        out.append({"label": label, "x": gx, "y": gy, "s22": f.sigma[..., 1, 1], "vm": f.von_mises,
                    "faces": (xs, EXAGGERATE * sol.opening(xs)), "method": sol.method})
    return out


def figure(out: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    rows = maps()
    fig, axes = plt.subplots(2, len(rows), figsize=(2.9 * len(rows), 5.6), constrained_layout=True, sharex=True,
                             sharey=True)
    for col, r in enumerate(rows):
        for row, (key, name, vmin) in enumerate((("s22", "sigma22 / sigma", -1.0), ("vm", "von Mises / sigma", 0.0))):
            ax = axes[row, col]
            im = ax.pcolormesh(r["x"], r["y"], np.clip(r[key], vmin, 4.0), vmin=vmin, vmax=4.0, cmap="viridis",
                               shading="auto", rasterized=True)
            xs, u2 = r["faces"]
            ax.fill_between(xs, -u2, u2, color="white", lw=0)
            ax.plot(xs, u2, "k", lw=0.8)
            ax.plot(xs, -u2, "k", lw=0.8)
            ax.set_aspect("equal")
            if row == 0:
                ax.set_title(f"{r['label']}\n({r['method']})", fontsize=9)
            if col == len(rows) - 1:
                fig.colorbar(im, ax=axes[row, :], shrink=0.85, label=name + " (clipped at 4)")
            if row == 1:
                ax.set_xlabel("x / a")
            if col == 0:
                ax.set_ylabel("y / a")
    fig.suptitle(f"far field sigma, nu = {NU}, gamma0/(E a) = 0.1, gamma1/(E a^2) = 0.05, C_s/(E a) = 0.1, "
                 f"chi/(E a^3) = 0.01; faces in the current configuration at sigma/E = {EXAGGERATE:g}", fontsize=9)
    fig.savefig(out, dpi=110)


def main() -> int:
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parents[1] / "field_maps.png"
    figure(out)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
