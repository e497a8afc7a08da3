"""rerun recordings of a growth run: crack faces, tips, stress ahead, scalar histories, events.

Entities (rerun-sdk 0.41):

* ``crack/upper``, ``crack/lower`` — ``LineStrips2D`` of the current faces
  ``(x1, +-u2 * exaggeration)``, dimensional;
* ``crack/tips`` — ``Points2D`` at the current tips;
* several cracks (issue 27): ``crack/upper``, ``crack/lower`` hold one strip per crack, ``crack/tips``
  every tip, and ``history/tip_release_rate/<slot>`` each tip's ``G``; their stress maps lie on one
  grid over every tip of the run;
* ``stress/ahead`` — ``BarChart`` of ``sigma22`` against the distance ahead of the right
  tip (dimensional abscissa and bar widths), shown in a bar-chart view with axes;
* ``history/<quantity>`` — ``Scalars`` of :data:`SCALARS` (the load among them, as a series);
* ``events`` — ``TextLog``;
* ``crack/exaggeration``, ``scene`` — static ``TextDocument`` of the vertical factor and
  the scene text.

Timelines: ``step`` (sequence; the one the blueprint's time panel shows).  Replays carry no
wall-clock ``log_time``.  Dynamic runs add ``time`` (a duration timeline in the scene's time
unit), ``history/speed_ratio`` (``v / c_R``) and ``energy/<term>`` (the budget (D13)).
``run --rerun`` and ``replay`` pick the same default exaggeration, from the scene
(:func:`scene_exaggeration`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    import rerun.blueprint as rrb

SCALARS = ("half_length", "load", "critical_load", "driving_force", "tip_stress", "dissipation_total",
           "tip_energy_flux")
#: dynamic runs add the speed and the energy budget (docs/dynamics.md)
DYNAMIC_SCALARS = ("speed_ratio", "work", "stored", "surface_energy", "kinetic_energy", "radiated", "dissipated",
                   "budget_residual")


def blueprint(exaggeration: float, dynamic: bool = False, stress_map: bool = False) -> rrb.Blueprint:
    """The crack view beside the scalar plots, events below (dynamic runs: speed and energy too;
    with ``stress_map`` the sigma22 map of each step beside the faces)."""
    import rerun.blueprint as rrb
    views = [rrb.TimeSeriesView(origin=f"history/{k}", name=k) for k in SCALARS]
    if dynamic:
        views += [rrb.TimeSeriesView(origin="history/speed_ratio", name="v / c_R"),
                  rrb.TimeSeriesView(origin="energy", name="energy budget (body)")]
    return rrb.Blueprint(
        rrb.Vertical(
            rrb.Horizontal(
                rrb.Spatial2DView(origin="crack", name=f"crack faces (vertical x{exaggeration:g})"),
                *([rrb.Spatial2DView(origin="field", name="sigma22 about the crack (colour scale of the run)")]
                  if stress_map else []),
                rrb.Vertical(*views),
                column_shares=[3, 3, 2] if stress_map else [3, 2]),
            rrb.Horizontal(rrb.BarChartView(origin="stress", name="sigma22 against the distance ahead of the tip"),
                           rrb.TextLogView(origin="events", name="events"),
                           rrb.TextDocumentView(origin="scene", name="scene")),
            row_shares=[3, 1]),
        rrb.TimePanel(timeline="step"),
        collapse_panels=True)


class RerunLogger:
    """Logs steps and events to a rerun recording saved at ``path`` (an observer of the loop).

    ``live``: the recording streams into ``path`` as the run goes (a viewer can follow it).
    Otherwise (a replay) it is encoded in memory and written at :meth:`close`, whole or not at
    all (:func:`propagate.files.outputs.write_bytes_whole`): a full disk leaves no partial file.
    """

    def __init__(self, path: str, exaggeration: float = 1.0, application_id: str = "nanofracture",
                 dynamic: bool = False, wall_clock: bool = True, live: bool = True, stress_map: bool = False):
        import os
        # rerun's file writer reports a failed write by logging (to the terminal) and then by
        # raising at the flush: the failure is reported once, as one line, by close()
        os.environ.setdefault("RUST_LOG", "off")
        import rerun as rr
        self.rr = rr
        self.path = path
        self.exaggeration = float(exaggeration)
        self.rec = rr.RecordingStream(application_id)
        self.rec.set_log_time_enabled(wall_clock)
        layout = blueprint(self.exaggeration, dynamic, stress_map)
        if live:
            self.stream = None
            _check_room(path)
            self.rec.save(path, default_blueprint=layout)
        else:
            self.stream = self.rec.binary_stream()
            self.rec.send_blueprint(layout, make_active=False, make_default=True)
        self.axes = None

    def start(self, scene, axes: dict) -> None:
        rr = self.rr
        self.axes = axes
        self.rec.log("crack/exaggeration", rr.TextDocument(
            f"Vertical exaggeration of the crack faces: x{self.exaggeration:g} "
            "(openings are tiny next to the crack length)."), static=True)
        if scene is not None:
            self.rec.log("scene", rr.TextDocument(scene.text), static=True)

    def _time(self, row: dict) -> None:
        self.rec.set_time("step", sequence=int(row["step"]))
        if "time" in row:
            self.rec.set_time("time", duration=float(row["time"]))

    def _cracks(self, row: dict, profile: dict) -> None:
        """Several cracks (issue 27): every active crack's faces in one strip set, all active tips,
        and each tip's ``G`` as ``history/tip_release_rate/<slot>``."""
        rr = self.rr
        x1, u2 = np.asarray(profile["crack_x1"]), np.asarray(profile["crack_opening"]) * self.exaggeration
        live = [c for c in range(x1.shape[0]) if np.all(np.isfinite(x1[c]))]
        self.rec.log("crack/upper", rr.LineStrips2D([np.c_[x1[c], u2[c]] for c in live], colors=[[66, 135, 245]]))
        self.rec.log("crack/lower", rr.LineStrips2D([np.c_[x1[c], -u2[c]] for c in live], colors=[[245, 100, 66]]))
        tips = np.asarray(row["tip_position"], float)
        tips = tips[np.isfinite(tips)]
        span = float(np.ptp(tips)) if tips.size > 1 else 1.0
        self.rec.log("crack/tips", rr.Points2D(np.c_[tips, np.zeros_like(tips)], radii=[0.004 * span]))
        for i, g in enumerate(np.asarray(row["tip_release_rate"], float)):
            if np.isfinite(g):
                self.rec.log(f"history/tip_release_rate/{i}", rr.Scalars(float(g)))
        for k in SCALARS:
            if k in row:
                self.rec.log(f"history/{k}", rr.Scalars(float(row[k])))

    def step(self, row: dict, profile: dict) -> None:
        rr = self.rr
        self._time(row)
        if "crack_opening" in profile:
            self._cracks(row, profile)
            return
        x1 = np.asarray(profile["face_x1"])
        u2 = np.asarray(profile["opening"]) * self.exaggeration
        self.rec.log("crack/upper", rr.LineStrips2D([np.c_[x1, u2]], colors=[[66, 135, 245]]))
        self.rec.log("crack/lower", rr.LineStrips2D([np.c_[x1, -u2]], colors=[[245, 100, 66]]))
        self.rec.log("crack/tips", rr.Points2D([[x1[0], 0.0], [x1[-1], 0.0]], radii=[0.004 * x1[-1]]))
        r = np.asarray(self.axes["ahead_r"]) * float(row["half_length"])
        edges = np.concatenate([[r[0] - 0.5 * (r[1] - r[0])], 0.5 * (r[1:] + r[:-1]), [r[-1] + 0.5 * (r[-1] - r[-2])]])
        self.rec.log("stress/ahead", rr.BarChart(np.asarray(profile["stress_ahead"], dtype=float), abscissa=r,
                                                 widths=np.diff(edges)))
        for k in SCALARS:
            self.rec.log(f"history/{k}", rr.Scalars(float(row[k])))
        if "time" in row:
            self.rec.log("history/speed_ratio", rr.Scalars(float(row["speed_ratio"])))
            for k in DYNAMIC_SCALARS[1:]:
                value = float(row[k])
                if np.isfinite(value):
                    self.rec.log(f"energy/{k}", rr.Scalars(value))

    def event(self, ev) -> None:
        self.rec.set_time("step", sequence=int(ev.step))
        if not np.isnan(getattr(ev, "time", np.nan)):
            self.rec.set_time("time", duration=float(ev.time))
        self.rec.log("events", self.rr.TextLog(f"{ev.kind}: a = {ev.half_length:.6g}, load = {ev.load:.6g}; "
                                               f"{ev.message}"))

    def close(self) -> None:
        if self.stream is not None:
            self.rec.flush()
            # one read of the whole stream (reads in pieces do not concatenate to a valid file)
            from ..files.outputs import write_bytes_whole
            data = self.stream.read() or b""
            self.rec.disconnect()
            write_bytes_whole(self.path, [data, self.stream.read(flush=False) or b""])
            return
        try:
            # rerun-sdk 0.41's flush waits for ever once its file writer has died (a full disk):
            # bounded, and a writer that does not answer counts as failed
            self.rec.flush(timeout_sec=FLUSH_TIMEOUT)
        except RuntimeError as exc:          # the file writer stopped: a full disk, mostly
            _discard_partial(self.path, exc)
        self.rec.disconnect()


#: seconds a live recording's final flush may take before its writer counts as failed
FLUSH_TIMEOUT = 30.0

#: free space a live recording needs before rerun's file writer starts: rerun-sdk 0.41's ``save``
#: never returns when its first write fails (measured on a tmpfs with 4 KiB and 40 KiB free)
LIVE_START_ROOM = 2**22


def _check_room(path: str) -> None:
    """Refuse (ENOSPC) to start a live recording where the disk is nearly full."""
    import errno
    import os
    import shutil
    free = shutil.disk_usage(os.path.dirname(os.path.abspath(path))).free
    if free < LIVE_START_ROOM:
        raise OSError(errno.ENOSPC, f"only {free} bytes free (a live recording starts with at least "
                      f"{LIVE_START_ROOM})", path)


def _discard_partial(path: str, exc: Exception) -> None:
    """A live recording whose writer failed: the partial file is removed, and the failure raised as
    ``OSError`` (ENOSPC where the disk beside it is full, so the command exits 4)."""
    import contextlib
    import errno
    import os
    import shutil
    with contextlib.suppress(OSError):
        os.remove(path)
    full = shutil.disk_usage(os.path.dirname(os.path.abspath(path))).free < 2**20
    raise OSError(errno.ENOSPC if full else errno.EIO,
                  f"rerun's file writer stopped ({exc}); the partial recording was removed", path) from None


#: points per side of a step's stress map (the upper half; the lower is its mirror image)
MAP_POINTS = 81


def stress_maps(history, scene, points: int = MAP_POINTS) -> np.ndarray:
    """``sigma22`` of every stored step as RGB images (issue 28), on one grid in units of each step's
    half-length (``x`` in [-2, 2], ``y`` in [-1, 1]), one colour scale for the whole run (its 1st to
    99th percentile, viridis): the static field of the step solved again (:mod:`propagate.views.bodyfield`;
    LEFM and the constant model).  Shape ``(steps, points, 2 points, 3)``, uint8."""
    from matplotlib import colormaps

    from .bodyfield import step_solution
    s = history.steps
    maps = np.empty((len(history), 2 * points - 1, 2 * points))
    if scene.layout is not None:
        _crack_maps(history, scene, points, maps)
    else:
        x = np.linspace(-2.0, 2.0, 2 * points)
        y = np.linspace(0.0, 1.0, points)
        gx, gy = np.meshgrid(x, y)
        for i in range(len(history)):
            a, load = float(s["half_length"][i]), float(s["load"][i])
            upper = step_solution(scene, a, load).field(gx, gy, estimate=False).sigma[..., 1, 1] * scene.E
            maps[i] = np.concatenate([upper[:0:-1], upper])[::-1]          # rows from the top: y from 1 to -1
    finite = maps[np.isfinite(maps)]
    lo, hi = (np.percentile(finite, [1, 99]) if finite.size else (0.0, 1.0))
    scaled = np.clip((maps - lo) / ((hi - lo) or 1.0), 0.0, 1.0)
    rgb = colormaps["viridis"](np.where(np.isfinite(scaled), scaled, 0.0))[..., :3]
    return (255 * rgb).astype(np.uint8)


def _crack_maps(history, scene, points: int, maps: np.ndarray) -> None:
    """Several cracks (issue 27): ``sigma22`` of every step on one dimensional grid over the run's
    whole span of tips and half a largest half-length beyond, ``y`` up to that half-length; each step's
    stored cracks (and for a row, their period) solved again (:func:`propagate.views.bodyfield.evaluate_cracks`' solve)."""
    from ..physics.collinear_tips import cracks_of
    from .bodyfield import check_cracks_field, cracks_solution
    check_cracks_field(scene)
    s = history.steps
    tips = s["tip_position"]
    half = float(np.nanmax(s["crack_half_length"]))
    x = np.linspace(float(np.nanmin(tips)) - 0.5 * half, float(np.nanmax(tips)) + 0.5 * half, 2 * points)
    gx, gy = np.meshgrid(x, np.linspace(0.0, half, points))
    L = max(scene.layout.a0s)
    for i in range(len(history)):
        ends = [(tips[i, lo], tips[i, hi]) for lo, hi in cracks_of(s["tip_active"][i])]
        sol = cracks_solution(scene, ends, float(s["load"][i]), L)
        upper = sol.field(gx / L, gy / L, estimate=False).sigma[..., 1, 1] * scene.E
        maps[i] = np.concatenate([upper[:0:-1], upper])[::-1]


def replay(history, path: str, exaggeration: float = 1.0, stress_map: bool = False) -> str:
    """Write the recording of a stored ``history`` to ``path``; events go in at their steps (no
    wall-clock timeline: a replay's time is the run's).  With ``stress_map`` each step also logs
    its sigma22 map as an image at ``field/sigma22`` (:func:`stress_maps`)."""
    from ..scene import parse_scene
    scene = parse_scene(history.scene_text)
    maps = stress_maps(history, scene) if stress_map else None
    log = RerunLogger(path, exaggeration, dynamic="time" in history.steps, wall_clock=False, live=False,
                      stress_map=stress_map)
    log.start(scene, history.profiles)
    by_step: dict[int, list] = {}
    for ev in history.events:
        by_step.setdefault(ev.step, []).append(ev)
    names = list(history.steps)
    for i in range(len(history)):
        row = {k: history.steps[k][i] for k in names}
        for ev in by_step.get(i, ()):
            log.event(ev)
        kept = ("crack_opening", "crack_x1") if "crack_opening" in history.profiles else (
            "opening", "face_x1", "stress_ahead")
        log.step(row, {k: history.profiles[k][i] for k in kept})
        if maps is not None:
            log.rec.log("field/sigma22", log.rr.Image(maps[i]))
    log.close()
    return path


def _decade_factor(a: float, u: float) -> float:
    """A power of ten that makes an opening ``u`` about a tenth of the length ``a``."""
    if not (np.isfinite(u) and u > 0 and 0.1 * a / u > 1):
        return 1.0
    return float(10 ** np.floor(np.log10(0.1 * a / u)))


def scene_exaggeration(scene) -> float:
    """From the LEFM opening at the largest load, ``2 (1 - nu^2) sigma a / E``: the default of
    both ``run --rerun`` and ``replay`` (the same scene gives the same factor)."""
    u = 2.0 * (1.0 - scene.nu**2) * float(np.max(scene.loads)) * scene.max_half_length / scene.E
    return _decade_factor(scene.max_half_length, u)


def default_exaggeration(history) -> float:
    """The replay default: :func:`scene_exaggeration` of the history's scene, as ``run --rerun``."""
    from ..scene import parse_scene
    return scene_exaggeration(parse_scene(history.scene_text))
