"""Fields derived from a slope representation: opening, stresses, strains, faces.

A *representation* is what a discretisation returns: an object with
``slope(x)`` (``phi = u2,1``), ``curvature(x)`` (``phi'``), ``shear(x)``
(``phi''``) and, where the model has shear face tractions, ``hilbert_shear(x)``
(``H[phi'']``, on and off the faces).  Everything here is scaled (2.7):
lengths by ``a``, stresses by ``E``.

Notation: ``H[f](x) = (1/pi) PV int_{-1}^{1} f(r)/(r - x) dr`` (3.28).
"""

from __future__ import annotations

import numpy as np

from .models import MODELS

_GL_X, _GL_W = np.polynomial.legendre.leggauss(48)


def _graded_theta_rule(panels: int = 400, order: int = 6) -> tuple[np.ndarray, np.ndarray]:
    """Composite Gauss rule on ``[0, pi]``, panels graded quadratically towards ``theta = 0``."""
    gx, gw = np.polynomial.legendre.leggauss(order)
    edges = np.pi * np.linspace(0.0, 1.0, panels + 1) ** 2
    mid = 0.5 * (edges[1:] + edges[:-1])
    half = 0.5 * np.diff(edges)
    return (mid[:, None] + half[:, None] * gx).ravel(), (half[:, None] * gw).ravel()


_OUT_NODES, _OUT_WEIGHTS = _graded_theta_rule()


def opening(rep, x) -> np.ndarray:
    """``u2(x, 0) = -int_x^1 phi(r) dr`` (so ``u2(+-1) = 0``; ``phi`` odd gives ``u2`` even).

    Gauss-Legendre in ``theta = arccos r`` on ``[0, arccos |x|]``: smooth in
    ``theta`` for every representation here.
    """
    if hasattr(rep, "opening"):
        return rep.opening(x)
    x = np.asarray(x, dtype=float)
    th_x = np.arccos(np.clip(np.abs(x), -1.0, 1.0))
    th = 0.5 * th_x[..., None] * (_GL_X + 1.0)
    w = 0.5 * th_x[..., None] * _GL_W
    return -(rep.slope(np.cos(th)) * np.sin(th) * w).sum(axis=-1)


_VOL_X, _VOL_W = np.polynomial.legendre.leggauss(96)


def crack_volume(rep) -> float:
    """The crack's volume change ``Delta V = int [u2] dx = 2 int_{-1}^{1} u2 dx`` (both faces), units ``a^2``.

    The work-conjugate of the far-field load: at fixed load the energy release rate per tip
    is ``(sigma/4) d Delta V / da`` (E1).  Every representation here has it in closed form
    (``rep.crack_volume``); otherwise ``4 int_0^{pi/2} u2(cos t) sin t dt`` by 96-point
    Gauss-Legendre (:func:`crack_volume_by_quadrature`, the tests' independent check).
    """
    closed = getattr(rep, "crack_volume", None)
    return float(closed) if closed is not None else crack_volume_by_quadrature(rep)


def crack_volume_by_quadrature(rep) -> float:
    """``4 int_0^{pi/2} u2(cos t) sin t dt`` by 96-point Gauss-Legendre in ``t``; the integrand is
    smooth in ``t`` for the series and the closed form, and ``t^5 ln t``-like for the enriched series."""
    t = 0.25 * np.pi * (_VOL_X + 1.0)
    return float(4.0 * 0.25 * np.pi * np.dot(_VOL_W, opening(rep, np.cos(t)) * np.sin(t)))


def hilbert_outside(rep, x) -> np.ndarray:
    """``H[phi](x)`` for ``|x| > 1``: the representation's closed form where it has one
    (``hilbert_slope_outside``), else :func:`hilbert_outside_by_quadrature`."""
    if hasattr(rep, "hilbert_slope_outside"):
        return rep.hilbert_slope_outside(x)
    return hilbert_outside_by_quadrature(rep, x)


def hilbert_outside_by_quadrature(rep, x) -> np.ndarray:
    """``H[phi](x)`` for ``|x| > 1``, by parts: ``(phi(1) ln(x^2-1) - int phi'(r) ln|r-x| dr)/pi``.

    The remaining integral is taken in ``theta`` (``phi'(cos t) sin t`` is bounded);
    ``H[phi]`` is even in ``x`` for odd ``phi``.  With ``ln|x - r| = ln x + ln|1 - r/x|`` and the
    exact ``int phi' = 2 phi(1)`` (odd ``phi``) the two ``ln x`` terms cancel in closed form::

        H[phi](x) = (phi(1) ln(1 - 1/x^2) - int phi'(r) ln|1 - r/x| dr) / pi,

    so that far from the crack the quadrature's error in ``int phi'`` is not multiplied by ``ln x``
    (it made ``sigma22`` drift by 4e-8 relative at ``x = 1e8`` for the constant model).
    """
    x = np.abs(np.asarray(x, dtype=float))
    dphi = rep.curvature(np.cos(_OUT_NODES)) * np.sin(_OUT_NODES) * _OUT_WEIGHTS
    logs = np.log(np.abs(1.0 - np.cos(_OUT_NODES) / x[..., None]))
    tip = float(rep.slope(np.array(1.0)))
    return (tip * np.log1p(-1.0 / (x * x)) - logs @ dphi) / np.pi


def face_traction(model: str, params, sign: float, rep, x) -> tuple[np.ndarray, np.ndarray]:
    """Total tractions ``(sigma12, sigma22)`` on the upper face, units of ``E``: the model's face
    conditions (``face_traction`` of its :class:`~quasistatic.models.surface_model.SurfaceModel`).

    ``lefm``: traction free.  ``constant``: (3.35), ``sigma22 = -gamma u2,11``.
    ``curvature``: (3.60) with the shear sign ``s``: ``sigma12 = s gamma1 u2,111``,
    ``sigma22 = -gamma0 u2,11``.
    """
    return MODELS[model].face_traction(params, sign, rep, x)


def shear_hilbert(model: str, params, sign: float, rep, x, faces: bool = False) -> np.ndarray:
    """``H[sigma12](x)``; zero for models without shear face tractions.

    On the faces (``faces=True``) and for representations that solve (3.61) to
    high order (``hilbert_slope`` available), the equation itself is used:
    ``H[sigma12] = s gamma1 H[phi''] = -(sigma + gamma0 phi' + zeta1 H[phi]) / zeta2``.
    ``sum c_n U_{n-1}`` converges only like ``1/K`` at the tip (``c_n ~ n^-3``) while
    ``phi'`` and ``H[phi]`` converge at high order, so this is the accurate form of
    the face strain (3.33) up to the tip.  Not used for the spline, whose limit does
    not satisfy (3.61) near the centre, nor for ``zeta2 < 1e-3`` (``nu -> 1/2``).
    """
    x = np.asarray(x, dtype=float)
    if not MODELS[model].shear_faces:
        return np.zeros_like(x)
    if faces and hasattr(rep, "hilbert_slope") and params.zeta2 >= 1e-3:
        return -(params.sigma + params.gamma0 * rep.curvature(x)
                 + params.zeta1 * rep.hilbert_slope(x)) / params.zeta2
    return sign * params.gamma1 * rep.hilbert_shear(x)


def stress_ahead(model: str, params, sign: float, rep, x) -> np.ndarray:
    """``sigma22(x, 0)`` for ``|x| > 1`` with the far field added back, (3.34) + (3.36).

    ``sigma22 = sigma + zeta1 H[phi](x) + zeta2 H[sigma12](x)``.
    """
    x = np.asarray(x, dtype=float)
    if np.any(np.abs(x) <= 1.0):
        raise ValueError("stress_ahead is defined on the line ahead of the tips, |x| > 1")
    if hasattr(rep, "stress_ahead"):
        return rep.stress_ahead(x)
    return (params.sigma + params.zeta1 * hilbert_outside(rep, x)
            + params.zeta2 * shear_hilbert(model, params, sign, rep, x))


def face_strain(model: str, params, sign: float, rep, x) -> np.ndarray:
    """``u1,1`` on the faces with the far field, (3.33) + (3.37), ``E = 1``.

    ``u1,1 = -(1/zeta1) H[sigma12] + (1+nu)(1-2nu)(sigma22 - sigma) - nu(1+nu) sigma``,
    using ``(lambda+2mu)/(2mu(lambda+mu)) = 1/zeta1``, ``1/(2(lambda+mu)) = (1+nu)(1-2nu)``
    and ``lambda/(4mu(lambda+mu)) = nu(1+nu)`` in plane strain.
    """
    x = np.asarray(x, dtype=float)
    nu, sig = params.nu, params.sigma
    s22 = -params.gamma0 * rep.curvature(x) if MODELS[model].normal_faces else 0.0
    return (-shear_hilbert(model, params, sign, rep, x, faces=True) / params.zeta1
            + (1.0 + nu) * (1.0 - 2.0 * nu) * (s22 - sig) - nu * (1.0 + nu) * sig)


def reference_grid(n: int) -> np.ndarray:
    """``n`` points on ``[-1, 1]`` clustered at the tips (Chebyshev-Lobatto)."""
    return -np.cos(np.linspace(0.0, np.pi, n))


def face_displacement(model: str, params, sign: float, rep, x) -> np.ndarray:
    """``u1(x)`` on the faces, the integral of :func:`face_strain` from the centre (``u1`` odd)::

        u1 = -(s gamma1 / zeta1) int_0^x H[phi''] - (1+nu)(1-2nu) gamma0 phi(x) - (1-nu^2) sigma x

    using ``int_0^x u2,11 = phi(x)`` (``phi(0) = 0``) and ``(1+nu)(1-2nu) + nu(1+nu) = 1 - nu^2``.
    ``int_0^x H[phi'']`` is closed form (series) or exact log moments (spline).
    """
    x = np.asarray(x, dtype=float)
    nu = params.nu
    out = -(1.0 - nu**2) * params.sigma * x
    if MODELS[model].normal_faces:
        out = out - (1.0 + nu) * (1.0 - 2.0 * nu) * params.gamma0 * rep.slope(x)
    if MODELS[model].shear_faces:
        out = out - sign * params.gamma1 * rep.integral_hilbert_shear(x) / params.zeta1
    return out


def faces(model: str, params, sign: float, rep, n: int) -> tuple[np.ndarray, ...]:
    """Current-configuration faces ``x1 = X1 + u1``, ``x2 = +-u2`` on ``n`` reference points (3.3).

    Returns ``(X1, x1, x2_upper, x2_lower)``, scaled by ``a``.
    """
    big = reference_grid(n)
    u2 = opening(rep, big)
    u1 = face_displacement(model, params, sign, rep, big)
    return big, big + u1, u2, -u2
