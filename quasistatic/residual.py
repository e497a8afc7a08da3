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
    return principal_value(f, x, -1.0, 1.0, points)


def principal_value(f, x: float, lo: float, hi: float, points=()) -> float:
    """``PV int_lo^hi f(r)/(r - x) dr`` by QUADPACK (``x`` inside): the Cauchy weight on a window
    around ``x``, adaptive Gauss-Kronrod on either side; ``points`` are breakpoints of ``f``."""
    from scipy import integrate
    half = 0.5 * (hi - lo)
    delta = 0.5 * min(min(x - lo, hi - x), 0.05 * half)
    a, b = x - delta, x + delta
    opts = {"limit": max(400, 2 * len(points) + 50), "epsabs": 1e-14, "epsrel": 1e-12}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", integrate.IntegrationWarning)
        mid = integrate.quad(f, a, b, weight="cauchy", wvar=x, **opts)[0]
        left_pts = [p for p in points if lo < p < a]
        right_pts = [p for p in points if b < p < hi]
        left = integrate.quad(lambda r: f(r) / (r - x), lo, a, points=left_pts or None, **opts)[0]
        right = integrate.quad(lambda r: f(r) / (r - x), b, hi, points=right_pts or None, **opts)[0]
    return left + mid + right


def off_interval(f, x: float, lo: float, hi: float, points=()) -> float:
    """``int_lo^hi f(r)/(r - x) dr`` for ``x`` outside ``[lo, hi]``, by QUADPACK."""
    from scipy import integrate
    pts = sorted({p for p in points if lo < p < hi})
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", integrate.IntegrationWarning)
        return integrate.quad(lambda r: f(r) / (r - x), lo, hi, points=pts or None,
                              limit=max(400, 2 * len(pts) + 50), epsabs=1e-14, epsrel=1e-12)[0]


def residual_at(model: str, params, sign: float, rep, x: float, points=(), load=None) -> float:
    """The residual ``R(x)`` of the model's equation at one point ``|x| < 1``; under a face
    ``load`` (:mod:`quasistatic.loads`, at ``a = 1``, ``params.sigma`` its factor) the far field
    ``sigma`` is replaced by the face pressure ``sigma p(x)`` (docs/loads.md): ``R(x) = gamma phi' +
    zeta H[phi] + sigma p(x)``, point forces excluded (their jump conditions are not residuals)."""
    if MODELS[model].shear_faces:
        # QUADPACK's breakpoint rule (QAGP, with ``points``) also samples the ends, where the shear's
        # (1 - r)^(-1/2) is infinite; a single point has no weight, so it is taken as 0 there
        density = lambda r: (float(params.zeta1 * rep.slope(r) + params.zeta2 * face_traction(model, params, sign,
                                                                                                 rep, r)[0])
                             if abs(r) < 1.0 else 0.0)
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
