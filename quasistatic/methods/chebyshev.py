"""Chebyshev-Galerkin series for constant surface tension, (3.50)-(3.52).

Equation (3.41), scaled (``E = 1``)::

    gamma phi'(x) + (zeta/pi) PV int_{-1}^{1} phi(r) / (r - x) dr = -sigma,   int phi = 0,

with the odd expansion (3.51) ``phi = sum_k a_{2k+1} T_{2k+1}``.

Derivation of the Galerkin system (the erratum of (3.52)).  The finite
Hilbert inversion (3.49) with ``C = 0`` applied to (3.41) gives
``sqrt(1-x^2) phi(x) = (1/(zeta pi)) int (gamma phi'(r) + sigma) sqrt(1-r^2)/(r-x) dr``.
With ``phi' = sum m a_m U_{m-1}`` and (3.47),
``sqrt(1-x^2) phi(x) = -(1/zeta) (gamma sum m a_m T_m(x) + sigma T_1(x))``.
Multiplying by ``T_n / sqrt(1-x^2)`` and integrating with (3.42)-(3.44)::

    sum_m a_m [ 1/(1-(m+n)^2) + 1/(1-(m-n)^2) + (pi gamma m / (2 zeta)) delta_mn ]
        = -(pi sigma / (2 zeta)) delta_1n,         m, n = 1, 3, 5, ...

(3.52) as printed puts ``gamma`` as ``1/gamma`` in the right-hand side instead
of in the diagonal term; dividing the line above by ``gamma`` shows that the
printed system is this one only for ``gamma = 1``.  The system above
reproduces Table 3.1 to every printed digit; the printed one does not
(``tests/quasistatic/methods/test_chebyshev.py``).

Counting convention: ``terms = K`` is the number of unknown odd coefficients
``a_1, a_3, ..., a_{2K-1}`` (polynomial degree ``2K - 1``).
"""

from __future__ import annotations

from functools import cached_property, lru_cache

import numpy as np

from ..numerics.legendre import legendre_q_complex
from ..numerics.linalg import FactoredSystem


@lru_cache(maxsize=8)
def _gauss_legendre(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes and weights of order ``n``, once per order (numpy finds them as the
    eigenvalues of a companion matrix, ``O(n^3)``: far more than one projection costs); read-only."""
    g, w = np.polynomial.legendre.leggauss(n)
    g.flags.writeable = w.flags.writeable = False
    return g, w


@lru_cache(maxsize=32)
def galerkin_parts(terms: int) -> tuple[np.ndarray, np.ndarray]:
    """Parameter-free parts ``(G, D)`` of the corrected system: ``(G + gamma/zeta D) a = rhs``.

    ``G[n, m] = 1/(1-(m+n)^2) + 1/(1-(m-n)^2)`` (the Gram matrix ``int T_m T_n dx``)
    and ``D = diag(pi m / 2)``.  Cached per resolution; read-only.
    """
    m = 2 * np.arange(terms) + 1
    n = m[:, None]
    gram = 1.0 / (1.0 - (m + n) ** 2) + 1.0 / (1.0 - (m - n) ** 2)
    diag = np.diag(np.pi * m / 2.0)
    for a in (gram, diag):
        a.flags.writeable = False
    return gram, diag


def galerkin_system(terms: int, gamma: float, zeta: float, sigma: float,
                    printed: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Matrix and right-hand side of the Galerkin system.

    ``printed=True`` gives (3.52) exactly as printed, kept only to show that it
    does not reproduce Table 3.1.
    """
    gram, diag = galerkin_parts(terms)
    rhs = np.zeros(terms)
    if printed:
        rhs[0] = -np.pi * sigma / (2.0 * zeta * gamma)
        return gram + diag / zeta, rhs
    rhs[0] = -np.pi * sigma / (2.0 * zeta)
    return gram + (gamma / zeta) * diag, rhs


class ChebyshevSeries:
    """The slope ``phi = sum a_m T_m`` (odd ``m``) of the constant-tension model.

    Parameters
    ----------
    coefficients : ndarray
        ``a_1, a_3, ..., a_{2K-1}``.
    """

    method = "chebyshev"

    def __init__(self, coefficients: np.ndarray):
        self.a = np.asarray(coefficients, dtype=float)
        self.m = 2 * np.arange(self.a.size) + 1
        self.resolution = int(self.a.size)

    def slope(self, x) -> np.ndarray:
        """``phi(x) = u2,1(x, 0)``."""
        th = np.arccos(np.clip(np.asarray(x, float), -1.0, 1.0))
        return np.cos(np.multiply.outer(th, self.m)) @ self.a

    def opening(self, x) -> np.ndarray:
        """``u2(x) = -sum a_m int_x^1 T_m`` (:meth:`opening_columns`)."""
        return self.opening_columns(x, self.a.size) @ self.a

    @staticmethod
    def opening_columns(x, terms: int) -> np.ndarray:
        """``-int_x^1 T_m`` for ``m = 1, 3, ..., 2 terms - 1`` (shape ``x.shape + (terms,)``), with
        ``int_x^1 T_m = int_0^theta cos(m t) sin t dt``."""
        th = np.arccos(np.clip(np.abs(np.asarray(x, float)), -1.0, 1.0))
        m = (2 * np.arange(terms) + 1)[1:]
        mt = np.multiply.outer(th, m)
        tail = 0.5 * ((1.0 - np.cos(mt + th[..., None])) / (m + 1)
                      + (1.0 - np.cos(mt - th[..., None])) / (1 - m))
        return -np.concatenate([(np.sin(th) ** 2 / 2.0)[..., None], tail], axis=-1)

    @property
    def crack_volume(self) -> float:
        """``Delta V = -2 int x phi dx = -2 sum a_m (1/(1-(m+1)^2) + 1/(1-(m-1)^2))`` (``x T_m =
        (T_{m+1} + T_{m-1})/2``, ``int T_k = 2/(1-k^2)`` for even ``k``)."""
        m = self.m
        return float(-2.0 * self.a @ (1.0 / (1.0 - (m + 1.0) ** 2) + 1.0 / (1.0 - (m - 1.0) ** 2)))

    def curvature(self, x) -> np.ndarray:
        """``phi'(x) = sum m a_m U_{m-1}(x)``; log-singular at the tips (infinite there)."""
        x = np.asarray(x, float)
        th = np.arccos(np.clip(x, -1.0, 1.0))
        with np.errstate(divide="ignore", invalid="ignore"):
            u = np.sin(np.multiply.outer(th, self.m)) / np.sin(th)[..., None]
        out = u @ (self.m * self.a)
        return np.where(np.abs(x) >= 1.0, np.copysign(np.inf, self.tip_slope), out)

    def shear(self, x) -> np.ndarray:
        """The constant model carries no shear face traction (3.35)."""
        return np.zeros_like(np.asarray(x, float))

    def hilbert_slope_outside(self, x) -> np.ndarray:
        """``H[phi](x) = (1/pi) int phi(t)/(t - x) dt`` for ``|x| > 1``, exact for the series: ``phi`` as
        a Legendre series (:meth:`legendre_coefficients`) and ``int P_k/(t - x) = -2 Q_k(x)``, the
        Legendre functions of the second kind by Miller's recurrence where the forward one is
        unstable (:func:`quasistatic.numerics.legendre.legendre_q_complex`; accurate to degree 2048
        down to ``|x| - 1 = 1e-3``).  An angle quadrature could not follow the series' oscillations:
        it was off by 5e-9 relative in ``sigma22`` at 400 terms (docs/planefield.md)."""
        x = np.asarray(x, dtype=float)
        c = self.legendre_coefficients
        q, _ = legendre_q_complex(np.abs(x).astype(complex), c.size - 1)
        return (-(2.0 / np.pi) * (q.real @ c)).reshape(x.shape)

    @cached_property
    def legendre_coefficients(self) -> np.ndarray:
        """The Legendre coefficients of ``sum a_m T_m`` (degree ``2K - 1``), by Gauss-Legendre projection
        with ``2K`` nodes (exact for the polynomial); ``P_k`` at the nodes by the three-term
        recurrence, one degree at a time (memory linear in ``K``)."""
        n = int(self.m[-1]) + 1
        g, w = _gauss_legendre(n)
        weighted = w * (np.cos(np.multiply.outer(np.arccos(g), self.m)) @ self.a)
        out = np.empty(n)
        p_prev, p = np.ones(n), g.copy()
        out[0] = 0.5 * weighted.sum()
        for k in range(1, n):
            out[k] = (k + 0.5) * (p @ weighted)
            p_prev, p = p, ((2 * k + 1) * g * p - k * p_prev) / (k + 1)
        return out

    @property
    def tip_slope(self) -> float:
        """``phi(1) = sum a_m``; converges like ``terms^-2``."""
        return float(self.a.sum())

    @property
    def tip_curvature(self) -> float:
        """``phi'(1)``: infinite (log singularity, Section 3.3.4)."""
        return -np.inf if self.tip_slope < 0 else np.inf


def pressure_rhs(size: int, pressure) -> np.ndarray:
    """``-<U_{n-1} sqrt(1-x^2), p>`` for odd ``n``, ``size`` rows, by Gauss-Chebyshev (2nd kind)."""
    q = 4 * size + 64
    theta = np.arange(1, q + 1) * np.pi / (q + 1)
    w = np.pi / (q + 1) * np.sin(theta) ** 2
    n = 2 * np.arange(size) + 1
    test = np.sin(np.multiply.outer(theta, n)) / np.sin(theta)[:, None]
    return -(test * w[:, None]).T @ np.asarray(pressure(np.cos(theta)), dtype=float)


def solve_chebyshev(terms: int, gamma: float, zeta: float,
                    sigma: float) -> tuple[ChebyshevSeries, FactoredSystem]:
    """Solve the corrected Galerkin system; return ``(series, factored system)``."""
    matrix, rhs = galerkin_system(terms, gamma, zeta, sigma)
    system = FactoredSystem(matrix)
    return ChebyshevSeries(system.solve(rhs)), system


def scaling_tangent(rep: ChebyshevSeries, system: FactoredSystem, gamma: float,
                    zeta: float) -> ChebyshevSeries:
    """``d phi / dt`` along the growth path ``gamma e^-t`` (2.7): ``A a_t = (gamma/zeta) D a``
    for ``A = G + (gamma/zeta) D``."""
    _, diag = galerkin_parts(rep.resolution)
    return ChebyshevSeries(system.solve((gamma / zeta) * (diag @ rep.a)))


# ------------------------------------------------------------- the method's interface
#: what the solve warns of (the method's limit, not a defect of one solve)
CAVEAT = ("constant tension: u2,11 and the face stress are log-singular at the tip; "
          "tip_slope converges like terms^-2")


def discretise(params, sign: float, resolution: int) -> tuple[ChebyshevSeries, FactoredSystem]:
    """The interface of :class:`quasistatic.methods.Method`: (3.52), corrected, at ``resolution`` terms."""
    return solve_chebyshev(resolution, params.gamma0, params.zeta1, params.sigma)


def tangent(rep: ChebyshevSeries, system: FactoredSystem, params, sign: float) -> ChebyshevSeries:
    """The interface of :class:`quasistatic.methods.Method`: :func:`scaling_tangent`."""
    return scaling_tangent(rep, system, params.gamma0, params.zeta1)


def under_pressure(params, sign: float, resolution: int, pressure) -> ChebyshevSeries:
    """The optional interface of :class:`quasistatic.methods.Method`: the corrected (3.52) with
    ``-(1/zeta) <U_{n-1} sqrt(1-x^2), p>`` in place of ``-pi sigma/(2 zeta)``: an even face pressure."""
    matrix, _ = galerkin_system(resolution, params.gamma0, params.zeta1, 0.0)
    rhs = pressure_rhs(resolution, pressure) / params.zeta1
    return ChebyshevSeries(FactoredSystem(matrix).solve(rhs))
