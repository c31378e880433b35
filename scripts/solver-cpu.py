#!/usr/bin/env python3
"""A continuum run's CPU as its run.json records it beside the solver's own count in its
log (the last "ExecutionTime" of each start of twoPhaseEulerFoam in the appended log, times
the ranks): a run killed outright and then resumed recorded only the CPU of its last
clean write, and this shows by how much.

    .venv/bin/python scripts/solver-cpu.py results/wavy_duct/continuum/standard/VARIANT [...]
"""
import json
import re
import sys
from pathlib import Path


def solver_cpu_s(log_text: str) -> tuple[float, int]:
    starts = [re.findall(r"^ExecutionTime = ([\d.eE+-]+) s", s, flags=re.M)
              for s in log_text.split("\nCreate time\n")]
    return sum(float(t[-1]) for t in starts if t), sum(1 for t in starts if t)


for run in map(Path, sys.argv[1:]):
    rec = json.loads((run / "run.json").read_text())
    log = run / "case" / "log.twoPhaseEulerFoam"
    if not log.exists():
        print(f"{run}: no solver log (results/ only keep it)")
        continue
    cpu, starts = solver_cpu_s(log.read_text(errors="replace"))
    cpu *= rec.get("mpi_ranks", 1)
    print(f"{run.name}: run.json {rec['cpu_s'] / 60:.1f} CPU-min, solver log {cpu / 60:.1f} "
          f"CPU-min over {starts} start(s)")
