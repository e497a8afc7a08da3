"""The result of a static solve with several cracks on one line: per-crack fields, per-tip
quantities and their accuracy (issue 27, docs/collinear.md).

Lengths are in units of the reference length ``L`` (:mod:`quasistatic.models.cracks`), stresses in
units of ``E``; ``K`` in ``E sqrt(L)``, ``G`` in ``E L``.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from .models.cracks import Collinear, Crack
from .models.lefm import irwin_flux
from .residual import off_interval, principal_value

SIDES = ("left", "right")
#: Gauss-Legendre points per piece of a face load's work (:meth:`CollinearSolution.conjugate_displacement`)
WORK_POINTS = 96


def tip_key(quantity: str, crack: int, side: int) -> str:
    """The name of one tip's quantity in ``tip_values`` and ``error_estimates``: ``G[0,right]``."""
    return f"{quantity}[{crack},{SIDES[side]}]"


class Tip(NamedTuple):
    """One tip's quantities: where it is, the ligament ahead of it (``inf`` where none), ``G`` with
    its error estimate, and ``K`` (LEFM) or the tip slope ``phi`` (constant tension), NaN where the
    model has none."""

    crack: int
    side: str
    x: float
    gap_ahead: float
    energy_release_rate: float
    energy_release_rate_error: float
    stress_intensity: float
    tip_slope: float


@dataclass
class CollinearSolution:
    """Cracks ``cracks`` under uniform face pressures ``pressures`` (the far field ``sigma`` is the
    pressure ``sigma`` on every face), solved by ``method`` at ``resolution``.

    ``tip_values`` and ``error_estimates`` are keyed by :func:`tip_key`; ``notes`` say what is not
    to be trusted (tol not met, near-singular, interpenetration) and ``choices`` what was picked.
    """

    model: str
    method: str
    nu: float
    gamma0: float
    cracks: Collinear
    pressures: tuple
    rep: object
    condition_number: float
    tip_values: dict
    error_estimates: dict
    notes: list = field(default_factory=list)
    choices: list = field(default_factory=list)
    elapsed_s: float = 0.0
    #: the far-field tension (``sigma``), or 0 where the cracks are loaded by their face pressures alone
    far_field: float = 0.0
    #: how to solve the same problem at another resolution (for the field's error estimate)
    resolver: object = None
    #: the face load in body coordinates (:mod:`quasistatic.models.line_loads`), or None for pressures
    face_load: object = None

    @property
    def zeta1(self) -> float:
        return 1.0 / (2.0 * (1.0 - self.nu**2))

    @property
    def resolution(self) -> int:
        return self.rep.resolution

    @property
    def warnings(self) -> list:
        return list(self.notes)

    def slope(self, crack: int, x) -> np.ndarray:
        """``phi = u2,1`` of the upper face of ``crack`` at ``x`` (inside it)."""
        return self.rep.slope(crack, x)

    def opening(self, crack: int, x) -> np.ndarray:
        """``u2`` of the upper face of ``crack`` at ``x`` (0 outside it)."""
        return self.rep.opening(crack, x)

    def crack_volume(self, crack: int) -> float:
        """``Delta V = int [u2] dx`` of one crack (both faces), units of ``L^2``."""
        return self.rep.crack_volume(crack)

    def conjugate_displacement(self, crack: int) -> float:
        """``D`` of one crack, the work conjugate of the load factor: the far field's (and the
        pressures') crack volume, or under a face load ``int p [u2] dx + sum_f P_f [u2](x_f)`` over its
        faces, per unit factor (docs/collinear_loads.md (Q22)): ``W = F D``.  LEFM's opening at a force
        is regularised (Q22); the pieces are integrated by :data:`WORK_POINTS`-point Gauss-Legendre
        between the tips and the load's breakpoints, in ``x = lo + (hi - lo)(1 - cos phi)/2`` (which
        smooths the tips' square roots and the breakpoints' logarithms)."""
        return conjugate_displacement(self.rep, self.model, self.face_load, crack)

    def profile(self, crack: int, points: int = 201) -> tuple[np.ndarray, np.ndarray]:
        """``(x, u2)`` of one crack on points clustered toward both tips (``x = c + a cos theta``)."""
        c = self.cracks.cracks[crack]
        theta = np.linspace(math.pi, 0.0, points)
        x = c.centre + c.half_length * np.cos(theta)
        x[0], x[-1] = c.left, c.right
        return x, self.opening(crack, x)

    @property
    def tips(self) -> list[Tip]:
        """Every tip, crack by crack, left tip first (:meth:`Collinear.tips`)."""
        out = []
        for k, side, x in self.cracks.tips():
            g = self.tip_values[tip_key("G", k, side)]
            out.append(Tip(k, SIDES[side], x, self.cracks.tip_gaps(k)[side], g,
                           self.error_estimates.get(tip_key("G", k, side), math.nan),
                           self.tip_values.get(tip_key("K", k, side), math.nan),
                           self.tip_values.get(tip_key("phi", k, side), math.nan)))
        return out

    def energy_release_rate(self, crack: int, side: int) -> float:
        """``G`` of one tip (``side`` 0 left, 1 right), units of ``E L``: Irwin's (6.4) from its ``K``
        (LEFM) or ``gamma0 phi_tip^2`` (E3) (constant tension); equal to ``(1/2) sum_p p dDelta V/dl``
        at fixed loads, ``l`` that tip's advance alone (Q6, tested)."""
        return float(self.tip_values[tip_key("G", crack, side)])

    def residual(self, points: int = 5) -> float:
        """``max |gamma0 phi' + zeta1 sum_m H_m[phi_m] + p_k|`` at ``points`` points of every crack that
        are no collocation points, over the largest pressure.  The transforms by QUADPACK
        (:mod:`quasistatic.residual`): for a row with the cotangent kernel itself, split on the own
        crack into ``1/d`` (the Cauchy weight) and ``(pi/W) cot(pi d/W) - 1/d`` evaluated as it stands,
        independent of the method's images and series (Q3).  Under a face load ``p_k`` is the load's
        pressure there, over its largest force or pressure; for LEFM it is the residual of the
        correction's equation (Q17), ``zeta1 sum_m H_m[psi_m] + sigma22`` of the neighbours' closed
        forms, over the largest neighbour stress on the faces (:meth:`_correction_residual`)."""
        if self.face_load is not None and self.model == "lefm":
            return self._correction_residual(points)
        load = self.face_load
        pressure = ((lambda k, x: float(load.pressure(np.array(x)))) if load is not None
                    else (lambda k, x: self.pressures[k]))
        scale = max(max(abs(p) for p in self.pressures) if load is None else load.largest(), 1e-300)
        worst = 0.0
        for k, ck in enumerate(self.cracks.cracks):
            for frac in np.linspace(-0.9, 0.9, points) + 0.0123:
                x = ck.centre + frac * ck.half_length
                r = self.zeta1 * self._transform(self.slope, k, x) / math.pi + pressure(k, x)
                if self.gamma0:
                    r += self.gamma0 * float(self.rep.curvature(k, x))
                worst = max(worst, abs(r))
        return worst / scale

    def _transform(self, slope, k: int, x: float) -> float:
        """``sum_m int_m slope(m, t) K(t - x) dt`` at ``x`` on crack ``k`` by QUADPACK: ``K = 1/d`` in the
        plane; for a row the cotangent kernel, the own crack's ``1/d`` by the Cauchy weight and the rest
        evaluated as it stands."""
        period, h = self.cracks.period, 0.0
        for m, cm in enumerate(self.cracks.cracks):
            f = lambda t, m=m: float(slope(m, t))
            if m == k:
                h += principal_value(f, x, cm.left, cm.right)
            if period is None:
                if m != k:
                    h += off_interval(f, x, cm.left, cm.right)
                continue
            own = 1.0 if m == k else 0.0
            kernel = lambda t, own=own: (math.pi / period) / math.tan(math.pi * (t - x) / period) - own / (t - x)
            h += _regular(lambda t, f=f, kernel=kernel: f(t) * kernel(t), cm.left, cm.right)
        return h

    def _correction_residual(self, points: int) -> float:
        """The correction's equation (Q17) at points off the collocation points: ``zeta1 sum_m H_m[psi_m]``
        by QUADPACK (:meth:`_transform`) plus the neighbours' stresses (their closed forms (Q14), and for a
        row their images at ``+-W, +-2W``).  For a row also the remainder (Q3) of the isolated parts,
        ``-(zeta1/pi) sum_m int_m R'(t - x) u2_m(t) dt`` with ``u2_m`` their closed-form openings (Q15), by
        QUADPACK with the forces as breakpoints (where ``u2`` is log-infinite): independent of the sine
        moments (Q23) the method takes it by (:meth:`_isolated_remainder`)."""
        rep, worst, scale = self.rep, 0.0, 1e-300
        for k, ck in enumerate(self.cracks.cracks):
            xs = ck.centre + (np.linspace(-0.9, 0.9, points) + 0.0123) * ck.half_length
            stress = rep.neighbours_stress(k, xs)
            scale = max(scale, float(np.abs(stress).max()))
            for x, r0 in zip(xs, stress, strict=True):
                r = self.zeta1 * self._transform(rep.correction.slope, k, x) / math.pi + r0
                if self.cracks.period is not None:
                    r += self._isolated_remainder(x)
                worst = max(worst, abs(r))
        return worst / scale

    def _isolated_remainder(self, x: float) -> float:
        """A row's remainder (Q3) of the isolated parts at ``x``, ``-(zeta1/pi) sum_m int_m R'(t - x) u2_m(t) dt``,
        by QUADPACK of the closed-form openings (Q15) with the forces as breakpoints."""
        from .methods.collinear_lefm import periodic_remainder_slope
        from .methods.isolated_lefm import opening
        period, total = self.cracks.period, 0.0
        for cm, share in zip(self.cracks.cracks, self.rep.shares, strict=True):
            if share.empty:
                continue

            def integrand(t, cm=cm, share=share):
                u2 = opening(share, cm.half_length, np.array([(t - cm.centre) / cm.half_length]), self.nu)[0]
                return float(periodic_remainder_slope(np.array(t - x), period) * u2)
            forces = [cm.centre + cm.half_length * t for t, _ in share.forces]
            total -= self.zeta1 / math.pi * _regular(integrand, cm.left, cm.right, forces)
        return total

    def field(self, x, y, estimate: bool = True):
        """The displacement and stress at the points ``(x, y)`` of the plane (docs/collinear.md,
        "The field"; (F1)-(F2) with every crack's Cauchy integrals, (Q10)-(Q11)): a
        :class:`~quasistatic.planefield.PlaneField` in the units of :mod:`quasistatic.collinear`.
        ``estimate``: the error per point is the difference from the field of the next coarser
        resolution.  Under a face load the isolated parts' potentials join the correction's (LEFM, (Q25));
        at a point force (and its images in a row) the field is NaN.  A periodic row's field is periodic
        in ``x`` (Q12); its faces' notes are those of the cell's cracks and of their images."""
        from .planefield import field_from_potentials, point_notes, with_error
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        potentials = self._potentials()

        def at(rep):
            return field_from_potentials(x, y, potentials(rep, self.zeta1, x + 1j * y), self.nu, self.far_field)
        out = at(self.rep)
        coarser = None
        if estimate and self.resolver is not None:
            coarser = at(self.resolver(self.resolution // 2 if self.model == "lefm" else self.resolution - 4))
        out = with_error(out, coarser)
        if self.face_load is not None and self.face_load.forces:      # the field is singular at a force
            forces = np.array([xf for xf, _ in self.face_load.forces])
            if self.cracks.period is None:
                at = (y == 0.0) & np.isin(x, forces)
            else:                                                       # and at its images
                turns = (x[..., None] - forces) / self.cracks.period
                at = (y == 0.0) & np.any(np.abs(turns - np.round(turns)) <= 1e-12 * (1.0 + np.abs(turns)), axis=-1)
            if at.any():
                nan = lambda v: None if v is None else np.where(at.reshape(at.shape + (1,) * (v.ndim - at.ndim)), np.nan, v)
                out = out._replace(u=nan(out.u), sigma=nan(out.sigma), deformed=nan(out.deformed),
                                   u_error=nan(out.u_error), sigma_error=nan(out.sigma_error))
        intervals = [(c.left, c.right) for c in self.cracks.cracks]
        if self.cracks.period is not None:                 # every image the points can reach
            w = self.cracks.period
            shifts = range(int(np.floor((x.min() - intervals[-1][1]) / w)), int(np.ceil((x.max() - intervals[0][0]) / w)) + 1)
            intervals = [(lo + n * w, hi + n * w) for n in shifts for lo, hi in intervals]
        return out._replace(notes=point_notes(x, y, intervals))

    def _potentials(self):
        """``(rep, zeta1, z) -> (Z, Z', W)`` of this geometry: the cracks' Cauchy integrals (Q10)-(Q11),
        or for a row the cotangent kernel's (Q12)."""
        from .collinear_field import (
            chebyshev_potentials,
            hp_potentials,
            loaded_potentials,
            row_potentials,
        )
        lefm = self.model == "lefm"
        loaded = self.face_load is not None and lefm
        if self.cracks.period is not None:
            return lambda rep, zeta1, z: row_potentials(rep, zeta1, z, lefm, loaded)
        if loaded:
            return loaded_potentials
        return chebyshev_potentials if lefm else hp_potentials

    def j_integral(self, crack: int, side: int, radius: float, points: int = 800) -> dict:
        """Rice's J on the circle of ``radius`` about one tip (``side`` 0 left, 1 right), from the
        field, and the faces' part, as :meth:`quasistatic.solution.Solution.j_integral` (docs/planefield.md,
        (F8)): ``J_bulk + gamma0 phi(r)^2 = G`` of that tip, ``phi`` at the face point ``r`` behind it.
        A left tip is taken in the mirror image ``x -> -x`` (``Z -> conj Z(-conj z)``, ``Z' -> -conj Z'``),
        where it is a right tip.  ``radius`` must stay inside the crack and the ligament ahead."""
        from .planefield import contour_j
        c = self.cracks.cracks[crack]
        ahead = self.cracks.tip_gaps(crack)[side]
        if not 0.0 < radius < min(2.0 * c.half_length, ahead):
            raise ValueError(f"radius must be in (0, {min(2.0 * c.half_length, ahead):g}) (inside the crack and the "
                             f"ligament ahead of the tip), got {radius!r}")
        if self.face_load is not None:
            self._check_free_inside(crack, side, radius)
        potentials = self._potentials()
        tip = c.right if side == 1 else c.left

        def at(z):
            if side == 1:
                return potentials(self.rep, self.zeta1, z - 1.0 + tip)
            zm = z - 1.0 - tip                                   # the mirror image's right tip at -left
            zv, dz, wv = potentials(self.rep, self.zeta1, -np.conj(zm))
            return np.conj(zv), -np.conj(dz), -np.conj(wv)
        bulk = contour_j(at, self.nu, self.far_field, radius, points)
        behind = tip - radius if side == 1 else tip + radius
        faces = self.gamma0 * float(self.slope(crack, np.array(behind))) ** 2 if self.gamma0 else 0.0
        return {"bulk": bulk, "faces": faces, "total": bulk + faces}

    def _check_free_inside(self, crack: int, side: int, radius: float) -> None:
        """J's contour must not reach the face load: the faces inside it are free (no traction term)."""
        c = self.cracks.cracks[crack]
        lo, hi = (c.right - radius, c.right) if side == 1 else (c.left, c.left + radius)
        near = self.face_load.on(Crack(0.5 * (lo + hi), 0.5 * (hi - lo)))
        if not near.empty:
            raise ValueError(f"radius = {radius:g} reaches the face load within {radius:g} of the tip: J's faces "
                             "inside the contour must be free (take a smaller radius)")

    def interpenetration(self) -> str:
        """Why an opening under tension is not physical (``u2 < 0`` somewhere), or ``""``."""
        for k in range(self.cracks.count):
            if self.pressures[k] <= 0.0 and self.face_load is None:
                continue
            x, u = self.profile(k)
            x, u = x[np.isfinite(u)], u[np.isfinite(u)]          # LEFM's opening is infinite at a force
            scale = max(float(np.abs(u).max()), 1e-300)
            if u.min() < -1e-9 * scale:
                return (f"faces of crack {k} interpenetrate: u2 = {u.min():.3e} < 0 at x = "
                        f"{x[np.argmin(u)]:+.4f}")
        return ""

    def __repr__(self) -> str:
        worst = max((t.energy_release_rate_error / max(abs(t.energy_release_rate), 1e-300) for t in self.tips),
                    default=0.0)
        return (f"<CollinearSolution {self.model} by {self.method}: {self.cracks.count} crack(s)"
                f"{'' if self.cracks.period is None else f' per period {self.cracks.period:g}'}, "
                f"resolution {self.resolution}, G to {worst:.1e} (relative), cond {self.condition_number:.1e}>")


def _regular(f, lo: float, hi: float, points=()) -> float:
    """``int_lo^hi f`` by QUADPACK (an integrable integrand; ``points`` its breakpoints inside)."""
    import warnings

    from scipy import integrate
    inside = sorted(p for p in points if lo < p < hi)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", integrate.IntegrationWarning)
        return integrate.quad(f, lo, hi, points=inside or None, limit=400, epsabs=1e-14, epsrel=1e-12)[0]


def lefm_tip_values(rep, nu: float) -> dict:
    """``K`` and ``G`` (6.4) of every tip of a :class:`~quasistatic.methods.collinear_lefm.ChebyshevCracks`."""
    out = {}
    for k, side, _ in rep.cracks.tips():
        kk = rep.stress_intensity(k, side)
        out[tip_key("K", k, side)] = kk
        out[tip_key("G", k, side)] = irwin_flux(nu, kk)
    return out


def constant_tip_values(rep, gamma0: float) -> dict:
    """``phi_tip`` and ``G = gamma0 phi_tip^2`` (E3) of every tip of a
    :class:`~quasistatic.methods.collinear_hp.HpCracks`."""
    out = {}
    for k, side, _ in rep.cracks.tips():
        phi = rep.tip_slope(k, side)
        out[tip_key("phi", k, side)] = phi
        out[tip_key("G", k, side)] = gamma0 * phi * phi
    return out


def slope_limits(rep, points) -> np.ndarray:
    """``phi = u2,1`` just left and just right of each of ``points`` (scaled body coordinates), on
    the crack whose faces hold it, as ``(points, 2)``; 0 for a point on no crack (a load there acts
    on no face).  Constant tension: ``phi`` jumps at a point force ``P`` by ``-P / gamma0`` (C1), so
    the two limits are the faces' slopes on either side of the kink (docs/collinear_loads.md (Q28)).
    ``rep`` is a :class:`~quasistatic.methods.collinear_hp.HpCracks` (continuous ``phi``: a part
    without forces in a combined load) or a
    :class:`~quasistatic.methods.collinear_hpload.LoadedHpCracks`, whose meshes have a node at every
    force of its own load."""
    pts = np.asarray(points, dtype=float).ravel()
    out = np.zeros((pts.size, 2))
    for i, x in enumerate(pts):
        for k, c in enumerate(rep.cracks.cracks):
            if c.left < x < c.right:
                out[i] = rep.slope_sides(k, x)
    return out


def cross_conjugate(rep, model: str, own, load, crack: int) -> float:
    """The work conjugate of ``load`` on crack ``crack``'s opening in the representation ``rep``,
    solved under its own load ``own`` (None: the far field), per unit factor of each: the cross work
    ``C = int p [u2] dx + sum_f P_f [u2](x_f)`` of (Q30), ``load``'s traction on ``own``'s opening.
    Betti's theorem makes it symmetric in the two loads (tested).  ``load is own`` is
    :func:`conjugate_displacement`; ``load`` None the far field's, the crack volume.  At a force of
    ``load`` where ``own`` has one too, LEFM's log-infinite opening is taken regularised as in (Q22)
    (``rep.force_openings``), which cancels from ``work - stored``; the pressures are integrated as
    there, with ``own``'s forces and breakpoints among the cuts (its opening has a logarithm or a
    kink there)."""
    if load is own:
        return conjugate_displacement(rep, model, load, crack)
    if load is None:
        return rep.crack_volume(crack)
    c = rep.cracks.cracks[crack]
    share = load.on(c)
    total = 0.0
    if share.forces:
        mine = [t for t, _ in own.on(c).forces] if own is not None else []
        regular = rep.force_openings(crack) if model == "lefm" and mine else []
        for t, p in share.forces:
            near = [i for i, tm in enumerate(mine) if abs(tm - t) <= 1e-13]
            u = (regular[near[0]] if near and model == "lefm" else
                 float(rep.opening(crack, np.array([c.centre + c.half_length * t]))[0]))
            total += 2.0 * p * u
    if share.pieces:
        g, w = np.polynomial.legendre.leggauss(WORK_POINTS)
        phi = 0.5 * math.pi * (g + 1.0)
        inside = set(load.breakpoints()) | (set(own.breakpoints()) if own is not None else set())
        cuts = sorted({c.left, c.right} | {b for b in inside if c.left < b < c.right})
        for lo, hi in itertools.pairwise(cuts):
            x = lo + (hi - lo) * 0.5 * (1.0 - np.cos(phi))
            total += 2.0 * float(np.sum(w * (hi - lo) * 0.25 * math.pi * np.sin(phi) * load.pressure(x)
                                        * rep.opening(crack, x)))
    return total


def conjugate_displacement(rep, model: str, load, crack: int) -> float:
    """:meth:`CollinearSolution.conjugate_displacement` of the representation ``rep`` (also at one
    fixed resolution, without a solution around it)."""
    if load is None:
        return rep.crack_volume(crack)
    c = rep.cracks.cracks[crack]
    share = load.on(c)
    if share.forces:
        opened = (rep.force_openings(crack) if model == "lefm" else
                  [float(rep.opening(crack, np.array([c.centre + c.half_length * t]))[0]) for t, _ in share.forces])
        return float(sum(2.0 * p * u for (_, p), u in zip(share.forces, opened, strict=True)))
    g, w = np.polynomial.legendre.leggauss(WORK_POINTS)
    phi = 0.5 * math.pi * (g + 1.0)
    cuts = sorted({c.left, c.right} | {b for b in load.breakpoints() if c.left < b < c.right})
    total = 0.0
    for lo, hi in itertools.pairwise(cuts):
        x = lo + (hi - lo) * 0.5 * (1.0 - np.cos(phi))
        total += float(np.sum(w * (hi - lo) * 0.25 * math.pi * np.sin(phi) * load.pressure(x) * rep.opening(crack, x)))
    return 2.0 * total
