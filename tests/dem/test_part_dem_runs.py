"""The part DEM cross-check in real LIGGGHTS runs (powderbench/part/dem.py): the U-bend
example (1.5 mm channels, its outlet at the top of one leg) at the smoke level, 6,242
particles of 187.5 um, settled 0.05 s with the outlet closed, then 0.02 s of a program.
About 2 minutes on one core."""
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from powderbench.part.dem import run_part_dem
from powderbench.part.program import parse_program
from powderbench.paths import REPO

from at_once import at_once

pytestmark = [pytest.mark.solver, pytest.mark.slow]

UBEND = REPO / "parts" / "u_bend.stl"
#: IN625's solid density (scenes/hall_in625.toml), the map's mass per solid volume
RHO_IN625 = 8501.2


def _program(name, gravity_y):
    return parse_program({"name": name, "step": [
        {"duration_s": 0.02, "gravity_direction": [0, gravity_y, 0]}]})


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    root = tmp_path_factory.mktemp("part-dem")
    programs = {name: _program(name, g) for name, g in (("upright", -1), ("outlet down", 1))}
    # the two programs at once, each in a process of its own (tests/at_once.py)
    done = at_once([(run_part_dem, (UBEND, "mm", "outlet", "in625", p, "smoke", root), {})
                    for p in programs.values()])
    return dict(zip(programs, done))


def test_both_runs_complete_with_their_reductions_recorded(runs):
    for r in runs.values():
        assert r.record.status == "complete", r.record.message
        assert r.record.particles == 6242
        assert r.record.simulated_s == pytest.approx(0.02, abs=2 * r.record.time_step_s)
        assert any("enlarged from 34.4 um" in x for x in r.record.extra["reductions"])


def test_upright_nothing_leaves(runs):
    # the outlet tops a 9 mm leg: a settled, unshaken fill cannot rise out of it
    # (exact: no particle lost, every output)
    s = runs["upright"].series
    assert (s.particles_in_box_1 == 6242).all()
    assert s.mass_left_fraction_1.iloc[-1] == 1.0


def test_outlet_down_the_grains_pour_out(runs):
    # turned over, the outlet leg's column falls out: the count only falls (exact), and by
    # 0.02 s more than 3% of the fill has left (measured 9.9%; the continuum at this
    # orientation without vibration leaves 99.98%: its maxNut-limited creep, report.LIMITS)
    s = runs["outlet down"].series
    assert (np.diff(s.particles_in_box_1.to_numpy()) <= 0).all()
    assert s.mass_left_fraction_1.iloc[-1] < 0.97
    saved = pd.read_csv(runs["outlet down"].directory / "timeseries.csv")
    assert saved.mass_left_fraction_1.iloc[-1] == pytest.approx(s.mass_left_fraction_1.iloc[-1])


def test_a_finished_run_is_reused(runs):
    r = runs["upright"]
    again = run_part_dem(UBEND, "mm", "outlet", "in625", _program("upright", -1), "smoke",
                         r.directory.parents[3])
    assert again.record.ended_utc == r.record.ended_utc


def test_an_archived_run_is_reused_and_read_back(runs, tmp_path, monkeypatch):
    """Archived (run.json, timeseries.csv), the DEM run is what a later sitting reads
    instead of running LIGGGHTS again: the same share left to 1e-12."""
    from powderbench.part import dem
    from powderbench.runs import archive
    r = runs["outlet down"]
    stored, fresh = tmp_path / "benchmarks", tmp_path / "results"
    with archive.archive_under(stored):
        done = archive.archive_run(r.directory, results_root=r.directory.parents[3],
                                   allow_dirty=True)
        assert done.action == "archived", done.why
        assert not any(p.name.endswith((".dump", ".data", ".stl")) for p in stored.rglob("*"))
        monkeypatch.setattr(archive, "RESULTS", fresh)
        monkeypatch.setattr(dem, "_run", lambda *a, **k: pytest.fail("ran LIGGGHTS again"))
        program = _program("outlet down", 1)
        again = run_part_dem(UBEND, "mm", "outlet", "in625", program, "smoke", fresh)
        seen = dem.stored_dem(UBEND, "mm", "outlet", "in625", program, "smoke", fresh)
    assert again.origin == "archive"
    assert again.fraction_left == pytest.approx(r.fraction_left, rel=1e-12)
    assert seen is not None and seen.stale == "" and seen.fraction_left == again.fraction_left


@pytest.fixture(scope="module")
def mesh_dir(runs):
    from powderbench.part.check import check_and_mesh
    root = runs["upright"].directory.parents[3]
    return Path(check_and_mesh(UBEND, "mm", "outlet", "smoke", root)["directory"])


def test_the_dem_map_bins_every_particle_left_into_the_parts_cells(runs, mesh_dir, tmp_path):
    """The DEM's map (part/dem_map.py) holds every particle left: its mass is the run's own
    count times a particle's mass (to 1e-9: a sum of the same numbers), so a map can
    neither lose nor invent powder; held upright, the settled fill is one body over most of
    the cavity's 405 cells, turned over it leaves cells empty."""
    from powderbench.part.dem_map import dem_trapped_map
    from powderbench.part.report import _dem_maps
    maps = {}
    for name, r in runs.items():
        maps[name] = dem_trapped_map(r.directory, mesh_dir, RHO_IN625, tmp_path / f"{name}.png")
        m = maps[name]
        left = r.series.particles_in_box_1.iloc[-1]
        assert m["particles_left"] == left and m["cells"] == 405
        assert m["mass_left_kg"] == pytest.approx(r.series.mass_in_domain_kg.iloc[-1], rel=1e-9)
        assert (tmp_path / f"{name}.png").stat().st_size > 10_000
    # measured: upright 294 cells, one pocket with 99.8% of the mass (the cells along the
    # walls and the settled column's top hold less than 0.1); outlet down 283 in 3 pockets
    up = maps["upright"]
    assert up["trapped_cells"] > 0.7 * 405
    assert up["pockets"][0]["mass_kg"] > 0.99 * up["mass_left_kg"]
    assert maps["outlet down"]["trapped_cells"] < maps["upright"]["trapped_cells"]
    found = _dem_maps([("best", runs["upright"], runs["upright"])], tmp_path)
    assert [(role, m["trapped_cells"]) for role, _, m, _ in found] == \
        [("best", maps["upright"]["trapped_cells"])]


def test_region_shares_of_the_real_dem_runs(runs):
    """--region in the DEM (part/regions.py): held upright no particle moves out of the
    cavity's box (exactly 1); turned over, the whole box's share is the run's own count
    ratio (exact), and the open leg, whose column falls out through the outlet, keeps less
    of its fill than the closed leg, which hangs from the bend."""
    from powderbench.part.regions import dem_shares, parse_region
    whole = parse_region("whole=-1,-1,-1,9,11,3", "mm")
    closed, open_leg = (parse_region(t, "mm") for t in ("closed=0,1.5,0,1.5,9,1.5", "open=6,1.5,0,7.5,9,1.5"))
    up = dem_shares(runs["upright"].directory, [whole])
    assert up["whole"] == 1.0
    down = dem_shares(runs["outlet down"].directory, [whole, closed, open_leg])
    assert down["whole"] == runs["outlet down"].fraction_left
    # measured at 0.02 s: whole 90.1%, open leg 97.0%, closed leg 131.6% (the settling
    # column packs grains into the closed leg from the bend)
    assert down["open"] < down["closed"]
