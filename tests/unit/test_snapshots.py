"""Cell centres for the closure study's pictures (powderbench/case_fields.py) from
a hand-written OpenFOAM polyMesh of two unit cubes side by side: the centres must be
(0.5, 0.5, 0.5) and (1.5, 0.5, 0.5) to round-off (each is the mean of six face centres of
a cube). The orifice window of each hopper holds its opening."""
from __future__ import annotations

import numpy as np
import pytest

from powderbench.scenes import load_scene
from powderbench import case_fields
from powderbench.tradeoff import snapshots

HEADER = "FoamFile\n{{\n    version 2.0;\n    format ascii;\n    class {cls};\n    object {obj};\n}}\n"


def write(path, cls, obj, body):
    path.write_text(HEADER.format(cls=cls, obj=obj) + body + "\n")


def two_cubes(case):
    mesh = case / "constant" / "polyMesh"
    mesh.mkdir(parents=True)
    pts = [(x, y, z) for z in (0, 1) for y in (0, 1) for x in (0, 1, 2)]
    idx = {p: i for i, p in enumerate(pts)}

    def quad(*corners):
        return [idx[c] for c in corners]
    faces = [quad((1, 0, 0), (1, 1, 0), (1, 1, 1), (1, 0, 1))]          # internal x = 1
    owners, neighbours = [0], [1]
    for cell, x0 in ((0, 0), (1, 1)):
        x1 = x0 + 1
        sides = [quad((x0, 0, 0), (x1, 0, 0), (x1, 0, 1), (x0, 0, 1)),    # y = 0
                 quad((x0, 1, 0), (x0, 1, 1), (x1, 1, 1), (x1, 1, 0)),    # y = 1
                 quad((x0, 0, 0), (x0, 1, 0), (x1, 1, 0), (x1, 0, 0)),    # z = 0
                 quad((x0, 0, 1), (x1, 0, 1), (x1, 1, 1), (x0, 1, 1))]    # z = 1
        faces += sides
        owners += [cell] * 4
    faces += [quad((0, 0, 0), (0, 0, 1), (0, 1, 1), (0, 1, 0)), quad((2, 0, 0), (2, 1, 0), (2, 1, 1), (2, 0, 1))]
    owners += [0, 1]
    write(mesh / "points", "vectorField", "points",
          f"{len(pts)}\n(\n" + "\n".join(f"({x} {y} {z})" for x, y, z in pts) + "\n)")
    write(mesh / "faces", "faceList", "faces",
          f"{len(faces)}\n(\n" + "\n".join(f"4({' '.join(map(str, f))})" for f in faces) + "\n)")
    write(mesh / "owner", "labelList", "owner", f"{len(owners)}\n(\n" + "\n".join(map(str, owners)) + "\n)")
    write(mesh / "neighbour", "labelList", "neighbour",
          f"{len(neighbours)}\n(\n" + "\n".join(map(str, neighbours)) + "\n)")


def test_cell_centres_of_two_cubes(tmp_path):
    two_cubes(tmp_path)
    c = case_fields.cell_centres(tmp_path)
    assert c == pytest.approx(np.array([[0.5, 0.5, 0.5], [1.5, 0.5, 0.5]]), abs=1e-12)


@pytest.mark.parametrize("name", ["conical_hopper", "slot_hopper"])
def test_orifice_window_holds_the_opening(name):
    g = load_scene(name).geometry
    x0, x1, y0, y1 = snapshots.orifice_window(g)
    half = g.passage_m() / (1 if name == "conical_hopper" else 2)
    assert x0 <= 0 < half < x1
    assert y0 < g.outlet_height_m() < y1


# ------------------------------------------- the vibrated bed's top in both engines
def _vtk_frame(path, points, radius):
    n = len(points)
    coords = " ".join(f"{c:g}" for p in points for c in p)
    path.write_text(f"# vtk DataFile Version 2.0\nx\nASCII\nDATASET POLYDATA\nPOINTS {n} float\n"
                    f"{coords}\nPOINT_DATA {n}\nFIELD FieldData 1\nradius 1 {n} float\n"
                    + " ".join([f"{radius:g}"] * n) + "\n")


def test_the_surface_is_drawn_over_the_frames_at_the_nearest_written_time(tmp_path, monkeypatch):
    from powderbench import pictures
    case, run = tmp_path / "case", tmp_path / "dem"
    (run / "dumps").mkdir(parents=True)
    for t in ("0", "0.3", "0.6"):
        (case / t).mkdir(parents=True)
        (case / t / "alpha.particles").write_text("")
    # frames at steps 1000 + 30000 k with dt 1e-5 s after a fill that ended at step 1000:
    # t = 0, 0.3 and 0.6 s
    rng = np.random.default_rng(1)
    for k in range(3):
        pts = np.column_stack([rng.uniform(-0.05, 0.05, 200), rng.uniform(0, 0.02, 200),
                               np.zeros(200)])
        _vtk_frame(run / "dumps" / f"particles_{1000 + 30000 * k}.vtk", pts, 8.75e-4)
    assert pictures.frame_time_s(run / "dumps" / "particles_31000.vtk", 1000, 1e-5) == \
        pytest.approx(0.3)
    asked = []
    gx, gy = np.meshgrid(np.linspace(-0.05, 0.05, 21), np.linspace(0.001, 0.039, 20))

    def cells(tdir):       # a bed 20 mm deep: alpha 0.55 below, 0 above
        asked.append(tdir.name)
        return gx.ravel(), gy.ravel(), np.where(gy.ravel() < 0.02, 0.55, 0.0)
    monkeypatch.setattr(pictures, "continuum_cells", cells)
    out = pictures.surface_over_particles(case, run, 1000, 1e-5, "bed", tmp_path / "s.png")
    assert out and out.stat().st_size > 10_000
    assert asked == ["0", "0.3", "0.6"]          # each frame with its own time
