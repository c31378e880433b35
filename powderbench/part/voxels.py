"""A cavity made of cubes on a grid and its closed surface, as named STL solids.

The example parts (scripts/make-example-parts.py) are channels of square section, so a
grid of cubes one channel-width wide describes them exactly. Every cube face between an
occupied and an empty cell is a boundary face (two triangles, normal out of the
cavity); faces inside the outlet box form the solid "outlet", the rest "walls". Faces of
equal cells meet edge to edge, so the surface is closed (every edge shared by two
triangles) by construction.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..geometry.stl import write_stl

#: the four corners of a cube face, per (axis, side), in cell units, counter-clockwise
#: seen from outside so that the right-hand normal points out of the cavity
_FACE_CORNERS = {
    (0, +1): [(1, 0, 0), (1, 1, 0), (1, 1, 1), (1, 0, 1)],
    (0, -1): [(0, 0, 0), (0, 0, 1), (0, 1, 1), (0, 1, 0)],
    (1, +1): [(0, 1, 0), (0, 1, 1), (1, 1, 1), (1, 1, 0)],
    (1, -1): [(0, 0, 0), (1, 0, 0), (1, 0, 1), (0, 0, 1)],
    (2, +1): [(0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)],
    (2, -1): [(0, 0, 0), (0, 1, 0), (1, 1, 0), (1, 0, 0)],
}


def boundary_triangles(occupied: np.ndarray, cell_m: float, origin_m=(0.0, 0.0, 0.0),
                       outlet_box_m: tuple | None = None) -> dict[str, np.ndarray]:
    """{"walls": (n, 3, 3), "outlet": (m, 3, 3)} triangles of the cavity's surface in m.
    outlet_box_m = ((x0, y0, z0), (x1, y1, z1)): faces whose centre lies inside are the
    outlet."""
    occ = np.asarray(occupied, bool)
    padded = np.pad(occ, 1)
    origin = np.asarray(origin_m, float)
    solids: dict[str, list] = {"walls": [], "outlet": []}
    for (axis, side), corners in _FACE_CORNERS.items():
        neighbour = np.roll(padded, -side, axis=axis)[1:-1, 1:-1, 1:-1]
        cells = np.argwhere(occ & ~neighbour)
        if not len(cells):
            continue
        quad = cells[:, None, :] + np.asarray(corners)[None, :, :]          # (n, 4, 3)
        quad = origin + cell_m * quad
        centre = quad.mean(axis=1)
        inside = np.zeros(len(quad), bool)
        if outlet_box_m is not None:
            lo, hi = (np.asarray(b, float) for b in outlet_box_m)
            inside = np.all((centre >= lo) & (centre <= hi), axis=1)
        for name, mask in (("walls", ~inside), ("outlet", inside)):
            q = quad[mask]
            solids[name] += [q[:, [0, 1, 2]], q[:, [0, 2, 3]]]
    return {name: (np.concatenate(parts) if parts else np.zeros((0, 3, 3)))
            for name, parts in solids.items()}


def write_ascii_stl(path: Path, solids: dict[str, np.ndarray], scale: float = 1.0) -> Path:
    """A multi-solid ASCII STL (one `solid NAME` per entry, geometry.stl's writer in full
    precision), coordinates times scale (1e3: m to mm): snappyHexMesh makes each solid a
    region, so a patch."""
    path = Path(path)
    texts = []
    for name, tris in solids.items():
        if len(tris):
            one = write_stl(path.with_name(f".{path.name}.{name}"), np.asarray(tris, float) * scale, name)
            texts.append(one.read_text())
            one.unlink()
    path.write_text("".join(texts))
    return path
