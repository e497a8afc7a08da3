"""The curvature model (3.61), consistent formulation, under face pressures (issue 26;
docs/loads_curvature.md): hp collocation graded to the tips and the load's breakpoints, against the
far-field solve, the local logarithm (K1), its own convergence and QUADPACK's residual, and the
face strain and displacement of (K3)."""

import math

import numpy as np
import pytest

from quasistatic import solve
from quasistatic.loads import Patch, Profile, Wedge
from quasistatic.methods import hpcurvature
from quasistatic.models.parameters import validate

NU, G0, G1 = 0.3, 0.1, 0.001
LOADS = {"patch": Patch(extent=0.5), "profile": Profile(x=(0.0, 0.3, 0.8), p=(1.0, -0.5, 0.2))}


def under(load, tol=1e-9, **kw):
    return solve("curvature", nu=NU, sigma=1.0, gamma0=G0, gamma1=G1, load=load, tol=tol, **kw)


def series(load, p):
    pr = validate("curvature", nu=NU, sigma=1.0, gamma0=G0, gamma1=G1)
    return hpcurvature.solve_hp_curvature_under_load(p, pr.zeta1, pr.zeta2, pr.gamma0, pr.gamma1, load, 1.0)[0]


def test_a_pressure_on_the_whole_crack_is_the_far_field_less_its_own_lateral_strain():
    """(3.36): the far field poses the problem of a pressure ``sigma`` on the whole crack.  The tip
    curvature, ``b0`` and the tip flux (E8) agree; the face strain differs by the far field's own
    ``-nu (1 + nu) sigma`` (3.37); the stress ahead by ``sigma``."""
    load, remote = under(Patch(extent=2.0)), solve("curvature", nu=NU, sigma=1.0, gamma0=G0, gamma1=G1, method="hp",
                                                   tol=1e-9)
    for name in ("tip_curvature", "b0", "tip_energy_flux", "crack_volume"):
        assert getattr(load, name) == pytest.approx(getattr(remote, name), rel=1e-12), name
    x = np.array([0.0, 0.4, 0.9, 0.999, 1.0])
    assert np.allclose(load.face_strain(x) - remote.face_strain(x), NU * (1.0 + NU), rtol=1e-9)
    ahead = np.array([1.05, 2.0])
    assert np.allclose(load.stress_ahead(ahead) + 1.0, remote.stress_ahead(ahead), rtol=1e-12)


@pytest.mark.parametrize("name", list(LOADS))
def test_the_tip_curvature_converges_exponentially_and_the_estimate_bounds_its_error(name):
    """Against degree 28: the changes per step of 4 in the degree fall by at least 10 until 1e-11,
    and ``solve``'s estimate at tol 1e-9 bounds the true error."""
    load = LOADS[name]
    ref = series(load, 28).tip_curvature
    errors = [abs(series(load, p).tip_curvature - ref) / abs(ref) for p in (8, 12, 16)]
    assert errors[1] < errors[0] / 10 and (errors[2] < errors[1] / 10 or errors[2] < 1e-11)
    sol = under(load)
    assert abs(sol.tip_curvature - ref) <= sol.error_estimates["tip_curvature"] + 1e-13 * abs(ref)
    assert sol.error_estimates["tip_curvature"] <= 1e-9 * abs(sol.tip_curvature)


def test_the_residual_by_quadpack_is_small_and_falls_with_the_tolerance():
    """(3.61) with ``-p`` on its right under the patch, by QUADPACK's principal value at points off
    the breakpoints (and the breakpoints, where ``psi`` has its logarithms, as QUADPACK's points):
    below 1e-8 at tol 1e-10, and a hundred times below the residual at tol 1e-5 (measured: 2.5e-5
    to 1.6e-9; the profile's, 2e-7 to 1e-12 and not monotone in between, is in
    docs/loads_curvature.md: each of these residuals takes 15 s of QUADPACK)."""
    from quasistatic.residual import max_residual

    def residual(sol) -> float:
        # two of the solution's five residual points (each costs seconds of QUADPACK), with the
        # breakpoints +-0.5 as QUADPACK's points, as Solution.residual passes them
        return max_residual(sol.model, sol.params, sol.sign, sol.representation, (0.33, 0.87), (-0.5, 0.5),
                            load=sol.load)
    coarse, fine = residual(under(LOADS["patch"], tol=1e-5)), residual(under(LOADS["patch"], tol=1e-10))
    assert fine < 1e-8 and fine < coarse / 100


def test_psi_has_the_logarithm_of_the_pressure_jump_on_both_sides():
    """(K1): at a jump ``[p]`` of the pressure ``psi ~ -([p] / (pi s zeta2 gamma1)) ln|x - c|``, so
    ``(psi(c + d1) - psi(c + d2)) / ln(d1 / d2)`` tends to the coefficient from either side."""
    sol = under(Patch(extent=0.5), tol=1e-11)
    prm, rep = sol.params, sol.representation
    coefficient = -(0.0 - 1.0) / (math.pi * sol.sign * prm.zeta2 * prm.gamma1)
    for side in (1.0, -1.0):
        q = (rep.shear(np.array(0.5 + side * 1e-6)) - rep.shear(np.array(0.5 + side * 1e-7))) / math.log(10.0)
        assert float(q) == pytest.approx(coefficient, rel=1e-3)


def test_the_faces_displacement_integrates_the_face_strain():
    """(K3): ``u1`` of the driver's profiles (the load's part, the shear transform's integral and
    ``gamma0 phi``) has the face strain as its derivative (central differences)."""
    from propagate.physics.tipstates import StaticTips
    from propagate.scene import parse_scene
    scene = parse_scene(f"""
[material]
E = 1.0
nu = {NU}
[surface]
model = "curvature"
gamma0 = {G0}
gamma1 = {G1}
[crack]
a0 = 1.0
da = 0.05
[load]
pattern = "pressure"
extent = 0.5
values = [0.01]
[criterion]
kind = "energy"
rho_Gc = 0.2
gamma_s = 0.1
[stop]
max_half_length = 1.2
""")
    tips = StaticTips(scene)
    _, prof = tips.state(1.0)
    sol = under(Patch(extent=0.5))
    x = tips.x
    inner = (np.abs(x) < 0.95) & (np.abs(np.abs(x) - 0.5) > 0.05)
    h = 1e-5

    def u1_at(t):
        """(K3) at any points (the driver's formula), to difference it"""
        prm, rep = sol.params, sol.representation
        return (Patch(extent=0.5).face_u1(1.0, t, NU) - sol.sign * prm.gamma1 / prm.zeta1 * rep.integral_hilbert_shear(t)
                - (1.0 + NU) * (1.0 - 2.0 * NU) * prm.gamma0 * sol.slope(t))
    slope = (u1_at(x[inner] + h) - u1_at(x[inner] - h)) / (2.0 * h)
    strain = sol.face_strain(x[inner])
    assert np.allclose(slope, strain, rtol=1e-6, atol=1e-7 * np.max(np.abs(strain)))
    assert np.allclose(u1_at(x[inner]), prof["u1"][inner], rtol=1e-12, atol=1e-15)


def test_point_forces_are_refused_naming_the_reason():
    with pytest.raises(ValueError, match=r"1/\(x - b\)"):
        under(Wedge(position=0.4))
    with pytest.raises(ValueError, match=r"1/\(x - b\)"):
        under(Wedge(position=0.0))
