"""Chapter IV: the singular-perturbation (boundary-layer) model of the crack profile.

The zero-order jump momentum balance (4.26), with the zero-order excess property
``gamma~0 = g sqrt(1 + h0'^2)`` of (2.61) (``g = pi int s^3 psi``) and the constant ``Phi0``
of (2.51), reads (docs/perturbation.md)::

    (4.26)1   g h0' h0'' / (1 + h0'^2) - g h0' h0'' / (1 + h0'^2) - h0' Phi0 = -h0' Phi0 = 0
    (4.26)2   g h0'' [h0'^2 / (1 + h0'^2) + 1 / (1 + h0'^2)] + Phi0 + sigma = g h0'' + Phi0 + sigma = 0

The ``sqrt(1 + h'^2)`` of (2.61) cancels every nonlinear term: (4.26)2 is linear, and with
``h0(+-1) = 0`` its solution is the parabola (P4.1)::

    h0(x) = (sigma + Phi0) (1 - x^2) / (2 g).

(4.26)1 forces ``Phi0 h0' = 0``: a flat (closed) crack unless ``Phi0 = 0``; the text discards it
as extraneous (it is the first of two conditions on one unknown).  :attr:`extraneous_residual`
reports how far the profile is from satisfying it.

The shear stress next to the faces is (4.41)::

    tau12 = -(1 - 2 nu) Phi0 h0' / ((1 - nu) (1 + h0'^2)).

Units are those of (2.7): lengths by ``a``, stresses by ``E``, ``g`` by ``E a``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .parameters import check_finite, check_scaled


@dataclass(frozen=True)
class PerturbationSolution:
    """The zero-order profile of Chapter IV at one load.

    Attributes
    ----------
    nu, sigma : float
        Poisson's ratio and the far-field load (units of ``E``).
    gamma0 : float
        ``g = pi int s^3 psi``, the flat-face value of (2.61) (units ``E a``).
    phi0 : float
        ``Phi0`` of (2.51) (units ``E``).
    """

    nu: float
    sigma: float
    gamma0: float
    phi0: float
    model: str = "perturbation"

    @property
    def amplitude(self) -> float:
        """``(sigma + Phi0) / (2 g)``: the opening at the centre."""
        return (self.sigma + self.phi0) / (2.0 * self.gamma0)

    def opening(self, x) -> np.ndarray:
        """``h0(x)`` (P4.1); 0 outside the crack."""
        x = np.asarray(x, dtype=float)
        return np.where(np.abs(x) <= 1.0, self.amplitude * (1.0 - x * x), 0.0)

    def slope(self, x) -> np.ndarray:
        """``h0'(x) = -2 A x``."""
        return -2.0 * self.amplitude * np.asarray(x, dtype=float)

    def curvature(self, x) -> np.ndarray:
        """``h0'' = -(sigma + Phi0) / g``, constant."""
        return np.full(np.shape(x), -2.0 * self.amplitude)

    @property
    def tip_slope(self) -> float:
        return float(self.slope(1.0))

    @property
    def tip_curvature(self) -> float:
        return -2.0 * self.amplitude

    def shear_near_faces(self, x) -> np.ndarray:
        """``tau12`` of (4.41) beside the faces (units ``E``)."""
        h = self.slope(x)
        return -(1.0 - 2.0 * self.nu) * self.phi0 * h / ((1.0 - self.nu) * (1.0 + h * h))

    def extraneous_residual(self, x) -> np.ndarray:
        """The left side of (4.26)1 on the profile, ``-h0' Phi0`` (0 only if ``Phi0 = 0``)."""
        return -self.slope(x) * self.phi0

    def residual_26_2(self, x, h=None, dh=None, d2h=None) -> np.ndarray:
        """(4.26)2 in its printed, nonlinear form with ``gamma~0 = g sqrt(1 + h'^2)`` (2.61), on the
        given profile derivatives (default: this one's)."""
        x = np.asarray(x, dtype=float)
        dh = self.slope(x) if dh is None else np.asarray(dh)
        d2h = self.curvature(x) if d2h is None else np.asarray(d2h)
        q = 1.0 + dh * dh
        dgamma = self.gamma0 * dh * d2h / np.sqrt(q)              # d/dx (g sqrt(1 + h'^2))
        return dgamma * dh / np.sqrt(q) + self.gamma0 * np.sqrt(q) * d2h * q**-1.5 + self.phi0 + self.sigma

    def summary(self, residual: bool = False) -> dict:
        """The profile's numbers as a plain dict (``propagate solve --model perturbation --json``):
        closed form, so the error estimate is 0 and there is no discrete system."""
        return {"model": self.model, "method": "closed-form", "nu": self.nu, "sigma": self.sigma,
                "gamma0": self.gamma0, "phi0": self.phi0, "opening_center": float(self.opening(0.0)),
                "tip_slope": self.tip_slope, "tip_curvature": self.tip_curvature,
                "shear_near_tip": float(self.shear_near_faces(1.0)),
                "extraneous_residual_at_tip": float(self.extraneous_residual(1.0)),
                "error_estimate": 0.0, "warnings": self.warnings, "admissible": self.sigma + self.phi0 >= 0}

    @property
    def warnings(self) -> list:
        out = []
        if self.phi0 != 0.0:
            out.append(f"(4.26)1 is not satisfied: it forces Phi0 h0' = 0, and Phi0 = {self.phi0:.3g} "
                       "(the text discards it as extraneous; see extraneous_residual)")
        if self.sigma + self.phi0 < 0:
            out.append("sigma + Phi0 < 0: the zero-order faces interpenetrate")
        return out


def solve_perturbation(nu: float, sigma: float, gamma0: float, phi0: float = 0.0) -> PerturbationSolution:
    """The zero-order profile of Chapter IV ((4.26)2 with (2.51), (2.61)).

    Raises
    ------
    ValueError
        Naming the parameter: ``gamma0`` must be > 0 (the profile is ``(sigma + Phi0)/(2 gamma0)``
        times ``1 - x^2``), ``nu`` in ``(-1, 0.5)``.
    """
    phi0 = check_finite("phi0", phi0)
    nu, sigma, surface = check_scaled(nu, sigma, gamma0=gamma0)
    gamma0 = surface["gamma0"]
    if not gamma0 > 0.0:
        raise ValueError(f"gamma0 must be > 0 for model 'perturbation' (the profile is proportional "
                         f"to 1/gamma0), got {gamma0!r}")
    return PerturbationSolution(nu, sigma, gamma0, phi0)
