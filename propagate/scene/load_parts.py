"""``[[load.parts]]``: a load made of parts, each a pattern with its own factor history (issue 26).

The static problem is linear in the face tractions, so a load made of parts is the sum of each
pattern times its own factor: a residual stress held fixed (``hold = 1``) while a far field or a
wedge force is ramped.  In a scene::

    [[load.parts]]            # the residual stress of the uncracked body, held
    pattern = "profile"
    x = [0.0, 1.2, 1.5, 4.0]
    p = [0.0, 0.0, -0.05, -0.05]
    hold = 1.0

    [[load.parts]]            # the ramped far field: the lead part
    pattern = "remote"
    start = 0.0
    stop = 0.1
    steps = 21

Each part takes the pattern keys of ``[load]`` and either a factor history of the quasi-static loop
(``values``, or ``start``/``stop``/``steps``) or ``hold`` (the factor at every level).  The first
part with a history is the *lead*: its factors are the run's load levels (the ``load`` column) and
its critical load is the one reported, with the other parts at the level's factors
(docs/loads.md, (L17)).  Every part with a history has the run's number of levels.

Before the schema sees the scene, :func:`unfold` checks the parts' keys and stands the lead part
in for ``[load]`` (so its pattern and ramp are checked as a one-pattern scene's are); after it,
:func:`parts` checks every part and returns them.
"""

from __future__ import annotations

import re

import numpy as np

from .loading import LoadHistory
from .schema import SCHEMA, SceneError, check_value

#: the keys of a [[load.parts]] entry: those of [load] and the held factor
PART_KEYS = (*SCHEMA["load"], "hold")


def unfold(raw: dict) -> tuple[dict, list | None, int]:
    """``(raw, parts, lead)``: the scene with the lead part in place of ``[load]``, the raw parts
    (None where the scene has no ``[[load.parts]]``) and the lead's index."""
    load = raw.get("load")
    if not isinstance(load, dict) or "parts" not in load:
        return raw, None, 0
    entries = load["parts"]
    if not isinstance(entries, list) or not entries or not all(isinstance(e, dict) for e in entries):
        raise SceneError("load.parts must be [[load.parts]] tables, at least one, each with a pattern and its factors")
    others = [k for k in load if k != "parts"]
    if others:
        raise SceneError(f"load.{others[0]}: with [[load.parts]] each part gives its own pattern and factors, "
                         "and [load] holds nothing else")
    for i, entry in enumerate(entries):
        for k in entry:
            if k not in PART_KEYS:
                raise SceneError(f"unknown key load.parts[{i}].{k} (allowed: {', '.join(PART_KEYS)})")
    ramped = [i for i, e in enumerate(entries) if "hold" not in e]
    if not ramped:
        raise SceneError("load.parts: at least one part needs a factor history (values, or start, stop and "
                         "steps); the others may hold")
    lead = ramped[0]
    out = dict(raw)
    out["load"] = dict(entries[lead])
    return out, entries, lead


def named(message: str, index: int) -> str:
    """A message about ``load.*`` keys, naming the part's keys ``load.parts[index].*`` instead."""
    return re.sub(r"\bload\.(?!parts\b)", f"load.parts[{index}].", message)


def parts(entries: list, lead: int, v: dict, model: str, kind: str, history, levels: int, check_pattern,
          factors_of) -> tuple:
    """The checked parts as ``((FaceLoad, factors), ...)``: in the quasi-static loop the factors one
    per load level (an array), in a dynamic run each part's factor history in time (a
    :class:`~propagate.scene.loading.LoadHistory` over the lead part's span, ``history``; None in the
    quasi-static loop).  ``check_pattern(v, model, kind, dynamic)`` and ``factors_of(table)`` are the
    one-pattern scene's checks (:mod:`propagate.scene.sections`), applied to each part with its keys named."""
    dynamic = history is not None
    if model not in ("lefm", "constant", "steigmann-ogden"):
        raise SceneError(f"load.parts: combinations are solved for surface.model = \"lefm\", \"constant\" or "
                         "\"steigmann-ogden\" so far (their G is the square of one amplitude, docs/loads.md (L17)); "
                         f"this scene's model is {model!r}")
    if model == "steigmann-ogden" and float(v["surface"]["stretching"]) != 0.0:
        raise SceneError("load.parts with model 'steigmann-ogden' needs surface.stretching = 0: with C_s > 0 its G "
                         "= F + S has two amplitudes, the tip's shear and its curvature (S11), not one (L17)")
    out = []
    for i, entry in enumerate(entries):
        table = dict.fromkeys(SCHEMA["load"])
        table["pattern"] = SCHEMA["load"]["pattern"][1]
        try:
            for k, value in entry.items():
                if k != "hold":
                    types, _, check, _ = SCHEMA["load"][k]
                    table[k] = check_value(f"load.{k}", value, types, check)
            pattern = check_pattern(dict(v, load=table), model, kind, dynamic)
            if "hold" in entry:
                held = float(check_value("load.hold", entry["hold"], (int, float), "nonnegative"))
                for k in ("values", "start", "stop", "steps", "times", "rate", "duration"):
                    if table[k] is not None:
                        raise SceneError(f"load.{k}: a part holds its factor (load.hold) or has a history, not both")
                factors = (np.full(levels, held) if not dynamic else
                           LoadHistory(history.times[[0, -1]].copy(), np.array([held, held])))
            else:
                factors = factors_of(table)
                if not dynamic and factors.size != levels:
                    raise SceneError(f"load.values: {factors.size} levels, but the lead part load.parts[{lead}] "
                                     f"has {levels} (every part with a history has the run's levels)")
                if dynamic and (factors.start, factors.end) != (history.start, history.end):
                    key = "times" if table["times"] is not None else "duration"
                    raise SceneError(f"load.{key}: the history spans [{factors.start:g}, {factors.end:g}], but "
                                     f"the lead part load.parts[{lead}] spans [{history.start:g}, {history.end:g}] "
                                     "(every part with a history spans the run's time)")
        except SceneError as exc:
            raise SceneError(named(str(exc), i)) from None
        out.append((pattern, factors))
    return tuple(out)
