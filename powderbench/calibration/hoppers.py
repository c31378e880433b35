"""The calibrated powder where it was not made (studies/calibration.toml): each hopper's
Eq 39 rate at two openings, the DEM against the continuum before calibration (the
orifice study's runs) and after it (the same runs naming the calibrated powder), with
the continuum's ratio to the DEM and whether it is within CHECK_TOLERANCE."""
from __future__ import annotations

import math
import tomllib
from pathlib import Path

import pandas as pd

from ..paths import REPO, RESULTS
from ..scenes import SceneError, load_scene, scene_hash
from ..scenes.overrides import apply_overrides
from ..tradeoff import orifice, study_runs
from .calibrate import CHECK_TOLERANCE

STUDY_FILE = REPO / "studies" / "calibration.toml"


def load(path: Path = STUDY_FILE) -> tuple[str, dict[str, tuple[float, ...]]]:
    data = tomllib.loads(path.read_text())
    return data["powder"], {name: tuple(s["openings_m"]) for name, s in data["scenes"].items()}


def _runs(powder: str, openings: dict) -> list[tuple[str, str, str, float, list[str]]]:
    """(scene, engine, case: 'dem' / 'before' / 'after', opening, the run's --set list)."""
    studies = {s.scene: s for s in orifice.load_study()}
    out = []
    for name, values in openings.items():
        study = studies[name]
        for value in values:
            out.append((name, "dem", "dem", value, orifice.opening_sets(study, "dem", value)))
            before = orifice.opening_sets(study, "continuum", value)
            out.append((name, "continuum", "before", value, before))
            out.append((name, "continuum", "after", value, [*before, f'powder.calibrated="{powder}"']))
    return out


def run_missing(jobs: int = 1, path: Path = STUDY_FILE) -> int:
    powder, openings = load(path)
    return study_runs.run_commands([study_runs.run_command(s, e, sets)
                                    for s, e, _, _, sets in _runs(powder, openings)], jobs)


def table(root: Path = RESULTS, path: Path = STUDY_FILE) -> pd.DataFrame:
    """One row per hopper and opening: the DEM's rate, the continuum's before and after,
    each continuum's ratio to the DEM (NaN where a run is missing or stale)."""
    powder, openings = load(path)
    found: dict[tuple, dict] = {}
    for name, engine, case, value, sets in _runs(powder, openings):
        scene = load_scene(name)
        try:
            varied, variant = apply_overrides(scene, sets) if sets else (scene, None)
        except SceneError as err:       # no calibrated powder yet
            found[(name, value, case)] = {"rate": math.nan, "cpu_s": math.nan, "origin": "",
                                          "stale": str(err).splitlines()[-1]}
            continue
        run, origin, why = study_runs.run_at(name, engine, variant or None, root, scene_hash(varied))
        found[(name, value, case)] = {**study_runs.measure_rate(run, why), "origin": origin,
                                      "stale": why}
    rows = []
    fields = {s.scene: s.field for s in orifice.load_study()}
    for name, values in openings.items():
        for value in values:
            dem, before, after = (found[(name, value, c)] for c in ("dem", "before", "after"))
            # the opening across (an orifice's diameter, a slot's width), as the orifice study
            opened, _ = apply_overrides(load_scene(name), [f"{fields[name]}={value}"])
            row = {"scene": name, "opening_m": opened.geometry.passage_m(), "dem_kg_s": dem["rate"],
                   "before_kg_s": before["rate"], "after_kg_s": after["rate"]}
            for c in ("before", "after"):
                row[f"{c}_ratio"] = row[f"{c}_kg_s"] / dem["rate"] if dem["rate"] else math.nan
            row["after_within"] = bool(abs(row["after_ratio"] - 1) <= CHECK_TOLERANCE) \
                if math.isfinite(row["after_ratio"]) else None
            row["cpu_s"] = sum(x["cpu_s"] for x in (dem, before, after) if math.isfinite(x["cpu_s"]))
            row["missing"] = ", ".join(c for c, x in (("dem", dem), ("before", before), ("after", after))
                                       if not math.isfinite(x["rate"]))
            rows.append(row)
    return pd.DataFrame(rows)


def table_lines(frame: pd.DataFrame) -> list[str]:
    out = ["| hopper | opening D (mm) | DEM (g/s) | continuum before (g/s) | ratio | after (g/s) | ratio | "
           f"within {CHECK_TOLERANCE:.0%}? | missing |",
           "|---|---|---|---|---|---|---|---|---|"]
    for _, r in frame.iterrows():
        out.append(f"| {r.scene} | {1e3 * r.opening_m:g} | {study_runs.rate_text(r.dem_kg_s)} | "
                   f"{study_runs.rate_text(r.before_kg_s)} | {r.before_ratio:.2f} | "
                   f"{study_runs.rate_text(r.after_kg_s)} | {r.after_ratio:.2f} | "
                   f"{'-' if r.after_within is None else 'yes' if r.after_within else 'no'} | "
                   f"{r.missing or '-'} |")
    return out + ["(slot rates per metre of depth; the orifice study's level sets)"]
