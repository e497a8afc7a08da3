"""Static mode-I crack with surface tension at a fixed length (Sendova 2008, Chapter III).

>>> from quasistatic import solve
>>> sol = solve("curvature", nu=0.33, sigma=0.02, gamma0=0.1, gamma1=1.0)
>>> sol.tip_curvature, sol.error_estimate, sol.method, sol.resolution   # doctest: +SKIP
"""

from .parameters import FORMULATIONS, MODELS, Parameters
from .singular import determinant_sign, singular_points
from .solution import Solution
from .solve import METHODS, solve

__all__ = ["FORMULATIONS", "METHODS", "MODELS", "Parameters", "Solution", "determinant_sign", "singular_points", "solve"]
__version__ = "0.1.0"
