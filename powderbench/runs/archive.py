"""The benchmark archive: benchmarks/<scene>/<engine>/<level>[/<variant>]/, committed.

It holds the small outputs of runs (run.json with its provenance, timeseries.csv), laid
out like results/, so that reports can be rebuilt on a machine that ran nothing and a
study can span several sittings. This module is the one place that knows it:
- `pick`: which of a results/ run and its archived twin a reader uses (a current results/
  run first, then a current archived one, else whatever exists, an archived one marked
  stale with its commit, never mixed in silently);
- `reuse`: a runner's reuse check extended to the archive (an archived run whose hashes
  match is copied into results/ instead of being run again);
- `archive_run`: copying a complete run in (decimated, with the archive stamp);
- `currency`: whether a run's scene and engine code are the ones checked out now.
"""
from __future__ import annotations

import os
from contextlib import contextmanager
from dataclasses import asdict, dataclass
from functools import lru_cache
from pathlib import Path
from typing import Callable

import numpy as np
import pandas as pd

from ..paths import REPO, RESULTS
from . import manifest, provenance
from .record import RunRecord, read_timeseries

ARCHIVE = REPO / "benchmarks"
#: the files of a run that are archived; fields, meshes, dumps and restarts never are
ARCHIVED_FILES = ("run.json", "timeseries.csv")
#: at most this many rows per series in an archived timeseries.csv (decimate())
MAX_ROWS = 400
#: the archive's size budget (tests/unit/test_archive.py fails above it)
BUDGET_BYTES = 20_000_000
DECIMATION_RULE = (f"per column, at most {MAX_ROWS} rows: the sample nearest each of {MAX_ROWS} "
                   "times spaced evenly from the column's first to its last sample (both kept); "
                   "a row is kept when any column keeps it")

#: the scene name of a run of a user's part (powderbench part): results/part-<name>/
PART_PREFIX = "part-"
#: the archive root in use; archive_under() moves it for a block (tests)
_ROOT: list[Path] = [ARCHIVE]


@contextmanager
def archive_under(root: Path):
    _ROOT.append(Path(root))
    try:
        yield Path(root)
    finally:
        _ROOT.pop()


def root() -> Path:
    return _ROOT[-1]


def disabled() -> bool:
    """POWDERBENCH_NO_ARCHIVE=1: runs neither reuse nor read archived runs (a results root
    that must hold only what was run into it, e.g. the Slurm tests')."""
    return os.environ.get("POWDERBENCH_NO_ARCHIVE", "") not in ("", "0")


def for_results(results_root: Path) -> Path | None:
    """The archive that backs a results root: the one an archive_under() block names, else
    benchmarks/ for the default results/; none for a results root of a caller's own (the
    stress matrix, --verify, any results_under() block), which sees only what it wrote."""
    from .record import _ROOT as results_roots
    if disabled():
        return None
    if len(_ROOT) > 1:
        return root()
    return root() if Path(results_root) == RESULTS and results_roots[-1] == RESULTS else None


# -------------------------------------------------------------------------- currency
@lru_cache(maxsize=None)
def current_code_hash(engine: str) -> str:
    """The engine's code hash for the code this process loaded (computed once): the rule
    of runs made before run.json carried an input manifest (schema 2)."""
    return provenance.engine_code_hash(engine)


def currency(rec: RunRecord, expected=None) -> str:
    """'' when the run is current, else why not, naming what changed.

    A run with an input manifest (runs/manifest.py) is current while the inputs the code
    checked out now writes for its scene are byte-for-byte the run's, with the same command
    lines, derived values, solver and reader. `expected` is the exact scene the caller would
    run (a ladder rung's), as a Scene or its hash; without it the shipped scene's own variant
    of that name, else the scene the run recorded while its scene file is unchanged.
    A run without a manifest is judged by the rule it was made under (the engine's code
    hash and the scene hash)."""
    if rec.inputs:
        return _manifest_currency(rec, expected)
    return _code_hash_currency(rec, expected if isinstance(expected, str) or expected is None
                               else _hash_of(expected))


def _hash_of(scene) -> str:
    from ..scenes import scene_hash
    return scene_hash(scene)


def _manifest_currency(rec: RunRecord, expected) -> str:
    from .. import engines
    scene, why = _scene_to_write(rec, expected)
    if scene is None:
        return why
    try:
        now = _manifest_now(rec, scene)
    except (engines.NotApplicable, NotImplementedError, ValueError, KeyError) as err:
        return f"the inputs cannot be written again: {type(err).__name__}: {err}"
    diff = manifest.difference(rec.inputs, now)
    return f"{diff} since the run (commit {rec.commit or 'unknown'})" if diff else ""


def _scene_to_write(rec: RunRecord, expected):
    """(the scene whose inputs the run is checked against, '') or (None, why not)."""
    from ..scenes import Scene, SceneError, scene_by_hash
    if isinstance(expected, Scene):
        return expected, ""
    if isinstance(expected, str):
        scene = scene_by_hash(expected)
        if scene is not None:
            return scene, ""
        if rec.scene_hash != expected:
            return None, f"scene changed since the run (scene hash {rec.scene_hash}; now {expected})"
    shipped = _shipped_variant(rec)
    if shipped is not None:
        return shipped, ""
    recorded = rec.inputs.get("scene")
    if recorded is None:
        return None, "run.json records no scene to write the inputs from"
    now = provenance.scene_file_hash(rec.scene)
    if not rec.scene.startswith(PART_PREFIX) and rec.scene_file_hash != now:
        return None, (f"scenes/{rec.scene}.toml changed since the run (scene hash "
                      f"{rec.scene_file_hash}; now {now}) and the run ({rec.level}"
                      f"{'/' + rec.variant if rec.variant else ''}) is a study's: the study that "
                      "made it says whether it is current")
    try:
        return Scene.model_validate(_without_unset(recorded)), ""
    except (SceneError, ValueError) as err:
        return None, f"the scene the run recorded no longer validates: {err}"


def _without_unset(data):
    """A recorded scene without its unset (None) keys: as the scene hash leaves them out, a
    key an older schema had and left unset does not stop the scene validating now."""
    if isinstance(data, dict):
        return {k: _without_unset(v) for k, v in data.items() if v is not None}
    if isinstance(data, list):
        return [_without_unset(v) for v in data]
    return data


def _shipped_variant(rec: RunRecord):
    """The run's variant as the shipped scene builds it now; None where the scene file
    does not ask for it (a study's or a --set variant, a trade-off rung's level) or does not
    load."""
    from .. import engines
    from ..scenes import SceneError, load_scene
    try:
        scene = load_scene(rec.scene)
        pairs = engines.get(rec.engine).variant_scenes(scene)
    except (SceneError, ValueError, FileNotFoundError, NotImplementedError):
        return None
    return next((s for name, s in pairs if name == (rec.variant or "") and rec.level in s.levels),
                None)


def _manifest_now(rec: RunRecord, scene) -> dict:
    """The manifest the code checked out now writes for the run (engines' input_manifest),
    kept per commit below build/currency/ when the tree is clean, so that a report from the
    archive writes each run's inputs once per commit."""
    import hashlib
    import json

    from .. import engines
    from ..scenes import scene_hash
    key_data = json.dumps({"engine": rec.engine, "scene": scene_hash(scene), "level": rec.level,
                           "variant": rec.variant, "ranks": rec.mpi_ranks,
                           "derived": rec.inputs.get("derived", {}),
                           "options": rec.extra.get("options"),
                           "vibration_model": rec.extra.get("vibration_model")},
                          sort_keys=True, default=str)
    key = hashlib.sha256(key_data.encode()).hexdigest()[:20]
    cache = _cache_dir()
    path = cache / f"{key}.json" if cache else None
    if path is not None and path.is_file():
        return json.loads(path.read_text())
    now = engines.get(rec.engine).input_manifest(scene, rec)
    now.pop("scene", None)
    if path is not None:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(json.dumps(now, sort_keys=True))
        os.replace(tmp, path)
    return now


@lru_cache(maxsize=1)
def _cache_dir() -> Path | None:
    """build/currency/<commit>/ for a clean checkout; none for modified code (whatever it
    writes is checked afresh) or without git."""
    from ..paths import BUILD
    commit, clean = provenance.git_state()
    if clean is not True or commit == "unknown":
        return None
    return BUILD / "currency" / commit


def _code_hash_currency(rec: RunRecord, expected_scene_hash: str | None = None) -> str:
    """The rule of runs made before the input manifest: '' when the run was made by the
    engine code checked out now from the scene as it is now, else why not."""
    try:
        code = current_code_hash(rec.engine)
    except ValueError as err:
        return str(err)
    if rec.code_hash != code:
        return (f"{rec.engine} code changed since the run (commit {rec.commit or 'unknown'}, "
                f"code hash {rec.code_hash}; now {code}; the run has no input manifest)")
    if rec.scene.startswith(PART_PREFIX):
        # a part has no scene file: its runner checks the run's inputs hash (mesh, powder,
        # program, case writers) against the part's own whenever it reads or reuses the run
        return ""
    if expected_scene_hash is not None:
        if rec.scene_hash != expected_scene_hash:
            return (f"scene changed since the run (scene hash {rec.scene_hash}; now "
                    f"{expected_scene_hash})")
        return ""
    now = provenance.scene_file_hash(rec.scene)
    if rec.scene_file_hash is not None and rec.scene_file_hash == now:
        return ""
    # the run's own scene hash against the scene its variant is built from now: the same
    # scene, whatever the file hash says (or when the run could not record it)
    if rec.scene_hash is not None and rec.scene_hash == _variant_scene_hash(rec):
        return ""
    if rec.scene_file_hash is None:
        return "run.json has no scene-file hash (made before run.json carried provenance)"
    return (f"scenes/{rec.scene}.toml changed since the run (scene hash "
            f"{rec.scene_file_hash}; now {now})")


def _variant_scene_hash(rec: RunRecord) -> str | None:
    scene = _shipped_variant(rec)
    return _hash_of(scene) if scene is not None else None


# ----------------------------------------------------------------------- provenance
def origin_of(rec: RunRecord | None, directory: Path) -> str:
    """'archive' for a run read from the archive or copied out of it into results/,
    'run' for one made here."""
    if rec is not None and rec.archive:
        return "archive"
    try:
        Path(directory).resolve().relative_to(root().resolve())
        return "archive"
    except ValueError:
        return "run"


def made_text(rec: RunRecord | None) -> tuple[str, str]:
    """(UTC date, commit) the run was made at; '' where the record does not say."""
    if rec is None:
        return "", ""
    commit = rec.commit + ("" if rec.tree_clean in (True, None) else "+uncommitted")
    return (rec.ended_utc or rec.started_utc).replace("T", " ").replace("Z", " UTC"), commit


# ------------------------------------------------------------------------- reading
def _record(directory: Path | None) -> RunRecord | None:
    if directory is None:
        return None
    try:
        return RunRecord.read(directory)
    except (OSError, ValueError, TypeError):
        return None


@dataclass(frozen=True)
class Pick:
    directory: Path              # where the chosen run.json lies (or would lie)
    origin: str                  # "run" or "archive"
    stale: str = ""              # why an archived run shown anyway is not current


def pick(results_dir: Path, archived_dir: Path | None, expected=None) -> Pick:
    """The run a reader uses for one (scene, engine, level, variant):
    1. the results/ run when it is complete and current;
    2. else the archived run when it is current (the archive holds only complete runs);
    3. else the results/ run as it is (failed, interrupted, running, or of other code);
    4. else the archived run, stale, with why.
    Without either: the results/ place (the caller reports it missing). `expected`: the
    exact scene the caller would run, or its hash (currency())."""
    r, a = _record(results_dir), _record(archived_dir)
    if r is not None and r.complete and not currency(r, expected):
        return Pick(results_dir, origin_of(r, results_dir))
    why = currency(a, expected) if a is not None else ""
    if a is not None and a.complete and not why:
        return Pick(archived_dir, "archive")
    if r is not None or a is None:
        return Pick(results_dir, origin_of(r, results_dir))
    date, commit = made_text(a)
    return Pick(archived_dir, "archive", f"archived run is stale: {why}; made at commit "
                                         f"{commit or 'unknown'} on {date or 'unknown date'}")


def variants_in(base: Path | None) -> list[str]:
    """Variant folders (with a run.json) below a level folder."""
    if base is None or not base.is_dir():
        return []
    return sorted(p.name for p in base.iterdir() if (p / "run.json").exists())


# -------------------------------------------------------------------------- reuse
def reuse(out: Path, same: Callable[[RunRecord], bool]) -> RunRecord | None:
    """A runner's second reuse check: when `out` is a folder of the default results/ and
    the archive holds a complete run there that `same` (the runner's own test of scene,
    code, level and options) accepts, its run.json and timeseries.csv are copied into
    `out` and the record returned; else None. Runs into a results root of a caller's own
    (stress matrix, --verify) never take an archived run, nor any when disabled()."""
    if disabled():
        return None
    try:
        rel = Path(out).resolve().relative_to(RESULTS.resolve())
    except ValueError:
        return None
    src = root() / rel
    rec = _record(src)
    if rec is None or not rec.complete or not same(rec):
        return None
    out.mkdir(parents=True, exist_ok=True)
    for name in reversed(ARCHIVED_FILES):   # run.json last: a reader never sees it alone
        tmp = out / f".{name}.tmp"
        tmp.write_bytes((src / name).read_bytes())
        os.replace(tmp, out / name)
    return rec


# ------------------------------------------------------------------ decimation
def decimate(frame: pd.DataFrame, max_rows: int = MAX_ROWS) -> pd.DataFrame:
    """DECIMATION_RULE. Each column is decimated on its own samples, so a column written
    at other times than the rest (the continuum's bed heights) keeps its own rows."""
    if len(frame) <= max_rows:
        return frame
    t = frame["t_s"].to_numpy(float)
    keep = np.zeros(len(frame), dtype=bool)
    for column in frame.columns:
        if column == "t_s":
            continue
        rows = np.flatnonzero(frame[column].notna().to_numpy())
        if rows.size == 0:
            continue
        if rows.size <= max_rows:
            keep[rows] = True
            continue
        ts = t[rows]
        grid = np.linspace(ts[0], ts[-1], max_rows)
        right = np.clip(np.searchsorted(ts, grid), 1, rows.size - 1)
        nearer_left = (grid - ts[right - 1]) <= (ts[right] - grid)
        keep[rows[np.where(nearer_left, right - 1, right)]] = True
        keep[rows[[0, -1]]] = True
    if not keep.any():
        keep[np.unique(np.linspace(0, len(frame) - 1, max_rows).round().astype(int))] = True
    return frame[keep]


# ------------------------------------------------------------------------ copy in
@dataclass(frozen=True)
class Outcome:
    source: Path
    destination: Path | None
    action: str                  # "archived", "unchanged", "refused"
    why: str = ""


def refusal(rec: RunRecord, allow_dirty: bool,
            stale: Callable[[RunRecord], str] | None = None) -> str:
    """Why a run may not be archived ('' when it may). `stale` is the currency rule of a
    run that is not a scene's (e.g. a calibration test's); the scenes' by default."""
    if rec.status != "complete":
        return f"status {rec.status}: only complete runs are archived" + \
            (f" ({rec.message.strip().splitlines()[0][:200]})" if rec.message.strip() else "")
    if rec.tree_clean is not True and not allow_dirty:
        state = "unknown (run.json has no commit)" if rec.tree_clean is None else "dirty"
        return (f"tree {state} at the run (commit {rec.commit or 'unknown'}): rerun from a "
                "clean commit, or pass --allow-dirty (recorded in the archived run.json)")
    why = (stale or currency)(rec)
    if why:
        return f"stale: {why}; rerun it before archiving"
    return ""


def _without_stamp(rec: RunRecord) -> dict:
    data = asdict(rec)
    data.pop("archive")
    return data


def archive_run(directory: Path, results_root: Path = RESULTS, allow_dirty: bool = False,
                stale: Callable[[RunRecord], str] | None = None) -> Outcome:
    """Copy one results/ run into the archive: timeseries.csv decimated, run.json with
    `archive` = when, from where, at which commit, whether --allow-dirty, the rows kept.
    `stale`: the currency rule of a run that is not a scene's (refusal())."""
    try:
        rec = RunRecord.read(directory)
    except (OSError, ValueError, TypeError) as err:
        return Outcome(directory, None, "refused", f"run.json unreadable: {err}")
    why = refusal(rec, allow_dirty, stale)
    if why:
        return Outcome(directory, None, "refused", why)
    rel = directory.relative_to(results_root)
    dest = root() / rel
    old = _record(dest)
    if old is not None and _without_stamp(old) == _without_stamp(rec):
        return Outcome(directory, dest, "unchanged", "already archived")
    try:
        full = read_timeseries(directory)
    except (OSError, pd.errors.ParserError, pd.errors.EmptyDataError) as err:
        return Outcome(directory, None, "refused", f"timeseries.csv unreadable: {err}")
    kept = decimate(full)
    commit, clean = provenance.git_state()
    rec.archive = {"archived_utc": provenance.utc_now(), "archived_at_commit": commit,
                   "archived_tree_clean": clean, "source": f"results/{rel.as_posix()}",
                   "allow_dirty": bool(allow_dirty and rec.tree_clean is not True),
                   "timeseries_rows": {"run": len(full), "archived": len(kept),
                                       "rule": DECIMATION_RULE}}
    dest.mkdir(parents=True, exist_ok=True)
    # numbers round-trip exactly (repr precision); run.json last, as the runners write it
    kept.to_csv(dest / "timeseries.csv", index=False, float_format=None)
    rec.write(dest, stamp=False)   # the run's own provenance, never this process's
    return Outcome(directory, dest, "archived")


def runs_below(results_root: Path, scenes: list[str] | None = None,
               level: str | None = None) -> list[Path]:
    """Run folders (with run.json) of results/<scene>/<engine>/<level>[/<variant>]/, the
    stability matrix's results/stress/ left out (its variants are not benchmarks)."""
    from ..engines import NAMES as engines   # the registry: every engine's runs, the analytic's too
    out = []
    for path in sorted(results_root.glob("*/*/*/run.json")) + \
            sorted(results_root.glob("*/*/*/*/run.json")):
        parts = path.relative_to(results_root).parts
        if parts[0] == "stress" or parts[1] not in engines:
            continue
        if (scenes and parts[0] not in scenes) or (level and parts[2] != level):
            continue
        out.append(path.parent)
    return out


def size_bytes(archive_root: Path | None = None) -> int:
    base = archive_root or root()
    return sum(p.stat().st_size for p in base.rglob("*") if p.is_file()) if base.exists() else 0


__all__ = ["ARCHIVE", "MAX_ROWS", "BUDGET_BYTES", "DECIMATION_RULE", "Pick", "Outcome",
           "archive_under", "archive_run", "currency", "decimate", "for_results", "made_text",
           "origin_of", "pick", "reuse", "root", "runs_below", "size_bytes", "variants_in"]
