#!/usr/bin/env bash
# The calibration study's four "after" hopper runs (studies/calibration.toml) and the
# IN625 Hall funnel at standard, with the engine's radial model swapped for
# SinclairJacksonCapped (openfoam/src/pbCappedRadial: g0prime the
# derivative of v1912's capped g0). The engine itself is not changed: a copy of HEAD with
# the swap runs into a temporary results root with the archive off, and the script prints
# each rate beside the engine's own archived run. About 40 CPU-min.
#   bash scripts/hopper-capped-g0.sh [WORK_DIR]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WORK="${1:-$(mktemp -d)}"
COPY="$WORK/engine-capped-g0"
mkdir -p "$COPY"
git -C "$ROOT" archive HEAD | tar -x -C "$COPY"
ln -sfn "$ROOT/build" "$COPY/build"
ln -sfn "$ROOT/third_party" "$COPY/third_party"
python3 - "$COPY/powderbench/continuum/case.py" <<'EOF'
import sys
path = sys.argv[1]
s = open(path).read()
swaps = [('"radialModel": "SinclairJackson"', '"radialModel": "SinclairJacksonCapped"'),
         ('"libs": [LIBRARY],', '"libs": [LIBRARY, \'"libpbCappedRadial.so"\'],')]
for old, new in swaps:
    if s.count(old) != 1:
        sys.exit(f"hopper-capped-g0: {old!r} is not once in continuum/case.py: update this script")
    s = s.replace(old, new)
open(path, "w").write(s)
EOF
bash "$ROOT/scripts/build-openfoam.sh" >/dev/null
# the engine's runs and the DEM's are read from the repo (results/ or the archive) by the
# repo's own code; only the runs with the swap use the copy
"$ROOT/.venv/bin/python" - "$COPY" "$WORK" <<'EOF'
import math, os, subprocess, sys
from pathlib import Path
from powderbench.calibration import hoppers
from powderbench.comparisons.collect import run_row
from powderbench.paths import RESULTS
from powderbench.scenes import load_scene, scene_hash
from powderbench.scenes.overrides import apply_overrides
from powderbench.tradeoff import study_runs

copy, work = Path(sys.argv[1]), Path(sys.argv[2])
env = {**os.environ, "PYTHONPATH": str(copy), "POWDERBENCH_RESULTS": str(work / "results"),
       "POWDERBENCH_NO_ARCHIVE": "1", "POWDERBENCH_REPORTS": str(work / "reports")}


def rate(scene_name, engine, sets, root):
    """A run's Eq 39 rate: under root, and the archive when root is results/."""
    scene = load_scene(scene_name)
    varied, variant = apply_overrides(scene, sets) if sets else (scene, None)
    run, _, _ = study_runs.run_at(scene_name, engine, variant, root, scene_hash(varied))
    return run_row(run)["rate"] if run.status == "complete" else math.nan


powder, openings = hoppers.load()
cases = [(s, sets) for s, e, c, v, sets in hoppers.runs(powder, openings) if c == "after"]
for scene_name, sets in cases + [("hall_in625", [])]:
    cmd = study_runs.run_command(scene_name, "continuum", sets)
    if subprocess.run(cmd, env=env, cwd=copy).returncode != 0:
        sys.exit(f"hopper-capped-g0: {' '.join(cmd)} failed")
# hoppers.table's rows are in hoppers.runs' order: one per hopper and opening
rows = [(s, r.opening_m, r.dem_kg_s, r.after_kg_s, rate(s, "continuum", sets, work / "results"))
        for (s, sets), r in zip(cases, hoppers.table().itertuples())]
rows.append(("hall_in625", math.nan, rate("hall_in625", "dem", [], RESULTS),
             rate("hall_in625", "continuum", [], RESULTS),
             rate("hall_in625", "continuum", [], work / "results")))
print("scene | opening (m) | DEM | engine | / DEM | capped g0 | / DEM | capped / engine - 1")
for name, opening, dem, engine, capped in rows:
    print(f"{name} | {opening:.3g} | {dem:.5g} | {engine:.5g} | {engine / dem:.2f} | "
          f"{capped:.5g} | {capped / dem:.2f} | {100 * (capped / engine - 1):+.1f}%")
print("(Eq 39 rates in kg/s, the slot's per m of depth; the Hall funnel's DEM is its standard "
      "level, reduced as dem/README.md says)")
EOF
