"""``solve``: the adaptive driver.  It picks a method and a resolution, solves, and attaches the accuracy.

The driver knows the models and methods only through their tables: :data:`quasistatic.models.MODELS`
(what a model is: its face conditions, primary tip quantity, energy identity and ``auto`` choice) and
:data:`quasistatic.methods.METHODS` (how it is discretised: order of convergence, resolutions,
conditioning).  The loop over resolutions and the error estimate are
:mod:`quasistatic.numerics.estimates`, which know neither.

Resolution and error estimate.  Every discretisation converges in its resolution ``R``
(algebraically, measured orders in the README, or exponentially in a degree); the tip quantities
at ``R/4, R/2, R`` give the ``error_estimate`` of the value at ``R``
(:func:`quasistatic.numerics.estimates.estimates`).  With ``tol`` the resolution is doubled until
the estimate of the primary tip quantity is at most ``tol * max(|q|, 1e-300)`` (``tol`` is
relative), up to a cap; if the cap is reached the solution says so in ``warnings``.  For the
printed formulation fewer terms than the wavenumber ``k*`` of
:func:`quasistatic.models.curvature.oscillation_wavenumber` cannot resolve the solution: the
estimate is then ``inf``.
"""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np

from .fields import crack_volume, face_strain
from .methods import BODY_FORCE_METHODS, Method
from .methods import METHODS as DISCRETISATIONS
from .models import MODELS
from .models.compliance import compliance_release_rate
from .models.parameters import FORMULATIONS, check_choice, check_finite, shear_sign, validate
from .numerics.estimates import Ladder, Problem, at_fixed, refine
from .solution import Solution, SolutionWarning
from .steigmann_solution import SteigmannOgdenSolution

#: the methods of each model, ``auto`` first (:data:`quasistatic.models.MODELS`)
METHODS = {name: model.methods for name, model in MODELS.items()}
DEFAULT_TOL = 1e-10
#: the condition number grows like resolution**p for a healthy operator
#: (:meth:`quasistatic.methods.Method.condition_scale`); beyond NEAR_SINGULAR_FACTOR times that,
#: the operator is treated as near-singular
NEAR_SINGULAR_FACTOR = 1e4


def method_for(model: str, method: str, body_force=None) -> Method:
    """The discretisation ``method`` of ``model`` (with the body force's table where one is given)."""
    return (BODY_FORCE_METHODS if body_force is not None else DISCRETISATIONS)[(model, method)]


def _check_resolution(name: str, value, minimum: int, maximum: int, method: str) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        if isinstance(value, float) and value.is_integer():
            value = int(value)
        else:
            raise ValueError(f"{name} must be an integer in {minimum}..{maximum}, got {value!r}")
    if not minimum <= value <= maximum:
        raise ValueError(f"{name} must be in {minimum}..{maximum} for method {method!r}, got {value} "
                         "(dense systems: larger ones cost minutes and gigabytes; use tol to let the "
                         "solver choose)")
    return int(value)


def _tip_values(model, params, sign, rep, system, body=None) -> dict:
    """The tip quantities whose accuracy is estimated: tip slope and curvature, ``b0``, ``u1,1``
    at the tip (models with shear faces), the compliance energy release rate (E1) and the tip
    energy flux of the model's identity.

    With a body force: the tip quantities, ``b0``, the crack volume and (``lefm``) the
    stress-intensity ratio; the energy quantities are not derived for it."""
    out = {"tip_slope": float(rep.tip_slope), "tip_curvature": float(rep.tip_curvature)}
    if hasattr(rep, "b0_from_equation") and params.zeta2 >= 1e-3:
        out["b0"] = rep.b0_from_equation(params.sigma, params.gamma0, params.zeta2, params.gamma1, sign)
        if body is not None:
            from .methods.bodyforce import b0_body_term
            out["b0"] += b0_body_term(rep, params, sign)
    elif hasattr(rep, "b0") and body is None:
        out["b0"] = float(rep.b0)
    if body is not None:
        out["crack_volume"] = crack_volume(rep)
        if model == "lefm":
            out["stress_intensity_ratio"] = _intensity_ratio(params, rep)
        return out
    if MODELS[model].shear_faces:
        out["tip_face_strain"] = float(face_strain(model, params, sign, rep, np.array(1.0)))
    tangent = DISCRETISATIONS[(model, rep.method)].tangent(rep, system, params, sign)
    out["crack_volume"] = crack_volume(rep)
    out["energy_release_rate"] = compliance_release_rate(params.sigma, out["crack_volume"],
                                                         crack_volume(tangent))
    out["tip_energy_flux"] = MODELS[model].tip_flux(params, sign, out)
    return out


def _primary(model: str, body=None) -> str:
    """The tip quantity ``tol`` asks for (with a body force, LEFM's stress-intensity ratio)."""
    if body is not None and model == "lefm":
        return "stress_intensity_ratio"
    return MODELS[model].primary or "tip_slope"


def _intensity_ratio(params, rep) -> float:
    """``K / (sigma sqrt(pi))`` of LEFM with a body force, from the square-root term's strength."""
    return rep.intensity * params.zeta1 / params.sigma if params.sigma else 0.0


def _primary_value(model: str, params, rep, body=None) -> float:
    """The primary tip quantity of :func:`_primary` straight from the representation."""
    if body is not None and model == "lefm":
        return _intensity_ratio(params, rep)
    return float(getattr(rep, _primary(model)))


def problem(model: str, method: Method, params, sign: float, body=None) -> Problem:
    """The discretised problem as the adaptive loop sees it (:class:`~quasistatic.numerics.estimates.Problem`)."""
    return Problem(lambda r: method.discretise(params, sign, r, body),
                   lambda rep, system: _tip_values(model, params, sign, rep, system, body),
                   lambda rep: _primary_value(model, params, rep, body), _primary(model, body))


def _check_body_force_arguments(model, method, nodes, terms, tol) -> tuple:
    check_choice("method (with a body force)", method, MODELS[model].body_force_methods)
    notes = []
    if method == "auto":
        method = MODELS[model].auto_body_force
        notes.append(f"auto picked method {method!r} (with the mutual body force, Section 3.5)")
    fixed = nodes if nodes is not None else terms
    if nodes is not None:
        raise ValueError("nodes is the resolution of method 'spline', not available with a body force")
    if tol is not None:
        tol = check_finite("tol", tol)
        if not 0.0 < tol < 1.0:
            raise ValueError(f"tol must satisfy 0 < tol < 1, got {tol!r}")
        if fixed is not None:
            raise ValueError("give tol or a fixed resolution (terms), not both")
    if fixed is not None:
        m = BODY_FORCE_METHODS[(model, method)]
        _check_resolution("terms", fixed, m.minimum, m.maximum, method)
    return method, tol, notes


def check_arguments(model: str, *, nu: float, sigma: float, gamma0: float = 0.0, gamma1: float = 0.0,
                    formulation: str = "consistent", method: str = "auto", nodes: int | None = None,
                    terms: int | None = None, tol: float | None = None, body_force=None) -> tuple:
    """Validate the arguments of :func:`solve` without solving (what sweeps check for every point
    before they start): ``(params, method, tol, notes)`` with ``auto`` resolved; ``ValueError``
    naming the argument otherwise (resolution bounds included)."""
    check_choice("model", model if isinstance(model, str) else repr(model), tuple(MODELS))
    params = validate(model, nu, sigma, gamma0, gamma1)
    if body_force is not None:
        return (params, *_check_body_force_arguments(model, method, nodes, terms, tol))
    surface = MODELS[model]
    check_choice("method", method, surface.methods)
    check_choice("formulation", formulation, FORMULATIONS)
    if model != "curvature" and formulation != "consistent":
        raise ValueError(f"formulation is a choice of model 'curvature' only, not of {model!r}")
    if nodes is not None and terms is not None:
        raise ValueError("give nodes (spline) or terms (series), not both")
    if tol is not None:
        tol = check_finite("tol", tol)
        if not (math.isfinite(tol) and 0.0 < tol < 1.0):
            raise ValueError(f"tol must satisfy 0 < tol < 1, got {tol!r}")
        if nodes is not None or terms is not None:
            raise ValueError("give tol or a fixed resolution (nodes/terms), not both")

    notes = []
    if method == "auto":
        method, why = surface.auto_method(params, formulation)
        notes.append(f"auto picked method {method!r}" + why)
    disc = DISCRETISATIONS[(model, method)]
    refusal = disc.hook("refuse")
    if refusal is not None and refusal(formulation):
        raise ValueError(refusal(formulation))
    if nodes is not None and disc.resolution_name != "nodes":
        raise ValueError(f"nodes is the resolution of method 'spline'; method {method!r} takes terms")
    if terms is not None and disc.resolution_name != "terms":
        raise ValueError(f"terms is not a parameter of method {method!r}"
                         + (" (use nodes)" if disc.resolution_name == "nodes" else ""))
    if nodes is not None or terms is not None:
        fixed = nodes if nodes is not None else terms
        _check_resolution(disc.resolution_name, fixed, disc.minimum, disc.maximum, method)
    return params, method, tol, notes


def _adapt(model, disc: Method, params, sign, fixed, tol, body_force, prob: Problem | None = None,
           stagnation: bool = True) -> tuple:
    """Solve at the fixed resolution, or climb the method's resolutions to ``tol``, with the
    method's own limits of the estimate applied (:class:`~quasistatic.numerics.estimates.Adapted`);
    ``prob``: another discretised problem on the method's ladder (a face load, :func:`solve_under_load`);
    ``stagnation``: stop where the estimate no longer halves near rounding (:func:`refine`)."""
    first = disc.first
    start = disc.hook("start")
    if fixed is None and start is not None:
        first, fixed = start(params, sign, tol, first, disc.cap)
    floor = disc.hook("estimate_floor")
    prob = prob or problem(model, disc, params, sign, body_force)
    ladder = disc.ladder
    if fixed is not None:
        adapted = at_fixed(prob, ladder, fixed, disc.order, floor)
    else:
        also = MODELS[model].tol_also if body_force is None else ()
        adapted = refine(prob, dataclasses.replace(ladder, first=first), tol, disc.order, also=also,
                         rounding=floor, stagnation=stagnation)
    unestimated = disc.hook("unestimated")
    why = unestimated(params, sign, adapted.rep) if unestimated is not None else ""
    if why:
        adapted.estimates = {k: math.inf for k in adapted.estimates}
        adapted.notes.append(why)
    return adapted


def solve(model: str, *, nu: float, sigma: float, gamma0: float = 0.0, gamma1: float = 0.0,
          formulation: str = "consistent", method: str = "auto", nodes: int | None = None,
          terms: int | None = None, tol: float | None = None, body_force=None,
          stretching: float = 0.0, bending: float = 0.0, load=None) -> Solution:
    """Solve the static crack problem at a fixed (scaled) crack length.

    Parameters
    ----------
    model : {"lefm", "constant", "curvature", "steigmann-ogden"}
        No surface properties; constant tension (3.41); curvature-dependent tension (3.61);
        the Steigmann-Ogden surface (docs/steigmann_ogden.md).
    nu : float
        Poisson's ratio, ``-1 < nu < 0.5``.
    sigma : float
        Far-field tension / ``E``.
    gamma0, gamma1 : float
        Scaled surface-tension parameters (3.59): ``gamma0 / (E a)``, ``gamma1 / (E a^2)``.
    formulation : {"consistent", "printed"}
        Shear face condition for ``curvature`` (see :func:`quasistatic.models.parameters.shear_sign`).
    method : str
        ``auto`` (default), or per model: ``closed-form`` (lefm); ``spectral``, ``chebyshev``,
        ``hp`` (constant: :mod:`quasistatic.methods.hp`); ``spectral``, ``galerkin``, ``spline``,
        ``hp`` (curvature, ``hp`` for the consistent formulation:
        :mod:`quasistatic.methods.hpcurvature`).  ``auto`` picks ``hp`` where the tip layer is thin
        (``gamma0 < 0.1 zeta1``; layer width below
        :data:`quasistatic.models.curvature.HP_LAYER_BELOW`) and says so in the notes.
    nodes : int, optional
        Spline intervals ``N`` on ``[0, 1]`` (``spline`` only, ``>= 4``).
    terms : int, optional
        Unknown coefficients (``chebyshev``, ``spectral``, ``galerkin``, ``>= 1``), or the degree
        ``p`` (``hp``, ``>= 2``).
    tol : float, optional
        Relative tolerance on the primary tip quantity; the resolution is chosen to meet it.
    stretching, bending : float
        ``steigmann-ogden`` only: the surface stretching modulus / ``(E a)`` and the bending
        rigidity / ``(E a^3)`` (:func:`solve_steigmann_ogden`, which this dispatches to; its
        result is a :class:`~quasistatic.steigmann_solution.SteigmannOgdenSolution`).
    body_force : quasistatic.models.bodyforce.BodyForce, optional
        The mutual body force of Section 3.5 ((3.108)-(3.110)); methods ``weighted`` (``lefm``),
        ``chebyshev`` (``constant``), ``spectral``/``galerkin`` (``curvature``).
    load : quasistatic.loads.FaceLoad, optional
        A face load in place of the far field (issue 26), on the scaled crack (``a = 1``, its
        positions over ``a``); ``sigma`` is then its factor (a pressure over ``E``, or a force per
        unit thickness over ``E a``).  Model ``constant`` by method ``hp`` on a mesh graded to the
        load's breakpoints (:mod:`quasistatic.methods.hpload`); LEFM's closed forms are in
        :mod:`quasistatic.loads`.  Returns a :class:`~quasistatic.solution.FaceLoadSolution`.

    Returns
    -------
    Solution
    """
    if model == "steigmann-ogden":
        if gamma1 or nodes is not None or body_force is not None or formulation != "consistent":
            raise ValueError("model 'steigmann-ogden' takes nu, sigma, gamma0, stretching, bending, method "
                             "(spectral, galerkin), terms or tol")
        return solve_steigmann_ogden(nu=nu, sigma=sigma, gamma0=gamma0, stretching=stretching, bending=bending,
                                     terms=terms, tol=tol, method="spectral" if method == "auto" else method)
    if stretching or bending:
        raise ValueError("stretching and bending are parameters of model 'steigmann-ogden'")
    if load is not None and load.kind != "remote":
        return solve_under_load(model, load, nu=nu, sigma=sigma, gamma0=gamma0, gamma1=gamma1, method=method,
                                nodes=nodes, terms=terms, tol=tol, body_force=body_force)
    start = time.perf_counter()
    params, method, tol, notes = check_arguments(model, nu=nu, sigma=sigma, gamma0=gamma0, gamma1=gamma1,
                                                 formulation=formulation, method=method, nodes=nodes,
                                                 terms=terms, tol=tol, body_force=body_force)
    sign = shear_sign(formulation) if model == "curvature" else -1.0
    if model != "curvature":
        formulation = "n/a"
    disc = method_for(model, method, body_force)

    if not disc.resolution_name:              # a closed form: exact, no system
        rep, _ = disc.discretise(params, sign, 0)
        sol = Solution(model, formulation, method, params, rep, choices=list(notes), solver=solve)
        sol.elapsed_s = time.perf_counter() - start
        return sol

    fixed = nodes if nodes is not None else terms
    if fixed is not None:
        fixed = _check_resolution(disc.resolution_name, fixed, disc.minimum, disc.maximum, method)
    elif tol is None and disc.default is not None:
        fixed = disc.default
    elif tol is None:
        tol = DEFAULT_TOL
    adapted = _adapt(model, disc, params, sign, fixed, tol, body_force)
    rep, system, now, est = adapted.rep, adapted.system, adapted.values, adapted.estimates
    warnings = list(adapted.notes)
    cond = system.condition_number
    near = cond > NEAR_SINGULAR_FACTOR * disc.condition_scale(params, rep.resolution)
    if near:
        why = "the body force's strength" if body_force is not None else "Theorem 2"
        warnings.append(f"operator near-singular: condition number {cond:.2e} at resolution "
                        f"{rep.resolution} ({why}); tip quantities are not reliable")
    if disc.caveat:
        warnings.append(disc.caveat)
    _check_finite_values(model, rep, now, cond)
    kw = {"condition_number": cond, "error_estimates": est, "tip_values": now, "notes": warnings, "choices": list(notes),
          "near_singular": near, "solver": solve, "discretisation": disc}
    if body_force is not None:
        from .bodyforce_solution import BodyForceSolution
        warnings.append(f"mutual body force ({body_force.description}; Section 3.5): the energy "
                        "quantities, the stress ahead and the face strain are not derived for it")
        sol = BodyForceSolution(model, formulation, method, params, rep, body_force=body_force, **kw)
    else:
        sol = Solution(model, formulation, method, params, rep, **kw)
    if near or params.sigma < 0:
        import warnings as _warnings
        _warnings.warn(("operator near-singular (Theorem 2): " if near else "closing load sigma < 0: ")
                       + f"{model} at nu = {params.nu:g}, gamma0 = {params.gamma0:g}, gamma1 = {params.gamma1:g}; "
                       "see Solution.warnings", SolutionWarning, stacklevel=2)
    sol.elapsed_s = time.perf_counter() - start
    return sol


def solve_under_load(model: str, load, *, nu: float, sigma: float, gamma0: float, gamma1: float = 0.0,
                     method: str = "auto", nodes: int | None = None, terms: int | None = None,
                     tol: float | None = None, body_force=None) -> Solution:
    """:func:`solve` under a face load (its ``load`` argument): the constant-tension model by hp
    collocation graded to the load's breakpoints (:mod:`quasistatic.methods.hpload`), with the
    far field's ladder of degrees, estimates and limits (:mod:`quasistatic.methods.hp`)."""
    from .methods import hpload
    from .solution import FaceLoadSolution
    if model == "curvature":
        if body_force is not None or nodes is not None:
            raise ValueError("under a face load, model 'curvature' takes nu, sigma, gamma0, gamma1, method 'hp', "
                             "terms or tol")
        return _curvature_under_load(load, nu=nu, sigma=sigma, gamma0=gamma0, gamma1=gamma1, method=method,
                                     terms=terms, tol=tol)
    if model != "constant":
        raise ValueError(f"load (a face load) is solved for models 'constant' and 'curvature' so far, not {model!r}; "
                         "LEFM's closed forms are quasistatic.loads")
    if body_force is not None or gamma1 or nodes is not None:
        raise ValueError("under a face load, model 'constant' takes nu, sigma, gamma0, method 'hp', terms or tol")
    check_choice("method (under a face load)", method, ("auto", "hp"))
    start = time.perf_counter()
    params, _, tol, _ = check_arguments(model, nu=nu, sigma=sigma, gamma0=gamma0, method="hp", terms=terms, tol=tol)
    notes = [(f"method 'hp' on a mesh graded to the tips and to the breakpoints of the load ({load.describe()}; "
              "docs/loads_constant.md)")] if method == "auto" else []
    disc = DISCRETISATIONS[("constant", "hp")]
    if tol is None and terms is None:
        tol = DEFAULT_TOL

    def tip_values(rep, system) -> dict:
        out = {"tip_slope": float(rep.tip_slope), "tip_curvature": float(rep.tip_curvature),
               "crack_volume": crack_volume(rep)}
        out["energy_release_rate"] = MODELS[model].tip_flux(params, -1.0, out)
        out["tip_energy_flux"] = out["energy_release_rate"]
        out["load_work"] = params.sigma * hpload.load_work(rep, load)
        return out
    prob = Problem(lambda p: hpload.solve_under_load(p, params.gamma0, params.zeta1, load, factor=params.sigma),
                   tip_values, lambda rep: float(rep.tip_slope), "tip_slope")
    fixed = None if terms is None else _check_resolution("terms", terms, disc.minimum, disc.maximum, "hp")
    # the far field's hp ladder, start, estimate floor and limits (the hooks of quasistatic.methods.hp)
    adapted = _adapt(model, disc, params, -1.0, fixed, tol, None, prob)
    rep, system = adapted.rep, adapted.system
    _check_finite_values(model, rep, adapted.values, system.condition_number)
    near = system.condition_number > NEAR_SINGULAR_FACTOR * disc.condition_scale(params, rep.resolution)
    warnings = list(adapted.notes)
    if near:
        warnings.append(f"operator near-singular: condition number {system.condition_number:.2e} at degree "
                        f"{rep.resolution}; tip quantities are not reliable")
    sol = FaceLoadSolution(model, "n/a", "hp", params, rep, condition_number=system.condition_number,
                           error_estimates=adapted.estimates, tip_values=adapted.values, notes=warnings,
                           choices=notes, near_singular=near, solver=solve, discretisation=disc, load=load)
    sol.elapsed_s = time.perf_counter() - start
    return sol


def _check_finite_values(model: str, rep, values: dict, cond: float) -> None:
    """A non-finite tip quantity where the model has a finite one is refused, naming the quantities."""
    def checked(k):
        return (k != "tip_curvature" or model == "curvature") and (k != "tip_slope" or model != "lefm")
    bad = [k for k, v in values.items() if not math.isfinite(v) and checked(k)]
    if bad:
        raise ValueError(f"the solve at resolution {rep.resolution} gave non-finite {', '.join(bad)} "
                         f"(condition number {cond:.3g}): the parameters are beyond what the discretisation "
                         "represents (README, Limits)")


def solve_steigmann_ogden(*, nu: float, sigma: float, gamma0: float = 0.0, stretching: float = 0.0,
                          bending: float = 0.0, terms: int | None = None,
                          tol: float | None = None, method: str = "spectral", load=None) -> SteigmannOgdenSolution:
    """Solve the Steigmann-Ogden crack (S4)-(S5) in scaled units
    (:mod:`quasistatic.models.steigmann_ogden`, :mod:`quasistatic.methods.steigmann_series`).

    Parameters
    ----------
    nu, sigma : float
        Poisson's ratio and the far-field tension / ``E``.
    gamma0, stretching, bending : float
        Residual tension / ``(E a)``, stretching modulus ``lambda_s + 2 mu_s`` / ``(E a)``,
        bending rigidity / ``(E a^3)`` (S1).  ``bending = 0`` is Gurtin-Murdoch.
    terms : int, optional
        Unknowns per field; otherwise ``tol`` (default ``1e-8``, relative, on the tip curvature, or
        on the tip slope without bending) chooses it by doubling from 16 up to 256.
    method : {"spectral", "galerkin"}
        Collocation, or the Petrov-Galerkin projection on ``U_{2i} sqrt(1-x^2)`` (a second method).
    load : quasistatic.loads.FaceLoad, optional
        A face load on the scaled crack in place of the far field, ``sigma`` its factor (a pressure
        over ``E``, a force over ``E a``): the series with the load's particular part
        (:mod:`quasistatic.methods.steigmann_load`, docs/loads_steigmann.md); point forces need
        ``bending > 0`` (O7), and ``tol`` climbs to 512 terms.
    """
    from .methods import steigmann_series as series
    from .models.steigmann_ogden import check_parameters
    params = check_parameters(nu, sigma, gamma0, stretching, bending)
    check_choice("method", method, ("spectral", "galerkin"))
    if terms is not None and tol is not None:
        raise ValueError("give tol or terms, not both")
    if terms is not None and (isinstance(terms, bool) or not isinstance(terms, int) or not 4 <= terms <= 512):
        raise ValueError(f"terms must be an integer in 4..512, got {terms!r}")
    tol = 1e-8 if tol is None and terms is None else tol
    if tol is not None and not 0.0 < tol < 1.0:
        raise ValueError(f"tol must satisfy 0 < tol < 1, got {tol!r}")
    if load is not None:
        return _steigmann_under_load(params, load, terms, tol, method)
    key = "tip_curvature" if params.bending > 0 else "tip_slope"

    def discretise(k):
        rep, system, _ = series.solve_series(params, k, method=method)
        return rep, system
    prob = Problem(discretise, lambda rep, system: series.tip_values(params, rep, system),
                   lambda rep: rep.tip_curvature if params.bending > 0 else rep.tip_slope, key)
    ladder = Ladder(series.FIRST, series.CAP, series.MINIMUM)
    if terms is not None:
        adapted = at_fixed(prob, ladder, terms, series.ORDER)
    else:
        adapted = refine(prob, ladder, tol, series.ORDER, stagnation=False)
    now, notes = adapted.values, list(adapted.notes)
    if params.sigma > 0 and now["energy_release_rate"] <= 0.0:
        notes.append(f"G = {now['energy_release_rate']:.3e} <= 0 under tension: the stored stretching energy of the "
                     "new faces, which the far field pre-strains, outweighs the compliance part (S10) "
                     f"({now['compliance_release_rate']:.3e}); growth releases no energy here "
                     "(docs/steigmann_ogden.md)")
    if params.stretching > 0:
        notes.append("with C_s > 0 the tip conditions (S3) leave a square-root shear traction at the tip "
                     f"(tau0 = {now['shear_coefficient']:.3e}): bounded strains, r^-1/2 stresses "
                     "(docs/steigmann_ogden.md)")
    return SteigmannOgdenSolution(params, adapted.rep, adapted.system.condition_number, now, adapted.estimates,
                                  notes, method=method)


def _steigmann_under_load(params, load, terms: int | None, tol: float | None, method: str):
    """:func:`solve_steigmann_ogden` under a face load (docs/loads_steigmann.md): the series for the
    regular part, the particular part in closed form (O2)-(O4); the ladder climbs to
    :data:`~quasistatic.methods.steigmann_load.LOAD_CAP`, with estimates of the measured algebraic
    order (:data:`~quasistatic.methods.steigmann_load.ORDER`)."""
    from .methods import steigmann_load
    from .methods import steigmann_series as series
    from .steigmann_solution import SteigmannOgdenLoadSolution
    if not params.bending > 0.0 and load.point_forces(1.0):
        raise ValueError(steigmann_load.NEEDS_BENDING)
    bending = params.bending > 0.0

    def discretise(k):
        rep, system, _ = steigmann_load.solve_series_under_load(params, k, load, method)
        return rep, system
    key = "tip_curvature" if bending else "tip_slope"
    prob = Problem(discretise, lambda rep, system: steigmann_load.tip_values(params, rep),
                   lambda rep: rep.tip_curvature if bending else rep.tip_slope, key)
    ladder = Ladder(series.FIRST, steigmann_load.LOAD_CAP, series.MINIMUM)
    # without bending (O7) the tip slope converges like K^-2, as under the far field
    order = steigmann_load.ORDER if bending else series.ORDER
    if terms is not None:
        adapted = at_fixed(prob, ladder, terms, order)
    else:
        adapted = refine(prob, ladder, tol, order, also=("load_work", "energy_release_rate"), stagnation=False)
    notes = list(adapted.notes)
    if params.stretching > 0:
        notes.append("with C_s > 0 the tip conditions (S3) leave a square-root shear traction at the tip "
                     f"(tau0 = {adapted.values['shear_coefficient']:.3e}): bounded strains, r^-1/2 stresses "
                     "(docs/steigmann_ogden.md)")
    estimates = dict(adapted.estimates)
    estimates["tip_stress"] = adapted.estimates.at_order(steigmann_load.TIP_STRESS_ORDER)["tip_stress"]
    return SteigmannOgdenLoadSolution(params, adapted.rep, adapted.system.condition_number, adapted.values,
                                      estimates, notes, method=method, load=load)


def _curvature_under_load(load, *, nu: float, sigma: float, gamma0: float, gamma1: float, method: str,
                          terms: int | None, tol: float | None) -> Solution:
    """The curvature model (3.61), consistent formulation, under a face pressure (docs/loads_curvature.md):
    hp collocation graded to the tips and the load's breakpoints
    (:func:`quasistatic.methods.hpcurvature.solve_hp_curvature_under_load`), with the far field's
    ladder, estimates and limits (:mod:`quasistatic.methods.hpcurvature`).  The tip values are the
    far field's with the pressure at the tip ``p(1)`` in place of ``sigma`` (K3)."""
    from .methods import hpcurvature, hpload
    from .solution import FaceLoadSolution
    check_choice("method (under a face load)", method, ("auto", "hp"))
    if load.point_forces(1.0):
        raise ValueError(hpcurvature.POINT_FORCES)
    start = time.perf_counter()
    params, _, tol, _ = check_arguments("curvature", nu=nu, sigma=sigma, gamma0=gamma0, gamma1=gamma1, method="hp",
                                        terms=terms, tol=tol)
    sign = -1.0                                                  # the consistent formulation (hp solves it only)
    notes = [(f"method 'hp' on a mesh graded to the tips and to the breakpoints of the load ({load.describe()}; "
              "docs/loads_curvature.md)")] if method == "auto" else []
    disc = DISCRETISATIONS[("curvature", "hp")]
    if tol is None and terms is None:
        tol = DEFAULT_TOL
    tip_pressure = float(load.pressure(1.0, np.array([1.0]))[0])

    def tip_values(rep, system) -> dict:
        kappa = float(rep.tip_curvature)
        s22 = -params.sigma * tip_pressure - params.gamma0 * kappa
        # H[sigma12] on the faces from the equation, with the pressure in place of sigma (3.33), (K3)
        shear = (s22 - params.zeta1 * float(rep.hilbert_slope(np.array(1.0)))) / params.zeta2
        out = {"tip_slope": 0.0, "tip_curvature": kappa, "b0": float(rep.b0),
               "tip_face_strain": -shear / params.zeta1 + (1.0 + params.nu) * (1.0 - 2.0 * params.nu) * s22,
               "crack_volume": float(rep.crack_volume)}
        out["tip_energy_flux"] = MODELS["curvature"].tip_flux(params, sign, out)
        out["load_work"] = params.sigma * hpload.load_work(rep, load)
        return out
    prob = Problem(lambda p: hpcurvature.solve_hp_curvature_under_load(p, params.zeta1, params.zeta2, params.gamma0,
                                                                       params.gamma1, load, params.sigma, sign),
                   tip_values, lambda rep: float(rep.tip_curvature), "tip_curvature")
    fixed = None if terms is None else _check_resolution("terms", terms, disc.minimum, disc.maximum, "hp")
    # the estimate converges pre-asymptotically at low degrees next to a breakpoint (it may fail to
    # halve once there, far above rounding): no stagnation stop; the rounding floor still applies
    adapted = _adapt("curvature", disc, params, sign, fixed, tol, None, prob, stagnation=False)
    rep, system = adapted.rep, adapted.system
    _check_finite_values("curvature", rep, adapted.values, system.condition_number)
    near = system.condition_number > NEAR_SINGULAR_FACTOR * disc.condition_scale(params, rep.resolution)
    warnings = list(adapted.notes)
    if near:
        warnings.append(f"operator near-singular: condition number {system.condition_number:.2e} at degree "
                        f"{rep.resolution}; tip quantities are not reliable")
    sol = FaceLoadSolution("curvature", "consistent", "hp", params, rep, condition_number=system.condition_number,
                           error_estimates=adapted.estimates, tip_values=adapted.values, notes=warnings,
                           choices=notes, near_singular=near, solver=solve, discretisation=disc, load=load)
    sol.elapsed_s = time.perf_counter() - start
    return sol

