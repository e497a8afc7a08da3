"""The scene format: every key of every section, its type, range, default and meaning (:data:`SCHEMA`),
and the check of one value against it.  The user guide's scene page (docs/guide/scenes.md) lists
every key of this table; tests/test_docs_site.py checks that none is missing."""

from __future__ import annotations

import math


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
        "centre": ((int, float), 0.0, "finite",
                   "[[crack]] entries: the crack's centre on the line (a length); one [crack]: 0"),
        "row": ((str,), "single", ("single", "periodic"),
                "one crack, or an infinite periodic row of it with period crack.period (docs/collinear.md)"),
        "period": ((int, float), None, "positive", "row = \"periodic\": the period W, > 2 a0"),
    },
    "cracks": {
        "da": ((int, float), None, "positive",
               "several cracks ([[crack]] entries): the tip advance of every crack without its own da"),
        "coalescence_gap": ((int, float), None, "positive",
                            ("several cracks: two facing tips merge when their ligament is at most this "
                             "(default: the smallest da; dynamic: 5e-2 of the smallest a0)")),
        "period": ((int, float), None, "positive",
                   "several cracks: repeat the [[crack]] entries with this period (a periodic row)"),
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
        "pattern": ((str,), "remote", ("remote", "wedge", "pressure", "profile"),
                    ("what the load factor multiplies: the far field (remote), opposite point forces on "
                     "the faces (wedge; the factor is a force per unit thickness on each face), a "
                     "pressure on |x| < extent, or a tabulated face pressure x, p (docs/loads.md)")),
        "position": ((int, float), None, "nonnegative",
                     "wedge: the forces act at x = +-position (a length fixed in the body, < crack.a0)"),
        "extent": ((int, float), None, "positive", "pressure: the pressure acts on |x| < extent (fixed in the body)"),
        "x": ((list,), None, None, "profile: increasing positions from 0 (lengths fixed in the body)"),
        "p": ((list,), None, None, "profile: the pressure per unit factor at x (piecewise linear, 0 beyond)"),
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
        "tip_states": ((str,), "auto", ("auto", "direct", "interpolated"),
                       ("quasi-static: a static solve at every half-length (direct), or Chebyshev "
                        "interpolants in a (tens of solves per run, with their error in the estimates); "
                        "auto interpolates where the scene allows it, the model is not LEFM (closed forms) and "
                        "the run may visit more than 64 half-lengths")),
        "interpolation_tol": ((int, float), 1e-9, "tol",
                              "quasi-static, tip_states = interpolated: relative accuracy of the interpolants"),
    },
    "output": {
        "profile_points": ((int,), 101, "points", "reference points per stored face profile (3..10001)"),
        "flush_steps": ((int,), 64, "count", "history rows per journal record (1..100000)"),
        "flush_seconds": ((int, float), 2.0, "positive", "longest time between journal records and between folds into the HDF5 file"),
    },
}


def check_value(where: str, value, types, check):
    if isinstance(value, bool) or not isinstance(value, types):
        names = "/".join("number" if t in (int, float) else t.__name__ for t in types)
        names = "integer" if types == (int,) else names
        article = "an" if names[0] in "aeiou" else "a"
        raise SceneError(f"{where} must be {article} {names}, got {value!r}")
    if check == "unit":
        if not value.strip() or any(c in value for c in "\n\r\t") or len(value) > 40:
            raise SceneError(f"{where} must be a unit string such as \"m\", \"Pa\", \"s\" or \"1\", "
                             f"got {value!r}")
        return check_unit(where, value.strip())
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


#: a unit of the dimension each unit key must have, and the units every scene in runs/ and the usual
#: SI prefixes use, known without loading pint's registry (about 0.5 s); a test checks each of them
#: against pint
REFERENCE_UNITS = {"length": "m", "stress": "Pa", "time": "s"}
KNOWN_UNITS = {
    "length": ("m", "cm", "mm", "um", "nm", "pm", "angstrom", "km"),
    "stress": ("Pa", "kPa", "MPa", "GPa", "TPa", "bar", "psi"),
    "time": ("s", "ms", "us", "ns", "ps", "fs", "min", "h"),
}


def check_unit(where: str, value: str) -> str:
    """``value`` as the unit of ``units.length``, ``units.stress`` or ``units.time``: ``1`` (scaled)
    or a unit of that dimension, as the pint library reads it; :class:`SceneError` naming the key
    otherwise (``stress = "kg"`` or ``length = "nmx"`` were taken as they were)."""
    key = where.rsplit(".", 1)[-1]
    if value == "1" or value in KNOWN_UNITS.get(key, ()):
        return value
    return _checked_by_pint(where, key, value)


_REGISTRY = None


def unit_registry():
    """pint's unit registry, made once per process."""
    global _REGISTRY
    if _REGISTRY is None:
        import pint
        _REGISTRY = pint.UnitRegistry()
    return _REGISTRY


def _checked_by_pint(where: str, key: str, value: str) -> str:
    ureg = unit_registry()
    try:
        unit = ureg.parse_units(value)
    except Exception:                                    # noqa: BLE001 - pint raises several kinds
        raise SceneError(f"{where} = {value!r} is not a unit (pint does not know it); give e.g. "
                         f"{', '.join(KNOWN_UNITS[key][:3])} or 1") from None
    wanted = ureg.parse_units(REFERENCE_UNITS[key]).dimensionality
    if unit.dimensionality != wanted:
        raise SceneError(f"{where} = {value!r} is a unit of {unit.dimensionality}, not of {wanted} (give e.g. "
                         f"{', '.join(KNOWN_UNITS[key][:3])} or 1)")
    return value
