"""``solve``: choose a method and a resolution, solve, and attach the accuracy.

Resolution and error estimate.  Every discretisation here converges
algebraically in its resolution ``R`` (measured orders in the README, :data:`ORDER`);
the tip quantities at ``R/4, R/2, R`` give the ``error_estimate`` of the value at ``R``
(:func:`_estimates`).  With ``tol`` the resolution is doubled until the estimate of the
primary tip quantity is at most ``tol * max(|q|, 1e-300)`` (``tol`` is relative), up to
a cap; if the cap is reached the solution says so in ``warnings``.  For the printed
formulation fewer terms than the wavenumber ``k*`` of :func:`oscillation_wavenumber`
cannot resolve the solution: the estimate is then ``inf``.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping

import numpy as np

from .energy import compliance_release_rate, constant_tip_flux, curvature_tip_flux
from .fields import crack_volume, face_strain
from .methods import chebyshev, enriched, spectral, spline
from .methods.chebyshev import solve_chebyshev
from .methods.enriched import solve_enriched
from .methods.spectral import solve_weighted
from .methods.spline import solve_spline
from .models.lefm import LefmClosedForm
from .models.parameters import (
    FORMULATIONS,
    check_choice,
    check_finite,
    layer_width,
    shear_sign,
    validate,
)
from .solution import Solution, SolutionWarning

METHODS = {
    "lefm": ("auto", "closed-form"),
    "constant": ("auto", "spectral", "chebyshev", "hp"),
    "curvature": ("auto", "spectral", "galerkin", "spline", "hp"),
}
#: (first resolution in tol mode, cap, default fixed resolution or None -> tol mode)
RESOLUTION = {
    "chebyshev": (64, 4096, 400),
    "spectral": (16, 1024, None),
    "galerkin": (16, 512, None),
    "spline": (16, 1024, 30),
    "weighted": (8, 1024, None),
    "hp": (8, 48, None),
}
MIN_RESOLUTION = {"chebyshev": 1, "spectral": 2, "galerkin": 2, "spline": 4, "weighted": 1, "hp": 2}
#: methods with the mutual body force of Section 3.5 (quasistatic.models.bodyforce); "weighted" is the
#: square-root weighted basis of (3.108) without surface tension
BODY_FORCE_METHODS = {"lefm": ("auto", "weighted"), "constant": ("auto", "spectral", "chebyshev"),
                      "curvature": ("auto", "spectral", "galerkin")}
#: the largest fixed resolution per method: dense systems, solved at R, R/2 and R/4 for the
#: estimate (galerkin at 2048 takes about 7 s and 0.3 GB here; at 4096 over a minute)
MAX_RESOLUTION = {"chebyshev": 4096, "spectral": 2048, "galerkin": 2048, "spline": 2048, "weighted": 2048,
                  "hp": 64}
#: the constant model's auto method: the enriched series where it meets tol cheaply, hp collocation on
#: the graded mesh (quasistatic.methods.hp) where gamma0/zeta1 is below this (propagate bench, small surface)
HP_BELOW = 0.1
#: the curvature model's auto method (consistent formulation): the weighted Galerkin series where the
#: tip layer is thick, hp collocation (quasistatic.methods.hpcurvature) where its width
#: parameters.layer_width is below this (propagate bench, small surface)
HP_LAYER_BELOW = 0.01
DEFAULT_TOL = 1e-10
#: the condition number grows like resolution**p for a healthy operator; beyond
#: NEAR_SINGULAR_FACTOR times that, the operator is treated as near-singular.
#: algebraic order of the tip quantities (measured, README); used by the error estimate
#: ("enriched": the constant model's spectral method, whose convergence is fast but irregular)
#: ("hp": exponential in the degree, 0 selects the estimate for that; "hp-constant": the constant
#: model's hp, whose convergence in the degree is settled and geometric, TAIL selects the geometric
#: tail for it, :func:`_estimates`)
TAIL = -1
ORDER = {"chebyshev": 2, "spectral": 4, "galerkin": 4, "spline": 1, "enriched": 2, "weighted": 4,
         "hp": 0, "hp-constant": TAIL}
CONDITION_GROWTH = {"chebyshev": 1, "spectral": 1, "galerkin": 1, "spline": 3, "enriched": 3, "weighted": 1,
                    "hp": 2, "hp-constant": 2}
#: the geometric tail is trusted where the observed ratio of successive changes is below this
#: (the constant model's hp: 0.01-0.02 per step of 4 in the degree, measured, docs/hp.md)
SETTLED = 0.1
#: ... and where the coarsest of the three resolutions is at least this (degree 4 is pre-asymptotic:
#: the ratio from 4, 8, 12 is half the later ones, and the tail underestimated G at 12)
TAIL_FROM = 8
#: the constant model's hp estimates are never below this many times ``condition number * eps``
#: (relative): near that floor of rounding (``cond * eps`` = 1e-12 to 4e-12) and of the grading
#: (at most 3e-12 against a mesh three levels deeper) the convergence in the degree slows, and the
#: tail underestimated (6.6e-12 against 2.2e-12 at gamma0 = 0.05, p = 20; docs/hp.md)
TAIL_FLOOR = 10.0
NEAR_SINGULAR_FACTOR = 1e4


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


def _discretise(model, method, params, sign, resolution, body=None):
    """One solve at one resolution: ``(representation, factored system or None)``."""
    if body is not None:
        from .models import bodyforce
        if model == "lefm":
            return bodyforce.solve_singular(resolution, params.zeta1, params.sigma, body)
        if model == "constant":
            solver = bodyforce.solve_enriched_body if method == "spectral" else bodyforce.solve_chebyshev_body
            return solver(resolution, params.gamma0, params.zeta1, params.sigma, body)
        return bodyforce.solve_weighted_body(resolution, params.zeta1, params.zeta2, params.gamma0,
                                             params.gamma1, params.sigma, sign, method, body)
    if method == "closed-form":
        return LefmClosedForm(params.sigma, params.zeta1), None
    if method == "chebyshev":
        return solve_chebyshev(resolution, params.gamma0, params.zeta1, params.sigma)
    if method == "hp" and model == "curvature":
        from .methods.hpcurvature import solve_hp_curvature
        return solve_hp_curvature(resolution, params.zeta1, params.zeta2, params.gamma0, params.gamma1,
                                  params.sigma, sign)
    if method == "hp":
        from .methods.hp import solve_hp
        return solve_hp(resolution, params.gamma0, params.zeta1, params.sigma)
    if model == "constant":
        return solve_enriched(resolution, params.gamma0, params.zeta1, params.sigma)
    if method == "spline":
        return solve_spline(resolution, params.zeta1, params.zeta2, params.gamma0,
                            params.gamma1, params.sigma, sign)
    return solve_weighted(resolution, params.zeta1, params.zeta2, params.gamma0,
                          params.gamma1, params.sigma, sign, method)


def scaling_tangent(model, method, params, sign, rep, system):
    """The representation of ``d phi / dt`` along the growth path ``(gamma0 e^-t, gamma1 e^-2t)``
    at fixed load: exact for the discrete system (each discretisation's ``scaling_tangent``)."""
    if method == "chebyshev":
        return chebyshev.scaling_tangent(rep, system, params.gamma0, params.zeta1)
    if method == "hp" and model == "curvature":
        from .methods import hpcurvature
        return hpcurvature.scaling_tangent(rep, system, params.zeta1, params.zeta2, params.gamma0,
                                           params.gamma1, sign)
    if method == "hp":
        from .methods import hp
        return hp.scaling_tangent(rep, system, params.gamma0, params.zeta1)
    if model == "constant":
        return enriched.scaling_tangent(rep, system, params.gamma0)
    module = spline if method == "spline" else spectral
    return module.scaling_tangent(rep, system, params.zeta2, params.gamma0, params.gamma1, sign)


def _tip_values(model, params, sign, rep, system, body=None) -> dict:
    """The tip quantities whose accuracy is estimated: tip slope and curvature, ``b0``, ``u1,1``
    at the tip (curvature), the compliance energy release rate and the tip energy flux.

    With a body force: the tip quantities, ``b0``, the crack volume and (``lefm``) the
    stress-intensity ratio; the energy quantities are not derived for it."""
    out = {"tip_slope": float(rep.tip_slope), "tip_curvature": float(rep.tip_curvature)}
    if body is not None:
        if hasattr(rep, "b0_from_equation") and params.zeta2 >= 1e-3:
            out["b0"] = rep.b0_from_equation(params.sigma, params.gamma0, params.zeta2, params.gamma1, sign)
        out["crack_volume"] = crack_volume(rep)
        if model == "lefm":
            out["stress_intensity_ratio"] = rep.intensity * params.zeta1 / params.sigma if params.sigma else 0.0
        return out
    if hasattr(rep, "b0_from_equation") and params.zeta2 >= 1e-3:
        out["b0"] = rep.b0_from_equation(params.sigma, params.gamma0, params.zeta2, params.gamma1, sign)
    elif hasattr(rep, "b0"):
        out["b0"] = float(rep.b0)
    if model == "curvature":
        out["tip_face_strain"] = float(face_strain(model, params, sign, rep, np.array(1.0)))
    tangent = scaling_tangent(model, rep.method, params, sign, rep, system)
    out["crack_volume"] = crack_volume(rep)
    out["energy_release_rate"] = compliance_release_rate(params.sigma, out["crack_volume"],
                                                         crack_volume(tangent))
    if model == "curvature":
        # the spline imposes phi''(1) = 0, so its b0 (and hence its flux) is 0
        out["tip_energy_flux"] = curvature_tip_flux(params.nu, sign * params.gamma1 * out.get("b0", 0.0))
    else:
        out["tip_energy_flux"] = constant_tip_flux(params.gamma0, out["tip_slope"])
    return out


def _primary_value(model: str, params, rep, body=None) -> float:
    """The primary tip quantity of :func:`_primary` straight from the representation."""
    if body is not None and model == "lefm":
        return rep.intensity * params.zeta1 / params.sigma if params.sigma else 0.0
    return float(rep.tip_curvature if model == "curvature" else rep.tip_slope)


class _Level:
    """One coarser resolution of an error estimate: the representation and system are solved
    when the level is made; the tip quantities other than the primary one only when asked for."""

    def __init__(self, resolution, solve, tip_values, key, primary):
        self.resolution = resolution
        self.rep, self.system = solve() if solve is not None else (None, None)
        self._tip_values, self._full = tip_values, None
        self.primary = {key: primary(self.rep)} if primary is not None else {}

    @classmethod
    def known(cls, resolution, rep, system, full: dict, key: str) -> _Level:
        """A level whose tip quantities are all computed already (the previous finest)."""
        out = cls(resolution, None, None, None, None)
        out.rep, out.system, out._full, out.primary = rep, system, full, {key: full[key]}
        return out

    def full(self) -> dict:
        if self._full is None:
            self._full = self._tip_values(self.rep, self.system)
        return self._full


class _Estimates(Mapping):
    """The error estimates of :func:`_estimates`, the primary quantity's at once and the others
    (two more sets of tip quantities at the coarser resolutions) on first access; picklable as
    the plain dict it stands for."""

    def __init__(self, fine: dict, coarse: _Level, coarser: _Level | None, order: int, floor: float = 0.0):
        if order == TAIL and (coarser is None or coarser.resolution < TAIL_FROM):
            order = 0
        self._fine, self._coarse, self._coarser, self._order = fine, coarse, coarser, order
        self.floor = floor
        keys = list(coarse.primary)
        self._primary = _estimates({k: fine[k] for k in keys}, coarse.primary,
                                   coarser.primary if coarser is not None else None, order, floor)
        self._all = None

    def floored(self, floor: float) -> _Estimates:
        """The same estimates with the rounding floor ``floor`` (relative, :func:`_estimates`)."""
        return _Estimates(self._fine, self._coarse, self._coarser, self._order, floor)

    def _everything(self) -> dict:
        if self._all is None:
            self._all = _estimates(self._fine, self._coarse.full(),
                                   self._coarser.full() if self._coarser is not None else None,
                                   self._order, self.floor)
        return self._all

    def __getitem__(self, k):
        if k in self._primary:
            return self._primary[k]
        return self._everything()[k]

    def __iter__(self):
        return iter(self._everything())

    def __len__(self) -> int:
        return len(self._everything())

    def __reduce__(self):
        return (dict, (dict(self._everything()),))

    def __repr__(self) -> str:
        return repr(dict(self._everything()))


def _estimates(fine: dict, coarse: dict, coarser: dict | None, order: int, floor: float = 0.0) -> dict:
    """Error estimates of the tip quantities at the finest of ``R/4, R/2, R``.

    With ``d = q(R) - q(R/2)`` and the observed ratio ``rho = |d| / |q(R/2) - q(R/4)|``,
    the error of ``q(R)`` is about ``|d| rho / (1 - rho)`` (geometric tail) and, for a
    method of order ``p``, asymptotically ``|d| / (2^p - 1)`` and ``|d_prev| / ((2^p-1) 2^p)``.
    The estimate is twice the largest of the three; with only a pair it is ``|d|``, and
    when ``rho >= 1/2`` (no convergence yet) ``|d| max(1, 2 rho / (1 - rho))``.  ``order = 0``
    (exponential convergence, hp): ``|d| max(1, 2 rho / (1 - rho))`` throughout.
    ``order = TAIL`` (settled geometric convergence, the constant model's hp): twice the geometric
    tail, ``2 |d| rho / (1 - rho)``, where ``rho < SETTLED``, else as for ``order = 0``.  No
    estimate is below ``floor |q(R)|`` (``floor``, relative, where changes of the resolution no
    longer measure the error; 0 but for the constant model's hp, ``rounding`` in :func:`solve`).
    """
    est = {}
    for k, v in fine.items():
        c = coarse[k]
        if math.isinf(v) and v == c:
            est[k] = 0.0
            continue
        prev = abs(c - coarser[k]) if coarser is not None and math.isfinite(coarser[k]) else None
        est[k] = max(_estimate(abs(v - c), prev, order), floor * abs(v))
    return est


def _estimate(d: float, prev: float | None, order: int) -> float:
    """One quantity's estimate of :func:`_estimates` from its last change ``d`` and the one
    before, ``prev`` (None with only a pair)."""
    if prev is None or prev == 0.0:
        return d
    rho = d / prev
    if order == TAIL and rho < SETTLED:
        return 2.0 * d * rho / (1.0 - rho)
    if order in (0, TAIL) or rho >= 0.5:
        # exponential convergence (hp, steps of the degree): the error of q(R) is below the last
        # change |d| once the ratio is below 1/2; |d| itself is the estimate, which the
        # pre-asymptotic degrees (ratio not yet settled) need.  An algebraic order with no
        # convergence yet (rho >= 1/2, e.g. two changes at rounding level): the same
        return d * max(1.0, 2.0 * rho / (1.0 - rho)) if rho < 1.0 else d
    # the last floor guards against an error that changes sign between R/2 and R
    # (then d is accidentally small): error(R) ~ error(R/2) / 2^p ~ |d_prev| / ((2^p-1) 2^p)
    return max(d * max(2.0 * rho / (1.0 - rho), 2.0 / (2.0**order - 1.0)),
               2.0 * prev / ((2.0**order - 1.0) * 2.0**order))


def oscillation_wavenumber(params, sign: float) -> float:
    """Where the printed operator's symbol ``zeta1 + gamma0 |k| - zeta2 gamma1 k^2`` changes sign.

    Solutions of the printed formulation oscillate with about this wavenumber;
    a Chebyshev-type basis with fewer than ``k*`` terms cannot represent them, and
    all its resolutions may agree on a wrong answer.  0 for the consistent sign.
    """
    if sign < 0:
        return 0.0
    a = params.zeta2 * params.gamma1
    if a <= 0:
        return math.inf
    return (params.gamma0 + math.sqrt(params.gamma0**2 + 4.0 * a * params.zeta1)) / (2.0 * a)


#: the tol loop stops when the estimate no longer halves and is below this many times
#: ``condition number * eps * |q|`` (rounding amplified by the conditioning)
STAGNATION_FACTOR = 1000.0


def _primary(model: str, body=None) -> str:
    if body is not None and model == "lefm":
        return "stress_intensity_ratio"
    return "tip_curvature" if model == "curvature" else "tip_slope"


def _residual_points(model: str, method: str, resolution: int) -> tuple:
    """Points that are not collocation points, where the residual is checked."""
    if method == "spline":
        h = 1.0 / resolution
        j = np.unique(np.linspace(1, resolution - 1, 8).astype(int))
        return tuple(np.concatenate([(j + 0.25) * h, [1.0 - 0.25 * h]]))
    if method in ("chebyshev", "hp") or model == "constant":
        return (0.0, 0.3, 0.6, 0.9, 0.99)
    if method in ("spectral", "galerkin"):
        # midpoints (in theta) between collocation points, kept 1e-3 from the tip where
        # QUADPACK's endpoint extrapolation is still reliable
        j = np.unique(np.linspace(1, resolution - 1, 8).astype(int))
        x = np.cos(j * np.pi / (2 * resolution))
        return tuple(x[x <= 0.999]) + (0.0, 0.999)
    return ()


def _layer(params) -> float:
    """The curvature model's tip-layer width (:func:`quasistatic.models.parameters.layer_width`)."""
    return layer_width(params.zeta1, params.zeta2, params.gamma0, params.gamma1)


def _condition_scale(model: str, kind: str, params, resolution: int) -> float:
    """The condition number a healthy operator has at this resolution: ``resolution**p``
    (:data:`CONDITION_GROWTH`), and for the curvature model's hp method also the ratio
    ``zeta1 / (zeta2 gamma1)`` of the symbol's extremes in ``psi`` (``zeta1 + gamma0 k +
    zeta2 gamma1 k^2`` over ``k^2``), which the equilibrated system inherits (docs/hp.md)."""
    scale = float(resolution) ** CONDITION_GROWTH[kind]
    if model == "curvature" and kind == "hp":
        scale *= max(1.0, params.zeta1 / (params.zeta2 * params.gamma1))
    return scale


def check_arguments(model: str, *, nu: float, sigma: float, gamma0: float = 0.0, gamma1: float = 0.0,
                    formulation: str = "consistent", method: str = "auto", nodes: int | None = None,
                    terms: int | None = None, tol: float | None = None, body_force=None) -> tuple:
    """Validate the arguments of :func:`solve` without solving (what sweeps check for every point
    before they start): ``(params, method, tol, notes)`` with ``auto`` resolved; ``ValueError``
    naming the argument otherwise (resolution bounds included)."""
    check_choice("model", model if isinstance(model, str) else repr(model), tuple(METHODS))
    params = validate(model, nu, sigma, gamma0, gamma1)
    if body_force is not None:
        check_choice("method (with a body force)", method, BODY_FORCE_METHODS[model])
        notes = []
        if method == "auto":
            method = {"lefm": "weighted", "constant": "spectral", "curvature": "galerkin"}[model]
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
            _check_resolution("terms", fixed, MIN_RESOLUTION[method], MAX_RESOLUTION[method], method)
        return params, method, tol, notes
    check_choice("method", method, METHODS[model])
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
        method = {"lefm": "closed-form", "constant": "spectral", "curvature": "galerkin"}[model]
        if model == "constant" and params.gamma0 < HP_BELOW * params.zeta1:
            method = "hp"
        layer = _layer(params) if model == "curvature" else 1.0
        if model == "curvature" and formulation == "consistent" and layer < HP_LAYER_BELOW:
            method = "hp"
        notes.append(f"auto picked method {method!r}" + {
            "lefm": " (exact)",
            "constant": (" (Chebyshev series enriched with the tip singularities: the cheapest to a "
                         "given tol; see `propagate bench`)") if method == "spectral" else
                        (f" (gamma0/zeta1 = {params.gamma0 / params.zeta1:.3g} < {HP_BELOW:g}: hp collocation "
                         "on a mesh graded to the tips, whose cost grows like log(zeta1/gamma0); see "
                         "`propagate bench`)"),
            "curvature": (" (weighted Chebyshev basis, Petrov-Galerkin: the cheapest to a given tol; "
                          "see `propagate bench`)") if method == "galerkin" else
                         (f" (tip layer width {layer:.3g} < {HP_LAYER_BELOW:g}: hp collocation on a "
                          "mesh graded to the tips, whose cost grows like log(1/width); see `propagate bench`)")}[model])
    if model == "curvature" and method == "hp" and formulation != "consistent":
        raise ValueError("method 'hp' of model 'curvature' solves formulation 'consistent' only: the printed "
                         "operator's symbol changes sign at k* (oscillations along the whole crack), which a "
                         "mesh graded to the tips does not resolve; use method 'galerkin' or 'spectral'")
    if nodes is not None and method != "spline":
        raise ValueError(f"nodes is the resolution of method 'spline'; method {method!r} takes terms")
    if terms is not None and method not in ("chebyshev", "spectral", "galerkin", "hp"):
        raise ValueError(f"terms is not a parameter of method {method!r}"
                         + (" (use nodes)" if method == "spline" else ""))
    if nodes is not None or terms is not None:
        fixed = nodes if nodes is not None else terms
        _check_resolution("nodes" if method == "spline" else "terms", fixed, MIN_RESOLUTION.get(method, 1),
                          MAX_RESOLUTION.get(method, 4096), method)
    return params, method, tol, notes


def solve(model: str, *, nu: float, sigma: float, gamma0: float = 0.0, gamma1: float = 0.0,
          formulation: str = "consistent", method: str = "auto", nodes: int | None = None,
          terms: int | None = None, tol: float | None = None, body_force=None,
          stretching: float = 0.0, bending: float = 0.0) -> Solution:
    """Solve the static crack problem at a fixed (scaled) crack length.

    Parameters
    ----------
    model : {"lefm", "constant", "curvature"}
        No surface properties; constant tension (3.41); curvature-dependent tension (3.61).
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
        ``hp`` (constant: :mod:`quasistatic.methods.hp`); ``spectral``, ``galerkin``, ``spline``, ``hp``
        (curvature, ``hp`` for the consistent formulation: :mod:`quasistatic.methods.hpcurvature`).
        ``auto`` picks ``hp`` where the tip layer is thin (``gamma0 < 0.1 zeta1``; layer width
        below :data:`HP_LAYER_BELOW`) and says so in the notes.
    nodes : int, optional
        Spline intervals ``N`` on ``[0, 1]`` (``spline`` only, ``>= 4``).
    terms : int, optional
        Unknown coefficients (``chebyshev``, ``spectral``, ``galerkin``, ``>= 1``), or the degree
        ``p`` (``hp``, ``>= 2``).
    tol : float, optional
        Relative tolerance on the primary tip quantity; the resolution is chosen to meet it.
    stretching, bending : float
        ``steigmann-ogden`` only: the surface stretching modulus / ``(E a)`` and the bending
        rigidity / ``(E a^3)`` (:func:`quasistatic.steigmann.solve_steigmann_ogden`, which this
        dispatches to; its result is a :class:`~quasistatic.steigmann.SteigmannOgdenSolution`).
    body_force : quasistatic.models.bodyforce.BodyForce, optional
        The mutual body force of Section 3.5 ((3.108)-(3.110)); methods ``weighted`` (``lefm``),
        ``chebyshev`` (``constant``), ``spectral``/``galerkin`` (``curvature``).

    Returns
    -------
    Solution
    """
    if model == "steigmann-ogden":
        from .steigmann import solve_steigmann_ogden
        if gamma1 or nodes is not None or body_force is not None or formulation != "consistent":
            raise ValueError("model 'steigmann-ogden' takes nu, sigma, gamma0, stretching, bending, method "
                             "(spectral, galerkin), terms or tol")
        return solve_steigmann_ogden(nu=nu, sigma=sigma, gamma0=gamma0, stretching=stretching, bending=bending,
                                     terms=terms, tol=tol, method="spectral" if method == "auto" else method)
    if stretching or bending:
        raise ValueError("stretching and bending are parameters of model 'steigmann-ogden'")
    start = time.perf_counter()
    params, method, tol, notes = check_arguments(model, nu=nu, sigma=sigma, gamma0=gamma0, gamma1=gamma1,
                                                 formulation=formulation, method=method, nodes=nodes,
                                                 terms=terms, tol=tol, body_force=body_force)
    sign = shear_sign(formulation) if model == "curvature" else -1.0
    if model != "curvature":
        formulation = "n/a"

    if method == "closed-form":
        rep, _ = _discretise(model, method, params, sign, 0)
        sol = Solution(model, formulation, method, params, rep, notes=notes)
        sol.elapsed_s = time.perf_counter() - start
        return sol

    first, cap, default = RESOLUTION[method]

    def coarser(r: int) -> int:
        """The next coarser resolution of the estimate: halved, or p - 4 for hp (exponential
        convergence in p: doubling would overshoot)."""
        return r - 4 if method == "hp" else r // 2

    def finer(r: int) -> int:
        return r + 4 if method == "hp" else 2 * r
    fixed = nodes if nodes is not None else terms
    if fixed is not None:
        fixed = _check_resolution("nodes" if method == "spline" else "terms", fixed,
                                  MIN_RESOLUTION[method], MAX_RESOLUTION[method], method)
    elif tol is None and default is not None:
        fixed = default
    elif tol is None:
        tol = DEFAULT_TOL

    warnings = list(notes)
    key = _primary(model, body_force)
    kind = {("constant", "spectral"): "enriched", ("constant", "hp"): "hp-constant"}.get((model, method), method)
    order = ORDER[kind]
    minimum = MIN_RESOLUTION[method]
    k_star = oscillation_wavenumber(params, sign) if model == "curvature" and method in (
        "spectral", "galerkin") else 0.0
    if fixed is None and k_star > first:
        first = min(cap, 2 ** math.ceil(math.log2(k_star)))
    if fixed is None and kind == "hp-constant":
        from .methods.hp import mesh_floor_reached, start_degree
        first = min(cap, start_degree(tol))
        if mesh_floor_reached(params.gamma0 / params.zeta1):
            # the grading's error, which no degree shows, is not estimated there (the estimate is
            # set to inf below): climbing in the degree would only cost time
            fixed = first

    def values(r):
        rep_r, system_r = _discretise(model, method, params, sign, r, body_force)
        return rep_r, system_r, _tip_values(model, params, sign, rep_r, system_r, body_force)

    def level(r):
        """A coarser resolution of the estimate: its primary tip quantity now, the rest on demand."""
        return _Level(r, lambda r=r: _discretise(model, method, params, sign, r, body_force),
                      lambda rep_r, system_r: _tip_values(model, params, sign, rep_r, system_r, body_force),
                      key, lambda rep_r: _primary_value(model, params, rep_r, body_force))

    def rounding(system_r) -> float:
        """The relative floor of the constant model's hp estimates (``order = TAIL``):
        ``TAIL_FLOOR * condition number * eps``; 0 for the other estimates."""
        return TAIL_FLOOR * system_r.condition_number * np.finfo(float).eps if order == TAIL else 0.0

    if fixed is not None:
        rep, system, now = values(fixed)
        if coarser(fixed) >= minimum:
            half = level(coarser(fixed))
            quarter = level(coarser(coarser(fixed))) if coarser(coarser(fixed)) >= minimum else None
        else:
            half, quarter = level(finer(fixed)), None
        est = _Estimates(now, half, quarter, order, rounding(system))
    else:
        res = first
        also = ("energy_release_rate",) if model == "constant" and body_force is None else ()
        older = level(coarser(coarser(first))) if coarser(coarser(first)) >= minimum else None
        prev_vals = level(max(coarser(first), minimum))
        last = math.inf

        def met(e, now) -> bool:
            # constant tension: the energy criterion compares G = gamma0 phi(1)^2 (E3), whose
            # relative error is about twice the tip slope's, so G must meet tol too
            return all(e[k] <= tol * max(abs(now[k]), 1e-300) for k in (key, *also))
        while True:
            rep, system, now = values(res)
            est = _Estimates(now, prev_vals, older, order)
            q = abs(now[key])
            if order == TAIL and met(est, now):
                # the changes in the degree do not see the rounding and the grading: their floor
                # (a Hager estimate) only where the estimate would be accepted
                est = est.floored(rounding(system))
            if met(est, now):
                break
            if finer(res) > cap:
                warnings.append(f"tol={tol:g} not met at the largest resolution {res} "
                                f"(error estimate {est[key]:.2e}); returned that resolution")
                break
            # (the condition number, a Hager estimate, only where the estimate stopped halving)
            if est[key] >= 0.5 * last and est[key] <= (
                    STAGNATION_FACTOR * system.condition_number * np.finfo(float).eps * max(q, 1e-300)):
                # doubling no longer helps: the estimate sits at rounding amplified by the
                # conditioning; more unknowns would only cost time
                warnings.append(f"tol={tol:g} not met: the error estimate {est[key]:.2e} stagnates (it no "
                                f"longer halves as the resolution doubles) within {STAGNATION_FACTOR:g} x "
                                f"condition number ({system.condition_number:.2e}) x eps at resolution {res}; "
                                "more unknowns would only cost time: returned that resolution")
                break
            last = est[key]
            older, prev_vals, res = prev_vals, _Level.known(res, rep, system, now, key), finer(res)
        if order == TAIL and not est.floor:
            est = est.floored(rounding(system))

    if method == "hp" and model == "constant":
        from .methods.hp import SMALLEST, mesh_floor_reached
        if mesh_floor_reached(params.gamma0 / params.zeta1):
            est = {k: math.inf for k in est}
            warnings.append(f"tol not met: the mesh graded to the tips stops at elements of {SMALLEST:g} "
                            f"(below, the condition number would floor any estimate), above what gamma0/zeta1 = "
                            f"{params.gamma0 / params.zeta1:.3g} needs; its error is not estimated (README, Limits)")
    if rep.resolution < k_star:
        est = {k: math.inf for k in est}
        warnings.append(f"under-resolved: the printed operator's symbol changes sign at k* = {k_star:.4g}, "
                        f"more than the {rep.resolution} terms used; the solution oscillates on that scale "
                        "and no error estimate is possible (use terms >= k* or tol)")
    cond = system.condition_number
    near = cond > NEAR_SINGULAR_FACTOR * _condition_scale(model, kind, params, rep.resolution)
    if near:
        why = "the body force's strength" if body_force is not None else "Theorem 2"
        warnings.append(f"operator near-singular: condition number {cond:.2e} at resolution "
                        f"{rep.resolution} ({why}); tip quantities are not reliable")
    if method == "spline":
        warnings.append("spline collocation (3.72) imposes phi''(1) = 0 and skips [0, h]: it converges "
                        "to (3.61) plus a concentrated centre load (see centre_load), not to (3.61); "
                        "error_estimate measures convergence to that limit")
    if method == "chebyshev":
        warnings.append("constant tension: u2,11 and the face stress are log-singular at the tip; "
                        "tip_slope converges like terms^-2")
    def checked(k):
        return (k != "tip_curvature" or model == "curvature") and (k != "tip_slope" or model != "lefm")
    if not all(math.isfinite(v) for k, v in now.items() if checked(k)):
        bad = [k for k, v in now.items() if not math.isfinite(v) and checked(k)]
        raise ValueError(f"the solve at resolution {rep.resolution} gave non-finite {', '.join(bad)} "
                         f"(condition number {cond:.3g}): the parameters are beyond what the discretisation "
                         "represents (README, Limits)")
    if body_force is not None:
        from .solution import BodyForceSolution
        warnings.append(f"mutual body force ({body_force.description}; Section 3.5): the energy "
                        "quantities, the stress ahead and the face strain are not derived for it")
        sol = BodyForceSolution(model, formulation, method, params, rep, condition_number=cond,
                                error_estimates=est, tip_values=now, notes=warnings, near_singular=near,
                                body_force=body_force)
    else:
        sol = Solution(model, formulation, method, params, rep, condition_number=cond,
                       error_estimates=est, tip_values=now, notes=warnings, near_singular=near)
    if near or params.sigma < 0:
        import warnings as _warnings
        _warnings.warn(("operator near-singular (Theorem 2): " if near else "closing load sigma < 0: ")
                       + f"{model} at nu = {params.nu:g}, gamma0 = {params.gamma0:g}, gamma1 = {params.gamma1:g}; "
                       "see Solution.warnings", SolutionWarning, stacklevel=2)
    sol.elapsed_s = time.perf_counter() - start
    return sol
