"""The size effect of the arrest length under a pressure patch (issue 26; docs/loads_constant.md).

A crack ``|x| < a`` with a pressure ``F`` on ``|x| < c`` fixed in the body grows stably and arrests
where ``G(a) = 2 gamma_s``.  In LEFM the arrest length over ``c`` depends on the load only through
``Lambda = (1 - nu^2) F^2 c / (E gamma_s)`` ((L3), (L13)); with constant surface tension also on the
elastocapillary number ``gamma0 / (E c)``.  This script finds the arrest lengths by brentq on direct
solves (:func:`quasistatic.solve` with ``load=``), prints the table of docs/loads_constant.md and
draws ``docs/size_effect.png``.  Run: ``python3 docs/scripts/size_effect.py`` (about a minute).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
from scipy.optimize import brentq

from quasistatic import solve
from quasistatic.loads import Patch

NU = 0.25
#: elastocapillary numbers gamma0 / (E c) of the figure and the table (0: LEFM)
NUMBERS = (0.0, 0.01, 0.05, 0.2)
#: the figure's elastocapillary numbers (right panel)
CURVE = (0.0, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2)
#: load parameters Lambda = (1 - nu^2) F^2 c / (E gamma_s)
LAMBDAS = (2.0, 3.0, 5.0, 8.0)


def release_rate_ratio(a_over_c: float, number: float, tol: float = 1e-11) -> float:
    """``G / (F^2 c / E)`` at ``a / c``: LEFM's ``(1 - nu^2) (4/pi) (a/c) arcsin(c/a)^2`` (L3), or
    (E3) ``gamma0* phi*(1)^2 a/c`` of the constant model at ``gamma0* = number c / a``."""
    if number == 0.0:
        return (1.0 - NU * NU) * 4.0 / math.pi * a_over_c * math.asin(min(1.0 / a_over_c, 1.0)) ** 2
    sol = solve("constant", nu=NU, sigma=1.0, gamma0=number / a_over_c, load=Patch(extent=1.0 / a_over_c), tol=tol)
    return sol.energy_release_rate * a_over_c


def arrest_length(lam: float, number: float) -> float:
    """``a / c`` where ``G = 2 gamma_s``: ``Lambda G/(F^2 c/E) = 2 (1 - nu^2)``, on the falling branch."""
    def excess(r):
        return lam * release_rate_ratio(r, number) - 2.0 * (1.0 - NU * NU)
    return brentq(excess, 1.2, 200.0, xtol=1e-10)


def table(numbers=NUMBERS) -> dict:
    return {(lam, n): arrest_length(lam, n) for lam in LAMBDAS for n in numbers}


def figure(out: Path, rows: dict) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (left, right) = plt.subplots(1, 2, figsize=(9.5, 3.8), constrained_layout=True)
    r = np.geomspace(1.02, 12.0, 40)
    lefm = np.array([release_rate_ratio(v, 0.0) for v in r])
    for n in NUMBERS[1:]:
        ratio = np.array([release_rate_ratio(v, n, tol=1e-9) for v in r]) / lefm
        left.semilogx(r, ratio, label=f"gamma0 / (E c) = {n:g}")
    left.axhline(1.0, color="0.5", lw=0.8, label="LEFM")
    left.set_xlabel("a / c")
    left.set_ylabel("G / G_LEFM (constant tension)")
    left.legend(frameon=False, fontsize=8)
    left.set_title("pressure on |x| < c: release rate", fontsize=9)
    for lam in LAMBDAS:
        right.plot(CURVE, [rows[(lam, n)] / rows[(lam, 0.0)] for n in CURVE], "o-",
                   label=f"Lambda = {lam:g}")
    right.set_xlabel("gamma0 / (E c)")
    right.set_ylabel("a* / a*_LEFM")
    right.legend(frameon=False, fontsize=8)
    right.set_title("arrest length against the elastocapillary number", fontsize=9)
    fig.savefig(out, dpi=110)


def main() -> int:
    rows = table(CURVE)
    print("Lambda  " + "  ".join(f"gamma0/(Ec)={n:<5g}" for n in NUMBERS))
    for lam in LAMBDAS:
        print(f"{lam:<7g} " + "  ".join(f"{rows[(lam, n)]:<17.6f}" for n in NUMBERS))
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parents[1] / "size_effect.png"
    figure(out, rows)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
