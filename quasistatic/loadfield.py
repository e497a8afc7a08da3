"""LEFM under a face load: the Westergaard function in closed form, and the field in the plane
(issue 28; docs/planefield.md (F16)-(F18)).

For an even face pressure ``p(t)`` on the unit crack (2.7), no far field, the Westergaard function is
``Z = (1/(pi s)) int_{-1}^{1} p(t) sqrt(1 - t^2)/(z - t) dt`` (``s = sqrt(z - 1) sqrt(z + 1)``), and in
the Joukowski variable ``zeta = 1/(z + s)`` a force at ``t = cos(theta)`` has (F16)::

    W_t = (i/pi) (log(1 - zeta e^(-i theta)) - log(1 - zeta e^(i theta))) = -(2/pi) sum_n sin(n theta) zeta^n / n,

``W_t' = Z_t = sin(theta) / (pi s (z - t))``, ``W_t -> 0`` at infinity.  A linear piece ``p = A + B t`` on
``[lo, hi]`` (and its mirror) integrates ``W_t`` in closed form: with ``w = e^(i eps theta)``,
``(A + B cos theta) sin theta d theta = -(A (1 - w^-2)/2 + B (w - w^-3)/4) dw``, so each of the four
logarithms ``log(1 - c zeta w)`` (``c, eps = +-1``) gives elementary antiderivatives of
``w^k log(1 - q w)``, ``w^k / (1 - q w)`` and ``w^k / (1 - q w)^2`` (``q = c zeta``): (F17).  They cancel
for small ``|zeta|`` (terms in ``1/q^3``), so far from the crack (``|zeta| < 1/2``) the power series
``W = -(2/pi) sum_n (P_n / n) zeta^n``, ``P_n = int p sin(n theta) dt`` in closed form, is summed
instead (F18).  ``Z = W_zeta zeta'``, ``Z' = W_zeta_zeta zeta'^2 + W_zeta zeta''`` with
``zeta' = -zeta/s``, ``zeta'' = 1/s^3``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import planefield
from .loads import FaceLoad
from .numerics.chebyshev_cauchy import joukowski, power_sums

#: below this ``|zeta|`` the power series (F18), whose terms fall like ``|zeta|^n``, replaces the
#: closed forms (which lose ``|zeta|^-3`` of their digits); :data:`SERIES_TERMS` odd terms reach 1e-18
SERIES_BELOW, SERIES_TERMS = 0.5, 31
#: the four logarithms of (F17): ``(c, eps, sign)`` of ``sign log(1 - c zeta e^(i eps theta))``
LOGS = ((1.0, -1.0, 1.0), (1.0, 1.0, -1.0), (-1.0, 1.0, 1.0), (-1.0, -1.0, -1.0))


def _primitives(q: np.ndarray, w: complex, log_w: complex, a: float, b: float) -> tuple:
    """The antiderivatives in ``w`` (at the point ``w = e^(i eps theta)``, ``log_w = i eps theta``) of
    ``-g log(1 - q w)``, ``g w / (1 - q w)`` and ``g w^2 / (1 - q w)^2`` with
    ``g = a (1 - w^-2)/2 + b (w - w^-3)/4``: the value, the ``q``-derivative over ``c`` and the
    second one over ``c^2`` of (F17)."""
    u = 1.0 - q * w
    lu = np.log(u)
    # int w^k log(1 - q w) dw, k = 0, -2, 1, -3
    l0 = -u * lu / q - w
    lm2 = -lu / w - q * log_w + q * lu
    l1 = (w * w / 2.0 - 1.0 / (2.0 * q * q)) * lu - w * w / 4.0 - w / (2.0 * q)
    lm3 = -lu / (2.0 * w * w) + q / (2.0 * w) - 0.5 * q * q * log_w + 0.5 * q * q * lu
    value = -(0.5 * a * (l0 - lm2) + 0.25 * b * (l1 - lm3))
    # int w^k / (1 - q w) dw, k = 1, -1, 2, -2 (g w = a (w - w^-1)/2 + b (w^2 - w^-2)/4)
    r1 = -w / q - lu / (q * q)
    rm1 = log_w - lu
    r2 = -w * w / (2.0 * q) - w / (q * q) - lu / q**3
    rm2 = -1.0 / w + q * log_w - q * lu
    first = 0.5 * a * (r1 - rm1) + 0.25 * b * (r2 - rm2)
    # int w^k / (1 - q w)^2 dw, k = 2, 0, 3, -1 (g w^2 = a (w^2 - 1)/2 + b (w^3 - w^-1)/4)
    s2 = -(-1.0 / u - 2.0 * lu + u) / q**3
    s0 = 1.0 / (q * u)
    s3 = -(-1.0 / u - 3.0 * lu + 3.0 * u - 0.5 * u * u) / q**4
    sm1 = log_w - lu + 1.0 / u
    second = 0.5 * a * (s2 - s0) + 0.25 * b * (s3 - sm1)
    return value, first, second


def _piece_closed(zeta: np.ndarray, lo: float, hi: float, p_lo: float, p_hi: float) -> tuple:
    """``(W, W_zeta, W_zeta_zeta)`` of the linear piece and its mirror, (F17)."""
    beta = (p_hi - p_lo) / (hi - lo) if hi > lo else 0.0
    alpha = p_lo - beta * lo
    th_lo, th_hi = math.acos(lo), math.acos(min(hi, 1.0))
    out = [np.zeros(zeta.shape, complex) for _ in range(3)]
    for c, eps, sign in LOGS:
        q = c * zeta
        ends = []
        for th in (th_lo, th_hi):
            w = complex(math.cos(eps * th), math.sin(eps * th))
            ends.append(_primitives(q, w, 1j * eps * th, alpha, beta))
        for k, scale in enumerate((1.0, c, c * c)):
            out[k] += sign * scale * (ends[0][k] - ends[1][k])     # int from theta_hi to theta_lo
    return tuple(1j / math.pi * v for v in out)


def _sine_moments(pieces, forces, n: np.ndarray) -> np.ndarray:
    """``P_n = int_{-1}^{1} p(t) sin(n theta) dt`` for odd ``n`` (even ``p``): per linear piece
    ``2 int_{theta_hi}^{theta_lo} (A + B cos) sin sin(n .)`` by ``sin sin(n.) = (cos((n-1).) - cos((n+1).))/2``
    and ``sin(2.) sin(n.) = (cos((n-2).) - cos((n+2).))/2``; a pair of forces ``P`` at ``+-t0``: ``2 P sin(n theta0)``."""
    def cos_integral(m, t0, t1):
        m = np.asarray(m, float)
        safe = np.where(m == 0, 1.0, m)
        return np.where(m == 0, t1 - t0, (np.sin(m * t1) - np.sin(m * t0)) / safe)
    out = np.zeros(n.size)
    for lo, hi, p_lo, p_hi in pieces:
        beta = (p_hi - p_lo) / (hi - lo) if hi > lo else 0.0
        alpha = p_lo - beta * lo
        t0, t1 = math.acos(min(hi, 1.0)), math.acos(lo)
        first = 0.5 * (cos_integral(n - 1, t0, t1) - cos_integral(n + 1, t0, t1))
        second = 0.25 * (cos_integral(n - 2, t0, t1) - cos_integral(n + 2, t0, t1))
        out += 2.0 * (alpha * first + beta * second)
    for t, p in forces:
        out += (2.0 * p if t > 0.0 else p) * np.sin(n * math.acos(t))
    return out


def face_load_potentials(load: FaceLoad, scale: float, z: np.ndarray) -> tuple:
    """``(Z, Z', W)`` of LEFM on the unit crack under the scaled pattern ``load`` (its
    :meth:`~quasistatic.loads.FaceLoad.pieces` on ``a = 1`` or its point forces) times ``scale``, at
    ``z`` (flattened): (F16)-(F18)."""
    zz = np.asarray(z, dtype=complex).ravel()
    s, zeta = joukowski(zz)
    forces = load.point_forces(1.0)
    pieces = [] if forces else load.pieces(1.0)
    w, wz, wzz = (np.zeros(zz.shape, complex) for _ in range(3))
    near = np.abs(zeta) >= SERIES_BELOW
    zn = zeta[near]
    for t, p in forces:
        for th in ((math.acos(t), math.pi - math.acos(t)) if t > 0.0 else (math.pi / 2.0,)):
            e_m, e_p = complex(math.cos(th), -math.sin(th)), complex(math.cos(th), math.sin(th))
            a_m, a_p = 1.0 - zn * e_m, 1.0 - zn * e_p
            w[near] += p * 1j / math.pi * (np.log(a_m) - np.log(a_p))
            wz[near] += p * 1j / math.pi * (-e_m / a_m + e_p / a_p)
            wzz[near] += p * 1j / math.pi * (-(e_m / a_m) ** 2 + (e_p / a_p) ** 2)
    for piece in pieces:
        if piece[1] > piece[0] and (piece[2] or piece[3]):
            pw, pz, pzz = _piece_closed(zn, *piece)
            w[near], wz[near], wzz[near] = w[near] + pw, wz[near] + pz, wzz[near] + pzz
    far = ~near
    if far.any():
        n = 2 * np.arange(SERIES_TERMS) + 1
        moments = _sine_moments(pieces, forces, n)
        coef = np.zeros((3, 2 * SERIES_TERMS + 1))
        coef[0, n] = moments / n
        coef[1, n - 1] = moments
        coef[2, n[1:] - 2] = (n[1:] - 1) * moments[1:]
        sums = power_sums(zeta[far], coef)
        w[far], wz[far], wzz[far] = (-(2.0 / math.pi) * v for v in sums)
    with np.errstate(divide="ignore", invalid="ignore"):
        dzeta = -zeta / s
        big_z = wz * dzeta
        d_z = wzz * dzeta * dzeta + wz / s**3
    return scale * big_z, scale * d_z, scale * w


@dataclass(frozen=True)
class FaceLoadedGriffith:
    """LEFM on the unit crack (2.7) under a face load: ``factor`` (scaled, ``sigma* = scale F / E``)
    times the scaled pattern ``load``; the closed forms of docs/loads.md and the field (F16)-(F18).
    The remote pattern is the far field ``sigma22 = factor`` with free faces (Griffith)."""

    nu: float
    load: FaceLoad
    factor: float
    model: str = "lefm"
    method: str = "closed-form"
    resolution: int = 0

    @property
    def stress_intensity(self) -> float:
        """``K / (E sqrt(a))``: ``factor k1`` (L1)-(L4)."""
        return self.factor * self.load.k1(1.0)

    @property
    def energy_release_rate(self) -> float:
        """Irwin's ``(1 - nu^2) K^2`` per tip, units ``E a``."""
        return (1.0 - self.nu**2) * self.stress_intensity**2

    def opening(self, x) -> np.ndarray:
        """``u2`` of the upper face (L5)-(L7)."""
        return self.factor * self.load.opening(1.0, x, self.nu)

    def field(self, x, y, estimate: bool = True) -> planefield.PlaneField:
        """Displacement and stress in the plane, as :meth:`quasistatic.Solution.field`: exact
        closed forms (the estimate is zero); no far field.  Points on a face are the upper face's
        limit; at a point force the field is singular (NaN)."""
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        z = planefield.points(x, y)
        if self.load.kind == "remote":
            pots = planefield.griffith_potentials(self.factor, z)
        else:
            pots = self._potentials(x.ravel(), y.ravel(), z.ravel())
        return planefield.with_error(planefield.field_from_potentials(x, y, pots, self.nu, self._far), None)

    def _potentials(self, x: np.ndarray, y: np.ndarray, z: np.ndarray) -> tuple:
        """(F16)-(F18) off the faces; on a face (``y = 0``, ``|x| < 1``) the upper face's limits from
        the face data, where the closed forms' logarithms meet their branch point: ``Re Z = -p``,
        ``W = 2 mu u1 / (1 - 2 nu) + i zeta1 u2`` ((F2) at ``y = 0``; ``u1`` (L11), ``u2`` (L5)-(L7)),
        and ``Z'`` (multiplied by ``y = 0``) none.  At a point force: NaN."""
        face = (y == 0.0) & (np.abs(x) < 1.0)
        big_z, d_z, w = (np.full(z.shape, np.nan + 0j) for _ in range(3))
        off = face_load_potentials(self.load, self.factor, z[~face])
        big_z[~face], d_z[~face], w[~face] = off
        xf = x[face]
        forces = self.load.point_forces(1.0)
        if forces:
            pressure = np.where(np.isin(np.abs(xf), [t for t, _ in forces]), np.nan, 0.0)
        else:
            pressure = self.factor * self.load.pressure(1.0, xf)
        nu = self.nu
        mu, zeta1 = 1.0 / (2.0 * (1.0 + nu)), 1.0 / (2.0 * (1.0 - nu * nu))
        u1 = self.factor * self.load.face_u1(1.0, xf, nu)
        u2 = self.factor * self.load.opening(1.0, xf, nu)
        big_z[face] = -pressure + 0j
        d_z[face] = 0.0
        with np.errstate(invalid="ignore"):                   # the opening is log-infinite at a force
            w[face] = 2.0 * mu * u1 / (1.0 - 2.0 * nu) + 1j * zeta1 * u2
        return big_z, d_z, w

    @property
    def _far(self) -> float:
        """The far field: ``factor`` for the remote pattern (whose faces are then free), else none."""
        return self.factor if self.load.kind == "remote" else 0.0

    def j_integral(self, radius: float, points: int = 800, estimate: bool = True) -> dict:
        """Rice's J on the circle of ``radius`` about the tip, which must not reach the load (the faces
        inside it are free): ``G``."""
        planefield.check_contour(self.load, radius)
        bulk = planefield.contour_j(lambda z: face_load_potentials(self.load, self.factor, z), self.nu, self._far,
                                    radius, points)
        return {"bulk": bulk, "faces": 0.0, "total": bulk} | ({"error": 0.0} if estimate else {})
