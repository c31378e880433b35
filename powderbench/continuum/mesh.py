"""Scene geometry -> blockMeshDict, from the shared wall outlines (geometry/outline.py).

Plane and axisymmetric scenes are built from quadrilateral blocks in the (x, y) plane:
extruded one cell deep for 2D, or rotated by +-half the wedge angle about the y axis for
an axisymmetric wedge (vertices on the axis collapse, as in OpenFOAM's wedge tutorials).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from ..geometry import funnel_outline, slot_outline
from ..scenes.geometry import ConicalFunnel, SlotHopper, VibratedBox, WavyDuct
from ..scenes.schema import Level, Scene

WEDGE_ANGLE_DEG = 1.0  # paper section 3.1: "a segment angle of 1 degree"
OPEN_PATCHES = ("inlet", "atmosphere", "outlet_plane")
Point = tuple[float, float]


@dataclass(frozen=True)
class Block2D:
    """A quadrilateral block, corners counter-clockwise from bottom-left; `sides` names
    the patch of each side (p0p1, p1p2, p2p3, p3p0), None where the side is interior or
    on the axis."""
    corners: tuple[Point, Point, Point, Point]
    cells: tuple[int, int]
    sides: tuple[str | None, str | None, str | None, str | None]


@dataclass(frozen=True)
class MeshPlan:
    blocks: list[Block2D]
    mode: str                 # "planar" or "wedge"
    depth_m: float = 0.0      # planar: extrusion depth
    wedge_deg: float = WEDGE_ANGLE_DEG

    @property
    def volume_factor(self) -> float:
        """Multiply a mesh volume by this to get the scene's full volume (360/wedge)."""
        return 360.0 / self.wedge_deg if self.mode == "wedge" else 1.0

    def cell_count(self) -> int:
        return sum(b.cells[0] * b.cells[1] for b in self.blocks)

    def patches(self) -> list[str]:
        names = {s for b in self.blocks for s in b.sides if s}
        return sorted(names) + (["front", "back"])


def _n(length_m: float, cell_m: float) -> int:
    return max(1, math.ceil(length_m / cell_m - 1e-9))


def box_plan(g: VibratedBox, level: Level) -> MeshPlan:
    half = g.width_m / 2
    blocks = [Block2D(((-half, 0.0), (half, 0.0), (half, g.height_m), (-half, g.height_m)),
                      (_n(g.width_m, level.continuum.cell_size_m), _n(g.height_m, level.continuum.cell_size_m)),
                      ("floor", "side_walls", "atmosphere", "side_walls"))]
    return MeshPlan(blocks, "planar", depth_m=g.depth_m)


def _points(segments, wall):
    return [s for s in segments if s.wall == wall]


def funnel_plan(g: ConicalFunnel, level: Level) -> MeshPlan:
    """Outlet region (inner and outer block), orifice, cone; r >= 0, wedge about y."""
    c = level.continuum.cell_size_m
    r_o, R_out, R_top = g.orifice_radius_m, g.outlet_radius_m, g.top_radius_m
    h_out = g.outlet_height_m()
    h_or = h_out + g.orifice_length_m
    H = g.total_height_m
    assert funnel_outline(g)[3].start == (r_o, h_out)  # the outline this plan follows
    n_r = _n(r_o, c)
    n_out = _n(h_out, c)
    blocks = [
        Block2D(((0.0, 0.0), (r_o, 0.0), (r_o, h_out), (0.0, h_out)), (n_r, n_out),
                ("outlet_plane", None, None, None)),
        Block2D(((r_o, 0.0), (R_out, 0.0), (R_out, h_out), (r_o, h_out)),
                (_n(R_out - r_o, c), n_out), ("outlet_plane", "outlet", "outlet", None)),
    ]
    if g.orifice_length_m > 0:
        blocks.append(Block2D(((0.0, h_out), (r_o, h_out), (r_o, h_or), (0.0, h_or)),
                              (n_r, _n(g.orifice_length_m, c)), (None, "orifice", None, None)))
    blocks.append(Block2D(((0.0, h_or), (r_o, h_or), (R_top, H), (0.0, H)),
                          (n_r, _n(H - h_or, c)), (None, "cone", "inlet", None)))
    return MeshPlan(blocks, "wedge")


def slot_plan(g: SlotHopper, level: Level) -> MeshPlan:
    """Full width (both halves): outlet in three blocks, slot, hopper trapezoid."""
    c = level.continuum.cell_size_m
    s, W_out, W = g.slot_width_m / 2, g.outlet_width_m / 2, g.top_width_m / 2
    h_out = g.outlet_height_m()
    h_sl = h_out + g.slot_length_m
    H = g.total_height_m
    assert slot_outline(g)[3].start == (s, h_out)
    n_s, n_side, n_out = _n(2 * s, c), _n(W_out - s, c), _n(h_out, c)
    blocks = [
        Block2D(((-W_out, 0.0), (-s, 0.0), (-s, h_out), (-W_out, h_out)), (n_side, n_out),
                ("outlet_plane", None, "outlet", "outlet")),
        Block2D(((-s, 0.0), (s, 0.0), (s, h_out), (-s, h_out)), (n_s, n_out),
                ("outlet_plane", None, None, None)),
        Block2D(((s, 0.0), (W_out, 0.0), (W_out, h_out), (s, h_out)), (n_side, n_out),
                ("outlet_plane", "outlet", "outlet", None)),
    ]
    if g.slot_length_m > 0:
        blocks.append(Block2D(((-s, h_out), (s, h_out), (s, h_sl), (-s, h_sl)),
                              (n_s, _n(g.slot_length_m, c)), (None, "slot", None, "slot")))
    blocks.append(Block2D(((-s, h_sl), (s, h_sl), (W, H), (-W, H)), (n_s, _n(H - h_sl, c)),
                          (None, "hopper", "inlet", "hopper")))
    return MeshPlan(blocks, "planar", depth_m=g.depth_m)


def mesh_plan(scene: Scene, level: Level) -> MeshPlan:
    g = scene.geometry
    if isinstance(g, VibratedBox):
        return box_plan(g, level)
    if isinstance(g, ConicalFunnel):
        return funnel_plan(g, level)
    if isinstance(g, SlotHopper):
        return slot_plan(g, level)
    if isinstance(g, WavyDuct):
        from .mesh3d import duct_plan  # 3D blocks: mesh3d.DuctMeshPlan
        return duct_plan(scene, level)
    raise UnsupportedGeometry(g.kind)


class UnsupportedGeometry(ValueError):
    def __init__(self, kind: str):
        super().__init__(f"geometry.kind = '{kind}': the continuum side has no mesher for it yet; "
                         "supported: vibrated_box, conical_funnel, slot_hopper, wavy_duct")


def block_mesh_dict(plan: MeshPlan) -> dict:
    """blockMeshDict entries (for foamlib) of a plan."""
    if plan.mode == "3d":
        return plan.block_mesh_dict()
    vertices: list[tuple[float, float, float]] = []
    index: dict[tuple[float, float, float], int] = {}

    def vertex(p: Point, side: int) -> int:
        x, y = p
        if plan.mode == "planar":
            xyz = (x, y, 0.0 if side == 0 else plan.depth_m)
        else:
            half = math.radians(plan.wedge_deg) / 2
            xyz = (x * math.cos(half), y, (-1 if side == 0 else 1) * x * math.sin(half))
        key = tuple(round(v, 12) for v in xyz)
        if key not in index:
            index[key] = len(vertices)
            vertices.append(xyz)
        return index[key]

    blocks, faces = [], {}
    for b in plan.blocks:
        front = [vertex(p, 0) for p in b.corners]
        back = [vertex(p, 1) for p in b.corners]
        blocks += ["hex", front + back, [b.cells[0], b.cells[1], 1], "simpleGrading", [1, 1, 1]]
        for i, name in enumerate(b.sides):
            if name:
                j = (i + 1) % 4
                faces.setdefault(name, []).append([front[i], front[j], back[j], back[i]])
        faces.setdefault("front", []).append([front[0], front[3], front[2], front[1]])
        faces.setdefault("back", []).append(back)
    side_type = "empty" if plan.mode == "planar" else "wedge"
    boundary = []
    for name, patch_faces in faces.items():
        kind = side_type if name in ("front", "back") else ("patch" if name in OPEN_PATCHES else "wall")
        # a wedge block on the axis has a collapsed front/back face only where r = 0 on
        # both corners of a side; blockMesh drops those itself.
        boundary.append((name, {"type": kind, "faces": patch_faces}))
    return {"scale": 1, "vertices": [list(v) for v in vertices], "blocks": blocks,
            "edges": [], "boundary": boundary, "mergePatchPairs": []}
