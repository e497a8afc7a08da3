"""Excess properties and kernels of pair potentials against closed forms (docs/potentials.md)."""

import math

import numpy as np
import pytest
from scipy import integrate
from scipy.special import k0, k1, kn

from quasistatic.potentials import (
    crack_line_kernel,
    crack_line_kernel_reference,
    excess_properties,
    gamma0_tilted,
    kernel_theta,
    make_potential,
    thin_gap_potential,
)

EPS, ELL, N = 2.0, 0.5, 3.0
N2E = N * N * EPS


@pytest.fixture(scope="module")
def expo():
    return make_potential({"kind": "exponential", "epsilon": EPS, "length": ELL, "density": N})


def test_exponential_moments_match_closed_forms_P5_P7(expo):
    ex = excess_properties(expo)
    assert ex.gamma0.value == pytest.approx(3 * math.pi * N2E * ELL**4, rel=1e-12)
    assert ex.gamma1.value == pytest.approx(4 * math.pi * N2E * ELL**5, rel=1e-12)
    assert ex.phi0.value == pytest.approx(4 * math.pi * N2E * ELL**3, rel=1e-12)
    assert 0 < ex.gamma0.error < 1e-10 * ex.gamma0.value


def test_exponential_thin_gap_potential_is_2_n2eps_r_K1_P8(expo):
    r = np.array([0.05, 0.1, 0.5, 1.0, 3.0])
    assert np.allclose(thin_gap_potential(expo, r), 2 * N2E * r * k1(r / ELL), rtol=1e-9, atol=0)


def test_exponential_theta_kernel_is_4_n2eps_K0_over_l_P9(expo):
    r = np.array([0.1, 0.5, 1.0, 2.0])
    assert np.allclose(kernel_theta(expo, r), 4 * N2E * k0(r / ELL) / ELL, rtol=1e-6)


@pytest.mark.parametrize("nu", [0.0, 0.3, 0.45])
def test_crack_line_kernel_matches_lame_closed_form_P11(expo, nu):
    s = np.array([0.0, 0.02, 0.2, 0.5, 1.0, 2.0])
    u = s / ELL
    with np.errstate(all="ignore"):
        exact = 2 * (nu / (1 - nu) * 2 * N2E * s * k1(u)
                     + (1 - 2 * nu) / (1 - nu) * 2 * N2E * ELL**3 * (2 - u**2 * kn(2, u)) / s**2)
    exact[0] = 2 * N2E * ELL / (1 - nu)
    assert np.allclose(crack_line_kernel(expo, nu, s), exact, rtol=1e-8)


def test_compiled_kernel_equals_numpy_reference_for_lennard_jones():
    lj = make_potential({"kind": "lennard-jones", "epsilon": 1.0, "sigma": 0.1, "density": 2.0})
    s = np.linspace(0.0, 0.6, 13)
    assert np.allclose(crack_line_kernel(lj, 0.3, s), crack_line_kernel_reference(lj, 0.3, s),
                       rtol=1e-12, atol=1e-12 * np.abs(crack_line_kernel(lj, 0.3, s)).max())


def test_kernel_integral_is_the_winkler_stiffness_4_int_Theta_P13(expo):
    # int kappa ds = 4 int_0^inf Theta = 4 pi n^2 eps l^2; the 1/s^2 tail is added in closed form
    nu = 0.3
    S = 12.0
    body, _ = integrate.quad(lambda s: float(crack_line_kernel(expo, nu, np.array([s]))[0]), 0, S, limit=400)
    tail = 2 * (1 - 2 * nu) / (1 - nu) * 2 * N2E * ELL**3 * 2 / S
    assert 2 * body + 2 * tail == pytest.approx(4 * math.pi * N2E * ELL**2, rel=1e-6)


def test_lennard_jones_gamma0_is_the_classical_surface_energy():
    # hard core at sigma, cutoff far: -(pi n^2 / 2) int_sigma^inf r^3 w = (pi/2) n^2 eps sigma^4 (3/2)
    lj = make_potential({"kind": "lennard-jones", "epsilon": 1.0, "sigma": 1.0, "density": 1.0, "cutoff": 1e4})
    assert excess_properties(lj).gamma0.value == pytest.approx(0.75 * math.pi, rel=1e-6)


def test_tilted_gamma0_by_its_integral_has_the_sqrt_factor_of_2_61(expo):
    g0 = excess_properties(expo).gamma0.value
    for slope in (0.0, 0.3, 2.0):
        assert gamma0_tilted(expo, slope) == pytest.approx(g0 * math.sqrt(1 + slope**2), rel=1e-12)


@pytest.mark.parametrize("spec, key", [
    ({"kind": "buckingham"}, "potential.kind"),
    ({"kind": "morse", "depth": 1.0, "alpha": 2.0, "density": 1.0}, "potential.r_e"),
    ({"kind": "lennard-jones", "epsilon": 1.0, "sigma": 1.0, "density": 1.0, "cutoff": 1.1}, "potential.cutoff"),
    ({"kind": "exponential", "epsilon": 1.0, "length": -1.0, "density": 1.0}, "potential.length"),
    ({"kind": "exponential", "epsilon": 1.0, "length": 1.0, "density": 1.0, "sigma": 2.0}, "potential.sigma"),
])
def test_bad_potential_names_the_key(spec, key):
    with pytest.raises(ValueError, match=key.replace(".", r"\.")):
        make_potential(spec)


COPPER = {"kind": "morse", "depth": 0.3429, "alpha": 1.3588, "r_e": 2.866, "density": 0.0847}   # Girifalco-Weizer


def test_a_morse_hard_core_near_zero_is_no_core_and_one_near_r_e_makes_copper_s_gamma0_positive():
    from quasistatic.potentials import excess_properties, make_potential
    bare = excess_properties(make_potential(COPPER))
    assert bare.gamma0.value < 0 < COPPER["alpha"] * COPPER["r_e"] - math.log(32.0)
    tiny = excess_properties(make_potential(dict(COPPER, core=1e-6)))
    assert tiny.gamma0.value == pytest.approx(bare.gamma0.value, rel=1e-9)
    cored = excess_properties(make_potential(dict(COPPER, core=COPPER["r_e"])))
    assert cored.gamma0.value > 0 and cored.gamma1.value > 0


def test_a_scene_with_a_bare_morse_copper_names_the_hard_core(tmp_path, capsys):
    from propagate.cli import main
    from tests.propagate.scenes import CCTS
    text = CCTS.replace("gamma0 = 0.1\ngamma1 = 1.0", 'potential = {kind = "morse", depth = 0.3429, alpha = 1.3588, '
                        "r_e = 2.866, density = 0.0847}")
    (tmp_path / "s.toml").write_text(text)
    assert main(["run", str(tmp_path / "s.toml"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "surface.potential.core" in err and "ln 32" in err and len(err.strip().splitlines()) == 1
