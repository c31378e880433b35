"""A part's cavity surface from its STL, checked before any compute.

The STL is the surface of the cavity the powder fills (the part's internal channels), one
solid or several (ASCII `solid NAME` sections); the drain opening is a named solid of it,
or a box that picks the faces inside it. Each check refuses with what it found, where,
and what would be allowed:
- the surface is closed (every edge shared by exactly two triangles) and consistently
  oriented (each edge run once each way), so that it bounds one cavity;
- an outlet exists and shares edges with the rest of the surface (it opens the cavity);
- the units give a plausible part (PLAUSIBLE_SIZE_M across);
- the cavity is at least MIN_CELLS_ACROSS cells of the level thick (local thickness: the
  distance along each face's inward normal to the opposite face).
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..geometry.stl import edge_report, enclosed_volume_m3, open_edges

#: the scale of each accepted --units value
UNITS_M = {"mm": 1e-3, "m": 1.0}
#: a part's largest extent must lie in this range (an AM channel of a fraction of a mm up
#: to a build volume of about a metre)
PLAUSIBLE_SIZE_M = (1e-3, 1.0)
#: cells across the thinnest part of the cavity, at least (a wall-bounded flow needs a
#: centre cell between two wall cells)
MIN_CELLS_ACROSS = 3
#: thickness rays are cast from at most this many faces (the largest), each against all
MAX_THICKNESS_RAYS = 4000


#: an STL solid becomes an OpenFOAM patch of its name
PATCH_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
#: rays per chunk of the thickness cast, times the triangles, at most (memory: 3 doubles each)
RAY_BUDGET = 2_000_000


class PartRefusal(ValueError):
    """A part the suite will not mesh; the message names what, where and what is allowed."""


@dataclass
class PartSurface:
    name: str
    solids: dict[str, np.ndarray]        # name -> (n, 3, 3) triangles in m
    outlet: str                          # the solid that is the drain opening
    cache: dict = field(default_factory=dict, repr=False)   # thickness_m's result

    @property
    def triangles(self) -> np.ndarray:
        return np.concatenate([t for t in self.solids.values() if len(t)])

    def bounds_m(self) -> tuple[np.ndarray, np.ndarray]:
        t = self.triangles.reshape(-1, 3)
        return t.min(axis=0), t.max(axis=0)

    def size_m(self) -> float:
        lo, hi = self.bounds_m()
        return float((hi - lo).max())

    def volume_m3(self) -> float:
        """The enclosed volume (positive for outward normals)."""
        return enclosed_volume_m3(self.triangles)


def read_solids(path: Path) -> dict[str, np.ndarray]:
    """The STL's solids by name (numpy-stl; a binary STL is one solid, named 'walls')."""
    from stl import mesh as stl_mesh
    path = Path(path)
    if not path.is_file():
        raise PartRefusal(f"PART = {path}: no such file; allowed an STL file of the cavity's surface")
    head = path.read_bytes()[:512]
    solids: dict[str, list] = {}
    try:
        if head.lstrip().startswith(b"solid") and b"facet" in path.read_bytes()[:4096]:
            for m in stl_mesh.Mesh.from_multi_file(str(path)):
                name = (m.name.decode() if isinstance(m.name, bytes) else str(m.name)).strip() or "walls"
                solids.setdefault(name, []).append(np.asarray(m.vectors, float))
        else:
            solids["walls"] = [np.asarray(stl_mesh.Mesh.from_file(str(path)).vectors, float)]
    except (ValueError, AssertionError, RuntimeError) as err:
        raise PartRefusal(f"PART = {path}: not a readable STL ({err})") from None
    out = {k: np.concatenate(v) for k, v in solids.items()}
    if not sum(len(v) for v in out.values()):
        raise PartRefusal(f"PART = {path}: the STL has no triangles")
    bad = [k for k in out if not PATCH_NAME.fullmatch(k)]
    if bad:
        raise PartRefusal(f"PART = {path}: solid name {bad[0]!r} cannot name a patch; allowed "
                          "letters, digits and _ (starting with a letter or _)")
    return out


def load_part(path: Path, units: str, outlet: str | tuple = "outlet") -> PartSurface:
    """The part's surface in m with its outlet, refused (PartRefusal) on any failed check
    but the thickness (which needs a level: check_thickness)."""
    if units not in UNITS_M:
        raise PartRefusal(f"--units = {units!r}: allowed {', '.join(UNITS_M)}")
    solids = {k: v * UNITS_M[units] for k, v in read_solids(path).items()}
    part = PartSurface(Path(path).stem, solids, "outlet")
    _check_size(part, units)
    _check_closed(part, Path(path).name)
    if isinstance(outlet, str):
        if outlet not in solids:
            raise PartRefusal(f"--outlet = {outlet!r}: no solid of that name in {Path(path).name} "
                              f"(its solids: {', '.join(solids)}); allowed a solid's name or a box "
                              "x0,y0,z0,x1,y1,z1 in the part's units")
        part.outlet = outlet
    else:
        part = _outlet_from_box(part, outlet, units)
    _check_outlet_touches(part)
    _check_one_piece(part, Path(path).name)
    return part


def _check_size(part: PartSurface, units: str) -> None:
    size = part.size_m()
    lo, hi = PLAUSIBLE_SIZE_M
    if not lo <= size <= hi:
        other = [u for u in UNITS_M if u != units]
        alt = "; ".join(f"with --units {u} it would be {size / UNITS_M[units] * UNITS_M[u]:.4g} m"
                        for u in other)
        raise PartRefusal(f"--units = {units}: the part would be {size:.4g} m across, outside "
                          f"{lo:g}-{hi:g} m for an AM part ({alt})")


def _mm(point) -> str:
    return "(" + ", ".join(f"{1e3 * v:.4g}" for v in point) + ") mm"


def _check_closed(part: PartSurface, file_name: str) -> None:
    tris = part.triangles
    rims = open_edges(tris)
    if rims:
        raise PartRefusal(
            f"{file_name}: the surface is not closed: {len(rims)} edge(s) belong to one "
            f"triangle only (the first at {_mm(np.mean(rims[0], axis=0))}); allowed a closed "
            "surface bounding the cavity (every edge shared by two triangles)")
    report = edge_report(tris)
    if report["repeated"] or report["unmatched"]:
        bad = (report["repeated"] or report["unmatched"])[0]
        raise PartRefusal(
            f"{file_name}: the faces are not consistently oriented or not manifold "
            f"({len(report['repeated'])} edge(s) run the same way in two triangles, "
            f"{len(report['unmatched'])} without a twin; the first at {_mm(np.mean(bad, axis=0))}); "
            "allowed a manifold surface whose normals all point out of (or all into) the cavity")
    if part.volume_m3() < 0:    # all inward: turn them out, the convention below
        part.solids = {k: v[:, ::-1] for k, v in part.solids.items()}


def _outlet_from_box(part: PartSurface, box: tuple, units: str) -> PartSurface:
    corners = np.asarray(box, float) * UNITS_M[units]
    lo, hi = corners.min(axis=0), corners.max(axis=0)      # corners in any order
    solids, outlet = {}, []
    for name, tris in part.solids.items():
        inside = np.all((tris.mean(axis=1) >= lo) & (tris.mean(axis=1) <= hi), axis=1)
        solids[name] = tris[~inside]
        outlet.append(tris[inside])
    outlet = np.concatenate(outlet)
    if not len(outlet):
        lo_b, hi_b = (", ".join(f"{v / UNITS_M[units]:.6g}" for v in b) for b in part.bounds_m())
        raise PartRefusal(f"--outlet box {box} ({units}): no face of the cavity lies inside it; "
                          f"allowed a box around the drain opening, within the part's bounds "
                          f"({lo_b}) to ({hi_b}) {units}")
    if "outlet" in solids and len(solids["outlet"]):
        raise PartRefusal("--outlet box: the STL has a solid named 'outlet' already; name it "
                          "with --outlet outlet, or rename the solid")
    solids = {k: v for k, v in solids.items() if len(v)}
    solids["outlet"] = outlet
    return PartSurface(part.name, solids, "outlet")


def _check_outlet_touches(part: PartSurface) -> None:
    outlet = part.solids[part.outlet]
    rest = [v for k, v in part.solids.items() if k != part.outlet and len(v)]
    if not len(outlet):
        raise PartRefusal(f"--outlet = {part.outlet!r}: the solid has no faces")
    if not rest:
        raise PartRefusal(f"--outlet = {part.outlet!r}: it is the whole surface; allowed an "
                          "opening that is part of the cavity's surface")
    a = {tuple(e) for e in np.round(outlet.reshape(-1, 3), 12).tolist()}
    b = {tuple(e) for e in np.round(np.concatenate(rest).reshape(-1, 3), 12).tolist()}
    if not a & b:
        raise PartRefusal(f"--outlet = {part.outlet!r}: it does not touch the cavity (no vertex "
                          "shared with the rest of the surface); allowed an opening in the "
                          "cavity's surface")


def _check_one_piece(part: PartSurface, file_name: str) -> None:
    """One cavity: the triangles connected through shared vertices form one piece (another
    piece would be meshed or not as the inside point falls, without an outlet of its own)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    tris = part.triangles
    _, ids = np.unique(np.round(tris.reshape(-1, 3), 12), axis=0, return_inverse=True)
    ids = ids.reshape(-1, 3)
    n_tri, n_vert = len(ids), int(ids.max()) + 1
    rows = np.repeat(np.arange(n_tri), 3)
    incidence = coo_matrix((np.ones(3 * n_tri), (rows, ids.ravel())), shape=(n_tri, n_vert)).tocsr()
    pieces, label = connected_components(incidence @ incidence.T, directed=False)
    if pieces > 1:
        sizes = np.bincount(label)
        far = tris[label == int(np.argmin(sizes))].reshape(-1, 3).mean(axis=0)
        raise PartRefusal(f"{file_name}: the surface is {pieces} separate pieces (the smallest, "
                          f"{int(sizes.min())} triangles, around {_mm(far)}); allowed one closed "
                          "surface around one cavity")


def _ray_hits(tris: np.ndarray, origin: np.ndarray, direction: np.ndarray,
              min_t: float) -> np.ndarray:
    """(rays, triangles) distances along each ray to each triangle it meets beyond min_t
    (Moller-Trumbore), inf where it misses."""
    e1, e2 = tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0]
    o, d = origin[:, None, :], direction[:, None, :]
    p = np.cross(d, e2[None])
    det = np.einsum("rtk,rtk->rt", np.broadcast_to(e1[None], p.shape), p)
    ok = np.abs(det) > 1e-30
    inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
    s = o - tris[None, :, 0]
    u = np.einsum("rtk,rtk->rt", s, p) * inv
    q = np.cross(s, np.broadcast_to(e1[None], s.shape))
    v = np.einsum("rtk,rtk->rt", np.broadcast_to(d, q.shape), q) * inv
    t = np.einsum("rtk,rtk->rt", np.broadcast_to(e2[None], q.shape), q) * inv
    hit = ok & (u >= -1e-9) & (v >= -1e-9) & (u + v <= 1 + 1e-9) & (t > min_t)
    return np.where(hit, t, np.inf)


def contains(part: PartSurface, point: np.ndarray) -> bool:
    """Whether a point is inside the closed surface."""
    return bool(contains_points(part, np.asarray(point, float)[None, :])[0])


def contains_points(part: PartSurface, points: np.ndarray) -> np.ndarray:
    """Which of the (n, 3) points are inside the closed surface: an odd number of crossings
    along a direction no face of a grid-aligned part lies along (chunks of RAY_BUDGET)."""
    direction = np.array([[0.5773, 0.5574, 0.5966]])
    direction /= np.linalg.norm(direction)
    tris = part.triangles
    points = np.asarray(points, float).reshape(-1, 3)
    chunk = max(1, RAY_BUDGET // max(1, len(tris)))
    inside = np.zeros(len(points), bool)
    for i in range(0, len(points), chunk):
        hits = _ray_hits(tris, points[i:i + chunk], direction, 0.0)
        inside[i:i + chunk] = np.isfinite(hits).sum(axis=1) % 2 == 1
    return inside


def thickness_m(part: PartSurface, max_rays: int = MAX_THICKNESS_RAYS) -> tuple[float, np.ndarray, np.ndarray]:
    """(the thinnest local thickness, where (its ray's start), a point inside the cavity):
    from the centroid of each of the largest faces, the distance along its inward normal
    to the nearest other face; the inside point is the middle of the longest such ray that
    contains() confirms. Computed once per part. Only the max_rays largest faces cast rays,
    so a thin spot made only of small faces can be missed."""
    if part.cache.get("thickness") is not None:
        return part.cache["thickness"]
    tris = part.triangles
    normal = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    area = np.linalg.norm(normal, axis=1)
    chosen = np.argsort(-area)[:max_rays]
    origin = tris[chosen].mean(axis=1)
    direction = -normal[chosen] / area[chosen, None]        # inward (normals point out)
    hits = np.full(len(chosen), np.inf)
    chunk = max(1, RAY_BUDGET // len(tris))
    min_t = 1e-6 * math.sqrt(area.max())
    for start in range(0, len(chosen), chunk):
        sl = slice(start, start + chunk)
        hits[sl] = _ray_hits(tris, origin[sl], direction[sl], min_t).min(axis=1)
    if not np.isfinite(hits).any():
        raise PartRefusal(f"{part.name}: no inward ray meets the surface again; allowed a closed "
                          "surface with its normals out of the cavity")
    i = int(np.argmin(hits))
    inside = None
    for j in np.argsort(-np.where(np.isfinite(hits), hits, -np.inf))[:50]:
        candidate = origin[j] + direction[j] * hits[j] / 2
        if np.isfinite(hits[j]) and contains(part, candidate):
            inside = candidate
            break
    if inside is None:
        raise PartRefusal(f"{part.name}: no point found inside the cavity (50 rays tried); "
                          "allowed a closed surface with its normals out of the cavity")
    part.cache["thickness"] = (float(hits[i]), origin[i], inside)
    return part.cache["thickness"]


def _cells_text(cells: float) -> str:
    """Three figures, but never rounded up to the allowed MIN_CELLS_ACROSS (2.99999: 2.99)."""
    text = f"{cells:.3g}"
    return text if float(text) < MIN_CELLS_ACROSS else f"{math.floor(100 * cells) / 100:g}"


def check_thickness(part: PartSurface, level: str, cell_m: float, levels: dict[str, float]) -> float:
    """The thinnest thickness, refused when the level's cells put fewer than
    MIN_CELLS_ACROSS across it (naming the coarsest level that would resolve it)."""
    thin, where, _ = thickness_m(part)
    # an STL's float32 coordinates put a 1.5 mm channel at 1.4999998 mm: not a thinner one
    lo, hi = part.bounds_m()
    slack = 4 * 2.0 ** -23 * float(np.abs(np.concatenate([lo, hi])).max())
    if thin + slack < MIN_CELLS_ACROSS * cell_m:
        fine = [n for n, c in sorted(levels.items(), key=lambda kv: -kv[1])
                if thin + slack >= MIN_CELLS_ACROSS * c]
        hint = (f"level '{fine[0]}' ({1e3 * levels[fine[0]]:g} mm cells) resolves it" if fine else
                f"no level does: the finest has {1e3 * min(levels.values()):g} mm cells")
        raise PartRefusal(
            f"--level = {level}: the cavity is {1e3 * thin:.3g} mm thin at "
            f"({1e3 * where[0]:.4g}, {1e3 * where[1]:.4g}, {1e3 * where[2]:.4g}) mm, "
            f"{_cells_text(thin / cell_m)} cells of {1e3 * cell_m:g} mm; allowed at least "
            f"{MIN_CELLS_ACROSS} cells across: {hint}")
    return thin
