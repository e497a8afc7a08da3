"""Tip states of a scene: unit-load static solutions at half-lengths ``a``, and their
interpolants in ``a`` for the dynamic driver.

:class:`StaticTips` asks :func:`quasistatic.solve` for the solution at ``a`` at unit scaled
load (``sigma/E = 1``; the static problem is linear in the load) and condenses it into a
:class:`~propagate.physics.criteria.TipState` and unit-load profiles.  Both growth drivers use it.

:class:`TipStateInterpolant` samples :class:`StaticTips` at Chebyshev-Lobatto points in
``s = ln a`` on ``[a0, a_max]`` (``2^k + 1`` points, nested: every refinement reuses the
solves made) and doubles until every quantity's interpolation error, measured at the new
points against fresh solves, is below ``interpolation_tol`` relative to its size (or the
solver's own error, whichever is larger).  The static quantities are smooth in ``a`` (the
scaled parameters ``gamma0/(E a)``, ``gamma1/(E a^2)`` are analytic in ``a > 0``), so the
interpolant converges spectrally and a dynamic run costs tens of static solves however many
steps its integrator takes.  The error estimate of every interpolated quantity is the
measured interpolation error plus the largest solver estimate over the points.
"""

from __future__ import annotations

import itertools
import math
import warnings
from dataclasses import replace

import numpy as np

from quasistatic import SolutionWarning, determinant_sign, solve
from quasistatic.fields import reference_grid
from quasistatic.loads import OPENING_RTOL
from quasistatic.solve import method_for

from .criteria import TipState

AHEAD_R = np.geomspace(1e-4, 1.0, 40)    # distances ahead of the tip, in units of a
TRACK_TERMS = 128          # resolution of the determinant-sign tracking (printed formulation)

#: TipState fields interpolated in a, each with the error field it adds to
INTERPOLATED = {"t1": "t_error", "kappa1": "kappa_error", "strain1": "strain_error", "slope1": None, "k1": None,
                "g1": "g_error", "f1": "f_error", "mean1": "mean_error", "volume1": "volume_error",
                "work1": "work_error", "face_slope1": None}


class StaticTips:
    """Unit-load static solutions of ``scene`` at half-length ``a`` (dimensional ``a``)."""

    def __init__(self, scene, work: bool = False):
        self.scene = scene
        self.x = reference_grid(scene.profile_points)
        self.solves = 0
        #: derive the work of the load (``TipState.work1``) where it costs quadratures (LEFM under a
        #: pressure, (L14)): the dynamic driver's energy budget needs it, the quasi-static loop does not
        self.work = work
        #: body positions ``b >= 0`` of the point forces (at ``+-b``) whose kinks the loops judge,
        #: constant tension only: the scene's own wedge; a load of parts sets every part's
        #: (:class:`~propagate.physics.combined_tips.CombinedTips`)
        fl = scene.face_load
        self.kink_positions = ((float(fl.position),) if scene.model == "constant" and fl is not None
                               and fl.kind == "wedge" else ())

    def scaled(self, a: float) -> dict:
        sc = self.scene
        return {"nu": sc.nu, "gamma0": sc.gamma0 / (sc.E * a), "gamma1": sc.gamma1 / (sc.E * a * a)}

    def solve_unit(self, a: float):
        sc = self.scene
        p = self.scaled(a)
        if sc.model == "steigmann-ogden":
            from quasistatic.solve import solve_steigmann_ogden
            self.solves += 1
            return solve_steigmann_ogden(nu=sc.nu, sigma=1.0, gamma0=p["gamma0"],
                                         stretching=sc.stretching / (sc.E * a),
                                         bending=sc.bending / (sc.E * a**3), terms=sc.terms, tol=sc.tol)
        kw = {"nu": p["nu"], "sigma": 1.0, "method": sc.method}
        if sc.model in ("constant", "curvature"):
            kw["gamma0"] = p["gamma0"]
        if sc.model == "curvature":
            kw.update(gamma1=p["gamma1"], formulation=sc.formulation)
        if sc.model != "lefm":
            kw.update(tol=sc.tol, terms=sc.terms, nodes=sc.nodes)
        if sc.body_force is not None:
            from quasistatic.models.bodyforce import from_potential
            kw["body_force"] = from_potential(sc.body_force, sc.nu, sc.E, a)
        self.solves += 1
        with warnings.catch_warnings():
            # the loops record near-singular and inadmissible states as events instead
            warnings.simplefilter("ignore", SolutionWarning)
            return solve(sc.model, **kw)

    def det_sign(self, a: float) -> float:
        """Sign of det of the collocated printed operator at ``a`` (fixed resolution)."""
        p = self.scaled(a)
        return determinant_sign(p["gamma0"], p["gamma1"], p["nu"], "printed", TRACK_TERMS)

    def singular_crossing(self, a_lo: float, a_hi: float) -> float | None:
        """Where the path of scaled parameters between two half-lengths crosses the singular set
        of Theorem 2 (printed formulation only): the determinant sign changes; bisected to
        ``1e-13`` relative.  None if the signs agree (or for the consistent formulation)."""
        if self.scene.formulation != "printed":
            return None
        s_lo = self.det_sign(a_lo)
        if s_lo == self.det_sign(a_hi):
            return None
        for _ in range(60):
            mid = 0.5 * (a_lo + a_hi)
            if self.det_sign(mid) == s_lo:
                a_lo = mid
            else:
                a_hi = mid
            if a_hi - a_lo <= 1e-13 * a_hi:
                break
        return 0.5 * (a_lo + a_hi)

    def first_crossing(self, a_lo: float, a_hi: float, samples: int = 65) -> float | None:
        """The first crossing of the singular set on ``[a_lo, a_hi]``: determinant signs at
        ``samples`` points geometric in ``a``, bisected where they change (printed only)."""
        if self.scene.formulation != "printed" or a_hi <= a_lo:
            return None
        grid = np.geomspace(a_lo, a_hi, samples)
        for lo, hi in itertools.pairwise(grid):
            a_s = self.singular_crossing(float(lo), float(hi))
            if a_s is not None:
                return a_s
        return None

    def crossing_message(self, a_s: float) -> str:
        p = self.scaled(a_s)
        return (f"the scaled parameters crossed the singular set of Theorem 2 at a = {a_s:.12g} "
                f"(gamma0* = {p['gamma0']:.10g}, gamma1* = {p['gamma1']:.10g}): tip quantities "
                "blow up and change sign there")

    def mean_ahead(self, a: float, sol):
        """Mean of ``sigma22`` over ``distance`` ahead at unit load, its error estimate, and the
        solution it came from: in ``tol`` mode the resolution is doubled until the estimate
        (:meth:`quasistatic.Solution.mean_stress_ahead`) meets ``tol`` or the method's cap."""
        sc = self.scene
        d = sc.distance / a
        mean, err = sol.mean_stress_ahead(d)
        cap = method_for(sol.model, sol.method, getattr(sol, "body_force", None)).cap if sol.resolution else 0
        while sc.tol is not None and err > sc.tol * abs(mean) and 2 * sol.resolution <= cap:
            sol, coarser = sol.resolve(2 * sol.resolution), sol
            self.solves += 1
            mean, err = sol.mean_stress_ahead(d, coarser=coarser)
        return sol, mean, err

    @staticmethod
    def _min_opening_x(sol) -> float:
        x, u2 = sol._profile
        return float(x[int(np.argmin(u2))])

    def state(self, a: float) -> tuple[TipState, dict]:
        """The :class:`TipState` at ``a`` and the unit-load profiles ``u2``, ``u1`` (on the reference
        grid, units of ``a``), ``ahead`` (``sigma22 / E`` at ``1 + AHEAD_R``) and ``curv``."""
        sc = self.scene
        if sc.face_load is not None and sc.face_load.kind != "remote":
            if sc.model == "curvature":
                return self.curvature_under_face_load(a)
            if sc.model == "steigmann-ogden":
                return self.steigmann_under_face_load(a)
            return self.under_face_load(a) if sc.model == "lefm" else self.surface_under_face_load(a)
        sol = self.solve_unit(a)
        mean, mean_err = 0.0, 0.0
        if sc.stress == "averaged":
            sol, mean, mean_err = self.mean_ahead(a, sol)
        est = sol.error_estimates
        curvature = sol.model in ("curvature", "steigmann-ogden")
        # the body-force model has no derived face strain, release rate or stress ahead: NaN
        body = sc.body_force is not None
        ts = TipState(a=a, t1=sol.tip_stress, kappa1=sol.tip_curvature if curvature else 0.0,
                      strain1=math.nan if body else (sol.tip_face_strain if curvature else 0.0),
                      slope1=sol.tip_slope if sol.model == "constant" else 0.0,
                      k1=sol.stress_intensity,
                      kappa_error=est.get("tip_curvature", 0.0),
                      strain_error=est.get("tip_face_strain", 0.0),
                      condition_number=sol.condition_number, resolution=sol.resolution,
                      method=sol.method, admissible=sol.admissible, reason=sol.admissibility_reason,
                      near_singular=sol.near_singular,
                      g1=math.nan if body else sol.energy_release_rate,
                      g_error=est.get("energy_release_rate", 0.0),
                      f1=sol.tip_energy_flux, f_error=est.get("tip_energy_flux", 0.0),
                      mean1=mean, mean_error=mean_err,
                      volume1=sol.crack_volume, volume_error=est.get("crack_volume", 0.0),
                      work1=sol.crack_volume, work_error=est.get("crack_volume", 0.0),
                      min_opening1=sol.min_opening, min_opening_x=self._min_opening_x(sol),
                      face_sides1=self._sides(sol, a) if sc.model == "constant" else ())
        _, x1, u2, _ = sol.faces(sc.profile_points)
        ahead = np.full(AHEAD_R.shape, np.nan) if body else sol.stress_ahead(1.0 + AHEAD_R)
        curv = sol.curvature(self.x) if sol.model != "lefm" else np.full(self.x.shape, np.nan)
        return ts, {"u2": u2, "u1": x1 - self.x, "ahead": ahead, "curv": curv}

    def under_face_load(self, a: float) -> tuple[TipState, dict]:
        """:meth:`state` for LEFM under a face load fixed in the body (``scene.face_load``, issue 26),
        per unit load factor, in closed form (:mod:`quasistatic.loads`, docs/loads.md):
        ``K = F k1 sqrt(a)``, ``G = (1 - nu^2) K^2 / E`` per tip (Irwin, (6.4)), so ``g1 = f1 =
        (1 - nu^2) k1^2``; the opening by (L6)-(L7), admissible where it is nowhere negative."""
        sc, fl = self.scene, self.scene.face_load
        self.solves += 1
        k1 = fl.k1(a)
        g1 = (1.0 - sc.nu**2) * k1 * k1
        u2 = fl.opening(a, self.x, sc.nu)
        u2 = np.where(np.isfinite(u2), u2, np.nan)          # log-infinite under a point force
        inner = np.abs(self.x) < 1.0
        i_min = int(np.nanargmin(np.where(inner, u2, np.inf)))
        admissible = bool(k1 >= 0.0 and u2[i_min] >= 0.0)
        reason = "" if admissible else (
            f"faces interpenetrate: u2 = {u2[i_min]:.3e} < 0 at X1/a = {self.x[i_min]:+.4f}" if u2[i_min] < 0.0
            else f"faces close at the tips: K = {k1:.3e} F sqrt(a) < 0")
        # (L15) in closed form for point forces; (L14) by QUADPACK to OPENING_RTOL for a pressure
        closed = bool(fl.point_forces(a))
        work = fl.work(a, sc.nu) if closed or self.work else math.nan
        ts = TipState(a=a, t1=math.inf if k1 > 0 else (-math.inf if k1 < 0 else 0.0), kappa1=0.0, strain1=0.0,
                      slope1=0.0, k1=k1, kappa_error=0.0, strain_error=0.0, condition_number=1.0, resolution=0,
                      method="closed-form", admissible=admissible, reason=reason, near_singular=False,
                      g1=g1, f1=g1, volume1=fl.volume(a, sc.nu),
                      work1=work, work_error=abs(work) * (0.0 if closed else OPENING_RTOL),
                      min_opening1=float(u2[i_min]), min_opening_x=float(self.x[i_min]))
        profiles = {"u2": u2, "u1": fl.face_u1(a, self.x, sc.nu), "ahead": fl.stress_ahead(a, 1.0 + AHEAD_R),
                    "curv": np.full(self.x.shape, np.nan)}
        return ts, profiles


    def _on_faces(self, a: float) -> list[float]:
        """:attr:`kink_positions` at half-length ``a`` in the scaled ``t = b/a``, those on the faces."""
        return [b / a for b in self.kink_positions if b / a < 1.0]

    def _sides(self, sol, a: float, unit=None) -> tuple:
        """``(phi(t-), phi(t+))`` at each of :meth:`_on_faces`: at a point force of ``unit`` the half
        crack's hp series' one-sided values (:meth:`quasistatic.methods.hp.HpSeries.slope_sides`),
        elsewhere ``phi`` is continuous and taken there (by any method)."""
        forces = {t for t, _ in unit.point_forces(1.0)} if unit is not None else set()
        out = []
        for t in self._on_faces(a):
            if t in forces:
                out.append(sol.representation.slope_sides(t))
            else:
                here = float(sol.slope(np.array(t)))
                out.append((here, here))
        return tuple(out)

    def _kink(self, sol, a: float, unit) -> tuple[float, tuple]:
        """``(face_slope1, face_sides1)``: the largest ``|phi|`` either side of ``unit``'s own point
        forces (0 without), and :meth:`_sides`."""
        sides = self._sides(sol, a, unit)
        own = {t for t, _ in unit.point_forces(1.0)}
        kinks = [max(abs(lo), abs(hi)) for t, (lo, hi) in zip(self._on_faces(a), sides, strict=True) if t in own]
        return max(kinks, default=0.0), sides

    def surface_under_face_load(self, a: float) -> tuple[TipState, dict]:
        """:meth:`state` for the constant-tension model under a face load fixed in the body, per unit
        load factor: the scaled pattern and factor (:meth:`quasistatic.loads.FaceLoad.scaled`),
        solved by :func:`quasistatic.solve` (``load=``, method ``hp`` graded to the breakpoints).
        ``G = gamma0 phi(1)^2`` (E3) per tip, which equals the compliance ``G`` at fixed body loads
        (docs/loads_constant.md, (C5)); ``u1`` of the faces by (C6): the load's own part (L11) and
        ``-(1 + nu)(1 - 2 nu) gamma0 (phi(x) - phi(0+))``."""
        sc, fl = self.scene, self.scene.face_load
        unit, scale = fl.scaled(a)
        gamma0 = self.scaled(a)["gamma0"]
        self.solves += 1
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", SolutionWarning)
            sol = solve("constant", nu=sc.nu, sigma=scale, gamma0=gamma0, load=unit, tol=sc.tol, terms=sc.terms)
        est = sol.error_estimates
        ts = TipState(a=a, t1=sol.tip_stress, kappa1=0.0, strain1=0.0, slope1=sol.tip_slope, k1=0.0,
                      kappa_error=0.0, strain_error=0.0, condition_number=sol.condition_number,
                      resolution=sol.resolution, method=sol.method, admissible=sol.admissible,
                      reason=sol.admissibility_reason, near_singular=sol.near_singular,
                      g1=sol.energy_release_rate, g_error=est.get("energy_release_rate", 0.0),
                      f1=sol.tip_energy_flux, f_error=est.get("tip_energy_flux", 0.0),
                      volume1=sol.crack_volume, volume_error=est.get("crack_volume", 0.0),
                      work1=sol.load_work, work_error=est.get("load_work", 0.0),
                      min_opening1=sol.min_opening, min_opening_x=self._min_opening_x(sol),
                      **dict(zip(("face_slope1", "face_sides1"), self._kink(sol, a, unit), strict=True)))
        centre = sum(force for t, force in unit.point_forces(1.0) if t == 0.0) * scale
        phi0 = -centre / (2.0 * gamma0)                                      # (C3)
        ax = np.abs(self.x)
        u1 = (fl.face_u1(a, self.x, sc.nu) - (1.0 + sc.nu) * (1.0 - 2.0 * sc.nu) * gamma0 * np.sign(self.x)
              * np.where(ax < 1.0, sol.slope(np.minimum(ax, 1.0)) - phi0, sol.tip_slope - phi0))
        profiles = {"u2": sol.opening(self.x), "u1": u1, "ahead": sol.stress_ahead(1.0 + AHEAD_R),
                    "curv": sol.curvature(self.x)}
        return ts, profiles


    def curvature_under_face_load(self, a: float) -> tuple[TipState, dict]:
        """:meth:`state` for the curvature model (consistent formulation) under a face pressure fixed
        in the body, per unit load factor (docs/loads_curvature.md): the scaled pattern solved by
        :func:`quasistatic.solve` (``load=``, method ``hp`` graded to the breakpoints).  The tip
        quantities of (5.25) and (E8) are the far field's with the pressure at the tip in place of
        ``sigma`` (K3); the model stores no energy, so ``g1`` is NaN.  ``u1`` of the faces integrates
        (K3): the load's part (L11), ``-(s gamma1 / zeta1) int_0^x H[phi'']`` and
        ``-(1 + nu)(1 - 2 nu) gamma0 phi``."""
        sc, fl = self.scene, self.scene.face_load
        unit, scale = fl.scaled(a)
        p = self.scaled(a)
        self.solves += 1
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", SolutionWarning)
            sol = solve("curvature", nu=sc.nu, sigma=scale, gamma0=p["gamma0"], gamma1=p["gamma1"], load=unit,
                        tol=sc.tol, terms=sc.terms)
        est = sol.error_estimates
        ts = TipState(a=a, t1=sol.tip_stress, kappa1=sol.tip_curvature, strain1=sol.tip_face_strain, slope1=0.0,
                      k1=0.0, kappa_error=est.get("tip_curvature", 0.0), strain_error=est.get("tip_face_strain", 0.0),
                      condition_number=sol.condition_number, resolution=sol.resolution, method=sol.method,
                      admissible=sol.admissible, reason=sol.admissibility_reason, near_singular=sol.near_singular,
                      g1=math.nan, f1=sol.tip_energy_flux, f_error=est.get("tip_energy_flux", 0.0),
                      volume1=sol.crack_volume, volume_error=est.get("crack_volume", 0.0),
                      work1=sol.load_work, work_error=est.get("load_work", 0.0),
                      min_opening1=sol.min_opening, min_opening_x=self._min_opening_x(sol))
        prm, rep = sol.params, sol.representation
        inside = np.clip(self.x, -1.0, 1.0)
        u1 = (fl.face_u1(a, self.x, sc.nu) * scale + sol.sign * prm.gamma1 / prm.zeta1 * -rep.integral_hilbert_shear(inside)
              - (1.0 + sc.nu) * (1.0 - 2.0 * sc.nu) * prm.gamma0 * sol.slope(inside))
        profiles = {"u2": sol.opening(self.x), "u1": u1, "ahead": sol.stress_ahead(1.0 + AHEAD_R),
                    "curv": sol.curvature(self.x)}
        return ts, profiles


    def steigmann_under_face_load(self, a: float) -> tuple[TipState, dict]:
        """:meth:`state` for the Steigmann-Ogden faces under a face load fixed in the body, per unit
        load factor (docs/loads_steigmann.md): the scaled pattern solved by
        :func:`quasistatic.solve.solve_steigmann_ogden` (``load=``); ``G = F + S`` (S11) per tip,
        which equals the compliance ``(1/4) dW/da`` at fixed body loads (O5)."""
        from quasistatic.solve import solve_steigmann_ogden
        sc, fl = self.scene, self.scene.face_load
        unit, scale = fl.scaled(a)
        self.solves += 1
        sol = solve_steigmann_ogden(nu=sc.nu, sigma=scale, gamma0=sc.gamma0 / (sc.E * a),
                                    stretching=sc.stretching / (sc.E * a), bending=sc.bending / (sc.E * a**3),
                                    terms=sc.terms, tol=sc.tol, load=unit)
        est = sol.error_estimates
        ts = TipState(a=a, t1=sol.tip_stress, kappa1=sol.tip_curvature, strain1=sol.tip_face_strain,
                      slope1=0.0 if sol.params.bending else sol.tip_slope,
                      k1=sol.stress_intensity, kappa_error=est.get("tip_curvature", 0.0),
                      strain_error=0.0 if sol.params.stretching else sol.params.m1 * est["tip_stress"],
                      t_error=est["tip_stress"],
                      condition_number=sol.condition_number, resolution=sol.resolution, method=sol.method,
                      admissible=sol.admissible, reason=sol.admissibility_reason, near_singular=False,
                      g1=sol.energy_release_rate, g_error=est.get("energy_release_rate", 0.0),
                      f1=sol.tip_energy_flux, f_error=est.get("tip_energy_flux", 0.0),
                      volume1=sol.crack_volume, volume_error=est.get("crack_volume", 0.0),
                      work1=sol.load_work, work_error=est.get("load_work", 0.0),
                      min_opening1=sol.min_opening, min_opening_x=self._min_opening_x(sol))
        _, x1, u2, _ = sol.faces(sc.profile_points)
        profiles = {"u2": u2, "u1": x1 - self.x, "ahead": sol.stress_ahead(1.0 + AHEAD_R),
                    "curv": sol.curvature(np.clip(self.x, -1.0, 1.0))}
        return ts, profiles


def _sides_of(states: list) -> np.ndarray:
    """The states' ``face_sides1`` as rows ``(phi-, phi+, ...)``; no columns where they hold none,
    or where their number differs along the path (a force leaving the faces: taken from the nearest node)."""
    rows = [np.ravel(np.asarray(ts.face_sides1, dtype=float)) for ts in states]
    if len({r.size for r in rows}) != 1:
        return np.zeros((len(rows), 0))
    return np.array(rows)


def lobatto(n: int) -> np.ndarray:
    """Chebyshev-Lobatto points ``cos(pi j / (n - 1))``, ``j = 0..n-1`` (descending from 1)."""
    return np.cos(np.pi * np.arange(n) / (n - 1))


def barycentric_weights(n: int) -> np.ndarray:
    """Weights of the barycentric formula on :func:`lobatto` points: ``(-1)^j``, halved at the ends."""
    w = (-1.0) ** np.arange(n)
    w[0] *= 0.5
    w[-1] *= 0.5
    return w


def barycentric_row(nodes: np.ndarray, weights: np.ndarray, x: float) -> np.ndarray:
    """The row ``l`` with ``p(x) = l @ values`` (second barycentric formula; exact at a node)."""
    d = x - nodes
    hit = np.nonzero(d == 0.0)[0]
    if hit.size:
        row = np.zeros(nodes.size)
        row[hit[0]] = 1.0
        return row
    q = weights / d
    return q / q.sum()


class TipStateInterpolant:
    """Chebyshev interpolants in ``ln a`` of the unit-load tip state and profiles on ``[a_lo, a_hi]``.

    Attributes
    ----------
    nodes : ndarray
        The half-lengths sampled (Chebyshev-Lobatto in ``ln a``), ascending.
    errors : dict
        Absolute interpolation error estimate per interpolated :class:`TipState` field.
    solver_errors : dict
        Largest solver error estimate over the nodes per field.
    states : list of TipState
        The sampled states (admissibility, conditioning, resolution).
    converged : bool
        Whether ``tol`` was met within ``max_points``.
    """

    def __init__(self, static: StaticTips, a_lo: float, a_hi: float, tol: float = 1e-9,
                 max_points: int = 257, first: int = 9, check_profiles: bool = False):
        self.static, self.a_lo, self.a_hi, self.tol = static, float(a_lo), float(a_hi), float(tol)
        #: also require the profiles' interpolation error (relative to each profile's largest value)
        #: below ``max(tol, 10 numerics.tol)``; measured in ``profile_errors``
        self.check_profiles = check_profiles
        self.profile_errors: dict[str, float] = {}
        self._cache: dict[float, tuple[TipState, dict]] = {}
        if a_hi <= a_lo:
            self._single = True
            ts, prof = self._sample(np.array([self.a_lo]))[0]
            self.nodes, self.states = np.array([self.a_lo]), [ts]
            self.values = np.array([[getattr(ts, k) for k in INTERPOLATED]])
            self._finite_values = np.isfinite(self.values[0])
            self.profiles = {k: v[None, :] for k, v in prof.items()}
            self.sides = _sides_of([ts])
            self.errors = dict.fromkeys(INTERPOLATED, 0.0)
            self.sides_error = 0.0
            self.converged = True
            self._finish()
            return
        self._single = False
        n = first
        self._set(n)
        while True:
            fine = 2 * n - 1
            new = self._s_to_a(lobatto(fine)[1::2])
            samples = self._sample(new)
            exact = np.array([[getattr(ts, k) for k in INTERPOLATED] for ts, _ in samples])
            approx = np.array([self._values_at(a) for a in new])
            both = np.vstack([self.values, exact])
            fin = np.all(np.isfinite(both), axis=0)         # e.g. the constant model's infinite t1
            err, scale = np.zeros(fin.size), np.zeros(fin.size)
            err[fin] = np.max(np.abs(exact[:, fin] - approx[:, fin]), axis=0)
            scale[fin] = np.max(np.abs(both[:, fin]), axis=0)
            sides_err, sides_scale = self._sides_error(new, samples)
            if self.check_profiles:
                self.profile_errors = self._profile_errors(new, samples)
            self._set(fine)
            noise = self._solver_errors(self._states_desc, scale)
            ok = np.all(err <= np.maximum(self.tol * scale, 10.0 * noise)) and sides_err <= max(
                self.tol * sides_scale, 10.0 * (self.static.scene.tol or 0.0) * sides_scale)
            if self.check_profiles:
                floor = max(self.tol, 10.0 * (self.static.scene.tol or 0.0))
                ok = ok and all(e <= floor for e in self.profile_errors.values())
            if ok or 2 * fine - 1 > max_points:
                self.errors = {k: float(e) for k, e in zip(INTERPOLATED, err)}
                self.sides_error = sides_err
                self.converged = bool(ok)
                break
            n = fine
        self._finish()

    # ---------------------------------------------------------------- build
    def _profile_errors(self, new: np.ndarray, samples: list) -> dict:
        """Largest interpolation error of each profile at the points ``new`` against their fresh
        solves, relative to the profile's largest finite value."""
        out = {}
        rows = np.array([self._row(a) for a in new])
        for k, v in self.profiles.items():
            exact = np.array([p[k] for _, p in samples])
            cols = np.all(np.isfinite(v), axis=0)
            approx = np.full(exact.shape, np.nan)
            approx[:, cols] = rows @ v[:, cols]
            fin = np.isfinite(exact) & np.isfinite(approx)
            scale = float(np.max(np.abs(exact[fin]))) if fin.any() else 0.0
            out[k] = float(np.max(np.abs(exact[fin] - approx[fin])) / scale) if scale > 0 else 0.0
        return out

    def _sides_error(self, new: np.ndarray, samples: list) -> tuple[float, float]:
        """The largest interpolation error of the one-sided face slopes at the point forces
        (``TipState.face_sides1``) at the points ``new`` against their fresh solves, and their
        largest magnitude; ``(0, 0)`` without forces on the faces."""
        exact = _sides_of([ts for ts, _ in samples])
        if exact.shape[1] == 0 or exact.shape[1] != self.sides.shape[1]:
            return 0.0, 0.0
        approx = np.array([self._row(a) @ self.sides for a in new])
        return float(np.max(np.abs(exact - approx))), float(max(np.abs(exact).max(), np.abs(self.sides).max()))

    def _solver_errors(self, states: list, scale: np.ndarray) -> np.ndarray:
        """Largest solver error estimate per field over ``states``; a field without its own
        estimate carries the solve's tolerance ``tol * scale`` (what the solver promises)."""
        tol = (self.static.scene.tol or 0.0) if self.static.scene.model != "lefm" else 0.0   # LEFM: exact
        out = []
        for e, sc in zip(INTERPOLATED.values(), scale, strict=True):
            own = [getattr(ts, e) for ts in states] if e else [math.nan]
            out.append(max(own) if not any(math.isnan(v) for v in own) else tol * sc)
        return np.array(out)

    def _s_to_a(self, s: np.ndarray) -> np.ndarray:
        lo, hi = math.log(self.a_lo), math.log(self.a_hi)
        return np.exp(0.5 * (hi + lo) + 0.5 * (hi - lo) * s)

    def _a_to_s(self, a: float) -> float:
        lo, hi = math.log(self.a_lo), math.log(self.a_hi)
        return (2.0 * math.log(a) - hi - lo) / (hi - lo)

    def _sample(self, a: np.ndarray) -> list:
        out = []
        for ai in a:
            key = float(ai)
            if key not in self._cache:
                self._cache[key] = self.static.state(key)
            out.append(self._cache[key])
        return out

    def _set(self, n: int) -> None:
        self._s = lobatto(n)
        self._w = barycentric_weights(n)
        a = self._s_to_a(self._s)
        a[0], a[-1] = self.a_hi, self.a_lo
        samples = self._sample(a)
        self.values = np.array([[getattr(ts, k) for k in INTERPOLATED] for ts, _ in samples])
        self.profiles = {k: np.array([p[k] for _, p in samples]) for k in samples[0][1]}
        self.sides = _sides_of([ts for ts, _ in samples])
        self._states_desc = [ts for ts, _ in samples]
        self._finite_values = np.all(np.isfinite(self.values), axis=0)

    def _finish(self) -> None:
        if not self._single:
            order = np.argsort(self._s_to_a(self._s))
            self.nodes = self._s_to_a(self._s)[order]
            self.nodes[0], self.nodes[-1] = self.a_lo, self.a_hi
            self.states = [self._states_desc[i] for i in order]
        fin = np.all(np.isfinite(self.values), axis=0)
        scale = np.where(fin, np.max(np.abs(np.where(fin, self.values, 0.0)), axis=0), 0.0)
        self.solver_errors = dict(zip(INTERPOLATED, map(float, self._solver_errors(self.states, scale)),
                                      strict=True))
        self._finite = {k: np.all(np.isfinite(v), axis=0) for k, v in self.profiles.items()}

    def _row(self, a: float) -> np.ndarray:
        if self._single:
            return np.ones(1)
        return barycentric_row(self._s, self._w, self._a_to_s(min(max(a, self.a_lo), self.a_hi)))

    def _values_at(self, a: float, row: np.ndarray | None = None) -> np.ndarray:
        fin = self._finite_values
        out = self.values[0].copy()
        out[fin] = (self._row(a) if row is None else row) @ self.values[:, fin]
        return out

    # ---------------------------------------------------------------- use
    @property
    def points(self) -> int:
        """Static solves the interpolant rests on."""
        return len(self._cache)

    def error(self, name: str) -> float:
        """Absolute error estimate of the interpolated field ``name``: interpolation + solver."""
        return self.errors[name] + self.solver_errors[name]

    def relative_error(self, name: str) -> float:
        """:meth:`error` of the field ``name`` relative to its largest magnitude over the nodes (0
        where that is 0; an infinite field's is 0)."""
        scale = float(np.max(np.abs(self.values[:, list(INTERPOLATED).index(name)])))
        return self.error(name) / scale if scale else 0.0

    def worst_relative_error(self, skip: tuple[str, ...] = ()) -> float:
        """The largest :meth:`relative_error` of a finite field with its own estimate (``t1`` has one
        only where the states carry ``t_error``), but for the fields in ``skip``."""
        return max((self.relative_error(name) for col, (name, err) in enumerate(INTERPOLATED.items())
                    if err and name not in skip and np.all(np.isfinite(self.values[:, col]))
                    and not any(math.isnan(getattr(ts, err)) for ts in self.states)), default=0.0)

    def tip_state(self, a: float) -> TipState:
        """The interpolated :class:`TipState` at ``a`` (error fields include the interpolation
        error; admissibility and conditioning from the nearest sampled point)."""
        row = self._row(a)
        v = self._values_at(a, row)
        near = self.states[int(np.argmin(np.abs(self.nodes - a)))]
        upd = {k: float(x) for k, x in zip(INTERPOLATED, v)}
        for k, e in INTERPOLATED.items():
            if e:
                upd[e] = self.error(k)
        if self.sides.shape[1]:
            upd["face_sides1"] = tuple(map(tuple, (row @ self.sides).reshape(-1, 2).tolist()))
        return replace(near, a=float(a), **upd)

    def profile(self, a: float) -> dict:
        """Interpolated unit-load profiles at ``a`` (non-finite entries, e.g. the constant model's
        infinite tip curvature, are taken from the sampled points)."""
        row = self._row(a)
        out = {}
        for k, v in self.profiles.items():
            fin = self._finite[k]
            p = v[0].copy()
            p[fin] = row @ v[:, fin]
            out[k] = p
        return out

    def barriers(self) -> list[tuple[float, str, str]]:
        """Half-lengths the crack should not pass, ascending, with event kind and message: every
        crossing of the singular set of Theorem 2 between two sampled points (printed
        formulation), and the first sampled point whose static state is near-singular, and the
        first where it is inadmissible."""
        out, seen = [], set()
        for i, (a, ts) in enumerate(zip(self.nodes, self.states, strict=True)):
            if i:
                a_s = self.static.singular_crossing(float(self.nodes[i - 1]), float(a))
                if a_s is not None:
                    out.append((a_s, "singular_crossing", self.static.crossing_message(a_s)))
            if ts.near_singular and "near_singular" not in seen:
                seen.add("near_singular")
                out.append((float(a), "near_singular", (f"condition number {ts.condition_number:.3e} at "
                            f"a = {a:.8g}: the operator is near-singular (Theorem 2)")))
            if not ts.admissible and not ts.near_singular and "interpenetration" not in seen:
                seen.add("interpenetration")
                out.append((float(a), "interpenetration", f"the static state at a = {a:.8g}: {ts.reason}"))
        return sorted(out)
