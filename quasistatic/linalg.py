"""Dense linear systems with their condition numbers.

Every discretisation ends in one small dense solve.  :class:`FactoredSystem`
keeps the LU factors so that the condition number (LAPACK ``gecon``, 1-norm
estimate) and further right-hand sides cost no new factorisation.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import lapack

from .blas import pin_blas_threads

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
        # LAPACK getrf directly: scipy.linalg.lu_factor's array-API wrapper costs more than the
        # factorisation at the resolutions a solve uses (K/4..K, K <= 64); info > 0 (an exactly
        # singular U) is kept and shows as an infinite condition number
        work = aligned(self.matrix)
        self.lu, self.piv, info = lapack.dgetrf(work, overwrite_a=1)
        if self.lu.ctypes.data % ALIGN:              # getrf worked on a copy after all
            self.lu = aligned(self.lu)
        if info < 0:
            raise ValueError(f"getrf: argument {-info} is invalid")

    def solve(self, rhs: np.ndarray, transpose: bool = False) -> np.ndarray:
        """``A^-1 rhs`` (or ``A^-T rhs``) from the stored factors: LAPACK ``getrs`` in place on an
        aligned copy of ``rhs`` (:func:`aligned`), without scipy's per-call checks."""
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
        pairs of solves, and Higham's alternative vector ``b_i = (-1)^i (1 + i/(n-1))``.  The
        solves work in place in one aligned buffer (the estimate is a function of the matrix)."""
        n = self.lu.shape[0]
        buf = aligned(np.zeros(n))
        lu, piv, getrs = self.lu, self.piv, lapack.dgetrs

        def solve(v, trans=0):
            buf[:] = v
            out, info = getrs(lu, piv, buf, trans=trans, overwrite_b=1)
            if info != 0:
                raise ValueError(f"getrs failed with info = {info}")
            return out.copy()

        x = np.full(n, 1.0 / n)
        est = 0.0
        for it in range(iterations):
            y = solve(x)
            new = float(np.abs(y).sum())
            if it > 0 and new <= est:
                break
            est = new
            z = solve(np.where(y >= 0.0, 1.0, -1.0), trans=1)
            j = int(np.argmax(np.abs(z)))
            if it > 0 and abs(z[j]) <= float(z @ x):
                break
            x = np.zeros(n)
            x[j] = 1.0
        if n > 1:
            i = np.arange(n)
            b = (-1.0) ** i * (1.0 + i / (n - 1))
            est = max(est, 2.0 * float(np.abs(solve(b)).sum()) / (3.0 * n))
        return est

    @property
    def det_sign(self) -> float:
        """Sign of ``det(A)`` from the LU factors (0 if singular)."""
        swaps = int(np.count_nonzero(self.piv != np.arange(self.piv.size)))
        return float(np.prod(np.sign(np.diag(self.lu))) * (-1.0) ** swaps)
