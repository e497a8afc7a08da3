"""Compiled LU kernels for the small dense systems of :class:`quasistatic.numerics.linalg.FactoredSystem`.

Plain loops compiled by numba: partial-pivoting LU, triangular solves and Hager's 1-norm
estimate of the inverse.  They run in a fixed summation order (each result is a function of the
matrix alone) and without the LAPACK wrappers' per-call cost, which exceeds the arithmetic below
about 24 unknowns (``propagate bench``).  Imported only where :func:`quasistatic.numerics.linalg.compiled`
is on: numba's start-up (about 0.35 s: its import and its first dispatch) would dominate a
one-shot ``propagate solve``.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def norm1(a):
    """``||A||_1``, the largest column sum of ``|a_ij|`` (rows summed in order)."""
    n, m = a.shape
    sums = np.zeros(m)
    for i in range(n):
        for j in range(m):
            sums[j] += abs(a[i, j])
    return sums.max() if m else 0.0


@njit(cache=True)
def lu(a):
    """``P A = L U`` with partial pivoting (unit ``L``), in place on a copy; ``piv`` as LAPACK's
    ``getrf`` (0-based: row ``i`` was swapped with ``piv[i]`` at step ``i``).  A zero pivot is kept
    (the condition number is then infinite)."""
    lu = a.copy()
    n = lu.shape[0]
    piv = np.empty(n, dtype=np.int64)
    for k in range(n):
        p = k
        big = abs(lu[k, k])
        for i in range(k + 1, n):
            if abs(lu[i, k]) > big:
                big = abs(lu[i, k])
                p = i
        piv[k] = p
        if p != k:
            for j in range(n):
                lu[k, j], lu[p, j] = lu[p, j], lu[k, j]
        d = lu[k, k]
        if d == 0.0:
            continue
        for i in range(k + 1, n):
            f = lu[i, k] / d
            lu[i, k] = f
            if f != 0.0:
                for j in range(k + 1, n):
                    lu[i, j] -= f * lu[k, j]
    return lu, piv


@njit(cache=True)
def lu_solve(lu, piv, b, trans):
    """``A^-1 b`` (``trans = 0``) or ``A^-T b`` from ``getrf``'s factors (0-based ``piv``), in
    plain loops (fixed summation order)."""
    n = b.size
    x = b.copy()
    if trans == 0:
        for i in range(n):
            p = piv[i]
            if p != i:
                x[i], x[p] = x[p], x[i]
        for i in range(n):                       # L y = P b, unit diagonal
            acc = x[i]
            for k in range(i):
                acc -= lu[i, k] * x[k]
            x[i] = acc
        for i in range(n - 1, -1, -1):           # U x = y
            acc = x[i]
            for k in range(i + 1, n):
                acc -= lu[i, k] * x[k]
            x[i] = acc / lu[i, i]
        return x
    for i in range(n):                           # U^T y = b
        acc = x[i]
        for k in range(i):
            acc -= lu[k, i] * x[k]
        x[i] = acc / lu[i, i]
    for i in range(n - 1, -1, -1):               # L^T z = y
        acc = x[i]
        for k in range(i + 1, n):
            acc -= lu[k, i] * x[k]
        x[i] = acc
    for i in range(n - 1, -1, -1):
        p = piv[i]
        if p != i:
            x[i], x[p] = x[p], x[i]
    return x


@njit(cache=True)
def hager(lu, piv, iterations):
    """Hager (1984) with Higham's safeguard (Higham 2002, Alg. 15.4): ``||A^-1||_1`` from LU."""
    n = lu.shape[0]
    x = np.full(n, 1.0 / n)
    est = 0.0
    for it in range(iterations):
        y = lu_solve(lu, piv, x, 0)
        new = 0.0
        for i in range(n):
            new += abs(y[i])
        if it > 0 and new <= est:
            break
        est = new
        sgn = np.empty(n)
        for i in range(n):
            sgn[i] = 1.0 if y[i] >= 0.0 else -1.0
        z = lu_solve(lu, piv, sgn, 1)
        j = 0
        for i in range(n):
            if abs(z[i]) > abs(z[j]):
                j = i
        zx = 0.0
        for i in range(n):
            zx += z[i] * x[i]
        if it > 0 and abs(z[j]) <= zx:
            break
        x = np.zeros(n)
        x[j] = 1.0
    if n > 1:
        b = np.empty(n)
        for i in range(n):
            b[i] = (1.0 if i % 2 == 0 else -1.0) * (1.0 + i / (n - 1))
        y = lu_solve(lu, piv, b, 0)
        alt = 0.0
        for i in range(n):
            alt += abs(y[i])
        alt = 2.0 * alt / (3.0 * n)
        est = max(est, alt)
    return est


@njit(cache=True, error_model="numpy")
def equilibrate(a, out):
    """Rows, then columns, of ``a`` scaled by their largest entries, written to ``out``:
    ``(row_scale, col_scale, norm1)`` with ``norm1`` the 1-norm of the result.  The products
    ``(a_ij r_i) c_j`` of :func:`quasistatic.numerics.linalg.equilibrated`'s numpy form, in three passes
    down the columns (``a`` and ``out`` Fortran-ordered: ``out`` is ``getrf``'s workspace) and
    no temporaries."""
    n, m = a.shape
    rows = np.zeros(n)
    for j in range(m):
        for i in range(n):
            v = abs(a[i, j])
            rows[i] = max(rows[i], v)
    for i in range(n):
        rows[i] = 1.0 / rows[i]
    cols = np.empty(m)
    for j in range(m):
        big = 0.0
        for i in range(n):
            v = abs(a[i, j] * rows[i])
            big = max(big, v)
        cols[j] = 1.0 / big
    norm1 = 0.0
    for j in range(m):
        c = cols[j]
        total = 0.0
        for i in range(n):
            v = (a[i, j] * rows[i]) * c
            out[i, j] = v
            total += abs(v)
        norm1 = max(norm1, total)
    return rows, cols, norm1
