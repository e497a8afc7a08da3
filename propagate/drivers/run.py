"""Run a scene to a history: pick the driver for the scene's mode, write where asked, resume.

:data:`DRIVERS` is the one table of the drivers by ``dynamics.mode``: the load-level loop
(:class:`~propagate.drivers.levels.QuasiStaticSimulation`) and the time integrator
(:class:`~propagate.drivers.dynamic.DynamicSimulation`).  Both offer ``check``, ``axes``,
``state_from``, ``resume_from``, ``run`` and ``finish``, which :func:`drive` asks for.
"""

from __future__ import annotations

import logging
import os

import numpy as np

from ..files.history import (
    DYNAMIC_DISSIPATION_FROM,
    FORMAT_VERSION,
    HDF5Writer,
    History,
    HistoryError,
    MemoryWriter,
    load,
    step_fields,
)
from ..files.tee import TeeWriter
from .collinear import CollinearSimulation
from .collinear_dynamic import CollinearDynamicSimulation
from .dynamic import DynamicSimulation
from .levels import QuasiStaticSimulation

log = logging.getLogger(__name__)

#: the driver of each ``dynamics.mode``
DRIVERS = {"quasi-static": QuasiStaticSimulation, "dynamic": DynamicSimulation}


def driver_for(scene):
    """The driver of ``scene``: :data:`DRIVERS` by its mode, or the several-crack loop
    (:class:`~propagate.drivers.collinear.CollinearSimulation`, in time
    :class:`~propagate.drivers.collinear_dynamic.CollinearDynamicSimulation`) for a ``[[crack]]`` list
    or a row."""
    if scene.layout is not None:
        return CollinearDynamicSimulation if scene.mode == "dynamic" else CollinearSimulation
    return DRIVERS[scene.mode]


def simulate(scene, *, progress: bool = False, out: str | None = None, force: bool = False,
             observers=(), flush: tuple | None = None) -> History:
    """Run ``scene`` (a :class:`propagate.scene.Scene`, or the path of a scene file); return
    its :class:`History`.  A scene with ``dynamics.mode = "dynamic"`` runs the time-dependent
    driver (:mod:`propagate.drivers.dynamic`), otherwise the quasi-static loop
    (:mod:`propagate.drivers.levels`): :data:`DRIVERS`.

    With ``out`` the history is written to that HDF5 file as the run goes
    (:class:`propagate.files.history.HDF5Writer`; ``force`` to replace an existing file)
    and read back from it at the end.  ``observers`` (e.g. a
    :class:`propagate.views.replay.RerunLogger`) receive every step and event too.
    """
    if isinstance(scene, (str, os.PathLike)):
        from ..scene import load_scene
        scene = load_scene(os.fspath(scene))
    return drive(driver_for(scene), scene, out=out, force=force, progress=progress, observers=observers,
                 flush=flush)


def drive(driver, scene, *, out: str | None = None, force: bool = False, resumed: History | None = None,
          progress: bool = False, observers=(), flush: tuple | None = None, lock=None) -> History:
    """Run ``driver(scene, writer)`` (:class:`~propagate.drivers.levels.QuasiStaticSimulation` or
    :class:`propagate.drivers.dynamic.DynamicSimulation`) to its end, writing to ``out`` (or memory) and
    to ``observers``; with ``resumed`` (the history stored in ``out``) continue it from its last
    complete row.  Both drivers offer ``check``, ``axes``, ``state_from``, ``resume_from``,
    ``run`` and ``finish``.  ``flush = (steps, seconds)`` overrides the scene's write batching
    (``output.flush_steps``, ``output.flush_seconds``).  ``lock``: the writer lock of ``out``, held
    by the caller (a resume takes it before it reads the file)."""
    from ..scene import check_text
    check_text(scene)
    for note in scene.notes:
        log.info(note)
    steps, seconds = flush or (None, None)
    base = HDF5Writer(out, force=force, resume=resumed is not None,
                      flush_steps=steps or scene.flush_steps,
                      flush_seconds=seconds or scene.flush_seconds, lock=lock) if out else MemoryWriter()
    writer = TeeWriter(base, *observers) if observers else base
    sim = driver(scene, writer)
    sim.check()
    st = sim.state_from(resumed) if resumed is not None else None
    writer.start(scene, sim.axes())
    if resumed is not None:
        sim.resume_from(resumed)
    try:
        if st is None or not st.done:
            st = sim.run(st, progress=progress)
    finally:
        writer.close()
    hist = load(out) if out else base.history(scene.text)
    sim.finish(hist, st)
    return hist


def _check_levels(s: dict, scene, problems: list) -> None:
    k = s["load_index"]
    if np.any((k < 0) | (k >= len(scene.loads))) or not np.array_equal(s["load"], scene.loads[np.clip(k, 0, None)
                                                                                              % len(scene.loads)]):
        problems.append("the stored loads are not the scene's load levels")


def _check_collinear_rows(hist: History, scene, problems: list) -> None:
    """Several cracks: the load levels, and the tips where ``X0 -+ advances da`` puts them."""
    s = hist.steps
    if scene.mode == "dynamic":
        return                               # the times are checked as for one crack; no da here
    _check_levels(s, scene, problems)
    lay = scene.layout
    if s["tip_position"].shape[1] != 2 * lay.count:
        problems.append(f"the stored rows hold {s['tip_position'].shape[1]} tips, the scene's layout {2 * lay.count}")
        return
    x0 = np.array([c + side * a for c, a in zip(lay.centres, lay.a0s, strict=True) for side in (-1.0, 1.0)])
    pos = x0 + np.tile([-1.0, 1.0], lay.count) * s["tip_advances"] * np.repeat(np.asarray(lay.das, float), 2)
    stored = s["tip_position"]
    if not np.array_equal(np.where(s["tip_active"] == 1, pos, np.nan), stored, equal_nan=True):
        problems.append("the stored tip positions are not X0 -+ advances da of the scene's cracks")


def _check_rows(hist: History, scene, path: str) -> None:
    """The stored rows must be those of the stored scene (a crafted or mixed-up file is refused)."""
    s, n = hist.steps, len(hist)
    if not n:
        return
    problems = []
    if scene.layout is not None:
        _check_collinear_rows(hist, scene, problems)
    elif s["half_length"][0] != scene.a0:
        problems.append(f"the first half-length {s['half_length'][0]!r} is not crack.a0 = {scene.a0!r}")
    if scene.mode == "dynamic":
        # every row but an ended run's last is at an output time of the scene (dynamics.outputs and
        # the load history's span set them), bit for bit
        times = np.linspace(scene.load_history.start, scene.load_history.end, scene.dynamics.outputs)
        on_grid = n - 1 if bool(s["ended"][-1]) else n
        if s["time"][0] != scene.load_history.start:
            problems.append("the first time is not the start of the load history")
        elif n > scene.dynamics.outputs or not np.array_equal(s["time"][:on_grid], times[:on_grid]):
            problems.append("the stored times are not the scene's output times (dynamics.outputs, load.times, "
                            "load.duration)")
    elif scene.layout is None:
        _check_levels(s, scene, problems)
        if not np.array_equal(s["half_length"], scene.a0 + s["advances"] * scene.da):
            problems.append("the stored half-lengths are not a0 + advances da")
    if not np.array_equal(s["step"], np.arange(n)):
        problems.append("the step numbers are not 0, 1, 2, ...")
    if hist.profiles["x"].size != scene.profile_points:
        problems.append(f"the stored profiles have {hist.profiles['x'].size} points, output.profile_points = "
                        f"{scene.profile_points}")
    if problems:
        raise HistoryError(f"{path}: its rows disagree with its scene ({problems[0]}); nothing was changed")


def resume(path: str, *, progress: bool = False, observers=(), flush: tuple | None = None) -> History:
    """Continue the run stored in ``path`` from its last complete step.

    The writer lock is taken before the file is read and held to the end: a resume started while
    the run on ``path`` is live is refused (:class:`~propagate.files.locking.FileLocked`), and one
    that starts as that run finishes reads the finished file, not the state before its last rows."""
    from ..files.locking import WriterLock
    from ..scene import parse_scene
    if not os.path.isfile(path):
        load(path)                        # the HistoryError that names what is wrong with the path
    lock = WriterLock(path)
    lock.acquire()
    try:
        hist = load(path)
        scene = parse_scene(hist.scene_text, source=path)
        version = int(hist.meta.get("format_version", FORMAT_VERSION))
        if scene.mode == "dynamic" and len(hist) and version < DYNAMIC_DISSIPATION_FROM:
            raise HistoryError(f"{path}: a dynamic history of format_version {version}, whose dissipation columns "
                               "held (released - surface) / 2; these now hold the (5.10) dissipation: run the "
                               "scene again (nothing was changed)")
        columns = step_fields(scene)
        missing = [k for k in columns if k not in hist.steps]
        if missing:
            raise HistoryError(f"{path}: the column /steps/{missing[0]} is missing, so the rows cannot be "
                               "continued (nothing was changed)")
        _check_rows(hist, scene, path)
        return drive(driver_for(scene), scene, out=path, resumed=hist, progress=progress, observers=observers,
                     flush=flush, lock=lock)
    finally:
        lock.release()
