"""Energy of the static crack: each quantity against an independent truth (docs/energy.md)."""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from quasistatic import solve
from quasistatic.energy import energy_balance
from quasistatic.fields import crack_volume
from quasistatic.models.curvature import flux_coefficient
from quasistatic.reciprocity import reciprocity


def williams_field(theta, nu, c, d):
    """Stresses and displacement gradients at ``r = 1`` of ``phi = C z^(1/2)``, ``psi = D z^(1/2)``
    (Kolosov-Muskhelishvili, plane strain, ``E = 1``), crack faces on ``theta = +-pi``."""
    z = np.exp(1j * theta)
    mu, kappa = 1.0 / (2.0 * (1.0 + nu)), 3.0 - 4.0 * nu
    dphi, ddphi, dpsi = 0.5 * c / np.sqrt(z), -0.25 * c / z**1.5, 0.5 * d / np.sqrt(z)
    ssum = 4.0 * dphi.real
    sdif = 2.0 * (np.conj(z) * ddphi + dpsi)
    s22, s11, s12 = 0.5 * (ssum + sdif.real), 0.5 * (ssum - sdif.real), 0.5 * sdif.imag
    grad1 = (kappa * dphi - np.conj(dphi) - z * np.conj(ddphi) - np.conj(dpsi)) / (2.0 * mu)
    return s11, s22, s12, grad1.real, grad1.imag


def contour_j(nu, c, d, n=4000):
    """J on the unit circle, ``int (W n1 - t . u,1) ds``, by the periodic trapezoidal rule."""
    th = -np.pi + (np.arange(n) + 0.5) * 2.0 * np.pi / n
    s11, s22, s12, u11, u21 = williams_field(th, nu, c, d)
    k = 1.0 + nu
    e11, e22, e12 = k * ((1 - nu) * s11 - nu * s22), k * ((1 - nu) * s22 - nu * s11), k * s12
    w = 0.5 * (s11 * e11 + s22 * e22 + 2.0 * s12 * e12)
    n1, n2 = np.cos(th), np.sin(th)
    integrand = w * n1 - (s11 * n1 + s12 * n2) * u11 - (s12 * n1 + s22 * n2) * u21
    return float(integrand.sum() * 2.0 * np.pi / n)


@pytest.mark.parametrize("nu", [0.0, 0.2, 0.33, 0.45])
def test_flux_formula_E8_equals_contour_J_of_the_near_tip_field_by_quadrature(nu):
    kappa, tau = 3.0 - 4.0 * nu, 0.7
    c = 2.0 * tau / (kappa + 1.0)                 # (E6): face shear tau r^(-1/2) ...
    d = -c * (2.0 * kappa + 1.0) / 2.0            # ... and no sqrt(r) opening
    th = np.array([np.pi - 1e-12])
    _, s22, s12, _, _ = williams_field(th, nu, c, d)
    assert abs(s12[0] - tau) < 1e-9 and abs(s22[0]) < 1e-9
    assert math.isclose(contour_j(nu, c, d), -flux_coefficient(nu) * tau**2, rel_tol=1e-10)
    # the same quadrature gives Irwin's value for the traction-free mode-I field
    k = math.sqrt(2.0 * math.pi)
    assert math.isclose(contour_j(nu, 1.0, 0.5), (1 - nu**2) * k**2, rel_tol=1e-10)


CASES = [  # (nu, gamma0*, gamma1*, formulation): several materials and crack lengths
    (0.33, 0.1, 1.0, "consistent"), (0.33, 0.1, 1.0, "printed"), (0.2, 0.5, 0.3, "consistent"),
    (0.33, 0.01, 0.01, "consistent"), (0.45, 1.0, 2.0, "printed"), (0.0, 0.05, 0.2, "consistent"),
]


@pytest.mark.parametrize("nu,g0,g1,fm", CASES)
def test_curvature_tip_flux_equals_global_energy_balance_of_the_bulk(nu, g0, g1, fm):
    # 512 terms: the balance uses the face fields, which converge more slowly than b0
    sol = solve("curvature", nu=nu, sigma=0.02, gamma0=g0, gamma1=g1, formulation=fm, terms=512)
    bal = energy_balance(sol)
    assert sol.tip_energy_flux < 0.0
    diff = abs(sol.tip_energy_flux - bal["tip_flux"])
    assert diff <= 1e-6 * abs(sol.tip_energy_flux) and diff <= bal["error_estimate"]
    # ... and it is not Irwin's value of the same K: other sign, >= 3x larger for nu < 1/2
    irwin = (1 - nu**2) * sol.stress_intensity**2
    assert math.isclose(sol.tip_energy_flux / irwin, -(3 - 4 * nu) / (1 - 2 * nu) ** 2, rel_tol=1e-9)


@pytest.mark.parametrize("nu", [0.0, 0.25, 0.33, 0.45])
@pytest.mark.parametrize("g0", [0.05, 0.1, 1.0, 5.0])   # tol 1e-10 is met for gamma0 >= 0.05
def test_constant_release_rate_equals_gamma0_tip_slope_squared(nu, g0):
    sol = solve("constant", nu=nu, sigma=0.01, gamma0=g0)
    g = sol.energy_release_rate
    assert math.isclose(g, g0 * sol.tip_slope**2, rel_tol=1e-9)
    assert sol.error_estimates["energy_release_rate"] <= 1e-9 * g


@pytest.mark.parametrize("g0", [0.05, 0.5])
def test_constant_bulk_flux_vanishes_in_the_global_balance(g0):
    sol = solve("constant", nu=0.3, sigma=0.01, gamma0=g0, terms=64)
    bal = energy_balance(sol)
    assert abs(bal["tip_flux"]) <= 1e-6 * sol.energy_release_rate and abs(bal["tip_flux"]) <= bal["error_estimate"]


def test_lefm_release_rate_and_flux_are_irwin():
    sol = solve("lefm", nu=0.3, sigma=0.01)
    expected = (1 - 0.3**2) * math.pi * 0.01**2
    assert math.isclose(sol.energy_release_rate, expected, rel_tol=1e-14)
    assert math.isclose(sol.tip_energy_flux, expected, rel_tol=1e-14)


@pytest.mark.parametrize("model,kw", [
    ("constant", {"gamma0": 0.1}), ("curvature", {"gamma0": 0.1, "gamma1": 1.0}),
    ("curvature", {"gamma0": 0.3, "gamma1": 0.2, "formulation": "printed"})])
def test_compliance_tangent_equals_finite_difference_of_crack_volume(model, kw):
    """G from the exact discrete tangent against re-solves at neighbouring crack lengths."""
    sol = solve(model, nu=0.33, sigma=0.02, terms=64, **kw)

    def volume(a):
        scaled = dict(kw, gamma0=kw["gamma0"] / a)
        if "gamma1" in kw:
            scaled["gamma1"] = kw["gamma1"] / a**2
        return a**2 * crack_volume(solve(model, nu=0.33, sigma=0.02, terms=64, **scaled).representation)

    h = 3e-4
    d1 = (volume(1 + h) - volume(1 - h)) / (2 * h)
    d2 = (volume(1 + 2 * h) - volume(1 - 2 * h)) / (4 * h)
    g_fd = 0.02 / 4 * (4 * d1 - d2) / 3
    assert math.isclose(sol.energy_release_rate, g_fd, rel_tol=1e-8)


def test_curvature_release_rate_flux_and_surface_working_do_not_balance():
    """No stored energy: G, the tip flux and the (5.25) working are three different numbers."""
    sol = solve("curvature", nu=0.33, sigma=0.02, gamma0=0.1, gamma1=1.0)
    g, f = sol.energy_release_rate, sol.tip_energy_flux
    working = 2 * (1.0 * sol.tip_curvature + 0.1 * sol.tip_face_strain)   # 2 (gamma^ ||F e1|| - gamma0), first order
    assert g > 0 > f
    assert abs(g - f) > 10 * abs(g) and abs(working - g) > 0.5 * abs(g)


def test_mean_stress_ahead_matches_adaptive_quadrature():
    sol = solve("curvature", nu=0.33, sigma=0.02, gamma0=0.1, gamma1=1.0)
    for d in (1e-3, 0.1, 2.0):
        mean, err = sol.mean_stress_ahead(d)
        singular = -sol.params.zeta2 * sol.sign * sol.params.gamma1 * sol.b0      # coefficient of (x-1)^(-1/2)
        rest, _ = quad(lambda x, b=singular: float(sol.stress_ahead(np.array(x))) - b / math.sqrt(x - 1), 1, 1 + d,
                       epsabs=1e-13, epsrel=1e-12, limit=200)
        exact = (rest + 2 * singular * math.sqrt(d)) / d
        assert abs(mean - exact) <= max(err, 1e-12 * abs(exact)) + 1e-9 * abs(exact)
    lefm = solve("lefm", nu=0.3, sigma=0.01)
    assert math.isclose(lefm.mean_stress_ahead(0.5)[0], 0.01 * math.sqrt(1 + 0.25) / 0.5, rel_tol=1e-14)


def test_lefm_and_constant_are_reciprocal_to_solver_accuracy():
    r = reciprocity("lefm", nu=0.3, loads=(1.0, lambda x: x * x))
    # closed form: x^2 = (U_0 + U_2)/4, W = (pi / (2 zeta1)) sum p_n q_n / n = pi / (8 zeta1)
    assert math.isclose(r.work_ab, math.pi * 2 * (1 - 0.09) / 8, rel_tol=1e-12)
    assert r.asymmetry <= 1e-12
    for method in ("spectral", "chebyshev"):
        r = reciprocity("constant", nu=0.3, gamma0=0.1, method=method,
                        loads=(lambda x: 1 - x * x, lambda x: np.cos(np.pi * x / 3)))
        assert r.asymmetry <= 1e-9 and r.error_estimate <= 1e-9


@pytest.mark.parametrize("fm", ["consistent", "printed"])
def test_curvature_model_is_not_reciprocal_and_the_asymmetry_falls_slowly(fm):
    asym = []
    for g1 in (1.0, 0.1, 0.01):
        r = reciprocity("curvature", nu=0.33, gamma0=0.1, gamma1=g1, formulation=fm)
        assert r.error_estimate < 1e-3 * r.asymmetry
        asym.append(r.asymmetry)
    assert min(asym) > 0.2                       # order one at every gamma1 tried
    if fm == "consistent":
        assert asym[0] > asym[1] > asym[2]       # and falls slowly as gamma1 -> 0


@pytest.mark.parametrize("loads,match", [
    ((1.0,), "pair"), ("ab", "pair"), ((1.0, "x"), "number or a callable"),
    ((1.0, lambda x: x), "even"), ((1.0, lambda x: 1.0), "shape"), ((math.inf, 1.0), "finite")])
def test_reciprocity_bad_loads_name_the_argument(loads, match):
    with pytest.raises(ValueError, match=match):
        reciprocity("constant", nu=0.3, gamma0=0.1, loads=loads)


@pytest.mark.parametrize("model,kw", [
    ("lefm", {}), ("constant", {"gamma0": 0.1}), ("constant", {"gamma0": 0.1, "method": "chebyshev"}),
    ("curvature", {"gamma0": 0.1, "gamma1": 1.0}), ("curvature", {"gamma0": 0.1, "gamma1": 1.0, "method": "spectral"}),
    ("curvature", {"gamma0": 0.1, "gamma1": 1.0, "method": "spline", "nodes": 30})])
def test_closed_form_crack_volume_equals_quadrature_of_the_opening(model, kw):
    from quasistatic.fields import crack_volume_by_quadrature
    rep = solve(model, nu=0.33, sigma=1.0, **kw).representation
    assert math.isclose(crack_volume(rep), crack_volume_by_quadrature(rep), rel_tol=1e-8)


def test_the_reciprocity_default_meets_its_tolerance_where_the_printed_k_star_needs_more_terms():
    # printed, gamma1 = 0.001: 128 terms (the old default) gave 0.2366 +- 0.15; converged 0.4172
    from quasistatic.reciprocity import reciprocity
    r = reciprocity("curvature", nu=0.33, gamma0=0.1, gamma1=0.001, formulation="printed")
    assert r.resolution > 128 and not r.notes
    assert r.error_estimate <= 1e-6 * r.asymmetry
    fine = reciprocity("curvature", nu=0.33, gamma0=0.1, gamma1=0.001, formulation="printed", terms=2048)
    assert abs(r.asymmetry - fine.asymmetry) <= r.error_estimate
    fixed = reciprocity("curvature", nu=0.33, gamma0=0.1, gamma1=0.001, formulation="printed", terms=128)
    assert fixed.resolution == 128 and fixed.error_estimate > 0.1      # a fixed resolution is kept, and says so
