"""The field in the whole plane of several cracks on one line (issues 27 and 28; docs/collinear.md,
"The field").

The faces carry no shear traction (LEFM, constant tension), so as for one crack
(:mod:`quasistatic.planefield`, (F1)-(F2)) one Westergaard function gives the field, now the sum of
every crack's Cauchy integrals of its face data::

    Z(z) = (zeta1/pi) sum_m int_m phi(t)/(t - z) dt,   W(z) = (zeta1/pi) sum_m int_m u2(t)/(t - z) dt.

LEFM, the weighted Chebyshev series (Q1) of crack ``m`` (``t = c + a s``, ``zeta = (z - c)/a``,
``R = sqrt(zeta - 1) sqrt(zeta + 1)`` with the cut on the crack, ``rho = 1/(zeta + R)``), in closed form
(Q10)::

    Z_m = -zeta1 sum_j c_j rho^j / R,   Z_m' = (zeta1/a) sum_j c_j rho^j (j/R^2 + zeta/R^3),
    W_m = zeta1 a sum_j (c_j/j) rho^j

from ``(1/pi) int T_j/(w (s - zeta)) = -rho^j/R`` and ``(1/pi) int sqrt(1 - s^2) U_{j-1}/(s - zeta) =
-rho^j`` (one crack: Griffith's ``Z = sigma (z/R - 1)``).  Constant tension, the hp elements of every
crack by :func:`quasistatic.planefield._element_sums` (Legendre functions of the second kind), and
each tip's enrichment by the moments of :func:`quasistatic.planefield._tip_moments` (Q11).

A periodic row (Q12): the kernel ``1/(t - z)`` becomes ``(pi/W) cot(pi (t - z)/W)``, the images summed
in pairs.  ``Z`` is periodic, so ``z`` is first moved by a multiple of ``W`` into the window of the
cell; near the line (``|Im z| <= W``) the images at ``0, +-W, +-2W`` are taken by the closed forms
above and the rest of the kernel, (Q3)'s ``R``, by quadrature of the face data against its Taylor
series (``|t - z| < 1.5 W < 3 W`` there); farther off, the whole kernel, which is smooth on the cracks.
"""

from __future__ import annotations

import math

import numpy as np

from .loadpotentials import share_potentials
from .methods.collinear_lefm import IMAGES, periodic_remainder, periodic_remainder_slope
from .models.line_loads import LocalLoad
from .planefield import BLOCK, _element_sums, _tip_moments


def loaded_potentials(rep, zeta1: float, z: np.ndarray) -> tuple:
    """``(Z, Z', W)`` of :class:`~quasistatic.methods.collinear_lefm.LoadedChebyshevCracks` at ``z``
    (Q25): each crack's isolated part under its share (:func:`quasistatic.loadpotentials.share_potentials`
    on the crack mapped to the unit one: ``Z(z) = Z_1((z - c)/a)``, ``Z' = Z_1'/a``, ``W = a W_1``, a
    force over ``a``) and the correction's series (Q10)."""
    zz = np.asarray(z, dtype=complex).ravel()
    big_z, d_z, w = chebyshev_potentials(rep.correction, zeta1, zz)
    for k, crack in enumerate(rep.cracks.cracks):
        share = rep.shares[k]
        if share.empty:
            continue
        a = crack.half_length
        unit = LocalLoad(tuple((t, p / a) for t, p in share.forces), share.pieces)
        zv, dz, wv = share_potentials(unit, (zz - crack.centre) / a)
        big_z, d_z, w = big_z + zv, d_z + dz / a, w + a * wv
    return big_z, d_z, w


def chebyshev_potentials(rep, zeta1: float, z: np.ndarray) -> tuple:
    """``(Z, Z', W)`` of :class:`~quasistatic.methods.collinear_lefm.ChebyshevCracks` at ``z`` (Q10)."""
    zz = np.asarray(z, dtype=complex).ravel()
    out = np.zeros((3, zz.size), dtype=complex)
    j = np.arange(1, rep.resolution + 1)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for k, crack in enumerate(rep.cracks.cracks):
            a = crack.half_length
            zeta = (zz - crack.centre) / a
            root = np.sqrt(zeta - 1.0) * np.sqrt(zeta + 1.0)
            rho = 1.0 / (zeta + root)
            powers = rho[:, None] ** j[None, :]                        # (points, terms)
            c = rep.coef[k]
            out[0] += -zeta1 * (powers @ c) / root
            out[1] += (zeta1 / a) * (powers @ (c * j) / root**2 + zeta * (powers @ c) / root**3)
            out[2] += zeta1 * a * (powers @ (c / j))
    return out[0], out[1], out[2]


def _crack_integrals(rep, k: int, zz: np.ndarray) -> tuple:
    """``int_k f/(t - z)`` for ``f = phi`` and ``f = u2`` of one hp crack, and the first differentiated."""
    c = rep.cracks.cracks[k]
    mesh, coef, ucoef, (c_left, c_right) = rep.pieces(k)
    h, mid = mesh.h, mesh.middle
    w = (zz[None, :] - mid[:, None]) / h[:, None]                   # (elements, points)
    pcoef = np.vstack([coef, np.zeros((1, coef.shape[1]))])
    i_phi, d_phi, i_u = _element_sums(w, h, pcoef, ucoef, zz.size)
    rho = float(2.0 * h[0])
    quarter = 0.25 * rho * rho
    # the right tip's v = s ln(s/rho), s = right - t: phi gets -c rho K1(y), y = (right - z)/rho; its
    # opening -c (rho^2/4 + F(s)) on the last element, F = s^2 ln(s/rho)/2 - s^2/4 (Q11)
    y = (c.right - zz) / rho
    k1, dk1, k2, m2 = _tip_moments(y)
    i_phi = i_phi - c_right * rho * k1
    d_phi = d_phi + c_right * dk1
    i_u = i_u - c_right * quarter * np.log((c.right - zz) / (c.right - rho - zz)) + c_right * rho * rho * (
        0.5 * k2 - 0.25 * m2)
    # the left tip's v = s ln(s/rho), s = t - left: phi gets c rho K1(y'), y' = (z - left)/rho; its
    # opening c F(s) on the first element and c F(rho) = -c rho^2/4 from there to the right tip
    y = (zz - c.left) / rho
    k1, dk1, k2, m2 = _tip_moments(y)
    i_phi = i_phi + c_left * rho * k1
    d_phi = d_phi + c_left * dk1
    i_u = i_u + c_left * rho * rho * (0.5 * k2 - 0.25 * m2) - c_left * quarter * np.log(
        (c.right - zz) / (c.left + rho - zz))
    return i_phi, d_phi, i_u


def hp_potentials(rep, zeta1: float, z: np.ndarray) -> tuple:
    """``(Z, Z', W)`` of :class:`~quasistatic.methods.collinear_hp.HpCracks` at ``z``, in blocks."""
    zz = np.asarray(z, dtype=complex).ravel()
    out = np.zeros((3, zz.size), dtype=complex)
    scale = zeta1 / math.pi
    for lo in range(0, zz.size, BLOCK):
        part = zz[lo:lo + BLOCK]
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            for k in range(rep.cracks.count):
                out[:, lo:lo + BLOCK] += scale * np.stack(_crack_integrals(rep, k, part))
    return out[0], out[1], out[2]


def _face_nodes(rep, lefm: bool) -> tuple:
    """Quadrature of every crack's face data against a kernel analytic on the cracks: nodes ``t``
    and the weighted values ``w phi`` and ``w u2``, so that ``int f K(t - z) dt = sum w f K(t - z)``.
    LEFM: Gauss-Chebyshev with ``terms + 32`` nodes of ``f sqrt(1 - s^2)``, a trigonometric polynomial
    in ``theta`` ((Q1): exact for the series part).  Tension: Gauss-Legendre with ``p + 16`` nodes per
    element (exact for the polynomial pieces; the tips' ``s ln s`` on elements of the mesh's finest
    size)."""
    t, wphi, wu = [], [], []
    if lefm:
        q = rep.resolution + 32
        theta = (2.0 * np.arange(1, q + 1) - 1.0) * math.pi / (2.0 * q)
        j = np.arange(1, rep.resolution + 1)
        for k, c in enumerate(rep.cracks.cracks):
            weight = c.half_length * math.pi / q
            t.append(c.centre + c.half_length * np.cos(theta))
            wphi.append(weight * (np.cos(np.outer(theta, j)) @ rep.coef[k]))
            wu.append(-weight * c.half_length * (np.sin(np.outer(theta, j)) / j) @ rep.coef[k] * np.sin(theta))
    else:
        g, w = np.polynomial.legendre.leggauss(rep.p + 16)
        for k in range(rep.cracks.count):
            mesh = rep.pieces(k)[0]
            nodes = (mesh.middle[:, None] + mesh.h[:, None] * g[None, :]).ravel()
            weight = (mesh.h[:, None] * w[None, :]).ravel()
            t.append(nodes)
            wphi.append(weight * rep.slope(k, nodes))
            wu.append(weight * rep.opening(k, nodes))
    return np.concatenate(t), np.concatenate(wphi), np.concatenate(wu)


def row_potentials(rep, zeta1: float, z: np.ndarray, lefm: bool, loaded: bool = False) -> tuple:
    """``(Z, Z', W)`` of a periodic row at ``z`` (Q12; the module docstring).  ``loaded``: an LEFM row
    under a face load (:class:`~quasistatic.methods.collinear_lefm.LoadedChebyshevCracks`, (Q25)): the
    images by :func:`loaded_potentials`, the correction's face data by its nodes, and the isolated
    parts' share of the kernel by :func:`_isolated_row_terms`."""
    base = loaded_potentials if loaded else chebyshev_potentials if lefm else hp_potentials
    period = rep.cracks.period
    cracks = rep.cracks.cracks
    middle = 0.5 * (cracks[0].left + cracks[-1].right)
    zz = np.asarray(z, dtype=complex).ravel()
    z0 = zz - np.round((zz.real - middle) / period) * period
    t, wphi, wu = _face_nodes(rep.correction if loaded else rep, lefm)
    out = np.zeros((3, zz.size), dtype=complex)
    scale = zeta1 / math.pi
    near = np.abs(z0.imag) <= period
    if near.any():
        zn = z0[near]
        images = sum(np.stack(base(rep, zeta1, zn - m * period)) for m in range(-IMAGES, IMAGES + 1))
        for lo in range(0, zn.size, BLOCK):
            part = slice(lo, lo + BLOCK)
            d = t[None, :] - zn[part, None]
            r, dr = periodic_remainder(d, period), periodic_remainder_slope(d, period)
            images[0, part] += scale * (r @ wphi)
            images[1, part] -= scale * (dr @ wphi)
            images[2, part] += scale * (r @ wu)
        out[:, near] = images
    far = ~near
    if far.any():
        zf = z0[far]
        for lo in range(0, zf.size, BLOCK):
            part = np.flatnonzero(far)[lo:lo + BLOCK]
            arg = math.pi * (t[None, :] - zf[lo:lo + BLOCK, None]) / period
            with np.errstate(over="ignore", invalid="ignore"):
                cot = (math.pi / period) / np.tan(arg)
                csc2 = (math.pi / period) ** 2 / np.sin(arg) ** 2
            csc2 = np.where(np.isfinite(csc2), csc2, 0.0)
            out[0, part] = scale * (cot @ wphi)
            out[1, part] = scale * (csc2 @ wphi)
            out[2, part] = scale * (cot @ wu)
    if loaded:
        for mask, whole in ((near, False), (far, True)):
            if mask.any():
                out[:, mask] += _isolated_row_terms(rep, zeta1, z0[mask], whole)
    return out[0], out[1], out[2]


def _isolated_row_terms(rep, zeta1: float, z: np.ndarray, whole: bool) -> np.ndarray:
    """The isolated parts' share of a loaded LEFM row's ``(Z, Z', W)`` beyond what :func:`loaded_potentials`
    takes at the images ``0, +-W, +-2W``: near the line the remainder ``R`` (Q3), far from it
    (``whole``) the whole kernel ``K = (pi/W) cot(pi d/W)``, both smooth on the cracks; by parts
    (``u2 = 0`` at the tips) against the closed-form openings, ``Z = -(zeta1/pi) int K'(t - z) u2``,
    ``Z' = (zeta1/pi) int K''(t - z) u2``, ``W = (zeta1/pi) int K(t - z) u2``, each by the sine moments of
    (Q23) (:func:`quasistatic.methods.collinear_lefm.against_openings`: no force's logarithm is
    integrated)."""
    from .methods.collinear_lefm import against_openings, periodic_remainder_curvature
    period, scale = rep.cracks.period, zeta1 / math.pi
    if whole:
        c = math.pi / period
        kernels = (lambda d: c / np.tan(c * d), lambda d: -c * c / np.sin(c * d) ** 2,
                   lambda d: 2.0 * c**3 * np.cos(c * d) / np.sin(c * d) ** 3)
    else:
        kernels = (lambda d: periodic_remainder(d, period), lambda d: periodic_remainder_slope(d, period),
                   lambda d: periodic_remainder_curvature(d, period))
    value, slope, curvature = (
        against_openings(rep.cracks, rep.shares, lambda t, k=k: k(t[None, :] - z[:, None]), rep.nu) for k in kernels)
    return np.stack([-scale * slope, scale * curvature, scale * value])
