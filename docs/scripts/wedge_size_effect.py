"""The size effect of a wedge-loaded nanocrack (issue 26; docs/loads_steigmann.md): LEFM, constant
tension and Steigmann-Ogden faces.

Centre wedge forces ``F`` (per unit thickness on each face) fixed in the body grow a crack stably to
the arrest length where ``G(a) = R``.  LEFM's is ``a*_L = (1 - nu^2) F^2 / (pi E R)`` (L13).  With
surface tension ``gamma0`` (``l_gamma = gamma0 / E``) and a bending rigidity ``chi``
(``l_chi = (chi / E)^(1/3)``), ``a* / a*_L`` depends on the size through ``a*_L / l_gamma`` and
``a*_L / l_chi``.  This script finds the arrest lengths by brentq on direct solves
(:func:`quasistatic.solve` and :func:`quasistatic.solve.solve_steigmann_ogden` with ``load=``), prints
the table of docs/loads_steigmann.md for three sizes and draws ``docs/wedge_size_effect.png``.
Units: ``E = 1``, lengths in nm; the material of ``runs/wedge_so.toml`` (``gamma0 = 0.01 E nm``,
``chi = 0.001 E nm^3``: ``E = 100 GPa``, ``gamma0 = 1 N/m``, ``chi = 1e-19 J``).
Run: ``python3 docs/scripts/wedge_size_effect.py`` (about a minute).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
from scipy.optimize import brentq

from quasistatic import solve
from quasistatic.loads import Wedge
from quasistatic.solve import solve_steigmann_ogden

NU, GAMMA0, BENDING, R = 0.25, 0.01, 0.001, 0.002
#: LEFM arrest lengths of the table (nm): the three sizes
SIZES = (0.5, 1.0, 2.0)
#: ... and of the figure
CURVE = tuple(np.geomspace(0.25, 4.0, 13))
MODELS = ("lefm", "constant", "steigmann-ogden")


def release_rate(model: str, a: float, force: float, tol: float = 1e-8) -> float:
    """``G`` per tip (``E nm``) of centre forces ``force`` on ``|x| < a``: the scaled solve at
    ``sigma = F / (E a)`` with ``gamma0 / (E a)``, ``chi / (E a^3)``, times ``a`` (2.7)."""
    if model == "lefm":
        return (1.0 - NU * NU) * force * force / (math.pi * a)
    if model == "constant":
        sol = solve("constant", nu=NU, sigma=force / a, gamma0=GAMMA0 / a, load=Wedge(position=0.0), tol=tol)
    else:
        sol = solve_steigmann_ogden(nu=NU, sigma=force / a, gamma0=GAMMA0 / a, bending=BENDING / a**3,
                                    load=Wedge(position=0.0), tol=tol)
    return a * sol.energy_release_rate


def force_for(size: float) -> float:
    """The force whose LEFM arrest length is ``size`` (L13)."""
    return math.sqrt(math.pi * R * size / (1.0 - NU * NU))


def arrest_length(model: str, size: float) -> float:
    """``a`` where ``G(a) = R`` under the force of LEFM size ``size``, on the falling branch of ``G``."""
    if model == "lefm":
        return size                                        # (L13)
    force = force_for(size)
    # G >= G_LEFM over these sizes (the figure), so the root lies beyond LEFM's length
    return brentq(lambda a: release_rate(model, a, force) - R, size, 6.0 * size, xtol=1e-10 * size)


def table(sizes=SIZES) -> dict:
    return {(m, s): arrest_length(m, s) for m in MODELS for s in sizes}


def figure(out: Path, rows: dict, sizes=CURVE) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (left, right) = plt.subplots(1, 2, figsize=(9.5, 3.8), constrained_layout=True)
    a = np.geomspace(0.25, 4.0, 30)
    for model, style in (("constant", "--"), ("steigmann-ogden", "-")):
        ratio = [release_rate(model, v, 1.0, tol=1e-7) / release_rate("lefm", v, 1.0) for v in a]
        left.semilogx(a, ratio, style, label=model)
        right.semilogx(sizes, [rows[(model, s)] / s for s in sizes], style + "o", ms=3, label=model)
    ticks = [0.25, 0.5, 1.0, 2.0, 4.0]
    for ax in (left, right):
        ax.axhline(1.0, color="0.5", lw=0.8, label="LEFM")
        ax.legend(frameon=False, fontsize=8)
        ax.set_xticks(ticks, [f"{t:g}" for t in ticks])
        ax.minorticks_off()
    left.set_xlabel("a (nm)")
    left.set_ylabel("G / G_LEFM")
    left.set_title("centre wedge: release rate at fixed F", fontsize=9)
    right.set_xlabel("a*_LEFM (nm)")
    right.set_ylabel("a* / a*_LEFM")
    right.set_title("arrest length against the LEFM one", fontsize=9)
    fig.suptitle(f"gamma0 = {GAMMA0:g} E nm, chi = {BENDING:g} E nm^3 (l_chi = {BENDING ** (1 / 3):.2g} nm), "
                 f"nu = {NU:g}", fontsize=9)
    fig.savefig(out, dpi=110)


def main() -> int:
    rows = table()
    print("a*_LEFM (nm)  " + "  ".join(f"{m:>16s}" for m in MODELS[1:]) + "   (a* / a*_LEFM)")
    for s in SIZES:
        print(f"{s:<13g} " + "  ".join(f"{rows[(m, s)] / s:>16.4f}" for m in MODELS[1:]))
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parents[1] / "wedge_size_effect.png"
    figure(out, table(CURVE))
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
