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
    part's pattern alone at unit factor, and the ``(parts, levels)`` factors of every load level."""
    solvers = [tips(dataclasses.replace(scene, face_load=pattern, load_parts=None)) for pattern, _ in scene.load_parts]
    return solvers, np.array([f for _, f in scene.load_parts], dtype=float)


class CombinedTips:
    """The parts of ``scene.load_parts``, each solved at unit load, combined per load level."""

    def __init__(self, scene):
        self.scene = scene
        #: each part's StaticTips, and (parts, levels) each part's factor at each load level
        self.parts, self.factors = unit_parts(scene, StaticTips)
        #: every part's point forces: each part's one-sided slopes there are summed (a force kinks the sum)
        kinks = tuple(sorted({b for p in self.parts for b in p.kink_positions}))
        for p in self.parts:
            p.kink_positions = kinks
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

    def amplitudes(self, states: list) -> np.ndarray:
        """``alpha_j`` of (L17): ``sqrt(g1_j)`` with the sign of an opening (``K > 0`` in LEFM, a
        falling opening ``phi(1) < 0`` at the tip with tension, a tip curvature ``phi'(1) > 0`` with
        bending, where ``phi(1) = 0``)."""
        model = self.scene.model
        sign = [math.copysign(1.0, ts.k1) if model == "lefm" else math.copysign(1.0, ts.kappa1)
                if model == "steigmann-ogden" else -math.copysign(1.0, ts.slope1) for ts, _ in states]
        return np.array([s * math.sqrt(max(ts.g1, 0.0)) for s, (ts, _) in zip(sign, states, strict=True)])

    def state(self, a: float, k: int) -> tuple[TipState, dict]:
        """The state at level ``k``'s factors in units of ``E`` (module docstring) and its profiles."""
        states = self.units(a)
        s = self.factors[:, k] / self.scene.E
        alpha = self.amplitudes(states)
        u = float(s @ alpha)
        lin = {f: float(sum(sj * getattr(ts, f) for sj, (ts, _) in zip(s, states, strict=True))) for f in LINEAR}
        err = {f: float(sum(abs(sj) * getattr(ts, f) for sj, (ts, _) in zip(s, states, strict=True))) for f in ERRORS}
        # d(u^2) = 2 |u| sum |s_j| d alpha_j, with d alpha_j = g_error_j / (2 |alpha_j|)
        g_err = abs(u) * sum(abs(sj) * ts.g_error / abs(al) for sj, al, (ts, _) in zip(s, alpha, states, strict=True)
                             if al != 0.0)
        prof = self._profiles(s, states, lin["slope1"])
        inner = np.abs(self.x) < 1.0
        u2 = np.where(inner & np.isfinite(prof["u2"]), prof["u2"], np.inf)
        i_min = int(np.argmin(u2))
        closed = self.scene.model == "lefm" and lin["k1"] < 0.0
        admissible = bool(u2[i_min] >= 0.0 and not closed)
        reason = "" if admissible else (
            f"faces interpenetrate: u2 = {u2[i_min]:.3e} < 0 at X1/a = {self.x[i_min]:+.4f}" if u2[i_min] < 0.0
            else f"faces close at the tips: K = {lin['k1']:.3e} E sqrt(a) < 0")
        lead = states[self.lead][0]
        # the bulk's flux into the tip: all of G for LEFM and constant tension ((6.4), (E3)); none for
        # Steigmann-Ogden faces without stretching, whose G = S flows in through the faces (S11)
        flux = 0.0 if self.scene.model == "steigmann-ogden" else u * u
        # the face-side tip stress: infinite for LEFM and constant tension, finite and linear with bending
        t1 = (float(sum(sj * t.t1 for sj, (t, _) in zip(s, states, strict=True))) if self.scene.model == "steigmann-ogden"
              else math.copysign(math.inf, u) if u else 0.0)
        ts = TipState(a=a, t1=t1, **lin, **err,
                      condition_number=max(t.condition_number for t, _ in states),
                      resolution=max(t.resolution for t, _ in states), method=lead.method,
                      admissible=admissible, reason=reason, near_singular=any(t.near_singular for t, _ in states),
                      g1=u * u, g_error=g_err, f1=flux, f_error=g_err if flux else 0.0, work1=math.nan,
                      min_opening1=float(u2[i_min]), min_opening_x=float(self.x[i_min]),
                      face_slope1=self._kink(s, states))
        return ts, prof

    @staticmethod
    def _kink(s: np.ndarray, states: list) -> float:
        """The faces' largest ``|u2,1|`` either side of the parts' point forces at the factors ``s``:
        each part's one-sided slopes there (``face_sides1``, at every part's forces) summed with the
        factors (docs/collinear_loads.md (Q28)); 0 without forces."""
        sides = [np.asarray(ts.face_sides1, dtype=float).reshape(-1, 2) for ts, _ in states]
        total = sum(sj * side for sj, side in zip(s, sides, strict=True))
        return float(np.abs(total).max(initial=0.0))

    @staticmethod
    def _profiles(s: np.ndarray, states: list, slope: float) -> dict:
        """``sum_j s_j profile_j`` over the parts with a factor.  Where a part is infinite (the
        constant model's tip curvature) the sum is infinite with the combined tip slope's sign, as
        one pattern's is; a part's NaN (LEFM's opening at a point force) stays NaN."""
        out = {}
        for key, first in states[0][1].items():
            total = np.zeros_like(first)
            infinite = np.zeros(first.shape, dtype=bool)
            for sj, (_, p) in zip(s, states, strict=True):
                if sj != 0.0:
                    with np.errstate(invalid="ignore"):
                        total = total + sj * p[key]
                    infinite |= np.isinf(p[key])
            total[infinite & np.isnan(total)] = math.copysign(math.inf, slope)
            out[key] = total
        return out

    def critical(self, a: float, k: int, resistance: float) -> float:
        """The lead part's factor at which ``G = resistance`` (per tip) with the other parts at level
        ``k``'s factors (L17): ``E (sqrt(R / (E a)) - u_held) / alpha_lead``; 0 where the held parts
        alone meet it, infinite where the lead part does not open the tips."""
        states = self.units(a)
        alpha = self.amplitudes(states)
        s = self.factors[:, k] / self.scene.E
        held = float(s @ alpha - s[self.lead] * alpha[self.lead])
        root = math.sqrt(resistance / (self.scene.E * a))
        if held >= root:
            return 0.0
        if alpha[self.lead] <= 0.0:
            return math.inf
        return float(self.scene.E * (root - held) / alpha[self.lead])
