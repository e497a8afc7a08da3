"""The field in the plane of the body-force model of Section 3.5 (issue 28; docs/planefield.md, (F19)-(F22)).

The model's equations (3.108)-(3.110) split the field in two, as (3.84)-(3.85) do on the line:

* the cracked body's part, without body force, whose face data are the solution's opening ``u2``
  and ``sigma12 = 0`` (or the curvature model's shear): the Kolosov-Muskhelishvili field of
  :mod:`quasistatic.planefield` from the same representation, with the far field;
* the particular part of the body force alone in the half-plane with ``u2 = 0``, ``sigma12 = 0`` on
  its edge, i.e. in the whole plane with the force mirrored.  Each gap element ``u2(a) da`` is then
  a radial force about ``(a, 0)`` (:class:`quasistatic.models.bodyforce.RadialField`), so the part
  is the sum (F21) of their Lame fields.  On the line its ``sigma22`` is ``K[phi]``; its ``u2``
  vanishes there, so the opening is the first part's.

On the faces the two give ``sigma22 = sigma + zeta1 H[phi] + K[phi]``, which (3.108) sets to the
faces' own traction (0 in LEFM, ``-gamma0 phi'`` with constant tension): the field is the solution's.

The sum (F21).  Farther than the element's reach from the crack every element is a centre of
dilatation, and the sum is closed form in the first part's potentials: ``int u2/(z - a)^2 da =
pi Z / zeta1`` and ``int u2/(z - a) da = -pi W / zeta1`` (F22).  Nearer, the sum runs over the
solver's own quadrature nodes (:func:`quasistatic.methods.bodyforce.panels_for`), compiled
(:func:`quasistatic.numerics.radial_sums.radial_line_sums`).
"""

from __future__ import annotations

import math

import numpy as np

from . import planefield
from .methods.bodyforce import _theta_rule, panels_for
from .numerics.radial_sums import radial_line_force, radial_line_sums


def face_potentials(model: str, params, sign: float):
    """``(rep, z) -> (Z, Z', W[, Phi, Phi', phi])`` of the cracked body's part for a body-force solution's
    representation: the square-root series (``lefm``), the (enriched) Chebyshev series (``constant``),
    the weighted series with the faces' shear ``s gamma1 phi''`` (``curvature``)."""
    if model == "lefm":
        return lambda rep, z: planefield.singular_series_potentials(rep, params.zeta1, z)
    if model == "constant":
        return lambda rep, z: planefield.chebyshev_series_potentials(rep, params.zeta1, z)
    shear = sign * params.gamma1
    return lambda rep, z: planefield.curvature_series_potentials(rep, params.zeta1, shear, params.nu, z)


def in_reach(x: np.ndarray, y: np.ndarray, reach: float) -> np.ndarray:
    """Points nearer than ``reach`` to the crack ``[-1, 1]``: there some element is not yet a centre
    of dilatation."""
    return np.hypot(np.maximum(np.abs(x) - 1.0, 0.0), y) < reach


def particular_field(x: np.ndarray, y: np.ndarray, rep, body, zeta1: float, potentials: tuple,
                     panels: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(u, sigma, u_,1)`` of the body force alone, (F21)-(F22), at the flattened points: shapes ``(N, 2)``,
    ``(N, 2, 2)`` and ``(N, 2)``; ``potentials`` are the cracked body's part at the same points (their
    ``Z`` and ``W`` give the far sum), ``panels`` the quadrature's panels in ``theta``."""
    radial = body.radial
    nu = radial.nu
    beta = (1.0 - 2.0 * nu) / (1.0 - nu)
    strength = radial.dilatation
    x, y = x.ravel(), y.ravel()
    zv, wv = np.asarray(potentials[0]).ravel(), np.asarray(potentials[2]).ravel()
    with np.errstate(invalid="ignore"):
        psi = 2.0 * beta * strength * math.pi * zv / zeta1                  # sigma22 - sigma11 + 2i sigma12
        disp = (1.0 + nu) * beta * strength * np.conj(-math.pi * wv / zeta1)
        grad = -(1.0 + nu) * beta * strength * math.pi * np.conj(zv) / zeta1  # u1,1 + i u2,1
    s22, s12 = 0.5 * psi.real, 0.5 * psi.imag
    vals = np.stack([-s22, s22, s12, disp.real, disp.imag, grad.real, grad.imag])
    near = in_reach(x, y, radial.reach)
    if near.any():
        a, w = _theta_rule(panels)
        vals[:, near] = radial_line_sums(np.ascontiguousarray(x[near]), np.ascontiguousarray(y[near]), a,
                                         w * rep.opening(a), radial.edges, radial.f_coef, radial.g_coef, strength,
                                         radial.reach, nu)
    s11, s22, s12, u1, u2, d1, d2 = vals
    sigma = np.stack([np.stack([s11, s12], axis=-1), np.stack([s12, s22], axis=-1)], axis=-2)
    return np.stack([u1, u2], axis=-1), sigma, np.stack([d1, d2], axis=-1)


def body_force_density(x: np.ndarray, y: np.ndarray, rep, body, panels: int) -> np.ndarray:
    """The mirrored gap force ``b`` at the flattened points, ``(N, 2)``: the elements' radial forces
    ``-F'`` (F19), zero beyond the reach."""
    radial = body.radial
    a, w = _theta_rule(panels)
    out = radial_line_force(np.ascontiguousarray(x.ravel()), np.ascontiguousarray(y.ravel()), a, w * rep.opening(a),
                            radial.edges, radial.fp_coef, radial.reach)
    return out.T


def gradients(x: np.ndarray, y: np.ndarray, sol, rep, panels: int) -> tuple:
    """``(s11, s22, s12, 2 mu u1,1, 2 mu u2,1)`` of the whole field at the flattened points, as
    :func:`quasistatic.planefield._gradients` gives them for the cracked body's part."""
    p = sol.params
    x, y = x.ravel(), y.ravel()
    pots = face_potentials(sol.model, p, sol.sign)(rep, planefield.points(x, y))
    s11, s22, s12, g11, g21 = planefield._gradients(y, pots, p.nu, p.sigma)
    _, sigma, grad = particular_field(x, y, rep, sol.body_force, p.zeta1, pots, panels)
    two_mu = 1.0 / (1.0 + p.nu)
    return (s11 + sigma[:, 0, 0], s22 + sigma[:, 1, 1], s12 + sigma[:, 0, 1], g11 + two_mu * grad[:, 0],
            g21 + two_mu * grad[:, 1])


def body_force_field(x, y, sol, rep, panels: int) -> planefield.PlaneField:
    """The whole field of the body-force solution ``sol`` from its representation ``rep`` (its own or a
    coarser one), with the quadrature of ``panels``: the cracked body's part plus the body force's."""
    p = sol.params
    x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
    z = planefield.points(x, y)
    pots = face_potentials(sol.model, p, sol.sign)(rep, z)
    out = planefield.field_from_potentials(x, y, pots, p.nu, p.sigma)
    u, sigma, _ = particular_field(x, y, rep, sol.body_force, p.zeta1, pots, panels)
    u = out.u + u.reshape(out.u.shape)
    return out._replace(u=u, sigma=out.sigma + sigma.reshape(out.sigma.shape),
                        deformed=np.stack([x, y], axis=-1) + u)


def field_panels(sol) -> int:
    """The quadrature's panels in ``theta`` for the field of ``sol``: none wider than half the potential's
    range (:func:`quasistatic.methods.bodyforce.panels_for` without the solver's floor of ``2 R``, which
    serves its collocation, not the smooth sum over the elements)."""
    return panels_for(sol.body_force, 0)


def _disc_rule(radius: float, order: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Points ``(x, y)`` and weights of ``dA`` on the disc of ``radius`` about the tip ``(1, 0)``: ``rho =
    radius v^2`` (``order`` Gauss-Legendre points in ``v``, against the tip's ``rho^-1/2``), and in the
    angle panels graded by 2 toward the line on both sides (down to ``pi/128``, where the body force
    sits in a layer of the potential's range), ``order/4`` points each."""
    g, w = np.polynomial.legendre.leggauss(order)
    v, wv = 0.5 * (g + 1.0), 0.5 * w
    grade = 2.0 ** -np.arange(1, 8)
    edges = math.pi * np.unique(np.concatenate([[0.0, 1.0], grade, 1.0 - grade]))
    ga, wa = np.polynomial.legendre.leggauss(max(order // 4, 4))
    mid, half = 0.5 * (edges[1:] + edges[:-1]), 0.5 * np.diff(edges)
    th, wt = (mid[:, None] + half[:, None] * ga).ravel(), (half[:, None] * wa).ravel()
    theta, wtheta = np.concatenate([-th[::-1], th]), np.concatenate([wt[::-1], wt])
    rho = radius * v[:, None] ** 2
    weight = (wv * 2.0 * radius * v * radius * v**2)[:, None] * wtheta           # d rho = 2 r v dv, times rho
    return (1.0 + rho * np.cos(theta)).ravel(), (rho * np.sin(theta)).ravel(), weight.ravel()


#: Gauss-Legendre points in the radius of :func:`_disc_rule` (the estimate takes half)
DISC_ORDER = 32


def j_parts(sol, rep, panels: int, radius: float, points: int = 800, disc: int = DISC_ORDER) -> dict:
    """Rice's J about the tip ``x = 1`` with the body force (docs/planefield.md, (F23)): the contour's
    ``bulk`` part of the whole field, the ``faces`` part of the model (:meth:`quasistatic.Solution.j_integral`,
    with the whole field's ``u1,1`` in the curvature model's shear work), and the ``body`` part, the
    area integral ``int_{r < radius} b . u,1 dA`` over the disc about the tip (:func:`_disc_rule` of
    order ``disc``).  From ``div (w e1 - sigma^T u,1) = b . u,1`` the ``total = bulk + faces - body`` is the
    same on every circle: the tip's flux."""
    p = sol.params
    at = lambda x, y, z: gradients(np.asarray(x, float), np.asarray(y, float), sol, rep, panels)
    bulk = planefield.contour_j_from(at, p.nu, radius, points)
    faces = p.gamma0 * float(rep.slope(np.array(1.0 - radius))) ** 2 if sol.model != "lefm" else 0.0
    if sol.model == "curvature":
        faces += planefield.shear_work_from(at, rep.shear, sol.sign * p.gamma1, p.nu, radius)
    x, y, weight = _disc_rule(radius, disc)
    *_, g11, g21 = gradients(x, y, sol, rep, panels)
    b = body_force_density(x, y, rep, sol.body_force, panels)
    two_mu = 1.0 / (1.0 + p.nu)
    body = float(np.sum(weight * (b[:, 0] * g11 + b[:, 1] * g21)) / two_mu)
    return {"bulk": bulk, "faces": faces, "body": body, "total": bulk + faces - body}
