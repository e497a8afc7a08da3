"""A crack under a held centre wedge, in time (issue 26; docs/loads.md (L16)): ``docs/wedge_dynamic.png``.

``runs/wedge_dynamic.toml`` (LEFM, a massive tip, rate-independent kinetics) and two variants made
with :class:`propagate.Simulation`'s changes: massless tips with linear kinetics (``D = v^2/M``),
which approach the static arrest length (L13) without reaching it in finite time, and the massive
tip with constant surface tension on the faces.  The figure draws ``a(t)`` of the three, with the
static arrest length (L13) and the massive LEFM tip's stopping length (L16).
Run: ``python3 docs/scripts/wedge_dynamic.py`` (a few seconds).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

from scipy.optimize import brentq

from propagate import Simulation

ROOT = Path(__file__).resolve().parents[2]
SCENE = ROOT / "runs" / "wedge_dynamic.toml"
#: the variants of the scene: label -> Simulation changes
VARIANTS = {
    "LEFM, tip mass 1": {},
    "LEFM, massless, D = v^2/M (M = 10)": {"dynamics": {"tip_mass": 0.0, "kinetics": "linear", "mobility": 10.0}},
    "constant tension gamma0 = 0.05 E a0, tip mass 1": {"surface": {"model": "constant", "gamma0": 0.05},
                                                         "criterion": {"kind": "energy", "rho_Gc": 0.0}},
}


def reference_lengths(scene) -> tuple[float, float]:
    """(L13) and (L16) for LEFM: ``c / R`` and the root of ``c ln(a/a0) = R (a - a0)``."""
    force = float(scene.load_history.values[0])
    c = (1.0 - scene.nu**2) * force**2 / (math.pi * scene.E)
    r = 2.0 * scene.gamma_s
    return c / r, brentq(lambda a: c * math.log(a / scene.a0) - r * (a - scene.a0), scene.a0 * (1 + 1e-9),
                         10.0 * scene.a0, xtol=1e-14)


def figure(path: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    base = Simulation(str(SCENE))
    static, stopping = reference_lengths(base.scene)
    for label, changes in VARIANTS.items():
        hist = Simulation(str(SCENE), **changes).run()
        ax.plot(hist.steps["time"], hist.steps["half_length"], label=label)
    ax.axhline(static, color="k", ls=":", lw=1, label=f"static arrest (L13), a = {static:.3f}")
    ax.axhline(stopping, color="k", ls="--", lw=1, label=f"massive LEFM tip stops (L16), a = {stopping:.3f}")
    ax.set_xlabel("t")
    ax.set_ylabel("half-length a")
    ax.set_title("held centre wedge F = 0.1 (runs/wedge_dynamic.toml)")
    ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "docs" / "wedge_dynamic.png"
    figure(out)
    print(f"wrote {out}")
