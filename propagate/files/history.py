"""Histories: the per-step arrays and events of a growth run, in memory and in HDF5.

The HDF5 layout (``format = "propagate-history"``):

* root attributes: ``format``, ``format_version``, ``software_version``,
  ``created`` (ISO 8601), ``scene`` (the full scene text), ``complete`` (bool);
* ``/steps/<quantity>``: one extendable 1-D dataset per per-step quantity
  (:data:`STEP_FIELDS`), each with a ``units`` attribute;
* ``/profiles/x`` (fixed scaled abscissa ``X1/a``), ``/profiles/opening``,
  ``/profiles/face_x1`` and ``/profiles/curvature`` (steps x points, current
  configuration, dimensional), ``/profiles/ahead_r`` and ``/profiles/stress_ahead``
  (distance ahead of the tip / a, and ``sigma22`` there), chunked and compressed
  (:data:`PROFILE_FIELDS`);
* ``/events``: a compound table of step, kind, half_length, load, message.

Several cracks (``layout = "collinear"`` at the root, format version 5, issue 27): ``/steps`` holds
the run's columns (:data:`COLLINEAR_STEP_FIELDS`: the load, the largest half-length, the largest
``G`` and the smallest critical load over the tips, ...), per-tip columns ``(step, tip)``
(:data:`TIP_FIELDS`) and per-crack columns ``(step, crack)`` (:data:`CRACK_FIELDS`) on the
dimension scales ``/steps/tip`` and ``/steps/crack``; ``/profiles/crack_opening`` and
``/profiles/crack_x1`` are ``(step, crack, x)``.  Tips and cracks keep the slots of the initial
layout (crack ``k``'s tips are ``2k`` and ``2k + 1``); a coalescence leaves the two meeting tips and
the right crack's slot inactive (``*_active = 0``, NaN values).

``/steps/step`` is written last in each step, and a step counts only once all
datasets hold it: a file killed between two writes is read back up to its last
complete step.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field

import numpy as np

FORMAT = "propagate-history"
FORMAT_VERSION = 4      # 3: events carry their time; dynamic histories (/steps/time, ... DYNAMIC_FIELDS)
                        # 4: a dynamic history's dissipation columns are the (5.10) dissipation
#: several cracks (the ``collinear`` layout) are version 5; one crack's files stay version 4
COLLINEAR_VERSION = 5
READABLE_VERSIONS = (2, 3, 4, 5)
#: the first version whose dynamic histories hold the (5.10) dissipation in ``dissipation_total``
#: (before, ``(released - surface) / 2``, which holds the kinetic and radiated energy too): an older
#: dynamic history is read but not continued
DYNAMIC_DISSIPATION_FROM = 4

#: per-step quantity -> (dtype, kind of unit, long_name); :func:`cf_units` turns the kind into
#: the CF ``units`` string of the scene's unit system
STEP_FIELDS: dict[str, tuple[str, str, str]] = {
    "load_index": ("i8", "1", "load index"),
    "load": ("f8", "stress", "far-field load sigma"),
    "half_length": ("f8", "length", "crack half-length a (reference configuration)"),
    "advances": ("i8", "1", "increments da so far"),
    "tip_stress": ("f8", "stress", "sigma22(tip) from the face side (6.5)"),
    "critical_load": ("f8", "stress", "far-field load at which the criterion holds at this length"),
    "driving_force": ("f8", "energy/area", ("per tip, G (lefm, constant, steigmann-ogden) or "
                                            "2 gamma^ ||P_k F^T nu|| (5.25)")),
    "dissipation": ("f8", "energy/thickness", "per tip, of this step's increment (trapezoidal)"),
    "dissipation_total": ("f8", "energy/thickness", "per tip, running total"),
    "dissipation_body_total": ("f8", "energy/thickness", "whole body (both tips), running total"),
    "tip_energy_flux": ("f8", "energy/area", "energy flux into one tip of the model's near-tip field"),
    "energy_release_rate": ("f8", "energy/area", ("per tip, compliance (sigma/4) dDeltaV/da at fixed load "
                                                  "(steigmann-ogden: plus the far-field stretch work, (S10))")),
    "stress_intensity_ratio": ("f8", "1", ("K / (sigma sqrt(pi a)): the mode-I intensity ahead of the tip "
                                           "over Griffith's (1 for LEFM)")),
    "tip_strain": ("f8", "1", "largest finite tip strain max(|u1,1|, |u2,1|)"),
    "tip_curvature": ("f8", "1/length", "u2,11 at the tip"),
    "grew": ("i1", "bool", "the tips advanced by da after this step"),
    "admissible": ("i1", "bool", "the static solution is admissible (faces open, operator regular)"),
    "relative_error_estimate": ("f8", "1", "relative error estimate of the criterion's quantity (solver and interpolants)"),
    "condition_number": ("f8", "1", "condition number"),
    "resolution": ("i8", "1", "unknowns of the static solve"),
    "ended": ("i1", "bool", "the run ended after this step"),
    "step": ("i8", "1", "step number (written last: a step is complete once /steps/step holds it)"),
}


#: per-output quantities of a dynamic run (``dynamics.mode = "dynamic"``; docs/dynamics.md).
#: Energies are of the whole body (both tips) per unit thickness; the first nine columns after
#: ``time`` are the integrator's state, so ``--resume`` continues bit for bit.
DYNAMIC_FIELDS: dict[str, tuple[str, str, str]] = {
    "time": ("f8", "time", "time"),
    "speed": ("f8", "length/time", "extension speed v = da/dt of each tip (>= 0)"),
    "moving": ("i1", "bool", "the tips are moving (else arrested, waiting for the criterion)"),
    "complementary_work": ("f8", "energy/thickness", "int Delta V dsigma (integrator state)"),
    "released": ("f8", "energy/thickness", "int 2 F v dt, F the static driving force per tip"),
    "radiated": ("f8", "energy/thickness", "int 2 (1 - g(v)) F v dt, to bulk inertia (Freund's factor)"),
    "kinetic_surface": ("f8", "energy/thickness", "int 2 rho_s v^3 dt, kinetic energy given to new faces"),
    "dissipated": ("f8", "energy/thickness", "int 2 D dt, D = v^2 / M the fracture dissipation (5.10)"),
    "next_step": ("f8", "time", "the integrator's next step size (integrator state)"),
    "load_rate": ("f8", "stress/time", "d sigma / dt"),
    "speed_ratio": ("f8", "1", "v / c_R"),
    "work": ("f8", "energy/thickness", "work of the far field, sigma Delta V - int Delta V dsigma"),
    "stored": ("f8", "energy/thickness", ("stored elastic energy sigma Delta V / 2 (NaN where that does not "
                                          "hold: no stored energy, or the far field is not the only load)")),
    "surface_energy": ("f8", "energy/thickness", "2 R (a - a0), R = 2 (rho_Gc + gamma_s) per tip"),
    "kinetic_energy": ("f8", "energy/thickness", "tip kinetic energy, 2 (rho_c v^2 / 2)"),
    "dissipation_rate": ("f8", "energy/(thickness time)", "2 D, both tips"),
    "budget_residual": ("f8", "energy/thickness", ("(work - stored or released) - surface - kinetic - "
                                                  "kinetic_surface - radiated - dissipated")),
    "budget_error": ("f8", "energy/thickness", "error estimate of the budget terms (rtol, interpolants)"),
}


#: columns renamed since format version 2: old name -> new name (read under the new name)
RENAMED = {"error_estimate": "relative_error_estimate"}

#: per-step profile -> (axis dataset, kind of unit, long_name)
PROFILE_FIELDS: dict[str, tuple[str, str, str]] = {
    "opening": ("x", "length", "u2 on the upper face"),
    "face_x1": ("x", "length", "x1 = X1 + u1 on the faces, current configuration"),
    "curvature": ("x", "1/length", "u2,11 on the faces"),
    "stress_ahead": ("ahead_r", "stress", "sigma22 ahead of the tip, far field included"),
}
AXES = {"x": "X1 / a on the faces, reference configuration (Chebyshev-Lobatto)",
        "ahead_r": "(x1 - a) / a ahead of the right tip"}

#: the run's columns of a history of several cracks (``layout = "collinear"``)
COLLINEAR_STEP_FIELDS: dict[str, tuple[str, str, str]] = {
    "load_index": STEP_FIELDS["load_index"],
    "load": STEP_FIELDS["load"],
    "half_length": ("f8", "length", "the largest crack half-length (reference configuration)"),
    "advances": ("i8", "1", "increments so far, summed over the tips"),
    "critical_load": ("f8", "stress", "the smallest far-field load at which a tip's criterion holds"),
    "driving_force": ("f8", "energy/area", "the largest G over the tips"),
    "energy_release_rate": ("f8", "energy/area", "the largest G over the tips"),
    "tip_energy_flux": ("f8", "energy/area", "the largest G over the tips (these models' tip flux)"),
    "dissipation": ("f8", "energy/thickness", "of this step's increments, summed over the tips (trapezoidal)"),
    "dissipation_total": ("f8", "energy/thickness", "running total over the tips"),
    "dissipation_body_total": ("f8", "energy/thickness", "running total over the tips (the whole body)"),
    "cracks": ("i8", "1", "cracks in the layout (fewer after coalescences)"),
    "grew": ("i1", "bool", "some tip advanced after this step"),
    "admissible": STEP_FIELDS["admissible"],
    "relative_error_estimate": ("f8", "1", "the largest relative error estimate of a tip's G"),
    "condition_number": STEP_FIELDS["condition_number"],
    "resolution": ("i8", "1", "Chebyshev terms per crack (lefm) or hp degree (constant)"),
    "ended": STEP_FIELDS["ended"],
    "step": STEP_FIELDS["step"],
}
#: per-tip columns ``(step, tip)``: tip ``2k`` is crack ``k``'s left tip, ``2k + 1`` its right one
TIP_FIELDS: dict[str, tuple[str, str, str]] = {
    "tip_position": ("f8", "length", "the tip's position X1 on the line (reference configuration)"),
    "tip_advances": ("i8", "1", "increments of this tip so far"),
    "tip_release_rate": ("f8", "energy/area", "G of this tip at this load (compliance of its own advance)"),
    "tip_error": ("f8", "1", "relative error estimate of this tip's G"),
    "tip_critical_load": ("f8", "stress", "far-field load at which this tip's criterion holds"),
    "tip_gap": ("f8", "length", "the ligament ahead of this tip (inf: none)"),
    "tip_travel": ("f8", "length", "how far this tip has moved from its initial position"),
    "tip_speed": ("f8", "length/time", "dynamic: this tip's speed (0 in quasi-static runs)"),
    "tip_grew": ("i1", "bool", "this tip advanced after this step (dynamic: it is moving)"),
    "tip_active": ("i1", "bool", "the tip exists (0 once it met another in a coalescence)"),
}
#: the run's columns a dynamic run of several cracks adds (docs/collinear.md, "Dynamics"): the
#: integrator's state (time, the energy integrals, the next step) and the energy budget of the body
COLLINEAR_DYNAMIC_FIELDS: dict[str, tuple[str, str, str]] = {
    "time": DYNAMIC_FIELDS["time"],
    "speed_ratio": ("f8", "1", "the largest tip speed over c_R"),
    "load_rate": DYNAMIC_FIELDS["load_rate"],
    "complementary_work": DYNAMIC_FIELDS["complementary_work"],
    "released": ("f8", "energy/thickness", "int sum_tips F v dt, F each tip's static driving force"),
    "radiated": ("f8", "energy/thickness", "int sum_tips (1 - g(v)) F v dt (Freund's factor)"),
    "kinetic_surface": ("f8", "energy/thickness", "int sum_tips rho_s v^3 dt"),
    "dissipated": ("f8", "energy/thickness", "int sum_tips v^2 / M dt, the fracture dissipation (5.10)"),
    "next_step": DYNAMIC_FIELDS["next_step"],
    "work": DYNAMIC_FIELDS["work"],
    "stored": ("f8", "energy/thickness", "stored elastic energy sigma Delta V / 2, all cracks"),
    "surface_energy": ("f8", "energy/thickness", "R times the tips' travel, R = 2 (rho_Gc + gamma_s) per tip"),
    "kinetic_energy": ("f8", "energy/thickness", "the tips' kinetic energy sum m v^2 / 2 (0 for massless tips)"),
    "coalescence_energy": ("f8", "energy/thickness", ("released by cutting the ligaments at the merges, "
                                                      "(sigma/2) d(Delta V) at fixed load, and the meeting tips' "
                                                      "kinetic energy, running total")),
    "budget_residual": ("f8", "energy/thickness", ("(work - stored) - surface - kinetic - kinetic_surface - "
                                                  "radiated - dissipated - coalescence_energy: the per-tip G (Q6) "
                                                  "against the volumes")),
    "budget_error": DYNAMIC_FIELDS["budget_error"],
}
#: per-crack columns ``(step, crack)``
CRACK_FIELDS: dict[str, tuple[str, str, str]] = {
    "crack_centre": ("f8", "length", "the crack's centre (reference configuration)"),
    "crack_half_length": ("f8", "length", "the crack's half-length (reference configuration)"),
    "crack_volume": ("f8", "area", "Delta V = int [u2] dx of this crack at this load"),
    "crack_active": ("i1", "bool", "the crack exists (0 once merged into its left neighbour)"),
}
#: per-step profiles of several cracks: ``(step, crack, x)``
COLLINEAR_PROFILE_FIELDS: dict[str, tuple[str, str, str]] = {
    "crack_opening": ("x", "length", "u2 on the upper face of each crack"),
    "crack_x1": ("x", "length", "X1 of each crack's profile points (reference configuration)"),
}
#: the extra dimension of each 2-D step column and of the collinear profiles
DIMS = {**{k: "tip" for k in TIP_FIELDS}, **{k: "crack" for k in CRACK_FIELDS}}
SCALES = ("tip", "crack")


def collinear(scene) -> bool:
    """Whether a scene runs several cracks (or a row) and writes the collinear layout."""
    return getattr(scene, "layout", None) is not None


def profile_fields(scene) -> dict[str, tuple[str, str, str]]:
    return COLLINEAR_PROFILE_FIELDS if collinear(scene) else PROFILE_FIELDS

#: kind of unit -> its powers of (stress, length, time)
_POWERS = {"1": (0, 0, 0), "bool": (0, 0, 0), "stress": (1, 0, 0), "length": (0, 1, 0), "time": (0, 0, 1),
           "1/length": (0, -1, 0), "area": (0, 2, 0), "energy/area": (1, 1, 0), "energy/thickness": (1, 2, 0),
           "length/time": (0, 1, -1), "stress/time": (1, 0, -1), "energy/(thickness time)": (1, 2, -1)}


def step_fields(scene) -> dict[str, tuple[str, str, str]]:
    """:data:`STEP_FIELDS` (with :data:`DYNAMIC_FIELDS` in dynamic runs) as they describe this
    scene's rows: under a wedge (``load.pattern``) the load factor is a force per unit thickness
    (stress times length), not a stress."""
    if collinear(scene):
        extra = COLLINEAR_DYNAMIC_FIELDS if scene.mode == "dynamic" else {}
        return {**COLLINEAR_STEP_FIELDS, **extra, **TIP_FIELDS, **CRACK_FIELDS}
    fields = {**DYNAMIC_FIELDS, **STEP_FIELDS} if scene.mode == "dynamic" else dict(STEP_FIELDS)
    fl = scene.face_load
    if fl is not None and fl.factor_unit == "force":
        fields["load"] = ("f8", "energy/area", f"load factor: force per unit thickness on each face ({fl.describe()})")
        fields["critical_load"] = ("f8", "energy/area", "load factor at which the criterion holds at this length")
    elif fl is not None and fl.kind != "remote":
        fields["load"] = ("f8", "stress", f"load factor: face pressure ({fl.describe()})")
        fields["critical_load"] = ("f8", "stress", "load factor at which the criterion holds at this length")
    return fields


def cf_units(kind: str, units: dict) -> str:
    """The CF/UDUNITS ``units`` string of a kind of quantity in a scene's unit system
    (``units = {"stress": "Pa", "length": "m", "time": "s"}``; ``"1"`` for dimensionless
    scaled units): e.g. energy per area in Pa and m is ``"Pa m"``."""
    parts = []
    for base, power in zip(("stress", "length", "time"), _POWERS[kind], strict=True):
        u = units.get(base, "1")
        if power == 0 or u == "1":
            continue
        parts.append(u if power == 1 else f"{u}{power}")
    return " ".join(parts) or "1"


@dataclass
class Event:
    """Something that happened at ``step`` (the row it precedes); ``time`` in dynamic runs."""

    step: int
    kind: str
    half_length: float
    load: float
    message: str
    time: float = math.nan

    def as_dict(self) -> dict:
        out = {"step": self.step, "kind": self.kind, "half_length": self.half_length,
               "load": self.load, "message": self.message}
        if not math.isnan(self.time):
            out["time"] = self.time
        return out


@dataclass(repr=False)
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
    meta: dict = field(default_factory=dict)
    #: the file it was read from ("" for a run in memory)
    path: str = ""

    def __len__(self) -> int:
        return len(self.steps.get("step", ()))

    def first_event(self, kind: str) -> Event | None:
        return next((e for e in self.events if e.kind == kind), None)

    def __repr__(self) -> str:
        import collections
        kinds = collections.Counter(e.kind for e in self.events)
        events = ", ".join(f"{k} x{n}" if n > 1 else k for k, n in kinds.items()) or "none"
        where = f", path={self.path!r}" if self.path else ""
        name = ""
        for line in self.scene_text.splitlines():
            if line.strip().startswith("name"):
                name = line.split("=", 1)[1].strip().strip('"')
                break
        return f"History({name or 'unnamed'!r}, {len(self)} steps, events: {events}{where})"

    def summary(self) -> dict:
        n = len(self)
        init = self.first_event("initiation")
        unstable = self.first_event("unstable_growth")
        s = self.steps
        try:
            units = ", ".join(f"{k} {v}" for k, v in self.units().items())
        except Exception:                                # noqa: BLE001 - a summary never fails on this
            units = "unknown"
        return {
            "steps": n,
            "units": units,
            "initiation_load": init.load if init else None,
            "instability_load": unstable.load if unstable else None,
            "initial_half_length": float(s["half_length"][0]) if n else None,
            "final_half_length": self.final_half_length,
            "dissipation_total": float(s["dissipation_total"][-1]) if n else 0.0,
            "max_relative_error_estimate": float(np.max(s["relative_error_estimate"])) if n else 0.0,
            "resolution": f"{int(np.min(s['resolution']))}-{int(np.max(s['resolution']))}" if n else "",
            # the flux can be negative (curvature model): the value of largest magnitude, signed
            "max_tip_energy_flux": float(s["tip_energy_flux"][np.argmax(np.abs(s["tip_energy_flux"]))])
            if n else 0.0,
            "stopped_by_admissibility": self.stopped_by_admissibility,
            **(self._dynamic_summary() if "time" in s else {}),
            **(self._collinear_summary() if "tip_position" in s else {}),
            "notes": list(self.notes),
            "events": [e.as_dict() for e in self.events],
        }

    def units(self) -> dict:
        """The scene's unit system ``{"length", "stress", "time"}`` (``"1"``: scaled)."""
        from ..scene import parse_scene
        return parse_scene(self.scene_text).units

    def to_dataframe(self):
        """The per-step arrays as a ``pandas.DataFrame`` indexed by ``step``; column attributes
        (``df.attrs["units"]``) give each column's CF units."""
        import pandas as pd

        from ..scene import parse_scene
        units = self.units()
        known = {**DYNAMIC_FIELDS, **step_fields(parse_scene(self.scene_text))}
        columns = {}
        for k, v in self.steps.items():
            if k == "step":
                continue
            v = v.astype(bool) if known[k][1] == "bool" else v
            if v.ndim == 2:              # several cracks: one column per tip or crack slot, k[i]
                columns.update({f"{k}[{i}]": v[:, i] for i in range(v.shape[1])})
            else:
                columns[k] = v
        df = pd.DataFrame(columns, index=pd.Index(self.steps["step"], name="step"))
        known.update({c: known[c.split("[")[0]] for c in columns if "[" in c})
        df.attrs["units"] = {k: cf_units(known[k][1], units) for k in df.columns}
        return df

    def to_xarray(self):
        """An ``xarray.Dataset``: the per-step quantities on ``step``, the profiles on
        ``(step, x)`` and ``(step, ahead_r)``, each with CF ``units`` and ``long_name``; the scene,
        notes and events in ``attrs``.  In dynamic runs ``time`` is a coordinate along ``step``
        (``ds.swap_dims(step="time")`` indexes by time)."""
        import json

        import xarray as xr

        from ..scene import parse_scene
        units = self.units()
        known = {**DYNAMIC_FIELDS, **step_fields(parse_scene(self.scene_text))}
        data = {}
        for k, v in self.steps.items():
            if k == "step":
                continue
            _, kind, long_name = known[k]
            data[k] = (("step", DIMS[k]) if k in DIMS else "step", v.astype(bool) if kind == "bool" else v,
                       {"units": cf_units(kind, units), "long_name": long_name})
        several = "crack_opening" in self.profiles
        for k, (axis, kind, long_name) in (COLLINEAR_PROFILE_FIELDS if several else PROFILE_FIELDS).items():
            dims = ("step", "crack", axis) if several else ("step", axis)
            data[k] = (dims, self.profiles[k], {"units": cf_units(kind, units), "long_name": long_name})
        coords = {"step": self.steps["step"],
                  **{a: (a, self.profiles[a], {"units": "1", "long_name": AXES[a]}) for a in AXES if a in self.profiles}}
        if several:
            coords["tip"] = ("tip", np.arange(self.steps["tip_position"].shape[1]),
                             {"long_name": "tip slot of the initial layout: 2k left, 2k + 1 right tip of crack k"})
            coords["crack"] = ("crack", np.arange(self.steps["crack_centre"].shape[1]),
                               {"long_name": "crack slot of the initial layout"})
        if "time" in data:                 # a dynamic run: time is a coordinate along step (ds.swap_dims)
            coords["time"] = data.pop("time")
        attrs = {"scene": self.scene_text, "notes": "\n".join(self.notes), "Conventions": "CF-1.8",
                 "events": json.dumps([e.as_dict() for e in self.events])}
        attrs.update({k: v for k, v in self.meta.items() if isinstance(v, (str, int, float)) and k != "scene"})
        return xr.Dataset(data, coords=coords, attrs=attrs)

    def _collinear_summary(self) -> dict:
        """Several cracks: how many at the start and the end, and where the tips ended."""
        s, n = self.steps, len(self)
        if not n:
            return {}
        last = s["tip_position"][-1]
        return {"cracks": f"{int(s['cracks'][0])} at the start, {int(s['cracks'][-1])} at the end",
                "final_tips": ", ".join(f"{x:.6g}" for x in last[np.isfinite(last)]),
                "coalescences": sum(e.kind == "coalescence" for e in self.events)}

    def _dynamic_summary(self) -> dict:
        """Time, speed and the closed energy budget of a dynamic run (docs/dynamics.md)."""
        s, n = self.steps, len(self)
        if not n:
            return {"mode": "dynamic"}
        arrest = self.first_event("arrest")
        from ..scene import SceneError
        try:
            unit = self.units()["time"]
        except SceneError:
            unit = ""
        return {
            "mode": "dynamic", "time_unit": unit,
            "end_time": float(s["time"][-1]),
            "max_speed_ratio": float(np.max(s["speed_ratio"])),
            "arrest_time": arrest.time if arrest else None,
            "work": float(s["work"][-1]), "stored": float(s["stored"][-1]),
            "surface_energy": float(s["surface_energy"][-1]),
            # several cracks have massless tips (no kinetic energy) and a merge term instead
            **({"kinetic_energy": float(s["kinetic_energy"][-1])} if "kinetic_energy" in s else
               {"coalescence_energy": float(s["coalescence_energy"][-1])}),
            "kinetic_surface": float(s["kinetic_surface"][-1]), "radiated": float(s["radiated"][-1]),
            "dissipated": float(s["dissipated"][-1]),
            "max_budget_residual": float(np.max(np.abs(s["budget_residual"]))),
            "max_budget_error": float(np.max(s["budget_error"])),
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

    def close(self) -> None:
        pass

    def history(self, scene_text: str) -> History:
        if "crack" in self.profile_axes:                   # several cracks: the collinear layout
            known = {**COLLINEAR_STEP_FIELDS, **COLLINEAR_DYNAMIC_FIELDS, **TIP_FIELDS, **CRACK_FIELDS}
            fields = COLLINEAR_PROFILE_FIELDS
            keys = [k for k in known if not self.rows or k in self.rows[0]]
        else:
            known, fields = {**STEP_FIELDS, **DYNAMIC_FIELDS}, PROFILE_FIELDS
            keys = [k for k in known if k in STEP_FIELDS or (self.rows and k in self.rows[0])]
        extra = {DIMS[k]: int(self.profile_axes[DIMS[k]]) for k in keys if k in DIMS}
        steps = {k: np.array([r[k] for r in self.rows], dtype=known[k][0]).reshape(
            -1, *((extra[DIMS[k]],) if k in DIMS else ())) for k in keys}
        prof = {k: v for k, v in self.profile_axes.items() if k not in SCALES}
        for k, (axis, _, _) in fields.items():
            width = self.profile_axes[axis].size
            shape = (-1, int(self.profile_axes["crack"]), width) if "crack" in self.profile_axes else (-1, width)
            prof[k] = np.array([p[k] for p in self.profile_rows]).reshape(shape)
        return History(scene_text, steps, prof, list(self.events))


class HistoryError(ValueError):
    """A file that is not a readable history; the message says why."""


_EVENT_DTYPE = None


def _event_dtype():
    import h5py
    global _EVENT_DTYPE
    if _EVENT_DTYPE is None:
        text = h5py.string_dtype("utf-8")
        _EVENT_DTYPE = np.dtype([("step", "i8"), ("kind", text), ("half_length", "f8"),
                                 ("load", "f8"), ("message", text), ("time", "f8")])
    return _EVENT_DTYPE


FLUSH_STEPS = 64          #: default rows per transaction (``output.flush_steps``)
FLUSH_SECONDS = 2.0       #: default longest time between transactions (``output.flush_seconds``)
#: the journal is folded into the HDF5 file once it holds this many rows (the batches kept in
#: memory until then, a bound that does not grow with the run: 3.5 MiB at 21 profile points,
#: about 13 MiB at 101)
FOLD_ROWS = 4096
#: profile rows per HDF5 chunk: a fold writes hundreds of rows at once, and gzip then works on
#: fewer, larger chunks (a quarter less time than 16 rows, and 5 % smaller)
PROFILE_CHUNK = 256


class HDF5Writer:
    """Writes a history as the run goes, in batches: the rows, profiles and events of up to
    ``flush_steps`` steps (or of ``flush_seconds`` of running, whichever comes first) go into one
    record of the journal ``NAME.journal`` (:mod:`propagate.files.journal`), which costs what it
    adds; the journal is folded into the HDF5 file in one
    :class:`~propagate.files.shadowfile.ShadowedFile` transaction (one slab per dataset,
    ``/steps/step`` last) at most every ``flush_seconds``, every :data:`FOLD_ROWS` rows and at the
    end.  A kill at any moment leaves a consistent file and whole journal records: it loses at most
    the unflushed batch, which ``--resume`` recomputes bit for bit.  The readers (:func:`load`)
    take the file's rows and the journal's; a plain ``h5py`` open sees the rows up to the last
    fold.  ``close`` (also on an interrupt or an error) flushes and folds what is buffered."""

    def __init__(self, path: str, force: bool = False, resume: bool = False,
                 flush_steps: int = FLUSH_STEPS, flush_seconds: float = FLUSH_SECONDS, lock=None):
        from .shadowfile import ShadowedFile
        self.path, self.force, self.resume = path, force, resume
        #: a :class:`~propagate.files.locking.WriterLock` the caller holds already (a resume reads
        #: the file under it); otherwise the writer takes its own in :meth:`start`
        self.held_lock = lock
        self.flush_steps, self.flush_seconds = int(flush_steps), float(flush_seconds)
        self.file = ShadowedFile(path)
        self.n = 0                      # steps stored, in the file and its journal
        self.n_file = 0                 # of which in the HDF5 file
        self.events: list[Event] = []   # every event, stored or pending
        self._pending: list[Event] = []
        self._rows: list[dict] = []
        self._profiles: list[dict] = []
        self._journaled: list[dict] = []   # batches in the journal, not yet in the file
        self._journaled_rows = 0
        self._journal = None
        self._last = self._folded_at = 0.0
        self.appends = 0                # journal records written
        self.transactions = 0           # transactions of the HDF5 file (folds)
        self.failed = False           # a write failed: the run stops, nothing more is written
        from .chunks import ChunkEncoder
        #: the profiles' chunks, compressed once in a background thread (:mod:`propagate.files.chunks`)
        self._encoder = ChunkEncoder(PROFILE_CHUNK)
        self._direct: set[str] | None = None      # the profile datasets whose chunks it writes

    def start(self, scene, axes: dict) -> None:
        from .locking import WriterLock
        _ensure_parent(self.path)
        if self.held_lock is not None:
            self._open(scene, axes)
            return
        self._lock = WriterLock(self.path)
        self._lock.acquire()              # FileLocked if a live process writes this history
        try:
            self._open(scene, axes)
        except BaseException:
            self._lock.release()
            raise

    def _open(self, scene, axes: dict) -> None:
        import time
        import uuid

        from .journal import Journal
        self._last = self._started = self._folded_at = time.monotonic()
        self._wall = 0.0
        if self.resume:
            hist = load(self.path)
            self.n, self.events = len(hist), list(hist.events)
            self.n_file = hist.file_rows
            self._wall = float(hist.meta.get("wall_time_s", 0.0))
            journal_id = hist.meta.get("journal_id") or uuid.uuid4().hex
            self._journal = Journal(self.path, journal_id)

            def repair(f):
                _truncate(f, self.n_file)
                f.attrs["journal_id"] = journal_id
            self.file.reopen(repair)
            self._start_encoder()
            # the journal's records that continue the file (those load read) go into it first
            self._journaled = hist.journaled
            self._journaled_rows = sum(len(b["step"]) for b in self._journaled)
            for b in self._journaled:
                self._encode(b)
            self.fold()
            return
        if os.path.exists(self.path) and not self.force:
            raise FileExistsError(self.path)
        journal_id = uuid.uuid4().hex
        self._journal = Journal(self.path, journal_id)
        self._journal.reset()                          # a journal of an earlier run of this name
        self.file.create(lambda f: _build(f, scene, axes, journal_id))
        self._start_encoder()

    def _start_encoder(self) -> None:
        """The profile datasets whose chunks the encoder writes: those with this writer's chunking
        and filters (a file of an earlier version may have others; HDF5's pipeline writes those),
        each with the rows of its last, partial chunk."""
        import h5py

        from .chunks import LEVEL
        self._direct = set()
        with h5py.File(self.path, "r", locking=False) as f:
            for name in _stored_profiles(f):
                d = f["profiles"].get(name)
                if (d is None or d.dtype != np.float64 or d.chunks is None or d.chunks[0] != PROFILE_CHUNK
                        or d.chunks[1:] != d.shape[1:] or d.compression != "gzip" or d.compression_opts != LEVEL
                        or not d.shuffle or d.fletcher32 or d.scaleoffset is not None):
                    continue
                rows = d.shape[0]
                tail = d[rows - rows % PROFILE_CHUNK:rows]
                self._encoder.start(name, rows, tail)
                self._direct.add(name)

    def _encode(self, batch: dict) -> None:
        for name, values in batch["profiles"].items():
            if name in self._direct:
                self._encoder.add(name, values)

    def event(self, ev: Event) -> None:
        self._pending.append(ev)
        self.events.append(ev)

    def step(self, row: dict, profile: dict) -> None:
        import time
        self._rows.append(row)
        self._profiles.append(profile)
        if len(self._rows) >= self.flush_steps or time.monotonic() - self._last >= self.flush_seconds:
            self.flush()

    def flush(self) -> None:
        """Store the buffered steps (and the events before them) as one journal record; fold the
        journal into the file when ``flush_seconds`` have passed since the last fold or it holds
        :data:`FOLD_ROWS` rows."""
        import time

        from .writefailure import WriteError
        if not self._rows or self.failed:
            return
        rows, profiles = self._rows, self._profiles
        last = rows[-1]["step"]
        events = [e for e in self._pending if e.step <= last]
        wall = self._wall + time.monotonic() - self._started
        batch = _batch(rows, profiles, events)
        batch["wall"] = wall
        try:
            self._journal.append(self.n, batch)
        except OSError as exc:
            self.failed = True
            from .shadowfile import _reason
            from .writefailure import no_room
            raise WriteError(f"writing {self._journal.path} failed ({_reason(exc)}); {self.path} and its journal "
                             "keep everything written before", full=no_room(exc)) from None
        self._journaled.append(batch)
        self._encode(batch)
        self._journaled_rows += len(rows)
        self.n += len(rows)
        self.appends += 1
        self._pending = [e for e in self._pending if e.step > last]
        self._rows, self._profiles = [], []
        self._last = time.monotonic()
        if self._last - self._folded_at >= self.flush_seconds or self._journaled_rows >= FOLD_ROWS:
            self.fold()

    def fold(self) -> None:
        """Move the journal's batches into the HDF5 file in one transaction, then empty the journal."""
        import time
        if not self._journaled or self.failed:
            return
        batch = _merge(self._journaled)
        n, wall = self.n_file, batch["wall"]
        steps = batch["step"]
        chunks = {name: self._encoder.take(name) for name in batch["profiles"] if name in self._direct}

        def change(f):
            _append(f, n, batch, chunks)
            f.attrs["wall_time_s"] = wall

        def verify(f):
            """The batch reads back as written (a silent write failure must not commit): its step
            numbers, and the first and last rows of each profile (through HDF5's filters, which also
            checks the chunks encoded here)."""
            if not np.array_equal(f["steps/step"][n:], steps):
                raise OSError("the batch's step numbers did not read back")
            for name, values in batch["profiles"].items():
                d = f["profiles"][name]
                if not (np.array_equal(d[-1], values[-1], equal_nan=True)
                        and np.array_equal(d[n], values[0], equal_nan=True)):
                    raise OSError(f"the batch's {name} profiles did not read back")
        # the batch's raw size, three times over (chunk allocation, metadata), plus 256 KiB
        width = sum(v[0].size for v in batch["profiles"].values())
        reserve = 3 * 8 * len(steps) * (len(batch["steps"]) + width) + 2**18
        try:
            self.file.transaction(change, verify, reserve)
        except OSError:
            self.failed = True
            raise
        self.n_file += len(steps)
        self._journaled, self._journaled_rows = [], 0
        self._journal.reset()
        self._folded_at = time.monotonic()
        self.transactions += 1

    def close(self) -> None:
        try:
            self.flush()
            self.fold()
        finally:
            self._encoder.close()
            if self._journal is not None:
                self._journal.close()
            self.file.close()
            lock = getattr(self, "_lock", None)
            if lock is not None:
                lock.release()


def provenance() -> dict:
    """Where a file came from: software and library versions, the git revision of the source
    tree where it is a checkout, the platform and the command line (root attributes)."""
    import platform
    import subprocess
    import sys

    import h5py
    import scipy

    from ..version import __version__
    out = {"software_version": __version__, "python_version": platform.python_version(),
           "numpy_version": np.__version__, "scipy_version": scipy.__version__, "h5py_version": h5py.__version__,
           "platform": platform.platform(), "command_line": " ".join(sys.argv)}
    try:
        from importlib.metadata import version
        out["rerun_version"] = version("rerun-sdk")
    except Exception:                                    # noqa: BLE001 - optional information
        out["rerun_version"] = "not installed"
    here = os.path.dirname(os.path.abspath(__file__))
    try:
        rev = subprocess.run(["git", "-C", here, "rev-parse", "HEAD"], capture_output=True, text=True,
                             timeout=5, check=False)
        dirty = subprocess.run(["git", "-C", here, "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, timeout=5, check=False)
        if rev.returncode == 0:
            out["git_revision"] = rev.stdout.strip() + ("-dirty" if dirty.stdout.strip() else "")
    except (OSError, subprocess.SubprocessError):
        pass
    out.setdefault("git_revision", "unknown (not a git checkout)")
    return out


def _describe(d, kind: str, long_name: str, units: dict) -> None:
    """CF attributes: a parseable ``units``, the description in ``long_name``; booleans stored as
    int8 are marked ``dtype = "bool"`` (xarray decodes them as booleans)."""
    d.attrs["units"] = cf_units(kind, units)
    d.attrs["long_name"] = long_name
    if kind == "bool":
        d.attrs["dtype"] = "bool"


def _build(f, scene, axes: dict, journal_id: str = "") -> None:
    """The empty history layout (module docstring), with CF attributes and HDF5 dimension scales
    (``/steps/step``, ``/profiles/step``, ``/profiles/x``, ``/profiles/ahead_r``; for several cracks
    ``/steps/tip`` and ``/steps/crack``) so that ``xarray.open_dataset(path, group="steps",
    engine="h5netcdf")`` sees named dimensions."""
    import datetime
    units = scene.units
    several = collinear(scene)
    f.attrs.update(format=FORMAT, format_version=COLLINEAR_VERSION if several else FORMAT_VERSION,
                   Conventions="CF-1.8",
                   created=datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
                   scene=scene.text, mode=scene.mode, notes="\n".join(scene.notes),
                   units_length=units["length"], units_stress=units["stress"], units_time=units["time"],
                   wall_time_s=0.0, journal_id=journal_id, **provenance())
    if several:
        f.attrs["layout"] = "collinear"
    g = f.create_group("steps")
    widths = {name: int(axes[name]) for name in SCALES if name in axes}
    for name, (dt, kind, long_name) in step_fields(scene).items():
        extra = (widths[DIMS[name]],) if name in DIMS else ()
        d = g.create_dataset(name, shape=(0, *extra), maxshape=(None, *extra), dtype=dt,
                             chunks=(256, *extra), fillvalue=-1 if name == "step" else 0)
        _describe(d, kind, long_name, units)
    step = g["step"]
    step.make_scale("step")
    for name, width in widths.items():
        d = g.create_dataset(name, data=np.arange(width), chunks=(max(width, 1),))
        _describe(d, "1", f"{name} slot of the initial layout", units)
        d.make_scale(name)
    for name, d in g.items():
        if name != "step" and name not in SCALES:
            d.dims[0].attach_scale(step)
            if name in DIMS:
                d.dims[1].attach_scale(g[DIMS[name]])
            if scene.mode == "dynamic" and name != "time":
                d.attrs["coordinates"] = "time"        # CF: xarray reads time as a coordinate
    p = f.create_group("profiles")
    pstep = p.create_dataset("step", shape=(0,), maxshape=(None,), dtype="i8", chunks=(256,), fillvalue=-1)
    _describe(pstep, "1", "step number of each profile row", units)
    pstep.make_scale("step")
    for name in ("x", "ahead_r"):
        if name not in axes:
            continue
        d = p.create_dataset(name, data=axes[name])
        _describe(d, "1", AXES[name], units)
        d.make_scale(name)
    if several:
        d = p.create_dataset("crack", data=np.arange(widths["crack"]))
        _describe(d, "1", "crack slot of the initial layout", units)
        d.make_scale("crack")
    for name, (axis, kind, long_name) in profile_fields(scene).items():
        width = axes[axis].size
        extra = (widths["crack"],) if several else ()
        d = p.create_dataset(name, shape=(0, *extra, width), maxshape=(None, *extra, width), dtype="f8",
                             chunks=(PROFILE_CHUNK, *extra, width), compression="gzip", compression_opts=4,
                             shuffle=True)
        _describe(d, kind, long_name, units)
        d.dims[0].attach_scale(pstep)
        if several:
            d.dims[1].attach_scale(p["crack"])
        d.dims[d.ndim - 1].attach_scale(p[axis])
    f.create_dataset("events", shape=(0,), maxshape=(None,), dtype=_event_dtype(), chunks=(64,))


def _batch(rows: list, profiles: list, events: list) -> dict:
    """The arrays of one batch, built once (a transaction applies them to two copies):
    ``{"steps": {name: 1-D}, "profiles": {name: 2-D}, "step": 1-D, "events": records or None}``."""
    steps = {name: np.array([r[name] for r in rows]) for name in rows[0]}
    prof = {name: np.array([q[name] for q in profiles], dtype=float) for name in profiles[0]}
    ev = np.array([(e.step, e.kind, e.half_length, e.load, e.message, e.time) for e in events],
                  dtype=_event_dtype()) if events else None
    return {"steps": steps, "profiles": prof, "step": np.asarray(steps["step"]), "events": ev}


def _merge(batches: list) -> dict:
    """One batch of consecutive batches (:func:`_batch`): the columns and profiles joined, the
    events in order, the last wall time."""
    if len(batches) == 1:
        return batches[0]
    events = [b["events"] for b in batches if b["events"] is not None]
    return {"steps": {k: np.concatenate([b["steps"][k] for b in batches]) for k in batches[0]["steps"]},
            "profiles": {k: np.concatenate([b["profiles"][k] for b in batches]) for k in batches[0]["profiles"]},
            "step": np.concatenate([b["step"] for b in batches]),
            "events": np.concatenate(events) if events else None, "wall": batches[-1]["wall"]}


def _put(group_id, name: str, n: int, values: np.ndarray) -> None:
    """Extend the dataset ``name`` of a group to ``n + len(values)`` rows and write ``values`` at
    row ``n``: h5py's low-level calls, one of each (its high-level indexing costs about 0.1 ms a
    dataset in building selections, and a transaction writes some 45 datasets twice)."""
    import h5py
    d = h5py.h5d.open(group_id, name.encode())
    shape = d.shape
    m = values.shape[0]
    d.set_extent((n + m, *shape[1:]))
    values = np.ascontiguousarray(values, dtype=d.dtype)
    fspace = d.get_space()
    fspace.select_hyperslab((n, *([0] * (len(shape) - 1))), values.shape)
    d.write(h5py.h5s.create_simple(values.shape), fspace, values)


def _append(f, n: int, batch: dict, chunks: dict | None = None) -> None:
    """Append steps ``n, n+1, ...`` of ``batch`` (:func:`_batch`) and its events to an open history
    file: one extension and one slab write per dataset, ``/steps/step`` last; a profile in ``chunks``
    (``name: [(first row, encoded chunk), ...]``, :mod:`propagate.files.chunks`) as those chunks."""
    chunks = chunks or {}
    if batch["events"] is not None:
        d = f["events"]
        full = batch["events"]
        names = d.dtype.names                  # a format-2 file, resumed, has no time column
        _put(f.id, "events", d.shape[0], full if names == full.dtype.names else full[list(names)])
    g = f["steps"]
    for name in g:
        if name != "step" and name not in SCALES:
            _put(g.id, name, n, batch["steps"][name])
    p = f["profiles"]
    for name in batch["profiles"]:
        if name in chunks:
            d = p[name]
            d.resize((n + batch["profiles"][name].shape[0], *d.shape[1:]))
            zeros = (0,) * (d.ndim - 1)
            for row, data in chunks[name]:
                d.id.write_direct_chunk((row, *zeros), data)
        else:
            _put(p.id, name, n, batch["profiles"][name])
    if "step" in p:
        _put(p.id, "step", n, batch["step"])
    _put(g.id, "step", n, batch["step"])


def _truncate(f, n: int) -> None:
    for name, d in f["steps"].items():
        if name not in SCALES:
            d.resize((n, *d.shape[1:]))
    for name in _stored_profiles(f):
        d = f["profiles"][name]
        d.resize((n, *d.shape[1:]))
    if "step" in f["profiles"]:
        f["profiles"]["step"].resize((n,))
    ev = f["events"][...]
    f["events"].resize((int(np.count_nonzero(ev["step"] < n)) if ev.size else 0,))


def _is_collinear(f) -> bool:
    return f.attrs.get("layout") in ("collinear", b"collinear")


def _stored_profiles(f) -> dict:
    """The profile fields of an open history file's layout."""
    return COLLINEAR_PROFILE_FIELDS if _is_collinear(f) else PROFILE_FIELDS


def _complete_steps(f) -> int:
    """Steps whose ``/steps/step`` entry is written (``step[i] == i``) and present in every dataset."""
    step = f["steps/step"][...]
    ok = step == np.arange(step.size)
    n = int(np.argmin(ok)) if not ok.all() else int(step.size)
    sizes = [d.shape[0] for name, d in f["steps"].items() if name not in SCALES]
    sizes += [f["profiles"][k].shape[0] for k in _stored_profiles(f)]
    return min([n] + sizes)


def _event_from_row(r) -> Event:
    def text(v):
        return v.decode() if isinstance(v, bytes) else str(v)
    time = float(r["time"]) if "time" in r.dtype.names else math.nan      # format_version 2: none
    return Event(int(r["step"]), text(r["kind"]), float(r["half_length"]), float(r["load"]), text(r["message"]),
                 time)


#: the step columns every history has: what the readers, the drivers and ``--resume`` read
REQUIRED_STEPS = ("step", "load_index", "load", "half_length", "advances", "grew", "ended", "dissipation_total")
#: a dataset may declare at most this many times the file's size (plus :data:`DECLARED_SLACK`) in
#: bytes: this writer stores every row it declares (gzip shrinks a profile of zeros a few hundred
#: times, while the file holds at least one incompressible column as long), so more is a crafted
#: file whose reading would allocate what the file never held
DECLARED_PER_BYTE = 64
DECLARED_SLACK = 2**26


def _validate_layout(f, path: str, version: int) -> None:
    """Accept only the layout this program writes: no object that
    :func:`propagate.files.probe.unsafe_object` refuses (links out, virtual or external storage, a
    dataset declaring far more than the file holds (:data:`DECLARED_PER_BYTE`), a damaged chunk
    address or stored type), 1-D numeric chunked step arrays with every required column, 2-D
    chunked profiles as wide as their axis, a resizable event table and a text ``scene``."""
    import h5py

    def bad(msg: str):
        raise HistoryError(f"{path}: not a history this program wrote ({msg}); nothing was changed")

    from .probe import unsafe_object
    size = os.path.getsize(path)
    problem = unsafe_object(f, size, DECLARED_PER_BYTE * size + DECLARED_SLACK)
    if problem is not None:
        bad(problem)
    scene = f.attrs.get("scene")
    if not isinstance(scene, (str, bytes)):
        bad("the root attribute scene is missing or not text")
    for group in ("steps", "profiles"):
        if group not in f or not isinstance(f[group], h5py.Group):
            bad(f"/{group} is missing")
    several = _is_collinear(f)
    known = {**STEP_FIELDS, **DYNAMIC_FIELDS, **{k: None for k in RENAMED}}
    if several:
        known = {**COLLINEAR_STEP_FIELDS, **COLLINEAR_DYNAMIC_FIELDS, **TIP_FIELDS, **CRACK_FIELDS,
                 **{k: ("i8",) for k in SCALES}}
    for name, d in f["steps"].items():
        ndim = 2 if several and name in DIMS else 1
        if not isinstance(d, h5py.Dataset) or d.ndim != ndim or d.dtype.kind not in "fiub" or d.chunks is None:
            bad(f"/steps/{name} is not a {ndim}-D chunked numeric array")
        if name not in known:
            bad(f"/steps/{name} is not a quantity of a history")
        if ndim == 2 and (DIMS[name] not in f["steps"] or d.shape[1] != f["steps"][DIMS[name]].shape[0]):
            bad(f"/steps/{name} is not as wide as /steps/{DIMS[name]}")
        spec = known[name]
        if spec is not None and spec[0].startswith("i") and d.dtype.kind not in "iub":
            bad(f"/steps/{name} holds {d.dtype} where a history stores integers ({spec[0]})")
    # every column this program writes (version 3 on; a dynamic history's too), and the summary's of
    # version 2 (its relative error estimate under the old name)
    required = [*REQUIRED_STEPS, "resolution", "tip_energy_flux"] if version < 3 else list(STEP_FIELDS)
    if several:
        required = [*COLLINEAR_STEP_FIELDS, *TIP_FIELDS, *CRACK_FIELDS, *SCALES]
        if f.attrs.get("mode") in ("dynamic", b"dynamic"):
            # kinetic_energy came with tip masses, after the first version-5 files: optional
            required += [k for k in COLLINEAR_DYNAMIC_FIELDS if k != "kinetic_energy"]
    elif "time" in f["steps"] or f.attrs.get("mode") in ("dynamic", b"dynamic"):
        required += list(DYNAMIC_FIELDS)
    missing = [name for name in required if name not in f["steps"]]
    if not any(k in f["steps"] for k in ("relative_error_estimate", *RENAMED)):
        missing.append("relative_error_estimate")
    if missing:
        bad(f"/steps/{missing[0]} is missing")
    for name, (axis, _, _) in _stored_profiles(f).items():
        if name not in f["profiles"] or axis not in f["profiles"]:
            bad(f"/profiles/{name} or its axis /profiles/{axis} is missing")
        d, ax = f["profiles"][name], f["profiles"][axis]
        ndim = 3 if several else 2
        if (not isinstance(d, h5py.Dataset) or d.ndim != ndim or d.dtype.kind != "f" or d.chunks is None
                or ax.ndim != 1 or d.shape[-1] != ax.shape[0]):
            bad(f"/profiles/{name} is not a chunked ({'steps x crack' if several else 'steps'} x {axis}) float "
                f"array as wide as /profiles/{axis}")
        if several and d.shape[1] != f["steps"]["crack"].shape[0]:
            bad(f"/profiles/{name} is not as wide as /steps/crack")
    ev = f.get("events")
    if not isinstance(ev, h5py.Dataset) or ev.dtype.names is None or "step" not in ev.dtype.names:
        bad("/events is not the event table")
    if ev.ndim != 1 or ev.chunks is None or ev.maxshape != (None,):
        bad("/events is not a resizable 1-D table")
    wall = f.attrs.get("wall_time_s", 0.0)
    if isinstance(wall, (bool, np.bool_)) or not isinstance(wall, (int, float, np.integer, np.floating)) \
            or not math.isfinite(float(wall)):
        bad("the root attribute wall_time_s is not a finite number")


def _text(value):
    """An attribute as stored, with text made printable: bytes and strings that hold bytes which are
    no UTF-8 (h5py keeps them as surrogates) get U+FFFD in their place."""
    if isinstance(value, bytes):
        return value.decode("utf-8", "replace")
    if isinstance(value, str):
        return value.encode("utf-8", "surrogateescape").decode("utf-8", "replace")
    return value


def _format_version(value, path: str) -> int:
    """The ``format_version`` attribute as an integer; :class:`HistoryError` unless it is a finite
    whole number (a crafted ``inf`` or ``2.5`` is refused, not rounded)."""
    if isinstance(value, np.ndarray) and value.size == 1:
        value = value.item()
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)) \
            or not math.isfinite(float(value)) or float(value) != int(value):
        raise HistoryError(f"{path}: the format_version attribute {value!r} is not a whole number")
    return int(value)


def _read(f, path: str) -> tuple:
    """Everything :func:`load` needs from an open history file."""
    fmt = f.attrs.get("format")
    if isinstance(fmt, bytes):
        fmt = fmt.decode()
    if fmt != FORMAT:
        raise HistoryError(f"{path}: HDF5 file but not a propagate history "
                           f"(root attribute format = {fmt!r}, expected {FORMAT!r})")
    version = _format_version(f.attrs.get("format_version", -1), path)
    if version > max(READABLE_VERSIONS):
        raise HistoryError(f"{path}: history format_version {version} is newer than this "
                           f"program reads ({max(READABLE_VERSIONS)}); upgrade nanofracture")
    if version < 1:
        raise HistoryError(f"{path}: missing or invalid format_version attribute")
    _validate_layout(f, path, version)
    if version not in READABLE_VERSIONS:
        raise HistoryError(f"{path}: history format_version {version} predates the energy fields of "
                           f"version {READABLE_VERSIONS[0]} (its tip_energy_flux is Irwin's value, wrong for the "
                           "surface models, and its dissipation a left-point sum): run the scene again")
    n = _complete_steps(f)
    columns = {**STEP_FIELDS, **DYNAMIC_FIELDS, **COLLINEAR_STEP_FIELDS, **COLLINEAR_DYNAMIC_FIELDS, **TIP_FIELDS,
               **CRACK_FIELDS}
    steps = {k: f["steps"][k][:n] for k in columns if k in f["steps"]}
    for old, new in RENAMED.items():                 # files written before a column was renamed
        if new not in steps and old in f["steps"]:
            steps[new] = f["steps"][old][:n]
    prof = {k: f["profiles"][k][...] for k in ("x", "ahead_r") if k in f["profiles"]}
    for k in _stored_profiles(f):
        prof[k] = f["profiles"][k][:n]
    events = [_event_from_row(r) for r in f["events"][...] if int(r["step"]) < n]
    meta = {k: _text(v) for k, v in f.attrs.items()}
    if "\ufffd" in meta.get("scene", ""):
        raise HistoryError(f"{path}: not a history this program wrote (the root attribute scene is not UTF-8 "
                           "text); nothing was changed")
    return n, steps, prof, events, meta


def load(path: str) -> History:
    """Read a history file back; :class:`HistoryError` if it is not a readable history.

    Safe while a run is writing the file (:func:`propagate.files.shadowfile.read_consistent`).
    """
    import stat

    from .shadowfile import read_consistent
    if not os.path.exists(path):
        raise HistoryError(f"history file not found: {path}")
    if os.path.isdir(path):
        raise HistoryError(f"history path is a directory: {path}")
    if not stat.S_ISREG(os.stat(path).st_mode):
        raise HistoryError(f"{path} is not a regular file (a FIFO or a device is never opened)")
    with open(path, "rb") as fh:
        if fh.read(8) != b"\x89HDF\r\n\x1a\n":
            raise HistoryError(f"{path}: not an HDF5 file")
    try:
        n, steps, prof, events, meta = read_consistent(path, lambda f: _read(f, path))
    except HistoryError:
        raise
    except (KeyError, OSError, ValueError, TypeError, RuntimeError, IndexError, AttributeError) as exc:
        # h5py reports damaged or truncated structures as any of these
        raise HistoryError(f"{path}: corrupt or truncated history ({exc})") from None
    file_rows = n
    journaled = _journal_batches(path, n, steps, prof, meta)
    if journaled:
        steps = {k: np.concatenate([v, *(b["steps"][k] for b in journaled)]) for k, v in steps.items()}
        for k in list(prof):
            if k not in ("x", "ahead_r"):
                prof[k] = np.concatenate([prof[k], *(b["profiles"][k] for b in journaled)])
        events = events + [Event(*e) for b in journaled for e in b["event_rows"]]
        meta["wall_time_s"] = float(journaled[-1]["wall"])
        n = len(steps["step"])
    scene_text = meta["scene"]
    hist = History(scene_text, steps, prof, events)
    hist.file_rows = file_rows
    hist.journaled = journaled
    hist.path = path
    hist.meta = meta
    hist.notes = [n for n in str(meta.get("notes", "")).split("\n") if n]
    ended = bool(n and steps["ended"][-1])
    hist.complete = ended
    from ..scene import SceneError, parse_scene
    try:
        scene = parse_scene(scene_text, source=f"{path}: scene attribute")
    except SceneError as exc:
        raise HistoryError(f"{path}: corrupt history, its scene does not parse ({exc})") from None
    if n and (scene.mode == "dynamic" or scene.layout is not None):
        hist.final_half_length = float(steps["half_length"][-1])
    elif n:
        hist.final_half_length = scene.a0 + (int(steps["advances"][-1]) + int(steps["grew"][-1])) * scene.da
    hist.stopped_by_admissibility = (ended and scene.on_inadmissible == "stop"
                                     and any(e.kind in ADMISSIBILITY_KINDS for e in events))
    return hist


def _journal_batches(path: str, n: int, steps: dict, prof: dict, meta: dict) -> list:
    """The journal's records that continue the file's ``n`` rows (:func:`propagate.files.journal.read`),
    as batches for :func:`_append` with their events as rows (``event_rows``) and as records
    (``events``); stopping at a gap, and refusing (:class:`HistoryError`) a whole record whose
    columns are not the file's."""
    from . import journal
    out = []
    for n0, batch, event_rows, wall in journal.read(path, meta.get("journal_id") or None):
        if n0 < n:
            continue                                  # folded already (a kill between fold and reset)
        if n0 != n or not np.array_equal(batch["step"], np.arange(n, n + len(batch["step"]))):
            break
        theirs = {**batch["steps"], **batch["profiles"]}
        ours = {k: v for k, v in {**steps, **prof}.items() if k not in ("x", "ahead_r")}
        wrong = [k for k, v in ours.items() if k not in theirs or theirs[k].shape[1:] != v.shape[1:]
                 or (theirs[k].dtype.kind == "f") != (v.dtype.kind == "f")]
        if wrong:
            raise HistoryError(f"{path}: its journal {journal.journal_path(path)} does not match the file "
                               f"(column {wrong[0]!r} missing or of another shape or type); nothing was changed")
        batch["event_rows"] = event_rows
        batch["events"] = (np.array([tuple(e) for e in event_rows], dtype=_event_dtype()) if event_rows else None)
        batch["wall"] = wall
        out.append(batch)
        n += len(batch["step"])
    return out


def check_last_row(path: str, stored: dict, recomputed: dict, keys: str) -> None:
    """The last stored row's quantities against the same quantities recomputed from the stored
    scene, bit for bit (a resumed run performs the same operations): a scene edited after its rows
    were written would continue them with other parameters.  ``keys`` names the scene keys that
    shape these quantities, for the message."""
    for name, value in recomputed.items():
        old = stored[name]
        if not (old == value or (np.isnan(old) and np.isnan(value))):
            raise HistoryError(f"{path}: its rows disagree with its scene (the last row's {name} is {old!r}, its "
                               f"scene gives {value!r}: {keys} changed after the rows were written); nothing was "
                               "changed")


ADMISSIBILITY_KINDS = ("interpenetration", "inaccurate", "near_singular", "singular_crossing")


def _ensure_parent(path: str) -> None:
    parent = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(parent):
        raise FileNotFoundError(parent)
