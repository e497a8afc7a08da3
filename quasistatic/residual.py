"""Residual of the integro-differential equation by an independent quadrature.

The solvers integrate in closed form (Chebyshev, weighted Chebyshev) or by
product integration (spline).  Here the principal value is taken by QUADPACK
instead (``scipy.integrate.quad``: the Cauchy weight on a window around ``x``,
adaptive Gauss-Kronrod with endpoint extrapolation elsewhere), so an error in
a closed form or in an assembly shows up as a residual.

Every model's equation is ``R(x) = -sigma22 + H[zeta1 phi + zeta2 sigma12] + sigma = 0`` on the faces,
with the face tractions of the model's face conditions (:func:`quasistatic.fields.face_traction`):
for ``curvature`` (3.61) ``R(x) = gamma0 phi' + H[zeta1 phi + s zeta2 gamma1 phi''] + sigma``, for
``constant`` (3.41) ``R(x) = gamma phi' + zeta H[phi] + sigma``.
"""

from __future__ import annotations

import warnings

import numpy as np

from .fields import face_traction
from .models import MODELS


def _principal_value(f, x: float, points=()) -> float:
    """``PV int_{-1}^{1} f(r)/(r - x) dr`` by QUADPACK."""
    from scipy import integrate
    delta = 0.5 * min(1.0 - abs(x), 0.05)
    lo, hi = x - delta, x + delta
    opts = {"limit": max(400, 2 * len(points) + 50), "epsabs": 1e-14, "epsrel": 1e-12}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", integrate.IntegrationWarning)
        mid = integrate.quad(f, lo, hi, weight="cauchy", wvar=x, **opts)[0]
        left_pts = [p for p in points if -1.0 < p < lo]
        right_pts = [p for p in points if hi < p < 1.0]
        left = integrate.quad(lambda r: f(r) / (r - x), -1.0, lo,
                              points=left_pts or None, **opts)[0]
        right = integrate.quad(lambda r: f(r) / (r - x), hi, 1.0,
                               points=right_pts or None, **opts)[0]
    return left + mid + right


def residual_at(model: str, params, sign: float, rep, x: float, points=(), load=None) -> float:
    """The residual ``R(x)`` of the model's equation at one point ``|x| < 1``; under a face
    ``load`` (:mod:`quasistatic.loads`, at ``a = 1``, ``params.sigma`` its factor) the far field
    ``sigma`` is replaced by the face pressure ``sigma p(x)`` (docs/loads.md): ``R(x) = gamma phi' +
    zeta H[phi] + sigma p(x)``, point forces excluded (their jump conditions are not residuals)."""
    if MODELS[model].shear_faces:
        density = lambda r: float(params.zeta1 * rep.slope(r)
                                  + params.zeta2 * face_traction(model, params, sign, rep, r)[0])
    else:
        density = lambda r: params.zeta1 * float(rep.slope(r))
    hilbert = _principal_value(density, x, points) / np.pi
    if load is None:
        load_term = params.sigma
    elif load.point_forces(1.0):
        load_term = 0.0
    else:
        load_term = params.sigma * float(load.pressure(1.0, np.array(x)))
    return float(-face_traction(model, params, sign, rep, x)[1] + hilbert + load_term)


def max_residual(model: str, params, sign: float, rep, xs, points=(), load=None) -> float:
    """``max |R(x)|`` over the points ``xs``."""
    return float(max(abs(residual_at(model, params, sign, rep, float(x), points, load)) for x in xs))
