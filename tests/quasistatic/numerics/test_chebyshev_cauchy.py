"""Cauchy integrals of Chebyshev face data (docs/planefield.md (F10)-(F11)): the closed forms in
the Joukowski variable against mpmath's quadrature at 30 digits, near the cut, near a tip and far
away; Plemelj's limits against the Hilbert transforms (3.46)-(3.47); compiled and numpy sums alike."""

import math

import mpmath as mp
import numpy as np
import pytest

from quasistatic.numerics import chebyshev_cauchy as cc

POINTS = [0.3 + 0.2j, -0.8 + 0.01j, 1.0 + 1e-3j, 1.3 - 0.2j, -4.0 + 3.0j, 200.0 + 50.0j]


def mp_cauchy(f, z, weight=None):
    """``(1/pi) int_{-1}^{1} f(t)/(t - z) dt`` by mpmath in ``theta`` (``t = cos theta``), which
    removes the end singularities of the weighted and square-root functions."""
    mp.mp.dps = 30
    zc = mp.mpc(z)

    def integrand(th):
        t = mp.cos(th)
        return f(th) * mp.sin(th) / (t - zc) if weight is None else f(th) / (t - zc)
    return complex(mp.quad(integrand, mp.linspace(0, mp.pi, 9)) / mp.pi)


@pytest.mark.parametrize("z", POINTS)
def test_sines_and_weighted_chebyshev_functions_are_powers_of_the_joukowski_variable(z):
    """(F10): ``C[sin n theta] = -zeta^n``, ``C[T_n / sqrt(1 - t^2)] = -zeta^n / s`` for n = 1..7,
    to 1e-13 relative to the largest term (the quadrature's own accuracy)."""
    s, zeta = cc.joukowski(np.array([z]))
    for n in (1, 2, 5, 7):
        ref_sin = mp_cauchy(lambda th, n=n: mp.sin(n * th), z)
        ref_w = mp_cauchy(lambda th, n=n: mp.cos(n * th), z, weight=True)   # T_n / sin(theta) * sin(theta) dtheta
        assert abs(-zeta[0] ** n - ref_sin) <= 1e-13 * max(1.0, abs(ref_sin))
        assert abs(-zeta[0] ** n / s[0] - ref_w) <= 1e-13 * max(1.0, abs(ref_w))


@pytest.mark.parametrize("z", POINTS)
def test_the_n_equals_1_function_g_and_its_derivative_are_mpmaths_cauchy_integrals(z):
    """(F11) for ``g = pi t/4 - arcsin(t)/2``: the value against quadrature, the derivative against
    quadrature of ``g'`` (by parts, ``g(+-1) = 0``), to 1e-13 absolute (``C[g]`` falls like ``z^-2``)."""
    s, _ = cc.joukowski(np.array([z]))
    value, slope = cc.g_cauchy(np.array([z]), s)
    ref = mp_cauchy(lambda th: mp.pi * mp.cos(th) / 4 - mp.asin(mp.cos(th)) / 2, z)
    ref_d = mp_cauchy(lambda th: mp.pi / 4 - 1 / (2 * mp.sin(th)), z)
    assert abs(value[0] - ref) <= 1e-13 and abs(slope[0] - ref_d) <= 1e-13


def test_upper_face_limits_are_the_hilbert_transforms_of_the_text():
    """Plemelj on the upper face: ``Re C[sin n theta] = H[sqrt(1-t^2) U_{n-1}] = -T_n`` and
    ``Re C[T_n/sqrt(1-t^2)] = U_{n-1}`` (3.46)-(3.47), ``Im C = f``."""
    x = np.linspace(-0.9, 0.9, 7)
    s, zeta = cc.joukowski(x + 1e-150j)
    th = np.arccos(x)
    for n in (1, 4, 9):
        assert np.allclose((-zeta**n).real, -np.cos(n * th), atol=1e-14)
        assert np.allclose((-zeta**n).imag, np.sin(n * th), atol=1e-14)
        assert np.allclose((-zeta**n / s).real, np.sin(n * th) / np.sin(th), atol=1e-13)
        assert np.allclose((-zeta**n / s).imag, np.cos(n * th) / np.sin(th), atol=1e-13)


def test_power_sums_truncated_per_point_are_the_full_sums_and_numpys_alike(monkeypatch):
    """The compiled sums stop where the tail's bound passes 1e-17 of the largest coefficient; on
    points from the faces to far away they are the full numpy sums to rounding."""
    from quasistatic.numerics import linalg
    rng = np.random.default_rng(3)
    coef = rng.standard_normal((3, 301)) / np.arange(1, 302) ** 2
    coef[1, 0::2] = 0.0                     # one odd row
    coef[2, 1::2] = 0.0                     # one even row
    z = np.concatenate([np.linspace(-0.99, 0.99, 11) + 1e-9j, [1.5 + 0.5j, 3.0j, -40.0 + 1.0j, 1e5 + 0.0j]])
    _, zeta = cc.joukowski(z)
    fast = cc.power_sums(zeta, coef)
    monkeypatch.setattr(linalg, "_compiled", False)
    slow = cc.power_sums(zeta, coef)
    direct = coef @ (zeta[None, :] ** np.arange(coef.shape[1])[:, None])
    assert np.abs(fast - slow).max() <= 1e-14 and np.abs(slow - direct).max() <= 1e-13


def test_polynomials_by_legendre_projection_are_quadratures_cauchy_integral():
    """``chebyshev_to_legendre`` is exact for the polynomial and :func:`polynomial_cauchy` its
    Cauchy integral and its derivative ``(1/pi) int f/(t - z)^2`` (against mpmath)."""
    cheb = np.array([0.0, 0.7, 0.0, -0.2, 0.0, 0.05])
    lc = cc.chebyshev_to_legendre(cheb)
    x = np.linspace(-1, 1, 9)
    assert np.allclose(np.polynomial.legendre.legval(x, lc), np.polynomial.chebyshev.chebval(x, cheb), atol=1e-15)
    for z in (0.2 + 0.1j, 1.01 + 0.0j, -3.0 + 2.0j):
        c, d, _ = cc.polynomial_cauchy(np.array([z]), lc)
        poly = lambda th: sum(a * mp.cos(k * th) for k, a in enumerate(cheb))
        ref = mp_cauchy(poly, z)
        zc = mp.mpc(z)
        ref_d = mp_cauchy(lambda th, p=poly, zc=zc: p(th) / (mp.cos(th) - zc), z)   # (1/pi) int p/(t - z)^2
        assert abs(c[0] - ref) <= 1e-13 and abs(d[0] - ref_d) <= 1e-12 * max(1.0, abs(ref_d))
    assert math.isclose(float(cc.polynomial_cauchy(np.array([1e8 + 0j]), lc)[0][0].real), 0.0, abs_tol=1e-16)
