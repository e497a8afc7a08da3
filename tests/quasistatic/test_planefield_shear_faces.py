"""The field of faces that carry shear (issue 28; docs/planefield.md (F10)-(F15)): the curvature
model in both shear signs and the Steigmann-Ogden surface.  Against QUADPACK's Cauchy integrals, the
maps (3.32)-(3.34) on the faces and ahead, the faces' displacement, equilibrium and compatibility by
finite differences, the far field, J on contours against the tip flux (E8) and G (S10)-(S11), and
the field's estimate against a finer solve."""

import math

import numpy as np
import pytest

from quasistatic import fields, solve
from quasistatic.models.curvature import curvature_tip_flux
from quasistatic.planefield import curvature_series_potentials, steigmann_potentials
from quasistatic.solve import solve_steigmann_ogden

NU, SIGMA = 0.3, 0.01
CASES = ("consistent", "printed", "steigmann-ogden", "gurtin-murdoch")


def make(case: str, **kw):
    if case in ("consistent", "printed"):
        return solve("curvature", nu=NU, sigma=SIGMA, gamma0=0.1, gamma1=0.05, formulation=case, **kw)
    bending = 0.0 if case == "gurtin-murdoch" else 0.01
    return solve_steigmann_ogden(nu=NU, sigma=SIGMA, gamma0=0.1, stretching=0.1, bending=bending, **kw)


@pytest.fixture(scope="module", params=CASES)
def case(request):
    return request.param, make(request.param)


def potentials(sol, z):
    if sol.model == "curvature":
        p = sol.params
        return curvature_series_potentials(sol.representation, p.zeta1, sol.sign * p.gamma1, p.nu, z)
    return steigmann_potentials(sol.representation, sol.params, z)


def shear_on_face(sol, x):
    """``sigma12`` on the upper face by the model's face condition: (3.60) or (S2)."""
    if sol.model == "curvature":
        return sol.face_traction(x)[0]
    return sol.representation.shear(x)


def face_normal_stress(sol, x):
    """``sigma22`` on the faces by the model's face condition: (3.60) or (S2)."""
    if sol.model == "curvature":
        return sol.face_traction(x)[1]
    return sol.representation.normal_traction(x)


def theta_cauchy(f, z, panels: int):
    """``(1/pi) int_{-1}^{1} f(t)/(t - z) dt`` in ``t = cos(theta)``: composite Gauss-Legendre
    (``panels`` of 32 points) on ``f sin(theta)``, smooth in ``theta`` for every function here (the
    weighted ones carry ``1/sin(theta)``): an independent quadrature."""
    g, w = np.polynomial.legendre.leggauss(32)
    edges = np.linspace(0.0, np.pi, panels + 1)
    th = (0.5 * (edges[:-1, None] + edges[1:, None]) + 0.5 * np.diff(edges)[:, None] * g).ravel()
    wt = (0.5 * np.diff(edges)[:, None] * w).ravel()
    t = np.cos(th)
    return complex(np.sum(wt * f(t) * np.sin(th) / (t - z)) / math.pi)


@pytest.mark.parametrize("z", [0.3 + 0.2j, 1.4 + 0.1j, -0.7 + 0.05j, 3.0 + 2.0j])
def test_both_potentials_are_cauchy_integrals_of_the_face_data_by_an_independent_quadrature(case, z):
    """``Z = zeta1 C[phi]``, ``W = zeta1 C[u2]`` (F3)-(F4) and ``Phi = -C[tau]/(1 + kappa)``,
    ``phi = -C[T]/(1 + kappa)`` (F13), ``T = int_{-1}^x tau``, against Gauss-Legendre in ``theta``:
    to 1e-12 of the largest value plus the quadrature's own error (its change from 64 to 128
    panels; the series evaluated at ``x = cos(theta)`` lose digits next to the ends)."""
    _, sol = case
    zv, _, wv, big, _, small = (v[0] for v in potentials(sol, np.array([z])))
    z1, kappa = sol.params.zeta1, 3.0 - 4.0 * NU
    rep = sol.representation
    if sol.model == "curvature":
        tip = rep.tip_curvature
        antiderivative = lambda t: sol.sign * sol.params.gamma1 * (rep.curvature(t) - tip)
    else:
        antiderivative = lambda t: -sol.params.stretching * rep.face_strain(t)
    for value, f in ((zv / z1, rep.slope), (wv / z1, sol.opening), (-(1 + kappa) * small, antiderivative),
                     (-(1 + kappa) * big, lambda t: shear_on_face(sol, t))):
        ref, finer = theta_cauchy(f, z, 64), theta_cauchy(f, z, 128)
        assert abs(value - finer) <= 1e-12 * max(abs(finer), 1e-3) + 10 * abs(ref - finer)
        assert abs(ref - finer) <= 1e-12


def test_on_the_faces_the_field_has_the_solutions_shear_opening_and_the_map_334(case):
    """On the upper face: ``sigma12`` is the face condition's (3.60)/(S2) shear, ``u2`` the opening,
    and ``sigma22 = sigma + zeta1 H[phi] + zeta2 H[sigma12]`` (3.34) with the text's transforms
    ((3.46)-(3.47) for the series, (S8) for the polynomial ``phi``); ``u1`` the
    faces' displacement of (3.33).  Ahead of the tip ``sigma12 = 0``, ``u2 = 0`` and ``sigma22`` the
    stress ahead of the solution."""
    _, sol = case
    p, rep = sol.params, sol.representation
    x = np.linspace(-0.95, 0.95, 9)
    f = sol.field(x, np.zeros_like(x), estimate=False)
    tau = shear_on_face(sol, x)
    assert np.allclose(f.sigma[:, 0, 1], tau, rtol=1e-12, atol=1e-14 * np.abs(tau).max())
    assert np.allclose(f.u[:, 1], sol.opening(x), rtol=0, atol=1e-15)
    if sol.model == "curvature":
        h_phi, h_tau = rep.hilbert_slope(x), sol.sign * p.gamma1 * rep.hilbert_shear(x)
        u1 = fields.face_displacement("curvature", p, sol.sign, rep, x)
    else:
        from quasistatic.methods.steigmann_series import _hilbert_matrix
        h_phi = _hilbert_matrix(tuple(np.arccos(x)), rep.a.size - 1) @ rep.a          # (S8)
        h_tau = p.stretching * sum(m * d * np.sin(m * np.arccos(x)) / np.sin(np.arccos(x))
                                   for m, d in zip(rep.m, rep.d))
        u1 = rep.face_displacement(x)
    s22 = p.sigma + p.zeta1 * h_phi + p.zeta2 * h_tau
    assert np.allclose(f.sigma[:, 1, 1], s22, rtol=0, atol=1e-12 * SIGMA)
    # u1 of (3.33) uses the face condition for sigma22; the field has the bulk's (the difference
    # is the solution's residual, of the order of its tolerance)
    assert np.allclose(f.u[:, 0], u1, rtol=0, atol=1e-7 * SIGMA)
    xs = np.array([1.001, 1.5, 3.0])
    g = sol.field(xs, np.zeros(3), estimate=False)
    assert np.abs(g.sigma[:, 0, 1]).max() == 0.0 and np.abs(g.u[:, 1]).max() == 0.0
    assert np.allclose(g.sigma[:, 1, 1], sol.stress_ahead(xs), rtol=1e-10)


def test_the_field_is_in_equilibrium_and_compatible_by_finite_differences(case):
    """``div sigma = 0`` and ``sym grad u = C^-1 sigma`` (plane strain) by central differences
    (``h = 1e-5``) at points off the crack, also within 0.01 of the faces: both potentials
    together are an elastic field."""
    _, sol = case
    pts = np.array([[0.3, 0.2], [1.2, 0.1], [0.9, -0.4], [-1.5, 0.7], [0.5, 0.01]])
    h = 1e-5

    def f(dx, dy):
        return sol.field(pts[:, 0] + dx, pts[:, 1] + dy, estimate=False)
    c, xp, xm, yp, ym = f(0, 0), f(h, 0), f(-h, 0), f(0, h), f(0, -h)
    ds_dx, ds_dy = (xp.sigma - xm.sigma) / (2 * h), (yp.sigma - ym.sigma) / (2 * h)
    div = np.stack([ds_dx[:, 0, 0] + ds_dy[:, 0, 1], ds_dx[:, 0, 1] + ds_dy[:, 1, 1]], axis=-1)
    scale = np.abs(c.sigma).max()
    assert np.abs(div).max() < 1e-5 * scale
    du_dx, du_dy = (xp.u - xm.u) / (2 * h), (yp.u - ym.u) / (2 * h)
    e11, e22, e12 = du_dx[:, 0], du_dy[:, 1], 0.5 * (du_dx[:, 1] + du_dy[:, 0])
    s11, s22, s12 = c.sigma[:, 0, 0], c.sigma[:, 1, 1], c.sigma[:, 0, 1]
    assert np.allclose(e11, (1 - NU**2) * s11 - NU * (1 + NU) * s22, rtol=0, atol=1e-7 * scale)
    assert np.allclose(e22, (1 - NU**2) * s22 - NU * (1 + NU) * s11, rtol=0, atol=1e-7 * scale)
    assert np.allclose(e12, (1 + NU) * s12, rtol=0, atol=1e-7 * scale)
    assert np.abs(c.sigma[:, 0, 1] - c.sigma[:, 1, 0]).max() == 0.0


def test_far_from_the_crack_the_field_is_the_applied_one(case):
    """At ``|z| = 1e3`` the perturbation (falling like ``|z|^-2``) is below 1e-5 of ``sigma``."""
    _, sol = case
    z = 1e3 * np.exp(1j * np.array([0.1, 1.0, 2.0, -0.5]))
    f = sol.field(z.real, z.imag, estimate=False)
    assert np.allclose(f.sigma[:, 1, 1], SIGMA, rtol=0, atol=1e-5 * SIGMA)
    assert np.abs(f.sigma[:, 0, 0]).max() < 1e-5 * SIGMA and np.abs(f.sigma[:, 0, 1]).max() < 1e-5 * SIGMA


def test_j_on_contours_is_path_independent_and_is_the_tip_flux_or_g(case):
    """(F15): ``J_bulk(r)`` plus the faces' part is the same on circles of radius 0.02 to 0.9
    (1e-9 relative), while the bulk part alone changes.  Curvature model, both signs: the total
    is (E8)'s flux ``F`` of the series' own ``b0`` (1e-9), and ``tip_energy_flux`` within the J's
    estimate; Steigmann-Ogden: the total is ``G`` of (S10) (compliance with the stretch term, an
    independent route) within the estimate, that is ``F + S`` of (S11)."""
    _, sol = case
    radii = (0.02, 0.1, 0.3, 0.6, 0.9)
    js = [sol.j_integral(r) for r in radii]
    totals = np.array([j["total"] for j in js])
    bulks = np.array([j["bulk"] for j in js])
    ref = sol.tip_energy_flux if sol.model == "curvature" else sol.energy_release_rate
    # the faces' part takes sigma22 from the face condition, which the bulk's sigma22 meets to the
    # solution's residual: path independence holds to 2 r max|residual| max|phi| on the faces
    x = np.linspace(-0.999, 0.999, 401)
    res = np.abs(sol.field(x, np.zeros_like(x), estimate=False).sigma[:, 1, 1] - face_normal_stress(sol, x)).max()
    assert np.ptp(totals) <= 2 * max(radii) * res * np.abs(sol.slope(x)).max() + 1e-12 * abs(ref)
    assert np.ptp(bulks) > 0.1 * abs(ref)
    if sol.model == "curvature":
        own = curvature_tip_flux(NU, sol.sign * sol.params.gamma1 * sol.representation.b0)
        assert totals[0] == pytest.approx(own, rel=1e-9)
    error = js[0]["error"] + sol.error_estimates.get("tip_energy_flux" if sol.model == "curvature"
                                                     else "energy_release_rate", 0.0)
    assert abs(totals[0] - ref) <= error
    assert error < 1e-3 * abs(ref)


def test_the_field_estimate_bounds_the_error_against_a_finer_solve(case):
    """The estimate (the field at half the terms) bounds the error of a coarse series against the
    default solve, at points near the faces, beyond the tip and in the bulk."""
    name, sol = case
    coarse = make(name, terms=24)
    x, y = np.array([0.5, 1.05, 0.95, 2.0, -0.3]), np.array([0.01, 0.01, 0.0, 0.5, 1.0])
    f, ref = coarse.field(x, y), sol.field(x, y, estimate=False)
    assert np.all(np.abs(f.sigma - ref.sigma).max(axis=(-2, -1)) <= f.sigma_error)
    assert np.all(np.abs(f.u - ref.u).max(axis=-1) <= f.u_error)


def test_the_compiled_and_numpy_sums_agree_to_rounding(case, monkeypatch):
    from quasistatic.numerics import linalg
    _, sol = case
    x, y = np.meshgrid(np.linspace(-1.5, 1.5, 21), np.concatenate([[0.0], np.geomspace(1e-6, 2.0, 8)]))
    fast = sol.field(x, y, estimate=False)
    monkeypatch.setattr(linalg, "_compiled", False)
    slow = sol.field(x, y, estimate=False)
    assert np.nanmax(np.abs(fast.sigma - slow.sigma)) <= 1e-12 * np.nanmax(np.abs(fast.sigma))
    assert np.nanmax(np.abs(fast.u - slow.u)) <= 1e-15


def test_hp_solutions_take_the_series_field():
    """An hp solution of the curvature model is solved again by the series at its tolerance: the
    two fields agree to that tolerance (the body-force model's field: tests/quasistatic/test_gapfield.py)."""
    hp = solve("curvature", nu=NU, sigma=SIGMA, gamma0=0.1, gamma1=0.05, method="hp", tol=1e-8)
    series = make("consistent")
    x, y = np.array([0.5, 1.2, -0.8]), np.array([0.1, 0.05, 0.3])
    assert np.allclose(hp.field(x, y, estimate=False).sigma, series.field(x, y, estimate=False).sigma,
                       rtol=0, atol=1e-7 * SIGMA)
