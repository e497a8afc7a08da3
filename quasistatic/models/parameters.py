"""Scaled parameters of the static crack problem and their validation.

All quantities are scaled as in (2.7): lengths by the crack half-length ``a``,
stresses and moduli by Young's modulus ``E``, so the reference crack is the
slit ``-1 <= X1 <= 1`` and ``E = 1``.  The elastic constants that appear in the
integro-differential equations are (3.40), (3.61)

    zeta1 = E / (2 (1 - nu^2)),        zeta2 = (1 - 2 nu) / (2 (1 - nu)).

Plane strain throughout.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

MODELS = ("lefm", "constant", "curvature")
FORMULATIONS = ("consistent", "printed")


#: the largest magnitude of a scaled parameter (sigma/E, gamma0/(E a), gamma1/(E a^2)): the
#: problem is linear in sigma and its energies quadratic, so 1e100 keeps every derived number
#: (G ~ sigma^2, volumes, fluxes) far from overflow; the smallest nonzero one, likewise
SCALED_MAX = 1e100
SCALED_MIN = 1e-100


def check_finite(name: str, value: float, *, nonnegative: bool = False) -> float:
    """Return ``value`` as float, or raise ``ValueError`` naming ``name``."""
    try:
        v = float(value)
    except OverflowError:
        raise ValueError(f"{name} is too large to be a float, got an integer of "
                         f"{len(str(abs(int(value))))} digits") from None
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a real number, got {value!r}") from None
    if not math.isfinite(v):
        raise ValueError(f"{name} must be finite, got {value!r}")
    if nonnegative and v < 0:
        raise ValueError(f"{name} must be >= 0, got {value!r}")
    return v


def check_choice(name: str, value: str, allowed: tuple[str, ...]) -> str:
    """Return ``value`` if it is one of ``allowed``, else raise ``ValueError``."""
    if value not in allowed:
        raise ValueError(f"{name} must be one of {', '.join(allowed)}; got {value!r}")
    return value


class PlaneStrain:
    """The elastic constants of the integro-differential equations from ``nu`` (``E = 1``)."""

    nu: float

    @property
    def zeta1(self) -> float:
        """``E / (2 (1 - nu^2))`` with ``E = 1`` (3.40)."""
        return 1.0 / (2.0 * (1.0 - self.nu**2))

    @property
    def zeta2(self) -> float:
        """``(1 - 2 nu) / (2 (1 - nu))`` (3.61)."""
        return (1.0 - 2.0 * self.nu) / (2.0 * (1.0 - self.nu))


@dataclass(frozen=True)
class Parameters(PlaneStrain):
    """Scaled parameters of one static problem.

    Attributes
    ----------
    nu : float
        Poisson's ratio, ``-1 < nu < 0.5``.
    sigma : float
        Far-field tension in units of ``E`` (3.17).
    gamma0 : float
        Constant part of the surface tension, in units of ``E a`` (3.59);
        the constant tension of (3.41) for the ``constant`` model.
    gamma1 : float
        Curvature coefficient of the surface tension, in units of ``E a^2`` (3.59).
    """

    nu: float
    sigma: float
    gamma0: float = 0.0
    gamma1: float = 0.0

    def as_dict(self) -> dict[str, float]:
        return {"nu": self.nu, "sigma": self.sigma, "gamma0": self.gamma0, "gamma1": self.gamma1}


def check_scaled(nu, sigma, **surface) -> tuple[float, float, dict]:
    """``nu`` in ``(-1, 0.5)``, a finite ``sigma`` and non-negative surface parameters, each 0 or
    of magnitude in ``[SCALED_MIN, SCALED_MAX]``: the checks every model shares."""
    nu = check_finite("nu", nu)
    if not -1.0 < nu < 0.5:
        raise ValueError(f"nu must satisfy -1 < nu < 0.5 (plane strain), got {nu!r}")
    sigma = check_finite("sigma", sigma)
    out = {k: check_finite(k, v, nonnegative=True) for k, v in surface.items()}
    for name, v in (("sigma", sigma), *out.items()):
        if v != 0.0 and not SCALED_MIN <= abs(v) <= SCALED_MAX:
            raise ValueError(f"{name} (scaled) must be 0 or of magnitude in [{SCALED_MIN:g}, {SCALED_MAX:g}], "
                             f"got {v!r} (README, Limits: the scaled problem cannot represent it)")
    return nu, sigma, out


def validate(model: str, nu, sigma, gamma0, gamma1) -> Parameters:
    """Check the parameters of ``model`` and return them as :class:`Parameters`.

    Raises
    ------
    ValueError
        Naming the offending parameter and what is allowed.
    """
    check_choice("model", model, MODELS)
    nu, sigma, surface = check_scaled(nu, sigma, gamma0=gamma0, gamma1=gamma1)
    gamma0, gamma1 = surface["gamma0"], surface["gamma1"]
    if model == "lefm" and (gamma0 != 0.0 or gamma1 != 0.0):
        raise ValueError("model 'lefm' has no surface properties: gamma0 and gamma1 must be 0")
    if model == "constant":
        if gamma1 != 0.0:
            raise ValueError("gamma1 is not a parameter of model 'constant' (use model 'curvature')")
        if gamma0 <= 0.0:
            raise ValueError("model 'constant' needs gamma0 > 0 (gamma0 = 0 is model 'lefm')")
    if model == "curvature" and gamma1 <= 0.0:
        raise ValueError("model 'curvature' needs gamma1 > 0 (gamma1 = 0 is model 'constant')")
    return Parameters(nu=nu, sigma=sigma, gamma0=gamma0, gamma1=gamma1)


def shear_sign(formulation: str) -> float:
    """Sign ``s`` of the linearised shear face condition ``sigma12 = s gamma1 u2,111``.

    ``printed`` is (3.60) as printed (``s = +1``), which (3.61), Theorem 2 and
    Table 3.2 use.  ``consistent`` is what (3.14) linearises to (``s = -1``):
    the surface divergence of ``gamma~ P`` is ``(gamma~', gamma~ h'')`` to first
    order, so ``sigma12 = -gamma~' = -gamma1 u2,111``.
    """
    check_choice("formulation", formulation, FORMULATIONS)
    return 1.0 if formulation == "printed" else -1.0


def layer_width(zeta1: float, zeta2: float, gamma0: float, gamma1: float) -> float:
    """The curvature model's tip-layer width, consistent sign: ``delta = 1 / max|k|`` over the roots
    of ``zeta2 gamma1 k^2 + gamma0 k + zeta1`` (the symbol of (3.61) with ``s = -1`` over ``i sgn k``,
    :mod:`quasistatic.methods.hpcurvature`), capped at 1; about ``zeta2 gamma1 / gamma0`` as ``gamma1 -> 0``."""
    e = zeta2 * gamma1
    disc = gamma0 * gamma0 - 4.0 * e * zeta1
    big = (gamma0 + math.sqrt(disc)) / (2.0 * e) if disc >= 0.0 else math.sqrt(zeta1 / e)
    return min(1.0, 1.0 / big)
