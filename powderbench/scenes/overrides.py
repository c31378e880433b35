"""Dotted FIELD=VALUE overrides of a scene (`powderbench run --set`, the stability matrix,
the closure study) and the variant name they give, e.g. 'frequency_Hz_30'."""
from __future__ import annotations

import re

from .errors import Problem, SceneError


def parse_value(text: str):
    import tomllib
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def variant_part(key: str, value) -> str:
    """'frequency_Hz_30', 'models_wall_heat_flux': a directory name OpenFOAM accepts
    (its fileName refuses quotes, brackets and spaces)."""
    if isinstance(value, (list, tuple)):
        text = "-".join(str(v) for v in value)
    elif isinstance(value, (int, float)) and not isinstance(value, bool):
        text = f"{value:g}"
    else:
        text = str(value)
    return f"{key}_" + re.sub(r"[^A-Za-z0-9._-]+", "-", text).strip("-")


def _parent(data: dict, dotted: str) -> tuple[dict | list, str | int]:
    """The container holding a dotted field of a scene's data, and the key in it (a digit
    is a list index: operations.vibration.0.frequency_Hz)."""
    node, keys = data, dotted.split(".")
    for k in keys[:-1]:
        node = node[int(k)] if k.isdigit() else node[k]
    last = keys[-1]
    return node, (int(last) if last.isdigit() and isinstance(node, list) else last)


def get_field(data: dict, dotted: str):
    node, key = _parent(data, dotted)
    return node[key]


def set_field(data: dict, dotted: str, value) -> None:
    node, key = _parent(data, dotted)
    node[key] = value


def apply_overrides(scene, assignments: list[str]):
    """The scene with dotted FIELD=VALUE overrides applied and validated again (so a bad
    value is refused naming field, value, allowed range and unit), without its sweep,
    and the variant name the overrides give, e.g. 'frequency_Hz_30'."""
    from .loading import parse_scene
    data = scene.model_dump(mode="json")
    names = []
    for item in assignments:
        field, sep, text = item.partition("=")
        if not sep or not field:
            raise SceneError(scene.name, [Problem("--set", item, "expected FIELD=VALUE, e.g. "
                                                  "operations.vibration.0.frequency_Hz=30")])
        try:
            node, key = _parent(data, field)
            if not isinstance(node, dict) or key not in node:
                raise KeyError(key)
        except (KeyError, IndexError, ValueError, TypeError):
            raise SceneError(scene.name, [Problem(field, text, "no such scene field")]) from None
        node[key] = parse_value(text)
        names.append(variant_part(key, node[key]))
    data["sweep"] = None
    # a --set run is one variant: the ladder (which may name a sweep value) plans other runs
    data["ladder"] = None
    return parse_scene(data, f"{scene.name} with --set {' '.join(assignments)}"), "+".join(names)


def sweep_runs(scene) -> list[tuple[str | None, object]]:
    """The runs a scene's sweep asks for, each (variant name '<field>_<value>', the scene
    at that value), or [(None, scene)] without a sweep: one naming for every engine."""
    from .loading import parse_scene
    sweep = scene.sweep
    if sweep is None:
        return [(None, scene)]
    leaf = sweep.field.rsplit(".", 1)[-1]
    out = []
    for value in sweep.values:
        data = scene.model_dump(mode="json")
        set_field(data, sweep.field, value)
        out.append((variant_part(leaf, value),
                    parse_scene(data, f"{scene.name} ({sweep.field} = {value:g})")))
    return out


def vibrations_of(scene) -> list[dict]:
    """What a run's run.json says of its scene's vibration (wall, frequency_Hz,
    amplitude_m, ...), so that a report reads it instead of parsing variant names."""
    return [v.model_dump(mode="json") for v in scene.operations.vibration]
