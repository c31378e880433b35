"""The fast part of the stability matrix and the logic that judges it.

The fast cases (refusals, which cost nothing, and a few smoke runs of seconds) run
through the engines for real; `make stress` runs every case. The unit tests below prove
that a wrong outcome, a missing message fragment or a bound out of range is caught:
the matrix can fail."""
import math

import pytest

from powderbench import engines
from powderbench.runs.record import RunRecord
from powderbench.stress import matrix, runner, table
from powderbench.stress.matrix import Case, Expect


# ------------------------------------------------------------------ matching logic
@pytest.mark.parametrize("expect, observed, message, warnings, met", [
    (Expect("completes"), "completes", "", [], True),
    (Expect("completes"), "stops", "NaN or Inf in alpha.particles", [], False),
    (Expect("completes"), "out of bounds", "", [], False),
    (Expect("completes"), "crashed", "ZeroDivisionError", [], False),
    (Expect("refused", "zero gravity"), "refused", "operations.gravity_m_s2: zero gravity", [], True),
    (Expect("refused", "zero gravity"), "refused", "levels.smoke: required level is missing", [], False),
    (Expect("refused", "zero gravity"), "completes", "", ["zero gravity"], False),
    (Expect("warns", "Jamming is expected"), "completes", "", ["... jamming is expected ..."], True),
    (Expect("warns", "jamming is expected"), "completes", "", ["flow may arch"], False),
    (Expect("warns", "jamming is expected"), "stops", "jamming is expected", [], False),
    (Expect("stops", "watchdog"), "stops", "watchdog: no new time step for 300 s", [], True),
    (Expect("stops", "watchdog"), "stops", "FOAM FATAL ERROR", [], False),
    (Expect("stops", "watchdog"), "completes", "", [], False),
])
def test_expectation_matching_catches_a_wrong_outcome(expect, observed, message, warnings, met):
    ok, why = runner.matches(expect, observed, message, warnings)
    assert ok is met, why


def test_an_expectation_needs_a_known_outcome_and_a_fragment():
    with pytest.raises(ValueError, match="allowed"):
        Expect("passes")
    with pytest.raises(ValueError, match="fragment"):
        Expect("refused")
    with pytest.raises(ValueError, match="speed limit"):
        Expect("rests")


@pytest.mark.parametrize("observed, speed, met", [
    ("completes", 1.0e-4, True),
    ("completes", 4.3e-3, False),     # the 0.1 m2/s liquid's creep (stress/matrix.py)
    ("completes", None, False),       # no dense cell left: nothing settled to judge
    ("out of bounds", 1.0e-4, False),
])
def test_a_resting_bed_must_be_slower_than_its_limit(observed, speed, met):
    ok, why = runner.matches(Expect("rests", speed_limit_m_s=1.31e-3), observed, "", [], speed)
    assert ok is met, why


def _continuum_record(**bounds) -> RunRecord:
    b = {"alpha_min": 0.0, "alpha_max": 0.62, "theta_min": 1e-9, "theta_max": 1.0,
         "nan_seen": False}
    b.update(bounds)
    return RunRecord(scene="s", scene_hash="h", engine="continuum", engine_version="v",
                     level="smoke", code_hash="c", status="complete",
                     mass_balance_error=bounds.pop("mass", 1e-6), extra={"bounds": b})


@pytest.mark.parametrize("change, ok", [
    ({}, True),
    ({"alpha_max": 0.6299}, True),
    ({"alpha_max": 0.6301}, False),          # alphaMax + 0.01 = 0.63
    ({"alpha_min": -1e-6}, False),
    ({"theta_min": -1e-12}, False),
    ({"nan_seen": True}, False),
    ({"theta_min": math.nan}, False),
])
def test_continuum_bounds_are_issue_7s(change, ok):
    assert runner.check_bounds(_continuum_record(**change), 0.62)[0] is ok


def test_continuum_mass_balance_and_dem_particle_balance_are_checked():
    rec = _continuum_record()
    rec.mass_balance_error = 2e-3
    ok, text = runner.check_bounds(rec, 0.62)
    assert not ok and "mass balance" in text
    dem = RunRecord(scene="s", scene_hash="h", engine="dem", engine_version="v", level="smoke",
                    code_hash="c", status="complete",
                    extra={"particle_balance": {"max_abs_error_particles": 1}})
    assert not runner.check_bounds(dem, 0.62)[0]
    dem.extra["particle_balance"]["max_abs_error_particles"] = 0
    assert runner.check_bounds(dem, 0.62)[0]


def test_a_complete_run_out_of_bounds_is_observed_as_such():
    rec = _continuum_record(alpha_max=0.7)
    obs = runner._from_records({"case": "x", "engine": "continuum", "scene": "s", "what": "",
                                "expected": "completes"}, [rec], 0.62)
    assert obs.observed == "out of bounds"


def test_knobs_are_set_for_the_case_and_restored():
    import powderbench.engines as mod
    before = mod.ALPHA_SLACK
    over = _continuum_record(alpha_max=0.7)          # 0.08 over alpha_max = 0.62
    assert not runner.check_bounds(over, 0.62)[0]
    with runner.knobs({"powderbench.engines.ALPHA_SLACK": 0.5}):
        assert mod.ALPHA_SLACK == 0.5
        assert runner.check_bounds(over, 0.62)[0]       # the bounds read the knob
    assert mod.ALPHA_SLACK == before
    with pytest.raises(AttributeError, match="no NO_SUCH_SETTING"):
        with runner.knobs({"powderbench.stress.runner.NO_SUCH_SETTING": 1}):
            pass


def test_the_matrix_covers_issue_7_and_selects_by_id():
    ids = {c.id for c in matrix.CASES}
    assert len(ids) == len(matrix.CASES)
    assert {c.engine for c in matrix.CASES} == set(engines.NAMES)
    assert all(c.expect.outcome in matrix.OUTCOMES for c in matrix.CASES)
    assert [c.id for c in matrix.select(["d_zero_gravity"])] == ["d_zero_gravity"]
    with pytest.raises(KeyError, match="allowed"):
        matrix.select(["no_such_case"])
    assert all(c.fast for c in matrix.select(fast=True))


def test_a_case_that_misses_is_reported_as_missed(tmp_path):
    # a refusal case with a deliberately wrong expectation: the runner must say NO
    case = Case("t_wrong", "dem", "conical_hopper", "zero gravity, wrongly expected to run",
                Expect("completes"), ("operations.gravity_m_s2=[0.0, 0.0, 0.0]",))
    obs = runner.run_case(case, root=tmp_path)
    assert obs.observed == "refused" and not obs.met
    frame = table.write([obs], out=tmp_path)
    assert frame.loc[0, "met"] == "NO"
    assert "t_wrong" in (tmp_path / "stability.md").read_text()


# ------------------------------------------------------------------ the fast part
def _fast_case(case):
    """A fast case as a parameter: marked `solver` unless it is refused (or not
    applicable) before any compute."""
    before_compute = case.expect.outcome in ("refused", engines.NOT_APPLICABLE)
    return pytest.param(case, id=case.id, marks=[] if before_compute else [pytest.mark.solver])


@pytest.mark.parametrize("case", [_fast_case(c) for c in matrix.select(fast=True)])
def test_fast_case_meets_its_expectation(case):
    obs = runner.run_case(case)
    assert obs.met, f"{case.id}: {obs.why}; message: {obs.message[:800]}; warnings: {obs.warnings}"


@pytest.mark.parametrize("known, met, verdict, passes", [
    ("", True, "met", True),
    ("", False, "missed", False),
    ("the surface slumps", False, "known miss", True),
    ("the surface slumps", True, "known miss now met", False),   # the note is stale: fail
])
def test_a_known_miss_passes_only_while_it_still_misses(known, met, verdict, passes):
    obs = runner.Observed(case="c", engine="continuum", scene="s", what="w", expected="e",
                          observed="completes", met=met, why="", known=known)
    assert (obs.verdict, obs.passes) == (verdict, passes)


def test_the_known_note_is_not_part_of_a_case_hash():
    case = next(c for c in matrix.CASES if c.id == "c_rest_tilted_stock")
    from dataclasses import replace
    assert replace(case, known="other words").hash() == case.hash()
    assert replace(case, overrides=case.overrides[:-1]).hash() != case.hash()


# ------------------------------------------------------------ the stressed quantity
def test_the_stressed_quantity_is_read_from_the_solver_log_and_judged(tmp_path):
    from powderbench.stress import reach
    run = tmp_path / "run"
    (run / "case").mkdir(parents=True)
    (run / "case" / "log.twoPhaseEulerFoam").write_text(
        "Courant Number mean: 0.01 max: 0.12\nTime = 1e-4\nCourant Number mean: 0.02 max: 0.31\n")
    want = reach.Reach("courant_max", 0.9, "the maxDeltaT cap binds first")
    value = reach.reached(want, [run], [], None)
    assert value == 0.31
    ok, text = reach.verdict(want, value)
    assert not ok and text == ("did not reach courant_max >= 0.9 (reached 0.31): the maxDeltaT "
                               "cap binds first")
    assert reach.verdict(reach.Reach("courant_max", 0.3), value)[0]
    assert not reach.verdict(want, math.nan)[0]          # nothing logged is not reached


def test_a_reach_needs_a_known_quantity_and_one_bound():
    from powderbench.stress.reach import Reach
    with pytest.raises(ValueError, match="allowed"):
        Reach("speed", 1.0)
    with pytest.raises(ValueError, match="at_least or at_most"):
        Reach("gap_diameters")
    with pytest.raises(ValueError, match="at_least or at_most"):
        Reach("gap_diameters", 1.0, at_most=3.0)


def test_drain_relaxation_and_upper_bounds_are_judged_on_the_worst_run(tmp_path):
    import pandas as pd
    from powderbench.scenes import load_scene
    from powderbench.stress import reach
    runs = []
    for i, m_end in enumerate((0.85, 0.75)):     # 15% and 25% of the fill left the domain
        d = tmp_path / f"run{i}"
        d.mkdir()
        pd.DataFrame({"t_s": [0.0, 0.1], "mass_in_domain_kg": [1.0, m_end]}).to_csv(
            d / "timeseries.csv", index=False)
        runs.append(d)
    drain = reach.Reach("drained_fraction", 0.2)
    value = reach.reached(drain, runs, [], None)
    assert value == pytest.approx(0.15)              # the smaller of the two
    assert not reach.verdict(drain, value)[0]
    assert reach.verdict(drain, reach.reached(drain, runs[1:], [], None))[0]
    # 1 s over a 18.3 mm fill: sqrt(2 x 0.0183 / 9.81) = 0.0611 s, 16.4 free-fall times
    bed = load_scene("vibrated_bed")
    rec = _continuum_record()
    rec.simulated_s = 1.0
    rec.extra.update(fill_top_m=0.0183, fill_bottom_m=0.0)
    relax = reach.reached(reach.Reach("relaxation_times", 10.0), [], [rec], bed)
    assert relax == pytest.approx(1.0 / (2 * 0.0183 / 9.81) ** 0.5, rel=1e-3)
    # an upper bound takes the largest: a 1 mm gap over 0.34 mm particles is 2.94 d
    duct = load_scene("wavy_duct")
    recs = [_continuum_record(), _continuum_record()]
    for r, d in zip(recs, (3.4e-4, 5e-4)):
        r.engine, r.extra = "dem", {"dem": {"diameter_m": d}}
    gap = reach.Reach("gap_diameters", at_most=3.0)
    assert reach.reached(gap, [], recs, duct) == pytest.approx(1e-3 / 3.4e-4)
    ok, text = reach.verdict(gap, reach.reached(gap, [], recs, duct))
    assert ok and "<= 3" in text
    assert not reach.verdict(gap, 3.2)[0]


def test_the_fill_speed_is_read_from_liggghts_thermo_output(tmp_path):
    from powderbench.stress import reach
    run = tmp_path / "run"
    run.mkdir()
    # the blast of an overlapping insertion: 0.494 J in 0.02 kg is sqrt(2 x 0.494 / 0.02) = 7.03 m/s
    (run / "log.fill.txt").write_text(
        "    Step    Atoms         KinEng            CPU       tscheck[       tscheck[ \n"
        "       0        0              0              0              0              0 \n"
        "INFO: Particle insertion ins: inserted 566 particle templates (mass 2.000409e-02) at step 1\n"
        " - a total of 566 particle templates (mass 2.000409e-02) inserted so far.\n"
        "     137      566     0.49368969     0.11106992            0.2     0.10767103 \n"
        "     274      566     0.16369279     0.17916825            0.2    0.098465366 \n"
        "Loop time of 0.207446 on 1 procs for 959 steps with 566 atoms\n")
    speed = reach.reached(reach.Reach("fill_speed_m_s", 0.485), [run], [], None)
    assert speed == pytest.approx((2 * 0.49368969 / 2.000409e-02) ** 0.5, rel=1e-6)


def test_every_case_that_runs_states_what_it_must_reach():
    runs = [c for c in matrix.CASES if c.expect.outcome in ("completes", "warns", "rests")]
    assert len(matrix.CASES) >= 30
    missing = [c.id for c in runs if not c.reaches]
    assert not missing, f"cases that run without a stressed quantity: {missing}"
    named = {c.id: {r.quantity: r for r in c.reaches} for c in matrix.CASES}
    assert named["c_courant_at_limit"]["courant_max"].at_least == 0.54
    assert named["c_alpha_at_max"]["alpha_max"].at_least > 0.619
    # every discharge is judged on 20% of its fill having left, or on a stated number of
    # relaxation times where it may not drain (an arrested or jamming powder)
    from powderbench.scenes import load_scene
    for c in runs:
        if "stop_at_mass_fraction" in " ".join(c.overrides):
            assert "drained_fraction" in named[c.id], c.id
        if "discharge" in load_scene(c.scene).measure:
            assert {"drained_fraction", "relaxation_times", "simulated_s",
                    "precession_turn_deg"} & set(named[c.id]), c.id
    for c in runs:
        vibrated = any("frequency_Hz" in o for o in c.overrides)
        assert not vibrated or "vibration_periods" in named[c.id], c.id


def test_the_table_reports_only_cases_of_the_matrix(tmp_path):
    for case in ("c_courant_4x", "c_alpha_at_max"):      # a renamed case's folder stays behind
        runner.Observed(case=case, engine="continuum", scene="hall_in625", what="w",
                        expected="completes", observed="completes", met=True, why="").write(tmp_path / case)
    assert [o.case for o in table.collect(tmp_path)] == ["c_alpha_at_max"]
