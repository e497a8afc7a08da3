"""Figures of a history for papers (matplotlib, Agg backend; PNG).

* ``profiles.png`` — opening ``u2`` and ``gamma1 u2,11`` along the face at selected
  steps, in the manner of Figures 3.4-3.6 (abscissa ``X1 / a``);
* ``half_length.png`` — half-length against load;
* ``tip_stress.png`` — tip stress (6.5) against load;
* ``dissipation.png`` — running dissipation against half-length;
* dynamic runs also: ``time.png`` — half-length, ``v / c_R`` and load against time, and
  ``energy.png`` — the energy budget (D13) against time (docs/dynamics.md).
"""

from __future__ import annotations

import os

import numpy as np


def _pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def selected_steps(history, count: int = 6) -> np.ndarray:
    """``count`` steps spread over the run (first and last included)."""
    n = len(history)
    return np.unique(np.linspace(0, n - 1, min(count, n)).astype(int)) if n else np.zeros(0, int)


def plot_history(history, out_dir: str, gamma1: float = 0.0, title: str = "") -> list[str]:
    """Write the four PNGs to ``out_dir``; return their paths."""
    plt = _pyplot()
    os.makedirs(out_dir, exist_ok=True)
    s, p = history.steps, history.profiles
    paths = []

    fig, (ax0, ax1) = plt.subplots(2, 1, figsize=(7, 7), sharex=True)
    for i in selected_steps(history):
        label = f"step {int(s['step'][i])}: load {s['load'][i]:.4g}, a {s['half_length'][i]:.4g}"
        ax0.plot(p["x"], p["opening"][i], label=label)
        ax1.plot(p["x"], gamma1 * p["curvature"][i])
    ax0.set_ylabel("opening u2")
    ax1.set_ylabel("gamma1 u2,11 (face stress scale)")
    ax1.set_xlabel("X1 / a (reference configuration)")
    ax0.legend(fontsize=7)
    ax0.set_title(title or "crack opening profiles")
    paths.append(_save(fig, out_dir, "profiles.png"))

    for name, (x, y, xl, yl) in {
        "half_length.png": (s["load"], s["half_length"], "far-field load", "half-length a"),
        "tip_stress.png": (s["load"], s["tip_stress"], "far-field load", "tip stress sigma22(tip) (6.5)"),
        "dissipation.png": (s["half_length"], s["dissipation_total"], "half-length a",
                            "dissipation, running total per tip"),
    }.items():
        fig, ax = plt.subplots(figsize=(6, 4))
        ax.plot(x, y, ".-", ms=3)
        for ev in history.events:
            if ev.kind in ("initiation", "unstable_growth", "arrest"):
                xv = ev.load if "load" in xl else ev.half_length
                ax.axvline(xv, color="0.6", lw=0.8, ls="--")
                ax.annotate(ev.kind, (xv, ax.get_ylim()[1]), fontsize=7, rotation=90, va="top")
        ax.set_xlabel(xl)
        ax.set_ylabel(yl)
        ax.set_title(title)
        paths.append(_save(fig, out_dir, name))
    if "time" in s:
        paths += _plot_dynamic(plt, history, out_dir, title)
    return paths


def _plot_dynamic(plt, history, out_dir: str, title: str) -> list[str]:
    s = history.steps
    t = s["time"]
    unit = history.summary().get("time_unit") or "scene time unit"
    fig, axes = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
    for ax, (k, label) in zip(axes, (("half_length", "half-length a"), ("speed_ratio", "v / c_R"),
                                     ("load", "far-field load")), strict=True):
        ax.plot(t, s[k], ".-", ms=2)
        ax.set_ylabel(label)
        for ev in history.events:
            if ev.kind in ("initiation", "restart", "arrest", "fast_crack", "max_half_length"):
                ax.axvline(ev.time, color="0.6", lw=0.8, ls="--")
    for ev in history.events:
        if ev.kind in ("initiation", "restart", "arrest", "fast_crack", "max_half_length"):
            axes[0].annotate(ev.kind, (ev.time, axes[0].get_ylim()[1]), fontsize=7, rotation=90, va="top")
    axes[-1].set_xlabel(f"time ({unit})")
    axes[0].set_title(title or "crack length, speed and load")
    paths = [_save(fig, out_dir, "time.png")]
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for k in ("work", "stored", "surface_energy", "kinetic_energy", "kinetic_surface", "radiated", "dissipated"):
        if np.any(np.isfinite(s[k])) and np.any(s[k] != 0):
            ax.plot(t, s[k], label=k)
    ax.plot(t, s["budget_residual"], "k:", label="budget residual (D13)")
    ax.set_xlabel(f"time ({unit})")
    ax.set_ylabel("energy per thickness (body)")
    ax.legend(fontsize=7)
    ax.set_title(title or "energy budget")
    paths.append(_save(fig, out_dir, "energy.png"))
    return paths


def _save(fig, out_dir: str, name: str) -> str:
    path = os.path.join(out_dir, name)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    import matplotlib.pyplot as plt
    plt.close(fig)
    return path


def plot_sweep(results: dict, out_dir: str, output: str, x: str, y: str) -> list[str]:
    """Heat maps of ``output`` over the swept parameters ``x`` and ``y`` (log axes for log ranges);
    one PNG per value combination of the other swept parameters."""
    plt = _pyplot()
    from matplotlib.colors import Normalize
    os.makedirs(out_dir, exist_ok=True)
    inputs, outputs = results["inputs"], results["outputs"]
    val = np.asarray(outputs[output], dtype=float)
    if output == "condition_number":
        val = np.log10(val)
    others = [k for k in inputs if k not in (x, y)]
    combos = sorted({tuple(inputs[k][i] for k in others) for i in range(val.size)}, key=str)
    paths = []
    for combo in combos:
        mask = np.ones(val.size, bool)
        for k, v in zip(others, combo):
            mask &= inputs[k] == v
        xs, ys = np.unique(inputs[x][mask]), np.unique(inputs[y][mask])
        grid = np.full((ys.size, xs.size), np.nan)
        ix = np.searchsorted(xs, inputs[x][mask])
        iy = np.searchsorted(ys, inputs[y][mask])
        grid[iy, ix] = val[mask]
        fig, ax = plt.subplots(figsize=(6, 5))
        finite = grid[np.isfinite(grid)]
        norm = Normalize(*(np.percentile(finite, [1, 99]) if finite.size else (0, 1)))
        m = ax.pcolormesh(xs, ys, grid, shading="nearest", norm=norm, cmap="viridis")
        label = ("log10 " if output == "condition_number" else "") + output
        fig.colorbar(m, ax=ax, label=label)
        for axis, vals, setter in ((x, xs, ax.set_xscale), (y, ys, ax.set_yscale)):
            if vals.size > 2 and np.all(vals > 0) and np.allclose(np.diff(np.log(vals)), np.log(vals[1] / vals[0])):
                setter("log")
        ax.set_xlabel(x)
        ax.set_ylabel(y)
        tag = ", ".join(f"{k} = {v}" for k, v in zip(others, combo))
        ax.set_title(f"{label}" + (f" ({tag})" if tag else ""))
        name = "_".join([output] + [f"{k}-{v}" for k, v in zip(others, combo)]) + ".png"
        paths.append(_save(fig, out_dir, name.replace("/", "-")))
    return paths


def plot_singular_set(path: str, nu: float = 0.33, gamma1_range=(0.05, 10.0), gamma0_max: float = 10.0,
                      count: int = 80, terms: int = 256) -> dict:
    """The singular curves of Theorem 2 (printed formulation) in the ``(gamma0, gamma1)`` plane.

    For ``count`` log-spaced ``gamma1`` the singular ``gamma0`` of
    :func:`quasistatic.singular_points` below ``gamma0_max`` are drawn as points; the
    first five branches are joined.  Returns ``{gamma1: singular gamma0 array}``.
    """
    import warnings

    from quasistatic import singular_points
    plt = _pyplot()
    g1s = np.geomspace(*gamma1_range, count)
    found, incomplete = {}, []
    for g1 in g1s:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", RuntimeWarning)
            found[float(g1)] = singular_points(float(g1), nu, (0.0, gamma0_max), terms=terms)
        if caught:
            incomplete.append(float(g1))
    fig, ax = plt.subplots(figsize=(6, 5))
    allx = [x for v in found.values() for x in v]
    ally = [g1 for g1, v in found.items() for _ in v]
    ax.plot(allx, ally, ".", ms=3, color="C3", label="singular (gamma0, gamma1)")
    if incomplete:
        right = [float(found[g][-1]) if found[g].size else gamma0_max for g in incomplete]
        ax.plot(right, incomplete, "|", ms=6, color="0.5",
                label=f"search incomplete beyond (terms = {terms})")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("gamma0 / (E a)")
    ax.set_ylabel("gamma1 / (E a^2)")
    ax.set_title(f"singular set of Theorem 2, printed formulation, nu = {nu:g}")
    ax.legend(fontsize=7)
    _save(fig, os.path.dirname(path) or ".", os.path.basename(path))
    return found
