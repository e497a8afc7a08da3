"""Discretisations: how a model is turned into matrices and solved at one resolution.

One module per method: the dissertation's Chebyshev-Galerkin series (3.50)-(3.52)
(:mod:`~quasistatic.methods.chebyshev`) and spline collocation (3.70)-(3.72)
(:mod:`~quasistatic.methods.spline`), the enriched series (:mod:`~quasistatic.methods.enriched`),
the weighted Chebyshev basis by collocation and Petrov-Galerkin
(:mod:`~quasistatic.methods.spectral`), hp collocation for each model
(:mod:`~quasistatic.methods.hp`, :mod:`~quasistatic.methods.hpcurvature`).

Methods import models and numerics, never the driver or the results.
"""
