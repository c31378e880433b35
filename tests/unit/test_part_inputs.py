"""A part's inputs are refused before any compute (powderbench/part/surface.py, program.py):
each bad input below, and the example parts pass every check. The examples are the
script's output (scripts/make-example-parts.py), byte for byte."""
import subprocess
import sys

import numpy as np
import pytest

from powderbench.paths import REPO
from powderbench.part.levels import PART_LEVELS_M
from powderbench.part.program import parse_program
from powderbench.part.surface import PartRefusal, check_thickness, load_part, read_solids, thickness_m
from powderbench.part.voxels import boundary_triangles, write_ascii_stl
from powderbench.scenes import SceneError

PARTS = REPO / "parts"


def test_the_committed_example_parts_are_the_scripts_output(tmp_path):
    subprocess.run([sys.executable, str(REPO / "scripts" / "make-example-parts.py"), str(tmp_path)],
                   check=True, capture_output=True)
    for name in ("u_bend", "lattice"):
        assert (tmp_path / f"{name}.stl").read_bytes() == (PARTS / f"{name}.stl").read_bytes()


@pytest.mark.parametrize("name,channel_mm,volume_mm3", [("u_bend", 1.5, 15 * 1.5 ** 3),
                                                        ("lattice", 1.0, 26.0)])
def test_the_example_parts_pass_every_check(name, channel_mm, volume_mm3):
    # the U: 15 cubes of 1.5 mm; the lattice: 26 cubes of 1 mm (three columns of 6, the
    # bottom and top rows' 2 + 2 between them, the stub and the 3-cube dead end)
    part = load_part(PARTS / f"{name}.stl", "mm")
    assert part.outlet == "outlet" and set(part.solids) == {"walls", "outlet"}
    assert part.volume_m3() == pytest.approx(volume_mm3 * 1e-9, rel=1e-6)
    thin, _, inside = thickness_m(part)
    assert thin == pytest.approx(channel_mm * 1e-3, rel=1e-6)
    lo, hi = part.bounds_m()
    assert np.all(inside > lo) and np.all(inside < hi)


def _cube(lo_mm, size_mm):
    occ = np.ones((1, 1, 1), bool)
    return boundary_triangles(occ, size_mm, origin_m=lo_mm)["walls"]


def test_a_surface_that_is_not_closed_is_refused(tmp_path):
    solids = read_solids(PARTS / "u_bend.stl")
    solids["walls"] = solids["walls"][1:]           # one triangle missing: a hole
    path = write_ascii_stl(tmp_path / "holed.stl", solids)
    with pytest.raises(PartRefusal, match=r"holed.stl: the surface is not closed: 3 edge\(s\) "
                                          r"belong to one triangle only .* mm\); allowed a closed"):
        load_part(path, "mm")


def test_a_part_without_its_outlet_is_refused(tmp_path):
    path = write_ascii_stl(tmp_path / "shut.stl", {"walls": _cube((0, 0, 0), 2.0)})
    with pytest.raises(PartRefusal, match=r"--outlet = 'outlet': no solid of that name in shut.stl "
                                          r"\(its solids: walls\)"):
        load_part(path, "mm")


def test_an_outlet_that_does_not_touch_the_cavity_is_refused(tmp_path):
    path = write_ascii_stl(tmp_path / "apart.stl", {"walls": _cube((0, 0, 0), 2.0),
                                                     "outlet": _cube((5, 5, 5), 1.0)})
    with pytest.raises(PartRefusal, match=r"--outlet = 'outlet': it does not touch the cavity"):
        load_part(path, "mm")


def test_an_outlet_box_that_meets_no_face_is_refused():
    with pytest.raises(PartRefusal, match=r"--outlet box .* no face of the cavity lies inside it"):
        load_part(PARTS / "u_bend.stl", "mm", outlet=((20, 20, 20), (21, 21, 21)))


def test_units_that_make_the_part_implausible_say_what_size_it_would_be():
    with pytest.raises(PartRefusal, match=r"--units = m: the part would be 9 m across, outside "
                                          r"0.001-1 m for an AM part \(with --units mm it would be 0.009 m\)"):
        load_part(PARTS / "u_bend.stl", "m")


def test_a_cavity_thinner_than_three_cells_names_the_level_that_resolves_it():
    part = load_part(PARTS / "lattice.stl", "mm")
    with pytest.raises(PartRefusal, match=r"--level = smoke: the cavity is 1 mm thin at .* 2 cells "
                                          r"of 0.5 mm; allowed at least 3 cells across: level "
                                          r"'standard' \(0.25 mm cells\) resolves it"):
        check_thickness(part, "smoke", PART_LEVELS_M["smoke"], PART_LEVELS_M)
    assert check_thickness(part, "standard", PART_LEVELS_M["standard"], PART_LEVELS_M) == \
        pytest.approx(1e-3, rel=1e-6)
    # exactly three cells across passes, though float32 makes the 1.5 mm 1.4999998 mm
    u_bend = load_part(PARTS / "u_bend.stl", "mm")
    assert check_thickness(u_bend, "smoke", PART_LEVELS_M["smoke"], PART_LEVELS_M) < 1.5e-3


def test_part_mesh_refuses_before_any_utility_runs(tmp_path):
    """The command line's refusals (exit 2, REFUSED on stderr) leave no mesh directory."""
    env = {"POWDERBENCH_RESULTS": str(tmp_path)}
    import os
    for args, message in ((["parts/lattice.stl"], "--level = smoke: the cavity is 1 mm thin"),
                          (["parts/u_bend.stl", "--units", "m"], "--units = m: the part would be 9 m"),
                          (["parts/u_bend.stl", "--outlet", "inlet"], "--outlet = 'inlet': no solid")):
        proc = subprocess.run([sys.executable, "-m", "powderbench.cli", "part-mesh", *args], cwd=REPO,
                              capture_output=True, text=True, env={**os.environ, **env})
        assert proc.returncode == 2 and f"REFUSED {message}" in proc.stderr, proc.stderr
    assert not any(tmp_path.iterdir())


def test_a_program_step_with_a_missing_unit_is_refused():
    with pytest.raises(SceneError, match=r"step.0.duration = 0.5: unknown key; the key has no unit: "
                                         r"write 'duration_s' \(unit s\)"):
        parse_program({"name": "x", "step": [{"duration": 0.5, "gravity_direction": [0, -1, 0]}]})
    with pytest.raises(SceneError, match=r"step.0.vibration.amplitude = 0.0001: unknown key; the key "
                                         r"has no unit: write 'amplitude_m' \(unit m\)"):
        parse_program({"name": "x", "step": [{"duration_s": 1, "gravity_direction": [0, -1, 0],
                                              "vibration": {"walls": ["walls"], "frequency_Hz": 20,
                                                            "amplitude": 1e-4}}]})


def test_a_surface_in_two_pieces_is_refused(tmp_path):
    # the U-bend and a separate closed box: the inside point could fall in the box, which
    # has no outlet
    solids = read_solids(PARTS / "u_bend.stl")
    solids["walls"] = np.concatenate([solids["walls"], _cube((20, 0, 0), 1.0)])
    path = write_ascii_stl(tmp_path / "two.stl", solids)
    with pytest.raises(PartRefusal, match=r"two.stl: the surface is 2 separate pieces \(the smallest, "
                                          r"12 triangles, around \(20.5, 0.5, 0.5\) mm\)"):
        load_part(path, "mm")


def test_an_outlet_box_keeps_the_other_solids_and_takes_its_corners_in_any_order():
    part = load_part(PARTS / "u_bend.stl", "mm", outlet=((7.5, 9.1, 1.5), (6, 8.9, 0)))
    assert part.outlet == "outlet" and len(part.solids["outlet"]) == 2
    assert len(part.solids["walls"]) == 122


def test_a_solid_name_that_cannot_name_a_patch_is_refused(tmp_path):
    path = write_ascii_stl(tmp_path / "named.stl", {"my-walls": _cube((0, 0, 0), 2.0)})
    with pytest.raises(PartRefusal, match=r"solid name 'my-walls' cannot name a patch"):
        read_solids(path)


def test_a_tilted_channel_far_from_the_origin_keeps_its_three_cells():
    """A 1.5 mm square channel tilted and 123 mm from the origin: its float32 coordinates
    put its thickness a few 1e-6 under 1.5 mm; the slack scales
    with the coordinates, so it still passes at 0.5 mm cells, and its inside point is in."""
    from powderbench.part.surface import PartSurface, contains
    from scipy.spatial.transform import Rotation
    tris = boundary_triangles(np.ones((1, 1, 8), bool), 1.5e-3)["walls"]
    rot = Rotation.from_euler("xyz", [23, 37, 11], degrees=True)
    moved = (rot.apply(tris.reshape(-1, 3)) + 0.123).reshape(-1, 3, 3).astype(np.float32).astype(float)
    part = PartSurface("tilted", {"walls": moved[2:], "outlet": moved[:2]}, "outlet")
    thin = check_thickness(part, "smoke", PART_LEVELS_M["smoke"], PART_LEVELS_M)
    assert thin == pytest.approx(1.5e-3, rel=1e-4)
    assert contains(part, thickness_m(part)[2]) and not contains(part, np.array([0.0, 0.0, 0.0]))


@pytest.mark.parametrize("text, says", [
    ("branch", "allowed NAME=x0,y0,z0,x1,y1,z1 in mm"),
    ("=5,4,0,8,5,1", "allowed NAME="),
    ("branch=5,4,0,8,5", "allowed NAME="),
    ("branch=5,4,0,8,five,1", "a corner is not a number"),
    ("branch=8,4,0,5,5,1", "its box is empty"),
])
def test_a_malformed_region_is_refused_with_what_is_allowed(text, says):
    from powderbench.part.regions import parse_region
    with pytest.raises(PartRefusal, match=f"--region = {text!r}") as err:
        parse_region(text, "mm")
    assert says in str(err.value)


def test_a_region_is_taken_in_the_parts_units_and_one_outside_the_part_is_refused():
    from powderbench.part.regions import check_regions, parse_region
    branch = parse_region("dead-end branch=5,4,0,8,5,1", "mm")
    assert branch.name == "dead-end branch"
    assert branch.lo_m == pytest.approx((5e-3, 4e-3, 0.0)) and branch.hi_m == pytest.approx((8e-3, 5e-3, 1e-3))
    bounds = [[0.0, 0.0, 0.0], [8e-3, 7e-3, 1e-3]]          # the lattice's
    check_regions([branch], bounds)
    with pytest.raises(PartRefusal, match=r"lies outside the part \(\(0, 0, 0\) mm to \(8, 7, 1\) mm\)"):
        check_regions([parse_region("far=9,0,0,10,1,1", "mm")], bounds)
    inside = branch.holds(np.array([[6e-3, 4.5e-3, 0.5e-3], [4e-3, 4.5e-3, 0.5e-3]]))
    assert inside.tolist() == [True, False]
