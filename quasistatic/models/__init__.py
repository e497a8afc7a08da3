"""Surface models: what each model *is*.

One module per model, holding its face and tip conditions, its parameters and their checks,
its scalings and its energy identity (the dissertation's equation numbers in each docstring):
:mod:`~quasistatic.models.lefm` (no surface), :mod:`~quasistatic.models.constant` (3.41),
:mod:`~quasistatic.models.curvature` (3.59)-(3.61), :mod:`~quasistatic.models.steigmann_ogden`
(docs/steigmann_ogden.md), :mod:`~quasistatic.models.bodyforce` (Section 3.5) and
:mod:`~quasistatic.models.perturbation` (Chapter IV); :mod:`~quasistatic.models.parameters`
holds the plane-strain constants (2.7) and the checks that every model shares, and
:mod:`~quasistatic.models.compliance` the compliance identity (E1) they share.

:data:`MODELS` is the one table of the models that :func:`quasistatic.solve` dispatches on, each a
:class:`~quasistatic.models.surface_model.SurfaceModel`.  Models import only
:mod:`quasistatic.numerics` and :mod:`quasistatic.potentials`: they know no discretisation.
"""

from . import constant, curvature, lefm
from .surface_model import SurfaceModel

MODELS: dict[str, SurfaceModel] = {m.name: m for m in (lefm.MODEL, constant.MODEL, curvature.MODEL)}

__all__ = ["MODELS", "SurfaceModel"]
