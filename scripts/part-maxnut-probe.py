#!/usr/bin/env python3
"""What sets the unvibrated continuum's drain of a part's mm channel: runs a part run's
case again for 0.1 s from its start with the frictional viscosity's cap maxNut at 1, 0.1
(the engine's) and 0.01 m2/s, in a temporary copy, and prints the share of the fill that
left, and the mean outflow velocity (over an outlet as wide as the part's thinnest place,
square) beside a Newtonian liquid's of viscosity maxNut in a square duct of that width (mean velocity g w^2 / (28.45 nu), fully developed
laminar flow; Shah & London 1978).

    .venv/bin/python scripts/part-maxnut-probe.py results/part-u_bend/continuum/smoke/<run>/case
"""
import json
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
from powderbench.continuum.foam import foam_command  # noqa: E402

END_S = 0.1
G = 9.81
SQUARE_DUCT = 28.45      # mean velocity = g w^2 / (SQUARE_DUCT nu) for a square duct


def run(template: Path, nut: float, work: Path) -> float:
    case = work / f"nut{nut:g}"
    shutil.copytree(template, case, ignore=shutil.ignore_patterns("[1-9]*", "0.*", "postProcessing",
                                                                   "log*", "VTK"))
    control = case / "system" / "controlDict"
    text = re.sub(r"^endTime .*;", f"endTime {END_S};", control.read_text(), flags=re.M)
    control.write_text(re.sub(r"^writeInterval .*;", f"writeInterval {END_S};", text, flags=re.M))
    turb = case / "constant" / "turbulenceProperties.particles"
    turb.write_text(re.sub(r"maxNut [^;]+;", f"maxNut {nut:g};", turb.read_text()))
    with open(case / "log", "w") as log:
        subprocess.run(foam_command(["twoPhaseEulerFoam"]), cwd=case, stdout=log,
                       stderr=subprocess.STDOUT, check=True)
    fractions = re.findall(r"alpha.particles volume fraction = (\S+)", (case / "log").read_text())
    return float(fractions[-1])


def main() -> int:
    template = Path(sys.argv[1]).resolve()
    alpha0 = float(re.search(r"internalField\s+uniform\s+(\S+);",
                             (template / "0" / "alpha.particles").read_text()).group(1))
    run_dir = template.parent           # results/part-<name>/continuum/<level>/<program>/
    mesh = json.loads((run_dir.parents[2] / "mesh" / run_dir.parent.name / "mesh.json").read_text())
    volume, w = mesh["mesh"]["volume_m3"], mesh["thinnest_m"]
    print(f"{'maxNut (m2/s)':>14} {'fill left (%)':>14} {'mean outflow (m/s)':>19} {'Newtonian (m/s)':>16}")
    with tempfile.TemporaryDirectory() as tmp:
        for nut in (1.0, 0.1, 0.01):
            mean = run(template, nut, Path(tmp))
            gone = (alpha0 - mean) / alpha0
            # solids volume out over the opening's area at the packing: the mean velocity
            velocity = gone * volume / (w * w * END_S)
            print(f"{nut:14g} {100 * (1 - gone):14.5f} {velocity:19.3g} "
                  f"{G * w * w / (SQUARE_DUCT * nut):16.3g}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
