"""A run as one Python object (in the manner of PyBaMM's ``Simulation``): what it is (a
:class:`~propagate.scene.Scene`), run by the driver its mode names, with its
:class:`~propagate.files.history.History` and figures to ask for afterwards.

>>> from propagate import Simulation
>>> sim = Simulation("runs/wedge_lefm.toml")                  # doctest: +SKIP
>>> sim.run()                                                # doctest: +SKIP
>>> sim.history.first_event("initiation").load               # doctest: +SKIP
>>> figure = sim.plot("r_curve")                             # doctest: +SKIP
"""

from __future__ import annotations

import os

from .files.history import History
from .files.outputs import history_output_problem
from .scene import Scene, load_scene


class Simulation:
    """A scene and its run.

    Parameters
    ----------
    scene : Scene, str, os.PathLike or dict
        A validated scene, the path of a scene file, or a dict shaped like the file (sections as
        sub-dicts; Python or numpy numbers).
    **changes
        Sections to change, as for :meth:`Scene.replace`: ``Simulation("s.toml", surface={"gamma0": 0.2})``.
    """

    def __init__(self, scene: Scene | str | os.PathLike | dict, **changes):
        if isinstance(scene, (str, os.PathLike)):
            scene = load_scene(os.fspath(scene))
        elif isinstance(scene, dict):
            scene = Scene.from_dict(scene, source="Simulation(dict)")
        elif not isinstance(scene, Scene):
            raise TypeError(f"Simulation takes a Scene, a scene file or a dict, got {type(scene).__name__}")
        self.scene = scene.replace(**changes) if changes else scene
        self._history: History | None = None

    def run(self, out: str | os.PathLike | None = None, *, force: bool = False, progress: bool = False,
            flush: tuple | None = None) -> History:
        """Run the scene to its end and keep the history (:attr:`history`), written as it goes to
        ``out`` (an ``.h5`` or ``.hdf5`` file; an existing one is replaced only with ``force=True``)."""
        from .drivers.run import simulate
        path = None
        if out is not None:
            path = os.fspath(out)
            problem = history_output_problem(path, force, label="out =", force_hint="force=True")
            if problem:
                raise ValueError(problem)
        self._history = simulate(self.scene, out=path, force=force, progress=progress, flush=flush)
        return self._history

    @property
    def history(self) -> History:
        """The history of the last :meth:`run`."""
        if self._history is None:
            raise RuntimeError("this Simulation has not been run yet: call .run() first")
        return self._history

    def field(self, step: int = -1, extent: float = 3.0, points: int = 200):
        """The displacement and stress of stored step ``step`` on a grid around the crack, as an
        ``xarray.Dataset`` in the scene's units with ``x``, ``y`` dimensions (what ``propagate field
        --netcdf`` writes): the static problem of that step solved again and its plane field
        (:mod:`propagate.views.bodyfield`, docs/planefield.md, docs/collinear.md (Q10)-(Q12)); LEFM and
        the constant model, one crack, several, or a periodic row."""
        from .views import bodyfield
        hist = self.history
        if not -len(hist) <= step < len(hist):
            raise IndexError(f"step {step}: the history holds steps 0..{len(hist) - 1}")
        row = step % len(hist)
        a, load = float(hist.steps["half_length"][row]), float(hist.steps["load"][row])
        values = bodyfield.evaluate_step(self.scene, hist.steps, row, extent, points)
        sol = values["solution"]
        units = {"length": self.scene.units["length"], "stress": self.scene.units["stress"]}
        return bodyfield.to_xarray(values, units, {"step": row, "half_length": a, "load": load, "model": self.scene.model,
                                                   "method": sol.method, "resolution": sol.resolution})

    def plot(self, kind: str | None = None):
        """The run's figures as matplotlib figures (the ones ``propagate plot`` writes), a dict by
        name; with ``kind`` (e.g. ``"r_curve"``, ``"half_length"``, ``"profiles"``) that one figure."""
        from .views.plots import history_figures
        figures = history_figures(self.history, gamma1=self.scene.gamma1, title=self.scene.name)
        if kind is None:
            return figures
        if kind not in figures:
            raise ValueError(f"kind must be one of {', '.join(sorted(figures))}; got {kind!r}")
        return figures[kind]

    def __repr__(self) -> str:
        ran = "not run" if self._history is None else f"{len(self._history)} steps"
        return (f"Simulation({self.scene.name or 'unnamed'!r}, mode={self.scene.mode!r}, model={self.scene.model!r}, "
                f"criterion={self.scene.criterion!r}, {ran})")
