"""Face loads of a mode-I crack ``|x| < a`` on ``y = 0``: the spatial pattern a load factor multiplies.

Chapter III poses the problem with a uniform far field ``sigma``; the equations are linear in the
face tractions, and the far field poses the same problem as a uniform face pressure ``sigma``
(superposition: subtract the uncracked body's ``sigma22 = sigma``).  So an even face pressure
``p(x)`` enters where the dissertation puts ``sigma``, in (6.2) for LEFM (docs/loads.md).

Every pattern is fixed in the body (the reference configuration): a wedge force stays at ``b`` and
a pressure patch at ``|x| < c`` as the tips advance, so in the scaled problem (2.7), on
``x* = x / a``, they move toward the centre.  The load factor ``F`` multiplies the pattern:

* :class:`Remote`: the far field ``sigma = F`` (today's load);
* :class:`Wedge`: a force ``F`` per unit thickness on each face, ``F/2`` at ``x = +b`` and at
  ``x = -b`` (all of it at the centre for ``b = 0``), opening the crack;
* :class:`Patch`: a pressure ``F`` on ``|x| < c``;
* :class:`Profile`: ``F p(|x|)``, ``p`` piecewise linear in a table ``(x_i, p_i)`` with
  ``x_0 = 0``, zero beyond the last point: a residual stress ``sigma22_res(x, 0)`` of the uncracked
  body, with the sign that opens.

What each gives in closed form for LEFM (plane strain, ``E' = E / (1 - nu^2)``), per unit factor:
the intensity ``k1 = K / (F sqrt(a))`` (:meth:`FaceLoad.k1`) and the opening of a face
(:meth:`FaceLoad.opening`).  Derivations and tests: docs/loads.md, (L1)-(L9).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import integrate

#: Gauss-Legendre points per piece of the integrals in theta (:meth:`FaceLoad._theta_integral`)
GAUSS_POINTS = 24
#: relative accuracy asked of the quadrature of the opening (L6) (QUADPACK, with its estimate)
OPENING_RTOL = 1e-10
OPENING_ATOL = 1e-13


def _along(t, lo: float, hi: float, p_lo: float, p_hi: float):
    """The linear piece from ``(lo, p_lo)`` to ``(hi, p_hi)`` at ``t`` (kept between its end values)."""
    if hi <= lo:
        return p_lo + 0.0 * np.asarray(t, dtype=float)
    s = np.clip((np.asarray(t, dtype=float) - lo) / (hi - lo), 0.0, 1.0)
    return p_lo + (p_hi - p_lo) * s


def _at(t: float, lo: float, hi: float, p_lo: float, p_hi: float) -> float:
    """:func:`_along` at one point, in plain floats (the integrands QUADPACK calls point by point)."""
    if hi <= lo:
        return p_lo
    s = (t - lo) / (hi - lo)
    return p_lo + (p_hi - p_lo) * (0.0 if s < 0.0 else (min(s, 1.0)))


def _linear_log_integral(p_lo: float, p_hi: float, lo: float, hi: float, c: float) -> float:
    """``int_lo^hi p(t) log|t - c| dt`` for the linear piece ``p`` and ``lo <= c <= hi``, exactly
    (L9): with ``u = t - c``, ``p = A + beta u`` (``A = p(c)``, ``|beta u| <= |p_hi - p_lo|``), the
    antiderivative is ``A (u log|u| - u) + beta (u^2 log|u| / 2 - u^2 / 4)``."""
    beta = (p_hi - p_lo) / (hi - lo)
    big_a = _at(c, lo, hi, p_lo, p_hi)

    def anti(u: float) -> float:
        ulog = u * math.log(abs(u)) if u != 0.0 else 0.0
        return big_a * (ulog - u) + beta * (0.5 * u * ulog - 0.25 * u * u)
    return anti(hi - c) - anti(lo - c)


@dataclass(frozen=True)
class FaceLoad:
    """A load pattern; subclasses give :meth:`k1` and :meth:`pressure` (scaled)."""

    kind = ""
    #: the unit of the load factor, in scene terms: a stress, or a force per unit thickness
    factor_unit = "stress"

    def k1(self, a: float) -> float:
        """``K / (F sqrt(a))`` at half-length ``a`` (LEFM, (L1)-(L4)); scene units."""
        raise NotImplementedError

    def pieces(self, a: float) -> list[tuple[float, float, float, float]]:
        """The scaled pressure per unit factor on ``0 <= t <= 1`` as linear pieces
        ``(t_lo, t_hi, p_lo, p_hi)``: ``p(a t)`` runs linearly from ``p_lo`` to ``p_hi`` on each
        (end values, not slope and intercept: a steep ramp then loses no digits)."""
        raise NotImplementedError

    def point_forces(self, a: float) -> tuple[tuple[float, float], ...]:
        """The point forces per unit factor as ``(t, P)``: ``P`` per face at ``x = +-a t`` (at
        ``t = 0``, all of it at the centre), in units of ``F / a`` (scaled (2.7)); none here."""
        return ()

    def scaled(self, a: float) -> tuple[FaceLoad, float]:
        """The pattern on the scaled crack (``a = 1``: positions over ``a``) and the scaled load per
        unit factor: ``sigma* = scale F / E`` (``scale = 1`` for a pressure, ``1/a`` for a force)."""
        raise NotImplementedError

    def pressure(self, a: float, t: np.ndarray) -> np.ndarray:
        """The face pressure per unit factor at ``x = a t`` (from :meth:`pieces`)."""
        t = np.abs(np.asarray(t, dtype=float))
        out = np.zeros(t.shape)
        for lo, hi, p_lo, p_hi in self.pieces(a):
            inside = (t >= lo) & (t <= hi)
            out[inside] = _along(t[inside], lo, hi, p_lo, p_hi)
        return out

    def _theta_integral(self, a: float, weight) -> float:
        """``int_0^1 p(a t) weight(t) dt / sqrt(1 - t^2)`` piece by piece, in ``t = sin(theta)``
        (which removes the tip's square root) by Gauss-Legendre: ``p`` is smooth in ``theta`` on each
        piece, so :data:`GAUSS_POINTS` points give it to rounding."""
        g, w = np.polynomial.legendre.leggauss(GAUSS_POINTS)
        total = 0.0
        for lo, hi, p_lo, p_hi in self.pieces(a):
            th0, th1 = math.asin(lo), math.asin(min(hi, 1.0))
            th = 0.5 * (th0 + th1) + 0.5 * (th1 - th0) * g
            t = np.sin(th)
            total += 0.5 * (th1 - th0) * float(np.sum(w * _along(t, lo, hi, p_lo, p_hi) * weight(t)))
        return total

    def opening(self, a: float, x: np.ndarray, nu: float) -> np.ndarray:
        """LEFM opening of one face per unit ``F / E``, over ``a``, at ``x* = x`` (L6):
        ``u2 / a = (2 (1 - nu^2) / pi) int_{-1}^{1} p(a t) arccosh((1 - x t)/|x - t|) dt``.
        The kernel is ``R(x, t) - log|x - t|`` with ``R = log(1 - x t + sqrt((1 - x^2)(1 - t^2)))``
        smooth (L8): the logarithm is integrated exactly on each linear piece, ``R`` by QUADPACK."""
        x = np.asarray(x, dtype=float)
        out = np.zeros(x.shape)
        for i, xi in np.ndenumerate(x):
            if abs(xi) < 1.0:
                out[i] = self._opening_at(a, abs(float(xi)))
        return 2.0 * (1.0 - nu * nu) / math.pi * out

    def _opening_at(self, a: float, x: float) -> float:
        total = 0.0
        for lo, hi, p_lo, p_hi in self.pieces(a):
            if hi <= lo:
                continue

            def smooth(t, lo=lo, hi=hi, p_lo=p_lo, p_hi=p_hi):
                root = math.sqrt(max((1.0 - x * x) * (1.0 - t * t), 0.0))
                return _at(t, lo, hi, p_lo, p_hi) * (math.log(1.0 - x * t + root) + math.log(1.0 + x * t + root))
            total += integrate.quad(smooth, lo, hi, epsrel=OPENING_RTOL, epsabs=OPENING_ATOL, limit=200)[0]
            for c in (x, -x):
                if lo <= c <= hi:
                    total -= _linear_log_integral(p_lo, p_hi, lo, hi, c)
                else:
                    total -= integrate.quad(lambda t, c=c, lo=lo, hi=hi, p_lo=p_lo, p_hi=p_hi:
                                            _at(t, lo, hi, p_lo, p_hi) * math.log(abs(t - c)),
                                            lo, hi, epsrel=OPENING_RTOL, epsabs=OPENING_ATOL, limit=200)[0]
        return total

    def volume(self, a: float, nu: float) -> float:
        """The crack volume (both faces) per unit ``F / E``, over ``a^2``, by Betti's theorem against
        the far-field solution (L10): ``int_{-1}^{1} p(a t) 4 (1 - nu^2) sqrt(1 - t^2) dt``."""
        return 8.0 * (1.0 - nu * nu) * self._theta_integral(a, lambda t: 1.0 - t * t)

    def face_u1(self, a: float, x: np.ndarray, nu: float) -> np.ndarray:
        """``u1`` of the faces per unit ``F / E``, over ``a`` (L11): on the faces
        ``sigma11 = sigma22 = -p``, so ``u1,1 = -(1 + nu)(1 - 2 nu) p`` (plane strain), integrated
        from the centre (the body at infinity unstressed)."""
        x = np.asarray(x, dtype=float)
        return -(1.0 + nu) * (1.0 - 2.0 * nu) * np.sign(x) * self.pressure_integral(a, x)

    def pressure_integral(self, a: float, x: np.ndarray) -> np.ndarray:
        """``int_0^{|x|} p(a t) dt`` per unit factor (``|x|`` clipped to the crack), exact: the
        trapezoid of each linear piece."""
        t = np.clip(np.abs(np.asarray(x, dtype=float)), 0.0, 1.0)
        integral = np.zeros(t.shape)
        for lo, hi, p_lo, p_hi in self.pieces(a):
            top = np.clip(t, lo, hi)
            integral += 0.5 * (p_lo + _along(top, lo, hi, p_lo, p_hi)) * (top - lo)
        return integral

    def stress_ahead(self, a: float, x: np.ndarray) -> np.ndarray:
        """``sigma22(x, 0)`` ahead of the tip (``x > 1``, scaled) per unit factor (L12):
        ``(2 x / (pi sqrt(x^2 - 1))) int_0^1 p(a t) sqrt(1 - t^2) / (x^2 - t^2) dt`` (smooth)."""
        out = np.empty(np.shape(x))
        for i, xi in np.ndenumerate(np.asarray(x, dtype=float)):
            total = 0.0
            for lo, hi, p_lo, p_hi in self.pieces(a):
                total += integrate.quad(lambda t, lo=lo, hi=hi, p_lo=p_lo, p_hi=p_hi, xi=xi:
                                        _at(t, lo, hi, p_lo, p_hi) * math.sqrt(max(1.0 - t * t, 0.0))
                                        / (xi * xi - t * t), lo, hi, epsrel=OPENING_RTOL, epsabs=OPENING_ATOL,
                                        limit=200)[0]
            out[i] = 2.0 * xi / (math.pi * math.sqrt(xi * xi - 1.0)) * total
        return out

    def work(self, a: float, nu: float) -> float:
        """LEFM: the work of the load on both faces per unit ``F^2 / E``, over ``a^2`` (L14):
        ``W / a^2 = 4 int_0^1 p(a t) u2*(t) dt`` with the opening ``u2*`` of (L6), the work
        conjugate of the load factor (``W = F D``, ``D`` the load's conjugate displacement).  The
        inner integral is :meth:`opening` (QUADPACK), the outer one QUADPACK on each piece, whose
        ends carry the opening's ``(x - c) log|x - c|`` and the tip's square root."""
        total = 0.0
        for lo, hi, p_lo, p_hi in self.pieces(a):
            if hi > lo:
                total += integrate.quad(lambda t, lo=lo, hi=hi, p_lo=p_lo, p_hi=p_hi:
                                        _at(t, lo, hi, p_lo, p_hi) * self._opening_at(a, t), lo, hi,
                                        epsrel=OPENING_RTOL, epsabs=OPENING_ATOL, limit=200)[0]
        return 8.0 * (1.0 - nu * nu) / math.pi * total

    def body_breakpoints(self) -> tuple[float, ...]:
        """The positions ``x > 0`` in the body where the load is not smooth (a force, the end of a
        patch, a node of a table): the scaled problem sees them move as the tips advance."""
        return ()

    def describe(self) -> str:
        return self.kind

    def check(self, a0: float) -> None:
        """Refuse (ValueError) a pattern that does not load the initial crack ``|x| < a0``."""


@dataclass(frozen=True)
class Remote(FaceLoad):
    """The uniform far field ``sigma = F`` (Chapter III): the pressure ``F`` on the whole crack."""

    kind = "remote"

    def k1(self, a: float) -> float:
        return math.sqrt(math.pi)                                          # (6.2)

    def pieces(self, a: float) -> list[tuple[float, float, float, float]]:
        return [(0.0, 1.0, 1.0, 1.0)]

    def scaled(self, a: float) -> tuple[FaceLoad, float]:
        return self, 1.0

    def opening(self, a: float, x: np.ndarray, nu: float) -> np.ndarray:
        """(6.2): ``u2 / a = 2 (1 - nu^2) sqrt(1 - x^2)`` per unit ``sigma / E``."""
        x = np.asarray(x, dtype=float)
        return 2.0 * (1.0 - nu * nu) * np.sqrt(np.clip(1.0 - x * x, 0.0, None))

    def work(self, a: float, nu: float) -> float:
        """(L14) for the far field, ``W = sigma Delta V``: the crack volume (L10), ``2 pi (1 - nu^2)``
        per unit ``sigma^2 / E`` over ``a^2``."""
        return self.volume(a, nu)

    def face_u1(self, a: float, x: np.ndarray, nu: float) -> np.ndarray:
        """With the far field's own lateral contraction: ``u1 / a = -(1 - nu^2) x`` (fields.py)."""
        return -(1.0 - nu * nu) * np.clip(np.asarray(x, dtype=float), -1.0, 1.0)

    def stress_ahead(self, a: float, x: np.ndarray) -> np.ndarray:
        """(6.2) with the far field: ``x / sqrt(x^2 - 1)``."""
        x = np.asarray(x, dtype=float)
        return x / np.sqrt(x * x - 1.0)


@dataclass(frozen=True)
class Wedge(FaceLoad):
    """Opposite point forces: ``F`` per unit thickness on each face, ``F/2`` at ``x = +-b``."""

    position: float = 0.0
    kind = "wedge"
    factor_unit = "force"

    def k1(self, a: float) -> float:
        """(L2): ``K = F sqrt(a) / sqrt(pi (a^2 - b^2))``; ``F / sqrt(pi a)`` at ``b = 0``."""
        b = self.position
        return 1.0 / math.sqrt(math.pi * (a * a - b * b))

    def opening(self, a: float, x: np.ndarray, nu: float) -> np.ndarray:
        """(L7): ``u2 / a = ((1 - nu^2) / (pi a)) [G(x, b*) + G(x, -b*)]`` per unit ``F / E``,
        ``G`` of (L5), ``b* = b / a``; log-singular at ``x = +-b*``."""
        x = np.asarray(x, dtype=float)
        b = self.position / a
        inside = np.abs(x) < 1.0
        out = np.zeros(x.shape)
        xi = x[inside]
        with np.errstate(divide="ignore"):
            out[inside] = _green_vec(xi, b) + _green_vec(xi, -b)
        return (1.0 - nu * nu) / (math.pi * a) * out

    def pieces(self, a: float) -> list[tuple[float, float, float, float]]:
        raise TypeError("point forces have no piecewise-linear pressure: the wedge gives its own forms")

    def point_forces(self, a: float) -> tuple[tuple[float, float], ...]:
        """``F/2`` per face at ``x = +-b``, or ``F`` at the centre: ``(b/a, 1/(2a))`` or ``(0, 1/a)``."""
        b = self.position / a
        return ((b, 0.5 / a),) if b > 0.0 else ((0.0, 1.0 / a),)

    def scaled(self, a: float) -> tuple[FaceLoad, float]:
        return Wedge(position=self.position / a), 1.0 / a

    def volume(self, a: float, nu: float) -> float:
        """(L10) with ``p = (delta(x - b) + delta(x + b)) / 2``: ``(4 (1 - nu^2) / a) sqrt(1 - b*^2)``."""
        b = self.position / a
        return 4.0 * (1.0 - nu * nu) / a * math.sqrt(1.0 - b * b)

    def work(self, a: float, nu: float, length: float = 1.0) -> float:
        """(L15): ``W = 2 F u2(b)`` per unit ``F^2 / E``, over ``a^2``, with the opening at the
        forces regularised: (L7) is log-infinite there, ``u2 ~ -((1 - nu^2) F / (pi E)) ln|x - b|``
        plus a part finite at ``x = b``.  That singular part does not depend on ``a`` (a length in
        the body), so it drops out of ``G = (1/4) dW/da`` and of the dynamic budget's ``work -
        stored`` (docs/loads.md); it is removed with ``|x - b|`` measured in units of ``length``
        (the scene's length unit).  With ``b* = b/a``::

            u2_reg(b) / a = ((1 - nu^2) / (pi a)) [ln(2 (1 - b*^2) a / length) + arccosh((1 + b*^2) / (2 b*))]

        and, all of ``F`` at the centre, ``(2 (1 - nu^2) / (pi a)) ln(2 a / length)``."""
        b = self.position / a
        if b > 0.0:
            reg = math.log(2.0 * (1.0 - b * b) * a / length) + math.acosh((1.0 + b * b) / (2.0 * b))
        else:
            reg = 2.0 * math.log(2.0 * a / length)
        return 2.0 * (1.0 - nu * nu) / (math.pi * a) * reg / a

    def body_breakpoints(self) -> tuple[float, ...]:
        return (self.position,) if self.position > 0.0 else ()

    def face_u1(self, a: float, x: np.ndarray, nu: float) -> np.ndarray:
        """(L11): ``u1 / a = -(1 + nu)(1 - 2 nu) sign(x) H(|x| - b*) / (2 a)``."""
        x = np.asarray(x, dtype=float)
        step = (np.abs(x) > self.position / a).astype(float)
        return -(1.0 + nu) * (1.0 - 2.0 * nu) * np.sign(x) * step / (2.0 * a)

    def stress_ahead(self, a: float, x: np.ndarray) -> np.ndarray:
        """(L12): ``(x / (pi a)) sqrt(1 - b*^2) / ((x^2 - b*^2) sqrt(x^2 - 1))``."""
        x = np.asarray(x, dtype=float)
        b = self.position / a
        return x / (math.pi * a) * math.sqrt(1.0 - b * b) / ((x * x - b * b) * np.sqrt(x * x - 1.0))

    def check(self, a0: float) -> None:
        if not self.position < a0:
            raise ValueError(f"load.position = {self.position:g} must lie on the initial crack, below "
                             f"crack.a0 = {a0:g} (the forces act on the faces)")

    def describe(self) -> str:
        return f"wedge forces at x = +-{self.position:g}"


def _green_vec(x: np.ndarray, t: float) -> np.ndarray:
    with np.errstate(divide="ignore", invalid="ignore"):
        arg = (1.0 - x * t) / np.abs(x - t)
    return np.arccosh(np.maximum(arg, 1.0))


@dataclass(frozen=True)
class Patch(FaceLoad):
    """A uniform pressure ``F`` on ``|x| < c``; ``c >= a`` loads the whole crack."""

    extent: float = 1.0
    kind = "pressure"

    def k1(self, a: float) -> float:
        """(L3): ``K = 2 F sqrt(a / pi) arcsin(min(c/a, 1))``."""
        return 2.0 / math.sqrt(math.pi) * math.asin(min(self.extent / a, 1.0))

    def pieces(self, a: float) -> list[tuple[float, float, float, float]]:
        return [(0.0, min(self.extent / a, 1.0), 1.0, 1.0)]

    def scaled(self, a: float) -> tuple[FaceLoad, float]:
        return Patch(extent=self.extent / a), 1.0

    def body_breakpoints(self) -> tuple[float, ...]:
        return (self.extent,)

    def describe(self) -> str:
        return f"pressure on |x| < {self.extent:g}"


@dataclass(frozen=True)
class Profile(FaceLoad):
    """``F p(|x|)``, ``p`` piecewise linear through ``(x_i, p_i)`` (``x_0 = 0``), 0 beyond ``x_n``."""

    x: tuple = (0.0, 1.0)
    p: tuple = (1.0, 1.0)
    kind = "profile"

    def pieces(self, a: float) -> list[tuple[float, float, float, float]]:
        """The table's segments on the crack, in ``t = x / a`` (a segment the tip cuts ends there)."""
        out = []
        for x0, x1, p0, p1 in zip(self.x[:-1], self.x[1:], self.p[:-1], self.p[1:], strict=True):
            if x0 >= a:
                break
            hi = min(x1, a)
            p_hi = p1 if x1 <= a else p0 + (p1 - p0) * (hi - x0) / (x1 - x0)
            out.append((x0 / a, hi / a, float(p0), float(p_hi)))
        return out

    def scaled(self, a: float) -> tuple[FaceLoad, float]:
        return Profile(x=tuple(v / a for v in self.x), p=self.p), 1.0

    def body_breakpoints(self) -> tuple[float, ...]:
        return tuple(self.x[1:])

    def k1(self, a: float) -> float:
        """(L4): ``K = 2 sqrt(a/pi) int_0^a p(x) / sqrt(a^2 - x^2) dx``, in ``x = a sin(theta)``."""
        return 2.0 / math.sqrt(math.pi) * self._theta_integral(a, lambda t: 1.0)

    def describe(self) -> str:
        return f"tabulated pressure on |x| < {self.x[-1]:g} ({len(self.x)} points)"


def make_load(table: dict) -> FaceLoad:
    """The pattern of a scene's ``[load]`` keys ``pattern``, ``position``, ``extent``, ``x``, ``p``
    (checked by the scene)."""
    kind = table.get("pattern", "remote")
    if kind == "remote":
        return Remote()
    if kind == "wedge":
        return Wedge(position=float(table["position"]))
    if kind == "pressure":
        return Patch(extent=float(table["extent"]))
    if kind == "profile":
        return Profile(x=tuple(float(v) for v in table["x"]), p=tuple(float(v) for v in table["p"]))
    raise ValueError(f"unknown load pattern {kind!r}")
