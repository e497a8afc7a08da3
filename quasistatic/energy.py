"""Energy of the static crack: tip energy flux, compliance energy release rate, global balance.

Derivations in ``docs/energy.md``; everything here is scaled (2.7), ``E = 1``:
energies per unit thickness in ``E a^2``, rates per unit extension of one tip in ``E a``.

The identities themselves live with their models: Irwin's (6.4) in
:mod:`quasistatic.models.lefm`, (E3) in :mod:`quasistatic.models.constant`, (E8) in
:mod:`quasistatic.models.curvature` and the compliance rate (E1) in
:mod:`quasistatic.models.compliance`; this module holds the independent check of them.

Tip energy flux ``F`` (per tip): the energy that flows into the tip through a vanishing
contour, ``F = lim J_Gamma`` (bulk) plus the configurational flux of the face
surfaces at the tip.

* LEFM: Irwin, ``F = (1 - nu^2) K^2`` with ``K = sigma sqrt(pi)`` (6.2)-(6.4).
* constant tension (3.41): the bulk fields are only log-singular, so the bulk part
  vanishes; the faces are strings of tension ``gamma0`` meeting the tip at the angle
  ``phi(1)``, whose configurational flux is ``gamma0 phi(1)^2 / 2`` per face:
  ``F = gamma0 phi(1)^2``.
* curvature-dependent tension (3.61): near the tip the faces carry the shear traction
  ``sigma12 = tau r^(-1/2)``, ``tau = s gamma1 b0``, and the opening is smooth
  (``u2 ~ (1-x)^2``).  The Williams-type field with these data (``docs/energy.md``,
  (E4)-(E7)) gives, on a vanishing circle,
  ``F = -pi (1 + nu)(3 - 4 nu) tau^2 / (2 (1 - nu))``  (E8): negative, and
  ``-(3 - 4 nu)/(1 - 2 nu)^2`` times Irwin's value ``(1 - nu^2) K^2`` of the same ``K``.

Energy release rate by compliance (per tip, at fixed far-field load): the
work-conjugate of ``sigma`` is the crack's volume change ``Delta V`` (both faces),
and ``G = (sigma / 4) d Delta V / da``.  With ``Delta V = a^2 V*(gamma0/(E a), gamma1/(E a^2))``,
``G* = (sigma / 4) (2 V* + dV*/dt)`` where ``t`` runs along ``(gamma0 e^-t, gamma1 e^-2t)``
(:func:`~quasistatic.models.compliance.compliance_release_rate`); ``dV*/dt`` comes from the exact tangent of the
discrete system.  Only for a model with a stored energy (reciprocal,
:func:`quasistatic.reciprocity.reciprocity`) is ``G`` the released energy; for
constant tension ``G = gamma0 phi(1)^2 = F`` exactly (docs/energy.md, (E3)).

:func:`energy_balance` evaluates the energy balance of the bulk alone, loaded by the
far field and by the face tractions, from the solution's fields at neighbouring
crack lengths: an independent second method for ``F`` (it uses no near-tip analysis).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from .fields import face_displacement


# ------------------------------------------------------------------ global balance
@lru_cache(maxsize=4)
def _theta_rule(n: int) -> tuple[np.ndarray, np.ndarray]:
    """``x = cos theta`` and weights: ``int_{-1}^{1} f dx = sum w f(x)`` by ``n``-point Gauss-Legendre in theta."""
    gx, gw = np.polynomial.legendre.leggauss(n)
    theta = 0.5 * np.pi * (gx + 1.0)
    return np.cos(theta), 0.5 * np.pi * gw * np.sin(theta)


#: points of the balance's face quadrature, and of the coarser one whose difference estimates its error
RULES = (240, 120)


def _face_fields(sol, x) -> dict:
    p = sol.params
    s12, s22 = sol.face_traction(x)
    return {"u1": face_displacement(sol.model, p, sol.sign, sol.representation, x),
            "u2": sol.opening(x), "s12": s12, "s22": s22, "phi": sol.slope(x), "e11": sol.face_strain(x)}


def _balance_terms(sol, path: dict, h: float, rule) -> tuple[np.ndarray, float]:
    """``(sigma dDeltaV/da, dU_w/da, P) / 2`` of (E9)-(E11) on one quadrature rule, and the error
    of their Richardson derivatives (``h, 2h`` against ``2h, 4h``: difference / 15)."""
    x, w = rule
    nu, sig = sol.params.nu, sol.params.sigma

    def state(s):
        f = _face_fields(s, x)
        w1 = f["u1"] + nu * (1.0 + nu) * sig * x           # u1 minus the uncracked field's
        work = [2.0 * np.dot(w, f["u2"]), np.dot(w, -f["s12"] * w1 + (sig - f["s22"]) * f["u2"])]
        return np.concatenate([work, f["u1"], f["u2"]]), f

    base, f = state(sol)
    values = {t: state(s)[0] for t, s in path.items()}
    central = [(values[k * h] - values[-k * h]) / (2.0 * k * h) for k in (1, 2, 4)]
    n = x.size

    def terms(d):
        dvol, du_w = 2.0 * base[:2] + d[:2]               # d(a^2 X*)/da at a = 1
        du1 = f["u1"] - x * f["e11"] + d[2:2 + n]        # d/da at fixed X of a u*(X/a)
        du2 = f["u2"] - x * f["phi"] + d[2 + n:]
        power = 2.0 * np.dot(w, -f["s12"] * du1 - f["s22"] * du2)
        return np.array([sig * dvol / 2.0, du_w / 2.0, power / 2.0])

    fine = terms((4.0 * central[0] - central[1]) / 3.0)
    coarse = terms((4.0 * central[1] - central[2]) / 3.0)
    return fine, abs(_flux(fine) - _flux(coarse)) / 15.0


def _flux(t: np.ndarray) -> float:
    return float(t[0] - t[1] + t[2])


def energy_balance(sol, step: float = 2.5e-4) -> dict:
    """The energy balance of the bulk at fixed far-field load, (E9)-(E11) of ``docs/energy.md``.

    The bulk alone is a linear elastic body loaded by the far field and by the face
    tractions ``t`` of its surfaces.  As the crack grows (``d/da`` at fixed reference
    point, fixed load and fixed dimensional surface parameters)::

        2 F = sigma dDeltaV/da - dU_w/da + P,    P = int_faces t . du/da,

    ``U_w = int_faces t_w . w / 2`` the energy of the field minus the uncracked one.
    The ``a``-derivatives are taken by re-solving (:meth:`quasistatic.Solution.resolve`, same
    method and resolution) at ``t = +-step, +-2 step, +-4 step`` along the growth path and
    Richardson-extrapolated central differences; the face integrals by 240-point
    Gauss-Legendre in ``theta``.  This uses only the solutions' face fields, no near-tip
    analysis.

    Returns
    -------
    dict
        ``tip_flux`` (``F`` per tip), ``volume_term`` (``sigma dDeltaV/da / 2``, which is ``2 G``),
        ``perturbation_energy_rate`` (``dU_w/da / 2``), ``face_power`` (``P / 2``), all per tip in
        ``E a``, and ``error_estimate``: the Richardson error plus the change of ``F`` with a
        120-point rule and with half the resolution (the face fields, ``u1`` through the series
        of ``H[phi'']``, converge more slowly than the tip quantities).
    """
    if sol.model == "lefm":
        raise ValueError("energy_balance needs face tractions; for LEFM F = G = (1-nu^2) K^2 exactly")
    p, h = sol.params, float(step)

    def path(base):
        def at(t):
            extra = {"gamma1": p.gamma1 * math.exp(-2.0 * t)} if base.model == "curvature" else {}
            return base.resolve(gamma0=p.gamma0 * math.exp(-t), **extra)
        return {s * k * h: at(s * k * h) for k in (1, 2, 4) for s in (1, -1)}

    here = path(sol)
    terms, richardson = _balance_terms(sol, here, h, _theta_rule(RULES[0]))
    coarse_rule, _ = _balance_terms(sol, here, h, _theta_rule(RULES[1]))
    half = sol.resolve(max(sol.resolution // 2, 4))
    coarse_res, _ = _balance_terms(half, path(half), h, _theta_rule(RULES[0]))
    flux = _flux(terms)
    err = richardson + abs(flux - _flux(coarse_rule)) + abs(flux - _flux(coarse_res))
    return {"tip_flux": flux, "volume_term": float(terms[0]), "perturbation_energy_rate": float(terms[1]),
            "face_power": float(terms[2]), "error_estimate": float(err)}
