"""Atomic pair potentials and the excess properties Chapter II derives from them.

A pair potential ``w(r)`` (energy of two atoms at distance ``r``; negative where they
attract) and the number density ``n`` of the solid give the two correction densities of
Section 2.1 (docs/potentials.md, (P1)-(P2)):

* ``psi(r) = -n^2 w(r) / 2``: the excess density that goes into the surface tension
  (2.4)-(2.5). With it (2.61) at ``h' = 0``, ``gamma~0 = pi int s^3 psi(s) ds``, is the
  classical surface energy of a pair-potential continuum, ``-(pi n^2 / 2) int s^3 w ds``
  (each broken bond shared by the two new faces).
* ``phi(r) = -n^2 w(r)``: the density of the mutual body force (2.6), (3.100) (the
  interaction of a point with the missing material of the gap, counted in full).

From them (units: the potential's own, consistent, e.g. energy = stress * length^3):

* ``gamma0 = pi sqrt(1 + h'^2) int s^3 psi(s) ds`` (2.61) (force / length),
* ``gamma1 = (pi/3) int r^4 psi(r) dr`` (2.65), the coefficient of ``u2,11`` (force),
* ``Phi0 = 2 int_0^inf int_0^inf int_R phi = 2 pi int r^2 phi(r) dr`` (2.51) (stress),
* ``Theta(rho) = int_R phi(sqrt(rho^2 + c^2)) dc`` (the thin-gap potential per unit opening),
  the kernel ``theta(rho) = -2 Theta'(rho) / rho`` of (3.103)-(3.104), and the
  crack-line kernel ``kappa`` of (3.105) (:mod:`quasistatic.models.bodyforce`).

Singular potentials (Lennard-Jones) use the hard-sphere approximation of Section 2.1: ``w = 0``
for ``r < core``; every potential may be cut off (and shifted to 0) at ``cutoff``.

The one-dimensional moments use QUADPACK (``scipy.integrate.quad``) and carry its error
estimate; the exponential potential has closed forms (docs/potentials.md, (P5)-(P9)) that the
tests check them against.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

import numpy as np
from numba import njit
from scipy import integrate

KINDS = ("lennard-jones", "morse", "exponential")
#: potential key -> (required, description)
KEYS = {
    "lennard-jones": {"epsilon": "well depth (energy)", "sigma": "zero of the potential (length)",
                      "density": "number density n (1/length^3)",
                      "cutoff": "cut-off radius, > 2^(1/6) sigma (length; default 2.5 sigma)",
                      "core": "hard-sphere radius (length; default sigma)"},
    "morse": {"depth": "well depth D (energy)", "alpha": "inverse width (1/length)",
              "r_e": "equilibrium distance (length)", "density": "number density n (1/length^3)",
              "cutoff": "cut-off radius, > r_e (length; default none)",
              "core": "hard-sphere radius (length; default none: the Morse wall is soft, and with "
                      "alpha r_e > ln 32 its repulsion alone makes gamma0 < 0; a core near r_e cuts it)"},
    "exponential": {"epsilon": "strength (energy): w = -epsilon exp(-r/length)",
                    "length": "decay length (length)", "density": "number density n (1/length^3)",
                    "cutoff": "cut-off radius (length; default none)"},
}
OPTIONAL = {"cutoff", "core"}
#: relative size below which an infinite-range tail is dropped
TAIL = 1e-18


@dataclass(frozen=True)
class Moment:
    """A quadrature value and QUADPACK's absolute error estimate."""

    value: float
    error: float


@dataclass(frozen=True)
class PairPotential:
    """A radial pair potential ``w(r)`` with its density, hard core and cut-off.

    Attributes
    ----------
    kind : str
        One of :data:`KINDS`.
    params : dict
        The potential's constants (:data:`KEYS`), in consistent units.
    density : float
        Number density ``n``.
    core : float
        ``w = 0`` for ``r < core`` (hard-sphere approximation, Section 2.1); 0 for none.
    cutoff : float
        ``w`` is shifted by ``-w(cutoff)`` and set to 0 beyond; ``inf`` for none.
    """

    kind: str
    params: dict = field(hash=False)
    density: float
    core: float
    cutoff: float

    @property
    def length_scale(self) -> float:
        """The potential's atomic length scale (``sigma``, ``1/alpha`` or ``length``)."""
        p = self.params
        return {"lennard-jones": p.get("sigma"), "morse": 1.0 / p["alpha"] if "alpha" in p else None,
                "exponential": p.get("length")}[self.kind]

    def _raw(self, r):
        p = self.params
        r = np.asarray(r, dtype=float)
        if self.kind == "lennard-jones":
            with np.errstate(divide="ignore", over="ignore"):
                q = (p["sigma"] / r) ** 6
            return 4.0 * p["epsilon"] * (q * q - q)
        if self.kind == "morse":
            e = np.exp(-p["alpha"] * (r - p["r_e"]))
            return p["depth"] * (e * e - 2.0 * e)
        return -p["epsilon"] * np.exp(-r / p["length"])

    def w(self, r) -> np.ndarray:
        """The (cut, shifted, hard-cored) pair potential at distance ``r``."""
        r = np.asarray(r, dtype=float)
        shift = float(self._raw(self.cutoff)) if math.isfinite(self.cutoff) else 0.0
        inside = (r >= self.core) & (r < self.cutoff)
        with np.errstate(invalid="ignore"):
            return np.where(inside, self._raw(np.where(inside, r, 1.0)) - shift, 0.0)

    @property
    def support(self) -> tuple[float, float]:
        """``[core, end]`` outside which ``w = 0`` (``end`` drops a tail below :data:`TAIL`)."""
        if math.isfinite(self.cutoff):
            return self.core, self.cutoff
        p = self.params
        if self.kind == "exponential":
            return self.core, self.core + p["length"] * (-math.log(TAIL) + 10.0)
        return self.core, p["r_e"] + (-math.log(TAIL) + 10.0) / p["alpha"]

    @property
    def breakpoints(self) -> tuple[float, ...]:
        """Where ``w`` is not smooth inside its support (for quadrature)."""
        lo, hi = self.support
        inner = []
        if self.kind == "morse" and lo < self.params["r_e"] < hi:
            inner.append(self.params["r_e"])
        if self.kind == "lennard-jones":
            inner.append(2.0 ** (1.0 / 6.0) * self.params["sigma"])
        return tuple(sorted({lo, *[b for b in inner if lo < b < hi], hi}))

    def psi(self, r) -> np.ndarray:
        """Surface-excess density ``psi = -n^2 w / 2`` (P1)."""
        return -0.5 * self.density**2 * self.w(r)

    def phi(self, r) -> np.ndarray:
        """Body-force density ``phi = -n^2 w`` of (3.100) (P2)."""
        return -self.density**2 * self.w(r)

    def moment(self, k: int, density: str = "psi") -> Moment:
        """``int_0^inf r^k f(r) dr`` for ``f`` = ``psi`` or ``phi``, by QUADPACK per smooth piece."""
        f = self.psi if density == "psi" else self.phi
        pts = self.breakpoints
        total, err = 0.0, 0.0
        for lo, hi in itertools.pairwise(pts):
            v, e = integrate.quad(lambda r: r**k * float(f(r)), lo, hi, epsabs=0.0, epsrel=1e-13, limit=200)
            total, err = total + v, err + e
        return Moment(total, err)


#: the range of a potential's constants: their products and powers in the moments (2.61), (2.65)
#: and in the kernel (3.105) stay far from overflow and underflow
CONSTANT_RANGE = (1e-60, 1e60)


def _positive(key: str, value, where: str) -> float:
    if isinstance(value, bool):
        raise ValueError(f"{where}.{key} must be a number, got {value!r}")  # noqa: TRY004 - exit 2, as all bad input
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{where}.{key} must be a number, got {value!r}") from None
    if not (math.isfinite(v) and v > 0.0):
        raise ValueError(f"{where}.{key} must be a finite number > 0, got {value!r}")
    lo, hi = CONSTANT_RANGE
    if not lo <= v <= hi:
        raise ValueError(f"{where}.{key} = {value!r} is outside [{lo:g}, {hi:g}] (the moments of the potential "
                         "would overflow; give its constants in the scene's units)")
    return v


def make_potential(spec: dict, where: str = "potential") -> PairPotential:
    """Build a :class:`PairPotential` from a table ``{kind = ..., <constants>}``.

    Raises
    ------
    ValueError
        Naming the key: an unknown kind, a missing or unknown constant, a cut-off below the
        minimum of the potential, a hard core beyond the cut-off.
    """
    if not isinstance(spec, dict):
        # ValueError, not TypeError: the scene layer reports ValueError as bad input (exit 2)
        raise ValueError(f"{where} must be a table {{kind = ..., ...}}, got {spec!r}")  # noqa: TRY004
    kind = spec.get("kind")
    if kind not in KINDS:
        raise ValueError(f"{where}.kind must be one of {', '.join(KINDS)}; got {kind!r}")
    allowed = KEYS[kind]
    for key in spec:
        if key != "kind" and key not in allowed:
            raise ValueError(f"{where}.{key} is not a constant of the {kind} potential "
                             f"(allowed: {', '.join(allowed)})")
    params = {}
    for key in allowed:
        if key in spec:
            params[key] = _positive(key, spec[key], where)
        elif key not in OPTIONAL:
            raise ValueError(f"missing key {where}.{key} ({allowed[key]}) of the {kind} potential")
    density = params.pop("density")
    cutoff = params.pop("cutoff", None)
    core = params.pop("core", None)
    if kind == "lennard-jones":
        minimum = 2.0 ** (1.0 / 6.0) * params["sigma"]
        cutoff = 2.5 * params["sigma"] if cutoff is None else cutoff
        core = params["sigma"] if core is None else core
        if cutoff <= minimum:
            raise ValueError(f"{where}.cutoff = {cutoff:g} is at or below the minimum of the "
                             f"Lennard-Jones potential, 2^(1/6) sigma = {minimum:g}: it must be larger")
    elif kind == "morse":
        core = 0.0 if core is None else core
        if cutoff is not None and cutoff <= params["r_e"]:
            raise ValueError(f"{where}.cutoff = {cutoff:g} is at or below the minimum of the Morse "
                             f"potential, r_e = {params['r_e']:g}: it must be larger")
    else:
        core = 0.0
    cutoff = math.inf if cutoff is None else cutoff
    if core >= cutoff:
        raise ValueError(f"{where}.core = {core:g} must be below the cut-off {cutoff:g}")
    return PairPotential(kind, params, density, core, cutoff)


@dataclass(frozen=True)
class ExcessProperties:
    """What (2.51), (2.61) and (2.65) give for one potential, in its units.

    ``gamma0 = pi int s^3 psi`` (at ``h' = 0``; (2.61) multiplies it by ``sqrt(1 + h'^2)``),
    ``gamma1 = (pi/3) int r^4 psi``, ``phi0 = 2 pi int r^2 phi``; each with QUADPACK's absolute
    error estimate.
    """

    gamma0: Moment
    gamma1: Moment
    phi0: Moment

    def scaled(self, E: float, a: float) -> dict:
        """The scaled values (2.7): ``gamma0/(E a)``, ``gamma1/(E a^2)``, ``Phi0/E``."""
        return {"gamma0": self.gamma0.value / (E * a), "gamma1": self.gamma1.value / (E * a * a),
                "phi0": self.phi0.value / E}


def excess_properties(potential: PairPotential) -> ExcessProperties:
    """``gamma~0`` (2.61), the curvature coefficient (2.65) and ``Phi0`` (2.51) of ``potential``."""
    m3, m4 = potential.moment(3, "psi"), potential.moment(4, "psi")
    m2 = potential.moment(2, "phi")
    return ExcessProperties(Moment(math.pi * m3.value, math.pi * m3.error),
                            Moment(math.pi / 3.0 * m4.value, math.pi / 3.0 * m4.error),
                            Moment(2.0 * math.pi * m2.value, 2.0 * math.pi * m2.error))


def gamma0_tilted(potential: PairPotential, slope: float) -> float:
    """(2.61) at face slope ``h'`` computed from its integral, not its closed form: per unit
    ``x1``, ``2 int_{x>0} int_R int_{y>0} max(y, x |h'|) psi(r)`` (docs/potentials.md, (P3))
    ``= pi sqrt(1 + h'^2) int s^3 psi``; the angular factor is integrated numerically."""
    t = abs(float(slope))
    angular, _ = integrate.quad(lambda b: max(math.sin(b), t * math.cos(b)), 0.0, math.pi / 2.0,
                                points=[math.atan(t)], epsabs=0.0, epsrel=1e-13)
    return 2.0 * (math.pi / 2.0) * angular * potential.moment(3, "psi").value


# ---- the thin-gap potential Theta and its moments, compiled (hot: the body-force kernel) ----

_GL_NODES, _GL_WEIGHTS = np.polynomial.legendre.leggauss(48)


@njit(cache=True)
def _w_raw(kind: int, p0: float, p1: float, p2: float, r: float) -> float:
    if kind == 0:
        q = (p1 / r) ** 6
        return 4.0 * p0 * (q * q - q)
    if kind == 1:
        e = math.exp(-p1 * (r - p2))
        return p0 * (e * e - 2.0 * e)
    return -p0 * math.exp(-r / p1)


@njit(cache=True)
def _phi_nb(kind, p0, p1, p2, n2, core, cutoff, shift, r):
    if r < core or r >= cutoff:
        return 0.0
    return -n2 * (_w_raw(kind, p0, p1, p2, r) - shift)


@njit(cache=True)
def _theta_nb(kind, p0, p1, p2, n2, core, end, shift, breaks, nodes, weights, rho):
    """``Theta(rho) = 2 int_0^inf phi(sqrt(rho^2 + c^2)) dc``: Gauss-Legendre with the sine map
    (square-root ends become smooth) on each piece between the ``c`` of the breakpoints, the
    pieces split further at ``c = 4^k rho`` (the integrand's scale near ``c = 0`` is ``rho``)."""
    nb = breaks.size
    pts = np.empty(nb + 6)
    for i in range(nb):
        b = breaks[i]
        pts[i] = math.sqrt(b * b - rho * rho) if b > rho else 0.0
    lo_c, hi_c = pts[0], pts[nb - 1]
    for k in range(6):
        c = rho * 4.0**k
        pts[nb + k] = c if lo_c < c < hi_c else lo_c
    pts = np.sort(pts)
    total = 0.0
    for i in range(pts.size - 1):
        a, b = pts[i], pts[i + 1]
        if b <= a:
            continue
        half = 0.5 * (b - a)
        mid = 0.5 * (b + a)
        for k in range(nodes.size):
            tau = nodes[k]
            cc = mid + half * math.sin(0.5 * math.pi * tau)
            R = math.sqrt(rho * rho + cc * cc)
            total += weights[k] * half * 0.5 * math.pi * math.cos(0.5 * math.pi * tau) * \
                _phi_nb(kind, p0, p1, p2, n2, core, end, shift, R)
    return 2.0 * total


@njit(cache=True)
def _moment_nb(kind, p0, p1, p2, n2, core, end, shift, breaks, nodes, weights, s):
    """``int_0^s rho Theta(rho) drho``, piecewise between the breakpoints (the sine map per piece)."""
    acc = 0.0
    lo = 0.0
    for i in range(breaks.size + 1):
        hi = breaks[i] if i < breaks.size else s
        hi = min(hi, s)
        if hi > lo:
            half = 0.5 * (hi - lo)
            mid = 0.5 * (hi + lo)
            for k in range(nodes.size):
                tau = nodes[k]
                rho = mid + half * math.sin(0.5 * math.pi * tau)
                acc += weights[k] * half * 0.5 * math.pi * math.cos(0.5 * math.pi * tau) * rho * \
                    _theta_nb(kind, p0, p1, p2, n2, core, end, shift, breaks, nodes, weights, rho)
            lo = hi
        if lo >= s:
            break
    return acc


@njit(cache=True)
def _kernel_nb(kind, p0, p1, p2, n2, core, end, shift, breaks, nodes, weights, nu, s_values):
    """``kappa(s) = 2 [nu/(1-nu) Theta(s) + (1-2nu)/(1-nu) s^-2 int_0^s rho Theta(rho) drho]``
    (docs/potentials.md, (P11)), the inner integral by :func:`_moment_nb`."""
    out = np.empty(s_values.size)
    for j in range(s_values.size):
        s = abs(s_values[j])
        th = _theta_nb(kind, p0, p1, p2, n2, core, end, shift, breaks, nodes, weights, s)
        if s == 0.0:
            # s^-2 int_0^s rho Theta -> Theta(0) / 2
            out[j] = 2.0 * (nu / (1.0 - nu) * th + (1.0 - 2.0 * nu) / (1.0 - nu) * 0.5 * th)
            continue
        acc = _moment_nb(kind, p0, p1, p2, n2, core, end, shift, breaks, nodes, weights, s)
        out[j] = 2.0 * (nu / (1.0 - nu) * th + (1.0 - 2.0 * nu) / (1.0 - nu) * acc / (s * s))
    return out


def _packed(potential: PairPotential) -> tuple:
    p = potential.params
    kind = KINDS.index(potential.kind)
    consts = {0: (p.get("epsilon", 0.0), p.get("sigma", 0.0), 0.0),
              1: (p.get("depth", 0.0), p.get("alpha", 0.0), p.get("r_e", 0.0)),
              2: (p.get("epsilon", 0.0), p.get("length", 0.0), 0.0)}[kind]
    lo, end = potential.support
    shift = float(potential._raw(potential.cutoff)) if math.isfinite(potential.cutoff) else 0.0
    breaks = np.array(potential.breakpoints, dtype=float)
    return (kind, *consts, potential.density**2, lo, end, shift, breaks)


def thin_gap_potential(potential: PairPotential, rho, nodes: int = 48) -> np.ndarray:
    """``Theta(rho) = int_R phi(sqrt(rho^2 + c^2)) dc`` (P4): the body-force potential of a gap of
    unit opening per unit length, ``Phi(x) ~ 2 int u2(a) Theta(|x - a|) da`` (3.100)."""
    x, w = np.polynomial.legendre.leggauss(nodes)
    rho = np.atleast_1d(np.asarray(rho, dtype=float))
    packed = _packed(potential)
    return np.array([_theta_nb(*packed, x, w, float(r)) for r in rho.ravel()]).reshape(rho.shape)


def thin_gap_moment(potential: PairPotential, s, nodes: int = 48) -> np.ndarray:
    """``m(s) = int_0^s rho Theta(rho) drho``: the radial moment of the thin-gap potential that fixes
    the Lame field of one gap element (docs/planefield.md, (F19)); ``m(inf)`` is its dilatation."""
    x, w = np.polynomial.legendre.leggauss(nodes)
    s = np.atleast_1d(np.asarray(s, dtype=float))
    packed = _packed(potential)
    return np.array([_moment_nb(*packed, x, w, float(abs(v))) for v in s.ravel()]).reshape(s.shape)


def crack_line_kernel(potential: PairPotential, nu: float, s, nodes: int = 48) -> np.ndarray:
    """The kernel ``kappa(s)`` of ``K[phi](x) = int u2(a) kappa(x - a) da`` (3.105), (3.107), in the
    potential's units: ``sigma22`` on the crack line at distance ``|s|`` from a unit gap element
    (docs/potentials.md, (P10)-(P11))."""
    x, w = np.polynomial.legendre.leggauss(nodes)
    s = np.asarray(s, dtype=float)
    return _kernel_nb(*_packed(potential), x, w, float(nu), np.ascontiguousarray(s.ravel())).reshape(s.shape)


def crack_line_kernel_reference(potential: PairPotential, nu: float, s, nodes: int = 48) -> np.ndarray:
    """The same ``kappa(s)`` in plain numpy (the benchmark's baseline for the compiled one, and a
    check on it): vectorised over ``s`` and the nodes of both quadratures."""
    x, w = np.polynomial.legendre.leggauss(nodes)
    breaks = np.array(potential.breakpoints)
    s = np.abs(np.atleast_1d(np.asarray(s, dtype=float)))

    def theta(rho):
        rho = np.asarray(rho, dtype=float)
        c = np.sqrt(np.maximum(breaks[:, None] ** 2 - rho.ravel()[None, :] ** 2, 0.0))   # (B, M)
        extra = rho.ravel()[None, :] * 4.0 ** np.arange(6)[:, None]
        extra = np.where((extra > c[0]) & (extra < c[-1]), extra, c[0])
        c = np.sort(np.concatenate([c, extra]), axis=0)
        a, b = c[:-1], c[1:]
        half, mid = 0.5 * (b - a), 0.5 * (b + a)
        sn, cs = np.sin(0.5 * np.pi * x), np.cos(0.5 * np.pi * x)
        cc = mid[..., None] + half[..., None] * sn
        R = np.sqrt(rho.ravel()[None, :, None] ** 2 + cc**2)
        vals = potential.phi(R) * (w * 0.5 * np.pi * cs)
        return (2.0 * (half[..., None] * vals).sum(axis=(0, 2))).reshape(rho.shape)

    th = theta(s)
    edges = np.concatenate([[0.0], breaks])
    lo_e = np.minimum(edges[:, None], s[None, :])
    hi_e = np.minimum(np.append(edges[1:], np.inf)[:, None], s[None, :])
    half, mid = 0.5 * (hi_e - lo_e), 0.5 * (hi_e + lo_e)
    sn, cs = np.sin(0.5 * np.pi * x), np.cos(0.5 * np.pi * x)
    rho = mid[..., None] + half[..., None] * sn
    inner = (half[..., None] * w * 0.5 * np.pi * cs * rho * theta(rho)).sum(axis=(0, 2))
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(s > 0, inner / np.where(s > 0, s * s, 1.0), 0.5 * th)
    return 2.0 * (nu / (1.0 - nu) * th + (1.0 - 2.0 * nu) / (1.0 - nu) * ratio)


def kernel_theta(potential: PairPotential, rho, step: float | None = None) -> np.ndarray:
    """``theta(rho) = -2 Theta'(rho) / rho`` of (3.103)-(3.104), by a centred difference of
    :func:`thin_gap_potential` (step ``1e-4`` of the length scale unless given)."""
    rho = np.asarray(rho, dtype=float)
    h = step if step is not None else 1e-4 * potential.length_scale
    d = (thin_gap_potential(potential, rho + h) - thin_gap_potential(potential, np.abs(rho - h))) / (2.0 * h)
    return -2.0 * d / rho
