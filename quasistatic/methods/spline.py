"""Natural cubic spline collocation with product integration, (3.70)-(3.72).

The dissertation's method for the curvature-dependent model, implemented as
printed (only the sign ``s`` of the shear term is a choice, see
:func:`quasistatic.models.parameters.shear_sign`).  With the odd symmetry (3.64),
(3.61) becomes (3.71)::

    gamma0 phi'(x) + (2/pi) int_0^1 (zeta1 phi(r) + s zeta2 gamma1 phi''(r)) r/(r^2 - x^2) dr = -sigma.

``nodes = N`` equal intervals on ``[0, 1]`` with knots ``x_1 = 0 < ... < x_{N+1} = 1``;
``S`` is the natural cubic spline (3.70) through ``y_1 = 0, y_2, ..., y_N, y_{N+1} = 0``
(so ``S(0) = S''(0) = S(1) = S''(1) = 0``); the unknowns ``y_2..y_N`` are fixed
by collocating (3.71) at the midpoints ``t_i`` of the intervals ``2..N`` (3.72).
(3.72) as printed omits the factor ``2/pi`` of (3.71); with it the method
reproduces all 27 entries of Table 3.2 at ``N = 30``, and only there.

The integrals are done exactly on each interval (product integration): with
``r/(r^2 - t^2) = (1/(r - t) + 1/(r + t))/2`` the moments
``J_p = int_0^h s^p/(s - d) ds`` follow from ``J_0 = log|(h - d)/d|`` and
``J_p = d J_{p-1} + h^p / p``; when ``|d| > 4h`` that recurrence loses digits and
the (then analytic) moment is taken by 16-point Gauss-Legendre, exact to rounding.

What the method converges to: it imposes ``phi''(1) = 0`` and never collocates
in ``[0, h]``.  The exact solution of (3.61) has ``phi'' ~ b0 (1-x)^(-1/2)``,
so the spline limit is a different function, whose residual in the first
interval grows like ``1/h``: a concentrated load at the crack centre
(:func:`centre_load`).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from ..numerics.linalg import FactoredSystem
from .spectral import curvature_scaling_tangent

_GL_X, _GL_W = np.polynomial.legendre.leggauss(16)


def moments(h: float, d: np.ndarray) -> np.ndarray:
    """``J_p(d) = PV int_0^h s^p / (s - d) ds`` for ``p = 0..3``; shape ``d.shape + (4,)``.

    The logarithm of a zero distance (``d = 0`` or ``d = h``, a knot) is dropped:
    for a continuous integrand the two intervals that share the knot cancel it.
    """
    d = np.asarray(d, dtype=float)
    out = np.empty(d.shape + (4,))
    near = np.abs(d) <= 4.0 * h
    dn = d[near]
    # a point within rounding of a knot is on the knot: drop both logs consistently
    dn = np.where(np.abs(dn) < 1e-11 * h, 0.0, dn)
    dn = np.where(np.abs(h - dn) < 1e-11 * h, h, dn)
    with np.errstate(divide="ignore"):
        la = np.log(np.abs(h - dn))
        lb = np.log(np.abs(dn))
    la[~np.isfinite(la)] = 0.0
    lb[~np.isfinite(lb)] = 0.0
    j = [la - lb]
    for p in range(1, 4):
        j.append(dn * j[-1] + h**p / p)
    out[near] = np.stack(j, axis=-1)
    df = d[~near]
    s = 0.5 * h * (_GL_X + 1.0)
    w = 0.5 * h * _GL_W
    kern = w / (s - df[:, None])
    out[~near] = np.stack([kern @ s**p for p in range(4)], axis=-1)
    return out


def log_moments(h: float, d: np.ndarray) -> np.ndarray:
    """``L_p(d) = int_0^h s^p ln|s - d| ds`` for ``p = 0, 1``; shape ``d.shape + (2,)``.

    With ``u = s - d``: ``int ln|u| = u ln|u| - u`` and ``int (u + d) ln|u| =
    u^2 ln|u| / 2 - u^2 / 4 + d (u ln|u| - u)``; ``u ln|u|`` is 0 at ``u = 0``.
    """
    d = np.asarray(d, dtype=float)

    def ulog(u):
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(u == 0.0, 0.0, u * np.log(np.abs(u)))

    def f0(u):
        return ulog(u) - u

    def f1(u):
        return 0.5 * u * ulog(u) - 0.25 * u * u + d * (ulog(u) - u)

    lo, hi = -d, h - d
    return np.stack([f0(hi) - f0(lo), f1(hi) - f1(lo)], axis=-1)


@lru_cache(maxsize=16)
def _spline_maps(nodes: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Polynomial coefficients of ``S_j`` and ``S_j''`` in ``s = r - x_j`` as linear maps of ``y``.

    Returns ``(C, C2, Z)``: ``C[j, p, k]`` is the coefficient of ``s^p`` in ``S_j``
    per unit ``y_k`` (all ``N + 1`` knot values), ``C2`` likewise for ``S_j''``, and
    ``Z`` maps ``y`` to the second derivatives ``z`` (natural end conditions).
    """
    n = nodes
    h = 1.0 / n
    d2 = np.zeros((n - 1, n + 1))
    i = np.arange(n - 1)
    d2[i, i] = 1.0
    d2[i, i + 1] = -2.0
    d2[i, i + 2] = 1.0
    tri = 4.0 * np.eye(n - 1) + np.eye(n - 1, k=1) + np.eye(n - 1, k=-1)
    z = np.zeros((n + 1, n + 1))
    z[1:n] = np.linalg.solve(tri, (6.0 / h**2) * d2)
    y = np.eye(n + 1)
    zj, zj1, yj, yj1 = z[:-1], z[1:], y[:-1], y[1:]
    alpha = yj1 / h - h * zj1 / 6.0
    beta = yj / h - h * zj / 6.0
    c = np.zeros((n, 4, n + 1))
    # z_{j+1} s^3/(6h) + z_j (h - s)^3/(6h) + alpha s + beta (h - s)       (3.70)
    c[:, 3] = (zj1 - zj) / (6.0 * h)
    c[:, 2] = zj / 2.0
    c[:, 1] = -h * zj / 2.0 + alpha - beta
    c[:, 0] = h**2 * zj / 6.0 + beta * h
    c2 = np.zeros((n, 4, n + 1))
    c2[:, 1] = (zj1 - zj) / h
    c2[:, 0] = zj
    return c, c2, z


def _kernel_moments(nodes: int, t: np.ndarray) -> np.ndarray:
    """``M[i, j, p] = int_{x_j}^{x_{j+1}} (r - x_j)^p r/(r^2 - t_i^2) dr``."""
    h = 1.0 / nodes
    xj = np.arange(nodes) * h
    return 0.5 * (moments(h, t[:, None] - xj[None, :]) + moments(h, -t[:, None] - xj[None, :]))


@lru_cache(maxsize=16)
def collocation_parts(nodes: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Parameter-free parts of (3.72): ``A = zeta1 A0 + gamma0 A1 + s zeta2 gamma1 A2``.

    Rows: collocation midpoints of intervals ``2..N``; columns: ``y_2..y_N``.
    """
    if nodes < 4:
        raise ValueError(f"nodes must be >= 4, got {nodes}")
    c, c2, _ = _spline_maps(nodes)
    h = 1.0 / nodes
    t = (np.arange(1, nodes) + 0.5) * h
    m = _kernel_moments(nodes, t)
    a0 = (2.0 / np.pi) * np.einsum("ijp,jpk->ik", m, c)[:, 1:nodes]
    a2 = (2.0 / np.pi) * np.einsum("ijp,jpk->ik", m, c2)[:, 1:nodes]
    rows = np.arange(1, nodes)
    s = h / 2.0
    a1 = (c[rows, 1] + 2.0 * c[rows, 2] * s + 3.0 * c[rows, 3] * s**2)[:, 1:nodes]
    for a in (a0, a1, a2):
        a.flags.writeable = False
    return a0, a1, a2


class SplineSlope:
    """The natural cubic spline slope ``S ~ phi`` on ``[0, 1]``, extended oddly."""

    method = "spline"

    def __init__(self, y_interior: np.ndarray):
        n = y_interior.size + 1
        self.nodes = n
        self.resolution = n
        self.h = 1.0 / n
        self.y = np.zeros(n + 1)
        self.y[1:n] = y_interior
        c, c2, z = _spline_maps(n)
        self.z = z @ self.y
        self.coef = c @ self.y          # (N, 4): S_j in powers of s = r - x_j
        self.coef2 = c2 @ self.y

    @property
    def crack_volume(self) -> float:
        """``Delta V = -2 int x S dx = -4 int_0^1 x S dx``, exactly per interval:
        ``int_0^h (x_j + s) sum_p c_p s^p ds``."""
        h = self.h
        xj = np.arange(self.nodes) * h
        p = np.arange(4)
        left = h ** (p + 1) / (p + 1)
        right = h ** (p + 2) / (p + 2)
        return float(-4.0 * np.sum(self.coef * (xj[:, None] * left + right)))

    def _locate(self, x):
        x = np.asarray(x, dtype=float)
        ax = np.abs(x)
        j = np.clip((ax / self.h).astype(int), 0, self.nodes - 1)
        return x, np.sign(x), j, ax - j * self.h

    def slope(self, x) -> np.ndarray:
        x, sg, j, s = self._locate(x)
        c = self.coef[j]
        return sg * (c[..., 0] + s * (c[..., 1] + s * (c[..., 2] + s * c[..., 3])))

    def curvature(self, x) -> np.ndarray:
        x, _, j, s = self._locate(x)
        c = self.coef[j]
        return c[..., 1] + s * (2.0 * c[..., 2] + 3.0 * s * c[..., 3])

    def shear(self, x) -> np.ndarray:
        """``S''(x)``, piecewise linear, odd."""
        x, sg, j, s = self._locate(x)
        c = self.coef2[j]
        return sg * (c[..., 0] + s * c[..., 1])

    def hilbert_shear(self, x) -> np.ndarray:
        """``(1/pi) PV int_{-1}^{1} S''(r)/(r - x) dr`` on the faces, by product integration."""
        x = np.asarray(x, dtype=float)
        t = np.abs(np.atleast_1d(x)).ravel()
        m = _kernel_moments(self.nodes, t)
        val = (2.0 / np.pi) * np.einsum("ijp,jp->i", m, self.coef2)
        return val.reshape(x.shape)

    def integral_hilbert_shear(self, x) -> np.ndarray:
        """``int_0^x H[S''](t) dt = -(1/pi) int_0^1 S''(r) ln|(r - x)/(r + x)| dr`` (``S''`` odd),
        by exact log moments of the piecewise-linear ``S''`` on each interval."""
        x = np.asarray(x, dtype=float)
        t = np.atleast_1d(x).ravel()
        h = self.h
        xj = np.arange(self.nodes) * h
        m1 = log_moments(h, t[:, None] - xj[None, :])
        m2 = log_moments(h, -t[:, None] - xj[None, :])
        val = -(1.0 / np.pi) * np.einsum("ijp,jp->i", m1 - m2, self.coef2[:, :2])
        return val.reshape(x.shape)

    @property
    def tip_slope(self) -> float:
        return 0.0

    @property
    def tip_curvature(self) -> float:
        """``S'(1) = -y_N / h + h z_N / 6`` from (3.70)."""
        return float(-self.y[self.nodes - 1] / self.h + self.h * self.z[self.nodes - 1] / 6.0)


def solve_spline(nodes: int, zeta1: float, zeta2: float, gamma0: float, gamma1: float,
                 sigma: float, sign: float):
    """Assemble and solve (3.72); return ``(spline, factored system)``."""
    a0, a1, a2 = collocation_parts(nodes)
    system = FactoredSystem(zeta1 * a0 + gamma0 * a1 + sign * zeta2 * gamma1 * a2)
    y = system.solve(np.full(nodes - 1, -sigma))
    return SplineSlope(y), system


def scaling_tangent(rep: SplineSlope, system: FactoredSystem, zeta2: float, gamma0: float,
                    gamma1: float, sign: float) -> SplineSlope:
    """``d S / dt`` along the growth path ``(gamma0 e^-t, gamma1 e^-2t)`` (see
    :func:`quasistatic.methods.spectral.curvature_scaling_tangent`; (3.72) has parts of the same form)."""
    yt = curvature_scaling_tangent(collocation_parts(rep.nodes), system, rep.y[1:rep.nodes],
                                   zeta2, gamma0, gamma1, sign)
    return SplineSlope(yt)


# ------------------------------------------------------------- the method's interface
#: what the solve warns of (the method's limit, not a defect of one solve)
CAVEAT = ("spline collocation (3.72) imposes phi''(1) = 0 and skips [0, h]: it converges "
          "to (3.61) plus a concentrated centre load (see centre_load), not to (3.61); "
          "error_estimate measures convergence to that limit")


def discretise(params, sign: float, resolution: int) -> tuple[SplineSlope, FactoredSystem]:
    """The interface of :class:`quasistatic.methods.Method`: (3.72) on ``resolution`` intervals."""
    return solve_spline(resolution, params.zeta1, params.zeta2, params.gamma0, params.gamma1,
                        params.sigma, sign)


def tangent(rep: SplineSlope, system: FactoredSystem, params, sign: float) -> SplineSlope:
    """The interface of :class:`quasistatic.methods.Method`: :func:`scaling_tangent`."""
    return scaling_tangent(rep, system, params.zeta2, params.gamma0, params.gamma1, sign)


def residual_points(resolution: int) -> tuple:
    """A quarter of an interval into eight of the intervals and the last: never a collocation
    point (:attr:`quasistatic.Solution.residual`)."""
    h = 1.0 / resolution
    j = np.unique(np.linspace(1, resolution - 1, 8).astype(int))
    return tuple(np.concatenate([(j + 0.25) * h, [1.0 - 0.25 * h]]))
