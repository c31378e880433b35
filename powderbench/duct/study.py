"""The duct study's cases (studies/duct.toml) and running them: each case is an ordinary
`powderbench run --set` variant of the duct scene's standard level, so a finished run is
reused, an interrupted one resumed, and each is archived as soon as it completes; an
interrupted study picks up where it stopped and its first findings exist before its
last sweeps run."""
from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

from ..paths import REPO
from ..runs import archive, run_dir, supervise
from ..scenes import Scene, load_scene, scene_hash
from ..scenes.overrides import apply_overrides, get_field, parse_value
from ..tradeoff import study_runs

STUDY_FILE = REPO / "studies" / "duct.toml"
LEVEL = study_runs.BASE_LEVEL


@dataclass(frozen=True)
class Sweep:
    name: str
    findings: tuple[int, ...]
    engines: tuple[str, ...]
    cases: dict                          # case name -> its sets on top of the base


@dataclass(frozen=True)
class Study:
    scene: str
    base: tuple[str, ...]
    engine_sets: dict                    # engine -> sets for that engine alone
    sweeps: tuple[Sweep, ...]


@dataclass(frozen=True)
class Case:
    sweep: str
    name: str
    engine: str
    sets: tuple[str, ...]                # merged and without the shipped values
    scene_name: str = "wavy_duct"

    @cached_property
    def scene_and_variant(self) -> tuple[Scene, str | None]:
        """The case's scene and its variant name (None: the shipped scene itself)."""
        scene = load_scene(self.scene_name)
        if not self.sets:
            return scene, None
        return apply_overrides(scene, list(self.sets))


def load_study(path: Path = STUDY_FILE) -> Study:
    data = tomllib.loads(path.read_text())
    sweeps = tuple(Sweep(s["name"], tuple(s.get("findings", ())), tuple(s["engines"]),
                         dict(s["cases"])) for s in data["sweep"])
    return Study(data["scene"], tuple(data.get("base", ())), dict(data.get("engine_sets", {})), sweeps)


def merged_sets(study: Study, engine: str, case_sets) -> tuple[str, ...]:
    """Base, engine and case sets merged by field (the later wins), in a fixed order, and
    without those equal to the shipped scene's value: equal cases are one run."""
    shipped = load_scene(study.scene).model_dump(mode="json")
    merged: dict[str, str] = {}
    for item in (*study.base, *study.engine_sets.get(engine, ()), *case_sets):
        field, _, text = item.partition("=")
        merged.pop(field, None)           # re-inserted: a field keeps its last position
        merged[field] = text
    out = []
    for field, text in merged.items():
        value = parse_value(text)
        try:
            same = _equal(get_field(shipped, field), value)
        except (KeyError, IndexError, TypeError, ValueError):
            same = False                  # apply_overrides names a field that does not exist
        if not same:
            out.append(f"{field}={text}")
    return tuple(out)


def _equal(a, b) -> bool:
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return math.isclose(a, b, rel_tol=1e-12, abs_tol=0.0)
    return a == b


def cases(study: Study, sweeps: list[int] | None = None, engines: list[str] | None = None) -> list[Case]:
    """Every case of the chosen sweeps (numbered from 1 as in the file) in study order."""
    out = []
    for number, sweep in enumerate(study.sweeps, start=1):
        if sweeps and number not in sweeps:
            continue
        for engine in sweep.engines:
            if engines and engine not in engines:
                continue
            for name, sets in sweep.cases.items():
                out.append(Case(sweep.name, name, engine, merged_sets(study, engine, sets),
                                scene_name=study.scene))
    return out


def run_of(case: Case, root: Path | None = None):
    """(run, origin, why it is not current) of a case: the results root (results/, or the
    one results_under set) or the archive."""
    scene, variant = case.scene_and_variant
    # run_dir follows results_under: three folders above its level folder is the root in force
    root = root or run_dir(case.scene_name, case.engine, LEVEL).parents[2]
    return study_runs.run_at(case.scene_name, case.engine, variant, root, scene_hash(scene))


def run_missing(study: Study, sweeps: list[int] | None = None, engines: list[str] | None = None) -> int:
    """Run the cases without a complete, current run, one at a time in study order, each
    archived when it completes; returns how many did not complete."""
    todo = []
    for case in cases(study, sweeps, engines):
        run, _, stale = run_of(case)
        if run.status != "complete" or stale:
            if all(c.sets != case.sets or c.engine != case.engine for c in todo):
                todo.append(case)
    failed = 0
    for i, case in enumerate(todo, start=1):
        print(f"[duct study {i}/{len(todo)}] {case.sweep}: {case.name} ({case.engine})", flush=True)
        cmd = study_runs.run_command(case.scene_name, case.engine, list(case.sets))
        code, _ = supervise.run_child(cmd, REPO)
        if code != 0:
            failed += 1
            continue
        _, variant = case.scene_and_variant
        outcome = archive.archive_run(run_dir(case.scene_name, case.engine, LEVEL, variant))
        print(f"    {outcome.action}" + (f": {outcome.why}" if outcome.why else
                                          " (commit it with `git add benchmarks`)"), flush=True)
    return failed
