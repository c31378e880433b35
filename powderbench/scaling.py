"""`powderbench scaling SCENE --engine E`: strong scaling of one run at 1, 2, ... ranks.

The serial run is the scene's own run at the level (reused as any run is); each other
rank count runs as the variant `np_<N>` beside it, reused and archived the same way. The
table gives wall and CPU time, the speed-up t1 / tN and the parallel efficiency
t1 / (N tN) from wall times measured in those runs, and each run's Eq 39 rate (or bed
height) against the serial one's.
"""
from __future__ import annotations

import math

import pandas as pd

from . import engines
from .comparisons import collect
from .runs import run_dir
from .scenes import load_scene


def variant_for(ranks: int) -> str | None:
    return None if ranks == 1 else f"np_{ranks}"


def run_ranks(scene_name: str, engine_name: str, level: str, ranks: list[int]) -> None:
    engine, scene = engines.get(engine_name), load_scene(scene_name)
    for n in ranks:
        engine.run(scene, level, n, variant=variant_for(n))


def table(scene_name: str, engine_name: str, level: str, ranks: list[int]) -> pd.DataFrame:
    rows = []
    for n in ranks:
        variant = variant_for(n)
        run = collect.read_run(run_dir(scene_name, engine_name, level, variant), scene_name,
                               engine_name, level, variant)
        row = collect.run_row(run)
        rec = run.record
        rows.append({"ranks": n, "status": run.status,
                     "wall_s": rec.wall_s if rec else math.nan,
                     "cpu_s": rec.cpu_s if rec else math.nan,
                     "metric": row.get("rate", math.nan) if math.isfinite(row.get("rate", math.nan))
                     else row.get("bed_mean_m", math.nan)})
    frame = pd.DataFrame(rows)
    t1 = float(frame.wall_s.iloc[0])
    m1 = float(frame.metric.iloc[0])
    frame["speed_up"] = t1 / frame.wall_s
    frame["efficiency"] = frame.speed_up / frame.ranks
    frame["metric_vs_serial"] = frame.metric / m1 - 1
    return frame


def text(frame: pd.DataFrame, scene: str, engine: str, level: str) -> str:
    lines = [f"strong scaling of {scene} ({engine}, level {level}): efficiency = t1 / (N tN), wall times"]
    for _, r in frame.iterrows():
        lines.append(f"  {int(r.ranks)} rank(s): {r.status}, wall {r.wall_s:.1f} s, CPU {r.cpu_s:.1f} s, "
                     f"speed-up {r.speed_up:.2f}, efficiency {r.efficiency:.2f}, "
                     f"metric {r.metric:.5g} ({100 * r.metric_vs_serial:+.2f}% vs serial)")
    return "\n".join(lines)
