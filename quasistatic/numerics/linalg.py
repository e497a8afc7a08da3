"""Dense linear systems with their condition numbers.

Every discretisation ends in one small dense solve.  :class:`FactoredSystem`
keeps the LU factors so that the condition number (Hager's 1-norm estimate, the
method of LAPACK ``gecon``) and further right-hand sides cost no new factorisation.

Two kernels, chosen per process (:func:`compiled`):

* compiled (the default): systems up to :data:`COMPILED_LU` unknowns are factorised, and up to
  :data:`COMPILED_SOLVE` solved, in numba-compiled loops (:mod:`quasistatic.numerics.lukernels`), and the
  condition estimate is compiled too.  Warm, this is what makes a solve cost a few times the
  LAPACK floor (``propagate bench``).
* LAPACK only: ``getrf``/``getrs`` on aligned copies, and the same Hager estimator calling
  ``getrs`` from Python.  numba is not imported.  ``propagate solve`` runs so, because numba's
  start-up (about 0.35 s) would dominate a one-shot solve.  ``NANOFRACTURE_COMPILED`` (``1``/``0``)
  overrides both defaults.

Both are deterministic (each result a function of the matrix alone), and they agree to rounding:
the same pivots, and sums in another order (tested).
"""

from __future__ import annotations

import contextlib
import os

import numpy as np
from scipy.linalg import lapack

from .blas import pin_blas_threads

#: systems up to this size solve one right-hand side in compiled loops (quicker than the LAPACK
#: wrapper's call overhead there; measured in `propagate bench`)
COMPILED_SOLVE = 256
#: systems up to this size are also factorised in compiled loops (LAPACK's blocked getrf wins
#: beyond: measured 3 us against 9 us at n = 16, 13 us against 10 us at n = 32)
COMPILED_LU = 24
ALIGN = 64     # bytes: OpenBLAS's vector kernels sum in an order that depends on the alignment
ENV = "NANOFRACTURE_COMPILED"
_compiled: bool | None = None


def _from_environment() -> bool | None:
    raw = os.environ.get(ENV, "").strip()
    if raw == "":
        return None
    if raw not in ("0", "1"):
        raise ValueError(f"{ENV} must be 0 (LAPACK only) or 1 (compiled kernels), got {raw!r}")
    return raw == "1"


def compiled() -> bool:
    """Whether this process factorises small systems with the compiled kernels (module docstring)."""
    global _compiled
    if _compiled is None:
        env = _from_environment()
        _compiled = True if env is None else env
    return _compiled


@contextlib.contextmanager
def kernels(compiled_: bool):
    """``with kernels(False): ...``: the LAPACK-only kernels inside the block (tests, comparisons);
    the previous choice afterwards."""
    global _compiled
    before = compiled()
    _compiled = bool(compiled_)
    try:
        yield
    finally:
        _compiled = before


def one_shot():
    """The kernels of a one-shot solve (``propagate solve``): LAPACK only unless
    ``NANOFRACTURE_COMPILED`` says otherwise, restored afterwards."""
    env = _from_environment()
    return kernels(False if env is None else env)


def _lukernels():
    """:mod:`quasistatic.numerics.lukernels`, imported on first use (compiled mode only)."""
    global _kernel_module
    if _kernel_module is None:
        from . import lukernels
        _kernel_module = lukernels
    return _kernel_module


_kernel_module = None


def aligned(a: np.ndarray) -> np.ndarray:
    """A Fortran-ordered copy of ``a`` starting on a 64-byte boundary.

    LAPACK's condition estimate (``gecon``: triangular solves, dot products) gives results that
    differ in the last bits with the alignment of its input, which depends on what was allocated
    before: aligned, every result is a function of the matrix alone (sweeps resume bit for bit)."""
    a = np.asarray(a, dtype=float)
    out = aligned_empty(a.shape)
    out[...] = a
    return out


def aligned_empty(shape: tuple) -> np.ndarray:
    """An uninitialised Fortran-ordered float array starting on a 64-byte boundary (:func:`aligned`)."""
    nbytes = 8 * int(np.prod(shape))
    buf = np.empty(nbytes + ALIGN, dtype=np.uint8)
    start = (-buf.ctypes.data) % ALIGN
    return buf[start:start + nbytes].view(np.float64).reshape(shape, order="F")


class FactoredSystem:
    """LU factorisation of a square matrix with a 1-norm condition estimate.

    Parameters
    ----------
    matrix : ndarray, shape (n, n)
    """

    def __init__(self, matrix: np.ndarray, *, norm1: float | None = None, overwrite: bool = False):
        pin_blas_threads()
        matrix = np.asarray(matrix, dtype=float)
        n = matrix.shape[0]
        self._condition = None
        self._kernels = _lukernels() if compiled() else None
        if self._kernels is not None and matrix.ndim == 2 and n == matrix.shape[1] and 0 < n <= COMPILED_LU:
            # small systems (the coarse levels of every estimate): partial-pivoting LU in compiled
            # loops, the factors getrf would give up to rounding, in a fixed order (deterministic)
            # and without the wrapper's call cost, which exceeds the factorisation there
            work = np.ascontiguousarray(matrix)
            self.norm1 = float(self._kernels.norm1(work)) if norm1 is None else float(norm1)
            self._lu_c, self._piv64 = self._kernels.lu(work)
            self.lu, self.piv = self._lu_c, self._piv64
            return
        # LAPACK getrf directly: scipy.linalg.lu_factor's array-API wrapper costs more than the
        # factorisation at moderate sizes; info > 0 (an exactly singular U) is kept and shows as
        # an infinite condition number
        self.norm1 = float(np.abs(matrix).sum(axis=0).max()) if norm1 is None else float(norm1)
        # (overwrite: the caller's matrix, if already an aligned Fortran buffer, is the workspace)
        inplace = overwrite and matrix.flags.f_contiguous and not matrix.ctypes.data % ALIGN
        work = matrix if inplace else aligned(matrix)
        self.lu, self.piv, info = lapack.dgetrf(work, overwrite_a=1)
        if self.lu.ctypes.data % ALIGN:              # getrf worked on a copy after all
            self.lu = aligned(self.lu)
        if info < 0:
            raise ValueError(f"getrf: argument {-info} is invalid")
        self._lu_c = None
        self._piv64 = None

    def solve(self, rhs: np.ndarray, transpose: bool = False) -> np.ndarray:
        """``A^-1 rhs`` (or ``A^-T rhs``) from the stored factors.  One right-hand side up to
        :data:`COMPILED_SOLVE` unknowns, with the compiled kernels: compiled loops (a fixed summation
        order, no per-call wrapper cost); otherwise LAPACK ``getrs`` in place on an aligned copy
        of ``rhs`` (:func:`aligned`)."""
        if self._kernels is not None and np.ndim(rhs) == 1 and self.lu.shape[0] <= COMPILED_SOLVE:
            return self._kernels.lu_solve(*self._compiled_factors(), np.asarray(rhs, dtype=float),
                                          1 if transpose else 0)
        b = aligned(rhs)
        x, info = lapack.dgetrs(self.lu, self.piv, b, trans=1 if transpose else 0, overwrite_b=1)
        if info != 0:
            raise ValueError(f"getrs failed with info = {info}")
        return x

    @property
    def condition_number(self) -> float:
        """1-norm condition number ``||A||_1 ||A^-1||_1``, ``||A^-1||_1`` by Hager's estimator with
        Higham's safeguard vector (the method of LAPACK ``gecon``, Higham 2002, Alg. 15.4), on
        aligned solves so that it is a function of the matrix alone; ``inf`` if singular.  Computed
        on first access and kept (``functools.cached_property`` takes a lock per access in 3.11)."""
        if self._condition is None:
            if not np.all(np.isfinite(self.lu)) or np.any(np.diag(self.lu) == 0.0):
                self._condition = float("inf")
            else:
                inv = self.inverse_norm1()
                self._condition = float("inf") if not np.isfinite(inv) else float(self.norm1 * inv)
        return self._condition

    def inverse_norm1(self, iterations: int = 5) -> float:
        """Hager's lower bound of ``||A^-1||_1`` (exact for most matrices), at most ``iterations``
        pairs of solves, and Higham's alternative vector ``b_i = (-1)^i (1 + i/(n-1))``.  Compiled
        (:func:`quasistatic.numerics.lukernels.hager`, a fixed order) or the same steps on LAPACK ``getrs``
        with aligned vectors (:func:`hager_lapack`): either way a function of the matrix alone."""
        if self._kernels is None:
            return hager_lapack(self.lu, self.piv, iterations)
        return float(self._kernels.hager(*self._compiled_factors(), iterations))

    def _compiled_factors(self) -> tuple:
        """The factors in the compiled kernels' layout (C order, 64-bit pivots), made once."""
        if self._lu_c is None:
            self._lu_c = np.ascontiguousarray(self.lu)
            self._piv64 = np.asarray(self.piv, dtype=np.int64)
        return self._lu_c, self._piv64

    @property
    def det_sign(self) -> float:
        """Sign of ``det(A)`` from the LU factors (0 if singular)."""
        swaps = int(np.count_nonzero(self.piv != np.arange(self.piv.size)))
        return float(np.prod(np.sign(np.diag(self.lu))) * (-1.0) ** swaps)




def equilibrated(matrix: np.ndarray) -> FactoredSystem:
    """The factored system of ``matrix`` with its rows, then its columns, scaled by their largest
    entries (``row_scale``, ``col_scale``): the solution is unchanged (:func:`solve_equilibrated`),
    and the condition number is the problem's, not that of unknowns and equations whose units span
    many decades (the graded meshes of :mod:`quasistatic.methods.hp` and :mod:`quasistatic.methods.hpcurvature`)."""
    matrix = np.asarray(matrix, dtype=float)
    if compiled() and matrix.shape[0] > COMPILED_LU:
        # the same products in one compiled pass into getrf's aligned workspace: the four
        # temporaries of the numpy form cost more than the factorisation's memory traffic here
        work = aligned_empty(matrix.shape)
        rows, cols, norm1 = _lukernels().equilibrate(np.asfortranarray(matrix), work)
        system = FactoredSystem(work, norm1=norm1, overwrite=True)
    else:
        rows = 1.0 / np.abs(matrix).max(axis=1)
        scaled = matrix * rows[:, None]
        cols = 1.0 / np.abs(scaled).max(axis=0)
        system = FactoredSystem(scaled * cols)
    system.row_scale, system.col_scale = rows, cols
    return system


def solve_equilibrated(system: FactoredSystem, rhs: np.ndarray) -> np.ndarray:
    """``A^-1 rhs`` for a system made by :func:`equilibrated`."""
    return system.col_scale * system.solve(system.row_scale * rhs)


def hager_lapack(lu: np.ndarray, piv: np.ndarray, iterations: int = 5) -> float:
    """Hager (1984) with Higham's safeguard (Higham 2002, Alg. 15.4) on LAPACK ``getrs``: the
    algorithm of :func:`quasistatic.numerics.lukernels.hager`, for the LAPACK-only kernels."""
    n = lu.shape[0]
    buf = aligned(np.zeros(n))
    lu = aligned(lu) if lu.ctypes.data % ALIGN or not lu.flags.f_contiguous else lu
    piv = np.asarray(piv, dtype=np.int32)

    def solve(v, trans=0):
        buf[:] = v
        return lapack.dgetrs(lu, piv, buf, trans=trans, overwrite_b=1)[0].copy()
    x, est = np.full(n, 1.0 / n), 0.0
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
        est = max(est, 2.0 * float(np.abs(solve((-1.0) ** i * (1.0 + i / (n - 1)))).sum()) / (3.0 * n))
    return est
