"""Chapter IV's zero-order profile against a boundary-value solve and the constant-tension model."""

import math

import numpy as np
import pytest
from scipy import integrate

from quasistatic import solve
from quasistatic.models.perturbation import solve_perturbation

NU = 0.3
ZETA1 = 1.0 / (2.0 * (1.0 - NU**2))


@pytest.mark.parametrize("phi0", [0.0, 0.004])
def test_profile_equals_an_independent_bvp_solve_of_4_26_2(phi0):
    sol = solve_perturbation(NU, 0.02, 0.05, phi0)
    g = sol.gamma0

    def rhs(x, y):
        # (4.26)2 as printed, solved for h'' with gamma~0 = g sqrt(1 + h'^2) (2.61)
        _, dh = y
        q = 1.0 + dh * dh
        coeff = g * dh * dh / q + g / q
        return np.vstack([dh, -(phi0 + 0.02) / coeff])

    x = np.linspace(-1, 1, 41)
    bvp = integrate.solve_bvp(rhs, lambda ya, yb: np.array([ya[0], yb[0]]), x, np.zeros((2, x.size)),
                              tol=1e-10)
    assert bvp.success
    assert np.allclose(bvp.sol(x)[0], sol.opening(x), rtol=0, atol=1e-10 * sol.amplitude)
    assert np.abs(sol.residual_26_2(x)).max() < 1e-14


def test_extraneous_condition_4_26_1_forces_phi0_times_slope_zero():
    assert np.abs(solve_perturbation(NU, 0.02, 0.05, 0.0).extraneous_residual(np.linspace(-1, 1, 9))).max() == 0
    sol = solve_perturbation(NU, 0.02, 0.05, 0.004)
    assert np.abs(sol.extraneous_residual(np.array([0.5]))).max() > 0 and sol.warnings


def test_shear_near_faces_4_41_is_odd_and_vanishes_without_phi0():
    sol = solve_perturbation(NU, 0.02, 0.05, 0.004)
    x = np.array([0.2, 0.7])
    assert np.allclose(sol.shear_near_faces(-x), -sol.shear_near_faces(x))
    h = sol.slope(x)
    assert np.allclose(sol.shear_near_faces(x), -(1 - 2 * NU) * 0.004 * h / ((1 - NU) * (1 + h * h)))
    assert not solve_perturbation(NU, 0.02, 0.05).shear_near_faces(x).any()


def test_constant_tension_model_tends_to_the_perturbation_profile_at_large_tension():
    # gamma phi' + zeta1 H[phi] = -sigma with eps = zeta1/gamma -> 0:
    # 2 gamma u2(0) / sigma = 1 - (2 eps / pi) (1 + J) + O(eps^2), J = int_0^1 (1-s) s ln((1-s)/(1+s)) ds
    J, _ = integrate.quad(lambda s: (1 - s) * s * math.log((1 - s) / (1 + s)), 0, 1)
    sigma = 0.01
    gaps = []
    for eps in (1e-2, 5e-3, 2.5e-3):
        gamma = ZETA1 / eps
        const = solve("constant", nu=NU, sigma=sigma, gamma0=gamma, tol=1e-11)
        pert = solve_perturbation(NU, sigma, gamma)
        ratio = const.opening_center / float(pert.opening(0.0))
        gaps.append(abs(ratio - (1 - 2 * eps * (1 + J) / math.pi)))
        assert abs(ratio - 1) == pytest.approx(2 * eps * (1 + J) / math.pi, rel=0.05)
    # the remainder is second order in eps
    orders = [math.log2(gaps[i] / gaps[i + 1]) for i in range(2)]
    assert all(1.8 < p < 2.2 for p in orders), orders


def test_bad_gamma0_names_the_parameter():
    with pytest.raises(ValueError, match="gamma0"):
        solve_perturbation(NU, 0.01, 0.0)


def test_cli_solve_perturbation_json_and_bad_input():
    import json
    import subprocess
    import sys
    run = [sys.executable, "-m", "propagate.cli", "solve", "--model", "perturbation", "--nu", "0.3", "--sigma",
           "0.01", "--gamma0", "0.1"]
    p = subprocess.run([*run, "--json"], capture_output=True, text=True, check=False)
    out = json.loads(p.stdout)
    assert p.returncode == 0 and out["opening_center"] == pytest.approx(0.01 / 0.2) and not out["warnings"]
    p = subprocess.run([*run, "--gamma1", "1"], capture_output=True, text=True, check=False)
    assert p.returncode == 2 and "perturbation" in p.stderr and "Traceback" not in p.stderr
