"""Does the cohesion factor C0 carry from one mesh to another? Eq 25's cohesive pressure
scales with |grad alpha|, which at a sharp free surface grows as 1/dx, so a C0 fitted on
one mesh may be a property of that mesh rather than of the powder. From the
`calibrate-c0 --rung I --match-rung J` trials (results/<scene>/continuum/ladder<I>/c0_*):
per rung, the C0 whose Eq 39 rate equals the reference rung's rate at the scene's own C0,
interpolated in log C0 between the two trials that bracket it."""
from __future__ import annotations

import math
from pathlib import Path

import pandas as pd

from ..paths import RESULTS
from ..runs import archive
from ..scenes import load_scene, scene_hash
from ..scenes.schema import Scene
from . import study_runs
from .rungs import rungs

SCENE = "hall_alsi10mg"


def with_c0(scene: Scene, c0: float) -> Scene:
    """The scene with cohesion on at factor c0, as calibrate-c0 runs its trials."""
    data = scene.model_dump()
    data["powder"]["cohesion"].update(mode="on", c0=c0)
    return Scene.model_validate(data)


def trial_name(c0: float) -> str:
    return f"c0_{c0:.4g}"


def reference_rate_kg_s(scene: Scene, index: int, root: Path = RESULTS) -> tuple[float, str]:
    """(Eq 39 rate of continuum rung `index` as the scene ships, why it has none ('' if it has))."""
    rung = rungs(scene, "continuum")[index]
    run, _, why = study_runs.run_at(scene.name, "continuum", None, root, scene_hash(rung.scene),
                                    level=rung.level_name)
    rate = study_runs.measure_rate(run, why)["rate"]
    if math.isfinite(rate):
        return rate, ""
    if run.record is None:
        return math.nan, f"{rung.level_name}: no run"
    return math.nan, why or f"{rung.level_name}: {run.status}"


def trials(scene: Scene, index: int, root: Path = RESULTS) -> list[tuple[float, float]]:
    """(C0, Eq 39 rate) of every complete, current calibrate-c0 trial on rung `index`.

    A trial's folder name rounds its C0 (c0_2.739), and its scene hash needs the exact
    value: calibrate-c0 tries the two bounds it is given, then geometric means
    math.sqrt(lo * hi) of earlier trials, so the exact values are rebuilt the same way from
    the trials whose names are exact, and each is accepted only if its hash matches."""
    rung = rungs(scene, "continuum")[index]
    names = set()
    for base in (root, archive.for_results(root)):
        folder = base / scene.name / "continuum" / rung.level_name if base else None
        if folder is not None and folder.exists():
            names |= {d.name for d in folder.glob("c0_*")}

    def rate_of(c0: float) -> float:
        run, _, why = study_runs.run_at(scene.name, "continuum", trial_name(c0), root,
                                        scene_hash(with_c0(rung.scene, c0)), level=rung.level_name)
        return study_runs.measure_rate(run, why)["rate"]

    exact: dict[str, tuple[float, float]] = {}
    for name in names:
        try:
            c0 = float(name.removeprefix("c0_"))
        except ValueError:
            continue
        rate = rate_of(c0)
        if math.isfinite(rate):
            exact[name] = (c0, rate)
    grew = True
    while grew:
        grew = False
        for a, _ in list(exact.values()):
            for b, _ in list(exact.values()):
                c0 = math.sqrt(a * b)
                name = trial_name(c0)
                if name in names and name not in exact:
                    rate = rate_of(c0)
                    if math.isfinite(rate):
                        exact[name] = (c0, rate)
                        grew = True
    return sorted(exact.values())


def matching_c0(points: list[tuple[float, float]], target: float) -> float:
    """log-linear interpolation of C0 at the target rate between the bracketing trials
    (the rate falls as C0 grows); NaN when no pair brackets it."""
    for (c_a, r_a), (c_b, r_b) in zip(points, points[1:]):
        if (r_a - target) * (r_b - target) <= 0 and r_a != r_b:
            w = (r_a - target) / (r_a - r_b)
            return math.exp(math.log(c_a) + w * (math.log(c_b) - math.log(c_a)))
    return math.nan


def transfer_frame(reference_index: int = -1, root: Path = RESULTS,
                   scene_name: str = SCENE) -> pd.DataFrame:
    scene = load_scene(scene_name)
    ladder = rungs(scene, "continuum")
    if not ladder:
        return pd.DataFrame()
    ref = reference_index % len(ladder)
    target, why = reference_rate_kg_s(scene, ref, root)
    rows = []
    for rung in ladder:
        pts = trials(scene, rung.index, root)
        rows.append({"rung": rung.level_name, "cell_size_m": rung.level.continuum.cell_size_m,
                     "trials": pts, "reference_rate_kg_s": target,
                     "reference": f"{ladder[ref].level_name} at C0 = {scene.powder.cohesion.c0:g}"
                                  + (f" ({why})" if why else ""),
                     "c0_matching": matching_c0(pts, target) if math.isfinite(target) else math.nan})
    return pd.DataFrame(rows)


def table_text(frame: pd.DataFrame) -> pd.DataFrame:
    out = []
    for _, r in frame.iterrows():
        out.append({"rung": r.rung, "cell (mm)": f"{1e3 * r.cell_size_m:.3g}",
                    "trials: C0 -> rate (g/s)": "; ".join(f"{c:.3g} -> {1e3 * w:.4g}"
                                                         for c, w in r.trials) or "–",
                    "reference rate (g/s)": "–" if not math.isfinite(r.reference_rate_kg_s)
                    else f"{1e3 * r.reference_rate_kg_s:.4g} ({r.reference})",
                    "C0 matching it": "–" if not math.isfinite(r.c0_matching)
                    else f"{r.c0_matching:.3g}"})
    return pd.DataFrame(out)
