"""Cauchy integrals of Chebyshev face data at complex points off the cut ``[-1, 1]``.

``C[f](z) = (1/pi) int_{-1}^{1} f(t) / (t - z) dt`` (docs/planefield.md, (F10)-(F12)).  With the
Joukowski variables ``s = sqrt(z - 1) sqrt(z + 1)`` (the branch ``~ z``) and ``zeta = 1 / (z + s)``
(``= z - s``, ``|zeta| < 1`` off the cut), for ``t = cos(theta)``::

    C[sin(n theta)] = -zeta^n,      C[T_n(t) / sqrt(1 - t^2)] = -zeta^n / s,      d zeta^n / dz = -n zeta^n / s   (F10)

(on the upper face ``zeta = exp(-i theta)``, ``s = i sin(theta)``, so Plemelj's ``C = H[f] + i f``
gives back (3.46)-(3.47): ``H[sqrt(1-t^2) U_{n-1}] = -T_n``, ``H[T_n / sqrt(1-t^2)] = U_{n-1}``).  For
``g(t) = pi t/4 - arcsin(t)/2`` (the curvature series' ``n = 1`` term; ``g(+-1) = 0``, odd)::

    C[g]' = C[g'] = ln((z - 1)/(z + 1)) / 4 + 1 / (2 s),
    C[g]  = (z/4) ln((z - 1)/(z + 1)) + ln(1 + z/s) / 2 + (1 - ln 2) / 2                          (F11)

(the constant makes ``C[g] -> 0`` at infinity; ``1 + z/s`` never crosses the negative axis off the
cut, so both logarithms are analytic there).  Polynomials by their Legendre coefficients,
``C[P_k] = -(2/pi) Q_k(z)`` (F6), through :func:`quasistatic.numerics.legendre.cauchy_sums`.

The power sums ``sum_n c_n zeta^n`` run by Horner in ``zeta^2`` over one parity at a time, compiled
by numba (or in numpy, :func:`quasistatic.numerics.linalg.compiled`; they agree to rounding).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from numpy.polynomial import legendre as leg

from .legendre import FAR_TERMS, _jitted, cauchy_sums, legendre_q_complex
from .linalg import compiled


def joukowski(z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(s, zeta)``: ``s = sqrt(z - 1) sqrt(z + 1)`` (``~ z``) and ``zeta = 1/(z + s)``, ``|zeta| < 1``."""
    z = np.asarray(z, dtype=complex)
    s = np.sqrt(z - 1.0) * np.sqrt(z + 1.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        return s, 1.0 / (z + s)


#: a power sum in ``w = zeta^2`` stops where the tail's bound ``max|c| |w|^j / (1 - |w|)`` falls
#: below this fraction of its largest coefficient (far from the cut a few terms do)
TAIL = 1e-17


def _horner_loops(w, coef, tail):
    """``sum_j coef[m, j] w^j`` for every row ``m`` and point, each point's sum cut where the
    tail's bound falls below ``tail`` (compiled by :func:`_jitted`)."""
    rows, terms = coef.shape
    out = np.empty((rows, w.size), dtype=np.complex128)
    acc = np.empty(rows, dtype=np.complex128)
    log_tail = math.log(tail)
    for i in range(w.size):
        wi = w[i]
        aw = abs(wi)
        used = terms
        if aw < 1.0:
            if aw == 0.0:
                used = 1
            else:
                need = (log_tail + math.log(1.0 - aw)) / math.log(aw)
                if need < terms:
                    used = max(1, int(need) + 1)
        for m in range(rows):
            acc[m] = coef[m, used - 1]
        for j in range(used - 2, -1, -1):
            for m in range(rows):
                acc[m] = acc[m] * wi + coef[m, j]
        for m in range(rows):
            out[m, i] = acc[m]
    return out


def _horner(w: np.ndarray, coef: np.ndarray) -> np.ndarray:
    """``sum_j coef[:, j] w^j``, shape ``(rows, points)``."""
    coef = np.ascontiguousarray(np.atleast_2d(coef), dtype=complex)
    w = np.ascontiguousarray(np.asarray(w, dtype=complex).ravel())
    if compiled():
        return _jitted(_horner_loops)(w, coef, TAIL)
    acc = np.repeat(coef[:, -1:], w.size, axis=1)
    for j in range(coef.shape[1] - 2, -1, -1):
        acc = acc * w[None, :] + coef[:, j:j + 1]
    return acc


def power_sums(zeta: np.ndarray, coef: np.ndarray) -> np.ndarray:
    """``sum_n coef[:, n] zeta^n`` for coefficient rows of one parity each (odd or even ``n``,
    rows of mixed parity are split), by Horner in ``zeta^2``; shape ``(rows, points)``."""
    coef = np.atleast_2d(np.asarray(coef, dtype=float))
    zeta = np.asarray(zeta, dtype=complex).ravel()
    w = zeta * zeta
    even, odd = coef[:, 0::2], coef[:, 1::2]
    out = np.zeros((coef.shape[0], zeta.size), dtype=complex)
    if np.any(even):
        out += _horner(w, even)
    if np.any(odd):
        out += zeta[None, :] * _horner(w, odd)
    return out


def g_cauchy(z: np.ndarray, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``C[g]`` and ``C[g]'`` of (F11) at ``z`` (with ``s`` of :func:`joukowski`)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        log_ratio = np.log((z - 1.0) / (z + 1.0))
        value = 0.25 * z * log_ratio + 0.5 * np.log(1.0 + z / s) + 0.5 * (1.0 - math.log(2.0))
        slope = 0.25 * log_ratio + 0.5 / s
    return value, slope


@lru_cache(maxsize=16)
def _gauss(n: int) -> tuple[np.ndarray, np.ndarray]:
    return leg.leggauss(n)


#: the first block of :func:`chebyshev_to_legendre`'s octaves
OCTAVE = 16


def _projected(coef: np.ndarray) -> np.ndarray:
    """Legendre coefficients of the Chebyshev series ``coef`` (columns: several series), by
    Gauss-Legendre projection on ``degree + 1`` points, exact for the polynomial."""
    deg = coef.shape[0] - 1
    g, wts = _gauss(deg + 1)
    vals = np.atleast_2d(np.polynomial.chebyshev.chebval(g, coef))       # (series, nodes)
    proj = leg.legvander(g, deg) * wts[:, None] * (np.arange(deg + 1) + 0.5)
    return (vals @ proj).T                                               # (deg + 1, series)


def chebyshev_to_legendre(coef: np.ndarray) -> np.ndarray:
    """Legendre coefficients of the Chebyshev series ``coef`` (columns: several series), exact for the
    polynomial up to rounding.  Each octave of degrees, ``[0, 16)``, ``[16, 32)``, ``[32, 64)``, ..., is
    projected on its own Gauss-Legendre rule: the rounding of a node moves ``P_k`` by ``k^2`` times
    it, so a projection at degree ``n`` costs ``n^2 eps`` of the largest coefficient it holds, and the
    large low-degree coefficients of a series with a tip singularity would otherwise carry the high
    degree's error (measured for ``2167 T_1`` padded to degree 2048: 4e-7 in one projection,
    1e-11 by octaves)."""
    coef = np.asarray(coef, dtype=float)
    flat = coef.reshape(coef.shape[0], -1)
    out = np.zeros_like(flat)
    lo = 0
    while lo < flat.shape[0]:
        hi = min(flat.shape[0], max(OCTAVE, 2 * lo))
        block = np.zeros((hi, flat.shape[1]))
        block[lo:hi] = flat[lo:hi]
        out[:hi] += _projected(block)
        lo = hi
    return out.reshape(coef.shape)


def polynomial_cauchy(z: np.ndarray, legendre_coef: np.ndarray, second: np.ndarray | None = None) -> tuple:
    """``C[f]``, ``C[f]'`` for the Legendre series ``legendre_coef`` on ``[-1, 1]``, and ``C`` of
    ``second`` (another series, or none), at ``z``: (F6) with the far expansions of
    :func:`quasistatic.numerics.legendre.cauchy_sums` (one element, ``m = 0``, ``h = 1``)."""
    p = np.asarray(legendre_coef, dtype=float)
    u = np.zeros_like(p) if second is None else np.asarray(second, dtype=float)
    kmax = max(p.size, u.size) - 1
    p, u = np.pad(p, (0, kmax + 1 - p.size)), np.pad(u, (0, kmax + 1 - u.size))
    zz = np.asarray(z, dtype=complex).ravel()
    if compiled():
        g, wts = _gauss((kmax + FAR_TERMS) // 2 + 2)
        mom = (leg.legvander(g, kmax) * wts[:, None]).T @ (g[:, None] ** np.arange(FAR_TERMS))   # (k, n)
        out = cauchy_sums(zz[None, :], np.ones(1), p[:, None], u[:, None], (mom.T @ p)[:, None],
                          (mom.T @ u)[:, None])
    else:
        q, dq = legendre_q_complex(zz, kmax)
        out = (-2.0 * (q @ p), -2.0 * (dq @ p), -2.0 * (q @ u))
    return out[0] / math.pi, out[1] / math.pi, out[2] / math.pi
