#!/usr/bin/env python3
"""Rebuild the input manifests of archived runs made before run.json carried one, at the
commits that made them.

For each archived run without `inputs` whose tree was clean at its commit, the commit is
checked out into build/manifest-commits/<commit>/ and, in a process that imports that
commit's package, this checkout's engine input modules (continuum/inputs.py, dem/inputs.py)
are loaded over that commit's writers: the manifest is what the code of the run's commit
wrote for the run's scene, with the values the run recorded as derived, the C++ of that
commit's solver and libraries, and the Debian versions the run recorded. A run whose variant
the scene file at its commit does not ask for (a study's, a --set one) is left as it is and
listed. The reader version is 1 where the engine's reader modules at the commit are the
ones reader version 1 was defined on (MIGRATION_BASE), else 0.

    .venv/bin/python scripts/rebuild-manifests.py [--scene NAME ...] [--level LEVEL] [--dry-run]
    .venv/bin/python scripts/rebuild-manifests.py --solver-sources [--dry-run]
"""
from __future__ import annotations

import argparse
import importlib.util
import json
import subprocess
import sys
import tempfile
from collections import defaultdict
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
#: the last commit under the code-hash rule: reader version 1 is its readers
MIGRATION_BASE = "055e39c"
#: what turns each engine's solver output into timeseries.csv
READER_FILES = {"continuum": ("powderbench/continuum/outputs.py", "powderbench/continuum/runner.py"),
                "dem": ("powderbench/dem/outputs.py", "powderbench/dem/runner.py"),
                "analytic": ("powderbench/analytic/engine.py",)}
ENGINE_INPUTS = {"continuum": "powderbench/continuum/inputs.py",
                 "dem": "powderbench/dem/inputs.py"}


# ----------------------------------------------------------------- in the old commit
def _load_over(name: str, path: Path):
    """Load a module of this checkout under `name` inside the old package, so that its
    relative imports reach the old commit's writers."""
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


#: every scene the commit's code hashed in this process, by its hash (_record_hashes)
SEEN: dict = {}
#: the studies' report commands, run at the commit so that each hashes the scenes it asks
STUDY_REPORTS = (["orifice"], ["crossover"], ["closures"], ["duct-study"])


def _record_hashes() -> None:
    """Wrap the commit's scene_hash before any module takes it by name, so that every scene a
    study builds and hashes can be found again by its hash."""
    import powderbench.scenes as scenes
    import powderbench.scenes.loading as loading
    original = loading.scene_hash

    def recording(scene):
        digest = original(scene)
        SEEN.setdefault(digest, scene.model_copy(deep=True))
        return digest
    loading.scene_hash = scenes.scene_hash = recording


def _study_scenes() -> None:
    import contextlib
    import io
    try:
        from powderbench.cli import main
    except ImportError:
        return
    for argv in STUDY_REPORTS:
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
            try:
                main(argv)
            except (SystemExit, Exception):     # noqa: BLE001 - a study the commit lacks
                pass


def driver(jobs: list[dict], head: Path) -> list[dict]:
    _record_hashes()
    import powderbench.continuum.outputs as c_out
    import powderbench.dem.outputs as d_out
    from powderbench.scenes import load_scene, scene_hash
    for module in (c_out, d_out):
        module.READER_VERSION = -1           # replaced by the caller (reader_version())
    _load_over("powderbench.runs.manifest", head / "powderbench/runs/manifest.py")
    _study_scenes()
    out = []
    for job in jobs:
        try:
            out.append({"ok": _one(job, head, load_scene, scene_hash)})
        except Exception as err:      # noqa: BLE001 - reported per run, the rest go on
            out.append({"error": f"{type(err).__name__}: {err}"})
    return out


def _candidates(engine: str, scene, level: str) -> list[tuple[str, object, object]]:
    """(variant name, the variant, its scene) of every run the commit's code asks of the
    scene at `level`: the scene file's own variants, and the trade-off study's rungs."""
    if engine == "analytic":
        from powderbench.analytic import engine as analytic
        pairs = [(n, v, v) for n, v in analytic._variants(scene)]
    elif engine == "continuum":
        from powderbench.continuum import runner
        pairs = [(v.name or "", v, v.scene) for v in runner.variants(scene)]
        pairs = pairs if level in scene.levels else []
        try:
            from powderbench.tradeoff.rungs import knob_rungs, rungs
            for r in rungs(scene, engine) + knob_rungs(scene, engine):
                if r.level_name == level:
                    pairs += [(v.name or "", v, v.scene) for v in runner.variants(r.scene)]
        except ImportError:
            pass
    else:
        from powderbench.dem import runner
        pairs = [(n or "", sc, sc) for n, sc in runner.variants(scene)] if level in scene.levels else []
        try:
            from powderbench.tradeoff.rungs import knob_rungs, rungs
            for r in rungs(scene, engine) + knob_rungs(scene, engine):
                if r.level_name == level:
                    pairs += [(n or "", sc, sc) for n, sc in runner.variants(r.scene)]
        except ImportError:
            pass
    return pairs


class _StudyVariant:
    """A study's variant found by its scene's hash: the scene, and the vibration
    representation its run recorded."""
    def __init__(self, scene, vibration_model):
        self.scene, self.vibration_model = scene, vibration_model


def _one(job: dict, head: Path, load_scene, scene_hash) -> dict:
    engine, scene = job["engine"], load_scene(job["scene"])
    pairs = _candidates(engine, scene, job["level"])
    named = [(v, sc) for name, v, sc in pairs if name == (job["variant"] or "")]
    if not named and job["scene_hash"] in SEEN:
        vscene = SEEN[job["scene_hash"]]
        named = [(_StudyVariant(vscene, job["extra"].get("vibration_model")), vscene)]
    if not named:
        raise LookupError(f"the code at the commit asks for no variant {job['variant']!r} at "
                          f"level {job['level']} (a study's other than the trade-off's, or --set)")
    found = [(v, sc) for v, sc in named if scene_hash(sc) == job["scene_hash"]]
    if not found:
        raise LookupError(f"the variant's scene at the commit hashes "
                          f"{', '.join(scene_hash(sc) for _, sc in named)}, the run's {job['scene_hash']}")
    variant, vscene = found[0]
    if engine == "analytic":
        inputs = _load_over("powderbench.analytic.head_engine", head / "powderbench/analytic/engine.py")
        return inputs._manifest(vscene, job["level"])
    inputs = _load_over(f"powderbench.{engine}.inputs", head / ENGINE_INPUTS[engine])
    if engine == "continuum":
        spec = inputs.case_spec(vscene, job["level"], job["variant"], variant.vibration_model,
                                job["ranks"])
        extra = job["extra"]
        return inputs.build_manifest(spec, {k: extra[k] for k in inputs.DERIVED})
    from powderbench.dem.layout import build_layout
    from powderbench.dem.physics import DemOptions
    from powderbench.dem.plan import plan_run
    plan = plan_run(vscene, job["level"], DemOptions(**(job["extra"].get("options") or {})))
    fill = job["extra"]["fill"]
    return inputs.build_manifest(plan, build_layout(plan), job["ranks"],
                                 {"step0": fill["step0"], "inserted": fill["inserted"]})


# ------------------------------------------------------------------ in this checkout
def git(*args: str) -> str:
    return subprocess.run(["git", *args], cwd=REPO, check=True, capture_output=True,
                          text=True).stdout


def reader_version(engine: str, commit: str) -> int:
    base = git("rev-parse", MIGRATION_BASE).strip()
    for path in READER_FILES[engine]:
        if git("rev-parse", f"{commit}:{path}") != git("rev-parse", f"{base}:{path}"):
            return 0
    return 1


def checkout(commit: str) -> Path:
    where = REPO / "build" / "manifest-commits" / commit
    if not (where / "powderbench").is_dir():
        where.parent.mkdir(parents=True, exist_ok=True)
        subprocess.run(["git", "worktree", "add", "--detach", str(where), commit], cwd=REPO,
                       check=True, capture_output=True)
    return where


def legacy_runs(scenes: list[str] | None, level: str | None) -> list[Path]:
    out = []
    for path in sorted((REPO / "benchmarks").rglob("run.json")):
        rel = path.relative_to(REPO / "benchmarks").parts
        if rel[0] == "calibration" or rel[0].startswith("part-") or rel[1] not in READER_FILES:
            continue
        if (scenes and rel[0] not in scenes) or (level and rel[2] != level):
            continue
        data = json.loads(path.read_text())
        if not data.get("inputs") and data.get("status") == "complete":
            out.append(path)
    return out


def solver_sources_at(commit: str, libraries: list[str]) -> dict:
    """The project-built code of `commit` as today's manifest names it (continuum/inputs.py
    solver_sources over that commit's openfoam/ and build script)."""
    sys.path.insert(0, str(REPO))
    from powderbench.continuum.inputs import solver_sources
    with tempfile.TemporaryDirectory(prefix="pb-sources-") as tmp:
        tar = subprocess.run(["git", "archive", commit, "openfoam", "scripts/build-openfoam.sh"],
                             cwd=REPO, check=True, capture_output=True).stdout
        subprocess.run(["tar", "-x", "-C", tmp], input=tar, check=True)
        return solver_sources(Path(tmp), libraries)


def rederive_solver_sources(dry_run: bool) -> int:
    """Every archived continuum run with a manifest: its `solver.sources` as today's
    definition reads the C++ and build recipe of the commit that made it."""
    changed = 0
    for path in sorted((REPO / "benchmarks").rglob("run.json")):
        data = json.loads(path.read_text())
        inputs = data.get("inputs") or {}
        if data.get("engine") != "continuum" or not inputs or not data.get("commit"):
            continue
        old = inputs["solver"]["sources"]
        libs = sorted(k for k in old if k.startswith("lib"))
        new = solver_sources_at(data["commit"], libs)
        if new != old:
            inputs["solver"]["sources"] = new
            data.setdefault("archive", {})["solver_sources_rederived"] = {
                "at_commit": data["commit"], "by": "scripts/rebuild-manifests.py --solver-sources"}
            changed += 1
            print(f"rederived {path.parent.relative_to(REPO)} at {data['commit']}")
            if not dry_run:
                path.write_text(json.dumps(data, indent=2) + "\n")
    print(f"{changed} continuum manifests' solver sources rederived")
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", action="append", help="only this scene (repeatable)")
    ap.add_argument("--level", help="only this level")
    ap.add_argument("--dry-run", action="store_true", help="print, write nothing")
    ap.add_argument("--solver-sources", action="store_true",
                    help="rederive the solver sources of archived continuum manifests at their "
                         "commits (after a change in how the manifest names them)")
    ap.add_argument("--driver", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.solver_sources:
        return rederive_solver_sources(args.dry_run)
    if args.driver:
        jobs = json.loads(Path(args.driver).read_text())
        Path(args.driver).write_text(json.dumps(driver(jobs["jobs"], Path(jobs["head"]))))
        return 0
    groups: dict[str, list[tuple[Path, dict]]] = defaultdict(list)
    skipped = []
    for path in legacy_runs(args.scene, args.level):
        data = json.loads(path.read_text())
        if data.get("tree_clean") is not True or not data.get("commit"):
            skipped.append((path, "tree not clean at the run, or no commit"))
            continue
        groups[data["commit"]].append((path, data))
    done = 0
    for commit, runs in sorted(groups.items()):
        where = checkout(commit)
        jobs = [{"engine": d["engine"], "scene": d["scene"], "level": d["level"],
                 "variant": d.get("variant"), "ranks": d.get("mpi_ranks", 1),
                 "scene_hash": d["scene_hash"], "extra": d.get("extra", {})} for _, d in runs]
        with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
            json.dump({"jobs": jobs, "head": str(REPO)}, f)
        env = {"PYTHONPATH": str(where), "PATH": "/usr/bin:/bin",
               "POWDERBENCH_RESULTS": tempfile.mkdtemp(prefix="pb-mig-results-")}
        proc = subprocess.run([sys.executable, str(Path(__file__).resolve()), "--driver", f.name],
                              cwd=where, env=env, capture_output=True, text=True)
        if proc.returncode != 0:
            for path, _ in runs:
                skipped.append((path, f"the driver failed at {commit}: {proc.stderr.strip()[-300:]}"))
            continue
        answers = json.loads(Path(f.name).read_text())
        for (path, data), answer in zip(runs, answers):
            if "error" in answer:
                skipped.append((path, answer["error"]))
                continue
            rebuilt = answer["ok"]
            rebuilt["solver"]["packages"] = {k: data.get("packages", {}).get(k)
                                             for k in rebuilt["solver"]["packages"]}
            rebuilt["reader"] = reader_version(data["engine"], commit)
            data["inputs"] = rebuilt
            data.setdefault("archive", {})["manifest_rebuilt"] = {
                "at_commit": commit, "by": "scripts/rebuild-manifests.py",
                "reader_base": MIGRATION_BASE}
            done += 1
            print(f"rebuilt  {path.parent.relative_to(REPO)} at {commit}")
            if not args.dry_run:
                path.write_text(json.dumps(data, indent=2) + "\n")
    for path, why in skipped:
        print(f"left     {path.parent.relative_to(REPO)}: {why}")
    print(f"{done} manifests rebuilt, {len(skipped)} runs left without one")
    return 0


if __name__ == "__main__":
    sys.exit(main())
