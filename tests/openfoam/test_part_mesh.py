"""The example parts' cavities meshed by OpenFOAM's own tools (powderbench/part/mesh.py:
surfaceCheck, blockMesh, snappyHexMesh, checkMesh). Their channels lie on the background's
grid, so the mesh is the cavity exactly: checkMesh passes, the cells fill the STL's
volume (to 1e-6, its float32 coordinates), and the outlet patch is the opening's area in
cell faces."""
import pytest

from powderbench.paths import REPO
from powderbench.part.levels import PART_LEVELS_M
from powderbench.part.mesh import mesh_part
from powderbench.part.surface import load_part

pytestmark = [pytest.mark.solver]


@pytest.mark.parametrize("name,level,outlet_faces", [("u_bend", "smoke", 9), ("lattice", "standard", 16)])
def test_the_example_cavities_mesh_exactly(tmp_path, name, level, outlet_faces):
    # u_bend: a 1.5 mm square opening in 0.5 mm cells, 3 x 3; lattice: 1 mm in 0.25 mm, 4 x 4
    part = load_part(REPO / "parts" / f"{name}.stl", "mm")
    cell = PART_LEVELS_M[level]
    quality = mesh_part(tmp_path, part, cell)
    assert quality.ok and quality.failed_checks == 0, (tmp_path / "log.checkMesh").read_text()[-2000:]
    # on the grid: the castellated mesh is kept, its cells undistorted
    assert not quality.snapped and quality.max_non_orthogonality_deg < 1e-6
    assert quality.cells == pytest.approx(part.volume_m3() / cell ** 3, rel=1e-6)
    assert quality.patches == {"walls": quality.patches["walls"], "outlet": outlet_faces}
    log = (tmp_path / "log.checkMesh").read_text()
    total = float(log.split("Total volume = ")[1].split(".  ")[0])
    assert total == pytest.approx(part.volume_m3(), rel=1e-6)


def test_a_part_off_the_grid_is_snapped_to_its_surface(tmp_path):
    """A 2.2 mm cube in 0.5 mm cells: the castellated mesh (4 x 4 x 4 cubes, 8 mm3) is not
    the cavity's 10.65 mm3, so it is snapped; the snapped mesh passes checkMesh and fills
    the cube to 1% (measured: 0.08%)."""
    import numpy as np
    from powderbench.part.voxels import boundary_triangles, write_ascii_stl
    w = 2.2e-3
    solids = boundary_triangles(np.ones((1, 1, 1), bool), w,
                                outlet_box_m=((0, w - 1e-9, 0), (w, w + 1e-9, w)))
    part = load_part(write_ascii_stl(tmp_path / "cube.stl", solids, scale=1e3), "mm")
    quality = mesh_part(tmp_path / "mesh", part, 0.5e-3)
    assert quality.snapped and quality.ok, (tmp_path / "mesh" / "log.checkMesh").read_text()[-2000:]
    assert quality.volume_m3 == pytest.approx(part.volume_m3(), rel=0.01)


def test_part_mesh_writes_the_mesh_and_its_quality(tmp_path):
    import json
    import os
    import subprocess
    import sys
    proc = subprocess.run([sys.executable, "-m", "powderbench.cli", "part-mesh", "parts/u_bend.stl",
                           "--outlet", "6,8.9,0,7.5,9.1,1.5"], cwd=REPO, capture_output=True, text=True,
                          env={**os.environ, "POWDERBENCH_RESULTS": str(tmp_path)})
    assert proc.returncode == 0, proc.stderr
    out = tmp_path / "part-u_bend" / "mesh" / "smoke"
    record = json.loads((out / "mesh.json").read_text())
    # the outlet given as a box around the right leg's top: the same 3 x 3 faces
    assert record["mesh"]["ok"] and record["mesh"]["patches"]["outlet"] == 9
    assert record["cells_across_thinnest"] == pytest.approx(3, rel=1e-6)
    assert (out / "constant" / "polyMesh" / "owner").exists() and (out / "case.foam").exists()
