"""Sums of radial plane-strain fields over sources on a line, compiled (docs/planefield.md, (F21)).

A source at ``(a, 0)`` of weight ``q`` has, at ``d = (x - a, y)``, ``r = |d|``, the field::

    sigma_ij = q [A(r) delta_ij + B(r) d_i d_j / r^2],    u_i = q c g(r) d_i,
    A = nu' F + beta g,   B = beta (F - 2 g),   c = (1 + nu) beta,                      (F20)

with ``nu' = nu/(1-nu)``, ``beta = (1-2nu)/(1-nu)`` and two radial functions tabulated as piecewise
Chebyshev series on ``[0, reach]``: ``F`` and ``g``.  Beyond ``reach`` ``F = 0`` and ``g = D / r^2``
(a centre of dilatation of strength ``D``).  The points are shared among numba's threads; each
point's sum runs over the sources in one fixed order, so the result does not depend on the number
of threads.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange


@njit(cache=True)
def _chebyshev(edges, coef, r):
    """The piecewise Chebyshev series ``coef`` (panels, degree) at ``0 <= r <= edges[-1]`` (Clenshaw)."""
    j = np.searchsorted(edges, r, side="right") - 1
    j = min(max(j, 0), edges.size - 2)
    lo, hi = edges[j], edges[j + 1]
    t = (2.0 * r - lo - hi) / (hi - lo)
    t = min(max(t, -1.0), 1.0)
    b1 = 0.0
    b2 = 0.0
    for k in range(coef.shape[1] - 1, 0, -1):
        b1, b2 = 2.0 * t * b1 - b2 + coef[j, k], b1
    return t * b1 - b2 + coef[j, 0]


@njit(parallel=True, cache=True)
def radial_line_sums(px, py, sources, weights, edges, f_coef, g_coef, dilatation, reach, nu):
    """``(sigma11, sigma22, sigma12, u1, u2, u1,1, u2,1)`` at the points ``(px, py)`` of the sources at
    ``(sources[k], 0)`` with weights ``weights[k]``, (F20); the gradient from ``g' = (F - 2 g) / r``:
    ``u_i,1 = c [(F - 2 g) d_1 d_i / r^2 + g delta_i1]``."""
    n = px.size
    out = np.zeros((7, n))
    nup = nu / (1.0 - nu)
    beta = (1.0 - 2.0 * nu) / (1.0 - nu)
    c = (1.0 + nu) * beta
    reach2 = reach * reach
    for i in prange(n):
        x, y = px[i], py[i]
        a11 = 0.0
        a22 = 0.0
        a12 = 0.0
        b1 = 0.0
        b2 = 0.0
        d11 = 0.0
        d21 = 0.0
        for k in range(sources.size):
            dx = x - sources[k]
            r2 = dx * dx + y * y
            q = weights[k]
            if r2 >= reach2:
                f = 0.0
                g = dilatation / r2
                amp = beta * g
            else:
                r = np.sqrt(r2)
                f = _chebyshev(edges, f_coef, r)
                g = _chebyshev(edges, g_coef, r)
                amp = nup * f + beta * g
            if r2 > 0.0:
                bb = beta * (f - 2.0 * g) / r2
                a11 += q * (amp + bb * dx * dx)
                a22 += q * (amp + bb * y * y)
                a12 += q * bb * dx * y
                slope = c * (f - 2.0 * g) * dx / r2
                d11 += q * (slope * dx + c * g)
                d21 += q * slope * y
            else:
                a11 += q * amp
                a22 += q * amp
                d11 += q * c * g
            b1 += q * c * g * dx
            b2 += q * c * g * y
        out[0, i] = a11
        out[1, i] = a22
        out[2, i] = a12
        out[3, i] = b1
        out[4, i] = b2
        out[5, i] = d11
        out[6, i] = d21
    return out


@njit(parallel=True, cache=True)
def radial_line_force(px, py, sources, weights, edges, fp_coef, reach):
    """The body force ``(b1, b2)`` at the points of the sources' radial forces ``f = -F'(r)`` along
    ``e_r`` (zero beyond ``reach``); ``fp_coef`` the tabulated ``F'``."""
    n = px.size
    out = np.zeros((2, n))
    reach2 = reach * reach
    for i in prange(n):
        x, y = px[i], py[i]
        b1 = 0.0
        b2 = 0.0
        for k in range(sources.size):
            dx = x - sources[k]
            r2 = dx * dx + y * y
            if 0.0 < r2 < reach2:
                r = np.sqrt(r2)
                f = -_chebyshev(edges, fp_coef, r) * weights[k] / r
                b1 += f * dx
                b2 += f * y
        out[0, i] = b1
        out[1, i] = b2
    return out
