"""Constant surface tension on the faces (Chapter III, (3.35), (3.41)).

Face conditions (3.35): ``sigma12 = 0`` and ``sigma22 = -gamma0 u2,11`` (the faces are strings of
tension ``gamma0``); with ``phi = u2,1`` the Dirichlet-to-Neumann map (3.32) gives (3.41)::

    gamma0 phi' + (zeta1/pi) PV int phi(r)/(r - x) dr = -sigma,        int phi = 0.

Tip behaviour: a finite opening angle ``phi(1) != 0`` and a log-singular ``u2,11``.  Energy identity
(docs/energy.md, (E3)): the flux into a tip is the strings' configurational flux
``F = gamma0 phi(1)^2`` (two faces), which equals the compliance ``G`` exactly.

``auto`` picks the enriched series (method ``spectral``) where ``gamma0 >= HP_BELOW zeta1`` and hp
collocation on a mesh graded to the tips below (its cost grows like ``log(zeta1/gamma0)``).
"""

from __future__ import annotations

import numpy as np

from .surface_model import SurfaceModel

#: the auto method: the enriched series where it meets tol cheaply, hp collocation on the graded mesh
#: (quasistatic.methods.hp) where gamma0/zeta1 is below this (propagate bench, small surface)
HP_BELOW = 0.1


def constant_tip_flux(gamma0: float, tip_slope: float) -> float:
    """(E3): ``gamma0 phi(1)^2``, the strings' configurational flux (two faces); bulk part zero."""
    return gamma0 * tip_slope * tip_slope


def face_traction(params, sign: float, rep, x) -> tuple[np.ndarray, np.ndarray]:
    """(3.35): ``sigma12 = 0``, ``sigma22 = -gamma0 u2,11``."""
    x = np.asarray(x, dtype=float)
    return np.zeros_like(x), -params.gamma0 * rep.curvature(x)


def tip_flux(params, sign: float, tip_values) -> float:
    """(E3) from the tip slope ``phi(1)``."""
    return constant_tip_flux(params.gamma0, tip_values["tip_slope"])


def auto_method(params, formulation: str) -> tuple[str, str]:
    """``spectral`` (the enriched series) or, for a thin tip layer, ``hp``; and why."""
    ratio = params.gamma0 / params.zeta1
    if ratio < HP_BELOW:
        return "hp", (f" (gamma0/zeta1 = {ratio:.3g} < {HP_BELOW:g}: hp collocation on a mesh graded to "
                      "the tips, whose cost grows like log(zeta1/gamma0); see `propagate bench`)")
    return "spectral", (" (Chebyshev series enriched with the tip singularities: the cheapest to a given "
                        "tol; see `propagate bench`)")


MODEL = SurfaceModel(
    name="constant", equation="(3.41) gamma0 phi' + (zeta1/pi) PV int phi/(r-x) dr = -sigma",
    primary="tip_slope", methods=("auto", "spectral", "chebyshev", "hp"),
    body_force_methods=("auto", "spectral", "chebyshev"), auto_method=auto_method, auto_body_force="spectral",
    face_traction=face_traction, tip_flux=tip_flux, normal_faces=True, shear_faces=False,
    # the energy criterion compares G = gamma0 phi(1)^2 (E3), whose relative error is about twice
    # the tip slope's, so G must meet tol too
    tol_also=("energy_release_rate",))
