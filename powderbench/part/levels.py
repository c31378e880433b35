"""The cell size of each level a part is meshed at. Absolute, because the cavity, not a
scene, sets the scale: at least three cells must span its thinnest channel
(surface.MIN_CELLS_ACROSS), so the example parts' 1 mm and 1.5 mm channels need the
standard level and resolve at smoke respectively."""
from __future__ import annotations

PART_LEVELS_M = {"smoke": 0.5e-3, "standard": 0.25e-3, "fine": 0.125e-3}


def cell_size_m(level: str) -> float:
    from .surface import PartRefusal
    if level not in PART_LEVELS_M:
        raise PartRefusal(f"--level = {level!r}: allowed {', '.join(PART_LEVELS_M)}")
    return PART_LEVELS_M[level]
