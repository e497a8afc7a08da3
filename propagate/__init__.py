"""Crack growth over an evolving reference configuration (Sendova 2008, Chapters V-VI).

>>> from propagate import simulate
>>> history = simulate("runs/nano_ccts.toml")          # doctest: +SKIP
>>> history.summary()["initiation_load"]               # doctest: +SKIP
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .version import __version__

if TYPE_CHECKING:
    from .files.history import History


def simulate(scene, **kwargs) -> History:
    """Run a scene (a :class:`propagate.scene.Scene` or a scene file); see :func:`propagate.drivers.run.simulate`.
    ``out=`` follows the command line's rules (an ``.h5`` file; an existing one only with ``force=True``),
    with a ``ValueError`` that says so."""
    from .drivers.run import simulate as _simulate
    out = kwargs.get("out")
    if out is not None:
        import os

        from .files.outputs import history_output_problem
        problem = history_output_problem(os.fspath(out), kwargs.get("force", False), label="out =")
        if problem:
            raise ValueError(problem)
        kwargs["out"] = os.fspath(out)
    return _simulate(scene, **kwargs)


def __getattr__(name: str):
    """``propagate.Simulation`` (:class:`propagate.simulation.Simulation`), imported on first use."""
    if name == "Simulation":
        from .simulation import Simulation
        return Simulation
    raise AttributeError(f"module 'propagate' has no attribute {name!r}")


__all__ = ["Simulation", "__version__", "simulate"]
