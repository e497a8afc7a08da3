"""Figures of a run with several cracks (issue 27): every crack's profile, and each tip's position,
``G`` and critical load along the run, with the coalescences marked."""

from __future__ import annotations

import numpy as np

from .figure_parts import _label, _pyplot, _save, _units, plain, selected_steps

#: the figures of a run with several cracks
COLLINEAR_FIGURES = ("profiles.png", "tip_positions.png", "tip_release_rates.png", "tip_critical_loads.png",
                     "dissipation.png")


def _tip_names(history) -> list[str]:
    n = history.steps["tip_position"].shape[1]
    return [f"crack {i // 2} {'left' if i % 2 == 0 else 'right'}" for i in range(n)]


def _mark(ax, history, kinds=("initiation", "coalescence", "separation", "arrest")) -> None:
    for ev in history.events:
        if ev.kind in kinds:
            ax.axvline(ev.step, color="0.6", lw=0.8, ls=":" if ev.kind == "arrest" else "--")
            ax.annotate(ev.kind, (ev.step, 1.0), xycoords=("data", "axes fraction"), fontsize=6, rotation=90,
                        va="top", ha="right", color="0.4")


def plot_collinear(history, out_dir: str | None, title: str = "") -> list:
    """Write the figures of a run with several cracks to ``out_dir`` (None: return them open)."""
    from ..scene import parse_scene
    plt = _pyplot()
    s, p = history.steps, history.profiles
    scene = parse_scene(history.scene_text)
    units = _units(history)
    title = plain(title)
    steps = s["step"]
    names = _tip_names(history)
    paths = []

    fig, ax = plt.subplots(figsize=(8, 4))
    for j, i in enumerate(selected_steps(history)):
        x, u = p["crack_x1"][i], p["crack_opening"][i]
        for c in range(x.shape[0]):
            if np.all(np.isnan(x[c])):
                continue
            ax.plot(x[c], u[c], color=f"C{j}", label=f"step {int(steps[i])}: load {s['load'][i]:.4g}" if c == 0 else None)
    ax.set_xlabel(_label("X1 (reference configuration)", "length", units))
    ax.set_ylabel(_label("opening u2", "length", units))
    ax.legend(fontsize=7)
    ax.set_title(title or "crack opening profiles of every crack (steps at the events)")
    paths.append(_save(fig, out_dir, "profiles.png"))

    resistance = 2.0 * scene.gamma_s if scene.criterion == "griffith" else 2.0 * scene.resistance
    panels = {
        "tip_positions.png": ("tip_position", ("tip position X1", "length"), None),
        "tip_release_rates.png": ("tip_release_rate", ("G of each tip", "energy/area"), resistance),
        "tip_critical_loads.png": ("tip_critical_load", ("critical far-field load of each tip", "stress"), None),
    }
    for name, (column, (yl, yk), line) in panels.items():
        fig, ax = plt.subplots(figsize=(7, 4))
        values = s[column]
        for t in range(values.shape[1]):
            y = np.where(s["tip_active"][:, t] == 1, values[:, t], np.nan)
            if np.any(np.isfinite(y)):
                ax.plot(steps, y, ".-", ms=2, label=names[t])
        if name == "tip_critical_loads.png":
            ax.plot(steps, s["load"], "k-", lw=1, label="the run's load")
        if line is not None:
            ax.axhline(line, color="C3", lw=1, label="resistance")
        _mark(ax, history)
        ax.set_xlabel("step")
        ax.set_ylabel(_label(yl, yk, units))
        ax.legend(fontsize=7)
        ax.set_title(title)
        paths.append(_save(fig, out_dir, name))

    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(steps, s["dissipation_total"], ".-", ms=2)
    _mark(ax, history)
    ax.set_xlabel("step")
    ax.set_ylabel(_label("dissipation (5.10), running total over the tips", "energy/thickness", units))
    ax.set_title(title)
    paths.append(_save(fig, out_dir, "dissipation.png"))
    return paths
