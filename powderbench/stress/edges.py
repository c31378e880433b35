"""The edges of the accepted input space (`powderbench stress --edges`).

For every shipped scene, each bounded input a user moves first (the fill's mass and
solids fraction, the opening, the particle size, the vibration's frequency and amplitude,
the precession angle) is set, one at a time, to the farthest value the scene's own
validation still accepts in each direction: found by bisection on `validate` alone
(apply_overrides, no compute) between the shipped value and 1e6 times it (or 1e-6 times,
or the bound of a fraction). Each edge runs at smoke through the continuum and the DEM
and must hold: complete within bounds, or be refused (or found not applicable) before any
compute. An edge that fails at run time is an input validation should refuse; the table
says which, and the fix goes to the validation or the engine.
"""
from __future__ import annotations

import math

from ..scenes import SceneError, load_scene
from ..scenes.loading import shipped_scenes
from ..scenes.overrides import apply_overrides, get_field
from .matrix import Case, Expect

#: how far from the shipped value the search looks (a factor); beyond it the field has no
#: edge in validation, and the case runs at the factor itself
REACH = 1e6
#: the bisection stops within this factor of the edge (log-space), on the accepted side
RESOLUTION = 1.01
#: the engines the edges run through (a reference engine answers no edge)
ENGINES = ("continuum", "dem")


def _fields(scene) -> list[tuple[str, str]]:
    """(dotted field, 'up' | 'down') of the scene's edges."""
    out = [("fill.solids_fraction", "up"), ("fill.solids_fraction", "down"),
           ("powder.mean_diameter_m", "up"), ("powder.mean_diameter_m", "down"),
           (scene.geometry.passage_field(), "down")]
    fill = "fill.mass_kg" if scene.fill.mass_kg is not None else "fill.height_m"
    out += [(fill, "up"), (fill, "down")]
    if scene.operations.vibration:
        out += [("operations.vibration.0.frequency_Hz", "up"), ("operations.vibration.0.frequency_Hz", "down"),
                ("operations.vibration.0.amplitude_m", "up"), ("operations.vibration.0.amplitude_m", "down")]
    if scene.operations.manipulation is not None:
        out.append(("operations.manipulation.precession_half_angle_deg", "up"))
    return out


def accepted(scene, field: str, value: float) -> bool:
    try:
        apply_overrides(scene, [f"{field}={value!r}"])
    except SceneError:
        return False
    return True


def edge_value(scene, field: str, direction: str) -> tuple[float, str]:
    """(the farthest accepted value, how it was bounded) of one field in one direction."""
    shipped = float(get_field(scene.model_dump(mode="json"), field))
    if shipped <= 0:
        return shipped, "shipped value not positive: no edge searched"
    far = shipped * (REACH if direction == "up" else 1 / REACH)
    if accepted(scene, field, far):
        return far, f"accepted {'up' if direction == 'up' else 'down'} to {far:.3g} ({REACH:g} x)"
    inside, outside = math.log(shipped), math.log(far)
    while abs(outside - inside) > math.log(RESOLUTION):
        mid = 0.5 * (inside + outside)
        if accepted(scene, field, math.exp(mid)):
            inside = mid
        else:
            outside = mid
    return math.exp(inside), f"validation refuses {math.exp(outside):.4g}"


def edge_cases(scenes: list[str] | None = None) -> list[Case]:
    """One stress case per scene, field, direction and engine, at the edge value."""
    names = scenes or [p.stem for p in shipped_scenes()]
    cases = []
    for name in names:
        scene = load_scene(name)
        for field, direction in _fields(scene):
            value, bound = edge_value(scene, field, direction)
            leaf = field.rsplit(".", 1)[-1]
            for engine in ENGINES:
                cases.append(Case(
                    f"edge_{name}_{leaf}_{direction}_{engine}", engine, name,
                    f"{field} at its {'largest' if direction == 'up' else 'smallest'} accepted "
                    f"value {value:.4g} ({bound})",
                    Expect("holds"), (f"{field}={value!r}",)))
    return cases
