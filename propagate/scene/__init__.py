"""Scenes: the TOML description of one growth simulation, checked before anything runs.

The package's face: :class:`Scene` and its parts, :func:`parse_scene` and :func:`load_scene`
(section by section, :mod:`propagate.scene.sections`), the key table :data:`SCHEMA`
(:mod:`propagate.scene.schema`) and the load factor's history (:mod:`propagate.scene.loading`).
"""

from .parse import STORES_ENERGY, Scene, SceneError, check_text, dump_toml, load_scene, parse_scene

__all__ = ["STORES_ENERGY", "Scene", "SceneError", "check_text", "dump_toml", "load_scene", "parse_scene"]
