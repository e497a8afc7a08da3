"""The field in the plane of the body-force model (Section 3.5; docs/planefield.md (F19)-(F22)): the
new representations' Cauchy integrals against mpmath, the body force's part on the line against the
model's own kernel (P11), the faces' tractions against the solution's equation, equilibrium with the
body force by finite differences against Theta's gradient, compatibility, the closed-form far sum
against the direct one, the far field, and the error estimate against a finer solve."""

import math

import mpmath as mp
import numpy as np
import pytest

from quasistatic import fields, planefield, solve
from quasistatic.gapfield import in_reach, particular_field
from quasistatic.methods.bodyforce import SingularSeries, _theta_rule, operator_columns, panels_for
from quasistatic.methods.enriched import EnrichedSeries
from quasistatic.models.bodyforce import from_potential, rank_one
from quasistatic.numerics.radial_sums import radial_line_sums
from quasistatic.potentials import make_potential, thin_gap_potential

NU = 0.3
SIGMA = 0.01
LJ = {"kind": "lennard-jones", "epsilon": 1e-3, "sigma": 0.05, "density": 30.0}
EXP = {"kind": "exponential", "epsilon": 1e-3, "length": 0.02, "density": 30.0}
CASES = {"lefm": {}, "constant": {"gamma0": 0.1}, "curvature": {"gamma0": 0.1, "gamma1": 0.05}}


def body_of(spec: dict):
    return from_potential(make_potential(spec), NU, 1.0, 1.0)


_SOLUTIONS: dict = {}


def solution(model: str, spec: dict = LJ, tol: float = 1e-8):
    key = (model, spec["kind"], tol)
    if key not in _SOLUTIONS:
        _SOLUTIONS[key] = solve(model, nu=NU, sigma=SIGMA, body_force=body_of(spec), tol=tol, **CASES[model])
    return _SOLUTIONS[key]


def _cauchy(f, z: complex, pts) -> tuple[complex, complex]:
    """``(1/pi) int f/(t - z)`` and ``(1/pi) int f/(t - z)^2`` by mpmath (tanh-sinh, split at ``pts``)."""
    mp.mp.dps = 20
    return (complex(mp.quad(lambda t: f(t) / (t - z), pts)) / math.pi,
            complex(mp.quad(lambda t: f(t) / (t - z) ** 2, pts)) / math.pi)


ZS = (0.5 + 0.3j, 1.001 + 5e-4j, 0.999 + 1e-4j, 3.0 + 1.0j, -0.7 + 0.01j, 0.2 + 1e-3j)


@pytest.mark.parametrize("z", ZS)
def test_enriched_series_potentials_are_mpmaths_cauchy_integrals(z):
    """``(Z, Z', W)`` of an enriched Chebyshev series (polynomial exactly, the enrichment functions by
    their graded piecewise Legendre fits, (F22)) against mpmath's integrals of its ``phi`` and ``u2``:
    1e-14 of ``|Z|``, ``Z'`` 1e-12 of ``|Z'|`` (mpmath's own limit next to a tip)."""
    rep = EnrichedSeries(np.array([0.3, -0.1, 0.02]), np.array([0.5, -0.2, 0.1]), 3)
    Z, dZ, W = (v[0] for v in planefield.chebyshev_series_potentials(rep, 1.0, np.array([z])))
    pts = sorted({-1.0, -0.9999, 0.0, 0.9999, 1.0} | ({z.real} if abs(z.real) < 1 else set()))
    phi = lambda t: float(rep.slope(np.array(float(t))))
    c_phi, d_phi = _cauchy(phi, z, pts)
    c_u, _ = _cauchy(lambda t: float(rep.opening(np.array(float(t)))), z, pts)
    assert abs(Z - c_phi) <= 1e-14 * max(abs(Z), 1.0) and abs(W - c_u) <= 1e-14 * max(abs(W), 1.0)
    assert abs(dZ - d_phi) <= 1e-12 * abs(dZ)


def test_a_tips_cluster_of_elements_gives_the_sum_over_its_members_far_from_it():
    """The pseudo-element that stands for the elements by a tip (its first 20 Legendre coefficients by
    projection on its members) gives, at points far from both tips' clusters, the sum over all the
    elements: to 1e-13 of the largest on a grid over ``[-2, 2]^2`` (rounding: the enrichment's coefficients
    are 600 and the two add their terms in other orders; measured 2e-14)."""
    from quasistatic.planefield import _element_sums, _enrichment_fits, _enrichment_sums
    x, y = np.meshgrid(np.linspace(-2.0, 2.0, 41), np.linspace(-2.0, 2.0, 37))
    z = planefield.points(x, y).ravel()
    m, h, pcoef, ucoef = _enrichment_fits()
    e = np.array([-0.1, 600.0, 380.0])
    every = _element_sums((z[None, :] - m[:, None]) / h[:, None], h, np.tensordot(e, pcoef, axes=1),
                          np.tensordot(e, ucoef, axes=1), z.size)
    for want, got in zip(every, _enrichment_sums(z, e), strict=True):
        assert np.nanmax(np.abs(got - want)) <= 1e-13 * np.nanmax(np.abs(want))


@pytest.mark.parametrize("z", ZS)
def test_square_root_series_potentials_are_mpmaths_cauchy_integrals(z):
    """``(Z, Z', W)`` of ``phi = sum c_n T_n / sqrt(1 - t^2)`` by (F10) against mpmath in ``theta``."""
    rep = SingularSeries(np.array([0.4, -0.05, 0.01]))
    Z, dZ, W = (v[0] for v in planefield.singular_series_potentials(rep, 1.0, np.array([z])))
    n = np.array([1, 3, 5])
    mp.mp.dps = 20
    pts = sorted({0.0, math.pi} | ({math.acos(z.real)} if abs(z.real) < 1 else set()))
    weighted = lambda th: float(np.cos(n * float(th)) @ rep.c)
    c_phi = complex(mp.quad(lambda th: weighted(th) / (mp.cos(th) - z), pts)) / math.pi
    d_phi = complex(mp.quad(lambda th: weighted(th) / (mp.cos(th) - z) ** 2, pts)) / math.pi
    c_u = complex(mp.quad(lambda th: float(rep.opening(math.cos(float(th)))) * mp.sin(th) / (mp.cos(th) - z),
                          pts)) / math.pi
    assert abs(Z - c_phi) <= 1e-14 * max(abs(Z), 1.0) and abs(W - c_u) <= 1e-14
    assert abs(dZ - d_phi) <= 1e-12 * abs(dZ)


@pytest.mark.parametrize("spec", [LJ, EXP], ids=["lennard-jones", "exponential"])
def test_the_body_forces_part_on_the_line_is_the_models_kernel(spec):
    """On ``y = 0`` the body force's ``sigma22`` is ``K[phi] = int u2 kappa`` (3.105), its ``u2`` and
    ``sigma12`` vanish: the radial tables ``F``, ``g`` (F20) against the kernel ``kappa`` of (P11),
    computed by the solver's own route, on the same quadrature: 1e-10 of the largest (the two tables
    agree to 1e-11 of the kernel's largest value, measured)."""
    sol = solution("lefm", spec)
    body = sol.body_force
    x = np.linspace(-0.99, 0.99, 13)                # the kernel's table holds |x - a| <= 2
    panels = panels_for(body, 0)
    z = planefield.points(x, np.zeros_like(x))
    pots = planefield.singular_series_potentials(sol.representation, sol.params.zeta1, z)
    u, sig, _ = particular_field(x, np.zeros_like(x), sol.representation, body, sol.params.zeta1, pots, panels)
    want = operator_columns(body, x, lambda a: sol.representation.opening(a)[:, None], 0)[:, 0]
    scale = np.abs(want).max()
    assert np.abs(sig[:, 1, 1] - want).max() <= 1e-10 * scale
    assert np.abs(sig[:, 0, 1]).max() <= 1e-15 * scale and np.abs(u[:, 1]).max() <= 1e-18


def _hilbert(f, x: float) -> float:
    """``H[f](x) = (1/pi) PV int f(t)/(t - x) dt`` as ``(1/pi) [int (f(t) - f(x))/(t - x) dt + f(x)
    ln((1 - x)/(1 + x))]``: the bounded integrand in ``t = cos(theta)`` by 30-point Gauss-Legendre on
    panels graded geometrically (by 2, to 1e-12) toward both tips and split at ``x``, vectorised in ``f``."""
    g, w = np.polynomial.legendre.leggauss(30)
    tx = math.acos(x)
    grade = math.pi * 2.0 ** -np.arange(1, 41)
    edges = np.unique(np.concatenate([[0.0, math.pi, tx], grade, math.pi - grade]))
    mid, half = 0.5 * (edges[1:] + edges[:-1]), 0.5 * np.diff(edges)
    th = (mid[:, None] + half[:, None] * g).ravel()
    wt = (half[:, None] * w).ravel() * np.sin(th)
    t = np.cos(th)
    fx = f(np.array(x))
    return float(((f(t) - fx) / (t - x)) @ wt + fx * math.log((1 - x) / (1 + x))) / math.pi


@pytest.mark.parametrize(("model", "spec", "tol"), [("lefm", LJ, 1e-8), ("constant", EXP, 1e-7)],
                         ids=["lefm", "constant"])
def test_the_faces_tractions_are_the_solutions_equation(model, spec, tol):
    """On the faces the field's ``sigma22`` minus the model's face traction is the residual of (3.108),
    ``sigma + zeta1 H[phi] + K[phi] + gamma0 phi'``, with ``H`` by a graded Gauss rule (``lefm``: (3.46)) and ``K``
    by the model's kernel: equal to rounding (1e-14 of the series' coefficients) and the tables'
    agreement with the kernel (1e-10 of ``K``), and that residual is below 1e-6 sigma.  ``sigma12 = 0``.
    (The constant model with the exponential potential: with the Lennard-Jones one its solve runs to the
    cap of 1024 terms, 26 s, at tol 1e-7.)"""
    sol = solution(model, spec, tol)
    rep, p = sol.representation, sol.params
    x = np.array([-0.9, -0.4, 0.1, 0.55, 0.8, 0.97])
    f = sol.field(x, np.zeros_like(x), estimate=False)
    if model == "lefm":
        hil = np.array([np.sin(rep.n * math.acos(v)) @ rep.c / math.sin(math.acos(v)) for v in x])   # (3.46)
        traction = np.zeros_like(x)
    else:
        hil = np.array([_hilbert(rep.slope, v) for v in x])
        traction = -p.gamma0 * rep.curvature(x)
    k = operator_columns(sol.body_force, x, lambda a: rep.opening(a)[:, None], 0)[:, 0]
    residual = p.sigma + p.zeta1 * hil + k - traction
    # rounding of the series' coefficients (the constant model's a_1 is 2e5 sigma, cancelled by its
    # enrichment), and the radial tables against the kernel's (1e-10 of K, as on the line)
    coef = np.concatenate([rep.a if hasattr(rep, "a") else rep.c, getattr(rep, "e", [])])
    bound = 1e-14 * (np.abs(coef).sum() + SIGMA) + 1e-10 * np.abs(k).max()
    assert np.abs(f.sigma[:, 1, 1] - traction - residual).max() <= bound
    assert np.abs(residual).max() <= 1e-6 * SIGMA
    assert np.abs(f.sigma[:, 0, 1]).max() <= 1e-15
    assert np.abs(f.u[:, 1] - rep.opening(x)).max() <= 1e-14 * (np.abs(coef).sum() + SIGMA)


def test_curvature_faces_carry_the_shear_and_the_kernels_normal_stress():
    """Curvature model (3.109)-(3.110): on the faces ``sigma12 = s gamma1 phi''`` (3.60), and ``sigma22`` is
    the cracked body's part of the same series (docs/planefield.md (F14)) plus ``K[phi]``; it meets the
    face traction ``-gamma0 phi'`` within the field's own error estimate (the solution's residual)."""
    sol = solution("curvature", EXP, 1e-7)
    rep, p = sol.representation, sol.params
    x = np.array([-0.8, -0.3, 0.2, 0.6, 0.9])
    f = sol.field(x, np.zeros_like(x))
    shear, normal = fields.face_traction(sol.model, p, sol.sign, rep, x)          # (3.60)
    assert np.abs(f.sigma[:, 0, 1] - shear).max() <= 1e-10 * np.abs(shear).max()
    cracked = planefield.represented_field(x, np.zeros_like(x), sol._field_source[1], rep, None, p.nu, p.sigma)
    k = operator_columns(sol.body_force, x, lambda a: rep.opening(a)[:, None], 0)[:, 0]
    assert np.abs(f.sigma[:, 1, 1] - cracked.sigma[:, 1, 1] - k).max() <= 1e-12 * SIGMA
    assert np.all(np.abs(f.sigma[:, 1, 1] - normal) <= f.sigma_error)


def _body_force_density(sol, x: np.ndarray, y: np.ndarray, panels: int) -> np.ndarray:
    """``b = -grad Phi`` of the mirrored gap force, ``Phi = sum_a w u2(a) F(|X - a|)``, ``F = 2 Theta`` from
    :func:`thin_gap_potential` directly (its derivative by a centred difference), shape ``(N, 2)``."""
    a, w = _theta_rule(panels)
    q = w * sol.representation.opening(a)
    pot = sol.body_force.source[0]
    dx, dy = x[:, None] - a[None, :], np.broadcast_to(y[:, None], (x.size, a.size))
    r = np.hypot(dx, dy)
    h = 1e-6
    d_f = 2.0 * (thin_gap_potential(pot, r + h) - thin_gap_potential(pot, r - h)) / (2.0 * h)
    return -np.stack([(q * d_f * dx / r).sum(axis=1), (q * d_f * dy / r).sum(axis=1)], axis=-1)


@pytest.mark.parametrize("model", ["lefm", "curvature"])
def test_equilibrium_with_the_body_force_and_compatibility_by_differences(model):
    """``div sigma + b = 0`` with ``b`` from Theta's own gradient (the cracked body's part is divergence
    free), and ``sigma = C : grad u`` in plane strain, by fourth-order differences (step 2e-5) at points
    within the potential's reach and beyond: to 1e-8 of the body force and of the stress.  The exponential
    potential: its ``Theta`` is smooth, where a cut-off or a hard core puts kinks in each element's field
    that a difference across them would not resolve."""
    sol = solution(model, EXP)
    pts = np.array([[0.3, 0.03], [0.95, 0.02], [1.04, -0.05], [-0.6, 0.08], [0.2, 1.2]])
    x, y = pts[:, 0], pts[:, 1]
    h = 2e-5

    def d(f, axis: int):
        """Fourth-order centred difference of ``f(x, y)`` (a field) along ``axis``."""
        step = [np.array([h, 0.0]), np.array([0.0, h])][axis]
        at = [sol.field(x + k * step[0], y + k * step[1], estimate=False) for k in (-2, -1, 1, 2)]
        return [(vals[0] - 8 * vals[1] + 8 * vals[2] - vals[3]) / (12 * h)
                for vals in zip(*[(g.sigma, g.u) for g in at], strict=True)]
    (sx, ux), (sy, uy) = d(None, 0), d(None, 1)
    div = np.stack([sx[:, 0, 0] + sy[:, 0, 1], sx[:, 0, 1] + sy[:, 1, 1]], axis=-1)
    from quasistatic.gapfield import field_panels
    b = _body_force_density(sol, x, y, field_panels(sol))
    assert np.abs(b[:-1]).min() > 0 and np.all(b[-1] == 0)        # the last point is beyond the reach
    assert np.abs(div + b).max() <= 1e-8 * np.abs(b).max()
    mu, lam = 1 / (2 * (1 + NU)), NU / ((1 + NU) * (1 - 2 * NU))
    e11, e22, e12 = ux[:, 0], uy[:, 1], 0.5 * (uy[:, 0] + ux[:, 1])
    mid = sol.field(x, y, estimate=False).sigma
    want = np.stack([lam * (e11 + e22) + 2 * mu * e11, lam * (e11 + e22) + 2 * mu * e22, 2 * mu * e12], -1)
    got = np.stack([mid[:, 0, 0], mid[:, 1, 1], mid[:, 0, 1]], -1)
    assert np.abs(got - want).max() <= 1e-8 * np.abs(got).max()


def test_the_closed_form_far_sum_is_the_direct_sum_beyond_reach():
    """Beyond the reach every element is a centre of dilatation: the closed form in ``Z`` and ``W`` (F22)
    equals the direct sum over the quadrature's elements (1e-12 of the largest), so the field is
    continuous where :func:`particular_field` switches."""
    sol = solution("lefm")
    body, rep = sol.body_force, sol.representation
    radial = body.radial
    angle = np.linspace(-1.5, 1.5, 5)
    r = 1.05 * radial.reach
    x = np.concatenate([1.0 + r * np.cos(angle), -1.0 - r * np.cos(angle[:2]), [0.0, -0.5, 0.7]])
    y = np.concatenate([r * np.sin(angle), r * np.sin(angle[:2]), r * np.array([1.0, -1.0, 4.0])])
    assert not in_reach(x, y, radial.reach).any()
    z = planefield.points(x, y)
    pots = planefield.singular_series_potentials(rep, sol.params.zeta1, z)
    u, sig, grad = particular_field(x, y, rep, body, sol.params.zeta1, pots, 256)
    a, w = _theta_rule(256)
    direct = radial_line_sums(x, y, a, w * rep.opening(a), radial.edges, radial.f_coef, radial.g_coef,
                              radial.dilatation, radial.reach, NU)
    got = (sig[:, 0, 0], sig[:, 1, 1], sig[:, 0, 1], u[:, 0], u[:, 1], grad[:, 0], grad[:, 1])
    for g, d in zip(got, direct, strict=True):
        assert np.abs(g - d).max() <= 1e-12 * np.abs(d).max()


def test_far_from_the_crack_the_field_is_the_applied_tension():
    """At ``|z| = 10^3`` the stress is the far field ``sigma22 = sigma`` to O(|z|^-2)."""
    sol = solution("lefm")
    th = np.linspace(0.1, 3.0, 5)
    f = sol.field(1e3 * np.cos(th), 1e3 * np.sin(th), estimate=False)
    assert np.abs(f.sigma[:, 1, 1] - SIGMA).max() <= 1e-5 * SIGMA
    assert np.abs(f.sigma[:, 0, 0]).max() <= 1e-5 * SIGMA and np.abs(f.sigma[:, 0, 1]).max() <= 1e-5 * SIGMA


@pytest.mark.parametrize("model", ["lefm", "constant", "curvature"])
def test_the_error_estimate_bounds_the_error_against_a_finer_solve(model):
    """The estimate (the tip quantities' estimator at each point, from half and a quarter of the resolution
    and of the quadrature's panels) bounds the difference from the
    field of a solve at tol 1e-10 on twice the panels, at points near the faces, the tip and beyond (the
    exponential potential, whose solves converge as their estimates say, docs/planefield.md)."""
    sol = solution(model, EXP, tol=1e-5)
    fine = solution(model, EXP, tol=1e-10)
    x = np.array([0.5, 0.98, 1.02, -0.3, 1.5, 0.0])
    y = np.array([0.01, 0.02, 0.005, 0.1, 0.5, 0.0])
    got = sol.field(x, y)
    from quasistatic import gapfield
    ref = gapfield.body_force_field(x, y, fine, fine.representation, 2 * gapfield.field_panels(fine))
    err = np.abs(got.sigma - ref.sigma).max(axis=(-2, -1))
    assert np.all(err <= got.sigma_error + 1e-14)
    assert np.all(np.abs(got.u - ref.u).max(axis=-1) <= got.u_error + 1e-16)


def test_a_kernel_given_only_on_the_line_has_no_field():
    """A rank-one kernel has no pair potential behind it: the field says so."""
    sol = solve("lefm", nu=NU, sigma=SIGMA, body_force=rank_one(0.2), tol=1e-8)
    with pytest.raises(NotImplementedError, match="pair potential"):
        sol.field(np.array([0.5]), np.array([0.1]))


def _flux_error(sol) -> float:
    """The tip flux's error from its tip quantity's estimate: ``F ~ K^2`` (LEFM), ``gamma0 phi(1)^2``
    (constant), ``tau^2`` with ``tau = s gamma1 b0`` (curvature, (E8))."""
    e = sol.error_estimates
    if sol.model == "lefm":
        return 2.0 * abs(sol.tip_energy_flux) * e["stress_intensity_ratio"] / sol.stress_intensity_ratio
    if sol.model == "constant":
        return 2.0 * sol.params.gamma0 * abs(sol.tip_slope) * e["tip_slope"]
    return 2.0 * abs(sol.tip_energy_flux) * e["b0"] / abs(sol.b0)


@pytest.mark.parametrize(("model", "formulation", "tol"), [("lefm", None, 1e-8), ("constant", None, 1e-7),
                                                           ("curvature", "consistent", 1e-8),
                                                           ("curvature", "printed", 1e-8)],
                         ids=["lefm", "constant", "curvature-consistent", "curvature-printed"])
def test_j_with_the_body_forces_area_term_is_path_independent_and_the_tip_flux(model, formulation, tol):
    """(F23): ``bulk + faces - int b . u,1 dA`` is the same on circles of radius 0.05, 0.2 and 0.5 about the
    tip to 1e-8 of the flux (measured 1e-12 to 2e-9: the field's quadrature has a few panels fewer than the
    solver's, whose face equation it then meets to that difference), where the contour's part alone drifts
    by far more (the area term is needed),
    and it is the tip flux (Irwin's for LEFM, ``gamma0 phi(1)^2``, (E8) of ``b0`` with the body force's part
    of (B0)) within J's estimate and the flux's own, in both shear signs."""
    kw = CASES[model] | ({"formulation": formulation} if formulation else {})
    sol = solve(model, nu=NU, sigma=SIGMA, body_force=body_of(EXP | {"length": 0.05}), tol=tol, **kw)
    js = [sol.j_integral(r) for r in (0.05, 0.2, 0.5)]
    totals = np.array([j["total"] for j in js])
    flux = sol.tip_energy_flux
    spread = np.ptp(totals)
    assert spread <= 1e-8 * abs(flux)
    assert np.ptp([j["bulk"] + j["faces"] for j in js]) > 100 * max(spread, 1e-8 * abs(flux))
    for j in js:
        assert abs(j["total"] - flux) <= j["error"] + _flux_error(sol)


def test_the_curvature_models_b0_has_the_body_forces_part_of_b0_equation():
    """With a body force ``K[phi]`` joins (3.109)'s right-hand side, so (B0) gains its integral: ``b0`` (fourth
    order) then agrees with the series' own ``sum c_n / sqrt 2`` (second order, within its ``K^-2``: 2e-5 at
    256 terms), which (B0) without ``K`` misses by 1e-3."""
    sol = solve("curvature", nu=NU, sigma=SIGMA, body_force=body_of(EXP), terms=256, **CASES["curvature"])
    rep, p = sol.representation, sol.params
    direct = rep.b0
    without = rep.b0_from_equation(p.sigma, p.gamma0, p.zeta2, p.gamma1, sol.sign)
    assert abs(sol.b0 - direct) <= 2e-5 * abs(direct)
    assert abs(without - direct) >= 5e-4 * abs(direct)


def test_the_radial_sums_do_not_depend_on_the_number_of_threads():
    """Each point's sum runs over the elements in one order: 1 and 2 threads give the same bits."""
    import numba
    sol = solution("lefm")
    x, y = np.meshgrid(np.linspace(-1.2, 1.2, 31), np.linspace(-0.1, 0.1, 7))
    numba.set_num_threads(1)
    try:
        one = sol.field(x, y, estimate=False)
    finally:
        numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    two = sol.field(x, y, estimate=False)
    assert np.array_equal(one.sigma, two.sigma) and np.array_equal(one.u, two.u)
