"""Figures of several cracks on one line (issue 27; docs/collinear.md), from the example runs.

* ``coalescence.png``: ``runs/pair_coalescence.toml`` with and without surface tension (the tip
  positions along each run), and the pair's coalescence load against ``gamma0 / (E a)`` beside the
  single crack's initiation load (the growth is unstable at fixed load, so the pair coalesces at
  its initiation load);
* ``row_strip.png``: the critical load of a periodic row (``runs/row_strip.toml``) and of one crack
  against the half-length, LEFM in closed form (Q8) and with surface tension;
* ``asymmetric_pair.png``: each tip's ``G`` along ``runs/pair_asymmetric.toml``;
* ``pair_field.png``: ``sigma22`` about two cracks just before they merge, LEFM and tension;
* ``pair_face_loads.png``: the two face-loaded pairs (``runs/pair_wedge.toml``,
  ``runs/pair_residual.toml``; docs/collinear_loads.md): each run's path of load against half-length,
  and after the merge the single crack's closed-form critical load under the same load (docs/loads.md
  (L2), (L4)), on which the run's arrests lie.

Run ``python3 docs/scripts/collinear_figures.py`` (about half a minute); it writes the five files.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

DOCS = Path(__file__).resolve().parents[1]
RUNS = DOCS.parent / "runs"
NU = 0.33
RESISTANCE = 0.004          # 2 (rho_Gc + gamma_s) of the example scenes, E nm
GAMMAS = (0.0, 0.01, 0.03, 0.1, 0.3, 1.0)


def _run(name: str):
    from propagate import simulate
    return simulate(str(RUNS / name))


def coalescence_loads(gammas=GAMMAS) -> list[tuple[float, float, float]]:
    """``(gamma0/(E a), coalescence load of the pair, initiation load of one crack)`` over ``E``, for
    the pair of runs/pair_coalescence.toml (``a = 1``, centres ``+-1.3``): the inner tips' critical
    load ``sqrt(R / g1)``."""
    from quasistatic.collinear import solve_collinear
    out = []
    for g0 in gammas:
        model = "lefm" if g0 == 0.0 else "constant"
        pair = solve_collinear(model, centres=[-1.3, 1.3], half_lengths=[1.0, 1.0], nu=NU, sigma=1.0, gamma0=g0)
        one = solve_collinear(model, centres=[0.0], half_lengths=[1.0], nu=NU, sigma=1.0, gamma0=g0)
        out.append((g0, math.sqrt(RESISTANCE / pair.tips[1].energy_release_rate),
                    math.sqrt(RESISTANCE / one.tips[1].energy_release_rate)))
    return out


def coalescence(path: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.2))
    for name, colour, label in (("pair_coalescence.toml", "C0", "gamma0 = 0.1 E nm"),
                                ("pair_coalescence_lefm.toml", "C3", "LEFM")):
        h = _run(name)
        s = h.steps
        for t, style in ((0, "--"), (1, "-"), (2, "-"), (3, "--")):
            y = np.where(s["tip_active"][:, t] == 1, s["tip_position"][:, t], np.nan)
            ax.plot(s["load"], y, style, color=colour, lw=1.2, label=label if t == 1 else None)
        ev = h.first_event("coalescence")
        ax.plot([ev.load], [0.0], "o", color=colour, ms=5)
    ax.set_xlabel("far-field load sigma / E")
    ax.set_ylabel("tip position X1 / nm (inner solid, outer dashed)")
    ax.set_title("two nanocracks: the tips along the run (dot: coalescence)", fontsize=9)
    ax.legend(fontsize=8)
    rows = np.array(coalescence_loads())
    bx.semilogx(rows[1:, 0], rows[1:, 1], "o-", label="the pair coalesces")
    bx.semilogx(rows[1:, 0], rows[1:, 2], "s--", label="one crack initiates")
    bx.axhline(rows[0, 1], color="C0", lw=0.8, ls=":", label=f"LEFM pair {rows[0, 1]:.4f}")
    bx.axhline(rows[0, 2], color="C1", lw=0.8, ls=":", label=f"LEFM one crack {rows[0, 2]:.4f}")
    bx.set_xlabel("gamma0 / (E a)")
    bx.set_ylabel("load / E")
    bx.set_title("surface tension delays coalescence (a = 1, ligament 0.6 a)", fontsize=9)
    bx.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def row_curves(halves) -> dict:
    """Critical loads over ``E`` of the row (period 4) and of one crack against the half-length:
    LEFM closed forms and the constant model at ``gamma0 = 0.1`` (solved)."""
    from quasistatic.collinear import solve_collinear
    w = 4.0
    out = {"row LEFM (Q8)": [], "one crack LEFM": [], "row, gamma0 = 0.1": [], "one crack, gamma0 = 0.1": []}
    for a in halves:
        out["row LEFM (Q8)"].append(math.sqrt(RESISTANCE / ((1 - NU**2) * w * math.tan(math.pi * a / w))))
        out["one crack LEFM"].append(math.sqrt(RESISTANCE / ((1 - NU**2) * math.pi * a)))
        for key, period in (("row, gamma0 = 0.1", w), ("one crack, gamma0 = 0.1", None)):
            sol = solve_collinear("constant", centres=[0.0], half_lengths=[a], period=period, nu=NU, sigma=1.0,
                                  gamma0=0.1)
            out[key].append(math.sqrt(RESISTANCE / sol.tips[1].energy_release_rate))
    return out


def row_strip(path: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    halves = np.linspace(0.5, 1.9, 15)
    curves = row_curves(halves)
    h = _run("row_strip.toml")
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    for (label, ys), style in zip(curves.items(), (":", ":", "-", "-"), strict=True):
        ax.plot(halves, ys, style, label=label)
    s = h.steps
    ax.plot(s["half_length"], s["load"], "k.", ms=2, label="runs/row_strip.toml: (a, load)")
    sep = h.first_event("separation")
    ax.axvline(2.0, color="0.6", lw=0.8, ls="--")
    ax.annotate(sep.kind if sep else "", (2.0, 0.9), xycoords=("data", "axes fraction"), fontsize=7, rotation=90,
                ha="right")
    ax.set_xlabel("half-length a / nm (period W = 4 nm)")
    ax.set_ylabel("critical load / E")
    ax.set_title("a periodic row against one crack: the strip's width correction", fontsize=9)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def asymmetric_pair(path: Path) -> None:
    import shutil
    import tempfile

    from propagate.views.collinear_plots import plot_collinear
    h = _run("pair_asymmetric.toml")
    with tempfile.TemporaryDirectory() as tmp:
        made = [p for p in plot_collinear(h, tmp, "runs/pair_asymmetric.toml") if p.endswith("tip_release_rates.png")]
        shutil.copyfile(made[0], path)


def pair_field(path: Path) -> None:
    """``sigma22 / sigma`` about two cracks a tenth of their half-length apart (the geometry of
    runs/pair_coalescence.toml just before the merge), LEFM against tension ``gamma0/(E a) = 0.1``:
    :meth:`quasistatic.collinear_solution.CollinearSolution.field`, one colour scale (clipped at 4)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from quasistatic.collinear import solve_collinear
    gx, gy = np.meshgrid(np.linspace(-2.6, 2.6, 521), np.linspace(-0.9, 0.9, 181))
    fig, axes = plt.subplots(2, 1, figsize=(9, 6.4), sharex=True)
    for ax, (label, model, g0) in zip(axes, (("LEFM", "lefm", 0.0), ("gamma0 / (E a) = 0.1", "constant", 0.1)),
                                      strict=True):
        sol = solve_collinear(model, centres=[-1.05, 1.05], half_lengths=[1.0, 1.0], nu=NU, sigma=1.0, gamma0=g0)
        f = sol.field(gx, gy, estimate=False)
        image = ax.pcolormesh(gx, gy, np.clip(f.sigma[..., 1, 1], -1.0, 4.0), cmap="viridis", vmin=-1.0, vmax=4.0,
                              shading="auto")
        for k, c in enumerate(sol.cracks.cracks):
            xs = np.linspace(c.left, c.right, 200)
            u = 0.05 * sol.opening(k, xs)
            ax.fill_between(xs, -u, u, color="white")
        ax.set_aspect("equal")
        ax.set_ylabel("y / a")
        inner = sol.tips[1].energy_release_rate / sol.tips[0].energy_release_rate
        ax.set_title(f"{label}: sigma22 / sigma; inner tip's G / outer tip's = {inner:.3f}", fontsize=9)
    axes[-1].set_xlabel("x / a (ligament 0.1 a; openings drawn x0.05 / sigma)")
    fig.colorbar(image, ax=axes, shrink=0.8, label="sigma22 / sigma (clipped at 4)")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def merged_critical_load(name: str, half: np.ndarray) -> np.ndarray:
    """The critical load of the merged crack ``|x| < a`` of a face-loaded example (docs/loads.md): both
    wedges of ``runs/pair_wedge.toml`` are one ``Wedge(position = 1.3)`` of factor ``2F`` (L2), the
    residual field of ``runs/pair_residual.toml`` its ``Profile`` (L4); ``F_c = sqrt(R E/(1 - nu^2)) / k``
    with ``k = K/F``, ``E = 1``."""
    from quasistatic.loads import Profile, Wedge
    if name == "pair_wedge.toml":
        k = np.array([2.0 * Wedge(position=1.3).k1(a) * math.sqrt(a) for a in half])
    else:
        table = Profile(x=(0.0, 2.6, 3.2, 10.0), p=(1.0, 1.0, -3.0, -3.0))
        k = np.array([table.k1(a) * math.sqrt(a) for a in half])
    with np.errstate(divide="ignore"):
        return np.where(k > 0.0, math.sqrt(RESISTANCE / (1.0 - NU * NU)) / k, np.inf)


def pair_face_loads(path: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for ax, (name, title) in zip(axes, (("pair_wedge.toml", "two wedged cracks (F at each centre)"),
                                        ("pair_residual.toml", "a pair in a residual field (compressive beyond 3.2 nm)")),
                                 strict=True):
        h = _run(name)
        half, load = np.asarray(h.steps["half_length"]), np.asarray(h.steps["load"])
        ax.plot(half, load, color="0.3", lw=1.2, label="the run: load against the largest half-length")
        merged = int(h.first_event("coalescence").step)
        a = np.linspace(half[merged + 1], half.max(), 200)        # the rows after the merge
        ax.plot(a, merged_critical_load(name, a), "C1--", label="merged crack, closed form (L2)/(L4)")
        for e in h.events:
            if e.kind in ("initiation", "coalescence"):
                ax.plot(e.half_length, e.load, "o", color="C0" if e.kind == "initiation" else "C3", ms=5)
                ax.annotate(e.kind, (e.half_length, e.load), textcoords="offset points",
                            xytext=(5, -12) if e.kind == "initiation" else (5, 6), fontsize=8)
        ax.set_ylim(0.0, 1.3 * load.max())
        ax.set_xlabel("largest half-length [nm]")
        ax.set_ylabel("load factor [E nm] (wedge) or [E] (profile)")
        ax.set_title(title, fontsize=9)
        ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


FIGURES = {"coalescence.png": coalescence, "row_strip.png": row_strip, "asymmetric_pair.png": asymmetric_pair,
           "pair_field.png": pair_field, "pair_face_loads.png": pair_face_loads}


def figure(path: Path) -> None:
    FIGURES[Path(path).name](Path(path))


if __name__ == "__main__":
    for name in sys.argv[1:] or FIGURES:
        FIGURES[name](DOCS / name)
        print(f"wrote docs/{name}")
