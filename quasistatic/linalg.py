"""Dense linear systems with their condition numbers.

Every discretisation ends in one small dense solve.  :class:`FactoredSystem`
keeps the LU factors so that the condition number (LAPACK ``gecon``, 1-norm
estimate) and further right-hand sides cost no new factorisation.
"""

from __future__ import annotations

import numpy as np
from numba import njit
from scipy.linalg import lapack

from .blas import pin_blas_threads

#: systems up to this size solve one right-hand side in compiled loops (quicker than the LAPACK
#: wrapper's call overhead there; measured in `propagate bench`)
COMPILED_SOLVE = 256
#: systems up to this size are also factorised in compiled loops (LAPACK's blocked getrf wins
#: beyond: measured 3 us against 9 us at n = 16, 13 us against 10 us at n = 32)
COMPILED_LU = 24
ALIGN = 64     # bytes: OpenBLAS's vector kernels sum in an order that depends on the alignment


def aligned(a: np.ndarray) -> np.ndarray:
    """A Fortran-ordered copy of ``a`` starting on a 64-byte boundary.

    LAPACK's condition estimate (``gecon``: triangular solves, dot products) gives results that
    differ in the last bits with the alignment of its input, which depends on what was allocated
    before: aligned, every result is a function of the matrix alone (sweeps resume bit for bit)."""
    a = np.asarray(a, dtype=float)
    buf = np.empty(a.nbytes + ALIGN, dtype=np.uint8)
    start = (-buf.ctypes.data) % ALIGN
    out = buf[start:start + a.nbytes].view(np.float64).reshape(a.shape, order="F")
    out[...] = a
    return out


class FactoredSystem:
    """LU factorisation of a square matrix with a 1-norm condition estimate.

    Parameters
    ----------
    matrix : ndarray, shape (n, n)
    """

    def __init__(self, matrix: np.ndarray):
        pin_blas_threads()
        self.matrix = np.asarray(matrix, dtype=float)
        self.norm1 = float(np.abs(self.matrix).sum(axis=0).max())
        n = self.matrix.shape[0]
        if self.matrix.ndim == 2 and n == self.matrix.shape[1] and 0 < n <= COMPILED_LU:
            # small systems (the coarse levels of every estimate): partial-pivoting LU in compiled
            # loops, the factors getrf would give up to rounding, in a fixed order (deterministic)
            # and without the wrapper's call cost, which exceeds the factorisation there
            self._lu_c, self._piv64 = _lu_nb(np.ascontiguousarray(self.matrix))
            self.lu, self.piv = self._lu_c, self._piv64
            return
        # LAPACK getrf directly: scipy.linalg.lu_factor's array-API wrapper costs more than the
        # factorisation at moderate sizes; info > 0 (an exactly singular U) is kept and shows as
        # an infinite condition number
        work = aligned(self.matrix)
        self.lu, self.piv, info = lapack.dgetrf(work, overwrite_a=1)
        if self.lu.ctypes.data % ALIGN:              # getrf worked on a copy after all
            self.lu = aligned(self.lu)
        if info < 0:
            raise ValueError(f"getrf: argument {-info} is invalid")
        self._lu_c = None
        self._piv64 = None

    def solve(self, rhs: np.ndarray, transpose: bool = False) -> np.ndarray:
        """``A^-1 rhs`` (or ``A^-T rhs``) from the stored factors.  One right-hand side up to
        :data:`COMPILED_SOLVE` unknowns: compiled loops (:func:`_lu_solve_nb`, a fixed summation
        order, no per-call wrapper cost); otherwise LAPACK ``getrs`` in place on an aligned copy
        of ``rhs`` (:func:`aligned`)."""
        if np.ndim(rhs) == 1 and self.lu.shape[0] <= COMPILED_SOLVE:
            if self._lu_c is None:
                self._lu_c = np.ascontiguousarray(self.lu)
                self._piv64 = np.asarray(self.piv, dtype=np.int64)
            return _lu_solve_nb(self._lu_c, self._piv64, np.asarray(rhs, dtype=float), 1 if transpose else 0)
        b = aligned(rhs)
        x, info = lapack.dgetrs(self.lu, self.piv, b, trans=1 if transpose else 0, overwrite_b=1)
        if info != 0:
            raise ValueError(f"getrs failed with info = {info}")
        return x

    @property
    def condition_number(self) -> float:
        """1-norm condition number ``||A||_1 ||A^-1||_1``, ``||A^-1||_1`` by Hager's estimator with
        Higham's safeguard vector (the method of LAPACK ``gecon``, Higham 2002, Alg. 15.4), on
        aligned solves so that it is a function of the matrix alone; ``inf`` if singular."""
        if not np.all(np.isfinite(self.lu)) or np.any(np.diag(self.lu) == 0.0):
            return float("inf")
        inv = self.inverse_norm1()
        return float("inf") if not np.isfinite(inv) else float(self.norm1 * inv)

    def inverse_norm1(self, iterations: int = 5) -> float:
        """Hager's lower bound of ``||A^-1||_1`` (exact for most matrices), at most ``iterations``
        pairs of solves, and Higham's alternative vector ``b_i = (-1)^i (1 + i/(n-1))``.  Compiled
        (:func:`_hager_nb`): the triangular solves run in a fixed order, so the estimate is a
        function of the matrix alone (no BLAS kernel whose summation order follows alignment)."""
        if self._lu_c is None:
            self._lu_c = np.ascontiguousarray(self.lu)
            self._piv64 = np.asarray(self.piv, dtype=np.int64)
        return float(_hager_nb(self._lu_c, self._piv64, iterations))

    @property
    def det_sign(self) -> float:
        """Sign of ``det(A)`` from the LU factors (0 if singular)."""
        swaps = int(np.count_nonzero(self.piv != np.arange(self.piv.size)))
        return float(np.prod(np.sign(np.diag(self.lu))) * (-1.0) ** swaps)


@njit(cache=True)
def _lu_nb(a):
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
def _lu_solve_nb(lu, piv, b, trans):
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
def _hager_nb(lu, piv, iterations):
    """Hager (1984) with Higham's safeguard (Higham 2002, Alg. 15.4): ``||A^-1||_1`` from LU."""
    n = lu.shape[0]
    x = np.full(n, 1.0 / n)
    est = 0.0
    for it in range(iterations):
        y = _lu_solve_nb(lu, piv, x, 0)
        new = 0.0
        for i in range(n):
            new += abs(y[i])
        if it > 0 and new <= est:
            break
        est = new
        sgn = np.empty(n)
        for i in range(n):
            sgn[i] = 1.0 if y[i] >= 0.0 else -1.0
        z = _lu_solve_nb(lu, piv, sgn, 1)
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
        y = _lu_solve_nb(lu, piv, b, 0)
        alt = 0.0
        for i in range(n):
            alt += abs(y[i])
        alt = 2.0 * alt / (3.0 * n)
        est = max(est, alt)
    return est
