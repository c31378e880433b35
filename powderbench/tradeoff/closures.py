"""The continuum hoppers' closure study (studies/closures.toml): each candidate cause of a
non-converging, head-dependent discharge on a cheap diagnostic ladder, with the DEM as
the control. Every rung is an ordinary `powderbench run --set` variant of the standard
level, so reuse, resume and the archive come from the runners and archive.pick."""
from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

from ..paths import REPO, RESULTS
from ..scenes import load_scene, scene_hash
from ..scenes.overrides import apply_overrides
from . import gci, study_runs

STUDY_FILE = REPO / "studies" / "closures.toml"
BASE_LEVEL = study_runs.BASE_LEVEL
DRIFT_LIMIT = 0.10     # the halves of a granular discharge agree within this (issue's bound)


@dataclass(frozen=True)
class Candidate:
    name: str
    what: str
    sets: tuple[str, ...]
    scene_sets: tuple[tuple[str, tuple[str, ...]], ...] = ()   # (scene, its own sets)

    def sets_for(self, scene: str) -> tuple[str, ...]:
        return self.sets + dict(self.scene_sets).get(scene, ())


@dataclass(frozen=True)
class Study:
    simulated_time_s: float
    cell_sizes_m: dict          # scene -> cell sizes, coarse to fine
    candidates: tuple[Candidate, ...]
    #: scene -> (finer cell sizes, the candidates that run them): a ladder extended where
    #: the three rungs leave the question open, at the cost of those candidates only
    extensions: dict = field(default_factory=dict)

    def sizes_for(self, scene: str, candidate: str) -> tuple[float, ...]:
        sizes, who = self.extensions.get(scene, ((), ()))
        return tuple(self.cell_sizes_m[scene]) + (tuple(sizes) if candidate in who else ())


def load_study(path: Path = STUDY_FILE) -> Study:
    data = tomllib.loads(path.read_text())
    extensions = {s: (tuple(v["extra_cell_size_m"]), tuple(v.get("extra_candidates", ())))
                  for s, v in data["scenes"].items() if "extra_cell_size_m" in v}
    return Study(float(data["simulated_time_s"]),
                 {s: tuple(v["cell_size_m"]) for s, v in data["scenes"].items()},
                 tuple(Candidate(c["name"], c["what"], tuple(c["sets"]),
                                 tuple((k, tuple(v)) for k, v in c.get("scene_sets", {}).items()))
                       for c in data["candidates"]), extensions)


def rung_sets(study: Study, candidate: Candidate, h: float, scene: str) -> list[str]:
    return [f"levels.{BASE_LEVEL}.continuum.cell_size_m={h}",
            f"levels.{BASE_LEVEL}.simulated_time_s={study.simulated_time_s}",
            *candidate.sets_for(scene)]


def run_missing(study: Study, jobs: int = 1, force: bool = False) -> int:
    """Run every rung through the command line (finest first: they dominate the cost); a
    finished rung is reused by the runner itself. Returns the number of failed commands."""
    commands = []
    for scene in study.cell_sizes_m:
        rungs = sorted((h, i) for i, c in enumerate(study.candidates)
                       for h in study.sizes_for(scene, c.name))
        for h, i in rungs:
            commands.append(study_runs.run_command(
                scene, "continuum", rung_sets(study, study.candidates[i], h, scene), force))
        commands.append(study_runs.run_command(scene, "dem", [], force=False))
    return study_runs.run_commands(commands, jobs)


def _within(drift: float):
    """True/False against DRIFT_LIMIT; None where no rung gave the halves."""
    return None if not math.isfinite(drift) else bool(drift < DRIFT_LIMIT)


def study_frame(study: Study | None = None, root: Path = RESULTS) -> pd.DataFrame:
    """One row per scene and candidate (and the DEM control): the rungs' Eq 39 rates
    (coarse to fine), the drift between the halves of each rung's window, the three-rung
    verdict and GCI, CPU, and where each number comes from."""
    study = study or load_study()
    rows = []
    for scene_name in study.cell_sizes_m:
        scene = load_scene(scene_name)
        for c in study.candidates:
            hs = tuple(sorted(study.sizes_for(scene_name, c.name), reverse=True))
            measured, origins, stale = [], [], []
            for h in hs:
                rung_scene, variant = apply_overrides(scene, rung_sets(study, c, h, scene_name))
                run, origin, why = study_runs.run_at(scene_name, "continuum", variant, root,
                                           scene_hash(rung_scene))
                origins.append(origin)
                if why and run.status == "complete":
                    stale.append(why)
                measured.append(study_runs.measure_rate(run, why))
            rates = tuple(m["rate"] for m in measured)
            drifts = tuple(m["drift"] for m in measured)
            finite = [abs(d) for d in drifts if math.isfinite(d)]
            worst = max(finite) if finite else math.nan
            conv = gci.assess(hs[-3:], rates[-3:])   # the three finest (Celik et al. 2008)
            rows.append({"scene": scene_name, "candidate": c.name, "what": c.what, "h_m": hs,
                         "rates": rates, "drifts": drifts, "verdict": conv.verdict,
                         "order": conv.p, "gci_fine": conv.gci_fine,
                         "extrapolated": conv.extrapolated, "worst_drift": worst,
                         "head_independent": _within(worst),
                         "finest_cell_over_d": min(hs) / scene.powder.mean_diameter_m,
                         "cpu_s": sum(m["cpu_s"] for m in measured if math.isfinite(m["cpu_s"])),
                         "source": study_runs.source_text(origins, stale)})
        run, origin, why = study_runs.run_at(scene_name, "dem", None, root, scene_hash(scene))
        m = study_runs.measure_rate(run, why)
        rows.append({"scene": scene_name, "candidate": "DEM (control)",
                     "what": "LIGGGHTS at the standard level, full fill", "h_m": (),
                     "rates": (m["rate"],), "drifts": (m["drift"],), "verdict": "–",
                     "worst_drift": abs(m["drift"]), "head_independent": _within(abs(m["drift"])),
                     "finest_cell_over_d": math.nan, "cpu_s": m["cpu_s"],
                     "source": study_runs.source_text([origin], [why] if why else [])})
    return pd.DataFrame(rows)


def table_text(frame: pd.DataFrame) -> pd.DataFrame:
    """The frame as the report prints it: rates in g/s (kg/s per km for a slot, i.e. g/s
    per m), drifts and GCI in percent."""
    def pc(x):
        return "–" if not (x is not None and math.isfinite(x)) else f"{100 * x:+.1f}%"
    out = []
    for _, r in frame.iterrows():
        out.append({"scene": r.scene, "candidate": r.candidate,
                    "Eq 39 rate, coarse → fine (g/s; per m for a slot)": ", ".join(map(study_runs.rate_text, r.rates)),
                    "halves drift, coarse → fine": ", ".join(map(pc, r.drifts)),
                    "verdict": r.verdict, "GCI fine": pc(r.get("gci_fine")),
                    "extrapolated": study_runs.rate_text(r.get("extrapolated") or math.nan)
                    + (f" (p = {r.order:.2f})" if r.get("order") is not None
                       and math.isfinite(r.get("order")) and r.get("extrapolated") else ""),
                    "finest cell / d": "–" if not math.isfinite(r.finest_cell_over_d)
                    else f"{r.finest_cell_over_d:.2g}",
                    "head-independent (< 10%)": {True: "yes", False: "no"}.get(
                        r.head_independent, "–"),
                    "CPU": f"{r.cpu_s:.0f} s" if math.isfinite(r.cpu_s) else "–",
                    "source": r.source, "what": r.what})
    return pd.DataFrame(out)
