"""The Steigmann-Ogden surface: faces with a stored energy (the model).

The model (docs/steigmann_ogden.md has the derivation and equation numbers (S1)-(S12)).  Each
face carries the surface energy per unit reference length (scaled by ``E a``, (2.7))::

    W = (gamma0/2) u2,1^2 + (C_s/2) u1,1^2 + (chi/2) u2,11^2                                   (S1)

It is the Steigmann-Ogden energy expanded to second order about the flat face with residual
tension ``gamma0``. ``C_s = lambda_s + 2 mu_s`` is the stretching modulus and ``chi`` the bending
rigidity. The first-order term ``gamma0 u1,1`` integrates to tip values (a pair of point forces)
and is dropped, as the dissertation's constant model drops it.
Its first variation gives the face conditions (S2) ``sigma12 = -C_s u1,11`` and
``sigma22 = -gamma0 u2,11 + chi u2,1111``. The tip conditions that the energy requires (S3) are
``u2 = 0`` and ``u2,1 = 0`` (the folded surface keeps its 180 degree fold: a change of the fold
angle is a concentrated curvature of infinite bending energy) and ``C_s u1,1 = 0`` (the two
faces' stretching forces would add to a point force on the bulk, of infinite energy).

With ``phi = u2,1`` (odd) and the face strain ``w = u1,1`` (even), the maps (3.32)-(3.34) give::

    gamma0 phi' - chi phi''' + zeta1 H[phi] + zeta2 H[sigma12] = -sigma                          (S4)
    w + (1/zeta1) H[sigma12] + (1+nu)(1-2nu)(gamma0 phi' - chi phi''') = -(1 - nu^2) sigma        (S5)

with ``sigma12 = -C_s w'``.

The discretisation is :mod:`quasistatic.methods.steigmann_series`, the solution
:class:`quasistatic.steigmann_solution.SteigmannOgdenSolution`.
"""

from __future__ import annotations

from dataclasses import dataclass

from .parameters import PlaneStrain, check_scaled


@dataclass(frozen=True)
class SurfaceParameters(PlaneStrain):
    """Scaled parameters of the Steigmann-Ogden faces (2.7).

    Attributes
    ----------
    nu, sigma : float
        Poisson's ratio; far-field tension / ``E``.
    gamma0 : float
        Residual surface tension / ``(E a)``.
    stretching : float
        ``C_s = lambda_s + 2 mu_s``, the surface stretching modulus / ``(E a)``.
    bending : float
        ``chi``, the bending rigidity / ``(E a^3)``.
    """

    nu: float
    sigma: float
    gamma0: float
    stretching: float
    bending: float

    @property
    def m1(self) -> float:
        """``(1 + nu)(1 - 2 nu) = 1 / (2 (lambda + mu))`` with ``E = 1``."""
        return (1.0 + self.nu) * (1.0 - 2.0 * self.nu)


def check_parameters(nu, sigma, gamma0, stretching, bending) -> SurfaceParameters:
    """Validate (:func:`quasistatic.models.parameters.check_scaled`); ``ValueError`` names the parameter."""
    nu, sigma, surface = check_scaled(nu, sigma, gamma0=gamma0, stretching=stretching, bending=bending)
    gamma0, stretching, bending = surface["gamma0"], surface["stretching"], surface["bending"]
    if gamma0 == 0.0 and bending == 0.0:
        raise ValueError("model 'steigmann-ogden' needs gamma0 > 0 or bending > 0 (with both 0 the "
                         "normal face condition is LEFM's: use model 'lefm')")
    return SurfaceParameters(nu, sigma, gamma0, stretching, bending)
