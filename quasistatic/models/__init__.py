"""Surface models: what each model *is*.

One module per model, holding its face and tip conditions, its parameters and their checks,
its scalings and its energy identity (the dissertation's equation numbers in each docstring):
:mod:`~quasistatic.models.lefm` (no surface), :mod:`~quasistatic.models.constant` (3.41),
:mod:`~quasistatic.models.curvature` (3.59)-(3.61), :mod:`~quasistatic.models.steigmann_ogden`
(docs/steigmann_ogden.md), :mod:`~quasistatic.models.bodyforce` (Section 3.5) and
:mod:`~quasistatic.models.perturbation` (Chapter IV); :mod:`~quasistatic.models.parameters`
holds the plane-strain constants (2.7) and the checks that every model shares.

Models import only :mod:`quasistatic.numerics` and :mod:`quasistatic.potentials`: they know no
discretisation.
"""
