"""3D blockMesh of the wavy ("Morimoto") duct scene: hopper box, wavy duct, outlet box.

Layout (y up, y = 0 at the outlet box's bottom, geometry/outline.py's heights):

- outlet box (outlet_width x outlet_width x outlet_height) and hopper box (hopper_width x
  hopper_width x hopper_height): 3 x 3 blocks in x-z each, the centre column matching the
  duct section where it meets the box;
- the duct (duct_gap x duct_gap, wavelengths * wavelength long): a column of one-cell-thick
  blocks stacked along y. Every layer's corner vertices are placed with
  `wavy_duct_wall_x` (the function the DEM side's STL is built from), so every mesh vertex
  on the wavy walls lies on the sinusoid; between vertices the wall is the chord, whose
  largest departure from the sinusoid is `wall_deviation_m()` (at least 16 layers per
  wavelength keep it near 2% of the amplitude). All faces are planar: each layer is a hex
  sheared in x.

Resolution: the duct has max(4, ceil(gap / cell_size)) cells across its gap (at least 4,
whatever the level) and max(16, wavelength / its cell width) layers per wavelength. The box
blocks have ceil(length / cell_size) cells (level.continuum.cell_size_m is their mean cell size),
graded geometrically from the duct's cell size next to the duct, so the cell size does not
jump at the junctions; where that growth would exceed MAX_CELL_RATIO per cell, cells are
added (this sets the count of coarse levels: about 9,600 cells at 1 mm and above).

Patches: "duct" (duct walls), "hopper" (hopper side walls and its floor around the duct
entrance), "outlet" (outlet box side walls and ceiling), "inlet" (top of the hopper, open),
"outlet_plane" (bottom of the outlet box, open). The full domain is meshed unless the model
selection says "3D half domain (symmetry plane)" (no manipulation and half_domain = true):
then only z >= 0, with a "symmetry" patch at z = 0 and volume_factor 2.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..geometry import wavy_duct_heights_m, wavy_duct_wall_x
from ..scenes.geometry import WavyDuct
from ..scenes.schema import Level, Scene

MIN_GAP_CELLS = 4            # cells across the duct gap, at least
MIN_LAYERS_PER_WAVELENGTH = 16
MAX_CELL_RATIO = 1.25        # geometric grading of the box blocks, per cell
OPEN = ("inlet", "outlet_plane")
SYMMETRY = "symmetry"
XYZ = tuple[float, float, float]

# OpenFOAM's hex cell model: local vertex order and its six faces (outward normals)
HEX_FACES = ((0, 4, 7, 3), (1, 2, 6, 5), (0, 1, 5, 4), (3, 7, 6, 2), (0, 3, 2, 1), (4, 5, 6, 7))


@dataclass(frozen=True)
class Hex:
    """A hex block: corners in OpenFOAM order (local x1 = global x, x2 = y, x3 = z)."""
    corners: tuple[XYZ, ...]
    cells: tuple[int, int, int]
    grading: tuple[float, float, float]
    region: str                      # "outlet", "duct" or "hopper": names its wall faces


@dataclass
class DuctMeshPlan:
    """MeshPlan-like plan of the 3D duct mesh (what case.py and runner.py use: mode,
    patches(), volume_factor, cell_count(); plus block_mesh_dict())."""
    geometry: WavyDuct
    blocks: list[Hex]
    half_domain: bool
    gap_cells: int
    duct_layers: int
    mode: str = "3d"
    _dict: dict | None = field(default=None, repr=False)

    @property
    def volume_factor(self) -> float:
        return 2.0 if self.half_domain else 1.0

    def cell_count(self) -> int:
        return sum(b.cells[0] * b.cells[1] * b.cells[2] for b in self.blocks)

    def patches(self) -> list[str]:
        return sorted(name for name, _ in self.block_mesh_dict()["boundary"])

    def wall_deviation_m(self) -> float:
        """Largest |x_mesh - x_function| along the duct walls between layer vertices
        (the chords of the piecewise-linear wall against the sinusoid)."""
        g = self.geometry
        worst = 0.0
        for b in (b for b in self.blocks if b.region == "duct"):
            (x0, y0, _), (x1, y1, _) = b.corners[0], b.corners[3]
            for i in range(1, 20):
                t = i / 20
                y = y0 + t * (y1 - y0)
                worst = max(worst, abs(x0 + t * (x1 - x0) - wavy_duct_wall_x(g, y)[0]))
        return worst

    def block_mesh_dict(self) -> dict:
        if self._dict is None:
            self._dict = _block_mesh_dict(self)
        return self._dict


def _graded(length: float, mean: float, first: float) -> tuple[int, float]:
    """(cells, expansion ratio last/first) of a box block's edge: ceil(length / mean) cells
    (the level's cell size is the mean box cell size), growing geometrically from `first`
    next to the duct; more cells only where the growth would exceed MAX_CELL_RATIO per
    cell. Uniform when cells of at most `first` already suffice."""
    n = max(1, math.ceil(length / mean - 1e-9))
    if length / n <= first * (1 + 1e-9):
        return n, 1.0
    n = max(n, 2)  # one cell cannot grow

    def edge(r: float) -> float:
        return first * sum(r ** i for i in range(n))

    while True:
        # r > 1 with edge(r) = length (bisection: edge grows with r)
        lo, hi = 1.0, 2.0
        while edge(hi) < length:
            lo, hi = hi, 2 * hi
        for _ in range(100):
            mid = (lo + hi) / 2
            lo, hi = (mid, hi) if edge(mid) < length else (lo, mid)
        r = (lo + hi) / 2
        if r <= MAX_CELL_RATIO:
            return n, r ** (n - 1)
        n += 1


def half_domain_selected(scene: Scene) -> bool:
    from ..scenes.selection import continuum_geometry
    return continuum_geometry(scene)[0].startswith("3D half domain")


def duct_plan(scene: Scene, level: Level) -> DuctMeshPlan:
    g = scene.geometry
    assert isinstance(g, WavyDuct)
    return wavy_duct_plan(g, level.continuum.cell_size_m, half_domain_selected(scene))


def wavy_duct_plan(g: WavyDuct, cell_m: float, half_domain: bool = False) -> DuctMeshPlan:
    y_o, y_d, y_top, _ = wavy_duct_heights_m(g)
    gap = g.duct_gap_m
    n_gap = max(MIN_GAP_CELLS, math.ceil(gap / cell_m - 1e-9))
    if half_domain and n_gap % 2:
        n_gap += 1
    c_gap = gap / n_gap
    per_wave = max(MIN_LAYERS_PER_WAVELENGTH, math.ceil(g.wavelength_m / c_gap - 1e-9))
    layers = per_wave * g.wavelengths
    dy = (y_d - y_o) / layers
    blocks: list[Hex] = []

    def z_columns(width: float | None):
        """(z0, z1, cells, grading) of the z columns of a box, or of the duct (None)."""
        if width is None:
            cols = [(-gap / 2, gap / 2, n_gap, 1.0)]
        else:
            n_o, r = _graded((width - gap) / 2, cell_m, c_gap)
            cols = [(-width / 2, -gap / 2, n_o, 1 / r), (-gap / 2, gap / 2, n_gap, 1.0),
                    (gap / 2, width / 2, n_o, r)]
        if half_domain:  # keep z >= 0: the centre column is halved
            cols = [(max(z0, 0.0), z1, n if z0 >= 0 else n // 2, r) for z0, z1, n, r in cols
                    if z1 > 0]
        return cols

    def box(width: float, y0: float, y1: float, y_join: float, ny: int, gy: float, region: str):
        """3 x 3 blocks; the centre column's x edges are the duct walls at y_join."""
        x_l, x_r = wavy_duct_wall_x(g, y_join)
        n_o, r = _graded((width - gap) / 2, cell_m, c_gap)
        for xa, xb, nx, gx in ((-width / 2, x_l, n_o, 1 / r), (x_l, x_r, n_gap, 1.0),
                               (x_r, width / 2, n_o, r)):
            for z0, z1, nz, gz in z_columns(width):
                blocks.append(_hex(xa, xb, xa, xb, y0, y1, z0, z1, (nx, ny, nz), (gx, gy, gz),
                                   region))

    # outlet box: finest at its ceiling (the duct exit), growing downwards
    ny_o, ry_o = _graded(y_o, cell_m, dy)
    box(g.outlet_width_m, 0.0, y_o, y_o, ny_o, 1 / ry_o, "outlet")
    # duct: one layer per block, corners from the shared wall function
    for k in range(layers):
        y0 = y_o + k * dy
        y1 = y_d if k == layers - 1 else y_o + (k + 1) * dy
        xl0, xr0 = wavy_duct_wall_x(g, y0)
        xl1, xr1 = wavy_duct_wall_x(g, y1)
        for z0, z1, nz, gz in z_columns(None):
            blocks.append(_hex(xl0, xr0, xl1, xr1, y0, y1, z0, z1, (n_gap, 1, nz), (1.0, 1.0, gz),
                               "duct"))
    # hopper box: finest at its floor (the duct entrance), growing upwards
    ny_h, ry_h = _graded(y_top - y_d, cell_m, dy)
    box(g.hopper_width_m, y_d, y_top, y_d, ny_h, ry_h, "hopper")
    return DuctMeshPlan(g, blocks, half_domain, n_gap, layers)


def _hex(xl0, xr0, xl1, xr1, y0, y1, z0, z1, cells, grading, region) -> Hex:
    """Hex with x from xl to xr at the bottom (y0) and at the top (y1)."""
    c = ((xl0, y0, z0), (xr0, y0, z0), (xr1, y1, z0), (xl1, y1, z0),
         (xl0, y0, z1), (xr0, y0, z1), (xr1, y1, z1), (xl1, y1, z1))
    return Hex(c, cells, grading, region)


def _block_mesh_dict(plan: DuctMeshPlan) -> dict:
    g = plan.geometry
    _, _, y_top, _ = wavy_duct_heights_m(g)
    vertices: list[XYZ] = []
    index: dict[tuple[float, float, float], int] = {}

    def vertex(p: XYZ) -> int:
        key = tuple(round(v, 12) + 0.0 for v in p)
        if key not in index:
            index[key] = len(vertices)
            vertices.append(p)
        return index[key]

    blocks, owners = [], {}
    for bi, b in enumerate(plan.blocks):
        ids = [vertex(p) for p in b.corners]
        blocks += ["hex", ids, list(b.cells), "simpleGrading", list(b.grading)]
        for face in HEX_FACES:
            f = [ids[i] for i in face]
            owners.setdefault(frozenset(f), []).append((bi, f))
    tol = 1e-9
    faces: dict[str, list] = {}
    for shared in owners.values():
        if len(shared) == 2:
            continue
        assert len(shared) == 1, "a block face is shared by more than two blocks"
        bi, f = shared[0]
        if all(abs(vertices[i][1]) < tol for i in f):
            name = "outlet_plane"
        elif all(abs(vertices[i][1] - y_top) < tol for i in f):
            name = "inlet"
        elif plan.half_domain and all(abs(vertices[i][2]) < tol for i in f):
            name = SYMMETRY
        else:
            name = plan.blocks[bi].region
        faces.setdefault(name, []).append(f)
    boundary = []
    for name in sorted(faces):
        kind = "patch" if name in OPEN else ("symmetry" if name == SYMMETRY else "wall")
        boundary.append((name, {"type": kind, "faces": faces[name]}))
    return {"scale": 1, "vertices": [list(v) for v in vertices], "blocks": blocks,
            "edges": [], "boundary": boundary, "mergePatchPairs": []}
