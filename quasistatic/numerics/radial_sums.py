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
    """``(sigma11, sigma22, sigma12, u1, u2)`` at the points ``(px, py)`` of the sources at
    ``(sources[k], 0)`` with weights ``weights[k]``, (F20)."""
    n = px.size
    s11 = np.zeros(n)
    s22 = np.zeros(n)
    s12 = np.zeros(n)
    u1 = np.zeros(n)
    u2 = np.zeros(n)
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
        for k in range(sources.size):
            dx = x - sources[k]
            r2 = dx * dx + y * y
            q = weights[k]
            if r2 >= reach2:
                g = dilatation / r2
                amp = beta * g
                bb = -2.0 * amp / r2
                a11 += q * (amp + bb * dx * dx)
                a22 += q * (amp + bb * y * y)
                a12 += q * bb * dx * y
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
                else:
                    a11 += q * amp
                    a22 += q * amp
            b1 += q * c * g * dx
            b2 += q * c * g * y
        s11[i] = a11
        s22[i] = a22
        s12[i] = a12
        u1[i] = b1
        u2[i] = b2
    return s11, s22, s12, u1, u2
