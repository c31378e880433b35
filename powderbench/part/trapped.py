"""The trapped-powder map of a part run's last fields: the cells where the solids fraction
stays above TRAPPED_ALPHA, their mass, their pockets (trapped cells joined through shared
faces, largest first) and where each lies; written as VTK for ParaView (foamToVTK) and as
PNG views along the three axes."""
from __future__ import annotations

from pathlib import Path

import numpy as np
from foamlib import FoamFieldFile, FoamFile
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from ..continuum import outputs
from ..continuum.foam import run_utility

#: the issue's definition of trapped powder: alpha above 0.1 at the end
TRAPPED_ALPHA = 0.1
#: pockets listed in run.json and the report, largest first
MAX_POCKETS = 5


def _internal(path: Path, n: int) -> np.ndarray:
    """A scalar field's cell values (a uniform field comes back as one number)."""
    value = np.asarray(FoamFieldFile(path).internal_field, float)
    return np.full(n, float(value)) if value.ndim == 0 else value


def cell_geometry(case: Path, time_name: str) -> tuple[np.ndarray, np.ndarray]:
    """Cell centres (n, 3) and volumes (n,) from OpenFOAM's own function objects."""
    run_utility(["postProcess", "-func", "writeCellCentres", "-time", time_name], case, "cellCentres")
    run_utility(["postProcess", "-func", "writeCellVolumes", "-time", time_name], case, "cellVolumes")
    volumes = np.asarray(FoamFieldFile(case / time_name / "V").internal_field, float)
    centres = np.asarray(FoamFieldFile(case / time_name / "C").internal_field, float)
    return centres.reshape(-1, 3), volumes.reshape(-1)


def pockets(trapped: np.ndarray, case: Path) -> list[np.ndarray]:
    """Trapped cells grouped by shared internal faces, largest group first."""
    mesh = case / "constant" / "polyMesh"
    owner = np.asarray(FoamFile(mesh / "owner")[None], int)
    neighbour = np.asarray(FoamFile(mesh / "neighbour")[None], int)
    owner = owner[:len(neighbour)]
    both = trapped[owner] & trapped[neighbour]
    n = len(trapped)
    graph = coo_matrix((np.ones(both.sum()), (owner[both], neighbour[both])), shape=(n, n))
    _, labels = connected_components(graph, directed=False)
    groups = [np.flatnonzero((labels == k) & trapped) for k in np.unique(labels[trapped])]
    return sorted(groups, key=len, reverse=True)


def trapped_map(case: Path, out: Path, rho_s: float) -> dict:
    """The map of the newest time: figures for run.json, VTK and PNG files in `out`."""
    times = outputs.time_folders(case)
    last = times[-1].name
    centres, volumes = cell_geometry(case, last)
    alpha = _internal(case / last / "alpha.particles", len(volumes))
    run_utility(["foamToVTK", "-time", last, "-fields", "(alpha.particles)"], case, "foamToVTK")
    vtk = sorted((case / "VTK").glob(f"*_{last}.vtk")) + sorted((case / "VTK").glob("*.vtm"))
    png = out / "trapped.png"
    summary = summarise(centres, alpha, rho_s * alpha * volumes, case)
    draw(centres, alpha, alpha > TRAPPED_ALPHA, png, f"t = {float(last):g} s")
    return {"time_s": float(last), **summary, "png": png.name,
            "vtk": [str(p.relative_to(out)) for p in vtk]}


def summarise(centres: np.ndarray, alpha: np.ndarray, mass: np.ndarray, case: Path) -> dict:
    """The map's figures from a solids fraction and mass per cell of the case's mesh."""
    trapped = alpha > TRAPPED_ALPHA
    found = pockets(trapped, case)
    listed = [{"cells": int(len(p)), "mass_kg": float(mass[p].sum()),
               "centre_m": [float(c) for c in np.average(centres[p], axis=0, weights=mass[p])],
               "lowest_m": [float(c) for c in centres[p].min(axis=0)],
               "highest_m": [float(c) for c in centres[p].max(axis=0)]}
              for p in found[:MAX_POCKETS]]
    return {"alpha_threshold": TRAPPED_ALPHA, "trapped_cells": int(trapped.sum()),
            "cells": int(len(alpha)), "trapped_mass_kg": float(mass[trapped].sum()),
            "mass_left_kg": float(mass.sum()), "pockets": listed, "pocket_count": len(found)}


def draw(centres: np.ndarray, alpha: np.ndarray, trapped: np.ndarray, png: Path,
         title: str) -> None:
    """Three views along the axes: the cavity's cells in grey, the trapped ones by alpha."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    mm = centres * 1e3
    fig, axes = plt.subplots(1, 3, figsize=(12, 4.2))
    shown = None
    for ax, (i, j, label) in zip(axes, ((0, 1, "z"), (0, 2, "y"), (2, 1, "x"))):
        ax.scatter(mm[:, i], mm[:, j], s=6, c="0.85", marker="s", linewidths=0)
        order = np.argsort(alpha[trapped])   # the fullest drawn last, on top
        pts = mm[trapped][order]
        shown = ax.scatter(pts[:, i], pts[:, j], s=10, c=alpha[trapped][order], cmap="viridis",
                           vmin=TRAPPED_ALPHA, vmax=max(0.6, float(alpha.max())), marker="s",
                           linewidths=0)
        ax.set_xlabel("xyz"[i] + " (mm)")
        ax.set_ylabel("xyz"[j] + " (mm)")
        ax.set_title(f"seen along {label}")
        ax.set_aspect("equal")
    if shown is not None and trapped.any():
        fig.colorbar(shown, ax=axes, label="solids fraction (trapped: > 0.1)", shrink=0.8)
    fig.suptitle(f"trapped powder, {title}: {int(trapped.sum())} of {len(alpha)} cells")
    fig.savefig(png, dpi=110)
    plt.close(fig)
