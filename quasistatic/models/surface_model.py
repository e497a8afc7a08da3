"""What the driver, the results and the diagnostics ask of a surface model, in one record.

Each model module (:mod:`~quasistatic.models.lefm`, :mod:`~quasistatic.models.constant`,
:mod:`~quasistatic.models.curvature`) states its face conditions, its primary tip quantity, its
energy identity and which methods solve it, and hands them on as one :class:`SurfaceModel`;
:data:`quasistatic.models.MODELS` is the table of them.  Adding a model is writing one more such
module (the nearest one copied) and one more row of the table.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass


@dataclass(frozen=True)
class SurfaceModel:
    """One surface model of the static problem (all quantities scaled by (2.7), ``E = 1``).

    Attributes
    ----------
    name : str
        The model's name in ``solve``, scenes and histories.
    equation : str
        The dissertation's equation for it, for messages and documentation.
    primary : str or None
        The tip quantity whose accuracy ``tol`` asks for (``None``: exact, no estimate).
    methods : tuple of str
        The methods that solve it, ``auto`` first.
    body_force_methods : tuple of str
        The methods that solve it with the mutual body force of Section 3.5.
    auto_method : callable
        ``(params, formulation) -> (method, why)``: the method ``auto`` picks, and why.
    auto_body_force : str
        The method ``auto`` picks with a body force.
    face_traction : callable
        ``(params, sign, rep, x) -> (sigma12, sigma22)``: the model's face conditions on the upper
        face, from a representation ``rep`` of ``phi = u2,1``.
    tip_flux : callable
        ``(params, sign, tip_values) -> F``: the energy flux into one tip (docs/energy.md), from
        the tip quantities ``tip_slope`` and ``b0``.
    normal_faces, shear_faces : bool
        Whether the faces carry a normal (``-gamma0 u2,11``) or a shear traction.
    tol_also : tuple of str
        Tip quantities besides the primary one that ``tol`` must also hold (without a body force).
    """

    name: str
    equation: str
    primary: str | None
    methods: tuple[str, ...]
    body_force_methods: tuple[str, ...]
    auto_method: Callable[[object, str], tuple[str, str]]
    auto_body_force: str
    face_traction: Callable
    tip_flux: Callable[[object, float, Mapping], float]
    normal_faces: bool
    shear_faces: bool
    tol_also: tuple[str, ...] = ()
