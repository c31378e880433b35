"""Read a scene file (TOML), validate it completely, and hash it for result reuse."""
from __future__ import annotations

import hashlib
import json
import tomllib
from pathlib import Path

from pydantic import ValidationError

from .checks import scene_problems
from .errors import Problem, SceneError, problems_from_validation
from .schema import Scene

SCENE_DIR = Path(__file__).resolve().parents[2] / "scenes"


def find_scene_file(name_or_path: str | Path) -> Path:
    """A path as given, or a shipped scene by name (scenes/<name>.toml)."""
    path = Path(name_or_path)
    if path.exists():
        return path
    shipped = SCENE_DIR / f"{name_or_path}.toml"
    if shipped.exists():
        return shipped
    known = ", ".join(sorted(p.stem for p in SCENE_DIR.glob("*.toml")))
    raise SceneError(str(name_or_path), [Problem("scene", str(name_or_path),
                                                 f"no such file or shipped scene; shipped: {known}")])


def parse_scene(data: dict, source: str = "<scene>") -> Scene:
    """Validate a scene's data; raise SceneError listing every problem."""
    try:
        scene = Scene.model_validate(data)
    except ValidationError as err:
        raise SceneError(source, problems_from_validation(err, Scene)) from None
    problems = scene_problems(scene)
    if problems:
        raise SceneError(source, problems)
    return scene


def load_scene(name_or_path: str | Path) -> Scene:
    path = find_scene_file(name_or_path)
    try:
        data = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as err:
        raise SceneError(str(path), [Problem("file", str(path), f"not valid TOML: {err}")]) from None
    return parse_scene(data, str(path))


def scene_hash(scene: Scene) -> str:
    """Stable hash of the scene's validated content (defaults included), for reuse checks.

    The ladder is left out: it plans extra runs and changes none, so adding or editing it
    keeps every existing result of the scene valid (each rung hashes its own scene). So are
    unset optional keys (None): a new optional key leaves every scene that does not set it
    with the hash it had."""
    canonical = json.dumps(scene.model_dump(mode="json", exclude={"ladder"}, exclude_none=True),
                           sort_keys=True)
    digest = hashlib.sha256(canonical.encode()).hexdigest()[:16]
    if digest not in _HASHED:
        _HASHED[digest] = scene.model_copy(deep=True)
    return digest


#: every scene this process hashed, by its hash: a study that asks whether a run of the scene
#: it would run is current passes the hash, and the currency check writes that scene's inputs
_HASHED: dict = {}


def scene_by_hash(digest: str) -> Scene | None:
    """The scene of that hash that this process built and hashed, if any (scene_hash)."""
    return _HASHED.get(digest)


def shipped_scenes() -> list[Path]:
    return sorted(SCENE_DIR.glob("*.toml"))
