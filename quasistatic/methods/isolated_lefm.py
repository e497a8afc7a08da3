"""One LEFM crack alone under any face load, even or not, in closed form (docs/collinear_loads.md,
(Q13)-(Q17)).

The crack is ``|x - c| < a``, ``t = (x - c)/a = cos(beta)``; its load a
:class:`~quasistatic.models.line_loads.LocalLoad`: point forces ``P`` at ``t_f`` (per unit thickness,
each face, opening; units ``E L``) and linear pieces ``p = A + B t`` on ``[t_lo, t_hi]`` (units ``E``).
Plane strain, ``E = 1``: ``u2`` in units of ``L``, ``K`` of ``E sqrt(L)``, stresses of ``E``.

* (Q13) the intensities, ``K_+- = sqrt(a/pi) int p sqrt((1 +- t)/(1 -+ t)) dt`` and for a force
  ``(P/sqrt(pi a)) sqrt((1 +- t_f)/(1 -+ t_f))``: in ``beta`` the weight is ``1 +- cos(beta)``.
* (Q14) ``sigma22`` on the line beyond the right tip, ``s = 1 + delta``:
  ``(1/(pi sqrt(s^2 - 1))) int p sqrt(1 - t^2)/(s - t) dt``, and for a force
  ``(P/(pi a)) sqrt(1 - t_f^2)/((s - t_f) sqrt(s^2 - 1))``; beyond the left tip by the mirror image.
  A piece splits as ``f(s)/(s - cos beta) - g(cos beta, s)``, ``f(c) = (A + B c)(1 - c^2)``, ``g`` a
  quadratic: ``int d beta/(s - cos beta)`` is an arctangent.  That form cancels like ``s^3`` far
  away, where (``delta > FAR``) Gauss-Legendre in ``beta`` takes over (the integrand is analytic there).
* (Q15) the opening, ``u2 = (2 (1 - nu^2)/pi) [a int p G(s, t) dt + sum P G(s, t_f)]``,
  ``G = arccosh((1 - s t)/|s - t|) = log(1 - cos(alpha + beta)) - log|s - t|`` (``s = cos alpha``).
  The logarithm is integrated exactly on each piece; the first part by parts in ``beta``, whose
  remaining integral ``int Phi cot((alpha + beta)/2) d beta`` is elementary (``Phi = -A t - B t^2/2``).
* (Q16) the volume (both faces) by Betti against the far field: ``4 (1 - nu^2) [a^2 int p sqrt(1 - t^2) dt
  + a sum P sqrt(1 - t_f^2)]``.
* (Q22) the opening at a force with its own logarithm removed, ``u2 + (2 (1 - nu^2)/pi) P log|x - x_f|``
  as ``x -> x_f`` (``|x - x_f|`` in units of ``L``): ``G + log|x - x_f| -> 2 log sin(beta_f) + log(2 a)``.
"""

from __future__ import annotations

import math

import numpy as np

from ..models.line_loads import LocalLoad

#: beyond ``delta = s - 1 > FAR`` the closed form of (Q14) would lose ``s^3`` of its digits
FAR = 2.0
_GAUSS = np.polynomial.legendre.leggauss(48)


def _angles(lo: float, hi: float) -> tuple[float, float]:
    """``(beta_hi, beta_lo)`` of a piece: ``beta = arccos(t)`` runs from ``beta(t_hi) <= beta(t_lo)``."""
    return math.acos(min(max(hi, -1.0), 1.0)), math.acos(min(max(lo, -1.0), 1.0))


def _linear(lo: float, hi: float, p_lo: float, p_hi: float) -> tuple[float, float]:
    """``(A, B)`` of ``p = A + B t`` through the piece's end values."""
    slope = (p_hi - p_lo) / (hi - lo)
    return p_lo - slope * lo, slope


def stress_intensity(load: LocalLoad, half_length: float, side: int) -> float:
    """(Q13): ``K`` at the right (``side = 1``) or left (``0``) tip, units ``E sqrt(L)``."""
    sign = 1.0 if side == 1 else -1.0
    total = 0.0
    for lo, hi, p_lo, p_hi in load.pieces:
        big_a, big_b = _linear(lo, hi, p_lo, p_hi)
        b1, b0 = _angles(lo, hi)

        def anti(b, big_a=big_a, big_b=big_b):
            return ((big_a + sign * 0.5 * big_b) * b + sign * (big_a + sign * big_b) * math.sin(b)
                    + sign * 0.25 * big_b * math.sin(2.0 * b))
        total += anti(b0) - anti(b1)
    k = math.sqrt(half_length / math.pi) * total
    for t, p in load.forces:
        half = 0.5 * math.acos(t)                       # sqrt((1 + t)/(1 - t)) = cot(beta/2)
        ratio = math.cos(half) / math.sin(half)
        k += p / math.sqrt(math.pi * half_length) * (ratio if side == 1 else 1.0 / ratio)
    return k


def stress_beyond(load: LocalLoad, half_length: float, delta: np.ndarray, side: int) -> np.ndarray:
    """(Q14): ``sigma22`` on the line at the points beyond the tip ``side`` (1 right, 0 left) whose
    distance from it is ``delta * a`` (``delta > 0``, formed from distances by the caller)."""
    if side == 0:
        load = load.mirrored()
    delta = np.asarray(delta, dtype=float)
    s = 1.0 + delta
    root = np.sqrt(delta * (2.0 + delta))                     # sqrt(s^2 - 1)
    out = np.zeros(delta.shape)
    for t, p in load.forces:
        out += p / (math.pi * half_length) * math.sqrt(max(1.0 - t * t, 0.0)) / (((1.0 - t) + delta) * root)
    if not load.pieces:
        return out
    near = delta <= FAR
    integral = np.zeros(delta.shape)
    for lo, hi, p_lo, p_hi in load.pieces:
        big_a, big_b = _linear(lo, hi, p_lo, p_hi)
        b1, b0 = _angles(lo, hi)
        integral[near] += _piece_near(big_a, big_b, b1, b0, delta[near])
        if (~near).any():
            integral[~near] += _piece_far(big_a, big_b, b1, b0, s[~near])
    with np.errstate(divide="ignore", invalid="ignore"):
        return out + integral / (math.pi * root)


def _piece_near(big_a: float, big_b: float, b1: float, b0: float, delta: np.ndarray) -> np.ndarray:
    """``int_{b1}^{b0} (A + B cos) sin^2/(s - cos) d beta`` in closed form (Q14):
    ``f(s) int d beta/(s - cos beta) - int g``, with ``f(s) (2/sqrt(s^2 - 1)) = -2 (A + B s) sqrt(s^2 - 1)``
    (no division) and the arctangent ``atan2(sqrt(s + 1) sin(beta/2), sqrt(s - 1) cos(beta/2))``."""
    s = 1.0 + delta
    root = np.sqrt(delta * (2.0 + delta))

    def arctan(b):
        return np.arctan2(np.sqrt(2.0 + delta) * math.sin(0.5 * b), np.sqrt(delta) * math.cos(0.5 * b))

    def quad(b):
        return ((big_b - big_a * s - big_b * s * s - 0.5 * big_b) * b
                - (big_a + big_b * s) * math.sin(b) - 0.25 * big_b * math.sin(2.0 * b))
    return -2.0 * (big_a + big_b * s) * root * (arctan(b0) - arctan(b1)) - (quad(b0) - quad(b1))


def _piece_far(big_a: float, big_b: float, b1: float, b0: float, s: np.ndarray) -> np.ndarray:
    """The same integral by Gauss-Legendre in ``beta`` where the closed form would cancel
    (``s - 1 > FAR``): the pole ``cos beta = s`` lies at least ``arccosh(1 + FAR)`` off the interval."""
    g, w = _GAUSS
    beta = 0.5 * (b0 + b1) + 0.5 * (b0 - b1) * g
    c = np.cos(beta)
    weight = 0.5 * (b0 - b1) * w * (big_a + big_b * c) * np.sin(beta) ** 2
    return (weight[None, :] / (s[:, None] - c[None, :])).sum(axis=1)


def _log_integral(big_a: float, big_b: float, lo: float, hi: float, s: np.ndarray) -> np.ndarray:
    """``int_lo^hi (A + B t) log|t - s| dt`` exactly: with ``u = t - s``, ``p = p(s) + B u`` and the
    antiderivative ``p(s) (u log|u| - u) + B (u^2 log|u|/2 - u^2/4)``."""
    ps = big_a + big_b * s

    def anti(u):
        with np.errstate(divide="ignore", invalid="ignore"):
            ulog = np.where(u == 0.0, 0.0, u * np.log(np.abs(u)))
        return ps * (ulog - u) + big_b * (0.5 * u * ulog - 0.25 * u * u)
    return anti(hi - s) - anti(lo - s)


def _smooth_integral(big_a: float, big_b: float, b1: float, b0: float, alpha: np.ndarray) -> np.ndarray:
    """``int_{b1}^{b0} (A + B cos beta) sin(beta) log(1 - cos(alpha + beta)) d beta`` (the smooth part of
    (Q15)) by parts: ``[Phi R] - int Phi cot(gamma) d beta``, ``gamma = (alpha + beta)/2``,
    ``R = log 2 + 2 log sin gamma``, ``Phi = -A cos beta - (B/4)(1 + cos 2 beta)``; with
    ``I0 = 2 log sin gamma``,
    ``I1 = 2 [cos(alpha) (log sin gamma + cos(2 gamma)/2) + sin(alpha) (gamma + sin(2 gamma)/2)]`` and
    ``I2 = 2 [cos(2 alpha) (log sin gamma + 2 cos^4 gamma) + sin(2 alpha) (gamma + sin(2 gamma) + sin(4 gamma)/4)]``
    the antiderivatives of ``cot``, ``cos(beta) cot`` and ``cos(2 beta) cot``."""
    ca, sa, c2a, s2a = np.cos(alpha), np.sin(alpha), np.cos(2.0 * alpha), np.sin(2.0 * alpha)

    def at(b):
        gamma = 0.5 * (alpha + b)
        with np.errstate(divide="ignore"):
            lsin = np.log(np.sin(gamma))
        phi = -big_a * math.cos(b) - 0.25 * big_b * (1.0 + math.cos(2.0 * b))
        i0 = 2.0 * lsin
        i1 = 2.0 * (ca * (lsin + 0.5 * np.cos(2.0 * gamma)) + sa * (gamma + 0.5 * np.sin(2.0 * gamma)))
        i2 = 2.0 * (c2a * (lsin + 2.0 * np.cos(gamma) ** 4)
                    + s2a * (gamma + np.sin(2.0 * gamma) + 0.25 * np.sin(4.0 * gamma)))
        return phi * (math.log(2.0) + 2.0 * lsin) + big_a * i1 + 0.25 * big_b * (i0 + i2)
    return at(b0) - at(b1)


def opening(load: LocalLoad, half_length: float, s: np.ndarray, nu: float) -> np.ndarray:
    """(Q15): ``u2`` of the upper face at the crack's points ``t = s`` (0 at and beyond the tips;
    log-infinite at a force)."""
    s = np.asarray(s, dtype=float)
    inside = np.abs(s) < 1.0
    si = s[inside]
    alpha = np.arccos(si)
    total = np.zeros(si.shape)
    for lo, hi, p_lo, p_hi in load.pieces:
        big_a, big_b = _linear(lo, hi, p_lo, p_hi)
        b1, b0 = _angles(lo, hi)
        total += half_length * (_smooth_integral(big_a, big_b, b1, b0, alpha) - _log_integral(big_a, big_b, lo, hi, si))
    for t, p in load.forces:
        with np.errstate(divide="ignore", invalid="ignore"):
            arg = (1.0 - si * t) / np.abs(si - t)
        total += p * np.arccosh(np.maximum(arg, 1.0))
    out = np.zeros(s.shape)
    out[inside] = 2.0 * (1.0 - nu * nu) / math.pi * total
    return out


def volume(load: LocalLoad, half_length: float, nu: float) -> float:
    """(Q16): ``Delta V = int [u2] dx`` (both faces), units ``L^2``."""
    total = 0.0
    for lo, hi, p_lo, p_hi in load.pieces:
        big_a, big_b = _linear(lo, hi, p_lo, p_hi)
        b1, b0 = _angles(lo, hi)
        total += half_length * half_length * (_sine_squared(big_a, big_b, b0) - _sine_squared(big_a, big_b, b1))
    for t, p in load.forces:
        total += half_length * p * math.sqrt(max(1.0 - t * t, 0.0))
    return 4.0 * (1.0 - nu * nu) * total


def _sine_squared(big_a: float, big_b: float, b: float) -> float:
    """The antiderivative of ``(A + B cos beta) sin^2 beta``: ``A (beta/2 - sin(2 beta)/4) + B sin^3(beta)/3``."""
    return big_a * (0.5 * b - 0.25 * math.sin(2.0 * b)) + big_b * math.sin(b) ** 3 / 3.0


def regular_force_openings(load: LocalLoad, half_length: float, nu: float) -> list[float]:
    """(Q22): ``u2`` at each force of ``load`` with that force's own ``-(2 (1 - nu^2)/pi) P log|x - x_f|``
    removed (the other forces and the pieces as they are): finite, and what it removes does not depend
    on the crack, so it drops out of every difference of work along a run (docs/loads.md (L15))."""
    out = []
    for i, (t, p) in enumerate(load.forces):
        others = LocalLoad(tuple(f for j, f in enumerate(load.forces) if j != i), load.pieces)
        beta = math.acos(t)
        own = 2.0 * (1.0 - nu * nu) / math.pi * p * (2.0 * math.log(math.sin(beta)) + math.log(2.0 * half_length))
        out.append(float(opening(others, half_length, np.array([t]), nu)[0]) + own)
    return out


def sine_moments(load: LocalLoad, n: np.ndarray) -> np.ndarray:
    """``Pi_n = int p(t) sin(n beta) dt`` over the pieces (``t = cos beta``), exactly (Q23): per piece
    ``int (A + B cos beta) sin(beta) sin(n beta) d beta`` by ``sin sin(n.) = (cos((n-1).) - cos((n+1).))/2``
    and ``cos sin sin(n.) = (cos((n-2).) - cos((n+2).))/4``."""
    n = np.asarray(n, dtype=float)

    def cos_integral(m, b1, b0):
        safe = np.where(m == 0, 1.0, m)
        return np.where(m == 0, b0 - b1, (np.sin(m * b0) - np.sin(m * b1)) / safe)
    out = np.zeros(n.shape)
    for lo, hi, p_lo, p_hi in load.pieces:
        big_a, big_b = _linear(lo, hi, p_lo, p_hi)
        b1, b0 = _angles(lo, hi)
        out += 0.5 * big_a * (cos_integral(n - 1, b1, b0) - cos_integral(n + 1, b1, b0))
        out += 0.25 * big_b * (cos_integral(n - 2, b1, b0) - cos_integral(n + 2, b1, b0))
    return out
