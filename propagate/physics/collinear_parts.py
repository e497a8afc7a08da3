"""Several cracks under a load made of parts (``[[load.parts]]``; issues 26 and 27,
docs/collinear_loads.md (Q27)).

The static problem is linear in the face tractions, so every tip's amplitude under the parts at
factors ``F_j`` is the sum of each part's unit-load amplitude times ``F_j / E``.  Each part is
solved once per configuration at unit load (:class:`~propagate.physics.collinear_tips.CollinearTips`,
its own load fixed at the cracks' initial centres), whatever the level.  A tip's release rate is the
square of its amplitude: ``G = (1 - nu^2) K^2 / E`` for LEFM (6.4), ``G = gamma0 phi_tip^2`` for
constant tension (E3), so with ``alpha_j`` the signed square root of part ``j``'s unit ``g1`` at that
tip (positive where it opens the tip: ``K > 0``, or a tip slope falling toward the tip)::

    G_tip = E L u_tip^2,   u_tip = sum_j (F_j / E) alpha_j,tip                    (Q27)

per tip, exactly as (L17) for one crack, with ``L`` the run's length unit.  The lead part's
critical factor at a tip, the others held at the level's factors, is the root of
``u_tip = sqrt(R / (E L))`` on the opening branch, in closed form.  A tip whose combined amplitude
closes it (``u_tip <= 0``: ``K < 0`` or a slope that interpenetrates) releases nothing; the state
notes it as an interpenetration, as it notes faces whose summed opening is negative anywhere.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from .collinear_tips import CollinearTips
from .combined_tips import unit_parts

#: a summed opening below this fraction of the largest is an interpenetration (as one pattern's)
CLOSED = 1e-9
#: a tip's summed amplitude within this fraction of its parts' is zero (their rounding)
ROUNDING = 1e-12


class CombinedCollinearState:
    """The parts' unit states at one configuration, combined at one load level: the interface of
    :class:`~propagate.physics.collinear_tips.CollinearState` with ``load`` the lead part's factor
    and the other parts at the level's factors ``held`` (over ``E``, the lead's entry 0)."""

    def __init__(self, units: list, held: np.ndarray, lead: int, model: str, lead_factor: float, E: float):
        self.units, self.held, self.lead, self.model = units, held, lead, model
        first = units[0]
        self.cracks, self.gaps, self.length = first.cracks, first.gaps, first.length
        self.condition_number = max(u.condition_number for u in units)
        self.resolution = max(u.resolution for u in units)
        #: (parts, tips): each part's signed unit amplitude alpha_j at every tip (Q27)
        self.alpha = np.array([_signed_amplitudes(u, model) for u in units])
        s = self._factors(lead_factor, E)
        u = self._amplitudes(s)
        self.g1 = u * u
        # dG = 2 |u| sum_j |s_j| |d alpha_j|, d alpha_j = alpha_j rel_j / 2 (rel_j: part j's relative error of G)
        spread = np.abs(s[:, None] * self.alpha) * np.array([p.g_error for p in units])
        with np.errstate(divide="ignore", invalid="ignore"):
            self.g_error = np.where(u > 0.0, spread.sum(axis=0) / np.where(u > 0.0, u, 1.0), 0.0)
        self._level = s

    @functools.cached_property
    def raw_works(self) -> np.ndarray:
        """The parts' cross works of this configuration on each part's solve (:func:`cross_works`)."""
        sols = [u.solution for u in self.units]
        return cross_works(self.model, [s.rep for s in sols], [s.face_load for s in sols], len(self.cracks),
                           self.length)

    @property
    def works(self) -> np.ndarray:
        """``C (parts, parts)`` (Q30), symmetrised: ``C[j, k]`` part ``j``'s work conjugate on part ``k``'s
        opening per unit factor of each, scene units."""
        return 0.5 * (self.raw_works + self.raw_works.T)

    @property
    def works_asymmetry(self) -> np.ndarray:
        """``|C - C^T|`` of :attr:`raw_works`: Betti's theorem makes it 0, so it measures their error."""
        return np.abs(self.raw_works - self.raw_works.T)

    @functools.cached_property
    def notes(self) -> tuple:
        """The parts' notes but their interpenetrations, and the summed load's (:meth:`_closures`): judged
        only where asked (the loop asks at a step's state, not at its increment's end)."""
        return tuple([n for p in self.units for n in p.notes if "interpenetrate" not in n]
                     + self._closures(self._level @ self.alpha, self._level))

    def _amplitudes(self, s: np.ndarray) -> np.ndarray:
        """``u_T`` of (Q27) where it opens the tip, else 0: a closed tip (``u_T < 0``) releases nothing,
        and a sum within its rounding of zero (``|u_T| <= ROUNDING sum_j |s_j alpha_jT|``, the parts
        cancelling) is zero, so that no relative error is taken of a rounding."""
        u = s @ self.alpha
        return np.where(u > ROUNDING * np.abs(s[:, None] * self.alpha).sum(axis=0), u, 0.0)

    def _factors(self, load: float, E: float) -> np.ndarray:
        s = self.held.copy()
        s[self.lead] = load / E
        return s

    def is_unloaded(self, load: float) -> bool:
        """No part carries a factor at this level (the lead's factor ``load``)."""
        return load == 0.0 and not np.any(self.held)

    def release_rates(self, load: float, E: float) -> np.ndarray:
        """``G`` of every tip (crack by crack, left then right) with the lead part at ``load`` (Q27)."""
        u = self._amplitudes(self._factors(load, E))
        return u * u * E * self.length

    def critical_loads(self, resistance: float, E: float) -> np.ndarray:
        """Per tip the lead part's factor at which ``G = resistance``, the others held (Q27): ``0``
        where the held parts alone meet it, infinite where the lead part does not open the tip."""
        root = math.sqrt(resistance / (E * self.length))
        held = self.held @ self.alpha
        lead = self.alpha[self.lead]
        with np.errstate(divide="ignore", invalid="ignore"):
            factor = np.where(lead > 0.0, E * (root - held) / np.where(lead > 0.0, lead, 1.0), math.inf)
        return np.where(held >= root, 0.0, factor)

    def tip_strains(self, load: float, E: float) -> np.ndarray:
        """``|u2,1|`` at every tip: the parts' tip slopes summed with their factors."""
        slopes = np.array([np.nan_to_num([t.tip_slope for t in unit.solution.tips], nan=0.0) for unit in self.units])
        return np.abs(self._factors(load, E) @ slopes)

    def face_kinks(self, load: float, E: float) -> np.ndarray:
        """The larger ``|u2,1|`` of the faces' slopes on either side of every part's point forces: the
        parts' one-sided slopes there summed with their factors (each part evaluates them at all the
        parts' forces, :attr:`CombinedCollinearTips.kink_points`)."""
        limits = np.tensordot(self._factors(load, E), np.array([u.force_limits1 for u in self.units]), axes=1)
        return np.abs(limits).max(axis=1, initial=0.0)

    def strains(self, load: float, E: float) -> np.ndarray:
        """Each tip's ``|u2,1|``, then each point force's kink (as one pattern's ``strains``)."""
        return np.concatenate([self.tip_strains(load, E), self.face_kinks(load, E)])

    def opening(self, k: int, x: np.ndarray, load: float, E: float) -> np.ndarray:
        """``u2`` of crack ``k`` at ``x`` (scene units): the parts' openings summed with their factors
        (a part without a factor adds nothing, so a force of another part leaves no NaN)."""
        total = np.zeros(np.shape(x))
        for sj, unit in zip(self._factors(load, E), self.units, strict=True):
            if sj:
                total = total + unit.opening(k, x, sj * E, E)
        return total

    def volumes(self, load: float, E: float) -> np.ndarray:
        return sum(sj * unit.volume1 for sj, unit in zip(self._factors(load, E), self.units, strict=True))

    def _closures(self, u: np.ndarray, s: np.ndarray) -> list:
        """The interpenetrations of the summed load: a tip that closes, or a crack's summed opening
        below ``-CLOSED`` times the largest of the parts' openings on the profile points (the finite ones)."""
        scale = np.abs(s[:, None] * self.alpha).sum(axis=0)
        notes = [f"faces of crack {i // 2} interpenetrate at its {('left', 'right')[i % 2]} tip: the parts' "
                 f"summed amplitude {u[i]:.3e} closes it (G = 0 there)" for i in range(u.size)
                 if u[i] < -ROUNDING * scale[i]]
        if not np.any(s):
            return notes
        sol = self.units[0].solution
        for k in range(len(self.cracks)):
            x, _ = sol.profile(k)
            each = [sj * unit.solution.opening(k, x) for sj, unit in zip(s, self.units, strict=True) if sj]
            total = sum(each)
            finite = np.isfinite(total)
            x, total = x[finite], total[finite]
            # against the parts' own openings: where they cancel, the sum's sign is their rounding
            scale = max(max(float(np.abs(e[finite]).max()) for e in each), float(np.abs(total).max()), 1e-300)
            if total.min() < -CLOSED * scale:
                notes.append(f"faces of crack {k} interpenetrate under the parts' summed load: u2 = "
                             f"{total.min() * self.length:.3e} < 0 at x = {x[np.argmin(total)] * self.length:+.4f}")
        return notes


def cross_works(model: str, reps: list, loads: list, count: int, length: float) -> np.ndarray:
    """``C[j, k]``: the work conjugate of part ``j``'s load on part ``k``'s opening (``reps[k]``, solved
    under ``loads[k]``), per unit factor of each, summed over the ``count`` cracks, scene units
    (``L^2``, :func:`quasistatic.collinear_solution.cross_conjugate`); symmetric by Betti's theorem."""
    from quasistatic.collinear_solution import cross_conjugate
    n = len(reps)

    def entry(j: int, k: int) -> float:
        # LEFM's opening is log-infinite at part k's forces: a pressure of part j is not integrated
        # against it (96 Gauss points miss 1e-8) but Betti's C[k, j] taken, the forces on j's opening
        if model == "lefm" and loads[k] is not None and loads[k].forces and loads[j] is not None \
                and loads[j].pieces and not loads[j].forces:
            j, k = k, j
        return sum(cross_conjugate(reps[k], model, loads[k], loads[j], m) for m in range(count))
    return np.array([[entry(j, k) for k in range(n)] for j in range(n)]) * length * length


def _signed_amplitudes(state, model: str) -> np.ndarray:
    """``alpha_j`` of (Q27) at every tip: ``sqrt(g1)`` with the sign of an opening, ``K`` for LEFM,
    the tip slope ``phi`` at a left tip and ``-phi`` at a right one for constant tension."""
    tips = state.solution.tips
    if model == "lefm":
        sign = [math.copysign(1.0, t.stress_intensity) for t in tips]
    else:
        sign = [math.copysign(1.0, t.tip_slope if t.side == "left" else -t.tip_slope) for t in tips]
    return np.array(sign) * np.sqrt(np.maximum(state.g1, 0.0))


class CombinedCollinearTips:
    """The parts of ``scene.load_parts`` on several cracks: each part's configurations solved at unit
    load by its own :class:`~propagate.physics.collinear_tips.CollinearTips`, combined per level."""

    def __init__(self, scene):
        self.scene = scene
        #: each part's CollinearTips, and (parts, levels) each part's factor at each load level
        self.parts, self.factors = unit_parts(scene, CollinearTips)
        self.lead = scene.lead_part
        self.length = self.parts[0].length
        #: every part's point forces: each part's slopes there are summed (a force kinks the sum)
        self.kink_points = np.unique(np.concatenate([p.kink_points for p in self.parts]))
        for p in self.parts:
            p.kink_points = self.kink_points

    @property
    def solves(self) -> int:
        return sum(p.solves for p in self.parts)

    def state(self, cracks, level: int) -> CombinedCollinearState:
        """The combined state of the cracks ``[(left, right), ...]`` (scene units) at load ``level``."""
        sc = self.scene
        held = self.factors[:, level] / sc.E
        held[self.lead] = 0.0
        return CombinedCollinearState([p.state(cracks) for p in self.parts], held, self.lead, sc.model,
                                      float(sc.loads[level]), sc.E)

    def state_at(self, cracks, factors: np.ndarray) -> CombinedCollinearState:
        """The combined state of the cracks at the parts' ``factors`` (one per part, scene units: a
        dynamic run's at one instant), its ``load`` the lead part's factor."""
        sc = self.scene
        held = np.asarray(factors, dtype=float) / sc.E
        held[self.lead] = 0.0
        return CombinedCollinearState([p.state(cracks) for p in self.parts], held, self.lead, sc.model,
                                      float(factors[self.lead]), sc.E)

    def signed_rates(self, cracks, resolution: int) -> tuple:
        """Each part's :meth:`~propagate.physics.collinear_tips.CollinearTips.signed_rates` at one
        fixed ``resolution``, stacked: ``(alpha (parts, tips), slopes (parts, tips), limits (parts,
        points, 2), works (parts, parts))``, what the equations of motion sum with the factors (Q27),
        and the parts' cross works (Q30) on the same solves."""
        each = [p.signed_rates(cracks, resolution) for p in self.parts]
        stacked = tuple(np.array([e[i] for e in each]) for i in range(3))
        return (*stacked, self.works([e[3] for e in each], len(cracks)))

    def works(self, reps: list, count: int) -> np.ndarray:
        """:func:`cross_works` of the parts' representations ``reps``, symmetrised (Q30)."""
        c = cross_works(self.scene.model, reps, [p.face_load for p in self.parts], count, self.length)
        return 0.5 * (c + c.T)
