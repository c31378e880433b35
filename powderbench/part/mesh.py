"""The part's cavity meshed with OpenFOAM's own tools: surfaceCheck on the surface,
blockMesh for a background of the level's cell size, snappyHexMesh (castellated and
snapped, no layers) kept to the cavity by a point inside it, checkMesh on the result.

The background's cell faces start at the part's lowest corner, so a part whose walls lie
on that grid (the example channels, made of cubes) is cut exactly by the castellated mesh
alone; snapping it would only move its points (the U-bend: non-orthogonality 15 deg
snapped, 0 castellated). So the castellated mesh is kept when its cells fill the STL's
volume (to EXACT_VOLUME), and snapped otherwise. Each STL solid becomes a patch of its
name: the outlet a `patch`, the others `wall`.
"""
from __future__ import annotations

import math
import re
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
from foamlib import FoamFile

from ..continuum.foam import run_utility
from .surface import PartSurface, thickness_m
from .voxels import write_ascii_stl

#: background cells beyond the part on each side
MARGIN_CELLS = 2
#: a castellated mesh whose volume is the STL's to this is the cavity: it is not snapped
EXACT_VOLUME = 1e-6
#: snappyHexMesh's mesh-quality limits: OpenFOAM's caseDicts/meshQualityDict defaults
MESH_QUALITY = {
    "maxNonOrtho": 65, "maxBoundarySkewness": 20, "maxInternalSkewness": 4, "maxConcave": 80,
    "minVol": 1e-13, "minTetQuality": 1e-15, "minArea": -1, "minTwist": 0.02,
    "minDeterminant": 0.001, "minFaceWeight": 0.05, "minVolRatio": 0.01,
    "minTriangleTwist": -1, "nSmoothScale": 4, "errorReduction": 0.75,
    "relaxed": {"maxNonOrtho": 75},
}


@dataclass
class MeshQuality:
    """checkMesh's verdict and the figures run.json records."""
    ok: bool
    cells: int
    max_non_orthogonality_deg: float
    max_skewness: float
    failed_checks: int
    patches: dict = field(default_factory=dict)     # name -> faces
    volume_m3: float = math.nan
    snapped: bool = False                           # False: the castellated mesh is exact

    def as_dict(self) -> dict:
        return asdict(self)


def _write(path: Path, entries: dict) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    with FoamFile(path) as f:
        for key, value in entries.items():
            f[key] = value


def background(part: PartSurface, cell_m: float) -> dict:
    """blockMeshDict entries: one block of cubes over the part and MARGIN_CELLS beyond."""
    lo, hi = part.bounds_m()
    n = np.ceil((hi - lo) / cell_m - 1e-6).astype(int) + 2 * MARGIN_CELLS
    start = lo - MARGIN_CELLS * cell_m
    end = start + n * cell_m
    x0, y0, z0 = (float(v) for v in start)
    x1, y1, z1 = (float(v) for v in end)
    vertices = [[x0, y0, z0], [x1, y0, z0], [x1, y1, z0], [x0, y1, z0],
                [x0, y0, z1], [x1, y0, z1], [x1, y1, z1], [x0, y1, z1]]
    return {"scale": 1, "vertices": vertices,
            "blocks": ["hex", [0, 1, 2, 3, 4, 5, 6, 7], [int(c) for c in n], "simpleGrading", [1, 1, 1]],
            "edges": [], "boundary": [("background", {"type": "patch", "faces": [
                [0, 3, 2, 1], [4, 5, 6, 7], [0, 1, 5, 4], [2, 3, 7, 6], [0, 4, 7, 3], [1, 2, 6, 5]]})],
            "mergePatchPairs": []}


def inside_point(part: PartSurface, cell_m: float) -> list[float]:
    """A point in the cavity off every background face and edge (snappyHexMesh keeps the
    cells connected to it)."""
    _, _, point = thickness_m(part)
    lo, _ = part.bounds_m()
    offset = (point - lo) / cell_m
    nudged = np.floor(offset) + np.clip(offset - np.floor(offset), 0.1234, 0.8766)
    return [float(v) for v in lo + nudged * cell_m]


def snappy_dict(part: PartSurface, cell_m: float, snap: bool = True) -> dict:
    regions = {name: {"name": name} for name in part.solids if len(part.solids[name])}
    patch_info = {name: {"level": [0, 0], "patchInfo": {"type": "patch" if name == part.outlet else "wall"}}
                  for name in regions}
    return {
        "castellatedMesh": True, "snap": snap, "addLayers": False,
        "geometry": {"part.stl": {"type": "triSurfaceMesh", "name": "part", "regions": regions}},
        "castellatedMeshControls": {
            "maxLocalCells": 2_000_000, "maxGlobalCells": 4_000_000, "minRefinementCells": 0,
            "maxLoadUnbalance": 0.1, "nCellsBetweenLevels": 2, "features": [],
            "refinementSurfaces": {"part": {"level": [0, 0], "regions": patch_info}},
            "resolveFeatureAngle": 30, "refinementRegions": {},
            "locationInMesh": inside_point(part, cell_m), "allowFreeStandingZoneFaces": True},
        "snapControls": {"nSmoothPatch": 3, "tolerance": 2.0, "nSolveIter": 30, "nRelaxIter": 5,
                         "nFeatureSnapIter": 10, "implicitFeatureSnap": True,
                         "explicitFeatureSnap": False, "multiRegionFeatureSnap": False},
        "addLayersControls": {"relativeSizes": True, "layers": {}, "expansionRatio": 1.0,
                              "finalLayerThickness": 0.3, "minThickness": 0.1, "nGrow": 0,
                              "featureAngle": 60, "nRelaxIter": 3, "nSmoothSurfaceNormals": 1,
                              "nSmoothNormals": 3, "nSmoothThickness": 10,
                              "maxFaceThicknessRatio": 0.5, "maxThicknessToMedialRatio": 0.3,
                              "minMedialAxisAngle": 90, "nBufferCellsNoExtrude": 0,
                              "nLayerIter": 50},
        "meshQualityControls": MESH_QUALITY,
        "mergeTolerance": 1e-6,
    }


def write_mesh_case(case: Path, part: PartSurface, cell_m: float) -> None:
    case.mkdir(parents=True, exist_ok=True)
    write_ascii_stl(case / "constant" / "triSurface" / "part.stl", part.solids)
    _write(case / "system" / "controlDict", {
        "application": "snappyHexMesh", "startFrom": "startTime", "startTime": 0,
        "stopAt": "endTime", "endTime": 1, "deltaT": 1, "writeControl": "timeStep",
        "writeInterval": 1, "writeFormat": "ascii", "writePrecision": 10})
    _write(case / "system" / "fvSchemes", {
        "ddtSchemes": {"default": "steadyState"}, "gradSchemes": {"default": ("Gauss", "linear")},
        "divSchemes": {"default": "none"}, "laplacianSchemes": {"default": ("Gauss", "linear", "corrected")},
        "interpolationSchemes": {"default": "linear"}, "snGradSchemes": {"default": "corrected"}})
    _write(case / "system" / "fvSolution", {"solvers": {}, "relaxationFactors": {}})
    _write(case / "system" / "blockMeshDict", background(part, cell_m))
    _write(case / "system" / "snappyHexMeshDict", snappy_dict(part, cell_m))


_CELLS = re.compile(r"^\s*cells:\s+(\d+)", re.M)
_NON_ORTHO = re.compile(r"Mesh non-orthogonality Max:\s+([\d.eE+-]+)")
_SKEW = re.compile(r"Max skewness = ([\d.eE+-]+)")
_FAILED = re.compile(r"Failed (\d+) mesh checks")
_VOLUME = re.compile(r"Total volume = ([\d.eE+-]+)\.\s")
_PATCH = re.compile(r"^\s+(\S+)\s+(\d+)\s+\d+\s+(?:ok|\S+)", re.M)


def parse_check_mesh(log: str, patch_names: list[str]) -> MeshQuality:
    cells = _CELLS.search(log)
    ortho = _NON_ORTHO.search(log)
    skew = _SKEW.search(log)
    failed = _FAILED.search(log)
    volume = _VOLUME.search(log)
    patches = {m.group(1): int(m.group(2)) for m in _PATCH.finditer(log) if m.group(1) in patch_names}
    return MeshQuality(ok="Mesh OK." in log, cells=int(cells.group(1)) if cells else 0,
                       max_non_orthogonality_deg=float(ortho.group(1)) if ortho else math.nan,
                       max_skewness=float(skew.group(1)) if skew else math.nan,
                       failed_checks=int(failed.group(1)) if failed else 0, patches=patches,
                       volume_m3=float(volume.group(1)) if volume else math.nan)


def mesh_part(case: Path, part: PartSurface, cell_m: float) -> MeshQuality:
    """Mesh the cavity into case/ (constant/polyMesh) and return checkMesh's verdict.
    Raises RuntimeError with the utility's own message if one fails."""
    write_mesh_case(case, part, cell_m)
    run_utility(["surfaceCheck", "constant/triSurface/part.stl"], case, "surfaceCheck")
    names = [n for n, t in part.solids.items() if len(t)]
    quality = None
    for snap in (False, True):
        _write(case / "system" / "snappyHexMeshDict", snappy_dict(part, cell_m, snap))
        run_utility(["blockMesh"], case, "blockMesh")
        run_utility(["snappyHexMesh", "-overwrite"], case, "snappyHexMesh", timeout_s=1800)
        quality = parse_check_mesh(run_utility(["checkMesh"], case, "checkMesh"), names)
        quality.snapped = snap
        if abs(quality.volume_m3 / part.volume_m3() - 1) <= EXACT_VOLUME:
            break
    return quality
