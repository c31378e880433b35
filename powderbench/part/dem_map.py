"""The DEM cross-check's trapped-powder map: the particles left at a DEM run's end binned
into the cells of the continuum's mesh of the same part (each to its nearest cell centre),
so that its solids fraction above TRAPPED_ALPHA, its pockets and its picture read like the
continuum's map (trapped.py). Made from the run's final.dump, so only where the run's
files are (an archived run keeps its count of particles left, not where they are)."""
from __future__ import annotations

import math
import shutil
import tempfile
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

from .trapped import TRAPPED_ALPHA, cell_geometry, draw, summarise


def final_particles(run: Path) -> tuple[np.ndarray, np.ndarray]:
    """Centres (n, 3) and radii (n,) of the particles in a part DEM run's final.dump."""
    lines = (run / "final.dump").read_text().splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS"))
    columns = lines[start].split()[2:]
    rows = np.array([[float(x) for x in line.split()] for line in lines[start + 1:] if line.strip()])
    rows = rows.reshape(-1, len(columns))
    return rows[:, [columns.index(c) for c in ("x", "y", "z")]], rows[:, columns.index("radius")]


def mesh_cells(mesh_dir: Path) -> tuple[np.ndarray, np.ndarray]:
    """Cell centres and volumes of a part's mesh (OpenFOAM's own function objects, run on
    a copy so the mesh folder is left as check_and_mesh wrote it)."""
    with tempfile.TemporaryDirectory() as tmp:
        case = Path(tmp) / "cells"
        shutil.copytree(mesh_dir / "system", case / "system")
        shutil.copytree(mesh_dir / "constant" / "polyMesh", case / "constant" / "polyMesh")
        (case / "0").mkdir()
        return cell_geometry(case, "0")


def dem_trapped_map(run: Path, mesh_dir: Path, rho_s: float, png: Path) -> dict | None:
    """The map of a DEM run's end (None without its final.dump or the part's mesh)."""
    if not (run / "final.dump").is_file() or not (mesh_dir / "constant" / "polyMesh").is_dir():
        return None
    centres, volumes = mesh_cells(mesh_dir)
    xyz, radius = final_particles(run)
    cell = cKDTree(centres).query(xyz)[1] if len(xyz) else np.zeros(0, int)
    solid = np.bincount(cell, weights=4.0 / 3.0 * math.pi * radius ** 3, minlength=len(volumes))
    alpha = solid / volumes
    draw(centres, alpha, alpha > TRAPPED_ALPHA, png, f"DEM, {len(xyz)} particles left")
    return {"particles_left": int(len(xyz)),
            **summarise(centres, alpha, rho_s * solid, mesh_dir)}
