"""LEFM's potentials on the unit crack under a face load, in closed form (issue 28; docs/planefield.md
(F16)-(F18); for a load that is not even, docs/collinear_loads.md (Q25)).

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

import numpy as np

from .loads import FaceLoad
from .methods.isolated_lefm import sine_moments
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


def _piece_closed(zeta: np.ndarray, lo: float, hi: float, p_lo: float, p_hi: float, logs=LOGS) -> tuple:
    """``(W, W_zeta, W_zeta_zeta)`` of the linear piece and its mirror, (F17); with ``logs`` the
    ``c = +1`` pair only, of the piece alone (:func:`share_potentials`)."""
    beta = (p_hi - p_lo) / (hi - lo) if hi > lo else 0.0
    alpha = p_lo - beta * lo
    th_lo, th_hi = math.acos(lo), math.acos(min(hi, 1.0))
    out = [np.zeros(zeta.shape, complex) for _ in range(3)]
    for c, eps, sign in logs:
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
    forces = load.point_forces(1.0)
    pieces = [] if forces else load.pieces(1.0)
    angles = [(th, p) for t, p in forces
              for th in ((math.acos(t), math.pi - math.acos(t)) if t > 0.0 else (math.pi / 2.0,))]
    n = 2 * np.arange(SERIES_TERMS) + 1
    big_z, d_z, w = _potentials(z, angles, pieces, LOGS, n, lambda: _sine_moments(pieces, forces, n))
    return scale * big_z, scale * d_z, scale * w


def _potentials(z: np.ndarray, angles: list, pieces, logs, n: np.ndarray, moments) -> tuple:
    """``(Z, Z', W)`` at ``z`` (flattened) of forces ``P`` at ``t = cos(theta)`` (``angles``: ``(theta, P)``,
    (F16)) and linear ``pieces`` with the logarithms ``logs`` of (F17), near the crack; far from it
    (``|zeta| < SERIES_BELOW``) the series (F18) over the orders ``n`` with ``moments()`` their ``P_n``."""
    zz = np.asarray(z, dtype=complex).ravel()
    s, zeta = joukowski(zz)
    w, wz, wzz = (np.zeros(zz.shape, complex) for _ in range(3))
    near = np.abs(zeta) >= SERIES_BELOW
    zn = zeta[near]
    for th, p in angles:
        e_m, e_p = complex(math.cos(th), -math.sin(th)), complex(math.cos(th), math.sin(th))
        a_m, a_p = 1.0 - zn * e_m, 1.0 - zn * e_p
        w[near] += p * 1j / math.pi * (np.log(a_m) - np.log(a_p))
        wz[near] += p * 1j / math.pi * (-e_m / a_m + e_p / a_p)
        wzz[near] += p * 1j / math.pi * (-(e_m / a_m) ** 2 + (e_p / a_p) ** 2)
    for piece in pieces:
        if piece[1] > piece[0] and (piece[2] or piece[3]):
            pw, pz, pzz = _piece_closed(zn, *piece, logs=logs)
            w[near], wz[near], wzz[near] = w[near] + pw, wz[near] + pz, wzz[near] + pzz
    far = ~near
    if far.any():
        m = moments()
        coef = np.zeros((3, int(n.max()) + 2))
        coef[0, n] = m / n
        coef[1, n - 1] = m
        coef[2, n[1:] - 2] = (n[1:] - 1) * m[1:]
        sums = power_sums(zeta[far], coef)
        w[far], wz[far], wzz[far] = (-(2.0 / math.pi) * v for v in sums)
    with np.errstate(divide="ignore", invalid="ignore"):
        dzeta = -zeta / s
        big_z = wz * dzeta
        d_z = wzz * dzeta * dzeta + wz / s**3
    return big_z, d_z, w


#: the piece's own logarithms in (F17), without its mirror's
OWN_LOGS = tuple(log for log in LOGS if log[0] > 0.0)


def share_potentials(share, z: np.ndarray) -> tuple:
    """``(Z, Z', W)`` of LEFM on the unit crack under a load that need not be even (a
    :class:`~quasistatic.models.line_loads.LocalLoad`, forces in units of ``E a``): (F16)-(F18) with
    the mirror left out (docs/collinear_loads.md (Q25)): one logarithm pair per force, the piece's own
    logarithms of (F17), and every ``n`` in the far series (F18), whose moments are
    :func:`quasistatic.methods.isolated_lefm.sine_moments` and ``P sin(n theta_f)``."""
    n = np.arange(1, 2 * SERIES_TERMS + 2)

    def moments():
        out = sine_moments(share, n)
        for t, p in share.forces:
            out = out + p * np.sin(n * math.acos(t))
        return out
    return _potentials(z, [(math.acos(t), p) for t, p in share.forces], share.pieces, OWN_LOGS, n, moments)
