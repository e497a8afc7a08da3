"""LEFM closed forms (Section 3.3 with gamma = 0; (6.2))."""

import numpy as np

from quasistatic import solve


def test_opening_matches_closed_form_sqrt():
    sol = solve("lefm", nu=0.25, sigma=0.03)
    x = np.linspace(-0.99, 0.99, 41)
    assert np.allclose(sol.opening(x), 0.03 / sol.params.zeta1 * np.sqrt(1 - x**2), rtol=1e-13)


def test_stress_ahead_matches_closed_form():
    sol = solve("lefm", nu=0.3, sigma=0.02)
    x = np.array([-3.0, 1.05, 1.2, 2.0, 5.0])
    assert np.allclose(sol.stress_ahead(x), 0.02 * np.abs(x) / np.sqrt(x**2 - 1), rtol=1e-14)


def test_stress_intensity_is_sigma_sqrt_pi_and_flux_is_griffith():
    sol = solve("lefm", nu=0.2, sigma=0.01)
    assert np.isclose(sol.stress_intensity, 0.01 * np.sqrt(np.pi))
    assert np.isclose(sol.tip_energy_flux, (1 - 0.2**2) * np.pi * 0.01**2)
    assert np.isinf(sol.tip_stress) and "singular" in sol.tip_stress_reason
