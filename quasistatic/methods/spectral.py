"""Weighted Chebyshev method for the curvature-dependent model: exact Hilbert transforms.

Equation (3.61) with the shear sign ``s`` (``+1`` printed, ``-1`` consistent)::

    gamma0 phi'(x) + (1/pi) PV int_{-1}^{1} (zeta1 phi(r) + s zeta2 gamma1 phi''(r))/(r - x) dr = -sigma,

with ``phi(+-1) = 0`` (3.63) and ``phi`` odd (3.64).

Representation.  The exact solution has ``phi'' ~ b0 (1 - x)^(-1/2)`` at the
tips (reference README), so we expand, with ``x = cos(theta)`` and odd ``n``::

    psi = phi'' = sum_n c_n T_n(x) / sqrt(1 - x^2)                        (S1)
    phi'  = C - sum_n (c_n / n) sin(n theta)                              (S2)
    phi   = C x - sum_n (c_n / n) G_n(x),   G_n(x) = int_0^x sin(n theta(t)) dt,

``G_1 = (x sqrt(1-x^2) + arcsin x)/2`` and, for ``n >= 3``,
``G_n = -(sin((n-1) theta)/(n-1) - sin((n+1) theta)/(n+1))/2``.  ``G_n(1) = 0`` for
``n >= 3`` and ``G_1(1) = pi/4``, so (3.63) fixes ``C = pi c_1 / 4``: the tip
curvature is ``phi'(1) = pi c_1 / 4`` and the tip stress (6.5) is ``-gamma0 pi c_1 / 4``.

Hilbert transforms ``H[f] = (1/pi) PV int f(r)/(r - x) dr`` in closed form, from
(3.46), (3.47) and, for the ``n = 1`` term, integration by parts with
``int ln|r - x| / sqrt(1-r^2) dr = -pi ln 2``::

    H[psi] = sum_n c_n U_{n-1}(x)
    H[phi] = c_1 (H[g](x) + T_2(x)/4) + sum_{n>=3} (c_n / 2n) (T_{n+1}/(n+1) - T_{n-1}/(n-1)),
    H[g]   = -((1-x) ln(1-x) + (1+x) ln(1+x) - 2)/4 - (ln 2)/2,   g = pi x/4 - arcsin(x)/2.

Tip asymptotics: ``sqrt(1 - x^2) psi -> sum c_n`` at ``x = 1``, so
``b0 = sum_n c_n / sqrt(2)``; that sum converges only like ``K^-2``.  The
equation gives a better form: with ``F = -sigma - gamma0 phi' - zeta1 H[phi]``,
(3.61) is ``s zeta2 gamma1 H[psi] = F`` and the inversion (3.49) (``C = 0``, ``psi``
odd) gives ``b0 = lim sqrt(1-x) psi = (1/(pi sqrt2 s zeta2 gamma1)) int F(r) sqrt((1+r)/(1-r)) dr``
``= (1/(pi sqrt2 s zeta2 gamma1)) int_0^pi F(cos t) dt`` (``F`` is even).  Term by term,
``int_0^pi phi' dt = pi C - 2 sum c_n / n^2`` and ``int_0^pi H[phi] dt = 0``, so::

    b0 = (-pi sigma - gamma0 pi^2 c_1 / 4 + 2 gamma0 sum c_n / n^2) / (pi sqrt2 s zeta2 gamma1),   (B0)

which converges like ``phi'(1)`` (``K^-4``).

Discretisations.  ``collocation`` (method ``spectral``): the residual, which is
even, is collocated at the ``K`` Chebyshev points ``theta_j = (2j - 1) pi / (4K)``
in ``(0, 1)``.  ``galerkin`` (the independent second method): the residual is
projected on ``U_{2i}(x)`` with the weight ``sqrt(1 - x^2)``, the projections
taken by a Gauss-Chebyshev rule of the second kind with ``4K`` points on ``[-1, 1]``.
Both use ``K`` unknowns ``c_1, c_3, ..., c_{2K-1}``.

Convergence (measured, ``tests/quasistatic/methods/test_spectral.py``): the solution is
not analytic at the tips (terms like ``(1-x)^(1/2) ln(1-x)`` in ``psi`` from the
coupling of ``gamma0 phi'`` with the square-root term), so the coefficients
decay like ``n^-3``: ``phi'(1)`` converges like ``K^-4`` and ``b0`` like ``K^-2``.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from ..models.curvature import oscillation_wavenumber
from ..numerics.linalg import FactoredSystem
from ..numerics.partscache import persistent

LN2 = float(np.log(2.0))


def _basis_columns(theta: np.ndarray, n: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Columns ``H[phi_n]``, ``phi_n'`` and ``H[psi_n]`` at ``x = cos(theta)``."""
    x = np.cos(theta)
    nt = np.multiply.outer(theta, n)
    h_psi = np.sin(nt) / np.sin(theta)[:, None]
    d_phi = -np.sin(nt) / n
    d_phi[:, 0] += np.pi / 4.0
    nm1 = np.where(n > 1, n - 1, 1)
    h_phi = (np.cos(np.multiply.outer(theta, n + 1)) / (n + 1)
             - np.cos(np.multiply.outer(theta, n - 1)) / nm1) / (2.0 * n)
    with np.errstate(divide="ignore", invalid="ignore"):
        xl = np.where(x < 1.0, (1.0 - x) * np.log1p(-x), 0.0)
        xr = np.where(x > -1.0, (1.0 + x) * np.log1p(x), 0.0)
    h_phi[:, 0] = -(xl + xr - 2.0) / 4.0 - LN2 / 2.0 + np.cos(2.0 * theta) / 4.0
    return h_phi, d_phi, h_psi


@lru_cache(maxsize=32)
def collocation_parts(terms: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Parameter-free parts ``(A0, A1, A2)``: ``A = zeta1 A0 + gamma0 A1 + s zeta2 gamma1 A2``."""
    n = 2 * np.arange(terms) + 1
    theta = (2 * np.arange(1, terms + 1) - 1) * np.pi / (4 * terms)
    parts = _basis_columns(theta, n)
    for a in parts:
        a.flags.writeable = False
    return parts


@lru_cache(maxsize=32)
def galerkin_rule(terms: int) -> tuple[np.ndarray, np.ndarray]:
    """Nodes ``theta_k`` and the projection ``proj[i, k]``: ``<U_{2i} sqrt(1-x^2), f> = proj @ f(cos theta)``
    by Gauss-Chebyshev of the second kind with ``4 K`` points."""
    n = 2 * np.arange(terms) + 1
    q = 4 * terms
    theta = np.arange(1, q + 1) * np.pi / (q + 1)
    w = np.pi / (q + 1) * np.sin(theta) ** 2          # int f sqrt(1-x^2) = sum w f
    test = np.sin(np.multiply.outer(theta, n)) / np.sin(theta)[:, None]   # U_{n-1}, even
    proj = (test * w[:, None]).T
    for a in (theta, proj):
        a.flags.writeable = False
    return theta, proj


@persistent(maxsize=32)
def galerkin_parts(terms: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Petrov-Galerkin parts: rows ``<U_{2i} sqrt(1-x^2), .>`` by Gauss-Chebyshev (2nd kind)."""
    theta, proj = galerkin_rule(terms)
    parts = tuple(proj @ a for a in _basis_columns(theta, 2 * np.arange(terms) + 1))
    for a in parts:
        a.flags.writeable = False
    return parts


@lru_cache(maxsize=32)
def _tip_hilbert_row(terms: int) -> np.ndarray:
    """``H[phi_n](1)`` for the basis functions (``H[phi]`` is even, so also at ``x = -1``)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        row = _basis_columns(np.array([0.0]), 2 * np.arange(terms) + 1)[0][0]
    row.flags.writeable = False
    return row


@lru_cache(maxsize=64)
def _odd(terms: int) -> np.ndarray:
    """The odd degrees ``1, 3, ..., 2 terms - 1`` of the basis (read-only, shared)."""
    n = 2 * np.arange(terms) + 1
    n.flags.writeable = False
    return n


class WeightedChebyshev:
    """``phi'' = sum c_n T_n / sqrt(1 - x^2)`` (odd ``n``) and what follows from it."""

    def __init__(self, coefficients: np.ndarray, method: str = "spectral"):
        self.c = np.asarray(coefficients, dtype=float)
        self.n = _odd(self.c.size)
        self.resolution = int(self.c.size)
        self.method = method

    def _theta(self, x):
        x = np.asarray(x, dtype=float)
        return x, np.arccos(np.clip(x, -1.0, 1.0))

    def slope(self, x) -> np.ndarray:
        """``phi(x)`` (S2)."""
        x, th = self._theta(x)
        n = self.n
        nm1 = np.where(n > 1, n - 1, 1)
        g = -(np.sin(np.multiply.outer(th, n - 1)) / nm1 - np.sin(np.multiply.outer(th, n + 1)) / (n + 1)) / 2.0
        g[..., 0] = (x * np.sin(th) + np.pi / 2.0 - th) / 2.0
        return (np.pi / 4.0) * self.c[0] * x - g @ (self.c / n)

    def opening(self, x) -> np.ndarray:
        """``u2(x) = -int_x^1 phi`` in closed form (:meth:`opening_columns`; the columns of a grid
        that is evaluated again and again, such as the admissibility profile of every solution,
        are cached)."""
        x = np.asarray(x, dtype=float)
        if CACHED_GRID[0] <= x.size <= CACHED_GRID[1] and self.resolution <= CACHED_GRID[1]:
            return _cached_opening_columns(x.tobytes(), x.shape, self.resolution) @ self.c
        return self.opening_columns(x, self.resolution) @ self.c

    @staticmethod
    def opening_columns(x, terms: int) -> np.ndarray:
        """``u2`` of each basis function at ``x`` (shape ``x.shape + (terms,)``), from
        ``int_0^theta sin(m t) sin t dt = (sin((m-1) theta)/(m-1) - sin((m+1) theta)/(m+1))/2``
        (``m >= 2``)."""
        ax = np.abs(np.asarray(x, dtype=float))
        th = np.arccos(np.clip(ax, -1.0, 1.0))
        n = 2 * np.arange(terms) + 1

        def ssin(m):
            mt = np.multiply.outer(th, m)
            return 0.5 * (np.sin(mt - th[..., None]) / (m - 1) - np.sin(mt + th[..., None]) / (m + 1))

        nn = n[1:]
        ig = -0.5 * (ssin(nn - 1) / (nn - 1) - ssin(nn + 1) / (nn + 1))
        st, ct = np.sin(th), np.cos(th)
        ig1 = 0.5 * (st**3 / 3.0 + 0.5 * np.pi * (1.0 - ct) - st + th * ct)
        first = -((np.pi / 4.0) * (1.0 - ax**2) / 2.0 - ig1)
        return np.concatenate([first[..., None], ig / nn], axis=-1)

    def hilbert_slope(self, x) -> np.ndarray:
        """``H[phi](x)`` on the faces in closed form (module docstring)."""
        if np.ndim(x) == 0 and abs(float(x)) == 1.0:          # the tip: a cached row
            return np.asarray(_tip_hilbert_row(self.resolution) @ self.c)
        x, th = self._theta(x)
        with np.errstate(divide="ignore", invalid="ignore"):
            h_phi, _, _ = _basis_columns(np.atleast_1d(th).ravel(), self.n)
        return (h_phi @ self.c).reshape(np.shape(x))

    def hilbert_slope_outside(self, x) -> np.ndarray:
        """``H[phi](x)`` for ``|x| > 1`` in closed form (even in ``x``).

        By parts (``phi(+-1) = 0``), ``H[phi](x) = -(1/pi) int_0^pi phi'(cos t) sin t ln(x - cos t) dt``.
        With ``rho = x - sqrt(x^2 - 1) = 1 / (x + sqrt(x^2 - 1))``, ``ln(x - cos t) = -ln(2 rho) - 2 sum_m rho^m cos(m t) / m``, so
        ``I_m = int_0^pi cos(m t) ln(x - cos t) dt = -pi rho^m / m`` (``I_0 = -pi ln(2 rho)``),
        ``int_0^pi sin t ln(x - cos t) dt = (x+1) ln(x+1) - (x-1) ln(x-1) - 2``, and
        ``sin(n t) sin t = (cos((n-1) t) - cos((n+1) t)) / 2`` with (S2).
        """
        ax = np.abs(np.asarray(x, dtype=float))
        root = np.sqrt(np.maximum(ax * ax - 1.0, 0.0))
        rho = 1.0 / (ax + root)          # = ax - root, without its cancellation far from the crack
        with np.errstate(divide="ignore", invalid="ignore"):
            xm = np.where(ax > 1.0, (ax - 1.0) * np.log(ax - 1.0), 0.0)
            # (x+1) ln(x+1) - (x-1) ln(x-1) = x ln1p(2/(x-1)) + ln(x^2 - 1): the first form cancels
            # far from the crack (x ln x against x ln x), the second near the tip
            far = ax * np.log1p(2.0 / (ax - 1.0)) + np.log((ax - 1.0) * (ax + 1.0))
        const = np.where(ax < 2.0, (ax + 1.0) * np.log(ax + 1.0) - xm, far) - 2.0

        def moment(m):
            """``I_m`` at every ``x`` (``m`` an array of non-negative integers)."""
            safe = np.where(m > 0, m, 1)
            power = np.power.outer(rho, m) / safe
            return np.where(m > 0, -np.pi * power, -np.pi * np.log(2.0 * rho)[..., None])

        n = self.n
        series = 0.5 * (moment(n - 1) - moment(n + 1)) @ (self.c / n)
        integral = (np.pi / 4.0) * self.c[0] * const - series
        return -integral / np.pi

    def integral_hilbert_shear(self, x) -> np.ndarray:
        """``int_0^x H[phi''] = sum c_n T_n(x) / n`` (``T_n' = n U_{n-1}``, ``T_n(0) = 0``)."""
        x, th = self._theta(x)
        return np.cos(np.multiply.outer(th, self.n)) @ (self.c / self.n)

    def curvature(self, x) -> np.ndarray:
        """``phi'(x) = u2,11`` (S2); at a tip ``pi c_1 / 4`` (every ``sin(n theta)`` vanishes)."""
        if np.ndim(x) == 0 and abs(float(x)) == 1.0:
            return np.asarray(np.pi / 4.0 * self.c[0])
        x, th = self._theta(x)
        return (np.pi / 4.0) * self.c[0] - np.sin(np.multiply.outer(th, self.n)) @ (self.c / self.n)

    def shear(self, x) -> np.ndarray:
        """``phi''(x)`` (S1); square-root singular at the tips."""
        x, th = self._theta(x)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.cos(np.multiply.outer(th, self.n)) @ self.c / np.sin(th)

    def hilbert_shear(self, x) -> np.ndarray:
        """``H[phi''](x)``: ``sum c_n U_{n-1}(x)`` on the faces (3.46); for ``|x| > 1``
        ``-sum c_n (|x| - sqrt(x^2 - 1))^n / sqrt(x^2 - 1)`` (even in ``x``)."""
        x, th = self._theta(x)
        ax = np.abs(x)
        with np.errstate(divide="ignore", invalid="ignore"):
            u = np.sin(np.multiply.outer(th, self.n)) / np.sin(th)[..., None]
            u = np.where(np.isfinite(u), u, self.n.astype(float))   # U_{n-1}(+-1) = n
            root = np.sqrt(np.maximum(ax**2 - 1.0, 0.0))
            beyond = np.where(ax > 1.0, root, 1.0)                   # the faces' rows are not used
            out = -np.power.outer(1.0 / (ax + beyond), self.n) / beyond[..., None]     # (ax - root)^n
        return np.where(ax <= 1.0, u @ self.c, out @ self.c)

    @property
    def crack_volume(self) -> float:
        """``Delta V = 2 int u2 = -2 int x phi dx = (pi/24)(c_1 - c_3)`` in closed form: from (S2),
        ``int x^2 = 2/3`` and ``int x G_n = G_n(1) - (1/2) int x^2 sin(n theta) dx``, which is
        ``3 pi/16`` (``n = 1``), ``-pi/16`` (``n = 3``) and 0 otherwise."""
        c3 = self.c[1] if self.c.size > 1 else 0.0
        return float(np.pi / 24.0 * (self.c[0] - c3))

    @property
    def tip_slope(self) -> float:
        return 0.0

    @property
    def tip_curvature(self) -> float:
        """``phi'(1) = pi c_1 / 4``."""
        return float(np.pi * self.c[0] / 4.0)

    @property
    def b0(self) -> float:
        """Coefficient of ``phi'' ~ b0 (1 - x)^(-1/2)`` at ``x = 1``: ``sum c_n / sqrt 2``."""
        return float(self.c.sum() / np.sqrt(2.0))

    def b0_from_equation(self, sigma: float, gamma0: float, zeta2: float, gamma1: float,
                         sign: float) -> float:
        """``b0`` by (B0) of the module docstring (fourth order)."""
        c, n = self.c, self.n
        top = -np.pi * sigma - gamma0 * np.pi**2 * c[0] / 4.0 + 2.0 * gamma0 * float((c / n**2).sum())
        return float(top / (np.pi * np.sqrt(2.0) * sign * zeta2 * gamma1))


#: grids of this many points (and up to that many terms) get their opening columns cached: the
#: 399-point admissibility profile costs 2 ms at 512 terms to build and 0.1 ms to apply
CACHED_GRID = (64, 1024)


@lru_cache(maxsize=16)
def _cached_opening_columns(key: bytes, shape: tuple, terms: int) -> np.ndarray:
    x = np.frombuffer(key, dtype=float).reshape(shape)
    out = WeightedChebyshev.opening_columns(x, terms)
    out.flags.writeable = False
    return out


def pressure_rhs(terms: int, method: str, pressure) -> np.ndarray:
    """Right-hand side for a face pressure ``p(x)`` (even) in place of ``sigma``: ``-p`` at the
    collocation points, or its projections ``-<U_{2i} sqrt(1-x^2), p>``."""
    if method == "spectral":
        theta = (2 * np.arange(1, terms + 1) - 1) * np.pi / (4 * terms)
        return -np.asarray(pressure(np.cos(theta)), dtype=float)
    theta, proj = galerkin_rule(terms)
    return -proj @ np.asarray(pressure(np.cos(theta)), dtype=float)


def solve_weighted(terms: int, zeta1: float, zeta2: float, gamma0: float, gamma1: float,
                   sigma: float, sign: float, method: str = "spectral", pressure=None):
    """Solve by collocation (``spectral``) or Petrov-Galerkin (``galerkin``).

    ``pressure``: an even face pressure ``p(x)`` (units of ``E``) loading the faces instead of
    the far field ``sigma`` (the two are the same problem for ``p = sigma``, (3.36)).
    """
    a0, a1, a2 = collocation_parts(terms) if method == "spectral" else galerkin_parts(terms)
    if pressure is not None:
        rhs = pressure_rhs(terms, method, pressure)
    elif method == "spectral":
        rhs = np.full(terms, -sigma)
    else:
        rhs = np.zeros(terms)
        rhs[0] = -sigma * np.pi / 2.0          # <U_0 sqrt(1-x^2), -sigma>
    system = FactoredSystem(zeta1 * a0 + gamma0 * a1 + sign * zeta2 * gamma1 * a2)
    return WeightedChebyshev(system.solve(rhs), method), system


def curvature_scaling_tangent(parts, system: FactoredSystem, raw: np.ndarray, zeta2: float,
                              gamma0: float, gamma1: float, sign: float) -> np.ndarray:
    """``d raw / dt`` along ``(gamma0 e^-t, gamma1 e^-2t)`` for ``A = zeta1 A0 + gamma0 A1 + s zeta2 gamma1 A2``.

    This is the path of the scaled parameters of a crack whose half-length grows like
    ``a e^t`` at fixed dimensional ``gamma0, gamma1`` (2.7); ``A c_t = -(dA/dt) c``
    exactly for the discrete system (one more back-substitution, no new factorisation).
    Shared by the weighted basis and the spline, which have parts of the same form.
    """
    _, a1, a2 = parts
    return system.solve(gamma0 * (a1 @ raw) + 2.0 * sign * zeta2 * gamma1 * (a2 @ raw))


def scaling_tangent(rep: WeightedChebyshev, system: FactoredSystem, zeta2: float, gamma0: float,
                    gamma1: float, sign: float) -> WeightedChebyshev:
    """The representation of ``d phi / dt`` along the growth path (:func:`curvature_scaling_tangent`)."""
    parts = collocation_parts(rep.resolution) if rep.method == "spectral" else galerkin_parts(rep.resolution)
    ct = curvature_scaling_tangent(parts, system, rep.c, zeta2, gamma0, gamma1, sign)
    return WeightedChebyshev(ct, rep.method)


# ------------------------------------------------------------- the method's interface
def discretise(params, sign: float, resolution: int, variant: str) -> tuple[WeightedChebyshev, FactoredSystem]:
    """The interface of :class:`quasistatic.methods.Method`: (3.61) in the weighted basis by
    collocation (``variant = "spectral"``) or Petrov-Galerkin (``"galerkin"``)."""
    return solve_weighted(resolution, params.zeta1, params.zeta2, params.gamma0, params.gamma1,
                          params.sigma, sign, variant)


def tangent(rep: WeightedChebyshev, system: FactoredSystem, params, sign: float) -> WeightedChebyshev:
    """The interface of :class:`quasistatic.methods.Method`: :func:`scaling_tangent`."""
    return scaling_tangent(rep, system, params.zeta2, params.gamma0, params.gamma1, sign)


def residual_points(resolution: int) -> tuple:
    """Midpoints (in theta) between collocation points, kept 1e-3 from the tip where QUADPACK's
    endpoint extrapolation is still reliable (:attr:`quasistatic.Solution.residual`)."""
    j = np.unique(np.linspace(1, resolution - 1, 8).astype(int))
    x = np.cos(j * np.pi / (2 * resolution))
    return tuple(x[x <= 0.999]) + (0.0, 0.999)


def start(params, sign: float, tol: float, first: int, cap: int) -> tuple[int, None]:
    """The tol loop's first resolution: at least the printed operator's ``k*``
    (:func:`~quasistatic.models.curvature.oscillation_wavenumber`), which fewer terms cannot resolve."""
    k_star = oscillation_wavenumber(params, sign)
    return (min(cap, 2 ** math.ceil(math.log2(k_star))) if k_star > first else first), None


def unestimated(params, sign: float, rep) -> str:
    """Why no error estimate is possible for ``rep`` (empty where it is): fewer terms than ``k*``."""
    k_star = oscillation_wavenumber(params, sign)
    if rep.resolution < k_star:
        return (f"under-resolved: the printed operator's symbol changes sign at k* = {k_star:.4g}, "
                f"more than the {rep.resolution} terms used; the solution oscillates on that scale "
                "and no error estimate is possible (use terms >= k* or tol)")
    return ""


def under_pressure(params, sign: float, resolution: int, pressure, variant: str) -> WeightedChebyshev:
    """The optional interface of :class:`quasistatic.methods.Method`: (3.61) under an even face
    pressure ``p(x)`` in place of the far field."""
    return solve_weighted(resolution, params.zeta1, params.zeta2, params.gamma0, params.gamma1, 0.0,
                          sign, variant, pressure=pressure)[0]
