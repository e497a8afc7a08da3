"""The columns both loops of several cracks write (issue 27; propagate/files/history.py): each tip
slot's and each crack slot's quantities at one configuration, and every crack's profile."""

from __future__ import annotations

import math
import re

import numpy as np

#: the per-tip quantities a configuration gives (NaN for the slots of merged-away tips)
TIP_VALUES = ("tip_release_rate", "tip_error", "tip_critical_load", "tip_gap", "tip_speed")


def slot_columns(state, cracks, pos: np.ndarray, g: np.ndarray, critical: np.ndarray, speeds: np.ndarray,
                 volumes: np.ndarray, count: int) -> dict:
    """The per-tip ``(tip)`` and per-crack ``(crack)`` columns of one row, and the run's columns that
    follow from them (``half_length``, ``critical_load``, the largest ``G``, ``cracks``).  ``cracks`` are
    pairs of tip slots, ``pos`` every slot's position; ``g``, ``critical``, ``speeds`` per active tip and
    ``volumes`` per active crack, in the order of ``cracks``."""
    n = 2 * count
    slots = [s for pair in cracks for s in pair]
    out = {k: np.full(n, np.nan) for k in TIP_VALUES}
    active = np.zeros(n, dtype=np.int8)
    for i, s in enumerate(slots):
        out["tip_release_rate"][s], out["tip_error"][s] = g[i], state.g_error[i]
        out["tip_critical_load"][s], out["tip_gap"][s], out["tip_speed"][s] = critical[i], state.gaps[i], speeds[i]
        active[s] = 1
    centre, half, volume = np.full(count, np.nan), np.full(count, np.nan), np.full(count, np.nan)
    crack_active = np.zeros(count, dtype=np.int8)
    for i, (lo, hi) in enumerate(cracks):
        c = lo // 2
        centre[c], half[c] = 0.5 * (pos[lo] + pos[hi]), 0.5 * (pos[hi] - pos[lo])
        volume[c], crack_active[c] = volumes[i], 1
    finite = critical[np.isfinite(critical)]
    largest = float(g.max())
    out.update({
        "half_length": float(np.nanmax(half)), "critical_load": float(finite.min()) if finite.size else math.inf,
        "driving_force": largest, "energy_release_rate": largest, "tip_energy_flux": largest, "cracks": len(cracks),
        "relative_error_estimate": float(state.g_error.max()), "condition_number": state.condition_number,
        "resolution": state.resolution, "tip_position": np.where(active == 1, pos, np.nan), "tip_active": active,
        "crack_centre": centre, "crack_half_length": half, "crack_volume": volume, "crack_active": crack_active,
    })
    return out


def profiles(state, ends: list, cracks, x: np.ndarray, count: int, load: float, E: float) -> dict:
    """Every crack's opening at the reference points ``x`` (``[-1, 1]`` over each crack) and their
    positions ``X1``, on the crack slots (NaN for merged-away slots)."""
    opening, x1 = np.full((count, x.size), np.nan), np.full((count, x.size), np.nan)
    for i, (lo, hi) in enumerate(ends):
        c = cracks[i][0] // 2
        x1[c] = 0.5 * (lo + hi) + 0.5 * (hi - lo) * x
        opening[c] = 0.0 if state.is_unloaded(load) else state.opening(i, x1[c], load, E)
    return {"crack_opening": opening, "crack_x1": x1}


def tip_name(cracks, i: int) -> str:
    """Active tip ``i`` (crack by crack, left then right) of the cracks ``cracks`` (pairs of tip slots),
    named by its crack's slot: ``crack 1 left tip``."""
    k, side = divmod(i, 2)
    return f"crack {cracks[k][0] // 2} {'left' if side == 0 else 'right'} tip"


def strain_message(strains: np.ndarray, cracks, kink_points, limit: float) -> str:
    """The ``large_strain`` event's message of both loops: the largest of ``strains`` (each tip's
    ``|u2,1|``, then each point force's kink at ``kink_points``, as ``CollinearState.strains``
    orders them), named."""
    i = int(np.argmax(strains))
    tips = 2 * len(cracks)
    what = (f"tip strain {strains[i]:.3g} at {tip_name(cracks, i)}" if i < tips else
            f"face slope {strains[i]:.3g} at the wedge force at x = {kink_points[i - tips]:g} (the faces' kink, "
            "docs/loads_constant.md (C1))")
    return (f"{what} exceeds stop.large_strain = {limit:g}: outside the small-strain theory the static solution "
            "rests on")


def slot_named(note: str, cracks) -> str:
    """A solve's note with its cracks named by slot: the solver numbers the cracks of the
    configuration it was given (``crack 0`` is the leftmost one now), the history by the slot each
    has kept from the initial layout (the same naming as :func:`tip_name`)."""
    return re.sub(r"\bcrack (\d+)\b(?!\.\d)",
                  lambda m: f"crack {cracks[int(m.group(1))][0] // 2}" if int(m.group(1)) < len(cracks)
                  else m.group(0), note)


def problems(state, tol: float | None, cracks=None) -> tuple[list, bool]:
    """``([(kind, message), ...], nan)``: the admissibility problems of a configuration's state, for
    both loops: what its solve noted (near-singular, interpenetration, tol not met; its cracks named
    by slot where the slot pairs ``cracks`` are given), a NaN in a tip's ``G``, and a tip's relative
    error estimate above ``tol``."""
    notes = [note if cracks is None else slot_named(note, cracks) for note in state.notes]
    out = [("near_singular" if "near-singular" in note else "interpenetration" if "interpenetrate" in note
            else "inaccurate", note) for note in notes]
    nan = bool(np.isnan(state.g1).any())
    if nan and not any(k == "inaccurate" for k, _ in out):
        out.append(("inaccurate", "NaN in a tip's G: not a solution"))
    worst = float(np.max(state.g_error)) if state.g_error.size else 0.0
    if tol is not None and worst > tol and not any(k == "inaccurate" for k, _ in out):
        out.append(("inaccurate", f"relative error estimate {worst:.2e} of a tip's G is above tol {tol:g}"))
    return out, nan


def largest_half(ends: list) -> float:
    """The largest half-length of the cracks ``[(left, right), ...]`` (what an event records)."""
    return max(0.5 * (hi - lo) for lo, hi in ends)
