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

import cmath
import math

import numpy as np

from .linalg import compiled

#: forward recurrence where |y| <= this; Miller's backward recurrence beyond
FORWARD = 1.05
#: Miller's start above kmax: ``kmax + 11 + 37 / ln(rho)``, ``rho = |y| + sqrt(y^2 - 1)``: the minimal
#: solution falls like ``rho^-k``, so the seed's error is ``e^-37`` (about 1e-16) of the result,
#: as for complex arguments (agrees with a start 40 + 20 / sqrt(|y| - 1) above to 3e-15 relative;
#: far from an element, where most of the hp methods' points lie, it takes a third of the steps)
_MILLER_EXTRA, _MILLER_DIGITS = 11, 37.0
#: Miller's iterates are scaled down by _SHRINK when they pass _RESCALE
_RESCALE, _SHRINK = 1e250, 1e-250


def legendre_q(y: np.ndarray, kmax: int) -> np.ndarray:
    """``Q_k(y)``, ``k = 0..kmax`` (last axis), at every ``y`` (module docstring)."""
    y = np.asarray(y, float)
    flat = np.ascontiguousarray(y.ravel())
    q = _compiled()(flat, int(kmax), FORWARD) if compiled() else _vectorised(flat, int(kmax), FORWARD)
    return q.reshape(y.shape + (kmax + 1,))


def _miller_start(ay, kmax: int):
    return kmax + _MILLER_EXTRA + (_MILLER_DIGITS / np.log(ay + np.sqrt(ay * ay - 1.0))).astype(int)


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
        ay = abs(yi)
        start = kmax + _MILLER_EXTRA + int(_MILLER_DIGITS / math.log(ay + math.sqrt(ay * ay - 1.0)))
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

#: complex arguments: forward recurrence where its error growth rho^(2 kmax) stays below this
#: (``rho = |w + sqrt(w^2 - 1)|``); Miller beyond, from ``kmax + EXTRA + DIGITS / ln(rho)`` (the
#: minimal solution falls like ``rho^-k``: the seed's error is then ``e^-DIGITS``, about 1e-16)
FORWARD_GROWTH = 1e3
_COMPLEX_EXTRA, _COMPLEX_DIGITS = 10.0, 37.0


def legendre_q_complex(w, kmax: int) -> tuple[np.ndarray, np.ndarray]:
    """``Q_k(w)`` and ``Q_k'(w)``, ``k = 0..kmax`` (last axis), for complex ``w`` off ``[-1, 1]``
    (the Cauchy integrals of the plane field, :mod:`quasistatic.planefield`):
    ``Q_0 = log((w + 1)/(w - 1))/2 = atanh(1/w)``, ``(k + 1) Q_{k+1} = (2k + 1) w Q_k - k Q_{k-1}``
    forward where it is stable enough (:data:`FORWARD_GROWTH`), Miller's backward recurrence beyond;
    ``(w^2 - 1) Q_k' = k (w Q_k - Q_{k-1})``, ``Q_0' = 1/(1 - w^2)``.  Compiled loops or numpy, as
    :func:`legendre_q` (they agree to rounding, tested)."""
    w = np.ascontiguousarray(np.asarray(w, dtype=complex).ravel())
    if compiled():
        return _jitted(_complex_loops)(w, int(kmax), math.log(FORWARD_GROWTH), _COMPLEX_EXTRA, _COMPLEX_DIGITS)
    return _complex_vectorised(w, int(kmax))


def _q_point(wi, kmax, growth_log, extra, digits, q):
    """``Q_0..Q_kmax`` at one complex ``wi`` into ``q``: forward, or Miller from
    ``kmax + extra + digits / ln(rho)`` (:func:`legendre_q_complex`); compiled with its callers.
    A non-finite ``wi`` (the plane field's point at a tip) gives NaN: the recurrences' start would be
    NaN, the loop empty and ``q`` left as it was allocated (a flaky division by zero)."""
    if not (math.isfinite(wi.real) and math.isfinite(wi.imag)):
        for k in range(kmax + 1):
            q[k] = complex(math.nan, math.nan)
        return
    q0 = cmath.atanh(1.0 / wi)
    rho = abs(wi + cmath.sqrt(wi - 1.0) * cmath.sqrt(wi + 1.0))
    if 2.0 * kmax * math.log(max(rho, 1.0)) < growth_log:
        qa, qb = q0, wi * q0 - 1.0
        q[0] = qa
        if kmax >= 1:
            q[1] = qb
        for k in range(1, kmax):
            qa, qb = qb, ((2 * k + 1) * wi * qb - k * qa) / (k + 1)
            q[k + 1] = qb
        return
    start = kmax + math.ceil(extra + digits / math.log(rho))
    nxt, cur = 0.0 + 0.0j, 1e-300 + 0.0j
    for k in range(start, 0, -1):
        prev = ((2 * k + 1) * wi * cur - (k + 1) * nxt) / k
        nxt, cur = cur, prev
        if k - 1 <= kmax:
            q[k - 1] = cur
        if abs(cur.real) + abs(cur.imag) > _RESCALE:
            cur *= _SHRINK
            nxt *= _SHRINK
            for j in range(max(k - 1, 0), kmax + 1):
                q[j] *= _SHRINK
    scale = q0 / q[0]
    for j in range(kmax + 1):
        q[j] *= scale


def _complex_loops(w, kmax, growth_log, extra, digits):
    """:func:`legendre_q_complex` as loops per point (compiled by :func:`_jitted`)."""
    n = w.size
    q = np.empty((n, kmax + 1), dtype=np.complex128)
    dq = np.empty((n, kmax + 1), dtype=np.complex128)
    for i in range(n):
        wi = w[i]
        _q_point(wi, kmax, growth_log, extra, digits, q[i])
        dq[i, 0] = 1.0 / (1.0 - wi * wi)
        for k in range(1, kmax + 1):
            dq[i, k] = k * (wi * q[i, k] - q[i, k - 1]) / (wi * wi - 1.0)
    return q, dq


def _jit_point():
    """Make the module's :func:`_q_point` the compiled one, so that its compiled callers call it."""
    global _q_point
    from numba import njit
    from numba.core.registry import CPUDispatcher
    if not isinstance(_q_point, CPUDispatcher):
        _q_point = njit(cache=True)(_q_point)


#: the compiled forms of the complex loops, by function name (:func:`_jitted`)
_JITTED: dict = {}


def _jitted(func, parallel: bool = False):
    """``func`` compiled by numba (cached on disk) on first use, :func:`_q_point` compiled first so
    that it calls the compiled one; with ``parallel`` its ``prange`` loop runs on the machine's
    cores (numba's threads)."""
    if func.__name__ not in _JITTED:
        from numba import njit
        _jit_point()
        if parallel:
            global prange
            from numba import prange
        _JITTED[func.__name__] = njit(cache=True, parallel=parallel)(func)
    return _JITTED[func.__name__]


#: the loop over the points of :func:`_cauchy_loops` (numba's ``prange`` once compiled in parallel)
prange = range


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


def _complex_vectorised(w: np.ndarray, kmax: int) -> tuple[np.ndarray, np.ndarray]:
    """:func:`legendre_q_complex` vectorised over the points (Miller's starts grouped)."""
    q = np.empty((w.size, kmax + 1), dtype=complex)
    with np.errstate(divide="ignore", invalid="ignore"):
        q0 = np.arctanh(1.0 / w)                   # = log((w + 1)/(w - 1))/2, with all digits far away
    rho = np.abs(w + np.sqrt(w - 1.0) * np.sqrt(w + 1.0))
    near = 2.0 * kmax * np.log(np.maximum(rho, 1.0)) < math.log(FORWARD_GROWTH)
    if near.any():
        wn = w[near]
        qa, qb = q0[near], wn * q0[near] - 1.0
        q[near, 0] = qa
        if kmax >= 1:
            q[near, 1] = qb
        for k in range(1, kmax):
            qa, qb = qb, ((2 * k + 1) * wn * qb - k * qa) / (k + 1)
            q[near, k + 1] = qb
    far = np.flatnonzero(~near)
    if far.size:
        start = kmax + np.ceil(_COMPLEX_EXTRA + _COMPLEX_DIGITS / np.log(rho[far])).astype(int)
        for s in np.unique(start):
            idx = far[start == s]
            wf = w[idx]
            nxt, cur = np.zeros(idx.size, complex), np.full(idx.size, 1e-300 + 0j)
            block = np.empty((idx.size, kmax + 1), dtype=complex)
            for k in range(int(s), 0, -1):
                prev = ((2 * k + 1) * wf * cur - (k + 1) * nxt) / k
                nxt, cur = cur, prev
                if k - 1 <= kmax:
                    block[:, k - 1] = cur
                big = np.abs(cur) > 1e250
                if big.any():
                    cur[big] *= 1e-250
                    nxt[big] *= 1e-250
                    block[big, max(k - 1, 0):] *= 1e-250
            q[idx] = block * (q0[idx] / block[:, 0])[:, None]
    dq = np.empty_like(q)
    dq[:, 0] = 1.0 / (1.0 - w * w)
    k = np.arange(1, kmax + 1)
    dq[:, 1:] = k * (w[:, None] * q[:, 1:] - q[:, :-1]) / (w * w - 1.0)[:, None]
    return q, dq




#: ``|w|`` beyond which :func:`cauchy_sums` takes an element's far expansion instead of ``Q_k``
FAR = 8.0
#: terms of the far expansion kept per element (enough for ``|w| > FAR``: ``FAR^-FAR_TERMS < 1e-18``)
FAR_TERMS = 20


def cauchy_sums(w, h, pcoef, ucoef, mu_p, mu_u):
    """``sum_e int_e f/(t - z) dt`` for piecewise Legendre series, compiled (:mod:`quasistatic.planefield`):
    at the points of ``w[e, j] = (z_j - m_e)/h_e`` add, per element ``e``, near it (``|w| <= FAR``)
    ``-2 sum_k c_k Q_k(w)`` and the derivative ``-2 sum c_k Q_k'(w) / h`` by the recurrences of
    :func:`legendre_q_complex`; far from it ``-sum_n mu_n w^-(n+1)`` and
    ``sum_n (n + 1) mu_n w^-(n+2) / h`` by Horner, with ``ceil(39 / ln|w|) + 1`` terms; near it the
    ``Q_k`` sum stops where ``rho^-k`` (``rho = |w + sqrt(w^2 - 1)|``, ``Q_k ~ rho^-(k+1)``) times ``k``
    falls below ``1e-17``, so a point away from the cut costs ``O(1 / ln rho)``, not ``O(degree)`` (``mu_n`` the
    moments ``int f(s) s^n ds``, :data:`FAR_TERMS` of them).  ``pcoef``, ``ucoef``: ``(degree + 1,
    elements)``, ``mu_p``, ``mu_u``: ``(FAR_TERMS, elements)``.  Returns ``(3, points)``: the sums
    for ``pcoef``, their ``z``-derivatives, the sums for ``ucoef``.  The points are shared among
    numba's threads; each point's sum runs over the elements in order, so the result does not
    depend on the number of threads."""
    return _jitted(_cauchy_loops, parallel=True)(
        np.ascontiguousarray(w), np.ascontiguousarray(h), np.ascontiguousarray(pcoef), np.ascontiguousarray(ucoef),
        np.ascontiguousarray(mu_p), np.ascontiguousarray(mu_u), math.log(FORWARD_GROWTH), _COMPLEX_EXTRA,
        _COMPLEX_DIGITS, FAR)


def _cauchy_loops(w, h, pcoef, ucoef, mu_p, mu_u, growth_log, extra, digits, far):
    kmax = pcoef.shape[0] - 1
    elements, points = w.shape
    out = np.zeros((3, points), dtype=np.complex128)
    for j in prange(points):
        q = np.empty(kmax + 1, dtype=np.complex128)
        acc_p, acc_d, acc_u = 0j, 0j, 0j
        for e in range(elements):
            inv_h = 1.0 / h[e]
            wi = w[e, j]
            aw = abs(wi)
            if aw > far:
                terms = min(mu_p.shape[0], math.ceil(39.0 / math.log(aw)) + 1)
                v = 1.0 / wi
                sp = mu_p[terms - 1, e] + 0j
                sd = terms * mu_p[terms - 1, e] + 0j
                su = mu_u[terms - 1, e] + 0j
                for n in range(terms - 2, -1, -1):
                    sp = sp * v + mu_p[n, e]
                    sd = sd * v + (n + 1) * mu_p[n, e]
                    su = su * v + mu_u[n, e]
                acc_p += -v * sp
                acc_d += v * v * sd * inv_h
                acc_u += -v * su
                continue
            # Q_k(w) ~ rho^-(k+1): the terms past kcut are below 1e-17 of the first (times k, the
            # derivative's factor), so each point's sum stops there (near the cut: kmax)
            rho = abs(wi + cmath.sqrt(wi - 1.0) * cmath.sqrt(wi + 1.0))
            kcut = kmax
            if rho > 1.0:
                kcut = min(kmax, math.ceil((39.2 + math.log(kmax + 1.0)) / math.log(rho)) + 2)
            _q_point(wi, kcut, growth_log, extra, digits, q)
            sp = pcoef[0, e] * q[0]
            su = ucoef[0, e] * q[0]
            sd = pcoef[0, e] / (1.0 - wi * wi)
            for k in range(1, kcut + 1):
                sp += pcoef[k, e] * q[k]
                su += ucoef[k, e] * q[k]
                sd += pcoef[k, e] * k * (wi * q[k] - q[k - 1]) / (wi * wi - 1.0)
            acc_p += -2.0 * sp
            acc_d += -2.0 * sd * inv_h
            acc_u += -2.0 * su
        out[0, j] = acc_p
        out[1, j] = acc_d
        out[2, j] = acc_u
    return out
