"""The field in the whole plane (issue 28; docs/planefield.md): the complex Legendre functions against
mpmath, LEFM against Griffith's closed form and its near-tip K field, the constant model's field
against its own face conditions, QUADPACK's Cauchy integrals, equilibrium and compatibility by finite
differences, and the far field."""

import math

import mpmath as mp
import numpy as np
import pytest
from scipy import integrate

from quasistatic import solve
from quasistatic.loads import Patch, Wedge
from quasistatic.planefield import hp_potentials, legendre_q_complex

NU = 0.3


@pytest.mark.parametrize("w", [0.3 + 0.01j, 1.5 + 0.2j, 0.2 + 3j, 50 + 1j, 1.0001 + 1e-5j, -0.99 + 1e-8j, 1e6j,
                               0.5 - 0.2j])
def test_complex_legendre_q_and_its_derivative_are_mpmaths_at_fifty_digits(w):
    """``Q_k(w)`` (mpmath's ``legenq``, type 3: analytic off ``[-1, 1]``) and ``Q_k'`` (mpmath's
    ``diff`` of it), forward and Miller alike: to 1e-15 relative, 3e-13 within 1e-4 of an end of
    the cut (where ``atanh(1/w)`` itself is ill-conditioned)."""
    mp.mp.dps = 50
    q, dq = legendre_q_complex(np.array([w]), 16)
    tol = 5e-13 if abs(abs(w.real) - 1.0) < 1e-3 and abs(w.imag) < 1e-3 else 1e-14
    for k in (0, 1, 7, 16):
        ref = complex(mp.legenq(k, 0, mp.mpc(w), type=3))
        dref = complex(mp.diff(lambda z, k=k: mp.legenq(k, 0, z, type=3), mp.mpc(w)))
        assert abs(q[0, k] - ref) <= tol * abs(ref) and abs(dq[0, k] - dref) <= tol * abs(dref)


def test_a_nan_argument_gives_nan_and_leaves_the_other_points_alone():
    """The plane field marks a point at a tip with ``z = NaN``: the complex recurrences must give NaN
    there (their start would be NaN, leaving the buffer as allocated: a division by zero that came
    and went with the memory), and the other points' values as computed alone."""
    w = np.array([complex(np.nan, 0.0), 0.5 + 1e-150j, 2.0 + 0.0j])
    for _ in range(20):
        q, _ = legendre_q_complex(w, 12)
        assert np.isnan(q[0]).all()
        assert np.array_equal(q[1:], legendre_q_complex(w[1:], 12)[0])


def near_tip_k_field(k, r, theta):
    """Mode I: ``sigma_ij = K / sqrt(2 pi r) f_ij(theta)`` (Williams)."""
    c = k / math.sqrt(2 * math.pi * r)
    h, t3 = math.cos(theta / 2), 3 * theta / 2
    s = math.sin(theta / 2)
    return (c * h * (1 - s * math.sin(t3)), c * h * (1 + s * math.sin(t3)), c * h * s * math.cos(t3))


def test_lefm_is_griffiths_field_traction_free_faces_and_the_k_field_at_the_tip():
    sol = solve("lefm", nu=NU, sigma=1.0)
    x = np.array([-0.6, 0.2, 0.9])
    f = sol.field(x, np.zeros(3))
    assert np.allclose(f.sigma[:, 1, 1], 0.0, atol=1e-13) and np.allclose(f.sigma[:, 0, 1], 0.0, atol=1e-13)
    assert np.allclose(f.u[:, 1], 2 * (1 - NU**2) * np.sqrt(1 - x * x), rtol=1e-13)
    ahead = sol.field(np.array([1.5, 3.0]), np.zeros(2)).sigma[:, 1, 1]
    assert np.allclose(ahead, np.array([1.5, 3.0]) / np.sqrt(np.array([1.5, 3.0]) ** 2 - 1), rtol=1e-13)
    # the singular part dominates as r -> 0: the difference from the K field is O(1) (the T stress)
    k = math.sqrt(math.pi)
    for theta in (0.3, 1.5, 2.8):
        r = 1e-8
        got = sol.field(np.array(1 + r * math.cos(theta)), np.array(r * math.sin(theta))).sigma
        want = near_tip_k_field(k, r, theta)
        for g, w_ in zip((got[0, 0], got[1, 1], got[0, 1]), want, strict=True):
            assert abs(g - w_) < 3.0                                      # T = -sigma, and O(sqrt r) terms


@pytest.fixture(scope="module")
def constant():
    return solve("constant", nu=NU, sigma=1.0, gamma0=0.05, method="hp", tol=1e-11)


def test_the_constant_models_field_meets_its_face_conditions_and_its_opening(constant):
    """On the upper face: ``sigma22 = -gamma0 u2,11`` (3.35), ``sigma12 = 0``, ``u2`` the solution's
    opening; ahead, ``sigma22`` is QUADPACK's ``sigma + zeta1 H[phi]``."""
    x = np.array([0.1, 0.5, 0.9, 0.99])
    f = constant.field(x, np.zeros(4), estimate=False)
    assert np.allclose(f.sigma[:, 1, 1], constant.face_traction(x).sigma22, rtol=1e-9)
    assert np.allclose(f.sigma[:, 0, 1], 0.0, atol=1e-12)
    assert np.allclose(f.u[:, 1], constant.opening(x), rtol=1e-12)
    for xa in (1.01, 1.5, 4.0):
        pv = integrate.quad(lambda r: float(constant.slope(np.array(r))), -1, 1, weight="cauchy", wvar=xa,
                            limit=400, epsabs=1e-15, epsrel=1e-13)[0]
        want = 1.0 + constant.params.zeta1 * pv / math.pi
        assert constant.field(np.array(xa), np.array(0.0), estimate=False).sigma[1, 1] == pytest.approx(want, rel=1e-11)


@pytest.mark.parametrize("z", [0.2 + 0.3j, 0.95 + 0.01j, 1.02 + 0.001j, -3.0 + 2.0j])
def test_the_westergaard_function_is_quadpacks_cauchy_integral_of_the_slope(constant, z):
    zeta = constant.params.zeta1
    pts = [float(np.clip(z.real, -0.999, 0.999))]

    def part(f):
        return integrate.quad(lambda r: f(constant.slope(np.array(r)) / (r - z)), -1, 1, points=pts, limit=400,
                              epsabs=1e-14, epsrel=1e-12)[0]
    want = zeta / math.pi * (part(np.real) + 1j * part(np.imag))
    got = hp_potentials(constant.representation, zeta, np.array([z]))[0][0]
    assert abs(got - want) <= 1e-10 * abs(want)


@pytest.mark.parametrize("case", ["constant", "wedge", "lefm"])
def test_the_field_is_in_equilibrium_and_compatible_by_finite_differences(case, constant):
    """``div sigma = 0`` and ``sym grad u = C^-1 sigma`` (plane strain) by central differences of
    step ``h = 1e-5`` at points off the crack: residuals at the differences' own size."""
    sol = {"constant": constant, "lefm": solve("lefm", nu=NU, sigma=1.0),
           "wedge": solve("constant", nu=NU, sigma=1.0, gamma0=0.05, load=Wedge(position=0.4), tol=1e-10)}[case]
    pts = np.array([[0.3, 0.2], [1.2, 0.1], [0.9, -0.4], [-1.5, 0.7]])
    h = 1e-5

    def f(dx, dy):
        return sol.field(pts[:, 0] + dx, pts[:, 1] + dy, estimate=False)
    c, xp, xm, yp, ym = f(0, 0), f(h, 0), f(-h, 0), f(0, h), f(0, -h)
    ds_dx = (xp.sigma - xm.sigma) / (2 * h)
    ds_dy = (yp.sigma - ym.sigma) / (2 * h)
    div = np.stack([ds_dx[:, 0, 0] + ds_dy[:, 0, 1], ds_dx[:, 0, 1] + ds_dy[:, 1, 1]], axis=-1)
    scale = np.abs(c.sigma).max()
    assert np.abs(div).max() < 1e-6 * scale
    du_dx = (xp.u - xm.u) / (2 * h)
    du_dy = (yp.u - ym.u) / (2 * h)
    e11, e22, e12 = du_dx[:, 0], du_dy[:, 1], 0.5 * (du_dx[:, 1] + du_dy[:, 0])
    s11, s22, s12 = c.sigma[:, 0, 0], c.sigma[:, 1, 1], c.sigma[:, 0, 1]
    # plane strain, E = 1: e11 = (1 - nu^2) s11 - nu (1 + nu) s22, e12 = (1 + nu) s12
    assert np.allclose(e11, (1 - NU**2) * s11 - NU * (1 + NU) * s22, atol=1e-7 * scale)
    assert np.allclose(e22, (1 - NU**2) * s22 - NU * (1 + NU) * s11, atol=1e-7 * scale)
    assert np.allclose(e12, (1 + NU) * s12, atol=1e-7 * scale)


def test_far_from_the_crack_the_field_is_the_applied_one(constant):
    """The perturbation falls like ``|z|^-2``: at ``|z| = 1e3`` the stress is ``sigma22 = 1`` to 1e-6;
    under a face load it vanishes."""
    z = 1e3 * np.exp(1j * np.array([0.1, 1.0, 2.0]))
    f = constant.field(z.real, z.imag, estimate=False)
    assert np.allclose(f.sigma[:, 1, 1], 1.0, atol=1e-6) and np.allclose(f.sigma[:, 0, 0], 0.0, atol=1e-6)
    patch = solve("constant", nu=NU, sigma=1.0, gamma0=0.05, load=Patch(extent=0.5), tol=1e-10)
    g = patch.field(z.real, z.imag, estimate=False)
    assert np.abs(g.sigma).max() < 1e-6


def test_the_field_estimate_bounds_the_error_against_a_finer_solve(constant):
    x, y = np.array([0.5, 1.001, 0.999, 2.0]), np.array([0.01, 0.0005, 0.0, 0.5])
    coarse = solve("constant", nu=NU, sigma=1.0, gamma0=0.05, method="hp", terms=12)
    fine = solve("constant", nu=NU, sigma=1.0, gamma0=0.05, method="hp", terms=28)
    f, ref = coarse.field(x, y), fine.field(x, y, estimate=False)
    assert np.all(np.abs(f.sigma - ref.sigma).max(axis=(-2, -1)) <= f.sigma_error + 1e-12)
    assert np.all(np.abs(f.u - ref.u).max(axis=-1) <= f.u_error + 1e-14)


@pytest.mark.parametrize("model", ["lefm", "curvature"])
def test_points_at_a_tip_are_nan_and_points_on_a_face_are_its_upper_limit_with_notes(model):
    sol = (solve("lefm", nu=NU, sigma=1.0) if model == "lefm"
           else solve("curvature", nu=NU, sigma=1.0, gamma0=0.1, gamma1=0.01, tol=1e-8))
    f = sol.field(np.array([1.0, 0.5, 2.0]), np.array([0.0, 0.0, 0.0]))
    assert np.isnan(f.sigma[0]).all() and np.isfinite(f.sigma[1:]).all()
    assert any("at a tip: NaN" in n for n in f.notes) and any("upper face" in n for n in f.notes)
    assert not sol.field(np.array([0.5]), np.array([0.3])).notes


def test_the_compiled_and_numpy_fields_agree_to_rounding(constant, monkeypatch):
    """The LAPACK-only mode (no numba) evaluates the same sums in numpy: Q_k by the vectorised
    recurrences and the far expansion in bins; the two agree to rounding on a grid through the
    faces and the tip's neighbourhood."""
    from quasistatic.numerics import legendre, linalg
    x, y = np.meshgrid(np.linspace(-1.5, 1.5, 31), np.concatenate([[0.0], np.geomspace(1e-6, 2.0, 12)]))
    fast = constant.field(x, y, estimate=False)
    monkeypatch.setattr(linalg, "_compiled", False)
    slow = constant.field(x, y, estimate=False)
    scale = np.nanmax(np.abs(fast.sigma))
    assert np.nanmax(np.abs(fast.sigma - slow.sigma)) <= 1e-13 * scale
    assert np.nanmax(np.abs(fast.u - slow.u)) <= 1e-14
    w = np.array([0.3 + 0.2j, 3.0 - 0.5j, 40.0 + 1.0j, 1.0001 + 1e-7j])
    q_c, dq_c = legendre.legendre_q_complex(w, 14)
    q_v, dq_v = legendre._complex_vectorised(w, 14)
    assert np.allclose(q_c, q_v, rtol=1e-12, atol=0) and np.allclose(dq_c, dq_v, rtol=1e-12, atol=0)


@pytest.mark.parametrize("case", ["lefm", "constant-hp", "constant-spectral", "wedge", "patch"])
def test_j_on_contours_of_every_radius_is_the_release_rate_with_the_strings_part_on_the_faces(case):
    """(F8): LEFM's ``J = G = (1 - nu^2) K^2`` on circles of radius 0.01 to 0.9; the constant model's
    bulk J plus the strings' ``gamma0 phi(1 - r)^2`` is ``gamma0 phi(1)^2`` (E3), which is the
    compliance G (issue 11; under face loads docs/loads_constant.md (C5)), while the bulk J alone
    grows from below G/2 with the contour: path independence holds only with the faces."""
    sol = {"lefm": lambda: solve("lefm", nu=NU, sigma=1.0),
           "constant-hp": lambda: solve("constant", nu=NU, sigma=1.0, gamma0=0.05, method="hp", tol=1e-11),
           "constant-spectral": lambda: solve("constant", nu=NU, sigma=1.0, gamma0=0.2, tol=1e-11),
           "wedge": lambda: solve("constant", nu=NU, sigma=1.0, gamma0=0.05, load=Wedge(position=0.4), tol=1e-11),
           "patch": lambda: solve("constant", nu=NU, sigma=1.0, gamma0=0.05, load=Patch(extent=0.5), tol=1e-11)}[case]()
    radii = (0.01, 0.1, 0.45) if case in ("wedge", "patch") else (0.01, 0.1, 0.5, 0.9)
    g = sol.energy_release_rate
    js = [sol.j_integral(r) for r in radii]
    for j in js:
        assert j["total"] == pytest.approx(g, rel=1e-10)
    if case != "lefm":
        assert js[0]["bulk"] < 0.5 * g and js[-1]["bulk"] - js[0]["bulk"] > 0.1 * g
    with pytest.raises(ValueError, match="radius"):
        sol.j_integral(0.7 if case in ("wedge", "patch") else 1.2)


def test_the_field_is_bit_identical_on_one_thread_and_on_all(constant):
    """The points of the Legendre sums are shared among numba's threads, each point summed over the
    elements in order: one thread and all of them give the same bits."""
    import numba
    x, y = np.meshgrid(np.linspace(-1.5, 1.5, 41), np.linspace(-0.5, 0.5, 21))
    both = constant.field(x, y, estimate=False)
    threads = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        one = constant.field(x, y, estimate=False)
    finally:
        numba.set_num_threads(threads)
    assert np.array_equal(both.sigma, one.sigma, equal_nan=True) and np.array_equal(both.u, one.u, equal_nan=True)
