"""Classical LEFM Griffith crack: closed form.

``(zeta1/pi) PV int phi(r)/(r - x) dr = -sigma`` has the bounded-opening solution
``u2 = (sigma/zeta1) sqrt(1 - x^2)``, so ``phi = -(sigma/zeta1) x / sqrt(1 - x^2)``;
ahead of the tip ``sigma22(x, 0) = sigma |x| / sqrt(x^2 - 1)`` and
``K_I = sigma sqrt(pi a)`` (6.2).  The faces are traction free; the energy flux into a tip is
Irwin's (6.4), :func:`irwin_flux`.
"""

from __future__ import annotations

import numpy as np

from .surface_model import SurfaceModel


def irwin_flux(nu: float, k: float) -> float:
    """(6.4) in plane strain: ``(1 - nu^2) K^2 / E``."""
    return (1.0 - nu * nu) * k * k


def face_traction(params, sign: float, rep, x) -> tuple[np.ndarray, np.ndarray]:
    """Traction-free faces: ``(sigma12, sigma22) = (0, 0)``."""
    x = np.asarray(x, dtype=float)
    return np.zeros_like(x), np.zeros_like(x)


def tip_flux(params, sign: float, tip_values) -> float:
    """Irwin's flux (6.4) with ``K = sigma sqrt(pi)`` (6.2), scaled."""
    return irwin_flux(params.nu, params.sigma * float(np.sqrt(np.pi)))


class LefmClosedForm:
    """The LEFM slope and opening in closed form (scaled, ``E = 1``)."""

    method = "closed-form"
    resolution = 0

    def __init__(self, sigma: float, zeta1: float):
        self.sigma = sigma
        self.zeta1 = zeta1

    def slope(self, x) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        with np.errstate(divide="ignore", invalid="ignore"):
            return -(self.sigma / self.zeta1) * x / np.sqrt(1.0 - x**2)

    def curvature(self, x) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        with np.errstate(divide="ignore", invalid="ignore"):
            return -(self.sigma / self.zeta1) / (1.0 - x**2) ** 1.5

    def shear(self, x) -> np.ndarray:
        return np.zeros_like(np.asarray(x, dtype=float))

    def opening(self, x) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        return (self.sigma / self.zeta1) * np.sqrt(np.clip(1.0 - x**2, 0.0, None))

    @property
    def crack_volume(self) -> float:
        """``Delta V = 2 int (sigma/zeta1) sqrt(1 - x^2) dx = pi sigma / zeta1``."""
        return float(np.pi * self.sigma / self.zeta1)

    def stress_ahead(self, x) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        return self.sigma * np.abs(x) / np.sqrt(x**2 - 1.0)

    @property
    def tip_slope(self) -> float:
        return -np.inf if self.sigma > 0 else (np.inf if self.sigma < 0 else 0.0)

    @property
    def tip_curvature(self) -> float:
        return self.tip_slope


class LefmPressureSeries:
    """LEFM under an even face pressure ``p = sum_n p_n U_{n-1}`` (odd ``n``): the inversion of
    ``zeta1 H[phi] = -p`` with (3.46) is ``phi = -(1/zeta1) sum_n p_n T_n / sqrt(1 - x^2)``, and
    ``u2 = -int_x^1 phi = -(1/zeta1) sum_n p_n sin(n theta) / n``, ``x = cos theta``.

    ``p_n = (2/pi) int p U_{n-1} sqrt(1-x^2) dx`` by Gauss-Chebyshev (2nd kind), ``n < 2 terms``.
    """

    method = "closed-form"

    def __init__(self, terms: int, zeta1: float, pressure):
        q = 4 * terms + 64
        theta = np.arange(1, q + 1) * np.pi / (q + 1)
        w = np.pi / (q + 1) * np.sin(theta) ** 2
        self.n = 2 * np.arange(terms) + 1
        test = np.sin(np.multiply.outer(theta, self.n)) / np.sin(theta)[:, None]
        self.p = (2.0 / np.pi) * (test * w[:, None]).T @ np.asarray(pressure(np.cos(theta)), dtype=float)
        self.zeta1 = zeta1
        self.resolution = int(terms)

    def opening(self, x) -> np.ndarray:
        th = np.arccos(np.clip(np.abs(np.asarray(x, dtype=float)), -1.0, 1.0))
        return (np.sin(np.multiply.outer(th, self.n)) / self.n) @ self.p / self.zeta1


MODEL = SurfaceModel(
    name="lefm", equation="(zeta1/pi) PV int phi/(r-x) dr = -sigma", primary=None,
    methods=("auto", "closed-form"), body_force_methods=("auto", "weighted"),
    auto_method=lambda params, formulation: ("closed-form", " (exact)"), auto_body_force="weighted",
    face_traction=face_traction, tip_flux=tip_flux, normal_faces=False, shear_faces=False)
