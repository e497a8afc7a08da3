"""Histories: the per-step arrays and events of a growth run, in memory and in HDF5.

The HDF5 layout (``format = "propagate-history"``):

* root attributes: ``format``, ``format_version``, ``software_version``,
  ``created`` (ISO 8601), ``scene`` (the full scene text), ``complete`` (bool);
* ``/steps/<quantity>``: one extendable 1-D dataset per per-step quantity
  (:data:`STEP_FIELDS`), each with a ``units`` attribute;
* ``/profiles/x`` (fixed scaled abscissa ``X1/a``), ``/profiles/opening`` and
  ``/profiles/face_x1`` (steps x points, current configuration, dimensional),
  ``/profiles/ahead_r`` and ``/profiles/stress_ahead`` (distance ahead of the
  tip / a, and ``sigma22`` there), chunked and compressed;
* ``/events``: a compound table of step, kind, half_length, load, message.

``/steps/step`` is written last in each step, and a step counts only once all
datasets hold it: a file killed between two writes is read back up to its last
complete step.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field

import numpy as np

FORMAT = "propagate-history"
FORMAT_VERSION = 1

#: per-step quantity -> (dtype, units)
STEP_FIELDS: dict[str, tuple[str, str]] = {
    "load_index": ("i8", "1"),
    "load": ("f8", "stress (scene units)"),
    "half_length": ("f8", "length (scene units)"),
    "advances": ("i8", "1 (increments da so far)"),
    "tip_stress": ("f8", "stress: sigma22(tip) from the face side (6.5)"),
    "critical_load": ("f8", "stress: far-field load at which the criterion holds at this length"),
    "driving_force": ("f8", "energy/area: gamma^ ||P_k F^T nu|| (5.25), or G for griffith"),
    "dissipation": ("f8", "energy/thickness: per tip, of this step's increment"),
    "dissipation_total": ("f8", "energy/thickness: per tip, running total"),
    "tip_energy_flux": ("f8", "energy/area: (1-nu^2) K^2 / E of the square-root singular part"),
    "tip_curvature": ("f8", "1/length: u2,11 at the tip"),
    "grew": ("i1", "bool: the tips advanced by da after this step"),
    "admissible": ("i1", "bool"),
    "error_estimate": ("f8", "relative error estimate of the tip quantity"),
    "condition_number": ("f8", "1"),
    "resolution": ("i8", "unknowns of the static solve"),
    "step": ("i8", "1"),
}


@dataclass
class Event:
    step: int
    kind: str
    half_length: float
    load: float
    message: str

    def as_dict(self) -> dict:
        return {"step": self.step, "kind": self.kind, "half_length": self.half_length,
                "load": self.load, "message": self.message}


@dataclass
class History:
    """Per-step arrays and events of a run (what :func:`propagate.simulate` returns)."""

    scene_text: str
    steps: dict = field(default_factory=dict)
    profiles: dict = field(default_factory=dict)
    events: list = field(default_factory=list)
    notes: list = field(default_factory=list)
    stopped_by_admissibility: bool = False
    complete: bool = True
    final_half_length: float | None = None

    def __len__(self) -> int:
        return int(len(self.steps.get("step", ())))

    def first_event(self, kind: str):
        return next((e for e in self.events if e.kind == kind), None)

    def summary(self) -> dict:
        n = len(self)
        init = self.first_event("initiation")
        unstable = self.first_event("unstable_growth")
        s = self.steps
        return {
            "steps": n,
            "initiation_load": init.load if init else None,
            "instability_load": unstable.load if unstable else None,
            "initial_half_length": float(s["half_length"][0]) if n else None,
            "final_half_length": self.final_half_length,
            "dissipation_total": float(s["dissipation_total"][-1]) if n else 0.0,
            "max_tip_energy_flux": float(np.max(s["tip_energy_flux"])) if n else 0.0,
            "stopped_by_admissibility": self.stopped_by_admissibility,
            "notes": list(self.notes),
            "events": [e.as_dict() for e in self.events],
        }


class MemoryWriter:
    """Collects steps in lists (the default observer of :func:`propagate.simulate`)."""

    def __init__(self):
        self.rows: list[dict] = []
        self.profile_rows: list[dict] = []
        self.events: list[Event] = []
        self.profile_axes: dict = {}

    def start(self, scene, axes: dict) -> None:
        self.profile_axes = axes

    def step(self, row: dict, profile: dict) -> None:
        self.rows.append(row)
        self.profile_rows.append(profile)

    def event(self, ev: Event) -> None:
        self.events.append(ev)

    def close(self, complete: bool) -> None:
        pass

    def history(self, scene_text: str) -> History:
        steps = {k: np.array([r[k] for r in self.rows], dtype=dt) for k, (dt, _) in STEP_FIELDS.items()}
        prof = dict(self.profile_axes)
        for k in ("opening", "face_x1", "stress_ahead"):
            prof[k] = np.array([p[k] for p in self.profile_rows]) if self.profile_rows else np.zeros((0, 0))
        return History(scene_text, steps, prof, list(self.events))


def _ensure_parent(path: str) -> None:
    parent = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(parent):
        raise FileNotFoundError(parent)
