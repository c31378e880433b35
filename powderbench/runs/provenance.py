"""How a run was made: the facts run.json carries so that a measurement outlives the
machine (notes/design.md, "Measurements outlive the machine").

- the engine code hash: a content hash of the source files that make an engine's result
  (never binaries or modification times), so the same commit gives the same hash on any
  machine and an archived run can be matched against the code checked out now;
- the project commit and whether the tree was clean, the engine's Debian package
  versions, the machine (cores, CPU model), UTC times, the run.json schema version.
"""
from __future__ import annotations

import datetime as _dt
import hashlib
import os
import subprocess
from functools import lru_cache
from pathlib import Path

from ..paths import REPO

#: run.json layout version; files without the key are version 1 (before provenance); 3
#: adds the input manifest (`inputs`, runs/manifest.py)
SCHEMA_VERSION = 3

#: Python packages (below powderbench/) whose code makes each engine's result. The
#: engines share scenes/geometry/runs code, but neither includes the other's package, so
#: a change to one engine marks only that engine's runs stale.
ENGINE_PACKAGES = {"continuum": ("continuum", "scenes", "geometry", "runs"),
                   "dem": ("dem", "geometry", "runs")}
#: what any other engine's result is made by: its own package powderbench/<name>/ and the
#: shared scene, geometry and run code
OTHER_ENGINE_PACKAGES = ("scenes", "geometry", "runs")
#: files outside the Python packages that make a continuum result: the C++ user library,
#: solver overlay and utilities (sources and wmake lists), and the scripts that build
#: them and set the run environment
CONTINUUM_TREES = ("openfoam",)
CONTINUUM_FILES = ("scripts/build-openfoam.sh", "scripts/openfoam-run-env.sh")
#: modules of runs/ that describe, copy or stamp results and make none: left out of the
#: hash so that archiving or stamping code changes never mark results stale
NOT_RESULT_CODE = ("powderbench/runs/archive.py", "powderbench/runs/provenance.py",
                   # starts, watches and stops a solver; decides nothing of its result
                   "powderbench/runs/supervise.py",
                   # how commands call and read an engine (powderbench/engines.py)
                   "powderbench/continuum/engine.py", "powderbench/dem/engine.py",
                   # --set overrides make a Scene, and the scene hash sees what they made
                   "powderbench/scenes/overrides.py",
                   # the schema's fields, ranges, checks and messages: what they make of a
                   # scene file (every value, defaults included) is what the scene hash is
                   # over, and a refusal is no result
                   "powderbench/scenes/schema.py", "powderbench/scenes/quantities.py",
                   "powderbench/scenes/errors.py", "powderbench/scenes/checks.py")
#: the source files of a wmake tree: C++ and the wmake lists; wmake's generated folders
#: (Make/linux64*/, lnInclude/) and anything else a build leaves are not sources
_WMAKE_SUFFIXES = (".C", ".H")
_WMAKE_NAMES = ("files", "options", "Allwmake")
_GENERATED = ("lnInclude",)

#: the Debian packages whose versions each engine's run records
ENGINE_DEBIAN_PACKAGES = {"continuum": ("openfoam", "libopenfoam", "openmpi-bin"),
                          "dem": ("liggghts", "openmpi-bin")}


def engine_sources(engine: str, repo: Path = REPO) -> list[Path]:
    """The source files whose content makes `engine`'s result, in a fixed order."""
    packages = ENGINE_PACKAGES.get(engine)
    if packages is None:
        if not (repo / "powderbench" / engine).is_dir():
            raise ValueError(f"engine = {engine!r}: no package powderbench/{engine}/ "
                             f"(known: {', '.join(ENGINE_PACKAGES)})")
        packages = (engine, *OTHER_ENGINE_PACKAGES)
    files = [p for pkg in packages
             for p in sorted((repo / "powderbench" / pkg).rglob("*.py"))]
    if engine == "continuum":
        for tree in CONTINUUM_TREES:
            files += sorted(p for p in (repo / tree).rglob("*") if p.is_file() and _is_source(p, repo))
        files += [repo / f for f in CONTINUUM_FILES if (repo / f).is_file()]
    skip = {repo / f for f in NOT_RESULT_CODE}
    return [p for p in files if p not in skip and "__pycache__" not in p.parts]


def _is_source(path: Path, repo: Path) -> bool:
    parts = path.relative_to(repo).parts
    if any(p in _GENERATED or p.startswith("linux64") for p in parts):
        return False
    return path.suffix in _WMAKE_SUFFIXES or path.name in _WMAKE_NAMES


def source_hash(files: list[Path], repo: Path = REPO) -> str:
    """sha256 over (path relative to the repo, content) of each file: independent of the
    checkout's location, of file times and of anything built."""
    h = hashlib.sha256()
    for p in files:
        h.update(p.relative_to(repo).as_posix().encode() + b"\0")
        h.update(p.read_bytes() + b"\0")
    return h.hexdigest()[:16]


def engine_code_hash(engine: str, repo: Path = REPO) -> str:
    return source_hash(engine_sources(engine, repo), repo)


# ------------------------------------------------------------------- the checkout
def git_state(repo: Path = REPO) -> tuple[str, bool | None]:
    """(short commit, whether tracked files are unmodified); ("unknown", None) without git."""
    try:
        head = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=repo, text=True,
                              capture_output=True, timeout=20)
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"],
                               cwd=repo, text=True, capture_output=True, timeout=20)
    except (OSError, subprocess.SubprocessError):
        return "unknown", None
    if head.returncode != 0 or dirty.returncode != 0:
        return "unknown", None
    return head.stdout.strip() or "unknown", not dirty.stdout.strip()


@lru_cache(maxsize=1)
def _process_git_state() -> tuple[str, bool | None]:
    """The checkout as this process found it: a run's code is loaded when it starts, so a
    commit made while it runs is not the run's."""
    return git_state()


# ------------------------------------------------------------------ the machine
def debian_version(package: str) -> str | None:
    """The installed version of a Debian package; None when it is not installed."""
    try:
        out = subprocess.run(["dpkg-query", "-W", "-f=${Status}|${Version}", package],
                             capture_output=True, text=True, timeout=20)
    except (OSError, subprocess.SubprocessError):
        return None
    status, _, version = out.stdout.partition("|")
    return version if out.returncode == 0 and "install ok installed" in status else None


@lru_cache(maxsize=None)
def engine_packages(engine: str) -> dict:
    """{Debian package: version or None when not installed} for the engine."""
    return {p: debian_version(p) for p in ENGINE_DEBIAN_PACKAGES.get(engine, ())}


@lru_cache(maxsize=1)
def machine() -> dict:
    """Cores and CPU model (from /proc/cpuinfo): what a cost figure was measured on."""
    model = ""
    try:
        for line in Path("/proc/cpuinfo").read_text(errors="replace").splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {"cores": os.cpu_count(), "cpu_model": model or "unknown"}


def scene_file_hash(name: str) -> str | None:
    """scene_hash of the shipped scene file `name` as it is now (None when there is no such
    file or it does not validate). A run records it so that a report can tell, without
    rebuilding the engine's variants, whether the scene a run came from has changed."""
    from ..scenes import SceneError, scene_hash
    from ..scenes.loading import SCENE_DIR, load_scene
    path = SCENE_DIR / f"{name}.toml"
    try:
        return scene_hash(load_scene(path)) if path.is_file() else None
    except SceneError:
        return None


def utc_now() -> str:
    return _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")


def stamp(record) -> None:
    """Fill the provenance a new record lacks (commit, clean tree, packages, machine,
    start time, scene file hash); a record that has them keeps them."""
    if not record.commit:
        record.commit, record.tree_clean = _process_git_state()
    if not record.packages:
        record.packages = dict(engine_packages(record.engine))
    if not record.machine:
        record.machine = dict(machine())
    if not record.started_utc:
        record.started_utc = utc_now()
    if not record.scene_file_hash:
        record.scene_file_hash = scene_file_hash(record.scene)
