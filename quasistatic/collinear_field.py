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
each tip's enrichment by the moments of :func:`quasistatic.planefield._tip_moments` (Q11).  A periodic
row is not summed here (its images do not converge absolutely): refused.
"""

from __future__ import annotations

import math

import numpy as np

from .planefield import BLOCK, _element_sums, _tip_moments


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
