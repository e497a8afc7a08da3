"""LEFM under a face load in the whole plane (issue 28; docs/planefield.md (F16)-(F18)): the closed
forms in the Joukowski variable against Griffith, QUADPACK's Cauchy integral of the pressure and
mpmath's derivatives; the field against the face data and the stress ahead of docs/loads.md
(independent closed forms and quadratures), equilibrium by differences, J = G."""

import itertools
import math

import mpmath as mp
import numpy as np
import pytest
from scipy import integrate

from quasistatic import solve
from quasistatic.loadfield import SERIES_BELOW, FaceLoadedGriffith, face_load_potentials
from quasistatic.loads import Patch, Profile, Remote, Wedge
from quasistatic.numerics.chebyshev_cauchy import joukowski

NU = 0.3
LOADS = {"patch": Patch(extent=0.5), "profile": Profile(x=(0.0, 0.3, 0.8), p=(1.0, -0.5, 0.2)),
         "wedge": Wedge(position=0.4), "centre": Wedge(position=0.0)}
#: points near the faces, near a tip, beyond it and far, on both sides of the series' switch
POINTS = np.array([0.3 + 0.2j, 1.5 + 0.1j, -0.7 + 0.05j, 3.0 + 2.0j, 0.2 + 1.2j, 0.9 + 0.6j, 5.0 + 5.0j,
                   0.62 + 0.01j, -1.01 + 0.002j])


def quad_z(load, z):
    """``(1/(pi s)) int p(t) sqrt(1 - t^2)/(z - t) dt`` by QUADPACK between the pattern's breakpoints;
    a pair of forces ``P`` at ``+-b``: ``2 P z sqrt(1 - b^2)/(pi s (z^2 - b^2))``, at the centre ``P/(pi s z)``."""
    s = np.sqrt(z - 1) * np.sqrt(z + 1)
    if load.point_forces(1.0):
        (b, p), = load.point_forces(1.0)
        return 2 * p * z * math.sqrt(1 - b * b) / (math.pi * s * (z * z - b * b)) if b else p / (math.pi * s * z)
    cuts = sorted({0.0, 1.0} | {v for lo, hi, _, _ in load.pieces(1.0) for v in (lo, hi)})
    cuts = [-c for c in cuts[::-1]] + cuts[1:]
    total = 0j
    for lo, hi in itertools.pairwise(cuts):
        for part in (np.real, np.imag):
            v = integrate.quad(lambda t, part=part: part(load.pressure(1.0, t) * math.sqrt(1 - t * t) / (z - t)),
                               lo, hi, epsabs=1e-15, epsrel=1e-13, limit=200)[0]
            total += v if part is np.real else 1j * v
    return total / (math.pi * s)


def test_the_switch_between_series_and_closed_forms_lies_among_the_points():
    _, zeta = joukowski(POINTS)
    assert (np.abs(zeta) < SERIES_BELOW).any() and (np.abs(zeta) >= SERIES_BELOW).any()


def test_the_remote_pattern_is_griffiths_field():
    """``p = 1`` on the whole crack is the far field less the uncracked body: (F5)."""
    from quasistatic.planefield import griffith_potentials
    z, dz, w = face_load_potentials(Remote(), 1.0, POINTS)
    gz, gdz, gw = griffith_potentials(1.0, POINTS)
    assert np.abs(z - gz).max() < 1e-14 and np.abs(dz - gdz).max() < 1e-13 and np.abs(w - gw).max() < 1e-14
    g = FaceLoadedGriffith(nu=NU, load=Remote(), factor=2.0)
    x, y = np.meshgrid(np.linspace(-2, 2, 9), np.linspace(-1, 1, 5))
    ref = solve("lefm", nu=NU, sigma=2.0).field(x, y)
    assert np.allclose(g.field(x, y).sigma, ref.sigma, rtol=0, atol=1e-14, equal_nan=True)


@pytest.mark.parametrize("name", list(LOADS))
def test_z_is_quadpacks_integral_of_the_pressure_and_its_derivatives_are_mpmaths(name):
    """``Z`` (F16)-(F18) against QUADPACK (1e-12); ``Z'`` and ``W' = Z`` against mpmath's
    derivatives of the same closed forms at 20 digits (which checks the chain rule in ``zeta``)."""
    load = LOADS[name]
    z, dz, _ = face_load_potentials(load, 1.0, POINTS)
    for i, zi in enumerate(POINTS):
        ref = quad_z(load, zi)
        assert abs(z[i] - ref) <= 1e-12 * max(1.0, abs(ref))
    mp.mp.dps = 20
    for i, zi in enumerate(POINTS[:4]):
        def part(k):
            return lambda v: mp.mpc(complex(face_load_potentials(load, 1.0, np.array([complex(v)]))[k][0]))
        d_num = complex(mp.diff(part(0), mp.mpc(zi), h=mp.mpf("1e-5"), method="step"))
        w_num = complex(mp.diff(part(2), mp.mpc(zi), h=mp.mpf("1e-5"), method="step"))
        assert abs(dz[i] - d_num) <= 1e-7 * max(1.0, abs(dz[i])) and abs(z[i] - w_num) <= 1e-7 * max(1.0, abs(z[i]))


@pytest.mark.parametrize("name", list(LOADS))
def test_the_field_meets_the_face_data_stress_ahead_and_is_in_equilibrium(name):
    """Just above a face (``y = 1e-10``) the closed forms give ``sigma22 = -F p``, ``sigma12 = 0``, the
    opening (L5)-(L7) and ``u1`` (L11) (quadratures and closed forms of docs/loads.md, to the
    ``y log y`` of the step away); ahead, (L12)'s ``sigma22`` to 1e-12; and central differences
    give ``div sigma = 0`` and Hooke's law."""
    load, factor = LOADS[name], 2.0
    g = FaceLoadedGriffith(nu=NU, load=load, factor=factor)
    x = np.array([-0.9, -0.55, -0.2, 0.15, 0.35, 0.45, 0.62, 0.95])
    f = g.field(x, np.full(x.shape, 1e-10))
    p = 0.0 if load.point_forces(1.0) else factor * load.pressure(1.0, x)
    assert np.allclose(f.sigma[:, 1, 1], -p, rtol=0, atol=1e-7) and np.abs(f.sigma[:, 0, 1]).max() < 1e-7
    assert np.allclose(f.u[:, 1], g.opening(x), rtol=0, atol=1e-8)
    assert np.allclose(f.u[:, 0], factor * load.face_u1(1.0, x, NU), rtol=0, atol=1e-8)
    on = g.field(x, np.zeros_like(x))
    assert np.allclose(on.sigma[:, 1, 1], -p, atol=1e-14) and np.allclose(on.u[:, 1], g.opening(x), atol=1e-15)
    xs = np.array([1.001, 1.3, 2.5, 10.0])
    ahead = g.field(xs, np.zeros_like(xs)).sigma[:, 1, 1]
    assert np.allclose(ahead, factor * load.stress_ahead(1.0, xs), rtol=1e-12, atol=1e-14)
    pts, h = np.array([[0.3, 0.2], [1.2, 0.1], [0.9, -0.4], [-1.5, 0.7]]), 1e-5

    def at(dx, dy):
        return g.field(pts[:, 0] + dx, pts[:, 1] + dy)
    c, xp, xm, yp, ym = at(0, 0), at(h, 0), at(-h, 0), at(0, h), at(0, -h)
    ds_dx, ds_dy = (xp.sigma - xm.sigma) / (2 * h), (yp.sigma - ym.sigma) / (2 * h)
    scale = np.abs(c.sigma).max()
    assert np.abs(ds_dx[:, 0, 0] + ds_dy[:, 0, 1]).max() < 1e-6 * scale
    assert np.abs(ds_dx[:, 0, 1] + ds_dy[:, 1, 1]).max() < 1e-6 * scale
    du_dx, du_dy = (xp.u - xm.u) / (2 * h), (yp.u - ym.u) / (2 * h)
    s11, s22, s12 = c.sigma[:, 0, 0], c.sigma[:, 1, 1], c.sigma[:, 0, 1]
    assert np.allclose(du_dx[:, 0], (1 - NU**2) * s11 - NU * (1 + NU) * s22, rtol=0, atol=1e-7 * scale)
    assert np.allclose(0.5 * (du_dx[:, 1] + du_dy[:, 0]), (1 + NU) * s12, rtol=0, atol=1e-7 * scale)
    far = 1e3 * np.exp(1j * np.array([0.3, 1.4]))
    assert np.abs(g.field(far.real, far.imag).sigma).max() < 1e-5 * factor


@pytest.mark.parametrize("name", list(LOADS))
def test_j_on_circles_inside_the_free_stretch_is_irwins_g_and_a_circle_reaching_the_load_is_refused(name):
    g = FaceLoadedGriffith(nu=NU, load=LOADS[name], factor=2.0)
    reach = {"patch": 0.5, "profile": 0.8, "wedge": 0.4, "centre": 0.0}[name]
    # 800 Gauss points in the angle: 1e-13 off the load; a circle passing the load by 0.05 (1 - reach)
    # meets the peak of the traction-free field next to it and takes 3e-12
    for r, rel in ((0.02, 1e-12), (0.5 * (1 - reach), 1e-12), (0.95 * (1 - reach), 1e-11)):
        assert g.j_integral(r)["total"] == pytest.approx(g.energy_release_rate, rel=rel)
    with pytest.raises(ValueError, match="reaches the load"):
        g.j_integral(1.0 - reach + 0.01)
    for bad in (0.0, -0.1):
        with pytest.raises(ValueError, match=r"radius must be in \(0, 1\)"):
            g.j_integral(bad)
    assert g.energy_release_rate == pytest.approx((1 - NU**2) * (2.0 * LOADS[name].k1(1.0)) ** 2, rel=1e-15)
