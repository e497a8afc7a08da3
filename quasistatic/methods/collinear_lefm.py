"""LEFM for cracks on one line by weighted Chebyshev collocation per crack (docs/collinear.md).

On crack ``k`` (``t = c_k + a_k s``, ``s = cos theta``) the opening slope is
``phi = F_k(s) / sqrt(1 - s^2)`` with ``F_k = sum_{j=1}^N c_kj T_j(s)``: the inverse square root is
LEFM's tip singularity, and ``c_k0 = 0`` is the crack's closure ``int phi dt = pi a_k c_k0 = 0``
(Q1).  The equation is (3.41) with ``gamma0 = 0`` on the union of the cracks,

    zeta1 sum_m H_m[phi_m](x) = -p_k(x),   x on crack k,        H_m[f](x) = (1/pi) PV int_m f(t)/(t - x) dt,

with ``p_k`` the load on crack ``k`` (the far field's ``sigma`` is a uniform pressure on every
face).  The transforms are closed form (Q2): on the crack itself
``H[T_j/w] = U_{j-1}(s)``, and at ``y = (x - c_m)/a_m`` off it
``H[T_j/w] = -sgn(y)^(j+1) rho^j / sqrt(y^2 - 1)``, ``rho = 1/(|y| + sqrt(y^2 - 1))``.  ``|y| - 1`` is
formed from tip distances (the ligament plus the point's distance from its own tip), so that the
transform of a neighbour is exact however small the gap.  It is the neighbour's own tip
singularity, seen across the ligament: as the gap ``g`` closes, ``F_k`` becomes nearly singular at
``s = 1 + g/a_k`` and the Chebyshev coefficients fall like ``(1 + sqrt(2 g/a_k))^-j``, which the
estimate of the tol loop sees (the resolution climbs like ``sqrt(a_k/g)``).

The periodic row (period ``W``) adds the images of the cell's cracks: those at ``+-W, +-2W`` by the
same closed forms, and the rest through the remainder of ``(pi/W) cot(pi d/W)`` (Q3),
``R(d) = -(2/W) sum_j zeta(2j + 2, 3) (d/W)^(2j+1)``, analytic for ``|d| < 3W`` and integrated by
Gauss-Chebyshev quadrature.

Collocation at the ``N`` points ``s_i = cos(i pi/(N + 1))`` of every crack (Erdogan-Gupta); the
resolution is ``N``, the terms per crack.  Tip quantities (Q4): ``K = -zeta1 F_k(1) sqrt(pi a_k)``
at the right tip, ``zeta1 F_k(-1) sqrt(pi a_k)`` at the left one, in units of ``E sqrt(L)``.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from scipy.special import zeta as hurwitz

from ..models.cracks import Collinear
from ..models.line_loads import LineLoad
from ..numerics.linalg import FactoredSystem, equilibrated, solve_equilibrated
from . import isolated_lefm

#: images of the row taken exactly on each side; the rest is the remainder (Q3)
IMAGES = 2
_REMAINDER_TERMS = 40


def periodic_remainder(d: np.ndarray, period: float) -> np.ndarray:
    """``R(d) = (pi/W) cot(pi d/W) - sum_{|m| <= IMAGES} 1/(d - m W)`` by its Taylor series (Q3),
    ``-(2/W) sum_j zeta(2j + 2, IMAGES + 1) z^(2j+1)``, ``z = d/W``; for ``|z| < 1`` the terms fall
    at least like ``(1/3)^(2j)``.  Real or complex ``d`` (the row's field, (Q12), takes it off the line)."""
    z = _real_or_complex(d) / period
    return -(2.0 / period) * np.polynomial.polynomial.polyval(z * z, _remainder_coefficients()) * z


def periodic_remainder_slope(d: np.ndarray, period: float) -> np.ndarray:
    """``R'(d)``, the derivative of :func:`periodic_remainder`, by the same series."""
    z = _real_or_complex(d) / period
    j = np.arange(_REMAINDER_TERMS)
    return -(2.0 / period**2) * np.polynomial.polynomial.polyval(z * z, _remainder_coefficients() * (2.0 * j + 1.0))


def periodic_remainder_curvature(d: np.ndarray, period: float) -> np.ndarray:
    """``R''(d)``, the second derivative of :func:`periodic_remainder`, by the same series."""
    z = _real_or_complex(d) / period
    j = np.arange(1, _REMAINDER_TERMS)
    return -(2.0 / period**3) * z * np.polynomial.polynomial.polyval(
        z * z, _remainder_coefficients()[1:] * (2.0 * j + 1.0) * (2.0 * j))


def _real_or_complex(d) -> np.ndarray:
    d = np.asarray(d)
    return d.astype(complex if np.iscomplexobj(d) else float)


@lru_cache(maxsize=1)
def _remainder_coefficients() -> np.ndarray:
    """``zeta(2j + 2, IMAGES + 1)``, ``j = 0 .. _REMAINDER_TERMS - 1`` (Hurwitz)."""
    j = np.arange(_REMAINDER_TERMS)
    return hurwitz(2.0 * j + 2.0, IMAGES + 1.0)


def points(terms: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The collocation points ``s_i = cos(theta_i)`` and their distances from the left and right
    ends in units of the half-length, ``1 + s = 2 cos^2(theta/2)``, ``1 - s = 2 sin^2(theta/2)``
    (exact near the ends, where ``1 +- s`` would cancel)."""
    theta = np.arange(1, terms + 1) * math.pi / (terms + 1)
    return np.cos(theta), 2.0 * np.cos(0.5 * theta) ** 2, 2.0 * np.sin(0.5 * theta) ** 2


def _off_interval(gap_plus: np.ndarray, half: float, right_of_point: bool, terms: int) -> np.ndarray:
    """``H[T_j/w]`` (``j = 1..terms``, columns) of an interval of half-length ``half`` at points whose
    distance from its nearer end is ``gap_plus`` (rows); ``right_of_point``: the interval lies to
    the right of the points (``y < -1``)."""
    delta = gap_plus / half                                   # |y| - 1, from distances
    root = np.sqrt(delta * (2.0 + delta))                     # sqrt(y^2 - 1)
    rho = 1.0 / (1.0 + delta + root)
    j = np.arange(1, terms + 1)
    sign = -1.0 if right_of_point else 1.0                    # sgn(y)
    return -(sign ** (j + 1))[None, :] * rho[:, None] ** j[None, :] / root[:, None]


def _shifted(cracks: Collinear):
    """Every interval whose transform enters a cell's equations: ``(m, shift)`` for the cell's
    cracks and, for a row, their images at ``shift = +-W, +-2W``."""
    shifts = [0.0] if cracks.period is None else [i * cracks.period for i in range(-IMAGES, IMAGES + 1)]
    return [(m, sh) for sh in shifts for m in range(cracks.count)]


def assemble(cracks: Collinear, terms: int) -> np.ndarray:
    """The matrix of ``sum_m H_m[phi_m]`` at every crack's points (rows crack by crack) on the
    coefficients ``c_mj`` (columns crack by crack), without the factor ``zeta1``."""
    n, N = cracks.count, terms
    s, from_left, from_right = points(N)
    theta = np.arange(1, N + 1) * math.pi / (N + 1)
    own = np.sin(np.outer(theta, np.arange(1, N + 1))) / np.sin(theta)[:, None]   # U_{j-1}(s_i)
    a = np.zeros((n * N, n * N))
    for k, ck in enumerate(cracks.cracks):
        rows = slice(k * N, (k + 1) * N)
        dl, dr = from_left * ck.half_length, from_right * ck.half_length
        for m, shift in _shifted(cracks):
            cols = slice(m * N, (m + 1) * N)
            cm = cracks.cracks[m]
            if m == k and shift == 0.0:
                a[rows, cols] += own
            elif cm.left + shift > ck.centre:                  # to the right of crack k
                a[rows, cols] += _off_interval((cm.left + shift - ck.right) + dr, cm.half_length, True, N)
            else:
                a[rows, cols] += _off_interval((ck.left - (cm.right + shift)) + dl, cm.half_length, False, N)
    if cracks.period is not None:
        a += _remainder_block(cracks, N, s)
    return a


def _remainder_block(cracks: Collinear, terms: int, s: np.ndarray) -> np.ndarray:
    """``(1/pi) int_m (T_j/w) R(t - x) dt`` by ``terms + 24``-point Gauss-Chebyshev quadrature."""
    n, N = cracks.count, terms
    q = N + 24
    sq = np.cos((2.0 * np.arange(1, q + 1) - 1.0) * math.pi / (2.0 * q))
    tj = np.cos(np.outer(np.arccos(sq), np.arange(1, N + 1)))            # T_j(s_q)
    out = np.zeros((n * N, n * N))
    for k, ck in enumerate(cracks.cracks):
        x = ck.centre + ck.half_length * s
        for m, cm in enumerate(cracks.cracks):
            t = cm.centre + cm.half_length * sq
            r = periodic_remainder(t[None, :] - x[:, None], cracks.period)   # (points, nodes)
            out[k * N:(k + 1) * N, m * N:(m + 1) * N] = (cm.half_length / q) * (r @ tj)
    return out


class ChebyshevCracks:
    """The opening slopes of every crack (module docstring): ``coef[k, j - 1] = c_kj``."""

    method = "chebyshev"

    def __init__(self, cracks: Collinear, coef: np.ndarray, zeta1: float):
        self.cracks, self.coef, self.zeta1 = cracks, np.asarray(coef, float), zeta1
        self.resolution = self.coef.shape[1]
        self._j = np.arange(1, self.resolution + 1)

    def _local(self, k: int, x) -> np.ndarray:
        c = self.cracks.cracks[k]
        return (np.asarray(x, float) - c.centre) / c.half_length

    def slope(self, k: int, x) -> np.ndarray:
        """``phi`` on crack ``k`` at ``x`` (inside it)."""
        s = np.clip(self._local(k, x), -1.0, 1.0)
        theta = np.arccos(s)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.cos(np.multiply.outer(theta, self._j)) @ self.coef[k] / np.sin(theta)

    def opening(self, k: int, x) -> np.ndarray:
        """``u2 = int_left^x phi = -a_k sum_j c_kj sin(j theta)/j`` (0 outside the crack)."""
        s = self._local(k, x)
        theta = np.arccos(np.clip(s, -1.0, 1.0))
        u = -self.cracks.cracks[k].half_length * (np.sin(np.multiply.outer(theta, self._j)) / self._j) @ self.coef[k]
        return np.where(np.abs(s) <= 1.0, u, 0.0)

    def crack_volume(self, k: int) -> float:
        """``Delta V_k = 2 int u2 = -pi a_k^2 c_k1`` (both faces)."""
        return float(-math.pi * self.cracks.cracks[k].half_length ** 2 * self.coef[k, 0])

    def stress_intensity(self, k: int, side: int) -> float:
        """(Q4): the tip's K in units of ``E sqrt(L)``."""
        a = self.cracks.cracks[k].half_length
        ends = self.coef[k].sum() if side == 1 else (self.coef[k] * (-1.0) ** self._j).sum()
        return float((-1.0 if side == 1 else 1.0) * self.zeta1 * ends * math.sqrt(math.pi * a))


def solve(cracks: Collinear, terms: int, zeta1: float, pressures) -> tuple[ChebyshevCracks, FactoredSystem]:
    """(3.41) with ``gamma0 = 0`` at ``terms`` per crack; ``pressures[k]`` the uniform pressure on
    crack ``k``'s faces (the far field's ``sigma`` on every crack)."""
    n, N = cracks.count, terms
    system = equilibrated(zeta1 * assemble(cracks, N))
    rhs = -np.repeat(np.asarray(pressures, float), N)
    coef = solve_equilibrated(system, rhs).reshape(n, N)
    return ChebyshevCracks(cracks, coef, zeta1), system


class LoadedChebyshevCracks:
    """Cracks under a face load (docs/collinear_loads.md, (Q17)): on crack ``k`` the isolated crack's
    closed form under its own share of the load (:mod:`~quasistatic.methods.isolated_lefm`: the
    forces' logarithms, the pieces' kinks, exact) plus the :class:`ChebyshevCracks` correction
    ``psi``, which carries the neighbours' stresses on ``k``'s faces.  Those are smooth there, so the
    correction converges as the far field's solution does, however singular the load."""

    method = "chebyshev"

    def __init__(self, correction: ChebyshevCracks, shares: tuple, nu: float):
        self.correction, self.shares, self.nu = correction, tuple(shares), nu
        self.cracks, self.zeta1 = correction.cracks, correction.zeta1
        self.coef, self.resolution = correction.coef, correction.resolution

    def slope(self, k: int, x) -> np.ndarray:
        raise ValueError("the slope of several cracks under a face load is not built (a force makes it "
                         "1/(x - x_f)); the opening, K, G and the volume are")

    def opening(self, k: int, x) -> np.ndarray:
        """``u2`` of crack ``k``'s upper face at ``x`` (0 outside it; log-infinite at a force)."""
        c = self.cracks.cracks[k]
        s = (np.asarray(x, float) - c.centre) / c.half_length
        return isolated_lefm.opening(self.shares[k], c.half_length, s, self.nu) + self.correction.opening(k, x)

    def crack_volume(self, k: int) -> float:
        c = self.cracks.cracks[k]
        return isolated_lefm.volume(self.shares[k], c.half_length, self.nu) + self.correction.crack_volume(k)

    def force_openings(self, k: int) -> list[float]:
        """``u2`` at each force on crack ``k`` (its share's order), regularised (Q22)."""
        c, share = self.cracks.cracks[k], self.shares[k]
        regular = isolated_lefm.regular_force_openings(share, c.half_length, self.nu)
        at = np.array([c.centre + c.half_length * t for t, _ in share.forces])
        return list(np.asarray(regular) + (self.correction.opening(k, at) if at.size else 0.0))

    def stress_intensity(self, k: int, side: int) -> float:
        c = self.cracks.cracks[k]
        return (isolated_lefm.stress_intensity(self.shares[k], c.half_length, side)
                + self.correction.stress_intensity(k, side))

    def neighbours_stress(self, k: int, x) -> np.ndarray:
        """``sigma22`` at points ``x`` of crack ``k`` from every other crack's isolated solution
        (Q14): the traction the correction cancels."""
        ck = self.cracks.cracks[k]
        x = np.asarray(x, float)
        return _neighbours(self.cracks, self.shares, k, x - ck.left, ck.right - x)


def _neighbours(cracks: Collinear, shares: tuple, k: int, from_left: np.ndarray, from_right: np.ndarray) -> np.ndarray:
    """(Q14) summed over the cracks ``m != k`` and, for a row, every crack's images at ``+-W, +-2W``, at
    points of crack ``k`` given by their distances from its left and right tips (the ligament plus
    those, so that a near neighbour is exact)."""
    ck = cracks.cracks[k]
    out = np.zeros(np.shape(from_left))
    for m, shift in _shifted(cracks):
        cm = cracks.cracks[m]
        if (m == k and shift == 0.0) or shares[m].empty:
            continue
        if cm.left + shift > ck.centre:                      # to the right: beyond its left tip
            delta = ((cm.left + shift - ck.right) + from_right) / cm.half_length
            out += isolated_lefm.stress_beyond(shares[m], cm.half_length, delta, 0)
        else:
            delta = ((ck.left - (cm.right + shift)) + from_left) / cm.half_length
            out += isolated_lefm.stress_beyond(shares[m], cm.half_length, delta, 1)
    return out


#: the sine moments (Q23) of the remainder's slope on a crack, and the midpoint rule that takes them
REMAINDER_MOMENTS, REMAINDER_NODES = 48, 96


def _remainder_stress(cracks: Collinear, shares: tuple, x: np.ndarray, zeta1: float, nu: float) -> np.ndarray:
    """A row's remainder (Q3) of every crack's isolated part at the points ``x`` (Q23):
    ``zeta1/pi int R(t - x) phi dt = -(zeta1/pi) int R'(t - x) u2 dt`` (:func:`against_openings`)."""
    return -(zeta1 / math.pi) * against_openings(
        cracks, shares, lambda t: periodic_remainder_slope(t[None, :] - x[:, None], cracks.period), nu)


def against_openings(cracks: Collinear, shares: tuple, kernel, nu: float) -> np.ndarray:
    """``sum_m int_m q(t) u2_m(t) dt`` over the isolated parts' openings (Q15) for a kernel ``q`` smooth on
    the cracks, ``kernel(t)`` its values ``(points, nodes)`` at the nodes ``t`` of one crack (real or
    complex): by the sine series of ``G`` (``2 sum sin(n alpha) sin(n beta)/n``), ``int q u2 = 2 (1 - nu^2)
    sum_n (q_n/n) [a^2 Pi_n + a sum_f P_f sin(n beta_f)]``, ``q_n = (2/pi) int_0^pi q(c + a cos alpha)
    sin(n alpha) sin(alpha) d alpha`` (the midpoint rule, spectrally exact for a smooth ``q``) and ``Pi_n``
    the load's exact moments (Q23): no force's logarithm is integrated."""
    n = np.arange(1, REMAINDER_MOMENTS + 1)
    alpha = (np.arange(REMAINDER_NODES) + 0.5) * math.pi / REMAINDER_NODES
    basis = np.sin(np.outer(alpha, n)) * np.sin(alpha)[:, None] * (2.0 / REMAINDER_NODES)   # (nodes, n)
    out = 0.0
    for m, cm in enumerate(cracks.cracks):
        share = shares[m]
        if share.empty:
            continue
        t = cm.centre + cm.half_length * np.cos(alpha)
        q = kernel(t) @ basis                                                                  # (points, n)
        moments = cm.half_length**2 * isolated_lefm.sine_moments(share, n)
        for t_f, p in share.forces:
            moments = moments + cm.half_length * p * np.sin(n * math.acos(t_f))
        out = out + 2.0 * (1.0 - nu * nu) * (q @ (moments / n))
    return out


def solve_loaded(cracks: Collinear, terms: int, zeta1: float, load: LineLoad,
                 nu: float) -> tuple[LoadedChebyshevCracks, FactoredSystem]:
    """(Q17) at ``terms`` per crack: the isolated shares of ``load`` and the correction, whose right
    side is minus the neighbours' stresses at the collocation points; for a row (the cell's load
    repeats with it) also the images' and the remainder's (Q23)."""
    n, N = cracks.count, terms
    shares = tuple(load.on(c) for c in cracks.cracks)
    s, from_left, from_right = points(N)
    rhs = np.concatenate([-_neighbours(cracks, shares, k, from_left * c.half_length, from_right * c.half_length)
                          for k, c in enumerate(cracks.cracks)])
    if cracks.period is not None:
        x = np.concatenate([c.centre + c.half_length * s for c in cracks.cracks])
        rhs -= _remainder_stress(cracks, shares, x, zeta1, nu)
    system = equilibrated(zeta1 * assemble(cracks, N))
    coef = solve_equilibrated(system, rhs).reshape(n, N)
    return LoadedChebyshevCracks(ChebyshevCracks(cracks, coef, zeta1), shares, nu), system
