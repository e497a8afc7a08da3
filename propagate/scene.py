"""Scenes: TOML files that describe one growth simulation, validated before anything runs.

Units: any consistent system (SI, or ``E = 1`` with lengths in nm).  ``gamma0``
is a force per length (= energy per area), ``gamma1`` a force, ``sigma`` and
``sigma_crit`` stresses, ``rho_Gc`` and ``gamma_s`` energies per area.  The
scaled parameters at half-length ``a`` are ``gamma0/(E a)``, ``gamma1/(E a^2)``,
``sigma/E`` (reference README, "Scaling").

Every key, its type, range and default is in :data:`SCHEMA`; the README's
"Scene format" section is generated from the same table's content.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field

import numpy as np


class SceneError(ValueError):
    """A scene that cannot run; the message names the key."""


REQUIRED = object()

#: section -> key -> (types, default, check, description)
SCHEMA: dict[str, dict[str, tuple]] = {
    "": {
        "name": ((str,), "", None, "label for the run"),
        "description": ((str,), "", None, "free text"),
    },
    "material": {
        "E": ((int, float), REQUIRED, "positive", "Young's modulus"),
        "nu": ((int, float), REQUIRED, "poisson", "Poisson's ratio, -1 < nu < 0.5 (plane strain)"),
    },
    "surface": {
        "model": ((str,), "auto", ("auto", "lefm", "constant", "curvature"),
                  "surface model; auto picks the cheapest the criterion needs"),
        "formulation": ((str,), "consistent", ("consistent", "printed"),
                        "shear face condition of the curvature model"),
        "gamma0": ((int, float), 0.0, "nonnegative", "constant surface tension (force/length)"),
        "gamma1": ((int, float), 0.0, "nonnegative", "curvature coefficient (force)"),
    },
    "crack": {
        "a0": ((int, float), REQUIRED, "positive", "initial half-length"),
        "da": ((int, float), REQUIRED, "positive", "tip advance per growth increment (each tip)"),
    },
    "load": {
        "start": ((int, float), None, "finite", "first far-field stress of a ramp"),
        "stop": ((int, float), None, "finite", "last far-field stress of a ramp"),
        "steps": ((int,), None, "levels", "number of ramp levels including both ends (2..100000)"),
        "values": ((list,), None, None, "explicit non-decreasing list of far-field stresses"),
    },
    "criterion": {
        "kind": ((str,), REQUIRED, ("ccts", "energy", "griffith"), "growth criterion"),
        "sigma_crit": ((int, float), None, "positive", "ccts: critical crack-tip stress"),
        "reading": ((str,), "absolute", ("absolute", "tensile"),
                    "ccts: compare |sigma22(tip)| or the tensile sigma22(tip)"),
        "stress": ((str,), "face", ("face", "averaged"),
                   "ccts: the face-side tip stress (6.5), or sigma22 averaged over distance ahead"),
        "distance": ((int, float), None, "positive", "ccts averaged: length ahead of the tip"),
        "linearisation": ((str,), "first-order", ("first-order", "full"),
                          "energy, curvature model: (5.25) to first order in the load, or in full"),
        "rho_Gc": ((int, float), None, "nonnegative", "energy (ccts: optional, 0): rho G_c"),
        "gamma_s": ((int, float), None, "nonnegative", "energy, griffith (ccts: optional, 0): surface energy"),
    },
    "stop": {
        "max_half_length": ((int, float), REQUIRED, "positive", "stop when a reaches this"),
        "max_steps": ((int,), 10000, "steps", "stop after this many steps (1..10^7)"),
        "on_unstable": ((str,), "continue", ("continue", "stop"), "what unstable growth does"),
        "on_inadmissible": ((str,), "stop", ("stop", "continue"),
                            "what an admissibility event does (stop: exit code 1)"),
        "large_strain": ((int, float), 0.05, "positive",
                         "a large_strain event when a finite tip strain exceeds this"),
    },
    "numerics": {
        "method": ((str,), "auto", ("auto", "closed-form", "chebyshev", "spectral", "galerkin", "spline"),
                   "static method"),
        "tol": ((int, float), 1e-8, "tol", "relative tolerance on the tip quantity"),
        "terms": ((int,), None, "resolution", "fixed series resolution instead of tol"),
        "nodes": ((int,), None, "resolution", "fixed spline resolution instead of tol"),
    },
    "output": {
        "profile_points": ((int,), 101, "points", "reference points per stored face profile (3..10001)"),
    },
}


def _check(where: str, value, types, check):
    if isinstance(value, bool) or not isinstance(value, types):
        names = "/".join("number" if t in (int, float) else t.__name__ for t in types)
        names = "integer" if types == (int,) else names
        raise SceneError(f"{where} must be a {names}, got {value!r}")
    if isinstance(check, tuple):
        if value not in check:
            raise SceneError(f"{where} must be one of {', '.join(check)}; got {value!r}")
        return value
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        if not math.isfinite(value):
            raise SceneError(f"{where} must be finite, got {value!r}")
        bad = {
            "positive": value <= 0, "nonnegative": value < 0,
            "poisson": not -1 < value < 0.5, "levels": not 2 <= value <= 100000,
            "steps": not 1 <= value <= 10**7, "tol": not 0 < value < 1,
            "resolution": not 1 <= value <= 4096, "points": not 3 <= value <= 10001,
        }.get(check, False)
        if bad:
            allowed = {"positive": "> 0", "nonnegative": ">= 0", "poisson": "in (-1, 0.5)",
                       "levels": "in 2..100000", "steps": "in 1..10^7", "tol": "in (0, 1)",
                       "resolution": "in 1..4096", "points": "in 3..10001"}[check]
            raise SceneError(f"{where} must be {allowed}, got {value!r}")
    return value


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
    notes: tuple = field(default_factory=tuple)

    @property
    def resistance(self) -> float:
        """``rho G_c + gamma_s`` of (5.25), energy per area of one face."""
        return self.rho_Gc + self.gamma_s

    @property
    def uses_release_rate(self) -> bool:
        """``energy`` on a model with a stored energy (LEFM, constant): ``G >= 2 (rho G_c + gamma_s)``."""
        return self.criterion == "energy" and self.model in ("lefm", "constant")


def parse_scene(text: str, source: str = "scene") -> Scene:
    """Parse and validate TOML ``text``; raise :class:`SceneError` naming the key."""
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise SceneError(f"{source}: not valid TOML: {exc}") from None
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
                out[k] = _check(where, data[k], types, check)
            elif default is REQUIRED:
                raise SceneError(f"missing key {where}")
            else:
                out[k] = default
        values[section] = out
    return _assemble(text, raw, values)


def _assemble(text: str, raw: dict, v: dict) -> Scene:
    load, crit, surf, num = v["load"], v["criterion"], v["surface"], v["numerics"]
    notes = []
    ramp = [load[k] is not None for k in ("start", "stop", "steps")]
    if load["values"] is not None:
        if any(ramp):
            raise SceneError("load: give either values or start/stop/steps, not both")
        vals = load["values"]
        if not vals:
            raise SceneError("load.values must not be empty")
        for i, s in enumerate(vals):
            _check(f"load.values[{i}]", s, (int, float), "finite")
        loads = np.array(vals, dtype=float)
        if np.any(np.diff(loads) < 0):
            raise SceneError("load.values must be non-decreasing (a load ramp)")
    else:
        if not all(ramp):
            missing = [k for k, r in zip(("start", "stop", "steps"), ramp) if not r]
            raise SceneError(f"missing key load.{missing[0]} (a ramp needs start, stop and steps, "
                             "or give load.values)")
        if load["stop"] < load["start"]:
            raise SceneError("load.stop must be >= load.start (a load ramp)")
        loads = np.linspace(load["start"], load["stop"], load["steps"])
    if np.any(loads < 0):
        raise SceneError("load: far-field stresses must be >= 0 (a closing load makes the faces "
                         "interpenetrate in the linear model)")

    kind = crit["kind"]
    need = {"ccts": ("sigma_crit",), "energy": ("rho_Gc", "gamma_s"), "griffith": ("gamma_s",)}[kind]
    for k in need:
        if crit[k] is None:
            raise SceneError(f"missing key criterion.{k} (criterion {kind!r} needs it)")
    for k in ("sigma_crit", "reading", "stress", "distance"):
        if kind != "ccts" and k in raw.get("criterion", {}):
            raise SceneError(f"criterion.{k} is a key of criterion 'ccts', not {kind!r}")
    if kind != "energy" and "linearisation" in raw.get("criterion", {}):
        raise SceneError(f"criterion.linearisation is a key of criterion 'energy', not {kind!r}")
    if kind == "ccts" and crit["stress"] == "averaged" and crit["distance"] is None:
        raise SceneError("missing key criterion.distance (criterion 'ccts' with stress = "
                         "\"averaged\" averages sigma22 over this length ahead of the tip; > 0)")
    if kind == "ccts" and crit["stress"] == "face" and crit["distance"] is not None:
        raise SceneError("criterion.distance goes with criterion.stress = \"averaged\"")
    if kind == "ccts" and crit["stress"] == "averaged" and "reading" in raw.get("criterion", {}):
        raise SceneError("criterion.reading is a choice of the face-side stress (stress = \"face\"); "
                         "the averaged stress ahead is compared signed")
    if kind == "griffith" and crit["rho_Gc"] is not None:
        raise SceneError("criterion.rho_Gc is not a key of criterion 'griffith' (G against 2 gamma_s)")

    model = surf["model"]
    if model == "auto":
        by_params = "curvature" if surf["gamma1"] > 0 else ("constant" if surf["gamma0"] > 0 else "lefm")
        if kind == "griffith":
            model, why = "lefm", "energy release rate is the LEFM one"
        elif kind == "ccts" and crit["stress"] == "face":
            model, why = "curvature", "face-side tip stress (6.5) is finite"
        else:
            model, why = by_params, ("surface parameters are those given: "
                                     + {"curvature": "gamma1 > 0", "constant": "gamma1 = 0, gamma0 > 0",
                                        "lefm": "gamma0 = gamma1 = 0"}[by_params])
        notes.append(f"model auto: picked {model!r} (the cheapest model whose {why})")
    if kind == "ccts" and crit["stress"] == "face" and model in ("lefm", "constant"):
        raise SceneError(f"criterion 'ccts' with the face-side tip stress (6.5) needs model 'curvature'; "
                         f"model {model!r} makes it singular (use criterion.stress = \"averaged\" with a "
                         "distance, finite for every model)")
    if kind == "energy" and model == "curvature" and surf["gamma1"] > 0:
        notes.append("criterion 'energy' on the curvature model is (5.25) as the dissertation states it: "
                     "the model stores no energy (not reciprocal), so its driving force is not backed "
                     "by released elastic energy (docs/energy.md)")
    if kind == "energy" and model in ("lefm", "constant") and "linearisation" in raw.get("criterion", {}):
        raise SceneError(f"criterion.linearisation is a choice of (5.25) on model 'curvature'; on "
                         f"{model!r} the criterion is G >= 2 (rho_Gc + gamma_s), exact")
    if kind == "griffith" and model != "lefm":
        raise SceneError(f"criterion 'griffith' is the LEFM baseline: surface.model must be 'lefm' or "
                         f"'auto', got {model!r}")
    if model == "curvature" and surf["gamma1"] <= 0:
        raise SceneError("surface.gamma1 must be > 0 for model 'curvature'")
    if model == "constant" and surf["gamma0"] <= 0:
        raise SceneError("surface.gamma0 must be > 0 for model 'constant'")
    if model == "lefm" and (surf["gamma0"] or surf["gamma1"]):
        raise SceneError("model 'lefm' has no surface tension: surface.gamma0 and surface.gamma1 must be 0")
    if model == "constant" and surf["gamma1"]:
        raise SceneError("surface.gamma1 is not a parameter of model 'constant'")
    if model != "curvature" and "formulation" in raw.get("surface", {}):
        raise SceneError("surface.formulation is a choice of model 'curvature' only")

    from quasistatic.solve import METHODS
    method = num["method"]
    if method not in METHODS[model]:
        raise SceneError(f"numerics.method {method!r} is not a method of model {model!r} "
                         f"(allowed: {', '.join(METHODS[model])})")
    if num["nodes"] is not None and method != "spline":
        raise SceneError("numerics.nodes is the resolution of method 'spline'; set numerics.method = "
                         "\"spline\" or use numerics.terms")
    if num["terms"] is not None and method not in ("auto", "chebyshev", "spectral", "galerkin"):
        raise SceneError(f"numerics.terms is not a parameter of method {method!r}")
    if num["terms"] is not None and model == "lefm":
        raise SceneError("numerics.terms: model 'lefm' is solved in closed form")
    if method == "spline" and num["nodes"] is not None and num["nodes"] < 4:
        raise SceneError(f"numerics.nodes must be >= 4, got {num['nodes']}")
    if v["stop"]["max_half_length"] < v["crack"]["a0"]:
        raise SceneError("stop.max_half_length must be >= crack.a0")
    fixed = [k for k in ("terms", "nodes") if num[k] is not None]
    if len(fixed) == 2:
        raise SceneError("numerics: give terms or nodes, not both")
    tol = None if fixed else float(num["tol"])
    if fixed and "tol" in raw.get("numerics", {}):
        raise SceneError(f"numerics: give tol or {fixed[0]}, not both")
    return Scene(
        text=text, name=v[""]["name"], E=float(v["material"]["E"]), nu=float(v["material"]["nu"]),
        model=model, formulation=surf["formulation"] if model == "curvature" else "n/a",
        gamma0=float(surf["gamma0"]), gamma1=float(surf["gamma1"]),
        a0=float(v["crack"]["a0"]), da=float(v["crack"]["da"]), loads=loads, criterion=kind,
        sigma_crit=float(crit["sigma_crit"] or 0.0), reading=crit["reading"], stress=crit["stress"],
        distance=float(crit["distance"] or 0.0), linearisation=crit["linearisation"],
        rho_Gc=float(crit["rho_Gc"] or 0.0), gamma_s=float(crit["gamma_s"] or 0.0),
        max_half_length=float(v["stop"]["max_half_length"]), max_steps=int(v["stop"]["max_steps"]),
        on_unstable=v["stop"]["on_unstable"], on_inadmissible=v["stop"]["on_inadmissible"],
        large_strain=float(v["stop"]["large_strain"]),
        method=num["method"], tol=tol, terms=num["terms"], nodes=num["nodes"],
        profile_points=int(v["output"]["profile_points"]), notes=tuple(notes))


def load_scene(path: str) -> Scene:
    """Read and validate a scene file; :class:`SceneError` on any problem."""
    try:
        with open(path, "rb") as fh:
            data = fh.read()
    except FileNotFoundError:
        raise SceneError(f"scene file not found: {path}") from None
    except IsADirectoryError:
        raise SceneError(f"scene path is a directory, not a file: {path}") from None
    except PermissionError:
        raise SceneError(f"scene file not readable: {path}") from None
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        raise SceneError(f"{path}: not a UTF-8 text file") from None
    return parse_scene(text, source=path)
