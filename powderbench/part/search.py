"""`powderbench part PART.stl --search`: a small, stated design of programs run on the part
and ranked by the share of the fill left at their common end (then by the time to 1%).

The design, 2 x 2 x 2 = 8 one-step programs of SEARCH_S[level]:
- orientation: upright (gravity -y, the part as drawn) or outlet down (gravity along the
  axis direction nearest to the line from the cavity's centre to its outlet); where the
  outlet is at the bottom as drawn the two are one, and the design has 4 programs;
- vibration: none, or every wall at VIBRATION (the duct scene's 20 Hz and 1.25 mm,
  V_rms 0.11 m/s: the walls do not move, the amplitude sets Eq 29's heat flux only);
- precession: none, or PRECESSION (the duct study's 10 deg at 1 rad/s).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..paths import RESULTS
from .archiving import archive_done
from .check import check_and_mesh
from .program import MAX_PROGRAM_S, Program, parse_program
from .run import PartRun, run_part, stored_run
from .surface import PartRefusal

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


def design(mesh: dict, level: str, walls: list[str], seconds: float | None = None) -> list[Program]:
    """The 8 (or 4) programs, each one step of `seconds` (default SEARCH_S[level])."""
    seconds = SEARCH_S[level] if seconds is None else seconds
    down, down_name = outlet_down(Path(mesh["directory"]), mesh["outlet"], mesh["bounds_m"])
    orientations = [([0.0, -1.0, 0.0], "upright (gravity -y)")]
    if down != [0.0, -1.0, 0.0]:      # a part whose outlet is at its bottom has one (4 programs)
        orientations.append((down, down_name))
    programs = []
    for direction, oname in orientations:
        for vibrate in (False, True):
            for precess in (False, True):
                step = {"duration_s": seconds, "gravity_direction": direction}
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


def prepare(stl: Path, units: str, outlet: str, level: str, seconds: float | None = None,
            root: Path = RESULTS) -> tuple[dict, list[Program]]:
    """The part meshed (its refusals first) and the design's programs for it."""
    if seconds is not None and not 0 < seconds <= MAX_PROGRAM_S:
        raise PartRefusal(f"--search-seconds = {seconds:g}: allowed (0, {MAX_PROGRAM_S:g}] s")
    mesh = check_and_mesh(stl, units, outlet, level, root)
    walls = [p for p in mesh["mesh"]["patches"] if p != mesh["outlet"]]
    return mesh, design(mesh, level, walls, seconds)


def search_programs(stl: Path, units: str, outlet: str, powder: str, level: str,
                    seconds: float | None = None, only: int | None = None,
                    root: Path = RESULTS, force: bool = False,
                    keep: bool = False) -> list[PartRun]:
    """Run the design's programs (or program `only`, 0-based), ranked; `force` runs a
    program again even where a current run is stored, `keep` archives each as it finishes
    (archiving.py)."""
    _, programs = prepare(stl, units, outlet, level, seconds, root)
    if only is not None and not 0 <= only < len(programs):
        raise PartRefusal(f"--search-index = {only}: allowed 0 to {len(programs) - 1}")
    runs = []
    for i, program in enumerate(programs):
        if only is not None and i != only:
            continue
        print(f"[part search {i + 1}/{len(programs)}] {program.name}", flush=True)
        runs.append(run_part(stl, units, outlet, powder, program, level, root, force))
        said = archive_done(runs[-1]) if keep else ""
        if said:
            print(f"  {said}", flush=True)
    return rank(runs)


def searched_runs(stl: Path, units: str, outlet: str, powder: str, level: str,
                  seconds: float | None = None, root: Path = RESULTS) -> list[PartRun]:
    """The design's runs as they are stored (the report of a search run elsewhere: by a
    Slurm array, or in earlier sittings and archived): results/ first, then benchmarks/,
    complete or not, none run here; a program never started is left out and named."""
    _, programs = prepare(stl, units, outlet, level, seconds, root)
    runs = []
    for program in programs:
        found = stored_run(stl, units, outlet, powder, program, level, root)
        if found is None:
            print(f"  not run: {program.name}", flush=True)
        else:
            runs.append(found)
    return rank(runs)
