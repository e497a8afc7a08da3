"""Discretisations: how a model is turned into matrices and solved at one resolution.

One module per method: the dissertation's Chebyshev-Galerkin series (3.50)-(3.52), corrected
(:mod:`~quasistatic.methods.chebyshev`), and spline collocation (3.70)-(3.72)
(:mod:`~quasistatic.methods.spline`); the enriched series (:mod:`~quasistatic.methods.enriched`);
the weighted Chebyshev basis by collocation and Petrov-Galerkin
(:mod:`~quasistatic.methods.spectral`); hp collocation for each model
(:mod:`~quasistatic.methods.hp`, :mod:`~quasistatic.methods.hpcurvature`); the same bases with the
body force of Section 3.5 (:mod:`~quasistatic.methods.bodyforce`); the Steigmann-Ogden series
(:mod:`~quasistatic.methods.steigmann_series`).

The interface.  :data:`METHODS` is the one table the adaptive driver (:func:`quasistatic.solve`)
dispatches on: a :class:`Method` per (model, method name), with the numbers the driver needs
(order of convergence, resolutions, growth of the condition number) and the module that solves.
Each such module offers

- ``discretise(params, sign, resolution[, variant][, body]) -> (representation, system)``: one
  solve at one resolution (``system`` has a ``condition_number``);
- ``tangent(rep, system, params, sign) -> representation``: the exact derivative of the discrete
  solution along the growth path (2.7), for the compliance ``G``;

and, where it has them, ``under_pressure(params, sign, resolution, pressure[, variant])`` (an even
face pressure in place of the far field), ``residual_points(resolution)`` (where the residual is checked),
``condition_factor(params)``, ``start(params, sign, tol, first, cap) -> (first, fixed)`` (the tol
loop's first resolution, or one fixed resolution), ``estimate_floor(system)``,
``unestimated(params, sign, rep)`` (why no estimate is possible), ``refuse(formulation)`` (why it
does not solve a formulation) and ``CAVEAT`` (what every solution by it is warned of; ``CAVEATS``
per variant).  A representation offers ``slope``, ``curvature``, ``shear``,
``opening``, ``crack_volume``, ``tip_slope``, ``tip_curvature`` and ``resolution``
(:mod:`quasistatic.fields`).  Adding a method is writing such a module (the nearest one copied)
and one row of :data:`METHODS`.

Methods import models and numerics, never the driver or the results; the modules load on first use.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from functools import cached_property

from ..numerics.estimates import TAIL, Ladder

#: where the residual is checked when a method names no points of its own
RESIDUAL_POINTS = (0.0, 0.3, 0.6, 0.9, 0.99)


@dataclass(frozen=True)
class Method:
    """One discretisation of one model, as the adaptive driver sees it.

    Attributes
    ----------
    name, model : str
        The method's name in ``solve`` and scenes, and the model it solves.
    module : str
        The module of :mod:`quasistatic.methods` that solves (imported on first use).
    order : int
        Algebraic order of the tip quantities in the resolution (measured, README); ``0``:
        exponential convergence; :data:`~quasistatic.numerics.estimates.TAIL`: settled geometric.
    condition_growth : int
        A healthy operator's condition number grows like ``resolution**condition_growth``.
    first, cap : int
        The tol loop's first resolution and its largest.
    default : int or None
        The fixed resolution when neither a resolution nor ``tol`` is given (None: ``tol`` mode).
    minimum, maximum : int
        The smallest and largest resolution accepted.
    step : int
        ``0``: resolutions double; else the degree steps by this (exponential convergence).
    resolution_name : str
        The argument that fixes the resolution: ``terms`` or ``nodes`` (empty: none, a closed form).
    variant : str or None
        Passed to the module's ``discretise`` where one module holds several methods.
    body_force : bool
        A discretisation of the body-force model (Section 3.5): ``discretise`` takes the body force.
    """

    name: str
    model: str
    module: str
    order: int
    condition_growth: int
    first: int
    cap: int
    default: int | None
    minimum: int
    maximum: int
    step: int = 0
    resolution_name: str = "terms"
    variant: str | None = None
    body_force: bool = False

    @cached_property
    def solver(self):
        """The module that solves (imported on first use, then kept)."""
        return importlib.import_module(f"{__name__}.{self.module}")

    def __getstate__(self) -> dict:
        """Pickled without the imported module (a worker imports it again)."""
        state = dict(self.__dict__)
        state.pop("solver", None)
        return state

    def discretise(self, params, sign: float, resolution: int, body=None) -> tuple:
        """One solve at ``resolution``: ``(representation, system)``."""
        args = (() if self.variant is None else (self.variant,)) + ((body,) if self.body_force else ())
        return self.solver.discretise(params, sign, resolution, *args)

    def under_pressure(self, params, sign: float, resolution: int, pressure):
        """The representation under an even face pressure ``p(x)`` in place of the far field (the
        problem is linear in the face tractions; Betti reciprocity, :mod:`quasistatic.reciprocity`);
        ``NotImplementedError`` for a method without it."""
        solve = self.hook("under_pressure")
        if solve is None:
            raise NotImplementedError(f"method {self.name!r} of model {self.model!r} takes no face pressure")
        return solve(params, sign, resolution, pressure, *(() if self.variant is None else (self.variant,)))

    def tangent(self, rep, system, params, sign: float):
        """``d phi / dt`` along the growth path (2.7), exact for the discrete system."""
        return self.solver.tangent(rep, system, params, sign)

    def hook(self, name: str):
        """The module's optional part of the interface ``name``, or None."""
        return getattr(self.solver, name, None)

    @property
    def ladder(self) -> Ladder:
        return Ladder(self.first, self.cap, self.minimum, self.step)

    @property
    def caveat(self) -> str:
        """What every solution by this method is warned of (empty: nothing); a module holding
        several methods keeps them per variant in ``CAVEATS``."""
        per_variant = self.hook("CAVEATS")
        if per_variant is not None:
            return per_variant.get(self.variant, "")
        return self.hook("CAVEAT") or ""

    def residual_points(self, resolution: int) -> tuple:
        """Points that are not collocation points, where the residual is checked."""
        points = self.hook("residual_points")
        return points(resolution) if points is not None else RESIDUAL_POINTS

    def condition_scale(self, params, resolution: int) -> float:
        """The condition number a healthy operator has at this resolution."""
        factor = self.hook("condition_factor")
        return float(resolution) ** self.condition_growth * (factor(params) if factor is not None else 1.0)


def _table(*rows: Method) -> dict[tuple[str, str], Method]:
    return {(m.model, m.name): m for m in rows}


#: every (model, method) that :func:`quasistatic.solve` solves without a body force
METHODS: dict[tuple[str, str], Method] = _table(
    Method("closed-form", "lefm", "closed_form", order=0, condition_growth=0, first=0, cap=0, default=0,
           minimum=0, maximum=0, resolution_name=""),
    Method("chebyshev", "constant", "chebyshev", order=2, condition_growth=1, first=64, cap=4096, default=400,
           minimum=1, maximum=4096),
    Method("spectral", "constant", "enriched", order=2, condition_growth=3, first=16, cap=1024, default=None,
           minimum=2, maximum=2048),
    Method("hp", "constant", "hp", order=TAIL, condition_growth=2, first=8, cap=48, default=None,
           minimum=2, maximum=64, step=4),
    Method("spectral", "curvature", "spectral", order=4, condition_growth=1, first=16, cap=1024, default=None,
           minimum=2, maximum=2048, variant="spectral"),
    Method("galerkin", "curvature", "spectral", order=4, condition_growth=1, first=16, cap=512, default=None,
           minimum=2, maximum=2048, variant="galerkin"),
    Method("spline", "curvature", "spline", order=1, condition_growth=3, first=16, cap=1024, default=30,
           minimum=4, maximum=2048, resolution_name="nodes"),
    Method("hp", "curvature", "hpcurvature", order=0, condition_growth=2, first=8, cap=48, default=None,
           minimum=2, maximum=64, step=4),
)

#: every (model, method) with the mutual body force of Section 3.5 (:mod:`quasistatic.models.bodyforce`);
#: ``weighted`` is the square-root weighted basis of (3.108) without surface tension
BODY_FORCE_METHODS: dict[tuple[str, str], Method] = _table(
    Method("weighted", "lefm", "bodyforce", order=4, condition_growth=1, first=8, cap=1024, default=None,
           minimum=1, maximum=2048, variant="weighted", body_force=True),
    Method("spectral", "constant", "bodyforce", order=2, condition_growth=3, first=16, cap=1024, default=None,
           minimum=2, maximum=2048, variant="enriched", body_force=True),
    Method("chebyshev", "constant", "bodyforce", order=2, condition_growth=1, first=64, cap=4096, default=400,
           minimum=1, maximum=4096, variant="chebyshev", body_force=True),
    Method("spectral", "curvature", "bodyforce", order=4, condition_growth=1, first=16, cap=1024, default=None,
           minimum=2, maximum=2048, variant="spectral", body_force=True),
    Method("galerkin", "curvature", "bodyforce", order=4, condition_growth=1, first=16, cap=512, default=None,
           minimum=2, maximum=2048, variant="galerkin", body_force=True),
)

__all__ = ["BODY_FORCE_METHODS", "METHODS", "RESIDUAL_POINTS", "Method"]
