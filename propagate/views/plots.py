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

import math
import os

import numpy as np

from .figure_parts import (
    EVENT_MARKS,
    _label,
    _pyplot,
    _save,
    _units,
    display_units,
    plain,
    selected_steps,
)

__all__ = ["EVENT_MARKS", "HISTORY_FIGURES", "PlotError", "display_units", "history_figures", "plain", "plot_history",
           "plot_sweep", "selected_steps"]


def _mark_events(ax, history, by: str, kinds=EVENT_MARKS) -> None:
    """Dashed lines at the growth events, against ``load``, ``half_length`` or ``time``, one per
    place with the kinds that happened there joined in one label, and labels of neighbouring
    places (within 3 % of the axis) staggered down the axis so that none prints over another."""
    places: dict[float, list[str]] = {}
    for ev in history.events:
        if ev.kind in kinds:
            xv = {"load": ev.load, "half_length": ev.half_length, "time": ev.time}[by]
            if np.isfinite(xv):
                places.setdefault(float(xv), [])
                if ev.kind not in places[float(xv)]:
                    places[float(xv)].append(ev.kind)
    if not places:
        return
    lo, hi = ax.get_xlim()
    span = (hi - lo) or 1.0
    top = ax.get_ylim()[1]
    last, level = -math.inf, 0
    for xv in sorted(places):
        level = level + 1 if (xv - last) < 0.03 * span else 0
        last = xv
        ax.axvline(xv, color="0.6", lw=0.8, ls="--")
        ax.annotate(" + ".join(places[xv]), (xv, top), xytext=(2, -4 - 60 * (level % 4)), textcoords="offset points",
                    fontsize=7, rotation=90, va="top", color="0.3")


def _flat(series: list, name: str) -> bool:
    """A figure with nothing to show (issue 30): every curve constant (the stress-intensity ratio
    is 0 for the constant model and 1 for LEFM under the far field), or, for ``half_length.png``,
    the abscissa constant (growth at one held load draws a vertical line)."""
    def constant(v):
        v = np.asarray(v, dtype=float)
        v = v[np.isfinite(v)]
        return v.size == 0 or np.ptp(v) <= 1e-12 * max(np.max(np.abs(v)), 1e-300)
    if name == "half_length.png":
        return all(constant(x) for x, _, _ in series)
    return name == "stress_intensity.png" and all(constant(y) for _, y, _ in series)


def _lefm_critical_load(scene, a: np.ndarray):
    """The reference R-curve (issue 30): the load at which LEFM's ``G = (1 - nu^2) (F k1)^2 a / E``
    (docs/loads.md (L1)-(L4)) meets the scene's resistance, at each half-length; None where there is
    no such closed form (LEFM itself, the tip-stress criterion, a body force).  The dynamic driver's
    static driving force meets the same resistance ``R = 2 (rho_Gc + gamma_s)`` (docs/dynamics.md),
    so its R-curve carries the same reference."""
    from quasistatic.loads import Remote
    if scene.model == "lefm" or scene.criterion == "ccts" or scene.body_force is not None:
        return None
    fl = scene.face_load or Remote()
    resistance = 2.0 * (scene.gamma_s if scene.criterion == "griffith" else scene.resistance)
    k1 = np.array([fl.k1(float(v)) for v in a])
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.sqrt(resistance * scene.E / ((1.0 - scene.nu**2) * k1 * k1 * a))


def plot_history(history, out_dir: str | None, gamma1: float = 0.0, title: str = "") -> list:
    """Write the figures of a run to ``out_dir`` and return their paths (``out_dir = None``: keep
    them open and return ``(name, figure)`` pairs, :func:`history_figures`): the profiles (at the
    events), the R-curve view (critical load against length with the run's path), half-length
    against load, and by criterion the driving force against the resistance (energy, griffith)
    or the tip stress against its threshold (ccts); the energy release rate and tip flux against
    length, the dissipation; dynamic runs add time.png and energy.png."""
    from ..scene import parse_scene
    if out_dir is not None:
        os.makedirs(out_dir, exist_ok=True)
    scene = parse_scene(history.scene_text)
    if scene.layout is not None:
        from .collinear_plots import plot_collinear
        return plot_collinear(history, out_dir, title)
    plt = _pyplot()
    s, p = history.steps, history.profiles
    units = _units(history)
    title = plain(title)
    paths = []

    # the second panel: what the faces' curvature does, in the model's own terms (issue 30: not a
    # flat zero); LEFM has no finite face curvature to draw
    if scene.model == "curvature":
        factor, what, kind = scene.gamma1, "gamma1 u2,11 (change of the face tension)", "energy/area"
    else:
        factor, what, kind = scene.gamma0, "gamma0 u2,11 (the faces' normal stress, -sigma22)", "stress"
    curv = scene.model != "lefm" and factor != 0.0
    fig, axes = plt.subplots(2 if curv else 1, 1, figsize=(7, 7 if curv else 4), sharex=True, squeeze=False)
    for i in selected_steps(history):
        label = f"step {int(s['step'][i])}: load {s['load'][i]:.4g}, a {s['half_length'][i]:.4g}"
        axes[0, 0].plot(p["face_x1"][i], p["opening"][i], label=label)      # dimensional, current faces
        if curv:
            k = p["curvature"][i]
            shown = np.where(np.isfinite(k), k, np.nan)                    # log-infinite at the tips (constant)
            axes[1, 0].plot(p["face_x1"][i], factor * shown)
    axes[0, 0].set_ylabel(_label("opening u2", "length", units))
    if curv:
        axes[1, 0].set_ylabel(_label(what, kind, units))
    axes[-1, 0].set_xlabel(_label("x1 = X1 + u1 (current configuration)", "length", units))
    axes[0, 0].legend(fontsize=7)
    axes[0, 0].set_title(title or "crack opening profiles (steps at the events)")
    paths.append(_save(fig, out_dir, "profiles.png"))

    fl = scene.face_load
    S = ("far-field load", "stress") if fl is None or fl.kind == "remote" else (
        (f"load factor: force per thickness ({fl.describe()})", "energy/area") if fl.factor_unit == "force"
        else (f"load factor ({fl.describe()})", "stress"))
    L = ("half-length a", "length")
    figures = {
        "r_curve.png": ([(s["half_length"], s["critical_load"], "critical load at this length"
                          + (" (the quasi-static path)" if scene.mode == "dynamic" else "")),
                         (s["half_length"], s["load"], "the run's path (load, a)")], L, S),
        "half_length.png": ([(s["load"], s["half_length"], "")], S, L),
        "dissipation.png": ([(s["half_length"], s["dissipation_total"], "dissipated (5.10), running total per tip"
                              if "radiated" in s else "")]
                            + ([(s["half_length"], 0.5 * s["radiated"], "radiated into the bulk (D13), per tip")]
                               if "radiated" in s and np.any(s["radiated"] != 0) else []), L,
                            ("dissipation, running total per tip", "energy/thickness")),
        "release_rate.png": ([(s["half_length"], s["energy_release_rate"], "G (compliance, per tip)"),
                              (s["half_length"], s["tip_energy_flux"],
                               "energy flux into the tip" if scene.model in ("lefm", "constant") else
                               "bulk flux into the tip (E8): not the released energy, which the faces store and carry")],
                             L, ("energy per area", "energy/area")),
        "stress_intensity.png": ([(s["half_length"], s.get("stress_intensity_ratio", np.full(len(history), np.nan)),
                                   "K / (sigma sqrt(pi a))")], L, ("stress intensity over Griffith's", "1")),
    }
    lefm = _lefm_critical_load(scene, s["half_length"])
    if lefm is not None:
        figures["r_curve.png"][0].append((s["half_length"], lefm, "LEFM, the same load and resistance (closed form)"))
    if scene.criterion == "ccts":
        # the stress the criterion compares is linear in the load: sigma_crit load / critical_load
        with np.errstate(divide="ignore", invalid="ignore"):
            compared = np.where(s["critical_load"] > 0, scene.sigma_crit * s["load"] / s["critical_load"], np.nan)
        what = ("mean sigma22 over the distance ahead" if scene.stress == "averaged"
                else ("|tip stress| (6.5)" if scene.reading == "absolute" else "tip stress (6.5)"))
        series = [(s["load"], compared, f"compared stress: {what}")]
        if scene.stress == "face":
            series.append((s["load"], s["tip_stress"], "tip stress sigma22(tip) (6.5), signed"))
        figures["tip_stress.png"] = (series, S, ("stress at the tip", "stress"))
    else:
        figures["driving_force.png"] = ([(s["half_length"], s["driving_force"], "driving force per tip")], L,
                                        ("driving force / resistance per tip", "energy/area"))
    for name, (series, (xl, xk), (yl, yk)) in figures.items():
        if _flat(series, name):
            continue
        fig, ax = plt.subplots(figsize=(6, 4))
        for x, y, lab in series:
            finite = np.isfinite(y)
            if np.any(finite):
                ax.plot(x[finite], y[finite], ".-", ms=3, label=lab or None)
        if name == "driving_force.png":
            griffith = scene.criterion == "griffith"
            resistance = 2 * scene.gamma_s if griffith else 2 * scene.resistance
            ax.axhline(resistance, color="C3", lw=1,
                       label="resistance 2 gamma_s" if griffith else "resistance 2 (rho_Gc + gamma_s)")
            if "speed_ratio" in s and scene.dynamics is not None and scene.dynamics.bulk_inertia == "freund":
                g = np.clip(1.0 - s["speed_ratio"], 0.0, None)
                ax.plot(s["half_length"], g * s["driving_force"], ".-", ms=3,
                        label="g(v) G, g = 1 - v/c_R: the dynamic driving force (Freund)")
        if name == "tip_stress.png":
            ax.axhline(scene.sigma_crit, color="C3", lw=1, label="threshold sigma_crit")
        _mark_events(ax, history, "load" if xk == "stress" else "half_length")
        ax.set_xlabel(_label(xl, xk, units))
        ax.set_ylabel(_label(yl, yk, units))
        if any(lab for _, _, lab in series) or name in ("driving_force.png", "tip_stress.png"):
            ax.legend(fontsize=7)
        ax.set_title(title)
        paths.append(_save(fig, out_dir, name))
    if "time" in s:
        paths += _plot_dynamic(plt, history, out_dir, title)
    return paths


def _freund_reference(history):
    """``(a, t)`` of Freund's closed form (docs/dynamics.md; Freund 1990) where it holds: LEFM with
    ``g = 1 - v/c_R``, a massless tip without surface mass or kinetic drag, and one held load::

        t(a) = t_i + [a - a_i + a_c ln((a - a_c)/(a_i - a_c))] / c_R,   a_c = R E / ((1 - nu^2) pi sigma^2),

    from the initiation ``(t_i, a_i)``; None otherwise."""
    from ..physics.waves import wave_speeds
    from ..scene import parse_scene
    scene = parse_scene(history.scene_text)
    d, s = scene.dynamics, history.steps
    if (d is None or scene.model != "lefm" or d.bulk_inertia != "freund" or d.kinetics != "rate-independent"
            or d.tip_mass or d.surface_density or not len(history)):
        return None
    grew = np.nonzero(s["moving"])[0]
    if not grew.size or np.ptp(s["load"][grew[0]:]) != 0.0:
        return None
    sigma = float(s["load"][grew[0]])
    resistance = 2.0 * (scene.gamma_s if scene.criterion == "griffith" else scene.resistance)
    a_c = resistance * scene.E / ((1.0 - scene.nu**2) * math.pi * sigma**2)
    c_r = wave_speeds(scene.E, scene.nu, d.density).c_R
    start = max(grew[0] - 1, 0)
    a_i, t_i = float(s["half_length"][start]), float(s["time"][start])
    a = np.linspace(a_i, float(s["half_length"][-1]), 200)
    if a_i <= a_c:
        return None
    return a, t_i + (a - a_i + a_c * np.log((a - a_c) / (a_i - a_c))) / c_r


def _plot_dynamic(plt, history, out_dir: str | None, title: str) -> list:
    s = history.steps
    t = s["time"]
    fig, axes = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
    units = _units(history)
    dynamic_marks = ("initiation", "restart", "arrest", "fast_crack", "max_half_length")
    for ax, (k, label, kind) in zip(axes, (("half_length", "half-length a", "length"), ("speed_ratio", "v / c_R", "1"),
                                           ("load", "far-field load", "stress")), strict=True):
        ax.plot(t, s[k], ".-", ms=2)
        ax.set_ylabel(_label(label, kind, units))
        for ev in history.events:
            if ev.kind in dynamic_marks:
                ax.axvline(ev.time, color="0.6", lw=0.8, ls="--")
    _mark_events(axes[0], history, "time", dynamic_marks)
    reference = _freund_reference(history)
    if reference is not None:
        axes[0].plot(reference[1], reference[0], "k--", lw=1, label="Freund's closed form t(a)")
        axes[0].legend(fontsize=7, loc="lower right")
    axes[-1].set_xlabel(_label("time", "time", units))
    axes[0].set_title(title or "crack length, speed and load")
    paths = [_save(fig, out_dir, "time.png")]
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for k in ("work", "stored", "surface_energy", "kinetic_energy", "kinetic_surface", "radiated", "dissipated"):
        if np.any(np.isfinite(s[k])) and np.any(s[k] != 0):
            ax.plot(t, s[k], label=k)
    ax.plot(t, s["budget_residual"], "k:", label="budget residual (D13)")
    ax.set_xlabel(_label("time", "time", units))
    ax.set_ylabel(_label("energy per thickness (body)", "energy/thickness", units))
    ax.legend(fontsize=7)
    ax.set_title(title or "energy budget")
    paths.append(_save(fig, out_dir, "energy.png"))
    return paths


def history_figures(history, gamma1: float = 0.0, title: str = "") -> dict:
    """The figures :func:`plot_history` draws, as open matplotlib figures by name (``"r_curve"``,
    ``"profiles"``, ...), for :meth:`propagate.Simulation.plot`: the same code path as the files."""
    return dict(plot_history(history, None, gamma1=gamma1, title=title))


#: axis names of the swept solve() parameters (they are the scaled ones, (2.7))
SCALED_NAMES = {"gamma0": "gamma0 / (E a)", "gamma1": "gamma1 / (E a^2)", "sigma": "sigma / E", "nu": "nu"}


class PlotError(ValueError):
    """A figure that cannot be drawn as asked; the message says why."""


#: every figure :func:`plot_history` may write (a run writes those its kind has)
HISTORY_FIGURES = ("profiles.png", "r_curve.png", "half_length.png", "dissipation.png", "release_rate.png",
                   "stress_intensity.png", "tip_stress.png", "driving_force.png", "time.png", "energy.png",
                   "tip_positions.png", "tip_release_rates.png", "tip_critical_loads.png")


def _combinations(results: dict, x: str, y: str) -> tuple[list, list]:
    """The swept parameters other than ``x`` and ``y``, and their value combinations (one figure each)."""
    inputs = results["inputs"]
    others = [k for k in inputs if k not in (x, y)]
    size = len(next(iter(inputs.values())))
    return others, sorted({tuple(inputs[k][i] for k in others) for i in range(size)}, key=str)


def sweep_figure_names(results: dict, output: str, x: str, y: str) -> list[str]:
    """The file names :func:`plot_sweep` writes: ``output``, then ``name-value`` of each other swept
    parameter (so a map of another output, or of another slice, replaces nothing)."""
    others, combos = _combinations(results, x, y)
    return [("_".join([output] + [f"{k}-{v}" for k, v in zip(others, combo, strict=True)]) + ".png").replace("/", "-")
            for combo in combos]


def auto_methods(results: dict) -> np.ndarray | None:
    """The static method at each point of a solve sweep, by the rule ``solve`` itself follows
    (:func:`quasistatic.solve.check_arguments`, which resolves ``auto`` from the parameters
    without solving); None where the file does not say (a growth sweep, no sweep text, or
    arguments that rule does not take)."""
    import tomllib

    from quasistatic.solve import check_arguments
    if results.get("kind", "solve") != "solve" or "sweep" not in results:
        return None
    base = tomllib.loads(results["sweep"]).get("base", {})
    inputs = results["inputs"]
    n = len(next(iter(inputs.values())))
    methods = []
    for i in range(n):
        kw = {**base, **{k: (v[i].item() if isinstance(v[i], np.generic) else v[i]) for k, v in inputs.items()}}
        model = kw.pop("model", None)
        try:
            methods.append(check_arguments(model, **kw)[1])
        except TypeError:
            return None
        except ValueError:
            methods.append("")                   # a point the sweep refused to start has no method
    return np.array(methods)


def _mark_method_switch(ax, xs, ys, methods) -> None:
    """Where ``auto`` changes method inside a map (issue 30): a dashed white line between the cells
    of different methods, and each method's name over its cells.  The cost and the conditioning
    jump there, which a map of either shows as an edge."""
    names = sorted(set(methods[methods != ""].ravel()))
    if len(names) < 2:
        return
    code = np.vectorize({m: k for k, m in enumerate(names)}.get, otypes=[float])(np.where(methods == "", names[0], methods))
    ax.contour(xs, ys, code, levels=np.arange(len(names) - 1) + 0.5, colors="w", linestyles="--", linewidths=1.2)
    for k, name in enumerate(names):
        iy, ix = np.nonzero(code == k)
        ax.text(xs[int(np.median(ix))], ys[int(np.median(iy))], name, color="w", ha="center", va="center",
                fontsize=9, fontweight="bold")


def plot_sweep(results: dict, out_dir: str, output: str, x: str, y: str) -> list[str]:
    """Heat maps of ``output`` over the swept parameters ``x`` and ``y`` (log axes for log
    ranges, with log tick labels); one PNG per value combination of the other swept parameters.
    Booleans get two discrete colours; the colour range is the data's, and where outliers make
    it clip to the 1st-99th percentile the colour bar says so.  Categorical (text) axes are
    refused: they go in the per-combination files instead."""
    plt = _pyplot()
    from matplotlib.colors import BoundaryNorm, ListedColormap, Normalize
    os.makedirs(out_dir, exist_ok=True)
    inputs, outputs = results["inputs"], results["outputs"]
    for axis in (x, y):
        if inputs[axis].dtype.kind not in "fiu":
            raise PlotError(f"--x/--y {axis!r} is categorical ({', '.join(map(str, np.unique(inputs[axis])))}): "
                            "put it in neither axis; one figure per value is written")
    val = np.asarray(outputs[output], dtype=float)
    boolean = output in ("admissible", "near_singular", "stopped_by_admissibility")
    if output == "condition_number":
        val = np.log10(val)
    kind = results.get("kind", "solve")
    names = SCALED_NAMES if kind == "solve" else {}
    others, combos = _combinations(results, x, y)
    methods = auto_methods(results)
    paths = []
    for combo, name in zip(combos, sweep_figure_names(results, output, x, y), strict=True):
        mask = np.ones(val.size, bool)
        for k, v in zip(others, combo, strict=True):
            mask &= inputs[k] == v
        xs, ys = np.unique(inputs[x][mask]), np.unique(inputs[y][mask])
        grid = np.full((ys.size, xs.size), np.nan)
        ix = np.searchsorted(xs, inputs[x][mask])
        iy = np.searchsorted(ys, inputs[y][mask])
        grid[iy, ix] = val[mask]
        fig, ax = plt.subplots(figsize=(6, 5))
        if methods is not None:
            chosen = np.full(grid.shape, "", dtype=object)
            chosen[iy, ix] = methods[mask]
        label = ("log10 " if output == "condition_number" else "") + output
        finite = grid[np.isfinite(grid)]
        if boolean:
            cmap = ListedColormap(["#d95f02", "#1b9e77"])
            m = ax.pcolormesh(xs, ys, grid, shading="nearest", cmap=cmap, norm=BoundaryNorm([-0.5, 0.5, 1.5], 2))
            bar = fig.colorbar(m, ax=ax, ticks=[0, 1], label=label)
            bar.ax.set_yticklabels(["false", "true"])
        else:
            lo, hi = (float(finite.min()), float(finite.max())) if finite.size else (0.0, 1.0)
            p1, p99 = np.percentile(finite, [1, 99]) if finite.size else (lo, hi)
            clipped = finite.size and (hi - lo) > 10 * max(p99 - p1, 1e-300)
            norm = Normalize(p1, p99) if clipped else Normalize(lo, hi)
            m = ax.pcolormesh(xs, ys, grid, shading="nearest", norm=norm, cmap="viridis")
            # the clipping note on lines of its own: one long label ran off the figure (issue 30)
            fig.colorbar(m, ax=ax, extend="both" if clipped else "neither",
                         label=label + (f"\n(colours clipped to the 1st-99th percentile;\nrange {lo:.3g} to "
                                        f"{hi:.3g})" if clipped else ""))
        for axis, vals, setter in ((x, xs, ax.set_xscale), (y, ys, ax.set_yscale)):
            if vals.size > 2 and np.all(vals > 0) and np.allclose(np.diff(np.log(vals)), np.log(vals[1] / vals[0])):
                setter("log")
        if methods is not None:
            _mark_method_switch(ax, xs, ys, chosen)
        ax.set_xlabel(names.get(x, x))
        ax.set_ylabel(names.get(y, y))
        tag = ", ".join(f"{k} = {v}" for k, v in zip(others, combo, strict=True))
        ax.set_title(plain(f"{label}" + (f" ({tag})" if tag else "")))
        paths.append(_save(fig, out_dir, name))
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


def _exponential_body(nu: float, strength: float, width: float):
    """The scaled body force of an exponential potential of range ``width`` (units of ``a``) whose
    Winkler stiffness (P13) ``4 pi n^2 eps l^2`` is ``strength`` (units of ``E / a``)."""
    from quasistatic.models.bodyforce import from_potential
    from quasistatic.potentials import make_potential
    eps = strength / (4.0 * np.pi * width**2)
    return from_potential(make_potential({"kind": "exponential", "epsilon": eps, "length": width,
                                          "density": 1.0}), nu, 1.0, 1.0)


def plot_conjectures(path1: str, path2: str, nu: float = 0.3, sigma: float = 0.01) -> dict:
    """Conjectures 1 and 2 of Section 3.5 measured with exponential potentials.

    ``path1``: the stress-intensity ratio ``K_I / (sigma sqrt(pi a))`` of (3.108) with
    ``gamma~ = 0`` against the potential's strength (its Winkler stiffness over ``zeta1``) for
    several ranges; a nonzero ratio is a persisting square-root singularity.  ``path2``: the
    curvature model (3.110) with and without the body force: ``phi'`` (bounded, finite at the
    tip) and ``|phi''|`` against ``1 - x`` (the ``(1-x)^(-1/2)`` term stays).  Returns the data.
    """
    from quasistatic import solve
    plt = _pyplot()
    zeta1 = 1.0 / (2.0 * (1.0 - nu * nu))
    strengths = np.array([0.01, 0.03, 0.1, 0.3]) * zeta1
    widths = (0.01, 0.03, 0.1)
    data = {"strength_over_zeta1": strengths / zeta1, "ratio": {}, "error": {}}
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for w in widths:
        sols = [solve("lefm", nu=nu, sigma=sigma, tol=1e-8, body_force=_exponential_body(nu, m, w))
                for m in strengths]
        data["ratio"][w] = np.array([s.stress_intensity_ratio for s in sols])
        data["error"][w] = np.array([s.error_estimate for s in sols])
        ax.plot(strengths / zeta1, data["ratio"][w], "o-", label=f"range l = {w:g} a")
    ax.axhline(1.0, color="0.6", lw=0.8)
    ax.set_xscale("log")
    ax.set_xlabel("potential strength: Winkler stiffness 4 pi n^2 eps l^2 / zeta1")
    ax.set_ylabel("K_I / (sigma sqrt(pi a))")
    ax.set_title("Conjecture 1: gamma~ = 0, the square-root term persists")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path1, dpi=120)
    plt.close(fig)

    kw = {"nu": nu, "sigma": sigma, "gamma0": 0.1, "gamma1": 0.01, "tol": 1e-8}
    x = np.concatenate([np.linspace(0.9, 0.99, 100), 1.0 - np.geomspace(1e-2, 1e-6, 60)])
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4.2))
    data["tip_curvature"] = {}
    for m in (0.0, 0.1 * zeta1, 0.3 * zeta1):
        body = _exponential_body(nu, m, 0.03) if m else None
        sol = solve("curvature", body_force=body, **kw)
        label = "no body force" if not m else f"stiffness {m / zeta1:g} zeta1, l = 0.03 a"
        data["tip_curvature"][float(m / zeta1)] = (sol.tip_curvature, sol.error_estimate)
        a1.plot(x, sol.curvature(x), label=label)
        r = 1.0 - x[x < 1.0]
        a2.loglog(r, np.abs(sol.representation.shear(x[x < 1.0])), label=label)
    r = np.geomspace(1e-6, 1e-2, 5)
    a2.loglog(r, 0.3 * r**-0.5, "k--", lw=0.8, label="(1 - x)^(-1/2)")
    a1.set_xlabel("x (near the tip)")
    a1.set_ylabel("phi' = u2,11 (bounded)")
    a2.set_xlabel("1 - x")
    a2.set_ylabel("|phi''|")
    a1.set_title("Conjecture 2: phi, phi' bounded with the body force")
    a2.set_title("phi'' keeps its square-root term")
    a1.legend(fontsize=8)
    a2.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path2, dpi=120)
    plt.close(fig)
    return data


def _comparison_scene(surface: dict):
    from ..scene import Scene
    return Scene.from_dict({
        "name": "comparison", "material": {"E": 1.0, "nu": 0.33}, "surface": surface,
        "crack": {"a0": 1.0, "da": 0.01}, "load": {"start": 0.0, "stop": 0.06, "steps": 61},
        "criterion": {"kind": "energy", "rho_Gc": 0.0015, "gamma_s": 0.0005},
        "stop": {"max_half_length": 1.5}, "numerics": {"tol": 1e-8} if surface["model"] != "lefm" else {},
        "output": {"profile_points": 201}})


def model_comparison(sigma: float = 0.02) -> list[dict]:
    """LEFM, the dissertation's curvature tension (both shear signs) and Steigmann-Ogden (with
    its Gurtin-Murdoch case) on one crack (``runs/nano_energy.toml``'s ``a0``, ``nu``, residual
    tension ``gamma0 = 0.1`` and resistance): tip fields at ``sigma`` and the critical load of the
    energy criterion, each from the growth loop's own static solutions and criteria."""
    import warnings

    from quasistatic import SolutionWarning

    from ..physics.criteria import make_criterion
    from ..physics.tipstates import StaticTips
    cases = [("LEFM", {"model": "lefm"}),
             ("curvature, consistent", {"model": "curvature", "gamma0": 0.1, "gamma1": 1.0}),
             ("curvature, printed", {"model": "curvature", "formulation": "printed", "gamma0": 0.1, "gamma1": 1.0}),
             ("Gurtin-Murdoch", {"model": "steigmann-ogden", "gamma0": 0.1, "stretching": 0.1}),
             ("Steigmann-Ogden", {"model": "steigmann-ogden", "gamma0": 0.1, "stretching": 0.1, "bending": 0.01})]
    rows = []
    for label, surface in cases:
        scene = _comparison_scene(surface)
        static = StaticTips(scene)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", SolutionWarning)
            sol = static.solve_unit(1.0)
            ts, prof = static.state(1.0)
        crit = make_criterion(scene)
        rows.append({"label": label, "x": static.x, "u2": sigma * prof["u2"], "tip_slope": sigma * sol.tip_slope,
                     "tip_curvature": sigma * sol.tip_curvature if sol.model != "lefm" else math.inf,
                     "tip_stress": sigma * sol.tip_stress, "K": sigma * sol.stress_intensity,
                     "driving_force": crit.driving_force(ts, sigma), "critical_load": crit.critical_load(ts),
                     "stores_energy": scene.uses_release_rate, "admissible": ts.admissible})
    return rows


def plot_model_comparison(path: str, sigma: float = 0.02) -> list[dict]:
    """Opening profiles of :func:`model_comparison` at ``sigma`` (whole crack and near the tip)."""
    plt = _pyplot()
    rows = model_comparison(sigma)
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4.2))
    for r in rows:
        style = "--" if not r["admissible"] else "-"
        a1.plot(r["x"], r["u2"], style, label=r["label"] + ("" if r["admissible"] else " (interpenetrates)"))
        near = r["x"] > 0.9
        a2.plot(1.0 - r["x"][near], r["u2"][near], style, label=r["label"])
    a1.set_xlabel("X1 / a")
    a1.set_ylabel("u2 / a")
    a1.set_title(f"opening, sigma = {sigma:g} E")
    a2.set_xscale("log")
    a2.set_yscale("log")
    a2.set_xlabel("1 - X1 / a (distance to the tip)")
    a2.set_ylabel("u2 / a")
    a2.set_title("near the tip")
    a1.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return rows
