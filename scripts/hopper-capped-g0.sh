#!/usr/bin/env bash
# The calibration study's four "after" hopper runs (studies/calibration.toml) and the
# IN625 Hall funnel at standard, with the engine's radial model swapped for
# SinclairJacksonCapped (powderbench/calibration/openfoam/pbCappedRadial: g0prime the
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
bash "$ROOT/scripts/build-calibration-openfoam.sh" >/dev/null
export PYTHONPATH="$COPY" POWDERBENCH_RESULTS="$WORK/results" POWDERBENCH_NO_ARCHIVE=1 \
       POWDERBENCH_REPORTS="$WORK/reports"
cd "$COPY"
"$ROOT/.venv/bin/python" - "$WORK/results" "$ROOT" <<'EOF'
import subprocess, sys
from pathlib import Path
from powderbench.calibration import hoppers
from powderbench.comparisons.collect import read_run, run_row
from powderbench.runs.archive import pick
from powderbench.scenes import load_scene, scene_hash
from powderbench.scenes.overrides import apply_overrides
from powderbench.tradeoff import study_runs

work, root = Path(sys.argv[1]), Path(sys.argv[2])


def archived(scene_name, engine, sets):
    """The repo's own run of these sets: results/ or the archive, the current one."""
    scene = load_scene(scene_name)
    varied, variant = apply_overrides(scene, sets) if sets else (scene, None)
    tail = [variant] if variant else []
    choice = pick(root.joinpath("results", scene_name, engine, "standard", *tail),
                  root.joinpath("benchmarks", scene_name, engine, "standard", *tail),
                  scene_hash(varied))
    return run_row(read_run(choice.directory, scene_name, engine, "standard", variant))["rate"], variant


powder, openings = hoppers.load()
runs = hoppers._runs(powder, openings)
cases = [(s, v, sets) for s, e, c, v, sets in runs if c == "after"] + [("hall_in625", None, [])]
rows = []
for scene_name, value, sets in cases:
    cmd = study_runs.run_command(scene_name, "continuum", sets)
    if subprocess.run(cmd).returncode != 0:
        sys.exit(f"hopper-capped-g0: {' '.join(cmd)} failed")
    engine, variant = archived(scene_name, "continuum", sets)
    tail = [variant] if variant else []
    capped = run_row(read_run(work.joinpath(scene_name, "continuum", "standard", *tail),
                              scene_name, "continuum", "standard", variant))["rate"]
    dem_sets = next((d for s, e, c, v, d in runs if (s, v, c) == (scene_name, value, "dem")), [])
    dem = archived(scene_name, "dem", dem_sets)[0]
    rows.append((scene_name, value, dem, engine, capped))
print("scene | opening field (m) | DEM | engine | / DEM | capped g0 | / DEM | capped / engine - 1")
for name, value, dem, engine, capped in rows:
    print(f"{name} | {value if value is not None else '-'} | {dem:.5g} | {engine:.5g} | {engine / dem:.2f} | "
          f"{capped:.5g} | {capped / dem:.2f} | {100 * (capped / engine - 1):+.1f}%")
print("(Eq 39 rates in kg/s, the slot's per m of depth; the Hall funnel's DEM is its standard "
      "level, reduced as dem/README.md says)")
EOF
