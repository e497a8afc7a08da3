"""Scenes: TOML files that describe one growth simulation, validated before anything runs.

Units: any consistent system (SI, or ``E = 1`` with lengths in nm).  ``gamma0``
is a force per length (= energy per area), ``gamma1`` a force, ``sigma`` and
``sigma_crit`` stresses, ``rho_Gc`` and ``gamma_s`` energies per area.  The
scaled parameters at half-length ``a`` are ``gamma0/(E a)``, ``gamma1/(E a^2)``,
``sigma/E`` (reference README, "Scaling").

Every key, its type, range and default is in :data:`propagate.scene.schema.SCHEMA`; the sections
are checked one at a time by :mod:`propagate.scene.sections`.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field, fields

import numpy as np

from . import layout, load_parts, sections
from .loading import LoadHistory
from .schema import REQUIRED, SCHEMA, STORES_ENERGY, SceneError, check_value
from .sections import Dynamics


@dataclass(frozen=True)
class Scene:
    """A validated scene (dimensional, the scene's own units)."""

    text: str
    name: str
    E: float
    nu: float
    model: str
    formulation: str
    gamma0: float
    gamma1: float
    a0: float
    da: float
    loads: np.ndarray
    criterion: str
    sigma_crit: float
    reading: str
    stress: str
    distance: float
    linearisation: str
    bulk_flux: str
    rho_Gc: float
    gamma_s: float
    max_half_length: float
    max_steps: int
    on_unstable: str
    on_inadmissible: str
    large_strain: float
    method: str
    tol: float | None
    terms: int | None
    nodes: int | None
    profile_points: int
    #: numerics.tip_states: "direct" (a solve per half-length) or "interpolated" (in a, issue 29)
    tip_states: str = "direct"
    #: whether numerics.tip_states = "auto" chose it (the loop then falls back to direct solves where
    #: the interpolants do not converge within half the direct solves)
    tip_states_auto: bool = False
    interpolation_tol: float = 1e-9
    flush_steps: int = 64
    flush_seconds: float = 2.0
    notes: tuple = field(default_factory=tuple)
    dynamics: Dynamics | None = None
    load_history: LoadHistory | None = None
    units: dict = field(default_factory=lambda: {"length": "1", "stress": "1", "time": "1"})
    #: Steigmann-Ogden stretching modulus (force/length) and bending rigidity (force*length)
    stretching: float = 0.0
    bending: float = 0.0
    #: the pair potential of the mutual body force (quasistatic.potentials.PairPotential) or None
    body_force: object = None
    #: the excess properties derived from surface.potential (quasistatic.potentials) or None
    excess: object = None
    #: what the load factor multiplies (:mod:`quasistatic.loads`): the far field unless load.pattern says
    face_load: object = None
    #: several cracks on one line or a periodic row (:class:`propagate.scene.layout.CrackLayout`);
    #: None for the one crack of a [crack] table
    layout: object = None
    #: ``[[load.parts]]`` (:mod:`propagate.scene.load_parts`): ``((FaceLoad, factors per level), ...)``,
    #: or None for one pattern; ``face_load`` and ``loads`` are then the lead part's
    load_parts: tuple | None = None
    lead_part: int = 0

    @classmethod
    def from_dict(cls, data: dict, source: str = "scene dict") -> Scene:
        """A validated scene from a dict shaped like the TOML file (sections as sub-dicts); its
        ``text`` is generated from the dict."""
        if not isinstance(data, dict):
            raise SceneError(f"{source}: a scene dict maps section names to tables, got {type(data).__name__}")
        return parse_scene(dump_toml(_plain_tree(data)), source=source)

    def __repr__(self) -> str:
        return (f"Scene({self.name or 'unnamed'!r}, mode={self.mode!r}, model={self.model!r}, "
                f"criterion={self.criterion!r}, a0={self.a0:g}, {len(self.loads)} load values, E={self.E:g}, "
                f"nu={self.nu:g})")

    def replace(self, changes: dict | None = None, /, **sections) -> Scene:
        """A validated copy with some keys changed: ``scene.replace({"surface.gamma0": 0.2})`` or
        ``scene.replace(surface={"gamma0": 0.2})``.  The new scene's ``text`` is generated from
        the changed table (the original's comments are not kept), so a stored history and
        ``--resume`` see exactly these parameters.  Use this, not ``dataclasses.replace``."""
        raw = tomllib.loads(self.text)
        for key, value in (changes or {}).items():
            section, _, name = key.rpartition(".")
            _table(raw, section, key)[name] = _plain(value)
        for section, table in sections.items():
            if not isinstance(table, dict):
                raise SceneError(f"replace: {section}= must be a dict of keys of [{section}]")
            raw.setdefault(section, {}).update({k: _plain(v) for k, v in table.items()})
        return Scene.from_dict(raw, source="Scene.replace")

    @property
    def mode(self) -> str:
        """``quasi-static`` (load levels) or ``dynamic`` (time, :mod:`propagate.drivers.dynamic`)."""
        return "dynamic" if self.dynamics is not None else "quasi-static"

    @property
    def resistance(self) -> float:
        """``rho G_c + gamma_s`` of (5.25), energy per area of one face."""
        return self.rho_Gc + self.gamma_s

    @property
    def uses_release_rate(self) -> bool:
        """``energy`` on a model with a stored energy (LEFM, constant, Steigmann-Ogden):
        ``G >= 2 (rho G_c + gamma_s)``."""
        return self.criterion == "energy" and self.model in STORES_ENERGY


def _table(raw: dict, section: str, key: str) -> dict:
    """The table a dotted key of :meth:`Scene.replace` names: the top level, a section, or one
    ``[[crack]]`` entry (``crack[1].a0``)."""
    import re
    entry = re.fullmatch(r"crack\[(\d+)\]", section)
    cracks = raw.get("crack")
    if entry:
        i = int(entry.group(1))
        if not isinstance(cracks, list) or i >= len(cracks):
            raise SceneError(f"replace: {key} names [[crack]] entry {i}, which this scene does not have")
        return cracks[i]
    if section == "crack" and isinstance(cracks, list):
        raise SceneError(f"replace: {key}: this scene has [[crack]] entries; name one, e.g. crack[0]."
                         f"{key.rpartition('.')[2]}")
    return raw.setdefault(section, {}) if section else raw


def _plain(value):
    """numpy scalars and arrays as the TOML types they stand for."""
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    return value


def _plain_tree(value):
    """:func:`_plain` through nested dicts and lists (numpy numbers anywhere in a scene dict)."""
    if isinstance(value, dict):
        return {k: _plain_tree(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain_tree(v) for v in value]
    return _plain(value)


def dump_toml(raw: dict) -> str:
    """TOML text of a scene-shaped dict (top-level keys, then one table per section)."""
    def lit(v):
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, str):
            return '"' + v.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'
        if isinstance(v, (list, tuple)):
            return "[" + ", ".join(lit(x) for x in v) + "]"
        if isinstance(v, float):
            return repr(v)
        if isinstance(v, int):
            return str(v)
        if isinstance(v, dict):
            return "{" + ", ".join(f"{k} = {lit(x)}" for k, x in v.items()) + "}"
        raise SceneError(f"a scene value must be a number, string, boolean or list, got {type(v).__name__}")
    lines = [f"{k} = {lit(v)}" for k, v in raw.items() if not isinstance(v, dict)]
    for sec, body in raw.items():
        if isinstance(body, dict):
            lines.append(f"[{sec}]")
            lines += [f"{k} = {lit(v)}" for k, v in body.items()]
    return "\n".join(lines) + "\n"


def _both_nan(a, b) -> bool:
    return isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b)


def _factor_list(factors) -> list:
    """A part's factors as a comparable list: per level, or a history's times and values."""
    if isinstance(factors, LoadHistory):
        return [factors.times.tolist(), factors.values.tolist()]
    return list(factors)


def check_text(scene: Scene) -> None:
    """Refuse a scene whose fields are not those of its text (``dataclasses.replace`` changes the
    fields only; a history would store the old text and ``--resume`` continue with it)."""
    parsed = parse_scene(scene.text, source="scene text")
    for f in fields(Scene):
        if f.name in ("text", "notes"):
            continue
        a, b = getattr(scene, f.name), getattr(parsed, f.name)
        if f.name == "load_parts" and a is not None and b is not None:
            a, b = [(p, _factor_list(f)) for p, f in a], [(p, _factor_list(f)) for p, f in b]
        same = (np.array_equal(a, b) if isinstance(a, np.ndarray) else
                (a.times.tolist(), a.values.tolist()) == (b.times.tolist(), b.values.tolist())
                if isinstance(a, LoadHistory) else a == b or _both_nan(a, b))
        if not same:
            raise SceneError(f"scene field {f.name!r} is {a!r} but its text says {b!r} (changed with "
                             "dataclasses.replace?): use Scene.replace, which validates and regenerates the text")


def parse_scene(text: str, source: str = "scene") -> Scene:
    """Parse and validate TOML ``text``; raise :class:`SceneError` naming the key."""
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise SceneError(f"{source}: not valid TOML: {exc}") from None
    except RecursionError:
        raise SceneError(f"{source}: not a scene: its tables or arrays are nested too deeply") from None
    raw, entries = layout.unfold(raw)
    raw, part_entries, lead = load_parts.unfold(raw)
    values: dict[str, dict] = {}
    for key, data in raw.items():
        if key in SCHEMA and key:
            if not isinstance(data, dict):
                raise SceneError(f"[{key}] must be a table")
        elif key not in SCHEMA[""]:
            raise SceneError(f"unknown key {key!r} (allowed: {', '.join(SCHEMA[''])} and the "
                             f"sections {', '.join(s for s in SCHEMA if s)})")
    for section, keys in SCHEMA.items():
        data = raw if section == "" else raw.get(section, {})
        if section and section not in raw and any(v[1] is REQUIRED for v in keys.values()):
            raise SceneError(f"missing section [{section}]")
        if section:
            for k in data:
                if k not in keys:
                    raise SceneError(f"unknown key {section}.{k} (allowed: {', '.join(keys)})")
        out = {}
        for k, (types, default, check, _) in keys.items():
            where = f"{section}.{k}" if section else k
            if k in data:
                out[k] = check_value(where, data[k], types, check)
            elif default is REQUIRED:
                raise SceneError(f"missing key {where}")
            else:
                out[k] = default
        values[section] = out
    if part_entries is None:
        return _assemble(text, raw, values, entries)
    try:
        return _assemble(text, raw, values, entries, (part_entries, lead))
    except SceneError as exc:
        # the lead part stood in for [load]: its keys are load.parts[lead].* (a message about the
        # parts already names them)
        message = str(exc)
        raise SceneError(message if "load.parts" in message else load_parts.named(message, lead)) from None


def _assemble(text: str, raw: dict, v: dict, entries: list | None = None, parts: tuple | None = None) -> Scene:
    """The scene from the schema-checked values ``v``, section by section (:mod:`propagate.scene.sections`);
    ``parts``: the raw ``[[load.parts]]`` and the lead's index (:mod:`propagate.scene.load_parts`)."""
    notes = []
    dynamic, loads, history = sections.mode_and_loads(v, raw)
    kind = sections.criterion(v["criterion"], raw)
    surf, derived = sections.surface_potential(v["surface"], raw, v["units"], notes)
    body = sections.body_force(v, kind, notes)
    model = sections.model(surf, kind, v["criterion"], raw, v["numerics"], body, notes)
    sections.numerics(v["numerics"], model, surf)
    cracks = layout.layout(v, entries)
    pattern = sections.face_load(v, model, kind, dynamic, several=cracks is not None)
    layout.check_supported(cracks, v, model, kind, dynamic, pattern, body)
    combined = None
    if parts is not None:
        def part_pattern(vp, m, k, d):
            part = sections.face_load(vp, m, k, d, several=cracks is not None)
            layout.check_face_load(cracks, part)
            return part
        combined = load_parts.parts(parts[0], parts[1], v, model, kind, history, loads.size, part_pattern,
                                    sections.dynamic_load if dynamic else sections.quasi_static_loads)
        if v["numerics"]["tip_states"] == "interpolated":
            raise SceneError("numerics.tip_states = \"interpolated\" is not available with load.parts; use \"direct\"")
        if dynamic:
            notes.append(f"load.parts: {len(combined)} parts; the load column and the critical load are those of the "
                         f"lead part load.parts[{parts[1]}] ({combined[parts[1]][0].describe()}), the others at each "
                         "time's factors (docs/loads.md (L17), docs/dynamics.md (D15))")
        else:
            notes.append(f"load.parts: {len(combined)} parts; the load levels and the critical load are those of the "
                         f"lead part load.parts[{parts[1]}] ({combined[parts[1]][0].describe()}), the others at each "
                         "level's factors (docs/loads.md (L17)"
                         + (", per tip (Q27) of docs/collinear_loads.md)" if cracks is not None else ")"))
    dynamics = sections.dynamics(v["dynamics"], model, kind) if dynamic else None
    if dynamic:
        sections.time_scales(v, history)
    sections.stop(v, loads, dynamic, notes)
    sections.scaled_range(v, surf, model)
    tol = sections.tolerance(v["numerics"], raw)
    crit, num = v["criterion"], v["numerics"]
    states = (("direct", True) if parts is not None or cracks is not None
              else sections.tip_states(v, model, dynamic, pattern))
    return Scene(
        text=text, name=v[""]["name"], E=float(v["material"]["E"]), nu=float(v["material"]["nu"]),
        model=model, formulation=surf["formulation"] if model == "curvature" else "n/a",
        gamma0=float(surf["gamma0"]), gamma1=float(surf["gamma1"]),
        stretching=float(surf["stretching"]), bending=float(surf["bending"]),
        a0=float(v["crack"]["a0"]), da=float(v["crack"]["da"]) if not dynamic else math.nan,
        loads=loads, criterion=kind,
        sigma_crit=float(crit["sigma_crit"] or 0.0), reading=crit["reading"], stress=crit["stress"],
        distance=float(crit["distance"] or 0.0), linearisation=crit["linearisation"],
        bulk_flux=crit["bulk_flux"],
        rho_Gc=float(crit["rho_Gc"] or 0.0), gamma_s=float(crit["gamma_s"] or 0.0),
        max_half_length=float(v["stop"]["max_half_length"]), max_steps=int(v["stop"]["max_steps"]),
        on_unstable=v["stop"]["on_unstable"], on_inadmissible=v["stop"]["on_inadmissible"],
        large_strain=float(v["stop"]["large_strain"]),
        method=num["method"], tol=tol, terms=num["terms"], nodes=num["nodes"],
        tip_states=states[0], tip_states_auto=states[1],
        interpolation_tol=float(num["interpolation_tol"]),
        profile_points=int(v["output"]["profile_points"]), flush_steps=int(v["output"]["flush_steps"]),
        flush_seconds=float(v["output"]["flush_seconds"]), notes=tuple(notes),
        dynamics=dynamics, load_history=history, units=dict(v["units"]), body_force=body,
        excess=derived, face_load=pattern, layout=cracks, load_parts=combined,
        lead_part=parts[1] if parts is not None else 0)


#: the largest scene or sweep file read: they are text of a few kilobytes
MAX_TEXT_BYTES = 2**20


def read_text(path: str, what: str = "scene") -> str:
    """The UTF-8 text of a scene (or sweep) file; :class:`SceneError` naming what is wrong.  Only a
    regular file of at most :data:`MAX_TEXT_BYTES` is read (a FIFO, a device or ``/dev/zero`` in
    its place is refused before it is opened)."""
    import os
    import stat
    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise SceneError(f"{what} file not found: {path}") from None
    except OSError as exc:
        raise SceneError(f"{what} file not readable: {path} ({exc.strerror})") from None
    if stat.S_ISDIR(st.st_mode):
        raise SceneError(f"{what} path is a directory, not a file: {path}")
    if not stat.S_ISREG(st.st_mode):
        raise SceneError(f"{what} path is not a regular file: {path}")
    if st.st_size > MAX_TEXT_BYTES:
        raise SceneError(f"{what} file {path} holds {st.st_size} bytes: a {what} is text of at most "
                         f"{MAX_TEXT_BYTES} bytes")
    try:
        with open(path, "rb") as fh:
            data = fh.read(MAX_TEXT_BYTES + 1)
    except PermissionError:
        raise SceneError(f"{what} file not readable: {path}") from None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        raise SceneError(f"{path}: not a UTF-8 text file") from None


def load_scene(path: str) -> Scene:
    """Read and validate a scene file; :class:`SceneError` on any problem."""
    return parse_scene(read_text(path), source=path)
