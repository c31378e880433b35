"""The part DEM's plan and deck (powderbench/part/dem.py) without LIGGGHTS: the fill's
lattice, the reduction's diameter, the program as LIGGGHTS commands, and its refusals."""
import math
import re

import numpy as np
import pytest

from powderbench.part import dem
from powderbench.part.powders import powder_scene
from powderbench.part.program import parse_program
from powderbench.part.surface import PartRefusal, PartSurface, contains_points, load_part
from powderbench.part.voxels import boundary_triangles
from powderbench.paths import REPO

UBEND = REPO / "parts" / "u_bend.stl"
PROGRAM = parse_program({"name": "still, then over, shaken and precessed", "step": [
    {"duration_s": 0.01, "gravity_direction": [0, -1, 0]},
    {"duration_s": 0.02, "gravity_direction": [0, 1, 0],
     "vibration": {"walls": ["walls"], "frequency_Hz": 20, "amplitude_m": 1.25e-3},
     "precession": {"half_angle_deg": 10, "rate_rad_s": 1}},
]})


@pytest.fixture(scope="module")
def planned():
    part = load_part(UBEND, "mm", "outlet")
    plan, centres = dem.plan_part_dem(part, 1.5e-3, powder_scene("in625"), PROGRAM)
    return part, plan, centres


def test_the_fcc_cell_holds_the_solids_fraction_without_overlap():
    # 4 spheres per cube of edge a: 4 (pi/6) d^3 / a^3 is the fraction (exact, 1e-12);
    # neighbours a/sqrt(2) apart stay more than d apart below close packing (0.7405)
    for fraction in (0.3, 0.55, 0.7):
        a = dem.fcc_cell_m(1.0, fraction)
        assert 4 * math.pi / 6 / a ** 3 == pytest.approx(fraction, rel=1e-12)
        assert a / math.sqrt(2) > 1.0


def test_the_fill_is_inside_the_cavity_and_at_the_packing_in_the_bulk(planned):
    part, plan, centres = planned
    r = plan.diameter_m / 2
    for k in range(3):
        for sign in (-1, 1):
            shift = np.zeros(3)
            shift[k] = sign * 0.999 * r
            assert contains_points(part, centres + shift).all()
    assert plan.particles == len(centres)
    # a 10 mm cube: a box of 4 x 4 x 4 whole FCC cells clear of its walls holds 4 x 64
    # centres, the as-printed 0.55 exactly (1e-9: float sums of the lattice's positions)
    cube = PartSurface("cube", boundary_triangles(np.ones((1, 1, 1), bool), 10e-3), "outlet")
    d = 0.5e-3
    a = dem.fcc_cell_m(d, 0.55)
    lattice = dem.lattice_fill(cube, d, 0.55)
    lo = np.full(3, 0.5 * d + 2 * a - 1e-9)
    hi = lo + 4 * a
    inside = np.all((lattice >= lo) & (lattice < hi), axis=1).sum()
    assert inside == 256
    assert inside * math.pi / 6 * d ** 3 / (4 * a) ** 3 == pytest.approx(0.55, rel=1e-9)


def test_the_reduction_puts_eight_diameters_across_the_thinnest_channel(planned):
    _, plan, _ = planned
    assert plan.diameter_m == pytest.approx(1.5e-3 / dem.DIAMETERS_ACROSS, rel=1e-12)
    assert plan.particles <= dem.MAX_PARTICLES
    assert any("enlarged from 34.4 um" in x for x in plan.reductions)
    # the time step divides the 20 Hz period (dem/physics.py) and stays <= 0.3 Rayleigh times
    steps = 1 / 20 / plan.dt_s
    assert steps == pytest.approx(round(steps), abs=1e-6)
    assert plan.dt_s <= 0.3 * plan.rayleigh_s


def test_the_deck_runs_each_step_with_its_gravity_and_shakes_only_the_vibrated_one(planned):
    part, plan, _ = planned
    text = dem.part_deck(plan, PROGRAM, ["walls"], (3.75e-3, 4.5e-3, 0.75e-3))
    runs = [int(n) for n in re.findall(r"^run (\d+)$", text, re.M)]
    assert runs == [plan.settle_steps, *plan.step_steps]
    assert plan.step_steps == [round(0.01 / plan.dt_s), round(0.02 / plan.dt_s)]
    before, after = text.split('print "PB_STEP 1')
    # step 0: gravity -y, no wiggle; the cap is gone before step 0 starts
    assert "fix grav all gravity 9.81 vector 0 -1 0" in before
    assert "wiggle" not in before and "unfix cap" in before
    # step 1: the walls move along gravity (+y) by 1.25 mm at 20 Hz, gravity precesses from
    # the step's first time step (its phase counts from that step, Eq 34-37), Eq 38 on
    assert "fix shake_walls all move/mesh mesh wall_walls wiggle amplitude 0 0.00125 0 period 0.05" in after
    start = plan.settle_steps + plan.step_steps[0]
    assert f"variable phase equal 1*(step-{start})*dt" in after
    assert "fix centrifugal all addforce" in after and "unfix shake_walls" in after


def test_a_cohesive_powder_is_refused_with_its_reason():
    part = load_part(UBEND, "mm", "outlet")
    with pytest.raises(PartRefusal, match=r"--powder = 'AlSi10Mg.*cohesive.*Geldart group A.*in625"):
        dem.plan_part_dem(part, 1.5e-3, powder_scene("alsi10mg"), PROGRAM)


def test_an_outlet_inside_the_bounds_is_refused():
    part = load_part(UBEND, "mm", "outlet")
    moved = dict(part.solids)
    moved["outlet"] = part.solids["outlet"] - np.array([0.0, 1e-3, 0.0])
    with pytest.raises(PartRefusal, match="the DEM cross-check needs the outlet on the part's bounding box"):
        dem.plan_part_dem(PartSurface("u_bend", moved, "outlet"), 1.5e-3, powder_scene("in625"), PROGRAM)


def _fake(name, left, origin="run", stale=""):
    from types import SimpleNamespace
    record = SimpleNamespace(extra={"program": {"name": name}, "plan": {"diameter_m": 1.875e-4},
                                    "reductions": ["r"]}, status="complete", particles=10, cpu_s=60.0,
                             ended_utc="2026-12-25T03:00:00Z", started_utc="", commit="abcdef123")
    return SimpleNamespace(record=record, fraction_left=left, origin=origin, stale=stale)


@pytest.mark.parametrize("dem_best, dem_worst, same", [(0.497, 1.0, True), (1.0, 0.6, False)])
def test_the_report_says_whether_the_dem_ranks_best_and_worst_alike(dem_best, dem_worst, same):
    from powderbench.part.report import dem_table, dem_verdict
    checks = [("best", _fake("a", 0.1967), _fake("a", dem_best, origin="archive")),
              ("worst", _fake("b", 1.0), _fake("b", dem_worst, stale="made by other DEM code"))]
    text = dem_verdict(checks)
    assert text.startswith("The DEM ranks them the same way" if same else "The DEM does not rank")
    assert f"{100 * dem_best:.4g}%" in text and "19.67%" in text
    table = dem_table(checks)
    assert list(table["DEM left"]) == [f"{100 * dem_best:.4g}%", f"{100 * dem_worst:.4g}%"]
    # where each DEM run was read from, and a stale one never shown as plainly complete
    assert list(table["DEM made"]) == ["archive, 2026-12-25 at abcdef12", "here, 2026-12-25 at abcdef12"]
    assert list(table["DEM status"]) == ["complete", "complete (STALE: made by other DEM code)"]
