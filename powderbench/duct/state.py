"""The powder in the duct section of a continuum duct run at one time, from its fields in
results/ (an archived run keeps none): the mean solids fraction (volume-weighted) and the
granular temperature (solids-weighted), and how the powder left in the hopper is spread
over its four corners. The why of findings 4 (the vibrated walls heat and dilute the
powder in the duct) and 2 and 5 (the corners a tilted gravity fills)."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..geometry import wavy_duct_heights_m
from ..runs import run_dir
from .study import LEVEL, Case


@dataclass(frozen=True)
class DuctState:
    time: str
    alpha: float
    theta_m2_s2: float


def _case_folder(case: Case) -> Path:
    scene, variant = case.scene_and_variant
    return run_dir(scene.name, "continuum", LEVEL, variant) / "case"


def _field(folder: Path, name: str, at: str) -> np.ndarray:
    from foamlib import FoamFile
    return np.asarray(FoamFile(Path(folder / at / name))["internalField"], dtype=float)


def _cells(folder: Path) -> tuple[np.ndarray, np.ndarray]:
    """The cell centres (m) and volumes (m3), written into 0/ when missing."""
    from ..continuum.engine import ContinuumEngine
    from ..continuum.foam import run_utility
    ContinuumEngine.cell_centres(folder, [folder / "0"])
    if not (folder / "0" / "V").exists():
        run_utility(["postProcess", "-func", "writeCellVolumes", "-time", "0"], folder, "writeCellVolumes")
    return _field(folder, "C", "0"), _field(folder, "V", "0")


def duct_state(case: Case, time: str = "0.5") -> DuctState | None:
    """None when the run's fields at `time` are not in results/."""
    scene, _ = case.scene_and_variant
    folder = _case_folder(case)
    if case.engine != "continuum" or not (folder / time / "alpha.particles").exists():
        return None
    centres, volume = _cells(folder)
    y = centres[:, 1]
    alpha, theta = (_field(folder, n, time) for n in ("alpha.particles", "Theta.particles"))
    outlet_top_m, duct_top_m, _, _ = wavy_duct_heights_m(scene.geometry)
    duct = (y > outlet_top_m) & (y < duct_top_m)
    solids = alpha[duct] * volume[duct]
    return DuctState(time, float(solids.sum() / volume[duct].sum()),
                     float(np.sum(theta[duct] * solids) / solids.sum()))


def fullest_corner_share(case: Case) -> float | None:
    """Of the powder left in the hopper at the run's last write, the share in the fullest of
    its four quadrants about the hopper's axis (0.25: the corners hold alike; 1: one holds
    all). A half domain (z >= 0) stands for its mirror image. None without fields."""
    folder = _case_folder(case)
    times = sorted((d for d in folder.glob("[0-9]*") if (d / "alpha.particles").exists()),
                   key=lambda d: float(d.name)) if case.engine == "continuum" else []
    if len(times) < 2:
        return None
    centres, volume = _cells(folder)
    scene, _ = case.scene_and_variant
    _, duct_top_m, _, _ = wavy_duct_heights_m(scene.geometry)
    hopper = centres[:, 1] > duct_top_m
    solids = (_field(folder, "alpha.particles", times[-1].name) * volume)[hopper]
    x, z = centres[hopper, 0], centres[hopper, 2]
    if z.min() >= 0.0:     # the mirror quadrant z < 0 holds what z >= 0 does
        quadrants = [solids[x > 0].sum()] * 2 + [solids[x <= 0].sum()] * 2
    else:
        quadrants = [solids[((x > 0) == east) & ((z > 0) == north)].sum()
                     for east in (True, False) for north in (True, False)]
    return float(max(quadrants) / sum(quadrants)) if sum(quadrants) > 0 else None
