"""Growth criteria: critical crack-tip stress (6.5), energy (5.25) or ``G``, Griffith (6.4).

Each criterion asks a :class:`TipState` (the static solution at one
half-length for unit scaled load, ``sigma / E = 1``) questions; the static
problem is linear in ``sigma``, so every answer at load ``sigma`` is a scaling
of the unit one and the critical load at fixed length is exact.

Dimensional conventions (the scene's units): ``sigma`` and stresses in units
of ``E``'s unit; ``a`` a length; ``gamma0``, ``rho_Gc``, ``gamma_s``, ``G`` and the
driving force are energies per area (force per length); dissipation is an
energy per unit thickness.  Energies per unit extension are *per tip* (two faces)
unless named per face.  Derivations: ``docs/energy.md``.

* ``ccts``: ``stress = "face"``: ``sigma22(1, 0) = -gamma0 u2,11(1, 0)`` (6.5), dimensionally
  ``sigma * tip_stress*``; grows when it (``tensile``) or its magnitude (``absolute``)
  reaches ``sigma_crit`` (curvature model only).  ``stress = "averaged"``: the mean of
  ``sigma22`` over the distance ``d`` ahead of the tip (far field included) reaches
  ``sigma_crit``: finite for every model (the singularity ahead is integrable); LEFM
  closed form ``sigma sqrt(2 a d + d^2) / d`` from ``sigma22 = sigma x / sqrt(x^2 - a^2)``.
* ``energy`` on LEFM and constant tension (models with a stored energy, reciprocal):
  the compliance energy release rate ``G`` (E1) against ``2 (rho_Gc + gamma_s)``, the
  resistance of (5.25) for the two faces of one tip.
* ``energy`` on the curvature model: (5.24)-(5.25) with ``j = 1`` (plane strain).  At the
  tip ``||P_k F^T nu|| = ||F e1|| = sqrt((1 + u1,1)^2 + u2,1^2)`` and
  ``gamma^ = gamma0 + gamma1 u2,11``; per face ``f = gamma^ ||F e1||`` against
  ``R = rho_Gc + gamma_s``.  ``linearisation = "first-order"`` (default) keeps
  ``f = gamma0 + gamma1 u2,11 + gamma0 u1,1`` (first order in the load, as the linear
  theory the fields come from); ``"full"`` the product as printed.  ``bulk_flux = "included"``
  (default) adds, per tip, the bulk flux (E8) into the singular tip that Lemma 2 assumes away;
  ``"omitted"`` is (5.25) as the text derives it.  The model stores no energy: this driving
  force is not backed by released elastic energy.
* ``griffith``: LEFM ``G = (1 - nu^2) K_I^2 / E``, ``K_I = sigma sqrt(pi a)`` (6.2), (6.4),
  against ``2 gamma_s``.

Driving force (the ``driving_force`` column) is per tip: ``G``, or ``2 f (+ F_bulk)`` for (5.25).
Dissipation of one increment ``da`` (5.10), (5.23) is ``int_a^{a+da} (driving - resistance) da'``
per tip, by the trapezoidal rule on the static states at ``a`` and ``a + da`` (exact for
LEFM, where ``G`` is linear in ``a``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from ..scene import STORES_ENERGY


@dataclass(frozen=True)
class TipState:
    """Unit-load (``sigma/E = 1``) tip quantities of the static solution at half-length ``a``.

    Scaled (2.7): ``t1`` tip stress / E, ``kappa1`` = ``u2,11(1)`` in units of ``1/a``,
    ``strain1`` = ``u1,1`` at the tip, ``slope1`` = ``u2,1(1)``, ``k1`` the mode-I
    intensity / (E sqrt(a)); ``g1`` the compliance energy release rate and ``f1`` the tip
    energy flux per tip / (E a); ``mean1`` the averaged stress ahead / E (``ccts``
    averaged, else 0); ``volume1`` the crack volume change ``Delta V / (a^2 sigma/E)``; ``work1``
    the work of the load, ``W / (a^2 sigma^2/E)`` (``= volume1`` under the far field);
    ``*_error`` the solver's absolute error estimates of each.
    """

    a: float
    t1: float
    kappa1: float
    strain1: float
    slope1: float
    k1: float
    kappa_error: float
    strain_error: float
    condition_number: float
    resolution: int
    method: str
    admissible: bool
    reason: str
    near_singular: bool
    g1: float = 0.0
    g_error: float = 0.0
    f1: float = 0.0
    f_error: float = 0.0
    mean1: float = 0.0
    mean_error: float = 0.0
    volume1: float = 0.0
    volume_error: float = 0.0
    min_opening1: float = 0.0
    min_opening_x: float = 0.0
    #: the work of the load on both faces ``W / (a^2 F^2 / E)`` (docs/loads.md (L14)-(L15)): ``F D``
    #: with ``D`` the load's conjugate displacement (the crack volume for the far field; regularised
    #: at LEFM's point forces), and its error estimate; NaN where not derived
    work1: float = 0.0
    work_error: float = 0.0
    #: the solver's estimate of ``t1`` where it has one (the Steigmann-Ogden faces under a face load,
    #: whose ``u2,1111(1)`` converges slower than the tip curvature); NaN: none, the solve's tol stands in
    t_error: float = math.nan
    #: the largest ``|u2,1|`` on the faces away from the tip at unit load: the kink of the faces at a
    #: wedge force of the constant model (``F / (2 gamma0)`` at the centre, (C3)); 0 where the tip's is the largest
    face_slope1: float = 0.0
    #: ``(phi(x_f-), phi(x_f+))`` at unit load at each of the run's point-force positions on the faces
    #: (:attr:`~propagate.physics.tipstates.StaticTips.kink_positions`), constant tension only: what a
    #: load of parts sums with its factors (the kink of the sum is not the sum of the kinks)
    face_sides1: tuple = ()

    def inadmissibility(self, sigma: float, E: float, shown: float | None = None) -> str:
        """Why the state is not physical *at the far-field load* ``sigma`` (dimensional), or ``""``:
        at ``sigma = 0`` the opening is zero and nothing interpenetrates; otherwise the unit-load
        reason with the opening scaled to ``sigma`` (the problem is linear in the load).  ``shown``:
        the load the message names, where it is not ``sigma`` (the lead factor of load parts)."""
        if self.admissible or sigma == 0.0:
            return ""
        label = sigma if shown is None else shown
        if self.min_opening1 < 0.0 and self.reason.startswith("faces interpenetrate: u2"):
            u2 = self.a * sigma / E * self.min_opening1
            return (f"faces interpenetrate at load {label:.6g}: u2 = {u2:.3e} < 0 at X1/a = "
                    f"{self.min_opening_x:+.4f} (linearised contact is violated)")
        return f"at load {label:.6g}: {self.reason}"


class Criterion:
    """Base: the questions the growth loop asks."""

    kind = ""

    def __init__(self, scene):
        self.scene = scene

    # ---------------------------------------------------------- energetics
    @property
    def resistance(self) -> float:
        """Resistance per tip (two faces): ``2 (rho_Gc + gamma_s)``."""
        return 2.0 * self.scene.resistance

    def surface_working(self, ts: TipState, sigma) -> float | np.ndarray:
        """(5.25) right-hand side per face, ``gamma^ ||F e1||``, in the scene's linearisation."""
        sc, s = self.scene, np.asarray(sigma, dtype=float) / self.scene.E
        if sc.linearisation == "first-order":
            f = sc.gamma0 + s * (sc.gamma1 * ts.kappa1 / ts.a + sc.gamma0 * ts.strain1)
        else:
            gamma_hat = sc.gamma0 + sc.gamma1 * ts.kappa1 * s / ts.a
            f = gamma_hat * np.hypot(1.0 + s * ts.strain1, s * ts.slope1)
        return float(f) if np.ndim(f) == 0 else f

    def release_rate(self, ts: TipState, sigma) -> float | np.ndarray:
        """Compliance ``G`` per tip (E1), ``(sigma/E)^2 g1 E a``."""
        s = np.asarray(sigma, dtype=float) / self.scene.E
        g = s * s * ts.g1 * self.scene.E * ts.a
        return float(g) if np.ndim(g) == 0 else g

    def driving_force(self, ts: TipState, sigma) -> float | np.ndarray:
        """Per tip: ``G`` where the model stores energy; else ``2 f`` of (5.25) plus, with
        ``bulk_flux = "included"`` (the default), the bulk energy flux into the tip (E8) that
        Lemma 2 assumes away (docs/dynamics.md, (D3))."""
        if self.scene.model in STORES_ENERGY:
            return self.release_rate(ts, sigma)
        f = 2.0 * self.surface_working(ts, sigma)
        if self.scene.bulk_flux == "included":
            f = f + self.energy_flux(ts, sigma)
        return float(f) if np.ndim(f) == 0 else f

    def rests_on(self, ts: TipState, sigma: float) -> dict[str, float]:
        """The quantities the decision to grow rests on, by name (a NaN among them ends the run,
        :func:`not_a_number`): the critical load, the driving force and the error estimate."""
        return {"critical load": self.critical_load(ts), "driving force": self.driving_force(ts, sigma),
                "error estimate": self.relative_error(ts, sigma)}

    def excess(self, ts: TipState, sigma) -> float | np.ndarray:
        """Driving force minus resistance, per tip per unit extension."""
        return self.driving_force(ts, sigma) - self.resistance

    def dissipation(self, ts: TipState, ts_next: TipState, sigma: float) -> float:
        """Dissipation of the increment ``a -> a + da`` at one tip: trapezoidal rule on the excess."""
        return 0.5 * (self.excess(ts, sigma) + self.excess(ts_next, sigma)) * self.scene.da

    def relative_error(self, ts: TipState, sigma: float) -> float:
        """Relative error estimate of the quantity this criterion compares (first order in the
        solver's estimates)."""
        if self.scene.model in STORES_ENERGY:
            return float(ts.g_error / abs(ts.g1)) if ts.g1 else 0.0
        sc, s = self.scene, sigma / self.scene.E
        f = abs(self.surface_working(ts, sigma))
        if sc.linearisation == "first-order":
            df = s * (sc.gamma1 / ts.a * ts.kappa_error + sc.gamma0 * ts.strain_error)
        else:
            norm = math.hypot(1.0 + s * ts.strain1, s * ts.slope1)
            gamma_hat = sc.gamma0 + sc.gamma1 * ts.kappa1 * s / ts.a
            df = (sc.gamma1 * s / ts.a * norm * ts.kappa_error
                  + abs(gamma_hat) * s * abs(1.0 + s * ts.strain1) / norm * ts.strain_error)
        if sc.bulk_flux == "included":
            f, df = abs(self.driving_force(ts, sigma)), 2.0 * df + s * s * ts.f_error * sc.E * ts.a
        return float(df / f) if f > 0 else 0.0

    # ------------------------------------------------------------- logging
    def tip_stress(self, ts: TipState, sigma: float) -> float:
        """Face-side tip stress (6.5); 0 at zero load (the limit), even where singular (LEFM)."""
        return float(sigma * ts.t1) if sigma != 0.0 else 0.0

    def energy_flux(self, ts: TipState, sigma) -> float | np.ndarray:
        """Energy flux into one tip, ``(sigma/E)^2 f1 E a`` (:attr:`quasistatic.Solution.tip_energy_flux`)."""
        s = np.asarray(sigma, dtype=float) / self.scene.E
        flux = s * s * ts.f1 * self.scene.E * ts.a
        return float(flux) if np.ndim(flux) == 0 else flux

    def intensity_ratio(self, ts: TipState) -> float:
        """``K / (sigma sqrt(pi a))`` (load-independent: the problem is linear): ``k1 / sqrt(pi)``
        with ``k1 = K / (E sqrt(a))`` at unit load; 1 for LEFM."""
        return float(ts.k1 / math.sqrt(math.pi))

    def face_slope(self, ts: TipState, sigma: float) -> float:
        """The largest ``|u2,1|`` on the faces at ``sigma`` where it is not the tip's (a wedge force's kink)."""
        return float(abs(sigma / self.scene.E) * ts.face_slope1)

    def tip_strain(self, ts: TipState, sigma: float) -> float:
        """Largest finite tip strain, ``max(|u1,1(1)|, |u2,1(1)|)`` at ``sigma``."""
        s = abs(sigma / self.scene.E)
        return float(s * max(abs(ts.strain1), abs(ts.slope1)))

    def strain(self, ts: TipState, sigma: float) -> float:
        """What ``stop.large_strain`` judges: the larger of :meth:`tip_strain` and :meth:`face_slope`."""
        return max(self.tip_strain(ts, sigma), self.face_slope(ts, sigma))

    def strain_named(self, ts: TipState, sigma: float) -> str:
        """:meth:`strain` with what it is, for the ``large_strain`` event's message."""
        tip, kink = self.tip_strain(ts, sigma), self.face_slope(ts, sigma)
        return (f"tip strain {tip:.3g}" if tip >= kink else
                f"face slope {kink:.3g} at the wedge forces (the faces' kink, docs/loads_constant.md (C1))")


class CriticalTipStress(Criterion):
    kind = "ccts"

    def compared_stress(self, ts: TipState, sigma: float) -> float:
        """The stress compared with ``sigma_crit``: (6.5) (signed or absolute) or the average ahead."""
        sc = self.scene
        if sc.stress == "averaged":
            return float(sigma * ts.mean1)
        t = self.tip_stress(ts, sigma)
        return t if sc.reading == "tensile" else abs(t)

    def relative_error(self, ts: TipState, sigma: float) -> float:
        if self.scene.stress == "averaged":
            return float(ts.mean_error / abs(ts.mean1)) if ts.mean1 else 0.0
        return float(ts.kappa_error / abs(ts.kappa1)) if ts.kappa1 else 0.0

    def holds(self, ts: TipState, sigma: float) -> bool:
        return self.compared_stress(ts, sigma) >= self.scene.sigma_crit

    def rests_on(self, ts: TipState, sigma: float) -> dict[str, float]:
        """The critical load, the compared stress and its error estimate; not the driving force,
        which the body-force model does not derive (NaN there, by design)."""
        return {"critical load": self.critical_load(ts), "tip stress": self.compared_stress(ts, sigma),
                "error estimate": self.relative_error(ts, sigma)}

    def critical_load(self, ts: TipState) -> float:
        unit = self.compared_stress(ts, 1.0)
        return self.scene.sigma_crit / unit if unit > 0 else math.inf


class EnergyInequality(Criterion):
    kind = "energy"

    def holds(self, ts: TipState, sigma: float) -> bool:
        return self.excess(ts, sigma) >= 0.0

    def critical_load(self, ts: TipState, sigma_max: float | None = None) -> float:
        """Smallest ``sigma >= 0`` with driving force = resistance: closed form for ``G`` (quadratic
        in the load) and for the first-order (5.25) without the bulk flux (affine); otherwise a
        scan and ``brentq``."""
        sc = self.scene
        if self.excess(ts, 0.0) >= 0.0:
            return 0.0
        if sc.model in STORES_ENERGY:
            return float(sc.E * math.sqrt(self.resistance / (ts.g1 * sc.E * ts.a))) if ts.g1 > 0 else math.inf
        if sc.linearisation == "first-order" and sc.bulk_flux == "omitted":
            slope = sc.gamma1 * ts.kappa1 / ts.a + sc.gamma0 * ts.strain1
            return float(sc.E * (sc.resistance - sc.gamma0) / slope) if slope > 0 else math.inf
        top = 10.0 * (sigma_max or float(np.max(sc.loads)) or sc.E)
        grid = np.linspace(0.0, top, 2001)
        hit = np.nonzero(self.excess(ts, grid) >= 0.0)[0]
        if hit.size == 0:
            return math.inf
        i = int(hit[0])
        return float(brentq(lambda s: self.excess(ts, s), grid[i - 1], grid[i], xtol=1e-15, rtol=1e-14))


class Griffith(Criterion):
    kind = "griffith"

    @property
    def resistance(self) -> float:
        return 2.0 * self.scene.gamma_s

    def relative_error(self, ts: TipState, sigma: float) -> float:
        return 0.0          # closed form

    def driving_force(self, ts: TipState, sigma) -> float:
        """The LEFM energy release rate ``G`` (6.4)."""
        return self.release_rate(ts, sigma)

    def holds(self, ts: TipState, sigma: float) -> bool:
        return self.excess(ts, sigma) >= 0.0

    def critical_load(self, ts: TipState) -> float:
        sc = self.scene
        if ts.k1 == 0.0:
            return math.inf          # a load that does not reach the tips (K = 0) grows nothing
        return float(math.sqrt(2.0 * sc.gamma_s * sc.E / ((1.0 - sc.nu**2) * ts.k1**2 * ts.a)))


def not_a_number(values: dict) -> str:
    """The message of an ``inaccurate`` event that ends a run where a criterion's quantity is NaN
    (the static solution is not a number there: parameters beyond what the solver represents, such
    as a length in metres in a nanometre scene); empty where every value is a number."""
    bad = [name for name, v in values.items() if math.isnan(v)]
    if not bad:
        return ""
    return (f"{', '.join(bad)} not a number (NaN) here: the static solution at this length is not a number "
            "(are the lengths in the scene's units?); the run stops")


def make_criterion(scene) -> Criterion:
    return {"ccts": CriticalTipStress, "energy": EnergyInequality, "griffith": Griffith}[scene.criterion](scene)
