"""What every figure of :mod:`propagate.views` shares: the Agg backend, plain-text titles, the steps
whose profiles are drawn, axis labels in the scene's units, and a figure written whole."""

from __future__ import annotations

import os

import numpy as np


def _pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


EVENT_MARKS = ("initiation", "restart", "unstable_growth", "arrest", "max_half_length")


def plain(text: str) -> str:
    """A title or label as plain text: matplotlib reads ``$...$`` as mathtext."""
    return text.replace("$", r"\$")


def selected_steps(history, count: int = 6) -> np.ndarray:
    """The steps whose profiles are drawn: first and last, the steps of the growth events
    (initiation, instability, arrest), filled up to ``count`` spread over the run."""
    n = len(history)
    if not n:
        return np.zeros(0, int)
    at_events = [min(e.step, n - 1) for e in history.events if e.kind in EVENT_MARKS]
    spread = np.linspace(0, n - 1, max(count - len(at_events), 2)).astype(int)
    return np.unique(np.concatenate([[0, n - 1], at_events, spread]))[: max(count, len(at_events) + 2)]


def _units(history) -> dict:
    try:
        return history.units()
    except Exception:                                    # noqa: BLE001 - labels only
        return {"length": "1", "stress": "1", "time": "1"}


def display_units(kind: str, units: dict) -> str:
    """The unit of a kind of quantity for an axis label (issue 30): the scene's units, with a
    stress unit ``"1"`` (scaled, ``E = 1``) shown as ``E`` and powers as ``^2``; ``""`` for a pure
    number.  Energy per area in (E, nm) is ``E nm``, per thickness ``E nm^2``."""
    from ..files.history import _POWERS
    parts = []
    for base, power in zip(("stress", "length", "time"), _POWERS[kind], strict=True):
        u = units.get(base, "1")
        if power == 0:
            continue
        if u == "1":
            if base != "stress":
                continue
            u = "E"
        parts.append(u if power == 1 else f"{u}^{power}")
    return " ".join(parts)


def _label(name: str, kind: str, units: dict) -> str:
    """``name [unit]``, or ``name / E``, ``name / (E nm)`` where the stress is scaled by ``E``."""
    u = display_units(kind, units)
    if not u:
        return name
    if "E" in u.split():
        return f"{name} / {u}" if " " not in u else f"{name} / ({u})"
    return f"{name} [{u}]"


def _save(fig, out_dir: str | None, name: str):
    """``fig`` as ``out_dir/name``, whole or not at all (never through a planted link); its path.
    With ``out_dir = None`` the figure is kept open and ``(stem, fig)`` returned."""
    import matplotlib.pyplot as plt

    from ..files.outputs import written_whole
    if out_dir is None:
        fig.tight_layout()
        plt.close(fig)            # let go of pyplot's reference: the figure stays usable, and is freed with it
        return os.path.splitext(name)[0], fig
    path = os.path.join(out_dir, name)
    fig.tight_layout()
    try:
        with written_whole(path) as tmp:
            fig.savefig(tmp, dpi=120)
    finally:
        plt.close(fig)
    return path
