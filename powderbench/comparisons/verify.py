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
from ..scenes import Scene, load_scene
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


def verify(scene_name: str, engine: str, level: str, variant: str | None = None) -> list[Verdict]:
    """One Verdict per archived run checked: the scene's own runs at the level (the variants
    the scene file asks of the engine), or the one `variant` names (a study's or a --set
    one, rerun from the scene its run.json recorded). Another variant's staleness is not
    this run's."""
    base = archive.root() / scene_name / engine / level
    scene = load_scene(scene_name)
    names = runs_to_verify(scene, engine, level, variant)
    if not names or not all((base / (v or "") / "run.json").exists() for v in names):
        where = _where(scene_name, engine, level, variant)
        return [Verdict(where, [], f"nothing archived in {base / (variant or '')}")]
    stale = []
    for v in names:
        why = archive.currency(RunRecord.read(base / v if v else base))
        if why:
            stale.append(Verdict(_where(scene_name, engine, level, v), [],
                                 f"archived run is stale ({why}): archive a new run instead"))
    if stale:
        return stale
    if variant:
        recorded = RunRecord.read(base / variant).inputs.get("scene")
        if recorded is None:
            return [Verdict(_where(scene_name, engine, level, variant), [],
                            "run.json records no scene to rerun the variant from")]
        scene = Scene.model_validate(recorded)
    with tempfile.TemporaryDirectory(prefix="powderbench-verify-") as tmp, results_under(Path(tmp)):
        engines.get(engine).run(scene, level, 1, force=True, variant=variant)
        return [compare(base / v if v else base, Path(tmp) / scene_name / engine / level / (v or ""),
                        scene_name, engine, level, v) for v in names]


def runs_to_verify(scene: Scene, engine: str, level: str, variant: str | None = None) -> list:
    """The archived runs `verify` checks: `variant`, else those of the variants the scene
    file asks of the engine (None for the scene itself) that the archive holds."""
    if variant:
        return [variant]
    base = archive.root() / scene.name / engine / level
    asked = [v or None for v in engines.get(engine).variants(scene)]
    return [v for v in asked if (base / (v or "") / "run.json").exists()]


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
