"""The wavy duct's 3D blockMesh (powderbench/continuum/mesh3d.py) against the shared
geometry definition (geometry/outline.py), plus a real blockMesh + checkMesh at smoke."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import numpy as np
import pytest

from powderbench.continuum import mesh3d
from powderbench.continuum.case import _side_patches, write_dictionary
from powderbench.continuum.mesh import block_mesh_dict, mesh_plan
from powderbench.continuum.runner import fill_floor_m
from powderbench.geometry import wavy_duct_heights_m, wavy_duct_wall_x
from powderbench.scenes import load_scene

REPO = Path(__file__).resolve().parents[2]
RUN_ENV = REPO / "scripts" / "openfoam-run-env.sh"
TOL = 1e-9


@pytest.fixture(scope="module")
def scene():
    return load_scene("wavy_duct")


@pytest.fixture(scope="module")
def g(scene):
    return scene.geometry


def _plan(scene, level="smoke", half=False):
    return mesh3d.wavy_duct_plan(scene.geometry, scene.levels[level].continuum.cell_size_m, half)


def _duct_blocks(plan):
    return [b for b in plan.blocks if b.region == "duct"]


# ------------------------------------------------------------------ plan, no OpenFOAM
def test_mesh_plan_dispatches_to_3d_full_domain(scene):
    plan = mesh_plan(scene, scene.levels["smoke"])  # precessing gravity: full domain
    assert plan.mode == "3d" and not plan.half_domain and plan.volume_factor == 1.0
    assert plan.patches() == ["duct", "hopper", "inlet", "outlet", "outlet_plane"]
    assert block_mesh_dict(plan) is plan.block_mesh_dict()


def test_half_domain_when_the_selection_says_so(scene):
    data = scene.model_dump()
    data["operations"]["manipulation"] = None  # no precession: mirror symmetry holds
    still = type(scene).model_validate(data)
    plan = mesh_plan(still, still.levels["smoke"])
    assert plan.half_domain and plan.volume_factor == 2.0
    assert "symmetry" in plan.patches()
    sym = dict(plan.block_mesh_dict()["boundary"])["symmetry"]
    assert sym["type"] == "symmetry"
    verts = plan.block_mesh_dict()["vertices"]
    assert min(v[2] for v in verts) == 0.0
    assert all(abs(verts[i][2]) < TOL for f in sym["faces"] for i in f)


@pytest.mark.parametrize("level", ["smoke", "standard", "fine"])
def test_duct_vertices_lie_on_the_wall_function(scene, g, level):
    plan = _plan(scene, level)
    for b in _duct_blocks(plan):
        for i, (x, y, _) in enumerate(b.corners):
            left, right = wavy_duct_wall_x(g, y)
            assert abs(x - (left if i in (0, 3, 4, 7) else right)) <= TOL


@pytest.mark.parametrize("level", ["smoke", "standard", "fine"])
def test_gap_lengths_and_cells_across(scene, g, level):
    plan = _plan(scene, level)
    y_out, y_duct, y_top, _ = wavy_duct_heights_m(g)
    duct = _duct_blocks(plan)
    ys = sorted({round(c[1], 12) for b in duct for c in b.corners})
    assert ys[0] == pytest.approx(y_out, abs=1e-12)
    assert ys[-1] == pytest.approx(y_duct, abs=1e-12)
    assert y_duct - y_out == pytest.approx(g.wavelengths * g.wavelength_m, abs=1e-12)
    assert len(duct) == plan.duct_layers >= mesh3d.MIN_LAYERS_PER_WAVELENGTH * g.wavelengths
    for b in duct:
        c = b.corners
        assert c[1][0] - c[0][0] == pytest.approx(g.duct_gap_m, abs=1e-12)   # x gap, bottom
        assert c[2][0] - c[3][0] == pytest.approx(g.duct_gap_m, abs=1e-12)   # x gap, top
        assert c[4][2] - c[0][2] == pytest.approx(g.duct_gap_m, abs=1e-12)   # z gap
        assert b.cells[0] >= 4 and b.cells[2] >= 4
    assert plan.gap_cells >= mesh3d.MIN_GAP_CELLS
    verts = np.array(plan.block_mesh_dict()["vertices"])
    assert verts[:, 1].min() == 0.0 and verts[:, 1].max() == pytest.approx(y_top, abs=1e-12)
    for region, width, y0, y1 in (("outlet", g.outlet_width_m, 0.0, y_out),
                                  ("hopper", g.hopper_width_m, y_duct, y_top)):
        pts = np.array([c for b in plan.blocks if b.region == region for c in b.corners])
        assert pts[:, 0].min() == pytest.approx(-width / 2) and pts[:, 0].max() == pytest.approx(width / 2)
        assert pts[:, 2].min() == pytest.approx(-width / 2) and pts[:, 2].max() == pytest.approx(width / 2)
        assert pts[:, 1].min() == pytest.approx(y0) and pts[:, 1].max() == pytest.approx(y1)


def test_at_least_four_cells_across_even_on_coarse_levels(g):
    for cell in (5e-3, 1e-3, g.duct_gap_m / 4, g.duct_gap_m / 5):
        plan = mesh3d.wavy_duct_plan(g, cell)
        assert plan.gap_cells >= 4
        assert all(b.cells[0] >= 4 and b.cells[2] >= 4 for b in _duct_blocks(plan))


def test_chords_stay_close_to_the_sinusoid(scene, g):
    # the piecewise-linear wall between layer vertices departs from the sine by
    # about A * pi^2 / (2 n^2) with n layers per wavelength (2% of A at n = 16)
    for level in scene.levels:
        assert _plan(scene, level).wall_deviation_m() < 0.025 * g.wave_amplitude_m


def test_box_grading_is_gentle(scene):
    for b in _plan(scene, "smoke").blocks:
        for n, ratio in zip(b.cells, b.grading):
            per_cell = max(ratio, 1 / ratio) ** (1 / max(n - 1, 1))
            assert per_cell <= mesh3d.MAX_CELL_RATIO + 1e-9


def test_every_block_face_is_interior_or_named(scene):
    d = _plan(scene, "smoke").block_mesh_dict()
    count = {}
    for k in range(0, len(d["blocks"]), 5):
        ids = d["blocks"][k + 1]
        for face in mesh3d.HEX_FACES:
            key = frozenset(ids[i] for i in face)
            count[key] = count.get(key, 0) + 1
    exposed = {k for k, n in count.items() if n == 1}
    named = [frozenset(f) for _, p in d["boundary"] for f in p["faces"]]
    assert len(named) == len(set(named)) and set(named) == exposed


def test_fill_floor_and_side_patches(scene, g):
    assert fill_floor_m(scene) == wavy_duct_heights_m(g)[1]

    class Spec:  # what _side_patches reads
        def __init__(self, mesh):
            self.mesh = mesh
    assert _side_patches(Spec(_plan(scene))) == {}
    assert _side_patches(Spec(_plan(scene, half=True))) == {"symmetry": {"type": "symmetry"}}


# ------------------------------------------------------------- blockMesh + checkMesh
def _foam(cmd: list[str], case: Path, timeout: float = 120) -> str:
    proc = subprocess.run(["bash", "-c", 'source "$0" && exec "$@"', str(RUN_ENV), *cmd],
                          cwd=case, capture_output=True, text=True, timeout=timeout)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return proc.stdout


def _foam_list(path: Path) -> list[str]:
    """Entries of an ascii polyMesh list file (points, faces), one string each."""
    text = path.read_text()
    body = text[text.index("\n(", text.index("FoamFile")) + 2:text.rindex(")")]
    return [line.strip() for line in body.splitlines() if line.strip()]


def _mesh(tmp_path: Path, plan) -> tuple[Path, str]:
    case = tmp_path / "case"
    write_dictionary(case / "system/controlDict", {
        "application": "blockMesh", "startFrom": "startTime", "startTime": 0, "stopAt": "endTime",
        "endTime": 1, "deltaT": 1, "writeControl": "timeStep", "writeInterval": 1,
        "writeFormat": "ascii", "writePrecision": 16, "writeCompression": False})
    write_dictionary(case / "system/fvSchemes", {"ddtSchemes": {}, "gradSchemes": {}, "divSchemes": {},
                                       "laplacianSchemes": {}})
    write_dictionary(case / "system/fvSolution", {"solvers": {}})
    write_dictionary(case / "system/blockMeshDict", plan.block_mesh_dict())
    _foam(["blockMesh"], case)
    return case, _foam(["checkMesh"], case)


@pytest.mark.solver
@pytest.mark.parametrize("half", [False, True], ids=["full", "half"])
def test_blockmesh_and_checkmesh_at_smoke(scene, g, tmp_path, half):
    plan = _plan(scene, "smoke", half)
    case, log = _mesh(tmp_path, plan)
    assert "Mesh OK." in log and "***" not in log, log[-3000:]
    cells = int(re.search(r"^\s*cells:\s+(\d+)", log, flags=re.M).group(1))
    assert cells == plan.cell_count()
    volume = float(re.search(r"Total volume = (\S+?)\.?\s", log).group(1))
    y_out, y_duct, _, _ = wavy_duct_heights_m(g)
    full = (g.outlet_width_m ** 2 * g.outlet_height_m + g.hopper_width_m ** 2 * g.hopper_height_m
            + g.duct_gap_m ** 2 * (y_duct - y_out))  # a sheared layer keeps its volume
    assert volume == pytest.approx(full / plan.volume_factor, rel=1e-9)

    boundary = (case / "constant/polyMesh/boundary").read_text()
    assert "defaultFaces" not in boundary
    patches = dict(re.findall(r"^\s*(\w+)\s*\n\s*\{\s*type\s+(\w+);", boundary, flags=re.M))
    expected = {"duct": "wall", "hopper": "wall", "outlet": "wall", "inlet": "patch",
                "outlet_plane": "patch"}
    if half:
        expected["symmetry"] = "symmetry"
    assert patches == expected

    # every point of the real mesh's duct patch is on the wall function's walls
    points = np.array([[float(v) for v in p.strip("()").split()]
                       for p in _foam_list(case / "constant/polyMesh/points")])
    faces = [[int(v) for v in f[f.index("(") + 1:-1].split()]
             for f in _foam_list(case / "constant/polyMesh/faces")]
    duct = re.search(r"duct\s*\{[^}]*nFaces\s+(\d+);\s*startFace\s+(\d+);", boundary)
    n, start = int(duct.group(1)), int(duct.group(2))
    ids = sorted({i for f in faces[start:start + n] for i in f})
    assert n == 4 * plan.gap_cells * plan.duct_layers // (2 if half else 1)
    on_wall = 0
    for x, y, z in points[ids]:
        left, right = wavy_duct_wall_x(g, y)
        on_x_wall = min(abs(x - left), abs(x - right)) <= TOL
        on_z_wall = abs(abs(z) - g.duct_gap_m / 2) <= TOL and left - TOL <= x <= right + TOL
        assert on_x_wall or on_z_wall, (x, y, z)
        on_wall += on_x_wall
    assert on_wall > 0
