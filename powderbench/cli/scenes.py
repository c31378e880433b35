"""Scene files before any compute: `validate`, `scene-schema`, `explain`."""
from __future__ import annotations

import argparse
import sys

from .. import engines
from ..scenes import SceneError, load_scene, select_models
from .common import complain, scene_args, scenes_argument


def cmd_validate(args: argparse.Namespace) -> int:
    failed = 0
    for name in scene_args(args.scenes):
        try:
            scene = load_scene(name)
        except SceneError as err:
            failed += 1
            complain(f"INVALID {err}")
            continue
        print(f"ok      {scene.name}: {scene.geometry.kind}, {scene.powder.name}, "
              f"levels {', '.join(scene.levels)}")
    return 1 if failed else 0


def cmd_explain(args: argparse.Namespace) -> int:
    status = 0
    for name in scene_args(args.scenes):
        try:
            scene = load_scene(name)
        except SceneError as err:
            complain(f"INVALID {err}")
            status = 1
            continue
        sel = select_models(scene)
        print(f"{scene.name}: {scene.description}")
        print(f"  Geldart group {sel.geldart.group}: {sel.geldart.reason}")
        print(f"  continuum geometry: {sel.continuum_geometry}")
        for engine in engines.NAMES:
            unfit = engines.get(engine).not_applicable(scene)
            print(f"  {engine}:" + (f" not applicable: {unfit}" if unfit else ""))
            for c in engines.get(engine).models(scene):
                mark = "on " if c.active else "off"
                print(f"    [{mark}] {c.name}: {c.detail}\n          why: {c.reason}")
        for w in sel.warnings:
            print(f"  warning: {w}")
        print()
    return status


def cmd_scene_schema(args: argparse.Namespace) -> int:
    """The scene files' JSON schema (from the pydantic model), for editors that validate
    TOML against one (e.g. taplo, Even Better TOML)."""
    import json
    from ..scenes.schema import Scene
    schema = Scene.model_json_schema()
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    text = json.dumps(schema, indent=2) + "\n"
    if args.output == "-":
        sys.stdout.write(text)
    else:
        from pathlib import Path
        Path(args.output).write_text(text)
        print(f"wrote {args.output}")
    return 0


def add_validate(sub) -> None:
    p = sub.add_parser("validate", help="check scene files before any compute is spent")
    scenes_argument(p)
    p.set_defaults(func=cmd_validate)


def add_scene_schema(sub) -> None:
    p = sub.add_parser("scene-schema", help="write the scene files' JSON schema (for editors)")
    p.add_argument("output", nargs="?", default="-", help="file to write (default: stdout)")
    p.set_defaults(func=cmd_scene_schema)


def add_explain(sub) -> None:
    p = sub.add_parser("explain", help="print the models each engine will use, and why")
    scenes_argument(p)
    p.set_defaults(func=cmd_explain)


COMMANDS = {"validate": add_validate, "scene-schema": add_scene_schema, "explain": add_explain}
