"""The sections of a scene, checked one at a time against each other: the load and the run's mode,
the criterion, the surface (given, or derived from a pair potential), the body force, the model,
the numerics, the dynamics and the stop conditions.  Each function takes the values the schema
checked (:func:`propagate.scene.schema.check_value`) and the raw table, raises
:class:`~propagate.scene.schema.SceneError` naming the key, and returns what the scene holds."""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from .loading import LoadHistory
from .schema import STORES_ENERGY, SceneError, check_value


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


def quasi_static_loads(load: dict) -> np.ndarray:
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
        check_value(f"{where}[{i}]", s, (int, float), "finite")
    return np.array(vals, dtype=float)


def dynamic_load(load: dict) -> LoadHistory:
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


def mode_and_loads(v: dict, raw: dict) -> tuple[bool, np.ndarray, LoadHistory | None]:
    """``[load]`` and ``dynamics.mode``: the quasi-static load levels, or the load history in time."""
    load = v["load"]
    dynamic = v["dynamics"]["mode"] == "dynamic"
    raw_dyn = raw.get("dynamics", {})
    if not dynamic:
        extra = [k for k in raw_dyn if k != "mode"]
        if extra:
            raise SceneError(f"dynamics.{extra[0]} is a key of dynamics.mode = \"dynamic\"; this scene "
                             "runs the quasi-static loop (the default)")
        if v["crack"]["da"] is None:
            raise SceneError("missing key crack.da (the quasi-static loop advances the tips by da)")
        loads = quasi_static_loads(load)
        history = None
    else:
        if v["crack"]["da"] is not None:
            raise SceneError("crack.da is the increment of the quasi-static loop; the dynamic mode "
                             "integrates the tip equation of motion in time")
        for k in ("max_steps", "on_unstable"):
            if k in raw.get("stop", {}):
                raise SceneError(f"stop.{k} is a key of the quasi-static loop (dynamic runs write "
                                 "dynamics.outputs rows and have no load levels)")
        history = dynamic_load(load)
        loads = history.values
    return dynamic, loads, history


def criterion(crit: dict, raw: dict) -> str:
    """``[criterion]``: the keys its kind needs and allows; the kind."""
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
    return kind


def surface_potential(surf: dict, raw: dict, units: dict, notes: list) -> tuple[dict, object]:
    """``surface.potential``: ``gamma0`` (2.61) and ``gamma1`` (2.65) derived from a pair potential; the surface
    table with them, and the excess properties (or None)."""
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
        try:
            derived = excess_properties(pot)
        except (OverflowError, ZeroDivisionError, FloatingPointError) as exc:
            raise SceneError(f"surface.potential: its constants overflow the moments (2.61), (2.65) ({exc}); "
                             "give them in the scene's units") from None
        if not all(math.isfinite(getattr(derived, k).value) for k in ("gamma0", "gamma1", "phi0")):
            raise SceneError("surface.potential: its moments (2.61), (2.65) are not finite; give its constants "
                             "in the scene's units")
        surf = dict(surf, gamma0=derived.gamma0.value, gamma1=derived.gamma1.value)
        for k in ("gamma0", "gamma1"):
            m = getattr(derived, k)
            if not m.value > 0:
                why = "this potential has no positive surface tension; check its constants"
                if pot.kind == "morse" and pot.core == 0.0:
                    ar = pot.params["alpha"] * pot.params["r_e"]
                    why = (f"a Morse potential without a hard core has gamma0 < 0 once alpha r_e > ln 32 = 3.466 (its "
                           f"soft repulsion outweighs the attraction); here alpha r_e = {ar:.4g}: give "
                           "surface.potential.core, a hard-sphere radius near r_e, as Lennard-Jones has sigma")
                raise SceneError(f"surface.potential gives {k} = {m.value:.4g} <= 0 ((2.61), (2.65)): {why}")
        notes.append(f"surface.potential ({pot.kind}): gamma0 = {derived.gamma0.value:.6g} "
                     f"(+- {derived.gamma0.error:.1e}) by (2.61), gamma1 = {derived.gamma1.value:.6g} "
                     f"(+- {derived.gamma1.error:.1e}) by (2.65), Phi0 = {derived.phi0.value:.6g} by (2.51) "
                     f"[units: gamma0 {units['stress']}*{units['length']}, gamma1 "
                     f"{units['stress']}*{units['length']}^2]")
    return surf, derived


def body_force(v: dict, kind: str, notes: list) -> object:
    """``[body_force]``: the pair potential of the mutual body force (Section 3.5), or None."""
    crit, num = v["criterion"], v["numerics"]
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
    return body


def model(surf: dict, kind: str, crit: dict, raw: dict, num: dict, body, notes: list) -> str:
    """``surface.model``: ``auto`` resolved (the cheapest model the criterion needs), and the surface
    parameters and criterion checked against it."""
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
        remote = raw.get("load", {}).get("pattern", "remote") == "remote" and "parts" not in raw.get("load", {})
        how = ("compliance plus the far-field stretch of the faces, docs/steigmann_ogden.md (S10)" if remote else
               "the tip's flux F + S (S11), equal to (1/4) dW/da at fixed body loads, docs/loads_steigmann.md (O5)")
        notes.append(f"criterion 'energy' on model 'steigmann-ogden': the model stores energy, so G = released "
                     f"energy ({how}) against 2 (rho_Gc + gamma_s)")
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
    return model


def numerics(num: dict, model: str, surf: dict) -> None:
    """``[numerics]``: a method of the model, and resolutions of that method."""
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


#: numerics.tip_states = "auto" interpolates where the run may visit more half-lengths than this
AUTO_INTERPOLATION_LENGTHS = 64


def reachable_lengths(a0: float, top: float, da: float, max_steps: int) -> int:
    """The half-lengths a quasi-static run can visit: ``a0``, ``a0 + da``, ... up to ``top``
    (``stop.max_half_length``), at most ``max_steps`` increments."""
    return min(max_steps, math.ceil((top - a0) / da - 1e-9)) + 1


def tip_states(v: dict, model: str, dynamic: bool, pattern) -> tuple[str, bool]:
    """``numerics.tip_states``: ``interpolated`` where the tip state is smooth in ``a`` over the run:
    not for the printed formulation (the singular set of Theorem 2 is crossed between solves, each
    located by its own bisection), the body force, the averaged stress ahead (its resolution adapts
    per solve), and a load pattern with a breakpoint on the crack other than its centre (fixed in
    the body, it moves along the scaled faces: the stored profiles, interpolated at fixed scaled
    points, are not smooth in ``a``, and the interpolant's check of them would fail); the dynamic
    driver interpolates always (dynamics.interpolation_tol).  ``auto`` (the default) interpolates
    where none of these holds, the model is not LEFM (closed forms, exact and cheaper) and the run may
    visit more than :data:`AUTO_INTERPOLATION_LENGTHS` half-lengths (the interpolants take 17 to 65
    solves); else ``direct``.  Returns the choice and
    whether ``auto`` made it."""
    choice = v["numerics"]["tip_states"]
    if choice == "direct":
        return choice, False
    if dynamic:
        if choice == "auto":
            return "direct", True
        raise SceneError("numerics.tip_states is a key of the quasi-static loop; the dynamic driver always "
                         "interpolates (dynamics.interpolation_tol)")
    why = ""
    if v["surface"].get("formulation", "consistent") == "printed" and model == "curvature":
        why = "surface.formulation = \"printed\" (the singular set of Theorem 2 lies between the solves)"
    elif v["body_force"]["potential"] is not None:
        why = "body_force.potential"
    elif v["criterion"].get("stress") == "averaged":
        why = "criterion.stress = \"averaged\" (its resolution adapts per solve)"
    elif pattern is not None and pattern.kind != "remote":
        top = float(v["stop"]["max_half_length"])
        inside = [e for e in pattern.body_breakpoints() if 0.0 < e < top]
        if inside:
            why = (f"load.pattern = \"{pattern.kind}\" with a breakpoint at x = {inside[0]:g} on the crack (fixed in "
                   "the body, it moves along the scaled faces, and the stored profiles' kink with it: they are "
                   "not smooth in a)")
    if choice == "auto":
        if model == "lefm":
            return "direct", True        # closed forms: exact, and cheaper than any interpolant
        stop = v["stop"]
        lengths = reachable_lengths(float(v["crack"]["a0"]), float(stop["max_half_length"]), float(v["crack"]["da"]),
                                    int(stop["max_steps"]))
        return ("interpolated" if not why and lengths > AUTO_INTERPOLATION_LENGTHS else "direct"), True
    if why:
        raise SceneError(f"numerics.tip_states = \"interpolated\" is not available with {why}; use \"direct\"")
    return choice, False


def dynamics(dyn: dict, model: str, kind: str) -> Dynamics:
    """``[dynamics]`` of a dynamic scene, checked against the model and the criterion."""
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


#: the range of ``c_s T / a0`` (shear wave speed, load history's duration, initial half-length) in
#: which the tip's equation of motion and the load history can be integrated together
WAVE_CROSSINGS = (1e-8, 1e15)


def time_scales(v: dict, history: LoadHistory) -> None:
    """A dynamic scene's wave speed, load duration and length within :data:`WAVE_CROSSINGS` of each
    other: outside it the integration in time cannot resolve both (``dynamics.density = 1e300``
    made every step smaller than the spacing of the numbers)."""
    E, nu, rho = float(v["material"]["E"]), float(v["material"]["nu"]), float(v["dynamics"]["density"])
    duration, a0 = history.end - history.start, float(v["crack"]["a0"])
    try:
        crossings = math.sqrt(E / (2.0 * (1.0 + nu) * rho)) * duration / a0
    except (OverflowError, ZeroDivisionError):
        crossings = math.inf
    lo, hi = WAVE_CROSSINGS
    if duration > 0 and not lo <= crossings <= hi:
        raise SceneError(f"dynamics.density = {rho!r}: a shear wave crosses crack.a0 {crossings:.3g} times during the "
                         f"load history, outside [{lo:g}, {hi:g}] where the run can be integrated in time (are the "
                         "density, the times and the lengths in the scene's units?)")


def stop(v: dict, loads: np.ndarray, dynamic: bool, notes: list) -> None:
    """``[stop]``: a run of at most 10^7 steps, and ``max_half_length >= a0``."""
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


def scaled_range(v: dict, surf: dict, model: str) -> None:
    """The scaled parameters (2.7) at ``crack.a0`` and at ``stop.max_half_length`` within the range
    the static solver represents (:data:`quasistatic.models.parameters.SCALED_MAX`): a length typed
    in metres into a nanometre scene, say, would give no numbers, only overflow or NaN."""
    from quasistatic.models.parameters import SCALED_MAX, SCALED_MIN
    E = float(v["material"]["E"])
    powers = {"gamma0": 1, "gamma1": 2}
    if model == "steigmann-ogden":
        powers = {"gamma0": 1, "stretching": 1, "bending": 3}
    for key, a in (("crack.a0", v["crack"]["a0"]), ("stop.max_half_length", v["stop"]["max_half_length"])):
        for name, k in powers.items():
            value = float(surf[name])
            if not value:
                continue
            try:
                scaled = value / (E * float(a) ** k)
            except (OverflowError, ZeroDivisionError):
                scaled = math.inf
            if not SCALED_MIN <= abs(scaled) <= SCALED_MAX:
                raise SceneError(f"{key} = {a!r} makes the scaled surface.{name} / (E a^{k}) = {scaled:.3g}, beyond "
                                 f"[{SCALED_MIN:g}, {SCALED_MAX:g}] where the static solver gives numbers (is the "
                                 f"length in units.length = {v['units']['length']!r}?)")


def tolerance(num: dict, raw: dict) -> float | None:
    """``numerics.tol``, or None where a fixed resolution is given."""
    fixed = [k for k in ("terms", "nodes") if num[k] is not None]
    if len(fixed) == 2:
        raise SceneError("numerics: give terms or nodes, not both")
    tol = None if fixed else float(num["tol"])
    if fixed and "tol" in raw.get("numerics", {}):
        raise SceneError(f"numerics: give tol or {fixed[0]}, not both")
    return tol


#: the models solved under load patterns other than the far field (issue 26)
FACE_LOAD_MODELS = ("lefm", "constant", "curvature", "steigmann-ogden")
#: the keys each load pattern takes (load.pattern); the others are refused for it
PATTERN_KEYS = {"remote": (), "wedge": ("position",), "pressure": ("extent",), "profile": ("x", "p")}


def face_load(v: dict, model: str, kind: str, dynamic: bool, several: bool = False):
    """``load.pattern`` and its keys: the :class:`quasistatic.loads.FaceLoad` the load factor
    multiplies.  Patterns other than the far field are solved for LEFM (closed forms), the
    constant-tension model (:mod:`quasistatic.methods.hpload`) and, under pressures, the curvature
    model (:mod:`quasistatic.methods.hpcurvature`), in both drivers (issue 26; the other models
    take the far field)."""
    from quasistatic.loads import make_load
    load = v["load"]
    pattern = load["pattern"]
    for other, keys in PATTERN_KEYS.items():
        for k in keys:
            if other != pattern and load[k] is not None:
                raise SceneError(f"load.{k} is a key of load.pattern = \"{other}\"; this scene's pattern is "
                                 f"\"{pattern}\"")
    for k in PATTERN_KEYS[pattern]:
        if load[k] is None:
            raise SceneError(f"missing key load.{k} (load.pattern = \"{pattern}\" needs "
                             f"{' and '.join('load.' + n for n in PATTERN_KEYS[pattern])})")
    if pattern == "profile":
        _check_profile(load["x"], load["p"])
    if pattern != "remote":
        if model not in FACE_LOAD_MODELS:
            raise SceneError(f"load.pattern = \"{pattern}\" is solved for surface.model = \"lefm\", \"constant\", "
                             f"\"curvature\" or \"steigmann-ogden\" so far (this scene's model is {model!r}); the other "
                             "models take the far field")
        if model in ("constant", "curvature") and v["numerics"]["method"] not in ("auto", "hp"):
            raise SceneError(f"numerics.method = {v['numerics']['method']!r}: under load.pattern = \"{pattern}\" "
                             f"the {model} model is solved by \"hp\" (graded to the load's breakpoints), so "
                             "numerics.method must be \"auto\" or \"hp\"")
        if model == "curvature":
            _check_curvature_face_load(v, pattern)
        elif model == "steigmann-ogden" and not float(v["surface"]["bending"]) > 0.0:
            if pattern == "wedge":
                raise SceneError("surface.bending must be > 0 under load.pattern = \"wedge\" for model "
                                 "'steigmann-ogden': without bending the faces' slope jumps at a force, which the "
                                 "series does not resolve (docs/loads_steigmann.md (O7))")
            if kind == "ccts":
                raise SceneError(f"load.pattern = \"{pattern}\" goes with criterion.kind = \"energy\" for model "
                                 "'steigmann-ogden' without bending (surface.bending = 0: its tip stress is infinite)")
        elif kind == "ccts":
            raise SceneError(f"load.pattern = \"{pattern}\" goes with criterion.kind = \"griffith\" or "
                             f"\"energy\" for model {model!r} (its tip stress is infinite)")
    fl = make_load(load)
    try:
        fl.check(float(v["crack"]["a0"]))
    except ValueError as exc:
        raise SceneError(str(exc)) from None
    if dynamic and not several:        # several cracks solve at every evaluation: no interpolant in a
        _check_dynamic_breakpoints(fl, float(v["crack"]["a0"]), float(v["stop"]["max_half_length"]))
    return fl


def _check_curvature_face_load(v: dict, pattern: str) -> None:
    """The curvature model under a face load: a pressure (not point forces, whose ``psi ~ 1/(x - b)``
    (K2) the hp basis does not hold), the consistent formulation (the hp method's), and the
    criterion's stress at the tip (the averaged stress ahead is not derived under a face load)."""
    if pattern == "wedge":
        raise SceneError("load.pattern = \"wedge\" is not solved for surface.model = \"curvature\": psi = u2,111 "
                         "has 1/(x - b) at a point force (docs/loads_curvature.md, (K2)); use a pressure or a profile")
    if v["surface"].get("formulation", "consistent") != "consistent":
        raise SceneError(f"surface.formulation = \"printed\": under load.pattern = \"{pattern}\" the curvature model is "
                         "solved by \"hp\", which takes the consistent formulation only")
    if v["criterion"].get("stress") == "averaged":
        raise SceneError(f"criterion.stress = \"averaged\" is not derived under load.pattern = \"{pattern}\" so far; "
                         "the face-side tip stress (criterion.stress = \"face\") is")


def _check_dynamic_breakpoints(fl, a0: float, top: float) -> None:
    """A dynamic run under a face load: no breakpoint of the load between ``a0`` and
    ``max_half_length``.  The driver interpolates the tip states in ``a`` (dynamics.interpolation_tol),
    and they are not smooth where a tip runs over a breakpoint (``K`` of a patch the tip leaves has
    an infinite slope in ``a`` there, (L3))."""
    key = {"pressure": "extent", "profile": "x"}.get(fl.kind, "position")
    crossed = [e for e in fl.body_breakpoints() if a0 < e <= top]
    if crossed:
        raise SceneError(f"load.{key}: a breakpoint at x = {crossed[0]:g} lies between crack.a0 = {a0:g} and "
                         f"stop.max_half_length = {top:g}; the dynamic driver interpolates the tip states in a, which "
                         "are not smooth where a tip crosses it (use the quasi-static loop, or a max_half_length "
                         "below it)")


def _check_profile(xs, ps) -> None:
    """``load.x``, ``load.p``: at least two finite points, ``x`` strictly increasing from 0."""
    for name, vals in (("x", xs), ("p", ps)):
        if not all(isinstance(u, (int, float)) and not isinstance(u, bool) for u in vals):
            raise SceneError(f"load.{name} must be a list of numbers")
        if not all(math.isfinite(u) for u in vals):
            raise SceneError(f"load.{name} must hold finite numbers")
    if len(xs) < 2 or len(xs) != len(ps):
        raise SceneError(f"load.x and load.p must have the same length, at least 2 (got {len(xs)} and {len(ps)})")
    if xs[0] != 0 or any(b <= a for a, b in itertools.pairwise(xs)):
        raise SceneError("load.x must start at 0 and be strictly increasing (the profile is even in x)")

