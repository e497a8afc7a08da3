"""Where the cracks are: one crack (``[crack]``), a periodic row of it (``[crack] row = "periodic"``),
or several cracks on one line (``[[crack]]`` entries with ``[cracks]`` defaults); issue 27,
docs/collinear.md.

``[[crack]]`` is TOML's array of tables.  Before the schema sees the scene, :func:`unfold` checks
each entry's keys and stands a ``[crack]`` table in for the list: for one entry that is the entry
itself (so a one-crack list is today's scene, row for row), for several the largest ``a0`` and the
smallest ``da`` (what the stop and scaling checks bound).  :func:`layout` then returns the
:class:`CrackLayout` the scene holds, or None for the single crack.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .schema import SCHEMA, SceneError, check_value

#: the default coalescence gap of a dynamic run, as a fraction of the smallest initial half-length
DYNAMIC_GAP = 5e-2
#: the keys of a [[crack]] entry
ENTRY_KEYS = ("centre", "a0", "da")


@dataclass(frozen=True)
class CrackLayout:
    """Several cracks on one line, or a periodic row (scene units): ``centres``, initial
    half-lengths ``a0s`` and per-crack increments ``das`` (left to right), the ``period`` of a
    row (None: finitely many cracks), and the ligament ``coalescence_gap`` at which facing tips merge."""

    centres: tuple
    a0s: tuple
    das: tuple
    period: float | None
    coalescence_gap: float

    @property
    def count(self) -> int:
        return len(self.centres)

    @property
    def tips(self) -> int:
        return 2 * len(self.centres)

    def describe(self) -> str:
        row = f", a periodic row of period {self.period:g}" if self.period is not None else ""
        return f"{self.count} crack(s) at {', '.join(f'{c:g}' for c in self.centres)}{row}"


def unfold(raw: dict) -> tuple[dict, list | None]:
    """``(raw, entries)``: the scene with a ``[crack]`` table in place of ``[[crack]]`` entries, and
    the checked entries (None where the scene has a ``[crack]`` table or none)."""
    crack = raw.get("crack")
    if not isinstance(crack, list):
        if "cracks" in raw:
            raise SceneError("[cracks] holds the defaults of several [[crack]] entries; this scene has one "
                             "[crack] table")
        return raw, None
    if not crack:
        raise SceneError("[[crack]]: at least one crack is needed, got none")
    keys = SCHEMA["crack"]
    entries = []
    for i, entry in enumerate(crack):
        if not isinstance(entry, dict):
            raise SceneError(f"crack[{i}] must be a table with keys {', '.join(ENTRY_KEYS)}")
        for k in entry:
            if k not in ENTRY_KEYS:
                extra = " (a row of several cracks: [cracks] period)" if k in ("row", "period") else ""
                raise SceneError(f"unknown key crack[{i}].{k} (allowed: {', '.join(ENTRY_KEYS)}){extra}")
        for k in ("centre", "a0"):
            if k not in entry:
                raise SceneError(f"missing key crack[{i}].{k}")
        entries.append({k: check_value(f"crack[{i}].{k}", entry[k], keys[k][0], keys[k][2]) for k in entry})
    table = raw.get("cracks", {})
    if not isinstance(table, dict):
        raise SceneError("[cracks] must be a table")
    default = table.get("da")
    out = dict(raw)
    if len(entries) == 1 and not table:
        out["crack"] = dict(entries[0])
        return out, None
    for i, e in enumerate(entries):
        if "da" not in e and default is None and not _dynamic(raw):
            raise SceneError(f"missing key crack[{i}].da (or [cracks] da, the default of every crack)")
        if _dynamic(raw) and ("da" in e or default is not None):
            where = f"crack[{i}].da" if "da" in e else "cracks.da"
            raise SceneError(f"{where} is the increment of the quasi-static loop; the dynamic mode integrates "
                             "each tip's equation of motion in time")
    out["crack"] = {"a0": max(e["a0"] for e in entries)}
    das = [e.get("da", default) for e in entries]
    if all(d is not None for d in das) and not _dynamic(raw):
        out["crack"]["da"] = min(das)
    return out, entries


def _dynamic(raw: dict) -> bool:
    dyn = raw.get("dynamics", {})
    return isinstance(dyn, dict) and dyn.get("mode") == "dynamic"


def layout(v: dict, entries: list | None) -> CrackLayout | None:
    """The scene's :class:`CrackLayout` (None for one crack in the infinite plane), its geometry
    checked by :func:`quasistatic.models.cracks.collinear` (overlapping or touching cracks, a
    period not larger than the cell), each refusal naming the key."""
    from quasistatic.models.cracks import collinear
    crack, cracks = v["crack"], v["cracks"]
    if entries is None:
        if crack["row"] == "single":
            if crack["period"] is not None:
                raise SceneError("crack.period is the period of crack.row = \"periodic\"")
            return None
        if crack["period"] is None:
            raise SceneError("missing key crack.period (crack.row = \"periodic\" repeats the crack with this period)")
        entries, period, where = [{"centre": 0.0, "a0": crack["a0"], "da": crack["da"]}], crack["period"], "crack.period"
    else:
        period, where = cracks["period"], "cracks.period"
    das = [e.get("da", cracks["da"]) for e in entries]
    try:
        geometry = collinear([e["centre"] for e in entries], [e["a0"] for e in entries], period,
                             names=("centre", "a0"))
    except ValueError as exc:
        msg = str(exc).replace("period must", f"{where} must")
        raise SceneError(msg) from None
    order = sorted(range(len(entries)), key=lambda i: entries[i]["centre"])
    das = tuple(float(das[i]) if das[i] is not None else math.nan for i in order)
    finite = [d for d in das if not math.isnan(d)]
    gap = cracks["coalescence_gap"]
    if gap is None:
        # quasi-static: the resolution of growth; dynamic: a thousandth of the smallest crack
        gap = min(finite) if finite else DYNAMIC_GAP * min(e["a0"] for e in entries)
    smallest = min(geometry.gaps(), default=math.inf)
    if gap and smallest <= gap:
        raise SceneError(f"cracks.coalescence_gap = {gap:g} is not below the smallest initial ligament "
                         f"{smallest:.6g}: the cracks would merge before the run starts (merge them, or "
                         "give a smaller cracks.coalescence_gap)")
    return CrackLayout(tuple(c.centre for c in geometry.cracks), tuple(c.half_length for c in geometry.cracks),
                       das, geometry.period, float(gap))


#: what the several-crack loop runs (propagate/drivers/collinear.py); the rest is refused by name
MODELS = ("lefm", "constant")
CRITERIA = ("energy", "griffith")


def check_supported(lay: CrackLayout | None, v: dict, model: str, kind: str, dynamic: bool, pattern, body) -> None:
    """Refuse, naming the key, what the several-crack loops do not run (yet): the curvature and
    Steigmann-Ogden models, the ccts criterion, the body force and interpolated tip states; and a wedge
    whose forces miss a crack's faces."""
    if lay is None:
        return
    what = "several cracks" if lay.count > 1 else "a periodic row"
    if model not in MODELS:
        raise SceneError(f"surface.model {model!r} is not available for {what}: use one of {', '.join(MODELS)}")
    if kind not in CRITERIA:
        raise SceneError(f"criterion.kind {kind!r} is not available for {what}: use one of {', '.join(CRITERIA)}")
    check_face_load(lay, pattern)
    if body is not None:
        raise SceneError(f"body_force.potential is not available for {what}")
    num = v["numerics"]
    if num["tip_states"] == "interpolated":
        raise SceneError(f"numerics.tip_states = \"interpolated\" is not available for {what}")
    if num["method"] not in ("auto", "hp" if model == "constant" else "chebyshev"):
        raise SceneError(f"numerics.method {num['method']!r} is not available for {what} with model {model!r}: "
                         f"auto or {'hp' if model == 'constant' else 'chebyshev'}")
    if num["nodes"] is not None:
        raise SceneError(f"numerics.nodes is not a resolution of {what} (numerics.terms or tol)")


def check_face_load(lay: CrackLayout | None, pattern) -> None:
    """A face load on several cracks (docs/collinear_loads.md): LEFM or constant tension (the models
    several cracks take), both drivers, a row too (the cell's loads repeat with its cracks); a wedge's
    forces on every crack's faces.  Nothing to check for one crack or the far field."""
    if lay is None or pattern is None or pattern.kind == "remote":
        return
    if pattern.kind == "wedge" and not pattern.position < min(lay.a0s):
        raise SceneError(f"load.position = {pattern.position:g} must lie on every crack's faces, below the "
                         f"smallest crack a0 = {min(lay.a0s):g} (the forces act at each crack's centre +- position)")
