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
from dataclasses import dataclass, field, fields

import numpy as np

from .loading import LoadHistory


class SceneError(ValueError):
    """A scene that cannot run; the message names the key."""


REQUIRED = object()
#: models with a stored energy (reciprocal): their compliance-type G is the released energy
STORES_ENERGY = ("lefm", "constant", "steigmann-ogden")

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
        "model": ((str,), "auto", ("auto", "lefm", "constant", "curvature", "steigmann-ogden"),
                  "surface model; auto picks the cheapest the criterion needs"),
        "formulation": ((str,), "consistent", ("consistent", "printed"),
                        "shear face condition of the curvature model"),
        "gamma0": ((int, float), 0.0, "nonnegative", "constant surface tension (force/length)"),
        "gamma1": ((int, float), 0.0, "nonnegative", "curvature coefficient (force)"),
        "stretching": ((int, float), 0.0, "nonnegative",
                       "steigmann-ogden: surface stretching modulus lambda_s + 2 mu_s (force/length)"),
        "bending": ((int, float), 0.0, "nonnegative", "steigmann-ogden: bending rigidity (force*length)"),
        "potential": ((dict,), None, None,
                      ("pair potential {kind = \"lennard-jones\"|\"morse\"|\"exponential\", ...} (scene "
                       "units: energy = stress*length^3): gamma0 from (2.61), gamma1 from (2.65) instead "
                       "of giving them")),
    },
    "body_force": {
        "potential": ((dict,), None, None,
                      ("pair potential of the mutual body force of Section 3.5, (3.100)-(3.110) "
                       "(criterion ccts with the face-side stress, model curvature)")),
    },
    "crack": {
        "a0": ((int, float), REQUIRED, "positive", "initial half-length"),
        "da": ((int, float), None, "positive",
               "quasi-static: tip advance per growth increment (each tip); required there"),
    },
    "load": {
        "start": ((int, float), None, "finite", "first far-field stress of a ramp"),
        "stop": ((int, float), None, "finite", "last far-field stress of a ramp"),
        "steps": ((int,), None, "levels", "number of ramp levels including both ends (2..100000)"),
        "values": ((list,), None, None, ("quasi-static: non-decreasing list of far-field stresses; "
                   "dynamic: the stresses at load.times (piecewise linear in time)")),
        "times": ((list,), None, None, "dynamic: strictly increasing times of load.values (time unit)"),
        "rate": ((int, float), None, "finite", "dynamic: sigma = start + rate t for 0 <= t <= duration"),
        "duration": ((int, float), None, "positive", "dynamic: length of the load.rate history"),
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
        "bulk_flux": ((str,), "included", ("included", "omitted"),
                      ("energy, curvature model: add the bulk flux into the tip (E8) to (5.25), or "
                      "omit it as Lemma 2 does")),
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
    "units": {
        "length": ((str,), "1", "unit", "unit of lengths (a0, da, gamma1/gamma0, ...), e.g. m or nm; 1: scaled"),
        "stress": ((str,), "1", "unit", "unit of E, loads and stresses, e.g. Pa; 1: in units of E (E = 1)"),
        "time": ((str,), "1", "unit", "unit of time (dynamic runs: load.times), e.g. s"),
    },
    "dynamics": {
        "mode": ((str,), "quasi-static", ("quasi-static", "dynamic"),
                 "growth in load levels (rate-independent) or in time (tip equation of motion)"),
        "density": ((int, float), None, "positive", "dynamic: bulk mass density (wave speeds, c_R)"),
        "tip_mass": ((int, float), 0.0, "nonnegative", "dynamic: rho^(c), tip mass per thickness (5.7)"),
        "surface_density": ((int, float), 0.0, "nonnegative",
                            "dynamic: rho^(sigma), surface mass density per face (5.7)"),
        "kinetics": ((str,), "linear", ("linear", "rate-independent"),
                     "dynamic: D = v^2 / M (linear) or D = 0 beyond the resistance"),
        "mobility": ((int, float), None, "positive", "dynamic, linear kinetics: M, speed per driving force"),
        "bulk_inertia": ((str,), "quasi-static", ("quasi-static", "freund"),
                         "dynamic: static bulk, or Freund's G (1 - v/c_R) (LEFM only)"),
        "speed_threshold": ((int, float), 0.3, "fraction",
                            "dynamic: a fast_crack event when v / c_R passes this, in (0, 1]"),
        "rtol": ((int, float), 1e-8, "tol", "dynamic: solve_ivp relative tolerance"),
        "atol": ((int, float), 1e-14, "positive", "dynamic: solve_ivp absolute tolerance (length units)"),
        "integrator": ((str,), "DOP853", ("DOP853", "RK45", "Radau", "BDF", "LSODA"),
                       "dynamic: scipy.integrate.solve_ivp method"),
        "outputs": ((int,), 201, "outputs", "dynamic: output times, uniform in time (2..100000)"),
        "interpolation_tol": ((int, float), 1e-9, "tol",
                              "dynamic: relative accuracy of the tip-state interpolants in a"),
    },
    "numerics": {
        "method": ((str,), "auto", ("auto", "closed-form", "chebyshev", "spectral", "galerkin", "spline", "hp"),
                   "static method"),
        "tol": ((int, float), 1e-8, "tol", "relative tolerance on the tip quantity"),
        "terms": ((int,), None, "resolution", "fixed series resolution instead of tol"),
        "nodes": ((int,), None, "resolution", "fixed spline resolution instead of tol"),
    },
    "output": {
        "profile_points": ((int,), 101, "points", "reference points per stored face profile (3..10001)"),
        "flush_steps": ((int,), 64, "count", "history rows per write transaction (1..100000)"),
        "flush_seconds": ((int, float), 2.0, "positive", "longest time between write transactions"),
    },
}


def _check(where: str, value, types, check):
    if isinstance(value, bool) or not isinstance(value, types):
        names = "/".join("number" if t in (int, float) else t.__name__ for t in types)
        names = "integer" if types == (int,) else names
        article = "an" if names[0] in "aeiou" else "a"
        raise SceneError(f"{where} must be {article} {names}, got {value!r}")
    if check == "unit":
        if not value.strip() or any(c in value for c in "\n\r\t") or len(value) > 40:
            raise SceneError(f"{where} must be a unit string such as \"m\", \"Pa\", \"s\" or \"1\", "
                             f"got {value!r}")
        return value.strip()
    if isinstance(check, tuple):
        if value not in check:
            raise SceneError(f"{where} must be one of {', '.join(check)}; got {value!r}")
        return value
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        if isinstance(value, int) and abs(value) > 10**300:
            raise SceneError(f"{where} is too large ({len(str(abs(value)))} digits): at most 1e300")
        if not math.isfinite(value):
            raise SceneError(f"{where} must be finite, got {value!r}")
        if value != 0 and not 1e-300 <= abs(value) <= 1e300:
            raise SceneError(f"{where} must be 0 or of magnitude in [1e-300, 1e300], got {value!r}")
        bad = {
            "positive": value <= 0, "nonnegative": value < 0,
            "poisson": not -1 < value < 0.5, "levels": not 2 <= value <= 100000,
            "steps": not 1 <= value <= 10**7, "tol": not 0 < value < 1,
            "resolution": not 1 <= value <= 4096, "points": not 3 <= value <= 10001,
            "fraction": not 0 < value <= 1, "outputs": not 2 <= value <= 100000,
            "count": not 1 <= value <= 100000,
        }.get(check, False)
        if bad:
            allowed = {"positive": "> 0", "nonnegative": ">= 0", "poisson": "in (-1, 0.5)",
                       "levels": "in 2..100000", "steps": "in 1..10^7", "tol": "in (0, 1)",
                       "resolution": "in 1..4096", "points": "in 3..10001", "fraction": "in (0, 1]",
                       "outputs": "in 2..100000", "count": "in 1..100000"}[check]
            raise SceneError(f"{where} must be {allowed}, got {value!r}")
    return value


@dataclass(frozen=True)
class Dynamics:
    """The ``[dynamics]`` section of a dynamic scene (scene units; ``mobility = inf`` for
    rate-independent kinetics).  Equations: ``docs/dynamics.md``."""

    density: float
    tip_mass: float
    surface_density: float
    kinetics: str
    mobility: float
    bulk_inertia: str
    speed_threshold: float
    rtol: float
    atol: float
    integrator: str
    outputs: int
    interpolation_tol: float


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

    @classmethod
    def from_dict(cls, data: dict, source: str = "scene dict") -> Scene:
        """A validated scene from a dict shaped like the TOML file (sections as sub-dicts); its
        ``text`` is generated from the dict."""
        if not isinstance(data, dict):
            raise SceneError(f"{source}: a scene dict maps section names to tables, got {type(data).__name__}")
        return parse_scene(dump_toml(data), source=source)

    def replace(self, changes: dict | None = None, /, **sections) -> Scene:
        """A validated copy with some keys changed: ``scene.replace({"surface.gamma0": 0.2})`` or
        ``scene.replace(surface={"gamma0": 0.2})``.  The new scene's ``text`` is generated from
        the changed table (the original's comments are not kept), so a stored history and
        ``--resume`` see exactly these parameters.  Use this, not ``dataclasses.replace``."""
        raw = tomllib.loads(self.text)
        for key, value in (changes or {}).items():
            section, _, name = key.rpartition(".")
            (raw.setdefault(section, {}) if section else raw)[name] = _plain(value)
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


def _plain(value):
    """numpy scalars and arrays as the TOML types they stand for."""
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    return value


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


def check_text(scene: Scene) -> None:
    """Refuse a scene whose fields are not those of its text (``dataclasses.replace`` changes the
    fields only; a history would store the old text and ``--resume`` continue with it)."""
    parsed = parse_scene(scene.text, source="scene text")
    for f in fields(Scene):
        if f.name in ("text", "notes"):
            continue
        a, b = getattr(scene, f.name), getattr(parsed, f.name)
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


def _quasi_static_loads(load: dict) -> np.ndarray:
    ramp = [load[k] is not None for k in ("start", "stop", "steps")]
    for k in ("times", "rate", "duration"):
        if load[k] is not None:
            raise SceneError(f"load.{k} is a key of dynamics.mode = \"dynamic\" (a load history in "
                             "time); the quasi-static loop takes load.values or start/stop/steps")
    if load["values"] is not None:
        if any(ramp):
            raise SceneError("load: give either values or start/stop/steps, not both")
        loads = _load_values(load["values"], "load.values")
        if np.any(np.diff(loads) < 0):
            raise SceneError("load.values must be non-decreasing (a load ramp)")
        if np.any(loads < 0):
            raise SceneError("load: far-field stresses must be >= 0 (a closing load makes the faces "
                             "interpenetrate in the linear model)")
        return loads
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
    return loads


def _load_values(vals: list, where: str) -> np.ndarray:
    if not vals:
        raise SceneError(f"{where} must not be empty")
    for i, s in enumerate(vals):
        _check(f"{where}[{i}]", s, (int, float), "finite")
    return np.array(vals, dtype=float)


def _dynamic_load(load: dict) -> LoadHistory:
    for k in ("stop", "steps"):
        if load[k] is not None:
            raise SceneError(f"load.{k} is a key of the quasi-static ramp; dynamics.mode = \"dynamic\" "
                             "takes load.times with load.values, or load.rate with load.duration")
    pts, rate = load["times"] is not None or load["values"] is not None, load["rate"] is not None
    if pts and (rate or load["duration"] is not None or load["start"] is not None):
        raise SceneError("load: give either times and values, or rate and duration (and start), not both")
    if pts:
        if load["times"] is None or load["values"] is None:
            missing = "times" if load["times"] is None else "values"
            raise SceneError(f"missing key load.{missing} (a load history gives load.times and "
                             "load.values of the same length)")
        times, values = _load_values(load["times"], "load.times"), _load_values(load["values"], "load.values")
        if times.size != values.size:
            raise SceneError(f"load.times and load.values must have the same length, got "
                             f"{times.size} and {values.size}")
        if times.size < 2:
            raise SceneError("load.times must hold at least two points (a history from the first to the last)")
        if np.any(np.diff(times) <= 0):
            raise SceneError("load.times must be strictly increasing")
        hist = LoadHistory(times, values)
    else:
        if not rate or load["duration"] is None:
            missing = "rate" if not rate else "duration"
            raise SceneError(f"missing key load.{missing} (a dynamic load history is load.times with "
                             "load.values, or load.rate with load.duration)")
        hist = LoadHistory.ramp(float(load["start"] or 0.0), float(load["rate"]), float(load["duration"]))
    if np.any(hist.values < 0):
        raise SceneError("load: far-field stresses must be >= 0 at every time (a closing load makes the "
                         "faces interpenetrate in the linear model)")
    return hist


def _dynamics(dyn: dict, raw_dyn: dict, model: str, kind: str) -> Dynamics:
    if dyn["density"] is None:
        raise SceneError("missing key dynamics.density (the bulk density gives the wave speeds and c_R)")
    if kind == "ccts":
        raise SceneError("dynamics.mode = \"dynamic\" needs an energy criterion (criterion.kind = "
                         "\"energy\" or \"griffith\"): the tip equation of motion balances energies "
                         "(docs/dynamics.md); criterion 'ccts' is a stress criterion")
    if dyn["kinetics"] == "linear" and dyn["mobility"] is None:
        raise SceneError("missing key dynamics.mobility (kinetics \"linear\": D = v^2 / M needs M > 0)")
    if dyn["kinetics"] == "rate-independent" and dyn["mobility"] is not None:
        raise SceneError("dynamics.mobility is a parameter of kinetics \"linear\", not \"rate-independent\"")
    if dyn["bulk_inertia"] == "freund" and model != "lefm":
        raise SceneError(f"dynamics.bulk_inertia = \"freund\" is Freund's LEFM equation of motion; model "
                         f"{model!r} has a static bulk here (bulk_inertia = \"quasi-static\")")
    if (dyn["kinetics"] == "rate-independent" and dyn["bulk_inertia"] != "freund"
            and dyn["tip_mass"] == 0 and dyn["surface_density"] == 0):
        raise SceneError("kinetics \"rate-independent\" with no tip mass, no surface mass and a static "
                         "bulk has no speed limit (the crack jumps): give dynamics.mobility with kinetics "
                         "\"linear\", a mass, bulk_inertia = \"freund\" (LEFM), or use the quasi-static mode")
    return Dynamics(
        density=float(dyn["density"]), tip_mass=float(dyn["tip_mass"]),
        surface_density=float(dyn["surface_density"]), kinetics=dyn["kinetics"],
        mobility=float(dyn["mobility"]) if dyn["mobility"] is not None else math.inf,
        bulk_inertia=dyn["bulk_inertia"], speed_threshold=float(dyn["speed_threshold"]),
        rtol=float(dyn["rtol"]), atol=float(dyn["atol"]), integrator=dyn["integrator"],
        outputs=int(dyn["outputs"]), interpolation_tol=float(dyn["interpolation_tol"]))


def _assemble(text: str, raw: dict, v: dict) -> Scene:
    load, crit, surf, num = v["load"], v["criterion"], v["surface"], v["numerics"]
    notes = []
    dynamic = v["dynamics"]["mode"] == "dynamic"
    raw_dyn = raw.get("dynamics", {})
    if not dynamic:
        extra = [k for k in raw_dyn if k != "mode"]
        if extra:
            raise SceneError(f"dynamics.{extra[0]} is a key of dynamics.mode = \"dynamic\"; this scene "
                             "runs the quasi-static loop (the default)")
        if v["crack"]["da"] is None:
            raise SceneError("missing key crack.da (the quasi-static loop advances the tips by da)")
        loads = _quasi_static_loads(load)
        history = None
    else:
        if v["crack"]["da"] is not None:
            raise SceneError("crack.da is the increment of the quasi-static loop; the dynamic mode "
                             "integrates the tip equation of motion in time")
        for k in ("max_steps", "on_unstable"):
            if k in raw.get("stop", {}):
                raise SceneError(f"stop.{k} is a key of the quasi-static loop (dynamic runs write "
                                 "dynamics.outputs rows and have no load levels)")
        history = _dynamic_load(load)
        loads = history.values

    kind = crit["kind"]
    need = {"ccts": ("sigma_crit",), "energy": ("rho_Gc", "gamma_s"), "griffith": ("gamma_s",)}[kind]
    for k in need:
        if crit[k] is None:
            raise SceneError(f"missing key criterion.{k} (criterion {kind!r} needs it)")
    for k in ("sigma_crit", "reading", "stress", "distance"):
        if kind != "ccts" and k in raw.get("criterion", {}):
            raise SceneError(f"criterion.{k} is a key of criterion 'ccts', not {kind!r}")
    for k in ("linearisation", "bulk_flux"):
        if kind != "energy" and k in raw.get("criterion", {}):
            raise SceneError(f"criterion.{k} is a key of criterion 'energy', not {kind!r}")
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

    derived = None
    if surf["potential"] is not None:
        for k in ("gamma0", "gamma1"):
            if k in raw.get("surface", {}):
                raise SceneError(f"surface.{k} and surface.potential: give the surface parameters or the "
                                 "potential they are derived from, not both")
        from quasistatic.potentials import excess_properties, make_potential
        try:
            pot = make_potential(surf["potential"], "surface.potential")
        except ValueError as exc:
            raise SceneError(str(exc)) from None
        derived = excess_properties(pot)
        surf = dict(surf, gamma0=derived.gamma0.value, gamma1=derived.gamma1.value)
        for k in ("gamma0", "gamma1"):
            m = getattr(derived, k)
            if not m.value > 0:
                raise SceneError(f"surface.potential gives {k} = {m.value:.4g} <= 0 ((2.61), (2.65)): "
                                 "this potential has no positive surface tension; check its constants")
        notes.append(f"surface.potential ({pot.kind}): gamma0 = {derived.gamma0.value:.6g} "
                     f"(+- {derived.gamma0.error:.1e}) by (2.61), gamma1 = {derived.gamma1.value:.6g} "
                     f"(+- {derived.gamma1.error:.1e}) by (2.65), Phi0 = {derived.phi0.value:.6g} by (2.51) "
                     f"[units: gamma0 {v['units']['stress']}*{v['units']['length']}, gamma1 "
                     f"{v['units']['stress']}*{v['units']['length']}^2]")
    body = None
    if v["body_force"]["potential"] is not None:
        from quasistatic.potentials import make_potential
        try:
            body = make_potential(v["body_force"]["potential"], "body_force.potential")
        except ValueError as exc:
            raise SceneError(str(exc)) from None
        if kind != "ccts" or crit["stress"] != "face":
            raise SceneError("body_force.potential goes with criterion 'ccts' and the face-side tip stress "
                             "(6.5): the energy quantities and the stress ahead are not derived for the "
                             "body-force model (docs/potentials.md)")
        width = body.length_scale / max(v["stop"]["max_half_length"], v["crack"]["a0"])
        from quasistatic.models.bodyforce import MIN_WIDTH
        if width < MIN_WIDTH:
            raise SceneError(f"body_force.potential: its length scale is {width:.2e} of the largest "
                             f"half-length, below the {MIN_WIDTH:g} the body-force quadrature resolves")
        if num["method"] not in ("auto", "galerkin", "spectral"):
            raise SceneError("numerics.method with body_force.potential must be auto, galerkin or spectral")
        notes.append(f"body force: {body.kind} potential (Section 3.5), kernel range "
                     f"{body.length_scale:g} {v['units']['length']}")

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
    so_keys = [k for k in ("stretching", "bending") if k in raw.get("surface", {})]
    if so_keys and model != "steigmann-ogden":
        raise SceneError(f"surface.{so_keys[0]} is a parameter of model 'steigmann-ogden'")
    if model == "steigmann-ogden":
        if surf["gamma1"]:
            raise SceneError("surface.gamma1 is not a parameter of model 'steigmann-ogden' (its curvature "
                             "term is surface.bending)")
        if surf["gamma0"] <= 0 and surf["bending"] <= 0:
            raise SceneError("model 'steigmann-ogden' needs surface.gamma0 > 0 or surface.bending > 0")
        if kind == "ccts" and crit["stress"] == "averaged":
            raise SceneError("criterion.stress = \"averaged\" is not available for model 'steigmann-ogden' "
                             "(use the face-side stress or criterion 'energy')")
        if kind == "griffith":
            raise SceneError("criterion 'griffith' is the LEFM baseline, not for model 'steigmann-ogden'")
        if num["method"] != "auto" or num["nodes"] is not None:
            raise SceneError("model 'steigmann-ogden' has one method: numerics.method must be auto "
                             "(numerics.terms or tol set its resolution)")
        if body is not None:
            raise SceneError("body_force.potential is not available with model 'steigmann-ogden'")
    if kind == "ccts" and crit["stress"] == "face" and model in ("lefm", "constant"):
        raise SceneError(f"criterion 'ccts' with the face-side tip stress (6.5) needs model 'curvature'; "
                         f"model {model!r} makes it singular (use criterion.stress = \"averaged\" with a "
                         "distance, finite for every model)")
    if kind == "energy" and model == "steigmann-ogden":
        notes.append("criterion 'energy' on model 'steigmann-ogden': the model stores energy, so G = released "
                     "energy (compliance plus the far-field stretch of the faces, docs/steigmann_ogden.md (S10)) "
                     "against 2 (rho_Gc + gamma_s)")
    if kind == "energy" and model == "curvature" and surf["gamma1"] > 0:
        notes.append("criterion 'energy' on the curvature model is (5.25) as the dissertation states it: "
                     "the model stores no energy (not reciprocal), so its driving force is not backed "
                     "by released elastic energy (docs/energy.md)")
    for k in ("linearisation", "bulk_flux"):
        if kind == "energy" and model in STORES_ENERGY and k in raw.get("criterion", {}):
            raise SceneError(f"criterion.{k} is a choice of (5.25) on model 'curvature'; on "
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
    if model != "steigmann-ogden" and method not in METHODS[model]:
        raise SceneError(f"numerics.method {method!r} is not a method of model {model!r} "
                         f"(allowed: {', '.join(METHODS[model])})")
    if model == "curvature" and method == "hp" and surf.get("formulation", "consistent") != "consistent":
        raise SceneError("numerics.method 'hp' of model 'curvature' solves surface.formulation 'consistent' "
                         "only (the printed operator's k* oscillations span the crack); use 'galerkin'")
    if num["nodes"] is not None and method != "spline":
        raise SceneError("numerics.nodes is the resolution of method 'spline'; set numerics.method = "
                         "\"spline\" or use numerics.terms")
    if num["terms"] is not None and method not in ("auto", "chebyshev", "spectral", "galerkin", "hp"):
        raise SceneError(f"numerics.terms is not a parameter of method {method!r}")
    if num["terms"] is not None and model == "steigmann-ogden" and not 4 <= num["terms"] <= 512:
        raise SceneError(f"numerics.terms must be in 4..512 for model 'steigmann-ogden', got {num['terms']}")
    if num["terms"] is not None and model == "lefm":
        raise SceneError("numerics.terms: model 'lefm' is solved in closed form")
    if method == "spline" and num["nodes"] is not None and num["nodes"] < 4:
        raise SceneError(f"numerics.nodes must be >= 4, got {num['nodes']}")
    dynamics = _dynamics(v["dynamics"], raw_dyn, model, kind) if dynamic else None
    if not dynamic:
        increments = (v["stop"]["max_half_length"] - v["crack"]["a0"]) / v["crack"]["da"]
        estimate = len(loads) + math.ceil(increments)
        if estimate > 10**7:
            raise SceneError(f"the run may take up to {estimate:.3g} steps ({len(loads)} load levels and "
                             f"{increments:.3g} increments da to reach stop.max_half_length): more than 10^7; "
                             "make crack.da larger or stop.max_half_length smaller")
        if estimate > v["stop"]["max_steps"]:
            notes.append(f"the run may take up to {estimate} steps, more than stop.max_steps = "
                         f"{v['stop']['max_steps']}: it may end at max_steps")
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
        profile_points=int(v["output"]["profile_points"]), flush_steps=int(v["output"]["flush_steps"]),
        flush_seconds=float(v["output"]["flush_seconds"]), notes=tuple(notes),
        dynamics=dynamics, load_history=history, units=dict(v["units"]), body_force=body,
        excess=derived)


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
