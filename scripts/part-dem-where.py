#!/usr/bin/env python3
"""Where a part DEM run's particles are at its end: the count in each named box of the
part's frame (mm), and outside them all, from the run's final.dump.

    .venv/bin/python scripts/part-dem-where.py RUN --box NAME x0,y0,z0,x1,y1,z1 [--box ...]

The U-bend's legs and bend (parts/u_bend.stl, outlet on top of the x 6-7.5 mm leg):
    --box "closed leg" 0,1.5,0,1.5,9,1.5 --box bend 0,0,0,7.5,1.5,1.5 --box "open leg" 6,1.5,0,7.5,9,1.5
"""
import argparse
from pathlib import Path

import numpy as np


def final_positions_m(run: Path) -> np.ndarray:
    lines = (run / "final.dump").read_text().splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS"))
    columns = lines[start].split()[2:]
    data = np.array([[float(x) for x in line.split()] for line in lines[start + 1:]]).reshape(-1, len(columns))
    return data[:, [columns.index(c) for c in ("x", "y", "z")]]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run", type=Path, help="results/part-<name>/dem/<level>/<program>/")
    ap.add_argument("--box", nargs=2, action="append", metavar=("NAME", "BOX_MM"), default=[])
    args = ap.parse_args()
    xyz = final_positions_m(args.run)
    counted = np.zeros(len(xyz), bool)
    print(f"{len(xyz)} particles at the end of {args.run}")
    for name, box in args.box:
        v = np.array([float(c) for c in box.split(",")]) * 1e-3
        inside = np.all((xyz >= v[:3]) & (xyz <= v[3:]), axis=1) & ~counted
        counted |= inside
        print(f"  {name}: {int(inside.sum())}")
    print(f"  elsewhere: {int((~counted).sum())}")


if __name__ == "__main__":
    main()
