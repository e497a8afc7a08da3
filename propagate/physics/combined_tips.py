"""Tip states of a load made of parts (``[[load.parts]]``, issue 26; docs/loads.md (L17)).

The static problem is linear in the face tractions, so the state under the parts at factors
``F_j`` is the sum of each part's unit-load state times ``F_j / E``: one
:class:`~propagate.physics.tipstates.StaticTips` per part, each solved once per half-length
whatever the level.  The release rate is not linear but the square of a linear amplitude: for
LEFM ``G = (1 - nu^2) K^2 / E``, for constant tension ``G = gamma0 phi(1)^2`` (E3) and for the
Steigmann-Ogden faces without stretching ``G = chi phi'(1)^2`` ((S11) with ``tau0 = 0``;
docs/loads_steigmann.md (O5)), so with ``alpha_j`` the signed square root of part ``j``'s unit
``g1`` (positive where it opens)::

    G = E a u^2,   u = sum_j (F_j / E) alpha_j                                          (L17)

and the lead part's critical factor with the others held at the level's factors is the root of
``u = sqrt(R / (E a))`` on the opening branch, in closed form.

:meth:`CombinedTips.state` returns the :class:`~propagate.physics.criteria.TipState` at the level's
factors *in units of E*: every field is ``sum_j (F_j / E) X_j``, so the criterion evaluated at
``sigma = E`` gives the level's numbers (each of its quantities is homogeneous in the load).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .criteria import TipState
from .tipstates import StaticTips

#: fields summed with the factors, and the error fields summed with their magnitudes
LINEAR = ("kappa1", "strain1", "slope1", "k1", "volume1")
ERRORS = ("kappa_error", "strain_error", "volume_error")


def unit_parts(scene, tips) -> tuple[list, np.ndarray]:
    """``(solvers, factors)`` of ``scene.load_parts``: ``tips(part scene)`` per part, its scene the
    part's pattern alone at unit factor, and the ``(parts, levels)`` factors of every load level (a
    dynamic run's: each part's factor history in time, a list)."""
    solvers = [tips(dataclasses.replace(scene, face_load=pattern, load_parts=None)) for pattern, _ in scene.load_parts]
    factors = [f for _, f in scene.load_parts]
    return solvers, factors if scene.dynamics is not None else np.array(factors, dtype=float)


def amplitudes(model: str, states: list[TipState]) -> np.ndarray:
    """``alpha_j`` of (L17): ``sqrt(g1_j)`` with the sign of an opening (``K > 0`` in LEFM, a
    falling opening ``phi(1) < 0`` at the tip with tension, a tip curvature ``phi'(1) > 0`` with
    bending, where ``phi(1) = 0``)."""
    sign = [math.copysign(1.0, ts.k1) if model == "lefm" else math.copysign(1.0, ts.kappa1)
            if model == "steigmann-ogden" else -math.copysign(1.0, ts.slope1) for ts in states]
    return np.array([s * math.sqrt(max(ts.g1, 0.0)) for s, ts in zip(sign, states, strict=True)])


def combined_tip(model: str, states: list[TipState], s: np.ndarray, lead: int = 0) -> TipState:
    """The tip state of the parts' unit states ``states`` at the factors ``s = F / E``, in units of
    ``E`` (module docstring): the linear fields summed, ``g1 = u^2`` (L17), the kink of the summed
    one-sided slopes.  Admissibility here is the tips' alone (LEFM's ``K >= 0``); the faces' is
    judged on the summed opening (:func:`admissible_faces`)."""
    alpha = amplitudes(model, states)
    u = float(s @ alpha)
    lin = {f: float(sum(sj * getattr(ts, f) for sj, ts in zip(s, states, strict=True))) for f in LINEAR}
    err = {f: float(sum(abs(sj) * getattr(ts, f) for sj, ts in zip(s, states, strict=True))) for f in ERRORS}
    # d(u^2) = 2 |u| sum |s_j| d alpha_j, with d alpha_j = g_error_j / (2 |alpha_j|)
    g_err = abs(u) * sum(abs(sj) * ts.g_error / abs(al) for sj, al, ts in zip(s, alpha, states, strict=True)
                         if al != 0.0)
    # the bulk's flux into the tip: all of G for LEFM and constant tension ((6.4), (E3)); none for
    # Steigmann-Ogden faces without stretching, whose G = S flows in through the faces (S11)
    flux = 0.0 if model == "steigmann-ogden" else u * u
    # the face-side tip stress: infinite for LEFM and constant tension, finite and linear with bending
    t1 = (float(sum(sj * t.t1 for sj, t in zip(s, states, strict=True))) if model == "steigmann-ogden"
          else math.copysign(math.inf, u) if u else 0.0)
    sides = _sides(s, states)
    closed = model == "lefm" and lin["k1"] < 0.0
    return TipState(a=states[0].a, t1=t1, **lin, **err,
                    condition_number=max(t.condition_number for t in states),
                    resolution=max(t.resolution for t in states), method=states[lead].method,
                    admissible=not closed, reason=f"faces close at the tips: K = {lin['k1']:.3e} E sqrt(a) < 0"
                    if closed else "", near_singular=any(t.near_singular for t in states),
                    g1=u * u, g_error=g_err, f1=flux, f_error=g_err if flux else 0.0, work1=math.nan,
                    face_slope1=float(np.abs(sides).max(initial=0.0)), face_sides1=tuple(map(tuple, sides)))


def _sides(s: np.ndarray, states: list[TipState]) -> np.ndarray:
    """The faces' one-sided ``u2,1`` either side of the parts' point forces at the factors ``s``:
    each part's one-sided slopes there (``face_sides1``, at every part's forces) summed with the
    factors, as ``(forces, 2)`` (the kink of the sum is the sum of the one-sided slopes,
    docs/collinear_loads.md (Q28))."""
    return sum(sj * np.asarray(ts.face_sides1, dtype=float).reshape(-1, 2) for sj, ts in zip(s, states, strict=True))


def combined_profiles(s: np.ndarray, profiles: list[dict], slope: float) -> dict:
    """``sum_j s_j profile_j`` over the parts with a factor.  Where a part is infinite (the
    constant model's tip curvature) the sum is infinite with the combined tip slope's sign, as
    one pattern's is; a part's NaN (LEFM's opening at a point force) stays NaN."""
    out = {}
    for key, first in profiles[0].items():
        total = np.zeros_like(first)
        infinite = np.zeros(first.shape, dtype=bool)
        for sj, p in zip(s, profiles, strict=True):
            if sj != 0.0:
                with np.errstate(invalid="ignore"):
                    total = total + sj * p[key]
                infinite |= np.isinf(p[key])
        total[infinite & np.isnan(total)] = math.copysign(math.inf, slope)
        out[key] = total
    return out


def admissible_faces(ts: TipState, x: np.ndarray, prof: dict) -> TipState:
    """``ts`` with the faces' admissibility judged on the summed opening ``prof["u2"]`` at the
    reference points ``x`` (units of ``a``): the smallest opening on the crack, and why it fails."""
    inner = np.abs(x) < 1.0
    u2 = np.where(inner & np.isfinite(prof["u2"]), prof["u2"], np.inf)
    i_min = int(np.argmin(u2))
    admissible = bool(u2[i_min] >= 0.0 and ts.admissible)
    reason = (f"faces interpenetrate: u2 = {u2[i_min]:.3e} < 0 at X1/a = {x[i_min]:+.4f}" if u2[i_min] < 0.0
              else ts.reason)
    return dataclasses.replace(ts, admissible=admissible, reason=reason, min_opening1=float(u2[i_min]),
                               min_opening_x=float(x[i_min]))


def parts_intensity_ratio(ts: TipState, lead_factor: float, E: float) -> float:
    """``K / (F sqrt(pi a))`` of a state of parts in units of ``E`` (:func:`combined_tip`), against the
    lead part's factor ``F`` (NaN where it is 0)."""
    return float(E * ts.k1 / (lead_factor * math.sqrt(math.pi))) if lead_factor else math.nan


def critical_factor(alpha: np.ndarray, s: np.ndarray, lead: int, E: float, a: float, resistance: float) -> float:
    """The lead part's factor at which ``G = resistance`` (per tip) with the other parts at the
    factors ``s = F / E`` (L17): ``E (sqrt(R / (E a)) - u_held) / alpha_lead``; 0 where the held parts
    alone meet it, infinite where the lead part does not open the tips."""
    held = float(s @ alpha - s[lead] * alpha[lead])
    root = math.sqrt(resistance / (E * a))
    if held >= root:
        return 0.0
    if alpha[lead] <= 0.0:
        return math.inf
    return float(E * (root - held) / alpha[lead])


class CombinedTips:
    """The parts of ``scene.load_parts``, each solved at unit load, combined per load level."""

    def __init__(self, scene):
        self.scene = scene
        #: each part's StaticTips, and (parts, levels) each part's factor at each load level
        self.parts, self.factors = unit_parts(scene, StaticTips)
        share_kinks(self.parts)
        self.lead = scene.lead_part
        self.x = self.parts[0].x
        self._units: dict[float, list] = {}

    @property
    def solves(self) -> int:
        return sum(p.solves for p in self.parts)

    def units(self, a: float) -> list:
        """Each part's unit-load ``(TipState, profiles)`` at ``a`` (the last few lengths kept)."""
        if a not in self._units:
            if len(self._units) >= 4:
                self._units.pop(next(iter(self._units)))
            self._units[a] = [p.state(a) for p in self.parts]
        return self._units[a]

    def state(self, a: float, k: int) -> tuple[TipState, dict]:
        """The state at level ``k``'s factors in units of ``E`` (module docstring) and its profiles."""
        states = self.units(a)
        s = self.factors[:, k] / self.scene.E
        ts = combined_tip(self.scene.model, [t for t, _ in states], s, self.lead)
        prof = combined_profiles(s, [p for _, p in states], ts.slope1)
        return admissible_faces(ts, self.x, prof), prof

    def critical(self, a: float, k: int, resistance: float) -> float:
        """:func:`critical_factor` at ``a`` with the other parts at level ``k``'s factors."""
        states = [t for t, _ in self.units(a)]
        return critical_factor(amplitudes(self.scene.model, states), self.factors[:, k] / self.scene.E,
                               self.lead, self.scene.E, a, resistance)


def share_kinks(parts: list[StaticTips]) -> None:
    """Every part's point forces on each part: each part's one-sided slopes there are summed (a
    force kinks the sum)."""
    kinks = tuple(sorted({b for p in parts for b in p.kink_positions}))
    for p in parts:
        p.kink_positions = kinks
