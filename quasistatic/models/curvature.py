"""Curvature-dependent surface tension ``gamma~ = gamma0 + gamma1 u2,11`` (Chapter III, (3.59)-(3.64)).

Face conditions, linearised: ``sigma22 = -gamma0 u2,11`` and ``sigma12 = s gamma1 u2,111`` with the
shear sign ``s`` of the formulation (:func:`~quasistatic.models.parameters.shear_sign`): ``s = +1``
is (3.60) as printed, which (3.61), Theorem 2 and Table 3.2 use; ``s = -1`` is what the jump
momentum balance (3.14) linearises to.  With (3.32) they give (3.61)::

    gamma0 phi' + (1/pi) PV int (zeta1 phi + s zeta2 gamma1 phi'')(r)/(r - x) dr = -sigma,

with ``phi(+-1) = 0`` (3.63) and ``phi`` odd (3.64).  Tip behaviour: ``phi'' ~ b0 (1 - x)^(-1/2)``
with ``b0 != 0`` (not (3.62)), so the shear face traction is square-root singular and ``u2,11(1)``
finite.  Energy identity (docs/energy.md, (E4)-(E8)): the flux into a tip is that of the
Williams-type field with face shear ``tau r^(-1/2)``, ``tau = s gamma1 b0``:
``F = -pi (1 + nu)(3 - 4 nu) tau^2 / (2 (1 - nu))``, negative.

The printed operator's symbol ``zeta1 + gamma0 |k| - zeta2 gamma1 k^2`` changes sign at ``k*``
(:func:`oscillation_wavenumber`); the consistent one has a tip layer of width
:func:`~quasistatic.models.parameters.layer_width`, which decides the ``auto`` method.
"""

from __future__ import annotations

import math

import numpy as np

from .parameters import layer_width
from .surface_model import SurfaceModel

#: the auto method (consistent formulation): the weighted Galerkin series where the tip layer is thick,
#: hp collocation (quasistatic.methods.hpcurvature) where its width :func:`layer_width` is below this
#: (propagate bench, small surface)
HP_LAYER_BELOW = 0.01


def flux_coefficient(nu: float) -> float:
    """``c(nu) = pi (1 + nu)(3 - 4 nu) / (2 (1 - nu))`` of (E8): ``F = -c(nu) tau^2 / E``."""
    return math.pi * (1.0 + nu) * (3.0 - 4.0 * nu) / (2.0 * (1.0 - nu))


def curvature_tip_flux(nu: float, tau: float) -> float:
    """(E8): energy flux into one tip of the field with face shear ``sigma12 = tau r^(-1/2)``
    and a smooth opening; units ``E a`` for ``tau`` in ``E sqrt(a)``."""
    return -flux_coefficient(nu) * tau * tau


def face_traction(params, sign: float, rep, x) -> tuple[np.ndarray, np.ndarray]:
    """(3.60) with the shear sign ``s``: ``sigma12 = s gamma1 u2,111``, ``sigma22 = -gamma0 u2,11``."""
    x = np.asarray(x, dtype=float)
    return sign * params.gamma1 * rep.shear(x), -params.gamma0 * rep.curvature(x)


def tip_flux(params, sign: float, tip_values) -> float:
    """(E8) with ``tau = s gamma1 b0`` (the spline imposes ``phi''(1) = 0``: its ``b0`` is 0)."""
    return curvature_tip_flux(params.nu, sign * params.gamma1 * tip_values.get("b0", 0.0))


def tip_layer(params) -> float:
    """The tip layer's width (:func:`~quasistatic.models.parameters.layer_width`) of ``params``."""
    return layer_width(params.zeta1, params.zeta2, params.gamma0, params.gamma1)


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


def auto_method(params, formulation: str) -> tuple[str, str]:
    """``galerkin`` or, for the consistent formulation with a thin tip layer, ``hp``; and why."""
    layer = tip_layer(params)
    if formulation == "consistent" and layer < HP_LAYER_BELOW:
        return "hp", (f" (tip layer width {layer:.3g} < {HP_LAYER_BELOW:g}: hp collocation on a "
                      "mesh graded to the tips, whose cost grows like log(1/width); see `propagate bench`)")
    return "galerkin", (" (weighted Chebyshev basis, Petrov-Galerkin: the cheapest to a given tol; "
                        "see `propagate bench`)")


MODEL = SurfaceModel(
    name="curvature",
    equation="(3.61) gamma0 phi' + (1/pi) PV int (zeta1 phi + s zeta2 gamma1 phi'')/(r-x) dr = -sigma",
    primary="tip_curvature", methods=("auto", "spectral", "galerkin", "spline", "hp"),
    body_force_methods=("auto", "spectral", "galerkin"), auto_method=auto_method, auto_body_force="galerkin",
    face_traction=face_traction, tip_flux=tip_flux, normal_faces=True, shear_faces=True)
