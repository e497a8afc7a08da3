"""The Steigmann-Ogden faces under face loads (issue 26; docs/loads_steigmann.md): the particular part
(O2)-(O4) against quadratures, the whole-crack pressure against the far-field solve, the observed
convergence and the estimates against a converged reference, the release rate ``F + S`` against the
compliance ``(1/4) dW/da`` at fixed body loads (O5), Betti's theorem for a force against a pressure,
and the faces' ``u1`` against the face strain."""

import math

import numpy as np
import pytest
from scipy import integrate

from quasistatic.loads import Patch, Profile, Wedge
from quasistatic.methods import steigmann_load
from quasistatic.methods.steigmann_load import Particular, solve_series_under_load
from quasistatic.models.steigmann_ogden import check_parameters
from quasistatic.solve import solve_steigmann_ogden

NU = 0.3
LOADS = {"wedge": Wedge(position=0.4), "centre": Wedge(position=0.0), "patch": Patch(extent=0.6),
         "profile": Profile(x=(0.0, 0.3, 0.7, 1.2), p=(1.0, 0.5, -0.2, 0.0))}
#: (gamma0, chi): the series family (k = 0.71) and the exponentials (k = 3.2 and 100)
FAMILIES = ((0.05, 0.1), (0.1, 0.01), (1.0, 1e-4))


def reference(load, gamma0, stretching, bending, terms=1024):
    p = check_parameters(NU, 1.0, gamma0, stretching, bending)
    return steigmann_load.tip_values(p, solve_series_under_load(p, terms, load)[0])


@pytest.mark.parametrize("gamma0,chi", FAMILIES)
@pytest.mark.parametrize("name", LOADS)
def test_the_particular_part_matches_quadpack_and_its_leftover_identity(name, gamma0, chi):
    """(O2)-(O4): ``H[phi_s]`` against QUADPACK's Cauchy weight on the faces and its plain quadrature
    ahead; ``u2_s`` and ``Delta V_s`` against quadratures of ``phi_s``; ``phi_s(+-1) = 0``; and the
    leftover ``E = chi phi_s''' - gamma0 phi_s' - q`` (O3) off the sources, from the derivatives."""
    load = LOADS[name]
    part = Particular.of(load, 1.0, gamma0, chi)
    breaks = [0.3, 0.4, 0.6, 0.7]

    def phi(t):
        return float(part.derivative(np.array(t)))
    scale = max(1.0, float(np.abs(part.amp).max()))                 # rounding of the sum of the sources
    assert part.derivative(np.array([-1.0, 1.0])) == pytest.approx([0.0, 0.0], abs=1e-15 * scale)
    for x in (0.13, 0.55, 0.93):
        pv = integrate.quad(phi, -1.0, 1.0, weight="cauchy", wvar=x, limit=400, epsabs=1e-13)[0] / math.pi
        assert part.hilbert(np.array([x]))[0] == pytest.approx(pv, abs=1e-8)
    ahead = integrate.quad(lambda t: phi(t) / (t - 1.3), -1.0, 1.0, points=[-b for b in breaks] + breaks,
                           limit=400, epsabs=1e-13)[0] / math.pi
    assert part.hilbert(np.array([1.3]))[0] == pytest.approx(ahead, abs=1e-10)
    u2 = -integrate.quad(phi, 0.25, 1.0, points=breaks, limit=200, epsabs=1e-14)[0]
    assert float(part.opening(np.array(0.25))) == pytest.approx(u2, abs=1e-12)
    volume = -4.0 * integrate.quad(lambda t: t * phi(t), 0.0, 1.0, points=breaks, limit=200, epsabs=1e-14)[0]
    assert part.volume == pytest.approx(volume, abs=1e-12)
    x = np.array([0.2, 0.5, 0.85])
    q = 0.0 if load.point_forces(1.0) else load.pressure(1.0, x)
    identity = chi * part.derivative(x, 3) - gamma0 * part.derivative(x, 1) - q
    assert np.allclose(identity, part.leftover(x), rtol=1e-12, atol=1e-12 * np.abs(part.amp).max() * chi)


def test_a_pressure_on_the_whole_crack_is_the_far_field_problem():
    """(3.36) with ``C_s = 0``: a pressure ``sigma`` on the whole crack poses the far field's problem;
    the tip curvature, the crack volume and ``G`` agree with the far-field solve to rounding, the
    face traction differs by ``sigma`` (the uncracked body's), the stress ahead by ``sigma``."""
    kw = {"nu": NU, "sigma": 1.0, "gamma0": 0.1, "bending": 0.01, "terms": 64}
    remote, load = solve_steigmann_ogden(**kw), solve_steigmann_ogden(**kw, load=Patch(extent=1.5))
    for name in ("tip_curvature", "crack_volume", "energy_release_rate"):
        assert getattr(load, name) == pytest.approx(getattr(remote, name), rel=1e-11), name
    assert load.tip_stress == pytest.approx(remote.tip_stress - 1.0, rel=1e-10)
    ahead = np.array([1.05, 2.0])
    assert np.allclose(load.stress_ahead(ahead) + 1.0, remote.stress_ahead(ahead), rtol=1e-10)


@pytest.mark.parametrize("name,order", [("wedge", 2.5), ("centre", 2.5), ("patch", 3.0), ("profile", 3.0)])
def test_the_tip_curvature_converges_algebraically_at_the_measured_order(name, order):
    """docs/loads_steigmann.md: the error of ``phi'(1)`` against 1024 terms falls like ``K^-3`` at a
    force and ``K^-3.5`` to ``K^-4`` at a pressure step (least squares over ``K = 32..256``, whose
    errors oscillate as the nodes pass the source)."""
    ref = reference(LOADS[name], 0.1, 0.0, 0.01)["tip_curvature"]
    p = check_parameters(NU, 1.0, 0.1, 0.0, 0.01)
    ks = np.array([32, 64, 128, 256])
    errs = [abs(solve_series_under_load(p, int(k), LOADS[name])[0].tip_curvature / ref - 1.0) for k in ks]
    slope = -np.polyfit(np.log(ks), np.log(errs), 1)[0]
    assert slope > order


@pytest.mark.parametrize("stretching", [0.0, 0.1])
@pytest.mark.parametrize("name", LOADS)
def test_the_error_estimates_bound_the_error_against_a_converged_reference(name, stretching):
    """Each tip quantity's estimate (order :data:`~quasistatic.methods.steigmann_load.ORDER`) bounds
    its distance from the 1024-term solution, at ``tol = 1e-6``."""
    ref = reference(LOADS[name], 0.1, stretching, 0.01)
    sol = solve_steigmann_ogden(nu=NU, sigma=1.0, gamma0=0.1, stretching=stretching, bending=0.01,
                                load=LOADS[name], tol=1e-6)
    for key in ("tip_curvature", "energy_release_rate", "load_work", "crack_volume"):
        assert abs(sol.tip_values[key] - ref[key]) <= sol.error_estimates[key], key


def _work(load, a, gamma0, stretching, bending, terms):
    """``W(a)`` in units of ``F^2 / E`` (``E = F = 1``) for the body's parameters at half-length ``a``."""
    unit, scale = load.scaled(a)
    sol = solve_steigmann_ogden(nu=NU, sigma=scale, gamma0=gamma0 / a, stretching=stretching / a,
                                bending=bending / a**3, load=unit, terms=terms)
    return a * a * sol.load_work, sol


def _compliance(name: str, stretching: float, h: float = 2e-3, terms: int = 512):
    """``G = F + S`` at ``a = 1`` and ``(1/4) dW/da`` at fixed body loads by a Richardson-extrapolated
    central difference (``O(h^4)``), all at the same number of terms."""
    load = LOADS[name]
    work = {s: _work(load, 1.0 + s * h, 0.1, stretching, 0.01, terms)[0] for s in (-2, -1, 1, 2)}
    sol = _work(load, 1.0, 0.1, stretching, 0.01, terms)[1]
    d1, d2 = (work[1] - work[-1]) / (2 * h), (work[2] - work[-2]) / (4 * h)
    return sol, (4.0 * d1 - d2) / 12.0


@pytest.mark.parametrize("stretching", [0.0, 0.2])
@pytest.mark.parametrize("name", ["centre", "patch", "profile"])
def test_the_release_rate_is_the_compliance_rate_at_fixed_body_loads(name, stretching):
    """(O5): ``G = F + S`` per tip (S11) equals ``(1/4) dW/da`` at fixed body loads, ``W`` the work of
    the load.  Where the load's sources do not move past the nodes (a centre force, and pressures,
    whose error is smooth in ``a``), the difference quotient of the 512-term ``W`` is accurate to its
    discretisation error, below 1e-7 (the convergence test); with ``C_s > 0`` ``G``'s own estimate
    (``tau0``'s ``K^-2``) is added.  Measured: 2e-8 (centre force), 1e-10 to 9e-9 (pressures)."""
    sol, compliance = _compliance(name, stretching)
    allowed = 1e-7 * abs(compliance) + sol.error_estimates["energy_release_rate"]
    assert sol.energy_release_rate == pytest.approx(compliance, abs=allowed)


@pytest.mark.parametrize("stretching", [0.0, 0.2])
def test_the_release_rate_under_an_off_centre_force_is_its_compliance_rate_within_the_quotients_noise(stretching):
    """(O5) for forces at ``+-0.4 a``: there ``W``'s error oscillates as the forces pass the nodes, so the
    difference quotient carries the solves' error of ``W`` over ``h``; the tolerance is that, from the
    solver's own estimate, plus ``G``'s.  Measured: 2.6e-6 within a tolerance of 8e-5."""
    sol, compliance = _compliance("wedge", stretching)
    noise = 3.0 * sol.error_estimates["load_work"] / 2e-3 + sol.error_estimates["energy_release_rate"]
    assert sol.energy_release_rate == pytest.approx(compliance, abs=noise)


def test_betti_holds_for_a_force_against_a_pressure():
    """The energy (S1) is quadratic, so the work of the wedge on the patch's opening equals the work of
    the patch on the wedge's opening (both faces: ``4 P u2(b)`` and ``4 int p u2``)."""
    kw = {"nu": NU, "sigma": 1.0, "gamma0": 0.1, "stretching": 0.1, "bending": 0.01, "terms": 512}
    wedge, patch = Wedge(position=0.4), Patch(extent=0.6)
    u_wedge = solve_steigmann_ogden(**kw, load=wedge).representation
    u_patch = solve_steigmann_ogden(**kw, load=patch).representation
    g, w = np.polynomial.legendre.leggauss(200)
    t = 0.3 * (g + 1.0)
    on_patch = 4.0 * 0.3 * float(np.sum(w * u_wedge.opening(t)))
    (b, force), = wedge.point_forces(1.0)
    on_wedge = 4.0 * force * float(u_patch.opening(np.array(b)))
    assert on_patch == pytest.approx(on_wedge, rel=1e-7)


@pytest.mark.parametrize("name", ["wedge", "centre", "profile"])
def test_the_faces_u1_integrates_the_face_strain_and_is_continuous_at_a_force(name):
    """``u1`` of :meth:`~quasistatic.steigmann_solution.SteigmannOgdenLoadSolution.face_u1` (O1)
    differentiates to the face strain ``(1 + nu)(1 - 2 nu) sigma22`` (``C_s = 0``) and to the series'
    ``w`` (``C_s > 0``), and has no step at the force: the steps of ``Q`` and ``chi phi''`` cancel."""
    for stretching in (0.0, 0.1):
        sol = solve_steigmann_ogden(nu=NU, sigma=1.0, gamma0=0.1, stretching=stretching, bending=0.01,
                                    load=LOADS[name], terms=128)
        x, h = np.array([0.15, 0.55, 0.8]), 1e-5
        slope = (sol.face_u1(x + h) - sol.face_u1(x - h)) / (2 * h)
        assert np.allclose(slope, sol.representation.face_strain(x), rtol=1e-6, atol=1e-9)
        for b in (0.4, 1e-9):
            step = sol.face_u1(np.array(b + 1e-9)) - sol.face_u1(np.array(b - 1e-9))
            assert abs(step) < 1e-7


def test_without_bending_point_forces_are_refused_naming_the_reason():
    with pytest.raises(ValueError, match="bending > 0"):
        solve_steigmann_ogden(nu=NU, sigma=1.0, gamma0=0.1, stretching=0.1, load=Wedge(position=0.0))


@pytest.mark.parametrize("name", ["patch", "profile"])
def test_without_bending_or_stretching_the_faces_are_the_constant_models_within_the_estimate(name):
    """(O7): with ``chi = C_s = 0`` the Steigmann-Ogden faces are the constant tension (3.41), which
    :mod:`quasistatic.methods.hpload` solves on graded meshes to 1e-10: the tip slope, ``G = gamma0
    phi(1)^2`` (E3), the volume and the work agree within the series' own estimates (its
    convergence is slow, ``K^-2`` as under the far field: 1e-5 to 3e-4 at 512 terms)."""
    from quasistatic import solve
    load = LOADS[name]
    ref = solve("constant", nu=NU, sigma=1.0, gamma0=0.05, load=load, tol=1e-10)
    sol = solve_steigmann_ogden(nu=NU, sigma=1.0, gamma0=0.05, load=load, tol=1e-6)
    for key in ("tip_slope", "energy_release_rate", "crack_volume", "load_work"):
        assert abs(sol.tip_values[key] - ref.tip_values[key]) <= sol.error_estimates[key], key
    assert math.isinf(sol.tip_curvature) and math.isinf(sol.tip_stress)


def test_the_second_method_agrees_within_the_estimates():
    """The Petrov-Galerkin projection (``galerkin``) of the same split gives the same tip quantities
    within the sum of both estimates."""
    kw = {"nu": NU, "sigma": 1.0, "gamma0": 0.1, "stretching": 0.1, "bending": 0.01, "tol": 1e-7}
    for load in (LOADS["wedge"], LOADS["profile"]):
        col = solve_steigmann_ogden(**kw, load=load)
        gal = solve_steigmann_ogden(**kw, load=load, method="galerkin")
        for key in ("tip_curvature", "energy_release_rate", "load_work"):
            assert abs(col.tip_values[key] - gal.tip_values[key]) <= (col.error_estimates[key]
                                                                       + gal.error_estimates[key]), key


def test_a_load_that_does_not_reach_the_crack_leaves_it_unloaded():
    """A profile that is zero on the crack (a residual zone beyond the tips): no sources, and every
    tip quantity is zero (not a failure of the empty particular part)."""
    sol = solve_steigmann_ogden(nu=NU, sigma=1.0, gamma0=0.05, bending=0.01, tol=1e-6,
                                load=Profile(x=(0.0, 1.2, 1.5, 4.0), p=(0.0, 0.0, -1.0, -1.0)))
    assert sol.energy_release_rate == sol.tip_curvature == sol.load_work == 0.0
    assert sol.admissible
