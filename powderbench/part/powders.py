"""The powders a part can be filled with, by name: each the powder of a shipped scene that
measures it (the Hall funnels' IN625 and AlSi10Mg, paper section 3.1), with that scene's
settled solids fraction as the as-printed packing."""
from __future__ import annotations

from ..scenes.loading import load_scene
from ..scenes.schema import Scene
from .surface import PartRefusal

POWDER_SCENES = {"in625": "hall_in625", "alsi10mg": "hall_alsi10mg"}


def powder_scene(name: str) -> Scene:
    if name not in POWDER_SCENES:
        raise PartRefusal(f"--powder = {name!r}: allowed {', '.join(POWDER_SCENES)} "
                          "(the powders of scenes/hall_in625.toml and hall_alsi10mg.toml)")
    return load_scene(POWDER_SCENES[name])
