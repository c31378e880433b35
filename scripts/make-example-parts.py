#!/usr/bin/env python3
"""The example parts of `powderbench part` (parts/*.stl): square channels on a grid of
cubes one channel wide (powderbench/part/voxels.py), each surface closed, with its drain
opening as the solid "outlet".

- u_bend.stl: a U of 1.5 mm channels (legs 9 mm tall, 6 mm apart between centres), one
  leg's top open (the outlet), the other closed: upright, the bend holds the powder;
- lattice.stl: 1 mm channels, three columns joined by a bottom and a top row, the outlet
  below the middle column, and a dead-end branch leaving the right column sideways
  (3 mm long, closed): under gravity alone the branch has no slope to drain by.

    .venv/bin/python scripts/make-example-parts.py [OUT_DIR]     # default parts/
"""
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
from powderbench.part.voxels import boundary_triangles, write_ascii_stl  # noqa: E402


def grid(cells: list[tuple[int, int]], shape: tuple[int, int]) -> np.ndarray:
    """One layer (z) of occupied cubes at (x, y)."""
    occ = np.zeros((*shape, 1), bool)
    for x, y in cells:
        occ[x, y, 0] = True
    return occ


def u_bend() -> dict:
    w = 1.5e-3
    cells = [(0, y) for y in range(6)] + [(4, y) for y in range(6)] + [(x, 0) for x in range(1, 4)]
    # the outlet: the top face of the right leg, at y = 6 w
    box = ((4 * w, 6 * w - 1e-9, 0.0), (5 * w, 6 * w + 1e-9, w))
    return boundary_triangles(grid(cells, (5, 6)), w, outlet_box_m=box)


def lattice() -> dict:
    w = 1.0e-3
    cells = {(x, y) for x in (0, 2, 4) for y in range(1, 7)}
    cells |= {(x, 1) for x in range(5)} | {(x, 6) for x in range(5)}
    cells |= {(2, 0)}                                   # the outlet stub
    cells |= {(x, 4) for x in range(5, 8)}              # the dead-end branch
    box = ((2 * w, -1e-9, 0.0), (3 * w, 1e-9, w))       # the stub's bottom face
    return boundary_triangles(grid(sorted(cells), (8, 7)), w, outlet_box_m=box)


def main(out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    for name, solids in (("u_bend", u_bend()), ("lattice", lattice())):
        path = write_ascii_stl(out / f"{name}.stl", solids, scale=1e3)     # in mm, as AM parts are
        print(f"{path}: " + ", ".join(f"{k} {len(v)} triangles" for k, v in solids.items()))


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "parts")
