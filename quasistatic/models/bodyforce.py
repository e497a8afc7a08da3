"""The mutual body-force model of Section 3.5: the compact perturbation ``K`` of (3.105)-(3.110).

The body force ``b = -grad Phi`` (2.6) of the gap potential (3.100) adds to the face equation
a term ``z(x)``, the normal stress that ``b`` alone produces on the crack line (3.84)-(3.85).
To first order in the opening (3.103)-(3.104) it is linear in ``u2`` and translation-invariant::

    K[phi](x) = T[u2](x) = int_{-1}^{1} u2(a) kappa(x - a) da,      u2(a) = -int_a^1 phi   (3.105), (3.107)

so the three equations solved here are, with the shear sign ``s`` of
:func:`quasistatic.models.parameters.shear_sign`::

    zeta1 H[phi] + K[phi] = -sigma                                        (3.108), gamma~ = 0
    gamma0 phi' + zeta1 H[phi] + K[phi] = -sigma                          (3.108)
    gamma0 phi' + H[zeta1 phi + s zeta2 gamma1 phi''] + K[phi] = -sigma   (3.109)-(3.110)

The kernel.  (3.99) leaves its constants implicit.  ``z`` is ``sigma22(x, 0)`` of the half-plane
with ``u2 = 0``, ``sigma12 = 0`` on its edge, i.e. of the whole plane with the body force
mirrored (``b1`` even, ``b2`` odd in ``X2``), so Kelvin's plane-strain solution gives the constants
(:func:`kernel_constants`, docs/potentials.md (P12)).  For one gap element the mirrored force is
radial about it, ``f(rho) = -2 Theta'(rho)``, so the axisymmetric Lame problem gives ``kappa`` in
closed form from ``Theta`` (:func:`quasistatic.potentials.crack_line_kernel`, (P10)-(P11)): two
independent routes, checked against each other in the tests.  The constants obtained by
collecting (3.95)-(3.98) as printed (``which="printed"``) do not satisfy the equilibrium of a
force layer at the edge (``int k2 dX = 1``); they are kept only to show that.

The discretisations with ``K`` are :mod:`quasistatic.methods.bodyforce`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

#: Chebyshev points per kernel panel and Gauss-Legendre points per quadrature panel
KERNEL_DEGREE = 24
QUAD_POINTS = 8
#: the smallest kernel width (potential length / a) resolved; below it refuse (README, Limits)
MIN_WIDTH = 2e-3


def kernel_constants(nu: float, which: str = "derived") -> dict:
    """``c1, c2, c3, d1, d2, d3`` of (3.99) in units of ``1 / (2 pi)`` times the printed form.

    ``derived``: Kelvin's plane-strain point force with its mirror image (P12),
    ``c = (0, 1-2nu, -(1+2nu)) / (2 pi (1-nu))``, ``d = (0, 3-2nu, 1-2nu) / (2 pi (1-nu))``.
    ``printed``: (3.95) with (3.96)-(3.98) collected as printed (lambda, mu in units of ``E``).
    """
    if which == "derived":
        q = 2.0 * math.pi * (1.0 - nu)
        return {"c1": 0.0, "c2": (1 - 2 * nu) / q, "c3": -(1 + 2 * nu) / q,
                "d1": 0.0, "d2": (3 - 2 * nu) / q, "d3": (1 - 2 * nu) / q}
    if which == "printed":
        q = 2.0 * math.pi * (4 * nu**2 - 7 * nu + 3)
        return {"c1": 0.0, "c2": (8 * nu**2 - 10 * nu + 3) / q, "c3": (8 * nu**2 - 4 * nu - 2) / q,
                "d1": 0.0, "d2": (4 * nu**2 - 12 * nu + 7) / q, "d3": (4 * nu**2 - 6 * nu + 2) / q}
    raise ValueError(f"which must be 'derived' or 'printed', got {which!r}")


def line_kernels(X, t, constants: dict) -> tuple[np.ndarray, np.ndarray]:
    """The bracketed kernels of (3.99): ``k1 = c1 X/r^2 + c2 X^3/r^4 + c3 X t^2/r^4`` and
    ``k2 = d1 t/r^2 + d2 t^3/r^4 + d3 t X^2/r^4``, ``r^2 = X^2 + t^2``: ``sigma22`` at the origin
    of the line per unit force at ``(-X, t)`` (and its mirror)."""
    X, t = np.asarray(X, float), np.asarray(t, float)
    r2 = X * X + t * t
    c = constants
    k1 = c["c1"] * X / r2 + (c["c2"] * X**3 + c["c3"] * X * t * t) / r2**2
    k2 = c["d1"] * t / r2 + (c["d2"] * t**3 + c["d3"] * t * X * X) / r2**2
    return k1, k2


@dataclass(frozen=True, eq=False)
class BodyForce:
    """A scaled crack-line kernel ``kappa(s)`` (even), ``K[phi](x) = int u2(a) kappa(x - a) da``.

    Attributes
    ----------
    kernel : callable
        ``kappa(s)`` for ``|s| <= 2``, scaled (2.7): ``kappa*(s*) = a^2 kappa(a s*) / E``, so that
        ``K[phi]`` is in units of ``E`` for ``u2`` in units of ``a``.
    width : float
        Length over which ``kappa`` varies, scaled by ``a`` (the quadrature resolves it).
    description : str
        What the kernel is (for reports).
    kernel_error : float
        Estimated absolute interpolation error of ``kernel`` (0 for exact kernels).
    separable : tuple or None
        ``(lam, p, q)`` for a rank-one kernel ``lam p(x) q(a)`` (the closed-form tests).
    source : tuple or None
        ``(potential, nu, E, a)`` of a pair potential's kernel (:func:`from_potential`), from which
        :attr:`radial` builds the field of one gap element in the plane; None for a kernel given
        only on the line (:func:`rank_one`).
    """

    kernel: object
    width: float
    description: str
    kernel_error: float = 0.0
    separable: tuple | None = field(default=None)
    source: tuple | None = field(default=None, repr=False)

    @cached_property
    def radial(self) -> RadialField:
        """The plane-strain field of one gap element of unit opening (:func:`radial_field`), built
        once per body force.

        Raises
        ------
        NotImplementedError
            For a kernel given only on the crack line (no pair potential behind it).
        """
        if self.source is None:
            raise NotImplementedError(f"the body force '{self.description}' is a kernel on the crack line only: "
                                      "its field in the plane needs a pair potential (from_potential)")
        return radial_field(*self.source)

    def matrix(self, x: np.ndarray, a: np.ndarray) -> np.ndarray:
        """``kernel`` at every pair ``(x_j, a_k)``."""
        if self.separable is not None:
            lam, p, q = self.separable
            return lam * np.multiply.outer(p(x), q(a))
        return self.kernel(np.subtract.outer(x, a))


def rank_one(strength: float, p=None, q=None) -> BodyForce:
    """The separable kernel ``strength p(x) q(a)`` (default ``p = q = 1``): a test case with a
    closed-form solution (docs/potentials.md, (P14))."""
    one = (lambda x: np.ones_like(np.asarray(x, float)))
    return BodyForce(kernel=None, width=1.0, description=f"rank one, strength {strength:g}",
                     separable=(float(strength), p or one, q or one))


class _PanelInterpolant:
    """Piecewise Chebyshev interpolant of an even function on ``[0, 2]``."""

    def __init__(self, f, edges: np.ndarray, degree: int):
        self.edges = edges
        k = np.arange(degree)
        nodes = np.cos(np.pi * (k + 0.5) / degree)               # first-kind points in (-1, 1)
        lo, hi = edges[:-1, None], edges[1:, None]
        pts = 0.5 * (lo + hi) + 0.5 * (hi - lo) * nodes
        vals = f(pts.ravel()).reshape(pts.shape)
        # coefficients by the discrete cosine sums
        T = np.cos(np.outer(np.arccos(nodes), k))
        coef = (2.0 / degree) * vals @ T
        coef[:, 0] /= 2.0
        self.coef = coef
        self.error = float(np.abs(coef[:, -4:]).max())

    #: points evaluated together: the gathered coefficients of a block take ``BLOCK * degree * 8``
    #: bytes (12 MiB), however many points the quadrature asks for (a 512 x 8192 operator would
    #: otherwise gather 0.8 GB at once)
    BLOCK = 2**16

    def __call__(self, s) -> np.ndarray:
        s = np.abs(np.asarray(s, float))
        shape = s.shape
        s = s.ravel()
        out = np.empty_like(s)
        for start in range(0, s.size, self.BLOCK):
            out[start:start + self.BLOCK] = self._block(s[start:start + self.BLOCK])
        return out.reshape(shape)

    def _block(self, s: np.ndarray) -> np.ndarray:
        j = np.clip(np.searchsorted(self.edges, s, side="right") - 1, 0, len(self.edges) - 2)
        lo, hi = self.edges[j], self.edges[j + 1]
        t = np.clip((2.0 * s - lo - hi) / (hi - lo), -1.0, 1.0)
        # Clenshaw, vectorised over points (the loop runs over the degree)
        b1 = np.zeros_like(t)
        b2 = np.zeros_like(t)
        c = self.coef[j]
        for k in range(c.shape[1] - 1, 0, -1):
            b1, b2 = 2.0 * t * b1 - b2 + c[:, k], b1
        return t * b1 - b2 + c[:, 0]


def from_potential(potential, nu: float, E: float, a: float) -> BodyForce:
    """The scaled kernel of a pair potential (:mod:`quasistatic.potentials`) for a crack of
    half-length ``a`` in a solid of Young's modulus ``E`` (the potential's units).

    Raises
    ------
    ValueError
        If the potential's range is below :data:`MIN_WIDTH` of ``a`` (the kernel is then a
        near-delta that this quadrature does not resolve).
    """
    from ..potentials import crack_line_kernel
    width = potential.length_scale / a
    if width < MIN_WIDTH:
        raise ValueError(f"body_force: the potential's length scale is {width:.2e} of the crack half-length, "
                         f"below the {MIN_WIDTH:g} this quadrature resolves (README, Limits)")
    breaks = [b / a for b in potential.breakpoints if 0.0 < b / a < 2.0]
    grade = [width * 2.0**-k for k in range(8, -1, -1)]
    # panels graded geometrically toward 0 and toward both sides of each breakpoint, where
    # Theta has square-root kinks (hard core) or a kink of its derivative (cut-off)
    near = [b + sgn * width * 2.0**-k for b in breaks for sgn in (-1.0, 1.0) for k in range(2, 12)]
    base = np.unique(np.concatenate([[0.0], grade, breaks, near, np.linspace(width, 2.0, 12), [2.0]]))
    base = base[(base >= 0.0) & (base <= 2.0)]

    def scaled(s):
        return a * a * crack_line_kernel(potential, nu, a * s) / E

    interp = _PanelInterpolant(scaled, base, KERNEL_DEGREE)
    return BodyForce(kernel=interp, width=width, kernel_error=interp.error,
                     description=f"{potential.kind} potential, range {width:.3g} a", source=(potential, nu, E, a))


# ----------------------------------------------------- the field of one gap element in the plane
#: a radial function is dropped beyond the radius where it and its tail moment fall below this
#: fraction of the element's dilatation (a potential without cut-off decays exponentially)
REACH_TAIL = 1e-15


@dataclass(frozen=True, eq=False)
class RadialField:
    """The plane-strain field of one gap element of unit opening at the origin (docs/planefield.md,
    (F19)-(F20)), scaled (2.7): the mirrored force of (3.99) is radial, ``f = -F'``, with
    ``F(r) = 2 Theta(r)``, and the axisymmetric Lame problem gives, with ``M(r) = int_0^r rho F``,
    ``g = M / r^2``, ``nu' = nu/(1-nu)``, ``beta = (1-2nu)/(1-nu)``::

        sigma_tt = nu' F + beta g,   sigma_rr - sigma_tt = beta (F - 2 g),   u_r = (1 + nu) beta g r

    (``sigma_tt`` on the line is the kernel ``kappa`` (P11)).  Beyond :attr:`reach` ``F = 0`` and
    ``g = M_inf / r^2``: a centre of dilatation of strength :attr:`dilatation` ``= M_inf``.

    Attributes
    ----------
    edges : ndarray
        Panel edges on ``[0, reach]`` (units of ``a``), graded toward 0 and the potential's breakpoints.
    f_coef, g_coef, fp_coef : ndarray
        Chebyshev coefficients per panel ``(panels, degree)`` of ``F``, ``g`` (units of ``E``) and of
        ``F'`` (the derivative of ``F``'s series: the force density is ``-F'``).
    dilatation : float
        ``M_inf = int_0^inf rho F`` (units of ``E a^2`` per unit ``a^2`` of opening times length: scaled).
    reach : float
        Radius beyond which the element's field is the centre of dilatation's (units of ``a``).
    error : float
        Interpolation error estimate of ``F`` and ``g`` (their last Chebyshev coefficients; units of ``E``).
    nu : float
        Poisson's ratio.
    """

    edges: np.ndarray
    f_coef: np.ndarray
    g_coef: np.ndarray
    fp_coef: np.ndarray
    dilatation: float
    reach: float
    error: float
    nu: float


def _moments_from(theta, edges: np.ndarray, r: np.ndarray) -> np.ndarray:
    """``M(r) = 2 int_0^r rho Theta`` by 24-point Gauss-Legendre per panel of ``edges`` (``Theta`` is
    smooth inside each: the edges hold the breakpoints) and on the piece from the panel's left edge."""
    g, w = np.polynomial.legendre.leggauss(24)
    lo, hi = edges[:-1], edges[1:]
    mid, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
    rho = mid[:, None] + half[:, None] * g
    whole = (half[:, None] * w * rho * theta(rho)).sum(axis=1)
    left = np.concatenate([[0.0], np.cumsum(whole)])
    j = np.clip(np.searchsorted(edges, r, side="right") - 1, 0, len(edges) - 2)
    a = edges[j]
    half = 0.5 * (r - a)
    rho = (a + half)[:, None] + half[:, None] * g
    return 2.0 * (left[j] + (half[:, None] * w * rho * theta(rho)).sum(axis=1))


def radial_field(potential, nu: float, E: float, a: float) -> RadialField:
    """:class:`RadialField` of ``potential`` for a crack of half-length ``a`` in a solid of Young's
    modulus ``E`` (the potential's units): ``Theta`` (:func:`quasistatic.potentials.thin_gap_potential`)
    at the Chebyshev points of panels graded as the kernel's (:func:`from_potential`), ``M`` from it by
    Gauss-Legendre between the panels' edges (no subtraction: ``g = M / r^2`` keeps its relative
    accuracy as ``r -> 0``)."""
    from ..potentials import thin_gap_potential
    width = potential.length_scale / a
    end = potential.support[1]
    scale = a * a / E

    def theta(r):                                   # scaled Theta (2.7), r in units of a
        return scale * thin_gap_potential(potential, a * np.asarray(r, float))
    breaks = sorted({b / a for b in potential.breakpoints if b > 0.0})
    end = end / a
    probe = np.unique(np.concatenate([[0.0], breaks, np.linspace(0.0, end, 401)]))
    m_probe = _moments_from(theta, probe, probe)
    total = float(m_probe[-1])
    tail = np.maximum(np.abs(2.0 * theta(probe)) * probe**2, total - m_probe)
    beyond = np.nonzero(tail > REACH_TAIL * abs(total))[0]
    reach = float(probe[min(beyond[-1] + 1, probe.size - 1)]) if beyond.size else float(probe[1])
    grade = [width * 2.0**-k for k in range(8, -1, -1)]
    near = [b + sgn * width * 2.0**-k for b in breaks for sgn in (-1.0, 1.0) for k in range(2, 12)]
    edges = np.unique(np.concatenate([[0.0], grade, breaks, near, np.linspace(min(width, reach), reach, 24)]))
    edges = edges[(edges >= 0.0) & (edges <= reach)]
    f_table = _PanelInterpolant(lambda r: 2.0 * theta(r), edges, KERNEL_DEGREE)
    g_table = _PanelInterpolant(lambda r: _moments_from(theta, edges, r) / r**2, edges, KERNEL_DEGREE)
    slope = np.polynomial.chebyshev.chebder(f_table.coef, axis=1) * (2.0 / np.diff(edges))[:, None]
    fp = np.pad(slope, ((0, 0), (0, 1)))
    return RadialField(edges=edges, f_coef=f_table.coef, g_coef=g_table.coef, fp_coef=fp, dilatation=total,
                       reach=reach, error=max(f_table.error, g_table.error), nu=float(nu))
