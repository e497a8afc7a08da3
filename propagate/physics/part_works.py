"""One crack's parts' cross works ``C_jk(a)`` in time, interpolated in ``a`` (docs/dynamics.md (D16)).

Under ``[[load.parts]]`` each part's work conjugate is ``D_j = sum_k C_jk F_k / E``, with ``C_jk`` part
``j``'s traction on part ``k``'s opening per unit factor of each (docs/collinear_loads.md (Q30)).  For
one crack ``C(a)`` is taken, for LEFM, by the several-crack solver on that one crack
(:func:`quasistatic.collinear.solve_collinear`, each part's load fixed in the body about the crack's
centre, lengths over ``a0``) and :func:`~propagate.physics.collinear_parts.cross_works`: a second method
beside the closed forms whose amplitudes give ``G``; for constant tension by the one-crack hp solve of
each part and the work of every part's pattern on its opening.  Clapeyron's budget ``work - stored``
then checks ``G`` against ``(1/4) F C'(a) F / E``.  ``C`` is smooth in ``a`` (the loads are fixed in the body
and no breakpoint lies on the tips' path), and interpolated on Chebyshev-Lobatto points in ``ln a``,
doubled until the new points agree to ``tol`` (or ten times the solves' ``tol``), as the tip states are
(:class:`~propagate.physics.tipstates.TipStateInterpolant`).  LEFM and constant tension only (the
several-crack solver's models).
"""

from __future__ import annotations

import math

import numpy as np

from .collinear_parts import cross_works
from .tipstates import barycentric_row, barycentric_weights, lobatto

#: the most points the interpolant of C takes
MAX_POINTS = 129


class PartWorks:
    """``C(a)`` of ``scene``'s parts on ``[a_lo, a_hi]`` (scene units, ``L^2``): :meth:`at`, its error
    estimate :attr:`error` (interpolation, Betti's asymmetry and the solves' ``tol``)."""

    def __init__(self, scene, a_lo: float, a_hi: float, tol: float):
        from quasistatic.models.line_loads import from_pattern
        self.scene, self.lo, self.hi = scene, math.log(a_lo), math.log(max(a_hi, a_lo))
        self.length = float(scene.a0)
        self.loads = [None if p.kind == "remote" else from_pattern(p, [0.0], self.length) for p, _ in scene.load_parts]
        #: the parts' solves meet the scene's tol, or 1e-8 where it asks more (the budget's own error is 10 rtol)
        self.solve_tol = max(scene.tol if scene.tol is not None else 1e-8, 1e-8)
        self.solves = 0
        self._cache: dict[float, tuple[np.ndarray, float]] = {}
        n = 9
        values, asym = self._sampled(n)
        self.converged = a_hi <= a_lo
        while not self.converged:
            fine = 2 * n - 1
            new = self._a(lobatto(fine)[1::2])
            exact = [self._works(a)[0] for a in new]
            w, s = barycentric_weights(n), lobatto(n)
            approx = [np.tensordot(barycentric_row(s, w, self._s(a)), values, axes=1) for a in new]
            err = max(float(np.abs(e - p).max()) for e, p in zip(exact, approx, strict=True))
            # the solves' own noise (tol relative) bounds what the interpolant can show, as for the tip states
            scale = max(float(np.abs(values).max()), 1e-300)
            floor = max(tol, 10.0 * self.solve_tol) * scale
            n = fine
            values, asym = self._sampled(n)
            if err <= floor or 2 * n - 1 > MAX_POINTS:
                self.converged = err <= floor
                break
        self.values, self.nodes_s, self.weights = values, lobatto(n), barycentric_weights(n)
        self.interpolation_error = 0.0 if a_hi <= a_lo else err
        #: the absolute error estimate of every entry of C: interpolation, Betti's asymmetry, the solves' tol
        self.error = self.interpolation_error + asym + self.solve_tol * float(np.abs(values).max())

    def _s(self, a: float) -> float:
        if self.hi == self.lo:
            return 0.0
        return (2.0 * math.log(min(max(a, math.exp(self.lo)), math.exp(self.hi))) - self.hi - self.lo) / (self.hi - self.lo)

    def _a(self, s: np.ndarray) -> np.ndarray:
        return np.exp(0.5 * (self.hi + self.lo) + 0.5 * (self.hi - self.lo) * s)

    def _sampled(self, n: int) -> tuple[np.ndarray, float]:
        a = self._a(lobatto(n))
        got = [self._works(float(x)) for x in a]
        return np.array([c for c, _ in got]), max(e for _, e in got)

    def _works(self, a: float) -> tuple[np.ndarray, float]:
        """``(C, Betti's asymmetry)`` at half-length ``a``: one solve per part."""
        if a not in self._cache:
            raw = self._lefm(a) if self.scene.model == "lefm" else self._tension(a)
            self._cache[a] = (0.5 * (raw + raw.T), float(np.abs(raw - raw.T).max()))
        return self._cache[a]

    def _lefm(self, a: float) -> np.ndarray:
        """LEFM: each part on the one crack by the several-crack solver, :func:`cross_works`."""
        from quasistatic.collinear import solve_collinear
        sc, L = self.scene, self.length
        reps = []
        for load in self.loads:
            reps.append(solve_collinear("lefm", centres=[0.0], half_lengths=[a / L], nu=sc.nu,
                                        sigma=1.0 if load is None else 0.0, load=load, tol=self.solve_tol).rep)
            self.solves += 1
        return cross_works("lefm", reps, self.loads, 1, L)

    def _tension(self, a: float) -> np.ndarray:
        """Constant tension: each part's scaled pattern by the one-crack hp solve (its mesh graded to the
        part's breakpoints), and ``C_jk = s_j W(rep_k, unit_j) a^2``, part ``j``'s unit pattern on part
        ``k``'s opening (:func:`quasistatic.methods.hpload.load_work`, the scale ``s_j`` of
        :meth:`~quasistatic.loads.FaceLoad.scaled`), so that ``C_kk`` is the part's own ``work1``."""
        import warnings

        from quasistatic import SolutionWarning, solve
        from quasistatic.methods.hpload import load_work
        sc = self.scene
        units, reps = [], []
        for pattern, _ in sc.load_parts:
            unit, scale = pattern.scaled(a)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", SolutionWarning)
                sol = solve("constant", nu=sc.nu, sigma=scale, gamma0=sc.gamma0 / (sc.E * a), load=unit,
                            tol=self.solve_tol)
            units.append((unit, scale))
            reps.append(sol.representation)
            self.solves += 1
        n = len(units)
        return np.array([[units[j][1] * load_work(reps[k], units[j][0]) for k in range(n)] for j in range(n)]) * a * a

    def at(self, a: float) -> np.ndarray:
        """``C`` at half-length ``a`` (interpolated)."""
        return np.tensordot(barycentric_row(self.nodes_s, self.weights, self._s(a)), self.values, axes=1)
