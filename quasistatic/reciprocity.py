"""Betti reciprocity of the static models: does a model have a stored energy?

A linear model with a potential energy is reciprocal: for two face pressure
distributions ``p_A``, ``p_B`` (even in ``x``, on both faces) with openings ``u_A``,
``u_B``, Betti's theorem gives ``W_AB = int p_A u_B = int p_B u_A = W_BA``.  LEFM and
constant tension (3.41) are (the operator ``zeta1 H d/dx - gamma0 d^2/dx^2`` acting on
``u2`` is symmetric); the curvature-dependent tension (3.59)-(3.61) is not, in either
shear sign: its shear face traction ``s gamma1 u2,111`` enters (3.61) through
``zeta2 H[.]``, a term with no symmetric counterpart.  Then no total potential energy,
and no energy release rate, exists for it (``docs/energy.md``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .fields import opening
from .methods import METHODS
from .models import MODELS
from .models.parameters import check_choice, check_finite, shear_sign, validate

#: default resolution per (model, method)
TERMS = {("lefm", "closed-form"): 64, ("constant", "spectral"): 64, ("constant", "chebyshev"): 400,
         ("curvature", "spectral"): 128, ("curvature", "galerkin"): 128,
         ("steigmann-ogden", "spectral"): 64, ("steigmann-ogden", "galerkin"): 64}
#: the largest resolution the tol loop climbs to
MAX_TERMS = 2048
#: the method ``auto`` picks: the cheapest series that takes a face pressure
AUTO = {"lefm": "closed-form", "constant": "spectral", "curvature": "galerkin", "steigmann-ogden": "spectral"}
_GX, _GW = np.polynomial.legendre.leggauss(256)
_THETA = 0.5 * np.pi * (_GX + 1.0)
_DX = 0.5 * np.pi * _GW * np.sin(_THETA)         # int_{-1}^{1} f dx = sum _DX f(cos theta)


@dataclass(frozen=True)
class Reciprocity:
    """Works of two face pressures on each other's openings (per face, units ``E a^2``).

    ``asymmetry = |W_AB - W_BA| / max(|W_AB|, |W_BA|)``; ``error_estimate`` bounds its error
    (difference from the half resolution, plus the rounding floor).  ``notes`` says where the
    resolution stopped short of ``tol``.
    """

    work_ab: float
    work_ba: float
    asymmetry: float
    error_estimate: float
    method: str
    resolution: int
    notes: tuple = ()


def _as_pressure(name: str, value):
    if callable(value):
        fn = value
    elif isinstance(value, (bool, str, bytes)) or not isinstance(value, (int, float, np.number)):
        # ValueError, as every bad input of the package (the CLI maps it to exit code 2)
        raise ValueError(f"{name} must be a number or a callable p(x), got {value!r}")  # noqa: TRY004
    else:
        c = check_finite(name, value)

        def fn(x, c=c):
            return np.full(np.shape(x), c)
    probe = np.linspace(-0.95, 0.95, 11)
    try:
        vals = np.asarray(fn(probe), dtype=float)
        mirror = np.asarray(fn(-probe), dtype=float)
    except (TypeError, ValueError, ArithmeticError, IndexError) as exc:
        raise ValueError(f"{name}: calling it on an array of x failed ({exc})") from None
    if vals.shape != probe.shape:
        raise ValueError(f"{name} must return an array of the shape of x, got shape {vals.shape}")
    if not np.all(np.isfinite(vals)):
        raise ValueError(f"{name} must be finite on the faces")
    if not np.allclose(vals, mirror, rtol=1e-12, atol=1e-14 * max(1.0, np.abs(vals).max())):
        raise ValueError(f"{name} must be even in x (a mode-I load)")
    return fn


def _opening(model, method, params, sign, terms, pressure):
    if model == "steigmann-ogden":
        from .methods.steigmann_series import solve_series
        return solve_series(params, terms, pressure=pressure, method=method)[0]
    return METHODS[(model, method)].under_pressure(params, sign, terms, pressure)


def _methods(model: str) -> tuple[str, ...]:
    """The methods of ``model`` that take a face pressure, ``auto`` first."""
    if model == "steigmann-ogden":
        return ("auto", "spectral", "galerkin")
    return ("auto",) + tuple(m for m in MODELS[model].methods[1:] if METHODS[(model, m)].hook("under_pressure"))


def reciprocity(model: str, *, nu: float, gamma0: float = 0.0, gamma1: float = 0.0,
                formulation: str = "consistent", loads=(1.0, lambda x: x * x),
                method: str = "auto", terms: int | None = None, stretching: float = 0.0,
                bending: float = 0.0, tol: float = 1e-6) -> Reciprocity:
    """Betti asymmetry of ``model`` for the face pressures ``loads = (p_A, p_B)``.

    Parameters
    ----------
    model, nu, gamma0, gamma1, formulation
        As in :func:`quasistatic.solve` (scaled, ``E = 1``); ``steigmann-ogden`` takes
        ``gamma0``, ``stretching``, ``bending`` (:mod:`quasistatic.models.steigmann_ogden`).
    loads : pair
        Two even face pressures: numbers (uniform) or callables ``p(x)`` on arrays.
    method : str
        ``auto`` (closed-form series, enriched series, Petrov-Galerkin), or ``chebyshev``
        (constant), ``spectral``/``galerkin`` (curvature).
    terms : int, optional
        A fixed series resolution.  Without it the resolution doubles from :data:`TERMS` (per
        method) until the error estimate of the asymmetry is at most ``tol`` times it (or ``tol``
        where it is below 1), up to :data:`MAX_TERMS`; the notes say where it stops short (the printed
        formulation needs more terms than its ``k*``: at ``gamma1 = 0.001`` the default 128 gave
        0.237 +- 0.15, converged 0.417).
    tol : float
        Relative tolerance of the asymmetry when ``terms`` is not given.

    Returns
    -------
    Reciprocity
    """
    if model == "steigmann-ogden":
        from .models.steigmann_ogden import check_parameters
        params = check_parameters(nu, 0.0, gamma0, stretching, bending)
        sign = -1.0
    else:
        params = validate(model, nu, 1.0, gamma0, gamma1)
        sign = shear_sign(formulation) if model == "curvature" else -1.0
    check_choice("method", method, _methods(model))
    if method == "auto":
        method = AUTO[model]
    if isinstance(loads, (str, bytes)) or not hasattr(loads, "__len__") or len(loads) != 2:
        raise ValueError(f"loads must be a pair (p_A, p_B) of face pressures, got {loads!r}")
    p_a, p_b = _as_pressure("loads[0]", loads[0]), _as_pressure("loads[1]", loads[1])
    fixed = terms is not None
    if not fixed:
        terms = TERMS[(model, method)]
    if isinstance(terms, bool) or not isinstance(terms, (int, np.integer)) or not 4 <= terms <= MAX_TERMS:
        raise ValueError(f"terms must be an integer in 4..{MAX_TERMS}, got {terms!r}")
    if not (isinstance(tol, (int, float)) and not isinstance(tol, bool) and 0.0 < tol < 1.0):
        raise ValueError(f"tol must satisfy 0 < tol < 1, got {tol!r}")
    x = np.cos(_THETA)

    def works(k):
        u_a = opening(_opening(model, method, params, sign, k, p_a), x)
        u_b = opening(_opening(model, method, params, sign, k, p_b), x)
        return float(np.dot(_DX, p_a(x) * u_b)), float(np.dot(_DX, p_b(x) * u_a))

    def asym(w):
        scale = max(abs(w[0]), abs(w[1]), 1e-300)
        return abs(w[0] - w[1]) / scale

    k = int(terms)
    coarse, fine = works(k // 2), works(k)
    notes = ()
    while True:
        err = abs(asym(fine) - asym(coarse)) + 1e-13
        if fixed or err <= tol * min(1.0, max(asym(fine), 1e-300)) or err <= 1e-12:
            break
        if 2 * k > MAX_TERMS:
            why = (f"tol={tol:g} not met at the largest resolution {k} (error estimate {err:.2e} of the "
                   f"asymmetry {asym(fine):.4g})")
            notes = (why,)
            break
        k, coarse, fine = 2 * k, fine, works(2 * k)
    return Reciprocity(fine[0], fine[1], asym(fine), err, method, k, notes)
