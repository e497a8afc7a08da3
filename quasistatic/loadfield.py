"""LEFM under a face load: the field in the plane of one crack, from the closed-form potentials of
:mod:`quasistatic.loadpotentials` (issue 28; docs/planefield.md (F16)-(F18)).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import planefield
from .loadpotentials import SERIES_BELOW, face_load_potentials
from .loads import FaceLoad

__all__ = ["SERIES_BELOW", "FaceLoadedGriffith", "face_load_potentials"]


@dataclass(frozen=True)
class FaceLoadedGriffith:
    """LEFM on the unit crack (2.7) under a face load: ``factor`` (scaled, ``sigma* = scale F / E``)
    times the scaled pattern ``load``; the closed forms of docs/loads.md and the field (F16)-(F18).
    The remote pattern is the far field ``sigma22 = factor`` with free faces (Griffith)."""

    nu: float
    load: FaceLoad
    factor: float
    model: str = "lefm"
    method: str = "closed-form"
    resolution: int = 0

    @property
    def stress_intensity(self) -> float:
        """``K / (E sqrt(a))``: ``factor k1`` (L1)-(L4)."""
        return self.factor * self.load.k1(1.0)

    @property
    def energy_release_rate(self) -> float:
        """Irwin's ``(1 - nu^2) K^2`` per tip, units ``E a``."""
        return (1.0 - self.nu**2) * self.stress_intensity**2

    def opening(self, x) -> np.ndarray:
        """``u2`` of the upper face (L5)-(L7)."""
        return self.factor * self.load.opening(1.0, x, self.nu)

    def field(self, x, y, estimate: bool = True) -> planefield.PlaneField:
        """Displacement and stress in the plane, as :meth:`quasistatic.Solution.field`: exact
        closed forms (the estimate is zero); no far field.  Points on a face are the upper face's
        limit; at a point force the field is singular (NaN)."""
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        z = planefield.points(x, y)
        if self.load.kind == "remote":
            pots = planefield.griffith_potentials(self.factor, z)
        else:
            pots = self._potentials(x.ravel(), y.ravel(), z.ravel())
        return planefield.with_error(planefield.field_from_potentials(x, y, pots, self.nu, self._far), None)

    def _potentials(self, x: np.ndarray, y: np.ndarray, z: np.ndarray) -> tuple:
        """(F16)-(F18) off the faces; on a face (``y = 0``, ``|x| < 1``) the upper face's limits from
        the face data, where the closed forms' logarithms meet their branch point: ``Re Z = -p``,
        ``W = 2 mu u1 / (1 - 2 nu) + i zeta1 u2`` ((F2) at ``y = 0``; ``u1`` (L11), ``u2`` (L5)-(L7)),
        and ``Z'`` (multiplied by ``y = 0``) none.  At a point force: NaN."""
        face = (y == 0.0) & (np.abs(x) < 1.0)
        big_z, d_z, w = (np.full(z.shape, np.nan + 0j) for _ in range(3))
        off = face_load_potentials(self.load, self.factor, z[~face])
        big_z[~face], d_z[~face], w[~face] = off
        xf = x[face]
        forces = self.load.point_forces(1.0)
        if forces:
            pressure = np.where(np.isin(np.abs(xf), [t for t, _ in forces]), np.nan, 0.0)
        else:
            pressure = self.factor * self.load.pressure(1.0, xf)
        nu = self.nu
        mu, zeta1 = 1.0 / (2.0 * (1.0 + nu)), 1.0 / (2.0 * (1.0 - nu * nu))
        u1 = self.factor * self.load.face_u1(1.0, xf, nu)
        u2 = self.factor * self.load.opening(1.0, xf, nu)
        big_z[face] = -pressure + 0j
        d_z[face] = 0.0
        with np.errstate(invalid="ignore"):                   # the opening is log-infinite at a force
            w[face] = 2.0 * mu * u1 / (1.0 - 2.0 * nu) + 1j * zeta1 * u2
        return big_z, d_z, w

    @property
    def _far(self) -> float:
        """The far field: ``factor`` for the remote pattern (whose faces are then free), else none."""
        return self.factor if self.load.kind == "remote" else 0.0

    def j_integral(self, radius: float, points: int = 800, estimate: bool = True) -> dict:
        """Rice's J on the circle of ``radius`` about the tip, which must not reach the load (the faces
        inside it are free): ``G``."""
        planefield.check_contour(self.load, radius)
        bulk = planefield.contour_j(lambda z: face_load_potentials(self.load, self.factor, z), self.nu, self._far,
                                    radius, points)
        return {"bulk": bulk, "faces": 0.0, "total": bulk} | ({"error": 0.0} if estimate else {})
