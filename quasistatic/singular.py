"""The singular set of Theorem 2 for the printed formulation.

The collocated operator of :mod:`quasistatic.methods.spectral` is affine in ``gamma0``:
``A(gamma0) = (zeta1 A0 + s zeta2 gamma1 A2) + gamma0 A1``, so the parameters
where it is singular at fixed ``(gamma1, nu)`` are the real eigenvalues of the
generalized eigenproblem ``(zeta1 A0 + s zeta2 gamma1 A2) v = -gamma0 A1 v``.
Eigenvalues of two resolutions are matched, and only those that agree to the
requested accuracy are returned: the discrete pencil has spurious eigenvalues
that move with the resolution, the true singular points do not.
"""

from __future__ import annotations

import warnings

import numpy as np
import scipy.linalg as sla

from .methods.spectral import collocation_parts
from .models.parameters import check_finite, shear_sign
from .numerics.linalg import FactoredSystem


def _pencil_values(terms: int, gamma1: float, nu: float, sign: float) -> np.ndarray:
    a0, a1, a2 = collocation_parts(terms)
    zeta1 = 1.0 / (2.0 * (1.0 - nu**2))
    zeta2 = (1.0 - 2.0 * nu) / (2.0 * (1.0 - nu))
    w = sla.eigvals(zeta1 * a0 + sign * zeta2 * gamma1 * a2, -a1)
    w = w[np.isfinite(w)]
    scale = np.maximum(1.0, np.abs(w.real))
    return np.sort(w[np.abs(w.imag) < 1e-8 * scale].real)


def singular_points(gamma1: float, nu: float, gamma0_range: tuple[float, float],
                    formulation: str = "printed", terms: int = 128, accuracy: float = 1e-8) -> np.ndarray:
    """Values of ``gamma0`` in ``gamma0_range`` where (3.61) is not uniquely solvable.

    Parameters
    ----------
    gamma1, nu : float
        Scaled curvature coefficient and Poisson's ratio.
    gamma0_range : (float, float)
        Closed interval to search.
    formulation : str
        ``printed`` (the only one with a singular set) or ``consistent`` (returns
        whatever the pencil finds there: the tests show it is empty).
    terms, accuracy :
        Resolution of the coarser pencil; points are kept where the pencils at
        ``terms`` and ``2 terms`` agree to ``accuracy`` (relative to ``max(1, |gamma0|)``).

    Returns
    -------
    ndarray
        Sorted singular ``gamma0`` values (those at ``2 terms``).
    """
    gamma1 = check_finite("gamma1", gamma1, nonnegative=True)
    nu = check_finite("nu", nu)
    lo, hi = (check_finite("gamma0_range", v) for v in gamma0_range)
    if lo > hi:
        raise ValueError(f"gamma0_range must be (low, high) with low <= high, got {gamma0_range!r}")
    sign = shear_sign(formulation)
    coarse = _pencil_values(terms, gamma1, nu, sign)
    fine = _pencil_values(2 * terms, gamma1, nu, sign)
    fine = fine[(fine >= lo) & (fine <= hi)]
    if coarse.size == 0:
        return fine[:0]
    keep = [v for v in fine
            if np.min(np.abs(coarse - v)) <= accuracy * max(1.0, abs(v))]
    if len(keep) < fine.size:
        warnings.warn(f"singular_points: {fine.size - len(keep)} candidate(s) in {gamma0_range} are "
                      f"not resolved at terms={terms}; increase terms to search that far",
                      RuntimeWarning, stacklevel=2)
    return np.array(keep)


def determinant_sign(gamma0: float, gamma1: float, nu: float, formulation: str = "printed",
                     terms: int = 128) -> float:
    """Sign of the determinant of the collocated operator of (3.61) at scaled ``(gamma0, gamma1, nu)``.

    Along a path of parameters (a growing crack: ``gamma0/(E a)``, ``gamma1/(E a^2)``) a change
    of sign marks a crossing of the singular set of Theorem 2 (the determinant of the affine
    pencil ``zeta1 A0 + gamma0 A1 + s zeta2 gamma1 A2`` passes through zero); bisecting the sign
    locates it.  ``terms`` fixes the resolution, so signs at different parameters are comparable.

    Returns
    -------
    float
        ``+1.0`` or ``-1.0`` (``0.0`` only for an exactly singular LU).
    """
    sign = shear_sign(formulation)
    a0, a1, a2 = collocation_parts(terms)
    zeta1 = 1.0 / (2.0 * (1.0 - nu**2))
    zeta2 = (1.0 - 2.0 * nu) / (2.0 * (1.0 - nu))
    return FactoredSystem(zeta1 * a0 + gamma0 * a1 + sign * zeta2 * gamma1 * a2).det_sign
