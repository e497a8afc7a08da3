"""The Steigmann-Ogden series under a face load fixed in the body (docs/loads_steigmann.md (O1)-(O7)).

A face pressure ``q(x)`` (or point forces) enters (S4) where ``sigma`` does.  Collocating it
directly fails at a point force (a delta has no values) and converges slowly at a pressure jump.
Split instead ``phi = phi_s + phi_r`` (O2): ``phi_s`` solves the local part of (S4),
``chi phi_s''' - gamma0 phi_s' = q``, in closed form, as a sum of sources ``A f_m(x - c)`` at
``+-c`` (``m = 2`` at a force, ``3`` at a pressure jump, ``4`` at a kink of a tabulated profile)
less ``phi_s(1) x`` so that ``phi_s(+-1) = 0`` (S3).  ``q`` cancels from both equations and the
series :mod:`quasistatic.methods.steigmann_series` solves for ``phi_r`` with the right sides (O3)::

    normal      E - zeta1 H[phi_s]
    tangential  (1 + nu)(1 - 2 nu) E

with ``E`` a smooth leftover and ``H[phi_s]`` in closed form (O4): the rough part of the right
side is ``H[phi_s]``'s ``(x - c)^2 ln|x - c|`` at a force, three orders smoother than ``q``.
Without bending (Gurtin-Murdoch, (O7)) ``gamma0 phi_s' = -q`` is solved exactly instead, and the
series converges like ``K^-2`` at a pressure step, as under the far field; a point force then makes
``phi_s`` a step, whose Hilbert transform is log-singular inside the crack, and is refused.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..models.steigmann_ogden import SurfaceParameters
from ..numerics.linalg import FactoredSystem
from . import steigmann_series as series

NEEDS_BENDING = ("model 'steigmann-ogden' under wedge forces needs surface.bending > 0: without bending "
                 "(Gurtin-Murdoch) the faces' slope jumps at a force, whose Hilbert transform is log-singular "
                 "on the crack, which the series does not resolve (docs/loads_steigmann.md (O7)); for C_s = 0 "
                 "use model 'constant'")
#: ``k = sqrt(gamma0 / chi)`` up to which the family is the truncated series (O2b), beyond it the
#: decaying exponentials (O2a): each is free of cancellation on its side
K_SWITCH = 1.0
#: terms ``k^(2n) h_(m+2n)``, ``n <= N``, of the series family (O2b): for ``k <= 1`` its leftover
#: ``k^(2N+2) h_(m+2N-1)`` is below ``2^(m+2N-1) / (2 (m+2N-1)!)``, 1e-11 of the load for ``N = 9``
SERIES_TERMS = 9
#: ``|z|`` from which ``e^-z Ei(z)`` is its asymptotic series (``expi`` overflows near 700)
ASYMPTOTIC = 40.0
EULER = 0.5772156649015329
#: the largest float below 1: the tips' values are the limits from the faces
INSIDE = float(np.nextafter(1.0, 0.0))


@dataclass(frozen=True)
class Particular:
    """``phi_s = sum_j A_j f_(m_j)(x - c_j) - lin x`` on ``|x| <= 1`` (O2).  The sources sit at ``+-c``,
    odd in ``x`` together; ``f_m''' - k^2 f_m' = h_(m-3)`` up to a smooth leftover (O3), with
    ``h_j(s) = sign(s) s^j / (2 j!)`` the two-sided ramps (``h_(-1) = delta``, ``f_m' = f_(m-1)``)."""

    c: np.ndarray
    m: np.ndarray
    amp: np.ndarray
    k: float
    chi: float
    gamma0: float
    lin: float = 0.0

    @classmethod
    def of(cls, load, factor: float, gamma0: float, chi: float) -> Particular:
        """The particular part of ``chi phi_s''' - gamma0 phi_s' = factor q`` for the scaled ``load``
        (O2): a force ``P`` per face at ``+-t`` is ``P (f_2(x - t) + f_2(x + t)) / chi`` (all of it at
        the centre: ``P f_2(x) / chi``); a linear piece ``p_lo -> p_hi`` (slope ``beta``) on
        ``lo < |x| < hi`` integrates ``f_2`` by parts into ``f_3`` and ``f_4`` at ``+-lo``, ``+-hi``."""
        src: dict[tuple[float, int], float] = {}

        def add(c, m, a):
            src[(c + 0.0, m)] = src.get((c + 0.0, m), 0.0) + a
        forces = load.point_forces(1.0)
        for t, force in forces:
            add(t, 2, force)
            if t > 0.0:
                add(-t, 2, force)
        if not forces:
            for lo, hi, p_lo, p_hi in load.pieces(1.0):
                if hi <= lo:
                    continue
                beta = (p_hi - p_lo) / (hi - lo)
                for c, m, a in ((lo, 3, p_lo), (hi, 3, -p_hi), (lo, 4, beta), (hi, 4, -beta),
                                (-hi, 3, p_hi), (-lo, 3, -p_lo), (-hi, 4, -beta), (-lo, 4, beta)):
                    add(c, m, a)
        keys = [key for key, a in src.items() if a != 0.0]
        c = np.array([key[0] for key in keys], float)
        m = np.array([key[1] for key in keys], int)
        if chi == 0.0:
            # (O7): gamma0 phi_s' = -q exactly, phi_s = -(factor/gamma0) sum A h_(m-2); phi(1) is free
            if forces:
                raise ValueError(NEEDS_BENDING)
            return cls(c, m, np.array([src[key] for key in keys], float) * factor, math.inf, 0.0, gamma0)
        amp = np.array([src[key] for key in keys], float) * factor / chi
        bare = cls(c, m, amp, math.sqrt(gamma0 / chi), chi, gamma0)
        return cls(c, m, amp, bare.k, chi, gamma0, float(bare.sum_at(np.array(1.0), 0)))

    @property
    def tension_only(self) -> bool:
        """No bending (Gurtin-Murdoch, (O7)): the family is ``f_m = -h_(m-2) / gamma0``."""
        return self.chi == 0.0

    @property
    def exponential(self) -> bool:
        return self.k > K_SWITCH and not self.tension_only

    def family(self, s: np.ndarray, m: np.ndarray) -> np.ndarray:
        """``f_m(s)`` off the sources, elementwise, ``m >= -1``.  (O2a), ``k > 1``:
        ``(-1)^m sign(s)^(m+1) R_m(k|s|) / (2 k^m)`` with ``R_m(z) = e^-z - sum_(j<m) (-z)^j / j!``, and
        ``f_(-1) = -(k/2) e^(-k|s|)``.  (O2b), ``k <= 1``: ``sum_(n<=N) k^(2n) h_(m+2n)(s)``."""
        k = self.k
        if self.tension_only:
            return -_ramp(s, m - 2) / self.gamma0
        if not self.exponential:
            out = np.zeros(np.broadcast_shapes(s.shape, m.shape))
            for n in range(SERIES_TERMS + 1):
                out = out + k ** (2 * n) * _ramp(s, m + 2 * n)
            return out
        z = k * np.abs(s)
        mm = np.maximum(m, 0)
        sgn = np.where(mm % 2 == 0, np.sign(s), 1.0)
        body = (-1.0) ** mm * sgn * _remainder(z, mm) / (2.0 * k**mm)
        return np.where(m >= 0, body, -0.5 * k * np.exp(-z))

    def sum_at(self, x: np.ndarray, shift: int) -> np.ndarray:
        """``sum_j A_j f_(m_j + shift)(x - c_j)``."""
        x = np.asarray(x, float)
        return self.family(x[..., None] - self.c, self.m + shift) @ self.amp

    def derivative(self, x, order: int = 0) -> np.ndarray:
        """``phi_s^(order)(x)`` for ``|x| <= 1``, off the sources (``order <= 3``); at the tips the limit
        from inside (a pressure that reaches the tip has a source there, where the third derivative
        jumps)."""
        x = np.clip(np.asarray(x, float), -INSIDE, INSIDE)
        linear = {0: self.lin * x, 1: self.lin * np.ones_like(x)}.get(order, np.zeros_like(x))
        return self.sum_at(x, -order) - linear

    def opening(self, x) -> np.ndarray:
        """``u2_s(x) = int_1^x phi_s`` (even, 0 at the tips)."""
        ax = np.minimum(np.abs(np.asarray(x, float)), 1.0)
        return self.sum_at(ax, 1) - float(self.sum_at(np.array(1.0), 1)) - 0.5 * self.lin * (ax * ax - 1.0)

    @property
    def volume(self) -> float:
        """``Delta V_s = -2 int_{-1}^{1} x phi_s dx``, by parts: ``[x f_(m+1) - f_(m+2)]_(-1)^1``."""
        ends = np.array([1.0, -1.0])
        prim = ends * self.sum_at(ends, 1) - self.sum_at(ends, 2)
        return float(-2.0 * ((prim[0] - prim[1]) - 2.0 * self.lin / 3.0))

    def leftover(self, x) -> np.ndarray:
        """``E = chi phi_s''' - gamma0 phi_s' - factor q`` (O3), smooth: ``-sqrt(chi gamma0) sum A (x - c)^(m-2)
        / (2 (m-2)!)`` for the exponentials, ``-chi k^(2N+2) sum A h_(m+2N-1)(x - c)`` for the series,
        and ``gamma0 lin`` from the linear part."""
        x = np.asarray(x, float)
        if self.tension_only:
            return np.zeros(x.shape)                      # q is reproduced exactly (O7)
        s = x[..., None] - self.c
        if self.exponential:
            terms = s ** (self.m - 2) / (2.0 * _factorial(self.m - 2))
            scale = -self.chi * self.k
        else:
            terms = _ramp(s, self.m + 2 * SERIES_TERMS - 1)
            scale = -self.chi * self.k ** (2 * SERIES_TERMS + 2)
        return scale * (terms @ self.amp) + self.gamma0 * self.lin

    def hilbert(self, x) -> np.ndarray:
        """``H[phi_s](x) = (1/pi) PV int_{-1}^{1} phi_s(t) / (t - x) dt`` on the faces and beyond, off
        ``x = +-1`` (O4): the polynomial parts by ``J_j``, the exponentials by ``e^-z Ei(z)``, and
        ``H[t] = (2 + x ln|(1 - x)/(1 + x)|) / pi``."""
        x = np.asarray(x, float)
        y = x[..., None] - self.c
        right, left = 1.0 - self.c, -1.0 - self.c
        k = self.k
        if self.tension_only:
            j = self.m - 2
            total = -(_j(y, right, j) + _j(y, left, j)) / (2.0 * _factorial(j) * self.gamma0)
        elif not self.exponential:
            total = np.zeros(y.shape)
            for n in range(SERIES_TERMS + 1):
                j = self.m + 2 * n
                total = total + k ** (2 * n) * (_j(y, right, j) + _j(y, left, j)) / (2.0 * _factorial(j))
        else:
            xx = x[..., None]
            # int_c^1 e^(-k(t-c)) / (t-x) dt and int_(-1)^c e^(-k(c-t)) / (t-x) dt
            after = np.exp(-k * right) * _s(-k * (1.0 - xx), k) - _s(k * y, k)
            before = _s(-k * y, k) - np.exp(k * left) * _s(-k * (1.0 + xx), k)
            total = np.where(self.m % 2 == 0, after - before, after + before)
            for j in range(int(self.m.max()) if self.m.size else 0):
                odd = (self.m + 1 + j) % 2 == 1          # sign(s) s^j; else the polynomial s^j
                part = np.where(odd, _j(y, right, j) + _j(y, left, j), _j(y, right, j) - _j(y, left, j))
                total = total - np.where(j < self.m, (-k) ** j / math.factorial(j) * part, 0.0)
            total = total * (-1.0) ** self.m / (2.0 * k**self.m)
        with np.errstate(divide="ignore", invalid="ignore"):
            log = np.where(np.abs(x) == 1.0, 0.0, x * np.log(np.abs((1.0 - x) / (1.0 + x))))
        return (total @ self.amp - self.lin * (2.0 + log)) / np.pi


def _factorial(k) -> np.ndarray:
    return np.array([math.factorial(int(v)) for v in np.ravel(k)], float).reshape(np.shape(k))


def _ramp(s: np.ndarray, j: np.ndarray) -> np.ndarray:
    """``h_j(s) = sign(s) s^j / (2 j!)``, 0 for ``j < 0`` (off the source)."""
    jj = np.maximum(j, 0)
    return np.where(j >= 0, np.sign(s) * s**jj / (2.0 * _factorial(jj)), 0.0)


def _remainder(z: np.ndarray, m: np.ndarray) -> np.ndarray:
    """``R_m(z) = e^-z - sum_(j<m) (-z)^j / j! = sum_(j>=m) (-z)^j / j!`` for ``z >= 0``: by its series
    below 3 (no cancellation of the leading terms), directly above."""
    z, m = np.broadcast_arrays(np.asarray(z, float), np.asarray(m, int))
    tail = np.zeros(z.shape)
    term = (-z) ** m / _factorial(m)
    for i in range(40):
        tail = tail + term
        term = term * (-z) / (m + i + 1)
    direct = np.exp(-z)
    for j in range(int(m.max()) if m.size else 0):
        direct = direct - np.where(j < m, (-z) ** j / math.factorial(j), 0.0)
    return np.where(z < 3.0, tail, direct)


def _s(z: np.ndarray, k: float) -> np.ndarray:
    """``e^-z Ei(z)`` (PV for ``z > 0``), asymptotic beyond :data:`ASYMPTOTIC`; at ``z = 0`` its
    finite part ``gamma + ln k`` (the ``ln`` of the zero distance dropped, as in :func:`_j`)."""
    from scipy.special import expi
    z = np.asarray(z, float)
    small = np.abs(z) < ASYMPTOTIC
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        direct = np.exp(-np.where(small, z, 0.0)) * expi(np.where(small, z, 1.0))
        zz = np.where(small, ASYMPTOTIC, z)
        asym, term = np.zeros(z.shape), 1.0 / zz
        for n in range(1, 30):
            asym = asym + term
            term = term * n / zz
    return np.where(z == 0.0, EULER + math.log(k), np.where(small, direct, asym))


def _j(y: np.ndarray, big_l: np.ndarray, k) -> np.ndarray:
    """``J_k(y, L) = PV int_0^L u^k / (u - y) du = sum_{j<k} y^(k-1-j) L^(j+1) / (j+1) + y^k ln|(L - y)/y|``,
    the ``ln`` of a zero distance (``y = 0`` or ``y = L``) dropped: at a source or a tip, where the
    logarithms of all terms cancel (``phi_s`` is continuous, and 0 at the tips)."""
    k = np.broadcast_to(np.asarray(k, int), np.broadcast_shapes(np.shape(y), np.shape(k)))
    out = np.zeros(np.broadcast_shapes(y.shape, np.shape(big_l), k.shape))
    for j in range(int(k.max()) if k.size else 0):
        out = out + np.where(j < k, y ** np.maximum(k - 1 - j, 0) * big_l ** (j + 1) / (j + 1), 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        log_far = np.where(big_l - y == 0.0, 0.0, np.log(np.abs(big_l - y)))
        log_near = np.where(y == 0.0, 0.0, np.log(np.abs(y)))
    return out + y ** np.maximum(k, 0) * (log_far - log_near)


class SteigmannOgdenLoadSeries(series.SteigmannOgdenSeries):
    """``phi = phi_s + phi_r`` (O2) with the face strain of the series; the interface of
    :class:`~quasistatic.methods.steigmann_series.SteigmannOgdenSeries`, with no far field."""

    def __init__(self, regular: series.SteigmannOgdenSeries, particular: Particular, load):
        super().__init__(regular.a, regular.d, regular.params, regular.resolution)
        self.regular = regular
        self.particular = particular
        self.load = load

    def _part(self, x, order: int) -> np.ndarray:
        return self.particular.derivative(np.clip(np.asarray(x, float), -1.0, 1.0), order)

    def slope(self, x) -> np.ndarray:
        return super().slope(x) + self._part(x, 0)

    def curvature(self, x) -> np.ndarray:
        return super().curvature(x) + self._part(x, 1)

    def second(self, x) -> np.ndarray:
        """``phi''``; it jumps at a point force by ``P / chi`` (O1)."""
        from numpy.polynomial import chebyshev as cheb
        return cheb.chebval(np.asarray(x, float), cheb.chebder(self.a, 2)) + self._part(x, 2)

    def third(self, x) -> np.ndarray:
        return super().third(x) + self._part(x, 3)

    def opening(self, x) -> np.ndarray:
        x = np.asarray(x, float)
        return super().opening(x) + np.where(np.abs(x) <= 1.0, self.particular.opening(x), 0.0)

    def pressure(self, x) -> np.ndarray:
        """``sigma q(x)`` on the faces, point forces not included."""
        if self.load.point_forces(1.0):
            return np.zeros(np.shape(x))
        return self.params.sigma * self.load.pressure(1.0, np.asarray(x, float))

    def normal_traction(self, x) -> np.ndarray:
        """``sigma22 = -sigma q - gamma0 u2,11 + chi u2,1111`` on the faces (O1)."""
        return super().normal_traction(x) - self.pressure(x)

    def face_strain(self, x) -> np.ndarray:
        """``w = u1,1`` on the faces: the series' with ``C_s > 0``; else (S5) with ``H[sigma12] = 0``,
        ``(1 + nu)(1 - 2 nu) sigma22`` (no far field)."""
        if self.params.stretching:
            return super().face_strain(x)
        return self.params.m1 * self.normal_traction(x)

    def stress_ahead(self, x) -> np.ndarray:
        """``sigma22(x, 0)``, ``|x| > 1``: ``zeta1 H[phi] + zeta2 H[sigma12]`` (3.34), no far field."""
        x = np.abs(np.atleast_1d(np.asarray(x, float)))
        regular = self.regular.stress_ahead(x) - self.params.sigma          # its own slope, not phi_s's
        return regular + self.params.zeta1 * self.particular.hilbert(x)

    @property
    def tip_slope(self) -> float:
        return float(self.slope(np.array(1.0)))

    @property
    def tip_curvature(self) -> float:
        return float(self.curvature(np.array(1.0)))

    @property
    def crack_volume(self) -> float:
        return super().crack_volume + self.particular.volume

    @property
    def load_work(self) -> float:
        """The work of the load per unit factor on both faces (docs/loads.md (L14)): ``4 P u2(b)`` per
        force pair (``2 P u2(0)`` at the centre; ``u2`` is finite there with bending, (O1)), or
        ``4 int_0^1 p u2`` by Gauss-Legendre on each linear piece (``u2`` is smooth on each: the
        sources sit at the pieces' ends)."""
        forces = self.load.point_forces(1.0)
        if forces:
            return float(sum((4.0 if b > 0.0 else 2.0) * force * float(self.opening(np.array(b)))
                             for b, force in forces))
        g, w = np.polynomial.legendre.leggauss(max(self.resolution + 8, 32))
        total = 0.0
        for lo, hi, p_lo, p_hi in self.load.pieces(1.0):
            if hi <= lo:
                continue
            t = 0.5 * (lo + hi) + 0.5 * (hi - lo) * g
            p = p_lo + (p_hi - p_lo) * (t - lo) / (hi - lo)
            total += 0.5 * (hi - lo) * float(np.sum(w * p * self.opening(t)))
        return 4.0 * total


def _residual_rhs(params: SurfaceParameters, part: Particular):
    """The right sides (O3) as functions of ``x`` on the faces: ``E - zeta1 H[phi_s]`` and
    ``(1 + nu)(1 - 2 nu) E``."""
    def normal(x):
        return part.leftover(x) - params.zeta1 * part.hilbert(x)

    def tangential(x):
        return params.m1 * part.leftover(x)
    return normal, tangential


def solve_series_under_load(params: SurfaceParameters, terms: int, load,
                            method: str = "spectral") -> tuple[SteigmannOgdenLoadSeries, FactoredSystem, np.ndarray]:
    """One resolution under the scaled ``load`` with factor ``params.sigma``: ``(series, factored
    system, raw solution of the regular part)``; the system is the far field's (S4)-(S5)."""
    part = Particular.of(load, params.sigma, params.gamma0, params.bending)
    a0, ag, ac, ab, basis = series.assemble_parts(params, terms, method)
    p = params
    system = FactoredSystem(a0 + p.gamma0 * ag + p.stretching * ac + p.bending * ab)
    raw = system.solve(series.rhs_of(params, terms, *_residual_rhs(params, part), method=method))
    rep = SteigmannOgdenLoadSeries(series.series_of(params, terms, basis, raw), part, load)
    rep.method = method
    rep.raw = raw
    return rep, system, raw


#: the largest number of terms a tol loop takes under a face load (the far field's cap is 256)
LOAD_CAP = 512
#: algebraic order of the tip quantities under a face load, measured (docs/loads_steigmann.md): ``K^-3``
#: at a force, ``K^-3.5`` to ``K^-4`` at a pressure step; ``tau0`` and so ``F`` converge like ``K^-2``
#: with ``C_s > 0`` as under the far field, a small part of ``G`` (0.2-0.6 %)
ORDER = 3
#: ... and of the face-side tip stress, which carries the third derivative at the tip: ``K^-2``, measured
TIP_STRESS_ORDER = 2


def tip_values(params: SurfaceParameters, rep: SteigmannOgdenLoadSeries) -> dict:
    """The tip quantities under a face load (O5): ``G = F + S`` (S11) per tip, the bulk flux ``F`` of
    the ``r^-1/2`` shear and the faces' ``S = chi phi'(1)^2`` (``phi(1) = 0``), and the work of the
    load ``W = sigma W_unit`` (docs/loads.md (L14))."""
    from ..models.curvature import curvature_tip_flux
    flux = curvature_tip_flux(params.nu, rep.shear_coefficient)
    if params.bending:
        kappa, stress = rep.tip_curvature, float(rep.normal_traction(np.array(1.0)))
        surface = params.bending * kappa**2
    else:
        # (O7): phi(1) != 0 makes phi' log-singular at the tip, as in the constant model; S = gamma0 phi(1)^2
        kappa = 0.0 if rep.tip_slope == 0.0 else math.copysign(math.inf, -rep.tip_slope)
        stress = -params.gamma0 * kappa if kappa else 0.0
        surface = params.gamma0 * rep.tip_slope**2
    return {"tip_slope": rep.tip_slope, "tip_curvature": kappa, "crack_volume": rep.crack_volume,
            "tip_stress": stress,
            "energy_release_rate": flux + surface, "tip_energy_flux": flux, "surface_flux": surface,
            "shear_coefficient": rep.shear_coefficient, "load_work": params.sigma * rep.load_work}
