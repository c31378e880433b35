"""Scenes: physical problems in SI units, their validation and their model selection."""
from .errors import Problem, SceneError
from .loading import load_scene, parse_scene, scene_by_hash, scene_hash, shipped_scenes
from .schema import Scene
from .selection import ModelSelection, select_models

__all__ = ["Problem", "SceneError", "Scene", "load_scene", "parse_scene", "scene_by_hash", "scene_hash",
           "shipped_scenes", "ModelSelection", "select_models"]
