"""The U-bend example (parts/u_bend.stl, 1.5 mm channels, its outlet at the top of one leg)
drained by the real solver under a program at smoke (405 cells): 0.02 s upright, then
0.025 s turned over with the walls vibrated and gravity precessed. About 25 s."""
import json
import math
import re

import numpy as np
import pytest
from foamlib import FoamFieldFile

from powderbench.part import report, run as part_run
from powderbench.part.program import parse_program
from powderbench.paths import REPO

pytestmark = [pytest.mark.solver]

G = 9.81
PROGRAM = parse_program({"name": "upright, then over and shaken", "step": [
    {"duration_s": 0.02, "gravity_direction": [0, -1, 0]},
    {"duration_s": 0.025, "gravity_direction": [0, 1, 0],
     "vibration": {"walls": ["walls"], "frequency_Hz": 20, "amplitude_m": 1.25e-3},
     "precession": {"half_angle_deg": 10, "rate_rad_s": 1}},
]})


@pytest.fixture(scope="module")
def drained(tmp_path_factory):
    root = tmp_path_factory.mktemp("part")
    r = part_run.run_part(REPO / "parts" / "u_bend.stl", "mm", "outlet", "in625", PROGRAM,
                          "smoke", root=root)
    return root, r


def test_the_run_completes_and_keeps_its_mass(drained):
    _, r = drained
    assert r.record.status == "complete", r.record.message
    assert r.record.simulated_s == pytest.approx(0.045, abs=1e-9)
    # Eq 24 over the cavity plus what crossed the outlet against the fill: the solver's
    # own bookkeeping (1e-6, the scenes' tolerance; measured 2.5e-10)
    assert r.record.mass_balance_error < 1e-6
    # the fill: IN625 at the Hall scene's settled 0.55 in the cavity's 50.625 mm3
    assert r.record.extra["initial_mass_kg"] == pytest.approx(8501.2 * 0.55 * 50.625e-9, rel=1e-6)


def test_upright_nothing_leaves_through_the_top(drained):
    """Held upright the outlet is the top of a leg: for the first 0.02 s no powder can
    leave against gravity (what crosses is below 1e-6 of the fill)."""
    _, r = drained
    s = r.series
    upright = s[s.t_s <= 0.02 + 1e-12]
    assert upright.mass_out_kg.iloc[-1] < 1e-6 * r.record.extra["initial_mass_kg"]


def test_the_program_reaches_the_solver(drained):
    """The logged g is the program's (upright -y, then the cone about -y of 10 deg, so g_y
    = +G cos 10 deg), and the vibrated step heats the powder: Theta in the shaken step is
    far above that of the still one."""
    _, r = drained
    case = r.directory / "case"
    log = (case / "log.twoPhaseEulerFoam").read_text()
    logged = [(float(t), np.array([float(x) for x in g.split()]))
              for t, g in re.findall(r"gravityMotion: t = (\S+) g = \(([^)]*)\)", log)]
    for t, g in logged:
        if t < 0.02 - 1e-9:
            assert np.allclose(g, (0, -G, 0), rtol=0, atol=1e-9 * G), (t, g)
        else:
            assert g[1] == pytest.approx(G * math.cos(math.radians(10)), rel=1e-9), (t, g)
    schedule = FoamFieldFile(case / "0" / "Theta.particles")["boundaryField", "walls", "schedule"]
    assert np.allclose(np.asarray(schedule, float), [[0.02, 0.045, 20, 1.25e-3]], rtol=1e-12)
    # 0.01 s is the start-up's write, inside the still step; 0.045 s the program's end
    theta = {t: np.asarray(FoamFieldFile(case / t / "Theta.particles").internal_field).max()
             for t in ("0.01", "0.045")}
    # measured 1.9e-11 still against about 0.04 m2/s2 shaken (Eq 29, V_rms 0.11 m/s)
    assert theta["0.045"] > 1e3 * theta["0.01"], theta


def test_the_trapped_map_and_the_report(drained, tmp_path):
    root, r = drained
    t = r.record.extra["trapped"]
    # the map is of the program's end (the writes are made to land on it)
    assert t["time_s"] == pytest.approx(0.045, abs=1e-9)
    assert t["cells"] == 405 and 0 < t["trapped_cells"] <= 405
    # the pockets partition the trapped cells (all listed when there are few)
    listed = t["pockets"]
    assert sum(p["cells"] for p in listed) <= t["trapped_cells"]
    if t["pocket_count"] <= len(listed):
        assert sum(p["cells"] for p in listed) == t["trapped_cells"]
        assert sum(p["mass_kg"] for p in listed) == pytest.approx(t["trapped_mass_kg"], rel=1e-12)
    assert [p["cells"] for p in listed] == sorted((p["cells"] for p in listed), reverse=True)
    # the map's mass is the solver's Eq 24 of the same time (its volIntegrate), to 1e-6
    assert t["mass_left_kg"] == pytest.approx(r.series.mass_in_domain_kg.iloc[-1], rel=1e-6)
    assert t["trapped_mass_kg"] <= t["mass_left_kg"]
    assert (r.directory / t["png"]).stat().st_size > 10_000
    assert all((r.directory / v).exists() for v in t["vtk"]) and t["vtk"]
    record = json.loads((r.directory / "run.json").read_text())
    assert record["status"] == "complete" and record["commit"]
    page = report.write_report([r], out=tmp_path)
    text = (tmp_path / "part-u_bend.md").read_text()
    assert "upright, then over and shaken" in text and "Known limits" in text
    assert "vibrating_wall:walls" in text
    assert str(page).endswith("part-u_bend.html")


def test_a_current_run_is_reused(drained):
    root, r = drained
    again = part_run.run_part(REPO / "parts" / "u_bend.stl", "mm", "outlet", "in625", PROGRAM,
                              "smoke", root=root)
    assert again.record.cpu_s == r.record.cpu_s and again.record.ended_utc == r.record.ended_utc


def test_an_archived_run_is_reused_and_reported_without_its_fields(drained, tmp_path, monkeypatch):
    """A run archived (run.json, timeseries.csv: no fields) is what a later sitting's run of
    the same inputs reads instead of solving, and what the report is made of: the same
    share left to 1e-12 (the archive keeps the last row), marked as read from the archive,
    the map's picture named as missing."""
    from powderbench.runs import archive
    root, r = drained
    stored, fresh = tmp_path / "benchmarks", tmp_path / "results"
    with archive.archive_under(stored):
        done = archive.archive_run(r.directory, results_root=root, allow_dirty=True)
        assert done.action == "archived", done.why
        assert not any(p.suffix in (".png", ".vtk", ".vtu") for p in stored.rglob("*"))

        monkeypatch.setattr(archive, "RESULTS", fresh)
        monkeypatch.setattr(part_run, "_solve", lambda *a, **k: pytest.fail("solved again"))
        again = part_run.run_part(REPO / "parts" / "u_bend.stl", "mm", "outlet", "in625",
                                  PROGRAM, "smoke", root=fresh)
        seen = part_run.stored_run(REPO / "parts" / "u_bend.stl", "mm", "outlet", "in625",
                                   PROGRAM, "smoke", root=fresh)
    assert again.origin == "archive" and again.record.cpu_s == r.record.cpu_s
    assert again.fraction_left == pytest.approx(r.fraction_left, rel=1e-12, abs=1e-15)
    assert seen is not None and seen.stale == "" and seen.fraction_left == again.fraction_left
    report.write_report([again], out=tmp_path / "reports")
    text = (tmp_path / "reports" / "part-u_bend.md").read_text()
    assert "archive, " in text and "No map picture for 1 program(s)" in text
    assert "upright, then over and shaken" in text


def test_a_run_of_other_inputs_is_shown_stale(drained, monkeypatch):
    """stored_run names a stored run made from other inputs (here: a key that is not the run's)
    stale rather than passing it off as this program's."""
    root, r = drained
    monkeypatch.setattr(part_run, "inputs_hash", lambda mesh, spec: "not-the-runs-key")
    seen = part_run.stored_run(REPO / "parts" / "u_bend.stl", "mm", "outlet", "in625",
                               PROGRAM, "smoke", root=root)
    assert seen is not None and seen.stale.startswith("made from other inputs")


def test_region_shares_of_the_real_run(drained, tmp_path):
    """--region (part/regions.py) on the drained U-bend: a box around the whole cavity
    leaves the run's own share (Eq 24 over the same cells, to 1e-6), the legs and bend
    together hold it all, and the report has the table."""
    from powderbench.part.regions import continuum_shares, parse_region
    _, r = drained
    whole = parse_region("whole=-1,-1,-1,9,11,3", "mm")
    legs = [parse_region(t, "mm") for t in ("closed leg=0,1.5,0,1.5,9,1.5", "bend=0,0,0,7.5,1.5,1.5",
                                             "open leg=6,1.5,0,7.5,9,1.5")]
    shares = continuum_shares(r.directory, [whole, *legs])
    assert shares["whole"] == pytest.approx(r.fraction_left, rel=1e-6)
    # the fill is uniform, so the three parts' shares weighted by their cells (135 each of
    # the 405: 5 cubes of 27 each, the bend's corner cubes in the bend) make the whole
    filled = {"closed leg": 5 * 27, "bend": 5 * 27, "open leg": 5 * 27}
    assert sum(shares[k] * n for k, n in filled.items()) / 405 == pytest.approx(shares["whole"], rel=1e-6)
    report.write_report([r], out=tmp_path, regions=[whole, *legs])
    text = (tmp_path / "part-u_bend.md").read_text()
    assert "## Named regions" in text and "closed leg" in text
