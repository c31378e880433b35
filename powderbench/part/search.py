"""`powderbench part PART.stl --search`: a small, stated design of programs run on the part
and ranked by the share of the fill left at their common end (then by the time to 1%).

The design, 2 x 2 x 2 = 8 one-step programs of SEARCH_S[level]:
- orientation: upright (gravity -y, the part as drawn) or outlet down (gravity along the
  axis direction nearest to the line from the cavity's centre to its outlet);
- vibration: none, or every wall at VIBRATION (the duct scene's 20 Hz and 1.25 mm,
  V_rms 0.11 m/s: the walls do not move, the amplitude sets Eq 29's heat flux only);
- precession: none, or PRECESSION (the duct study's 10 deg at 1 rad/s).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..paths import RESULTS
from .check import check_and_mesh
from .program import Program, parse_program
from .run import PartRun, run_part

#: simulated time of every search program per level (the smoke search: 8 x about 1.3 CPU-min)
SEARCH_S = {"smoke": 0.5, "standard": 0.5, "fine": 0.5}
VIBRATION = {"frequency_Hz": 20.0, "amplitude_m": 1.25e-3}
PRECESSION = {"half_angle_deg": 10.0, "rate_rad_s": 1.0}


def outlet_down(mesh_case: Path, outlet: str, bounds_m) -> tuple[list[float], str]:
    """The axis direction (+-x, +-y, +-z) nearest to the cavity's centre -> outlet line."""
    from foamlib import FoamFile
    poly = mesh_case / "constant" / "polyMesh"
    boundary = FoamFile(poly / "boundary")[None]
    entry = dict(boundary)[outlet] if not isinstance(boundary, dict) else boundary[outlet]
    start, n = int(entry["startFace"]), int(entry["nFaces"])
    faces = FoamFile(poly / "faces")[None][start:start + n]
    points = np.asarray(FoamFile(poly / "points")[None], float)
    centre_outlet = np.mean([points[list(f)].mean(axis=0) for f in faces], axis=0)
    lo, hi = (np.asarray(b, float) for b in bounds_m)
    line = centre_outlet - 0.5 * (lo + hi)
    axis = int(np.argmax(np.abs(line)))
    direction = [0.0, 0.0, 0.0]
    direction[axis] = float(np.sign(line[axis]))
    return direction, f"gravity {'+' if direction[axis] > 0 else '-'}{'xyz'[axis]} (outlet down)"


def design(mesh: dict, level: str, walls: list[str]) -> list[Program]:
    down, down_name = outlet_down(Path(mesh["directory"]), mesh["outlet"], mesh["bounds_m"])
    orientations = [([0.0, -1.0, 0.0], "upright (gravity -y)"), (down, down_name)]
    programs = []
    for direction, oname in orientations:
        for vibrate in (False, True):
            for precess in (False, True):
                step = {"duration_s": SEARCH_S[level], "gravity_direction": direction}
                if vibrate:
                    step["vibration"] = {"walls": walls, **VIBRATION}
                if precess:
                    step["precession"] = dict(PRECESSION)
                name = (f"{oname}, {'vibrated' if vibrate else 'still'}, "
                        f"{'precessed' if precess else 'not precessed'}")
                programs.append(parse_program({"name": name, "step": [step]}, "search"))
    return programs


def rank(runs: list[PartRun]) -> list[PartRun]:
    """Least left first; among programs that empty, the sooner first."""
    return sorted(runs, key=lambda r: (r.fraction_left if r.time_to_empty_s is None else -1.0,
                                       r.time_to_empty_s or 0.0))


def search_programs(stl: Path, units: str, outlet: str, powder: str, level: str,
                    root: Path = RESULTS) -> list[PartRun]:
    mesh = check_and_mesh(stl, units, outlet, level, root)
    walls = [p for p in mesh["mesh"]["patches"] if p != mesh["outlet"]]
    programs = design(mesh, level, walls)
    runs = []
    for i, program in enumerate(programs, start=1):
        print(f"[part search {i}/{len(programs)}] {program.name}", flush=True)
        runs.append(run_part(stl, units, outlet, powder, program, level, root))
    return rank(runs)
