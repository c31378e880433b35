"""Named regions of a part (`powderbench part ... --region NAME=x0,y0,z0,x1,y1,z1`, a box in
the part's units): how much of each region's fill a run leaves, so that a user asks of
*their* dead-end branch or blind hole what the report's whole-part share cannot say.

A region's share is its powder at the end over its powder at the start, each engine by its
own fill: the continuum's solids mass of the cells whose centres lie in the box (the 0/
fields against the last written ones), the DEM's particles whose centres lie in it
(particles.data as filled, before settling, against final.dump; settling may move grains
in, so a share above 100% is the settled column packing into the region). Both need the
run's files here: a run read from the archive has no region shares."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from foamlib import FoamFieldFile

from ..continuum import outputs
from .dem_map import final_particles
from .surface import UNITS_M, PartRefusal


@dataclass(frozen=True)
class Region:
    name: str
    lo_m: tuple[float, float, float]
    hi_m: tuple[float, float, float]

    def holds(self, xyz: np.ndarray) -> np.ndarray:
        return np.all((xyz >= np.asarray(self.lo_m)) & (xyz <= np.asarray(self.hi_m)), axis=1)


def parse_region(text: str, units: str) -> Region:
    """NAME=x0,y0,z0,x1,y1,z1 in `units` (refused with what was given and what is allowed)."""
    name, sep, box = text.partition("=")
    numbers = box.split(",")
    allowed = f"allowed NAME=x0,y0,z0,x1,y1,z1 in {units}, x0 < x1, y0 < y1, z0 < z1"
    if not sep or not name.strip() or len(numbers) != 6:
        raise PartRefusal(f"--region = {text!r}: {allowed}")
    try:
        v = np.array([float(x) for x in numbers]) * UNITS_M[units]
    except ValueError:
        raise PartRefusal(f"--region = {text!r}: a corner is not a number; {allowed}") from None
    if not np.all(v[:3] < v[3:]):
        raise PartRefusal(f"--region = {text!r}: its box is empty; {allowed}")
    return Region(name.strip(), tuple(v[:3].tolist()), tuple(v[3:].tolist()))


def check_regions(regions: list[Region], bounds_m) -> None:
    """A region that misses the part entirely is refused before any run (the part's bounds
    given in the same units as the region's box would be)."""
    lo, hi = (np.asarray(b, float) for b in bounds_m)
    for r in regions:
        if np.any(np.asarray(r.hi_m) <= lo) or np.any(np.asarray(r.lo_m) >= hi):
            raise PartRefusal(f"--region {r.name!r}: the box {_mm(r.lo_m)} to {_mm(r.hi_m)} lies "
                              f"outside the part ({_mm(lo)} to {_mm(hi)}); allowed a box that "
                              "overlaps the part")


def _mm(point) -> str:
    return "(" + ", ".join(f"{1e3 * c:.4g}" for c in point) + ") mm"


def _shares(start_xyz, start_w, end_xyz, end_w, regions) -> dict[str, float | None]:
    out = {}
    for r in regions:
        before = start_w[r.holds(start_xyz)].sum()
        out[r.name] = float(end_w[r.holds(end_xyz)].sum() / before) if before > 0 else None
    return out


def continuum_shares(run: Path, regions: list[Region]) -> dict[str, float | None] | None:
    """Each region's share of its fill left by a continuum part run (None without its
    fields: the cell centres and volumes the trapped map wrote into the last time)."""
    times = outputs.time_folders(run / "case")
    if len(times) < 2 or not (times[-1] / "C").is_file() or not (times[-1] / "V").is_file():
        return None
    last = times[-1]
    centres = np.asarray(FoamFieldFile(last / "C").internal_field, float).reshape(-1, 3)
    volumes = np.asarray(FoamFieldFile(last / "V").internal_field, float).reshape(-1)

    def solids(folder: Path) -> np.ndarray:
        alpha = np.asarray(FoamFieldFile(folder / "alpha.particles").internal_field, float)
        return np.broadcast_to(alpha, volumes.shape) * volumes

    return _shares(centres, solids(times[0]), centres, solids(last), regions)


def filled_particles(run: Path) -> np.ndarray:
    """Centres of a part DEM run's fill as written for LIGGGHTS (id type d rho x y z)."""
    lines = (run / "particles.data").read_text().splitlines()
    start = lines.index("Atoms") + 1
    rows = np.array([[float(x) for x in line.split()] for line in lines[start + 1:] if line.strip()])
    return rows[:, 4:7]


def dem_shares(run: Path, regions: list[Region]) -> dict[str, float | None] | None:
    """Each region's share of its fill (in particles) left by a DEM part run (None without
    its fill and final dump)."""
    if not (run / "particles.data").is_file() or not (run / "final.dump").is_file():
        return None
    start = filled_particles(run)
    end, _ = final_particles(run)
    return _shares(start, np.ones(len(start)), end, np.ones(len(end)), regions)
