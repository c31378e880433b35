"""`powderbench archive --verify SCENE ENGINE LEVEL`: is the archive honest?

The archived run is made again, from the code checked out now, into a temporary results
root (results_under: no archived run can be reused there, and results/ is untouched), and
every metric the smoke thresholds cover (thresholds.METRICS: drained fraction, Eq 39 rate,
bed heights, mass balance, size, steps, simulated time) is compared with the archived
run's value within the engine's smoke tolerances. The archived run must be current (its
code and scene hashes those of the checkout): a stale one cannot be reproduced, only
replaced. A scene with variants is run whole and each archived variant is compared.
"""
from __future__ import annotations

import tempfile
from dataclasses import dataclass
from pathlib import Path

from .. import engines
from ..runs import RunRecord, archive
from ..runs.record import results_under
from ..scenes import load_scene
from . import collect, thresholds


@dataclass
class Verdict:
    where: str
    checks: list[thresholds.Check]
    problem: str = ""

    @property
    def ok(self) -> bool:
        return not self.problem and bool(self.checks) and all(c.ok for c in self.checks)


def _row(directory: Path, scene: str, engine: str, level: str, variant: str | None) -> dict:
    return collect.run_row(collect.read_run(directory, scene, engine, level, variant))


def verify(scene_name: str, engine: str, level: str) -> list[Verdict]:
    """One Verdict per archived variant of (scene, engine, level)."""
    base = archive.root() / scene_name / engine / level
    variants = ([None] if (base / "run.json").exists() else []) + archive.variants_in(base)
    if not variants:
        return [Verdict(f"{scene_name}/{engine}/{level}", [], f"nothing archived in {base}")]
    stale = []
    for v in variants:
        why = archive.currency(RunRecord.read(base / v if v else base))
        if why:
            stale.append(Verdict(_where(scene_name, engine, level, v), [],
                                 f"archived run is stale ({why}): archive a new run instead"))
    if stale:
        return stale
    with tempfile.TemporaryDirectory(prefix="powderbench-verify-") as tmp, results_under(Path(tmp)):
        engines.get(engine).run(load_scene(scene_name), level, 1, force=True)
        return [compare(base / v if v else base, Path(tmp) / scene_name / engine / level / (v or ""),
                        scene_name, engine, level, v) for v in variants]


def _where(scene: str, engine: str, level: str, variant: str | None) -> str:
    return f"{scene}/{engine}/{level}" + (f"/{variant}" if variant else "")


def compare(archived: Path, rerun: Path, scene: str, engine: str, level: str,
            variant: str | None = None) -> Verdict:
    """The rerun's metrics against the archived run's, within the smoke tolerances."""
    where = _where(scene, engine, level, variant)
    old = _row(archived, scene, engine, level, variant)
    new = _row(rerun, scene, engine, level, variant)
    limits = thresholds.thresholds_from(old, f"benchmarks/{where}")
    return Verdict(where, [thresholds.check_row(t, new) for t in limits],
                   "" if new["status"] == "complete" else
                   f"the rerun is {new['status']}: {new.get('message', '')}")


def report(verdicts: list[Verdict]) -> str:
    lines = []
    for v in verdicts:
        lines.append(f"{'ok  ' if v.ok else 'FAIL'} {v.where}" + (f": {v.problem}" if v.problem else ""))
        if v.checks:
            lines.append(thresholds.format_checks(v.checks))
    return "\n".join(lines)
