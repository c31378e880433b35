#!/usr/bin/env python3
"""Where a part run's powder is at its end (or, --start, its fill): the share of what is left in each named box of
the part's frame (mm), and outside them all. A continuum run (RUN/case: the last fields'
solids mass per cell, the cell centres of its trapped map) or a DEM run (RUN/final.dump:
particles); a cell or particle counts in the first box that holds its centre.

    .venv/bin/python scripts/part-where.py RUN --box NAME x0,y0,z0,x1,y1,z1 [--box ...]

The U-bend's legs and bend (parts/u_bend.stl, outlet on top of the x 6-7.5 mm leg):
    --box "closed leg" 0,1.5,0,1.5,9,1.5 --box bend 0,0,0,7.5,1.5,1.5 --box "open leg" 6,1.5,0,7.5,9,1.5
The lattice's dead-end branch (parts/lattice.stl, x 5-8 mm at y 4-5 mm):
    --box "dead-end branch" 5,4,0,8,5,1 --box "columns and rows" 0,0,0,5,7,1
"""
import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from powderbench.continuum import outputs  # noqa: E402


def dem_particles(run: Path, at_start: bool) -> tuple[np.ndarray, np.ndarray]:
    if at_start:      # the fill as written for LIGGGHTS: id type diameter density x y z
        lines = (run / "particles.data").read_text().splitlines()
        start = lines.index("Atoms") + 1
        rows = np.array([[float(x) for x in line.split()] for line in lines[start + 1:] if line.strip()])
        return rows[:, 4:7], np.ones(len(rows))
    lines = (run / "final.dump").read_text().splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS"))
    columns = lines[start].split()[2:]
    data = np.array([[float(x) for x in line.split()] for line in lines[start + 1:]]).reshape(-1, len(columns))
    return data[:, [columns.index(c) for c in ("x", "y", "z")]], np.ones(len(data))


def continuum_cells(run: Path, at_start: bool) -> tuple[np.ndarray, np.ndarray]:
    from foamlib import FoamFieldFile
    last = outputs.time_folders(run / "case")[-1]
    centres = np.asarray(FoamFieldFile(last / "C").internal_field, float).reshape(-1, 3)
    volumes = np.asarray(FoamFieldFile(last / "V").internal_field, float).reshape(-1)
    fields = run / "case" / "0" if at_start else last
    alpha = np.asarray(FoamFieldFile(fields / "alpha.particles").internal_field, float)
    return centres, np.broadcast_to(alpha, volumes.shape) * volumes


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run", type=Path, help="results/part-<name>/<engine>/<level>/<program>/")
    ap.add_argument("--box", nargs=2, action="append", metavar=("NAME", "BOX_MM"), default=[])
    ap.add_argument("--start", action="store_true", help="the fill at the start instead of the end")
    args = ap.parse_args()
    dem = (args.run / "final.dump").exists()
    xyz, weight = (dem_particles if dem else continuum_cells)(args.run, args.start)
    counted = np.zeros(len(xyz), bool)
    total = weight.sum()
    what = f"{len(xyz)} particles" if dem else f"{total:.4g} m3 of solids in {len(xyz)} cells"
    print(f"{what} at the {'start' if args.start else 'end'} of {args.run}")
    for name, box in args.box:
        v = np.array([float(c) for c in box.split(",")]) * 1e-3
        inside = np.all((xyz >= v[:3]) & (xyz <= v[3:]), axis=1) & ~counted
        counted |= inside
        print(f"  {name}: {100 * weight[inside].sum() / total:.4g}% of the powder"
              + (f" ({int(inside.sum())} particles)" if dem else ""))
    print(f"  elsewhere: {100 * weight[~counted].sum() / total:.4g}%")


if __name__ == "__main__":
    main()
