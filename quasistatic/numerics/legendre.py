"""Legendre functions of the second kind, ``Q_k(y)``, for the hp methods' element moments.

``int_{-1}^{1} P_k(s) / (s - y) ds = -2 Q_k(y)`` (principal value on the cut ``|y| < 1``), with
``Q_0 = ln|(1+y)/(1-y)|/2`` and ``(k+1) Q_{k+1} = (2k+1) y Q_k - k Q_{k-1}``: forward for
``|y| <= FORWARD``; beyond it the forward recurrence loses the minimal solution, and Miller's
backward recurrence (arbitrary seeds well above ``kmax``, normalised by ``Q_0``) is used.

Two forms of the same arithmetic, chosen like the LU kernels (:func:`quasistatic.numerics.linalg.compiled`):
loops over ``k`` per point compiled by numba (the default; numba is imported on first use), and
the same steps vectorised over the points in numpy (LAPACK-only mode, as in ``propagate solve``,
where numba's start-up would cost more than the recurrences).  They agree to rounding (tested).
"""

from __future__ import annotations

import math

import numpy as np

from .linalg import compiled

#: forward recurrence where |y| <= this; Miller's backward recurrence beyond
FORWARD = 1.05
#: Miller's start above kmax: ``kmax + 40 + 20 / sqrt(max(|y| - 1, 1e-3))`` (the minimal solution
#: falls like ``(y + sqrt(y^2 - 1))^-k``, slowly near the cut)
_MILLER_EXTRA, _MILLER_NEAR = 40, 20.0
#: Miller's iterates are scaled down by _SHRINK when they pass _RESCALE
_RESCALE, _SHRINK = 1e250, 1e-250


def legendre_q(y: np.ndarray, kmax: int) -> np.ndarray:
    """``Q_k(y)``, ``k = 0..kmax`` (last axis), at every ``y`` (module docstring)."""
    y = np.asarray(y, float)
    flat = np.ascontiguousarray(y.ravel())
    q = _compiled()(flat, int(kmax), FORWARD) if compiled() else _vectorised(flat, int(kmax), FORWARD)
    return q.reshape(y.shape + (kmax + 1,))


def _miller_start(ay, kmax: int):
    return kmax + _MILLER_EXTRA + (_MILLER_NEAR / np.sqrt(np.maximum(ay - 1.0, 1e-3))).astype(int)


def _loops(y, kmax, forward):
    """The recurrences as loops over ``k`` per point (compiled by :func:`_compiled`)."""
    out = np.empty((y.size, kmax + 1))
    for i in range(y.size):
        yi = y[i]
        # Q_0 = atanh(y) on the cut, atanh(1/y) off it (about 1/y far away, where the
        # logarithm of (1+y)/(1-y) would lose every digit)
        q0 = math.atanh(yi) if abs(yi) < 1.0 else math.atanh(1.0 / yi)
        out[i, 0] = q0
        if abs(yi) <= forward:
            qa, qb = q0, yi * q0 - 1.0
            if kmax >= 1:
                out[i, 1] = qb
            for k in range(1, kmax):
                qa, qb = qb, ((2 * k + 1) * yi * qb - k * qa) / (k + 1)
                out[i, k + 1] = qb
            continue
        start = kmax + _MILLER_EXTRA + int(_MILLER_NEAR / math.sqrt(max(abs(yi) - 1.0, 1e-3)))
        nxt, cur = 0.0, 1e-300
        for k in range(start, 0, -1):
            prev = ((2 * k + 1) * yi * cur - (k + 1) * nxt) / k
            nxt, cur = cur, prev
            if k - 1 <= kmax:
                out[i, k - 1] = cur
            if abs(cur) > _RESCALE:
                cur *= _SHRINK
                nxt *= _SHRINK
                for j in range(k - 1, kmax + 1):
                    out[i, j] *= _SHRINK
        scale = q0 / out[i, 0]
        for j in range(kmax + 1):
            out[i, j] *= scale
    return out


_compiled_loops = None


def _compiled():
    """:func:`_loops` compiled by numba (cached on disk), on first use."""
    global _compiled_loops
    if _compiled_loops is None:
        from numba import njit
        _compiled_loops = njit(cache=True)(_loops)
    return _compiled_loops


def _q0(v: float) -> float:
    """``Q_0`` as the loops have it (numba's ``atanh(1) = inf`` where Python's raises)."""
    if abs(v) < 1.0:
        return math.atanh(v)
    return math.copysign(math.inf, v) if abs(v) == 1.0 else math.atanh(1.0 / v)


def _vectorised(y: np.ndarray, kmax: int, forward: float) -> np.ndarray:
    """:func:`_loops`' steps, vectorised over the points: forward for every point on and near the
    cut at once; Miller from the largest start down, each point joining at its own start."""
    out = np.empty((y.size, kmax + 1))
    ay = np.abs(y)
    # Q_0 by the same libm call as the loops (numpy's arctanh differs in the last bit at one point
    # in ten, which the forward recurrence amplifies just off the cut, up to 5e-9 relative at k = 30)
    q0 = np.array([_q0(v) for v in y.tolist()])
    out[:, 0] = q0
    near = ay <= forward
    if near.any():
        yn = y[near]
        qa, qb = q0[near], yn * q0[near] - 1.0
        block = np.empty((yn.size, kmax + 1))
        block[:, 0] = qa
        if kmax >= 1:
            block[:, 1] = qb
        for k in range(1, kmax):
            qa, qb = qb, ((2 * k + 1) * yn * qb - k * qa) / (k + 1)
            block[:, k + 1] = qb
        out[near] = block
    far = np.flatnonzero(~near)
    if far.size:
        # the points in order of falling start: those already started are a prefix
        start = _miller_start(ay[far], kmax)
        order = np.argsort(-start, kind="stable")
        far, start = far[order], start[order]
        yf = y[far]
        block = np.empty((far.size, kmax + 1))
        nxt, cur = np.zeros(far.size), np.full(far.size, 1e-300)
        for k in range(int(start[0]), 0, -1):
            m = int(np.searchsorted(-start, -k, side="right"))
            prev = ((2 * k + 1) * yf[:m] * cur[:m] - (k + 1) * nxt[:m]) / k
            nxt[:m] = cur[:m]
            cur[:m] = prev
            if k - 1 <= kmax:
                block[:, k - 1] = cur
            big = np.flatnonzero(np.abs(cur[:m]) > _RESCALE)
            if big.size:
                cur[big] *= _SHRINK
                nxt[big] *= _SHRINK
                block[big, k - 1:] *= _SHRINK
        out[far] = block * (q0[far] / block[:, 0])[:, None]
    return out
