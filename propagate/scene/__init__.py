"""Scenes: the TOML description of one growth simulation, checked before anything runs.

The package's face: :class:`Scene`, :func:`parse_scene` and :func:`load_scene`
(:mod:`propagate.scene.scene`), which check the sections one at a time
(:mod:`propagate.scene.sections`) against the key table :data:`SCHEMA`
(:mod:`propagate.scene.schema`); the load factor's history is :mod:`propagate.scene.loading`.
"""

from .scene import Scene, check_text, dump_toml, load_scene, parse_scene, read_text
from .schema import SCHEMA, STORES_ENERGY, SceneError
from .sections import Dynamics

__all__ = ["SCHEMA", "STORES_ENERGY", "Dynamics", "Scene", "SceneError", "check_text", "dump_toml", "load_scene",
           "parse_scene", "read_text"]
