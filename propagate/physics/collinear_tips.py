"""The static states of several cracks on one line along a growth path (issue 27, docs/collinear.md).

A configuration is the list of the cracks' tips ``(left, right)`` in the scene's length unit.  Each
is solved once at unit load (``sigma / E = 1``, or a face load's factor ``F / E = 1``: the problem is
linear in the load; a face load stays where the cracks' initial centres put it) by
:func:`quasistatic.collinear.solve_collinear`, lengths scaled by one reference length ``L`` (the
largest initial half-length, fixed for the run), so that ``gamma0* = gamma0 / (E L)``.  At load
``sigma`` a tip's release rate is ``G = (sigma/E)^2 g1 E L`` with ``g1`` its scaled unit-load ``G``,
and the opening ``u2 = (sigma/E) L u2*(x/L)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class CollinearState:
    """Unit-load tip quantities of one configuration: per crack (left to right) the two tips'
    scaled ``G`` (``g1``) and relative error estimates, and the solution itself (for profiles and
    volumes); the solve's condition number, resolution and notes."""

    cracks: tuple
    g1: np.ndarray
    g_error: np.ndarray
    volume1: np.ndarray
    #: per crack the load factor's work conjugate per unit factor over ``E`` (``W = F^2/E conjugate1``):
    #: the volume under the far field, ``int p [u2] + sum P [u2](x_f)`` under a face load (Q22)
    conjugate1: np.ndarray
    gaps: np.ndarray
    condition_number: float
    resolution: int
    notes: tuple
    solution: object
    length: float
    #: (points, 2): ``u2,1`` just left and right of each point force of the run's load (scene units
    #: :attr:`CollinearTips.kink_points`) at unit load, 0 where no face holds it; constant tension only
    #: (its faces kink there by ``F / (2 gamma0)``, docs/loads_constant.md (C1)); empty otherwise
    force_limits1: np.ndarray

    def is_unloaded(self, load: float) -> bool:
        """The load factor is 0 (nothing opens, nothing to judge)."""
        return load == 0.0

    def release_rates(self, load: float, E: float) -> np.ndarray:
        """``G`` of every tip (crack by crack, left then right) at far-field ``load``."""
        s = load / E
        return s * s * self.g1 * E * self.length

    def tip_strains(self, load: float, E: float) -> np.ndarray:
        """``|u2,1|`` at every tip at ``load``: finite with surface tension, 0 in LEFM (whose tip strain
        is infinite and not a number the small-strain check can take, as for one crack)."""
        slopes = np.array([t.tip_slope for t in self.solution.tips])
        return abs(load / E) * np.abs(np.nan_to_num(slopes, nan=0.0))

    def face_kinks(self, load: float, E: float) -> np.ndarray:
        """The larger ``|u2,1|`` of the two faces' slopes at each point force at ``load`` (the faces'
        kink there, (C1)); empty without point forces or surface tension."""
        return abs(load / E) * np.abs(self.force_limits1).max(axis=1, initial=0.0)

    def strains(self, load: float, E: float) -> np.ndarray:
        """What ``stop.large_strain`` judges: :meth:`tip_strains` of every tip, then :meth:`face_kinks`
        of every point force (named by :func:`propagate.drivers.collinear_rows.strain_message`)."""
        return np.concatenate([self.tip_strains(load, E), self.face_kinks(load, E)])

    def critical_loads(self, resistance: float, E: float) -> np.ndarray:
        """The load at which each tip's ``G`` reaches ``resistance`` (0 for no resistance)."""
        with np.errstate(divide="ignore"):
            return np.where(self.g1 > 0.0, E * np.sqrt(resistance / (self.g1 * E * self.length)), math.inf)

    def opening(self, k: int, x: np.ndarray, load: float, E: float) -> np.ndarray:
        """``u2`` of crack ``k`` at the points ``x`` (scene units) under ``load``."""
        return (load / E) * self.length * self.solution.opening(k, np.asarray(x) / self.length)

    def volumes(self, load: float, E: float) -> np.ndarray:
        return (load / E) * self.volume1


def cracks_of(tip_active) -> tuple:
    """The cracks as pairs of tip slots ``(left, right)`` from a row's ``tip_active`` flags: the active
    slots, left to right, pair up (a merged crack keeps its left crack's left tip and its right
    crack's right tip)."""
    cracks, left = [], None
    for slot, active in enumerate(tip_active):
        if not active:
            continue
        if slot % 2 == 0:
            left = slot
        else:
            cracks.append((left, slot))
    return tuple(cracks)


def ligaments(cracks, pos, period: float | None) -> list[tuple[int, int, float]]:
    """``(i, j, ligament)`` of each pair of facing tips: crack ``i``'s right tip and crack ``j``'s left
    tip, with ``cracks`` pairs of tip slots and ``pos`` the slots' positions; for a row also the last
    crack against the first one's image (``j <= i``: the ligament across the period)."""
    out = [(i, i + 1, float(pos[cracks[i + 1][0]] - pos[cracks[i][1]])) for i in range(len(cracks) - 1)]
    if period is not None:
        out.append((len(cracks) - 1, 0, float(pos[cracks[0][0]] + period - pos[cracks[-1][1]])))
    return out


#: configurations whose states :class:`CollinearTips` keeps (a step, its increment, the next ones)
KEPT = 8


class CollinearTips:
    """Solves configurations of ``scene``'s cracks (its model, ``numerics.tol`` or ``terms``); the
    last :data:`KEPT` states are kept, so that a loop asking again for a configuration (the next
    step's, an interval's end and the row written there) solves it once."""

    def __init__(self, scene):
        self.scene = scene
        lay = scene.layout
        from quasistatic.models.line_loads import from_pattern
        self.length = float(max(lay.a0s))
        pattern = scene.face_load
        #: a face load in body coordinates per unit factor over ``E`` (docs/collinear_loads.md), fixed at the
        #: cracks' initial centres; None for the far field
        self.face_load = (None if pattern is None or pattern.kind == "remote"
                          else from_pattern(pattern, lay.centres, self.length))
        #: the point forces whose kinks stop.large_strain judges (scene units): the run's own; the parts
        #: of a combined load (CombinedCollinearTips) set every part's forces here
        self.kink_points = (np.array([x * self.length for x, _ in self.face_load.forces])
                            if self.face_load is not None and scene.model == "constant" else np.zeros(0))
        self.solves = 0
        self._kept: dict = {}

    def state(self, cracks, level: int | None = None) -> CollinearState:
        """The unit-load state of the cracks ``[(left, right), ...]`` (scene units, left to right);
        one pattern's unit state serves every load ``level`` (it only scales)."""
        key = tuple((float(lo), float(hi)) for lo, hi in cracks)
        if key not in self._kept:
            if len(self._kept) >= KEPT:
                self._kept.pop(next(iter(self._kept)))
            self._kept[key] = self._solve(key)
        return self._kept[key]

    def _solve(self, cracks) -> CollinearState:
        from quasistatic.collinear import solve_collinear
        sc, L = self.scene, self.length
        period = None if sc.layout.period is None else sc.layout.period / L
        centres = [0.5 * (lo + hi) / L for lo, hi in cracks]
        halves = [0.5 * (hi - lo) / L for lo, hi in cracks]
        sol = solve_collinear(sc.model, centres=centres, half_lengths=halves, period=period, nu=sc.nu,
                              sigma=1.0 if self.face_load is None else 0.0, load=self.face_load,
                              gamma0=sc.gamma0 / (sc.E * L), tol=sc.tol if sc.terms is None else None,
                              resolution=sc.terms)
        self.solves += 1
        tips = sol.tips
        g1 = np.array([t.energy_release_rate for t in tips])
        err = np.array([t.energy_release_rate_error / t.energy_release_rate if t.energy_release_rate else 0.0
                        for t in tips])
        gaps = np.array([t.gap_ahead * L for t in tips])
        volume1 = np.array([sol.crack_volume(k) * L * L for k in range(len(cracks))])
        conjugate1 = (volume1 if self.face_load is None else
                      np.array([sol.conjugate_displacement(k) * L * L for k in range(len(cracks))]))
        return CollinearState(tuple(cracks), g1, err, volume1, conjugate1, gaps, sol.condition_number, sol.resolution,
                              tuple(sol.notes), sol, L, self._force_limits(sol.rep))

    def _force_limits(self, rep) -> np.ndarray:
        """:attr:`CollinearState.force_limits1` of the representation ``rep`` (scaled by ``L``)."""
        from quasistatic.collinear_solution import slope_limits
        if self.scene.model != "constant" or not self.kink_points.size:
            return np.zeros((0, 2))
        return slope_limits(rep, self.kink_points / self.length)

    def rates(self, cracks, resolution: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(g1 per tip, conjugate1 per crack, strains)`` of the cracks ``[(left, right), ...]``
        at one fixed ``resolution`` (one solve, no estimate): ``strains`` at unit load as
        :meth:`CollinearState.strains` orders them, each tip's ``|u2,1|`` (0 in LEFM) then each point
        force's kink (``|u2,1|`` on its steeper side).  What the equations of
        motion evaluate between two output times, at the resolution the full solve at the interval's
        start settled on (whose estimate the row reports).  The geometry is not re-checked: the integrator's trial stages may
        bring two tips closer than any state it keeps (the coalescence event stops it first)."""
        values, conjugate1, limits, _ = self._fixed(cracks, resolution)
        g1 = np.array([values[k] for k in values if k.startswith("G[")])
        slopes = np.array([values[k] for k in values if k.startswith("phi[")]) if self.scene.model != "lefm" else np.zeros(g1.size)
        kinks = np.abs(limits).max(axis=1, initial=0.0)
        return g1, conjugate1, np.concatenate([np.abs(np.nan_to_num(slopes, nan=0.0)), kinks])

    def signed_rates(self, cracks, resolution: int) -> tuple:
        """:meth:`rates` with signs, what a load of parts sums (Q27): ``(alpha, slopes, limits, rep)``,
        each tip's signed amplitude ``sqrt(g1)`` (positive where it opens: ``K > 0``, or ``phi`` at a
        left tip and ``-phi`` at a right one), each tip's ``u2,1`` (0 in LEFM), the one-sided slopes at
        the point forces ``(points, 2)``, all at unit load, and the solve's representation (the parts'
        cross works are taken on it)."""
        values, _, limits, rep = self._fixed(cracks, resolution)
        g1 = np.array([values[k] for k in values if k.startswith("G[")])
        if self.scene.model == "lefm":
            sign = np.sign([values[k] for k in values if k.startswith("K[")])
            slopes = np.zeros(g1.size)
        else:
            slopes = np.nan_to_num([values[k] for k in values if k.startswith("phi[")], nan=0.0)
            sign = np.sign(slopes * np.tile([1.0, -1.0], g1.size // 2))
        return np.where(sign < 0.0, -1.0, 1.0) * np.sqrt(np.maximum(g1, 0.0)), slopes, limits, rep

    def _fixed(self, cracks, resolution: int) -> tuple:
        """One solve of the cracks at ``resolution``: its tip values (``K``/``phi`` and ``G`` per tip),
        each crack's ``conjugate1``, the one-sided slopes at the point forces, and the representation."""
        from quasistatic.collinear_solution import (
            conjugate_displacement,
            constant_tip_values,
            lefm_tip_values,
        )
        from quasistatic.methods import collinear_hp, collinear_hpload, collinear_lefm
        from quasistatic.models.cracks import Collinear, Crack
        sc, L = self.scene, self.length
        period = None if sc.layout.period is None else sc.layout.period / L
        geometry = Collinear(tuple(Crack(0.5 * (lo + hi) / L, 0.5 * (hi - lo) / L) for lo, hi in cracks), period)
        zeta1 = 1.0 / (2.0 * (1.0 - sc.nu * sc.nu))
        ones = [1.0] * geometry.count
        gamma0 = sc.gamma0 / (sc.E * L)
        load = self.face_load
        if sc.model == "lefm":
            rep, _ = (collinear_lefm.solve(geometry, resolution, zeta1, ones) if load is None else
                      collinear_lefm.solve_loaded(geometry, resolution, zeta1, load, sc.nu))
            values = lefm_tip_values(rep, sc.nu)
        else:
            rep, _ = (collinear_hp.solve(geometry, resolution, gamma0, zeta1, ones) if load is None else
                      collinear_hpload.solve(geometry, resolution, gamma0, zeta1, load))
            values = constant_tip_values(rep, gamma0)
        self.solves += 1
        conjugate1 = np.array([conjugate_displacement(rep, sc.model, load, k) * L * L for k in range(geometry.count)])
        return values, conjugate1, self._force_limits(rep), rep
