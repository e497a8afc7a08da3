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
    """Run a scene (a :class:`propagate.scene.Scene` or a scene file); see :func:`propagate.drivers.run.simulate`."""
    from .drivers.run import simulate as _simulate
    return _simulate(scene, **kwargs)


__all__ = ["__version__", "simulate"]
