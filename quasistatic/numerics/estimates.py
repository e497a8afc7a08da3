"""A-posteriori error estimates and the adaptive resolution loop, for any discretisation.

Nothing here knows a model or a method: a discretised problem is seen through the three callables
of a :class:`Problem` (solve at a resolution, derive the tip quantities, read the primary one).

Estimates (:func:`estimates`).  The tip quantities at ``R/4, R/2, R`` (or ``p - 8, p - 4, p`` for
an exponentially converging method) give the error estimate of the value at ``R``; ``order`` is
the algebraic order of the method (``0``: exponential convergence; :data:`TAIL`: settled geometric
convergence, whose geometric tail is trusted).

The loop (:func:`refine`).  With ``tol`` the resolution climbs the :class:`Ladder` until the
estimate of each quantity it is asked to meet is at most ``tol * max(|q|, 1e-300)`` (relative), up to its
cap, or until the estimate stagnates at rounding amplified by the conditioning; each way out is
said in the returned notes.  :func:`at_fixed` is the same estimate at one given resolution.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np

#: ``order`` of a method whose convergence in the resolution is settled and geometric (the constant
#: model's hp): the geometric tail is the estimate (:func:`_estimate`)
TAIL = -1
#: the geometric tail is trusted where the observed ratio of successive changes is below this
#: (the constant model's hp: 0.01-0.02 per step of 4 in the degree, measured, docs/hp.md)
SETTLED = 0.1
#: ... and where the coarsest of the three resolutions is at least this (degree 4 is pre-asymptotic:
#: the ratio from 4, 8, 12 is half the later ones, and the tail underestimated G at 12)
TAIL_FROM = 8
#: the tol loop stops when the estimate no longer halves and is below this many times
#: ``condition number * eps * |q|`` (rounding amplified by the conditioning)
STAGNATION_FACTOR = 1000.0


class Level:
    """One coarser resolution of an error estimate: the representation and system are solved
    when the level is made; the tip quantities other than the primary one only when asked for."""

    def __init__(self, resolution, solve, tip_values, key, primary):
        self.resolution = resolution
        self.rep, self.system = solve() if solve is not None else (None, None)
        self._tip_values, self._full = tip_values, None
        self.primary = {key: primary(self.rep)} if primary is not None else {}

    @classmethod
    def known(cls, resolution, rep, system, full: dict, key: str) -> Level:
        """A level whose tip quantities are all computed already (the previous finest)."""
        out = cls(resolution, None, None, None, None)
        out.rep, out.system, out._full, out.primary = rep, system, full, {key: full[key]}
        return out

    def full(self) -> dict:
        if self._full is None:
            self._full = self._tip_values(self.rep, self.system)
        return self._full


class Estimates(Mapping):
    """The error estimates of :func:`estimates`, the primary quantity's at once and the others
    (two more sets of tip quantities at the coarser resolutions) on first access; picklable as
    the plain dict it stands for."""

    def __init__(self, fine: dict, coarse: Level, coarser: Level | None, order: int, floor: float = 0.0):
        if order == TAIL and (coarser is None or coarser.resolution < TAIL_FROM):
            order = 0
        self._fine, self._coarse, self._coarser, self._order = fine, coarse, coarser, order
        self.floor = floor
        keys = list(coarse.primary)
        self._primary = estimates({k: fine[k] for k in keys}, coarse.primary,
                                  coarser.primary if coarser is not None else None, order, floor)
        self._all = None

    def floored(self, floor: float) -> Estimates:
        """The same estimates with the rounding floor ``floor`` (relative, :func:`estimates`)."""
        return Estimates(self._fine, self._coarse, self._coarser, self._order, floor)

    def at_order(self, order: int) -> Estimates:
        """The same estimates for quantities that converge at another ``order`` (a derivative at the
        tip converges slower than the quantity the loop refines)."""
        return Estimates(self._fine, self._coarse, self._coarser, order, self.floor)

    def _everything(self) -> dict:
        if self._all is None:
            self._all = estimates(self._fine, self._coarse.full(),
                                  self._coarser.full() if self._coarser is not None else None,
                                  self._order, self.floor)
        return self._all

    def __getitem__(self, k):
        if k in self._primary:
            return self._primary[k]
        return self._everything()[k]

    def __iter__(self):
        return iter(self._everything())

    def __len__(self) -> int:
        return len(self._everything())

    def __reduce__(self):
        return (dict, (dict(self._everything()),))

    def __repr__(self) -> str:
        return repr(dict(self._everything()))


def estimates(fine: dict, coarse: dict, coarser: dict | None, order: int, floor: float = 0.0) -> dict:
    """Error estimates of the tip quantities at the finest of ``R/4, R/2, R``.

    With ``d = q(R) - q(R/2)`` and the observed ratio ``rho = |d| / |q(R/2) - q(R/4)|``,
    the error of ``q(R)`` is about ``|d| rho / (1 - rho)`` (geometric tail) and, for a
    method of order ``p``, asymptotically ``|d| / (2^p - 1)`` and ``|d_prev| / ((2^p-1) 2^p)``.
    The estimate is twice the largest of the three; with only a pair it is ``|d|``, and
    when ``rho >= 1/2`` (no convergence yet) ``|d| max(1, 2 rho / (1 - rho))``.  ``order = 0``
    (exponential convergence, hp): ``|d| max(1, 2 rho / (1 - rho))`` throughout.
    ``order = TAIL`` (settled geometric convergence, the constant model's hp): twice the geometric
    tail, ``2 |d| rho / (1 - rho)``, where ``rho < SETTLED``, else as for ``order = 0``.  No
    estimate is below ``floor |q(R)|`` (``floor``, relative, where changes of the resolution no
    longer measure the error; 0 but for the constant model's hp, ``rounding`` of its method).
    """
    est = {}
    for k, v in fine.items():
        c = coarse[k]
        if math.isinf(v) and v == c:
            est[k] = 0.0
            continue
        prev = abs(c - coarser[k]) if coarser is not None and math.isfinite(coarser[k]) else None
        est[k] = max(_estimate(abs(v - c), prev, order), floor * abs(v))
    return est


def _estimate(d, prev, order: int):
    """One quantity's estimate of :func:`estimates` from its last change ``d`` and the one
    before, ``prev`` (None with only a pair); elementwise for arrays (:func:`pointwise`)."""
    if prev is None:
        return d
    d_a, p_a = np.asarray(d, dtype=float), np.asarray(prev, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        rho = d_a / np.where(p_a == 0.0, 1.0, p_a)
        # exponential convergence (hp, steps of the degree): the error of q(R) is below the last
        # change |d| once the ratio is below 1/2; |d| itself is the estimate, which the
        # pre-asymptotic degrees (ratio not yet settled) need.  An algebraic order with no
        # convergence yet (rho >= 1/2, e.g. two changes at rounding level): the same
        slow = np.where(rho < 1.0, d_a * np.maximum(1.0, 2.0 * rho / (1.0 - rho)), d_a)
        if order > 0:
            # the last floor guards against an error that changes sign between R/2 and R
            # (then d is accidentally small): error(R) ~ error(R/2) / 2^p ~ |d_prev| / ((2^p-1) 2^p)
            algebraic = np.maximum(d_a * np.maximum(2.0 * rho / (1.0 - rho), 2.0 / (2.0**order - 1.0)),
                                   2.0 * p_a / ((2.0**order - 1.0) * 2.0**order))
            out = np.where(rho >= 0.5, slow, algebraic)
        elif order == TAIL:
            out = np.where(rho < SETTLED, 2.0 * d_a * rho / (1.0 - rho), slow)
        else:
            out = slow
    out = np.where(p_a == 0.0, d_a, out)
    return float(out) if out.ndim == 0 else out


def pointwise(fine: np.ndarray, coarse: np.ndarray, coarser: np.ndarray | None, order: int) -> np.ndarray:
    """The estimates of :func:`estimates` for arrays of values (a field at many points), elementwise:
    the error of ``fine`` from its changes to ``coarse`` and from ``coarse`` to ``coarser``."""
    d = np.abs(np.asarray(fine) - np.asarray(coarse))
    prev = None if coarser is None else np.abs(np.asarray(coarse) - np.asarray(coarser))
    return _estimate(d, prev, order)


@dataclass(frozen=True)
class Ladder:
    """The resolutions a tol loop walks: from ``first`` to at most ``cap``, each estimate from two
    coarser ones above ``minimum``.  ``step = 0`` doubles and halves (algebraic convergence);
    ``step > 0`` adds and subtracts it (exponential convergence in a degree: doubling would
    overshoot)."""

    first: int
    cap: int
    minimum: int
    step: int = 0

    def finer(self, r: int) -> int:
        return r + self.step if self.step else 2 * r

    def coarser(self, r: int) -> int:
        return r - self.step if self.step else r // 2


@dataclass(frozen=True)
class Problem:
    """What the loop sees of a discretised problem: ``discretise(r) -> (representation, system)``
    solves at resolution ``r`` (``system`` has a ``condition_number``), ``tip_values(rep, system)``
    derives every tip quantity, ``primary(rep)`` reads the primary one, named ``key``, straight from
    a representation (the coarser levels of an estimate need only that, at first)."""

    discretise: Callable[[int], tuple]
    tip_values: Callable[[object, object], dict]
    primary: Callable[[object], float]
    key: str

    def values(self, r: int) -> tuple:
        rep, system = self.discretise(r)
        return rep, system, self.tip_values(rep, system)

    def level(self, r: int) -> Level:
        """A coarser resolution of an estimate: its primary tip quantity now, the rest on demand."""
        return Level(r, lambda: self.discretise(r), self.tip_values, self.key, self.primary)


@dataclass
class Adapted:
    """What the loop settled on: the finest representation and system, its tip values, their
    estimates, and the notes on how the loop ended (empty where ``tol`` was met)."""

    rep: object
    system: object
    values: dict
    estimates: Mapping
    notes: list = field(default_factory=list)


def at_fixed(problem: Problem, ladder: Ladder, resolution: int, order: int,
             rounding: Callable | None = None) -> Adapted:
    """The solution at one ``resolution`` with the estimate from the two next coarser ones (or, at
    the coarsest, from the next finer one alone); ``rounding`` as for :func:`refine`."""
    rep, system, now = problem.values(resolution)
    half_r = ladder.coarser(resolution)
    if half_r >= ladder.minimum:
        half = problem.level(half_r)
        quarter = problem.level(ladder.coarser(half_r)) if ladder.coarser(half_r) >= ladder.minimum else None
    else:
        half, quarter = problem.level(ladder.finer(resolution)), None
    floor = rounding(system) if rounding is not None else 0.0
    return Adapted(rep, system, now, Estimates(now, half, quarter, order, floor))


def refine(problem: Problem, ladder: Ladder, tol: float, order: int, also: tuple[str, ...] = (),
           rounding: Callable | None = None, stagnation: bool = True) -> Adapted:
    """Climb ``ladder`` from ``ladder.first`` until the estimates of the primary quantity and of
    ``also`` meet ``tol``, relative.

    ``rounding(system)``, where given, is the relative floor of the estimates (:func:`estimates`),
    applied only where the estimate would be accepted without it (the changes of the resolution do
    not see it) and to the last one; with ``stagnation`` the loop also stops where the estimate no
    longer halves and lies within :data:`STAGNATION_FACTOR` times ``condition number * eps`` of the
    quantity.
    """
    key = problem.key
    keys = (key, *also)
    res, minimum = ladder.first, ladder.minimum
    coarsest = ladder.coarser(ladder.coarser(res))
    older = problem.level(coarsest) if coarsest >= minimum else None
    prev = problem.level(max(ladder.coarser(res), minimum))
    last, notes = math.inf, []

    def met(e, now) -> bool:
        return all(e[k] <= tol * max(abs(now[k]), 1e-300) for k in keys)
    while True:
        rep, system, now = problem.values(res)
        est = Estimates(now, prev, older, order)
        q = abs(now[key])
        if rounding is not None and met(est, now):
            est = est.floored(rounding(system))
        if met(est, now):
            break
        if ladder.finer(res) > ladder.cap:
            notes.append(f"tol={tol:g} not met at the largest resolution {res} "
                         f"(error estimate {est[key]:.2e}); returned that resolution")
            break
        # (the condition number, a Hager estimate, only where the estimate stopped halving)
        if stagnation and est[key] >= 0.5 * last and est[key] <= (
                STAGNATION_FACTOR * system.condition_number * np.finfo(float).eps * max(q, 1e-300)):
            # doubling no longer helps: the estimate sits at rounding amplified by the
            # conditioning; more unknowns would only cost time
            notes.append(f"tol={tol:g} not met: the error estimate {est[key]:.2e} stagnates (it no "
                         f"longer halves as the resolution doubles) within {STAGNATION_FACTOR:g} x "
                         f"condition number ({system.condition_number:.2e}) x eps at resolution {res}; "
                         "more unknowns would only cost time: returned that resolution")
            break
        last = est[key]
        older, prev, res = prev, Level.known(res, rep, system, now, key), ladder.finer(res)
    if rounding is not None and not est.floor:
        est = est.floored(rounding(system))
    return Adapted(rep, system, now, est, notes)
