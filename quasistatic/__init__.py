"""Static mode-I crack with surface tension at a fixed length (Sendova 2008, Chapter III).

>>> from quasistatic import solve
>>> sol = solve("curvature", nu=0.33, sigma=0.02, gamma0=0.1, gamma1=1.0)
>>> sol.tip_curvature, sol.error_estimate, sol.method, sol.resolution   # doctest: +SKIP

The names below load their modules on first use (PEP 562), so that importing a small part
(``quasistatic.numerics.blas`` before numpy, the command line's start-up) does not import them all.
"""

from __future__ import annotations

import importlib
import sys
import types
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from .models.parameters import FORMULATIONS, MODELS, Parameters
    from .singular import determinant_sign, singular_points
    from .solution import Solution, SolutionWarning
    from .solve import METHODS, solve

_WHERE = {"FORMULATIONS": "models.parameters", "MODELS": "models.parameters", "Parameters": "models.parameters",
          "determinant_sign": "singular", "singular_points": "singular", "Solution": "solution",
          "SolutionWarning": "solution",
          "METHODS": "solve", "solve": "solve"}

__all__ = ["FORMULATIONS", "METHODS", "MODELS", "Parameters", "Solution", "SolutionWarning", "determinant_sign",
           "singular_points", "solve"]
__version__ = "0.1.0"


def __getattr__(name: str):
    if name in _WHERE:
        value = getattr(importlib.import_module(f".{_WHERE[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(list(globals()) + __all__)


class _Package(types.ModuleType):
    """``quasistatic.solve`` is the function even after ``quasistatic.solve`` the submodule was
    imported (the import system binds a submodule to its package's attribute of the same name;
    with lazy names that would shadow the function)."""

    @property
    def solve(self):
        return importlib.import_module(".solve", __name__).solve

    @solve.setter
    def solve(self, value) -> None:
        """The import system's binding of the submodule: ignored (it stays in ``sys.modules``)."""


sys.modules[__name__].__class__ = _Package
