"""Dense linear systems with their condition numbers.

Every discretisation ends in one small dense solve.  :class:`FactoredSystem`
keeps the LU factors so that the condition number (LAPACK ``gecon``, 1-norm
estimate) and further right-hand sides cost no new factorisation.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import lapack

from .blas import pin_blas_threads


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
        self.lu, self.piv, info = lapack.dgetrf(self.matrix)
        if info < 0:
            raise ValueError(f"getrf: argument {-info} is invalid")

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        """``A^-1 rhs`` from the stored factors (LAPACK ``getrs``, without scipy's per-call checks)."""
        x, info = lapack.dgetrs(self.lu, self.piv, np.asarray(rhs, dtype=float))
        if info != 0:
            raise ValueError(f"getrs failed with info = {info}")
        return x

    @property
    def condition_number(self) -> float:
        """1-norm condition number estimate ``||A||_1 ||A^-1||_1`` (``inf`` if singular)."""
        if not np.all(np.isfinite(self.lu)) or np.any(np.diag(self.lu) == 0.0):
            return float("inf")
        rcond, _ = lapack.dgecon(self.lu, self.norm1, norm="1")
        return float("inf") if rcond == 0.0 else float(1.0 / rcond)

    @property
    def det_sign(self) -> float:
        """Sign of ``det(A)`` from the LU factors (0 if singular)."""
        swaps = int(np.count_nonzero(self.piv != np.arange(self.piv.size)))
        return float(np.prod(np.sign(np.diag(self.lu))) * (-1.0) ** swaps)
