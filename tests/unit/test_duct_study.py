"""The duct study's plan (studies/duct.toml) and its measures, on runs written here with a
known answer (the solver runs of the study are long: `powderbench duct-study --run`).

- every case is a valid scene; a set equal to the shipped value is dropped, so the same
  drain asked by two sweeps is one run;
- the last-stage measure of a drain that empties at a constant rate W and then leaves its
  last 9% at W/4 is 4 (within the 1% the sampling allows), and finding 1 calls it slowed;
  a liquid's drain (Torricelli) gives 2.1, and finding 1 does not;
- finding 7 finds the separation below which the rate is under 1% of the widest gap's, or
  infers it from the trend where every gap flows.
"""
from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from powderbench import engines
from powderbench.duct import findings, report, study
from powderbench.runs import RunRecord, run_dir, write_timeseries
from powderbench.runs.record import results_under
from powderbench.scenes import scene_hash


def test_every_case_is_a_valid_scene_and_shared_cases_are_one_run():
    plan = study.load_study()
    cases = study.cases(plan)
    for case in cases:
        scene, _ = case.scene_and_variant          # raises SceneError when invalid
        assert scene.levels["standard"].stop_at_mass_fraction == 0.01
    by_name = {(c.sweep.split()[0], c.name, c.engine): c for c in cases}
    shipped = by_name[("vibration", "vibrated, precessed", "continuum")]
    again = by_name[("precession", "10 deg, 0.1 rad/s", "continuum")]
    assert shipped.sets == again.sets
    assert not any("precession_half_angle_deg=10" in s for s in shipped.sets)
    assert len({(c.engine, c.sets) for c in cases}) < len(cases)


def _write_run(case, t, mass_kg, arrested_s=None, code_hash=None, scene_hash_=None):
    scene, variant = case.scene_and_variant
    out = run_dir(scene.name, case.engine, "standard", variant)
    write_timeseries(out, pd.DataFrame({"t_s": t, "mass_in_domain_kg": mass_kg,
                                        "mass_out_kg": mass_kg[0] - mass_kg,
                                        "mass_in_hopper_kg": 0.9 * mass_kg}))
    rec = RunRecord(scene=scene.name, scene_hash=scene_hash_ or scene_hash(scene), engine=case.engine,
                    engine_version="test", level="standard",
                    code_hash=code_hash or engines.get(case.engine).code_hash(), variant=variant,
                    status="complete", simulated_s=float(t[-1]), cpu_s=1.0)
    # as the DEM records an arch (dem/runner: no particle left the orifice for a while)
    rec.extra["arrested"] = {"t_s": arrested_s, "passed": 1, "still_for_chunks": 2} if arrested_s else None
    rec.write(out)


def _drain(m0, rate, tail_rate, t_end, n=4000):
    """Mass against time: constant `rate` down to 10% of m0, then `tail_rate`."""
    t = np.linspace(0.0, t_end, n)
    t10 = 0.9 * m0 / rate
    m = np.where(t <= t10, m0 - rate * t, 0.1 * m0 - tail_rate * (t - t10))
    return t, np.maximum(m, 1e-9 * m0)


def test_a_slowed_last_stage_is_measured_and_found(tmp_path):
    plan = study.load_study()
    still = [c for c in study.cases(plan, sweeps=[1], engines=["continuum"]) if "still" in c.name]
    m0, rate = 2e-3, 1e-3
    with results_under(tmp_path):
        for case in still:
            _write_run(case, *_drain(m0, rate, rate / 4, 4.5))
        measured = [findings.measure(c) for c in study.cases(plan, sweeps=[1], engines=["continuum"])]
    got = {m.case.name: m for m in measured}
    m = got["vibrated, still"]
    assert m.ok, m.status
    assert math.isclose(m.rate_kg_s, rate, rel_tol=1e-3)
    assert math.isclose(m.last_stage_ratio, 4.0, rel_tol=0.01)
    # the tail reaches 1% at t10 + 0.09 m0 / (rate / 4)
    assert math.isclose(m.time_to_empty_s, 0.9 * m0 / rate + 0.36 * m0 / rate, rel_tol=1e-3)
    text, reproduced = findings.finding_1(measured, "continuum")
    assert reproduced is True, text


def test_a_liquid_drain_is_not_a_slowed_last_stage(tmp_path):
    """Torricelli, m = m0 (1 - t/T)^2: from 30% to 10% of the fill the flow is
    0.2 m0 / (T (sqrt 0.3 - sqrt 0.1)), and the last 9% takes T (sqrt 0.1 - sqrt 0.01):
    2.07 times what that flow would take; a head-driven tail is not corner trapping."""
    plan = study.load_study()
    still = [c for c in study.cases(plan, sweeps=[1], engines=["continuum"]) if "still" in c.name]
    m0, T = 2e-3, 3.0
    t = np.linspace(0.0, T, 6001)
    with results_under(tmp_path):
        for case in still:
            _write_run(case, t, m0 * (1 - t / T) ** 2 + 1e-9)
        measured = [findings.measure(c) for c in study.cases(plan, sweeps=[1], engines=["continuum"])]
    expected = (math.sqrt(0.1) - 0.1) * 0.2 / ((math.sqrt(0.3) - math.sqrt(0.1)) * 0.09)
    m = next(x for x in measured if x.case.name == "vibrated, still")
    assert math.isclose(m.last_stage_ratio, expected, rel_tol=0.01) and 2.0 < expected < 2.2
    text, reproduced = findings.finding_1(measured, "continuum")
    assert reproduced is False, text


def test_drains_that_end_above_10_percent_leave_the_last_stage_unmeasured(tmp_path):
    # constant-rate drains stopped at 40% of the fill: no last stage to measure (finding 1),
    # nor the trapped powder that precession should remove (finding 2)
    plan = study.load_study()
    m0 = 2e-3
    with results_under(tmp_path):
        for case in study.cases(plan, sweeps=[1], engines=["continuum"]):
            left = 0.39 if "precessed" in case.name else 0.40
            t = np.linspace(0.0, 4.5, 400)
            _write_run(case, t, m0 * (1 - (1 - left) * t / 4.5))
        measured = [findings.measure(c) for c in study.cases(plan, sweeps=[1], engines=["continuum"])]
    text, reproduced = findings.finding_1(measured, "continuum")
    assert reproduced is None and "not measured" in text
    text, reproduced = findings.finding_2(measured, "continuum")
    assert reproduced is None and "not measured" in text, text


def test_an_arch_that_holds_the_powder_is_no_slow_last_stage_and_precession_must_clear_it(tmp_path):
    """The DEM's unvibrated, still drain arrests at 40% of the fill (an arch); its precessed
    twin arrests too at 35%: the drain stops before any last stage (finding 1: no), and
    precession does not get past 10% of the fill (finding 2: no). The vibrated pair, which
    never arrests, decides nothing."""
    plan = study.load_study()
    m0 = 2e-3
    cases = study.cases(plan, sweeps=[1], engines=["dem"])
    with results_under(tmp_path):
        for case in cases:
            unvibrated = case.name.startswith("not vibrated")
            left = (0.35 if "precessed" in case.name else 0.40) if unvibrated else 0.39
            t = np.linspace(0.0, 3.0, 300)
            m = np.maximum(m0 * (1 - (1 - left) * t / 2.0), left * m0)
            _write_run(case, t, m, arrested_s=3.0 if unvibrated else None)
        measured = [findings.measure(c) for c in cases]
    text, reproduced = findings.finding_1(measured, "dem")
    assert reproduced is False and "arrested at 3 s" in text and "no last stage" in text, text
    text, reproduced = findings.finding_2(measured, "dem")
    assert reproduced is False and "not vibrated, precessed arrests too, above 10%" in text, text
    # precession that gets the arrested drain below 10% of the fill removes it
    with results_under(tmp_path):
        np_case = next(c for c in cases if c.name == "not vibrated, precessed")
        t = np.linspace(0.0, 3.0, 300)
        _write_run(np_case, t, m0 * np.maximum(1 - t / 2.5, 0.05))
        measured = [findings.measure(c) for c in cases]
    text, reproduced = findings.finding_2(measured, "dem")
    assert reproduced is None and "not measured" in text, text   # the vibrated pair undecided
    # a precessed drain still flowing above 10% when it ended decides nothing
    with results_under(tmp_path):
        _write_run(np_case, t, m0 * np.maximum(1 - t / 5.0, 0.30))
        measured = [findings.measure(c) for c in cases]
    text, reproduced = findings.finding_2(measured, "dem")
    assert reproduced is None and "still draining above 10%" in text, text


def test_the_no_flow_gap_needs_four_measured_gaps_for_a_verdict(tmp_path):
    """The narrowest separations (the dearest runs) not run: W = A (g - 0.3 mm)^2.5 at 2,
    1.5 and 1 mm fits g0 = 0.3 mm, but one degree of freedom tests nothing, so no verdict;
    with 0.75 mm as well it decides, and the row says which gap is missing."""
    plan = study.load_study()
    gaps = study.cases(plan, sweeps=[4], engines=["continuum"])
    for narrowest, expected in ((1.0, None), (0.75, True)):
        with results_under(tmp_path / str(narrowest)):
            for case in gaps:
                gap_mm = 1e3 * case.scene_and_variant[0].geometry.duct_gap_m
                if gap_mm >= narrowest:
                    t = np.linspace(0.0, 1.0, 200)
                    _write_run(case, t, 2e-3 - 1e-3 * (gap_mm - 0.3) ** 2.5 * t * 0.5)
            measured = [findings.measure(c) for c in gaps]
        text, reproduced = findings.finding_7(measured, "continuum")
        missing = 2 if narrowest == 1.0 else 1
        assert reproduced is expected and "g0 = 0.3 +-" in text, text
        assert f"{missing} of 5 separations not measured" in text, text


def test_the_cost_counts_a_shared_run_once(tmp_path):
    from powderbench.duct.report import study_cost
    plan = study.load_study()
    with results_under(tmp_path):
        shipped = [c for c in study.cases(plan) if c.engine == "continuum" and c.name in
                   ("vibrated, precessed", "10 deg, 0.1 rad/s")]
        assert len(shipped) == 2 and shipped[0].sets == shipped[1].sets
        _write_run(shipped[0], *_drain(2e-3, 1e-3, 1e-3, 4.5))     # cpu_s = 1 s
        done = [m for m in (findings.measure(c) for c in study.cases(plan)) if m.ok]
    assert len(done) >= 2 and len({m.case.sets for m in done}) == 1   # the sweeps share the run
    cpu_h, drains = study_cost(plan, done)
    assert math.isclose(cpu_h, 1.0 / 3600) and len(drains) == 1


@pytest.mark.parametrize("no_flow_below_mm,g0_mm,expected",
                         [(0.75, 0.0, True), (None, 0.15, True), (None, -0.5, False)])
def test_no_flow_separation(tmp_path, no_flow_below_mm, g0_mm, expected):
    """Rates W = A (g - g0)^2.5 at the sweep's gaps: no flow at and below 0.75 mm is found
    directly; where every gap flows, the fit infers g0 = 0.15 mm (a gap where flow stops,
    below the narrowest run; at 0.5 mm the drain is still over 1% of the fill in 1 s) or
    -0.5 mm (none), within one sd of the exact rates."""
    plan = study.load_study()
    gaps = study.cases(plan, sweeps=[4], engines=["continuum"])
    with results_under(tmp_path):
        for case in gaps:
            gap_mm = 1e3 * case.scene_and_variant[0].geometry.duct_gap_m
            rate = 1e-3 * (gap_mm - g0_mm) ** 2.5
            if no_flow_below_mm is not None and gap_mm <= no_flow_below_mm:
                rate = 0.0
            t = np.linspace(0.0, 1.0, 200)
            _write_run(case, t, 2e-3 - rate * t * 0.5)
        measured = [findings.measure(c) for c in gaps]
    text, reproduced = findings.finding_7(measured, "continuum")
    assert reproduced is expected, text
    if no_flow_below_mm:
        assert "no flow at 0.75 mm and below" in text
    else:
        assert f"g0 = {g0_mm:.2g} +-" in text


def _cone_angle_deg(case) -> float:
    man = case.scene_and_variant[0].operations.manipulation
    return man.precession_half_angle_deg if man else 0.0


def _angle_runs(tmp_path, mass_of):
    """Sweep 2's continuum cases run as m = mass_of(angle, t) over 4.5 s, each stopped at the
    first sample under 1% of its fill (as stop_at_mass_fraction does); their measures."""
    plan = study.load_study()
    angles = study.cases(plan, sweeps=[2], engines=["continuum"])
    with results_under(tmp_path):
        for case in angles:
            t = np.linspace(0.0, 4.5, 901)
            m = mass_of(_cone_angle_deg(case), t)
            under = np.nonzero(m < 0.01 * m[0])[0]
            end = under[0] + 1 if under.size else len(t)
            _write_run(case, t[:end], m[:end])
        return [findings.measure(c) for c in angles]


@pytest.mark.parametrize("emptied", [True, False])
def test_the_best_cone_angle_is_found_by_time_or_by_what_is_left(tmp_path, emptied):
    """Finding 5 on constant-rate drains whose rate peaks at 7.5 deg: when they empty, the
    shortest Eq 40 time is at 7.5 deg; when every drain stops at 4.5 s first, the times would
    all tie at 4.5 s, so the least left at the end must pick 7.5 deg instead."""
    m0 = 2e-3

    def mass(angle, t):
        rate = m0 / 2.0 * (1.5 - abs(angle - 7.5) / 25)        # 0.75 m0/s at 7.5 deg
        return np.maximum(m0 - (rate if emptied else rate / 4.0) * t, 0.005 * m0)
    measured = _angle_runs(tmp_path, mass)
    assert all(math.isfinite(m.time_to_empty_s) is emptied for m in measured)
    text, reproduced = findings.finding_5(measured, "continuum")
    assert reproduced is True, text
    assert ("best by time to empty: 7.5 deg" if emptied else "best by share left at the end: 7.5 deg") in text


def test_a_sweep_an_engine_does_not_run_says_so():
    """Sweep 3 (frequency) is continuum-only in studies/duct.toml: finding 4's DEM cell says
    'not run', not '0 of 0 frequencies measured'."""
    plan = study.load_study()
    measured = [findings.Measured(c, "missing", "run") for c in study.cases(plan)]
    row = next(f for f in findings.findings(measured) if f.number == 4)
    assert row.by_engine["dem"] == ("not run: studies/duct.toml has no dem cases in this sweep", None)
    table = report.findings_table(findings.findings(measured))
    assert table.loc[table.finding == 4, "reproduced? (continuum / DEM)"].item().endswith("/ not run")
    assert "of 5 frequencies measured" in row.by_engine["continuum"][0]


@pytest.mark.parametrize("left,verdict", [(0.04, True), (0.07, True)])
def test_a_last_stage_cut_short_is_measured_over_what_it_reached(tmp_path, left, verdict):
    """A constant-rate drain W to 10% of the fill, then W/4, stopped with `left` of the
    fill: over 10% -> left the stage took 4 x the time at W (1%), and the rest at its final
    W/4 makes the whole stage's bound 4 too, slowed, whether it stopped at 4% or 7%."""
    plan = study.load_study()
    still = [c for c in study.cases(plan, sweeps=[1], engines=["continuum"]) if "still" in c.name]
    m0, rate = 2e-3, 1e-3
    t10 = 0.9 * m0 / rate
    t_end = t10 + (0.10 - left) * m0 / (rate / 4)
    with results_under(tmp_path):
        for case in still:
            t = np.linspace(0.0, t_end, 4000)
            m = np.where(t <= t10, m0 - rate * t, 0.1 * m0 - rate / 4 * (t - t10))
            _write_run(case, t, m)
        measured = [findings.measure(c) for c in study.cases(plan, sweeps=[1], engines=["continuum"])]
    m = next(x for x in measured if x.case.name == "vibrated, still")
    assert math.isclose(m.last_stage_ratio, 4.0, rel_tol=0.01)
    assert math.isclose(m.last_stage_end_share, left, rel_tol=1e-3)
    text, reproduced = findings.finding_1(measured, "continuum")
    assert reproduced is verdict, text
    assert "(90% of it in the hopper)" in text       # the runs keep 0.9 of their mass there


def test_vibration_sets_the_flow_when_the_unvibrated_duct_does_not_flow(tmp_path):
    """Finding 3: the vibrated pair drains at 1 g/s with and without precession, the
    unvibrated pair drains nothing (no rate): vibration sets the flow, manipulation does
    not change it, reproduced."""
    plan = study.load_study()
    pair = study.cases(plan, sweeps=[1], engines=["continuum"])
    m0 = 2e-3
    with results_under(tmp_path):
        for case in pair:
            t = np.linspace(0.0, 1.0, 200)
            rate = 0.0 if case.name.startswith("not vibrated") else 1e-3
            _write_run(case, t, m0 - rate * t)
        measured = [findings.measure(c) for c in pair]
    text, reproduced = findings.finding_3(measured, "continuum")
    assert reproduced is True and "no flow unvibrated" in text, text


@pytest.mark.parametrize("b,c,expected", [(-0.05, 2.0, True), (0.5, 1.0, False)])
def test_the_plateau_is_decided_by_the_eq41_slope(tmp_path, b, c, expected):
    """Finding 4 on exact Eq 41 rates at the sweep's frequencies: d ln m / d ln f at the
    highest is b + c / f_max, -0.025 (a plateau) or 0.51 (rising), with no scatter."""
    from powderbench.comparisons.metrics import eq41
    plan = study.load_study()
    freqs = study.cases(plan, sweeps=[3], engines=["continuum"])
    with results_under(tmp_path):
        for case in freqs:
            f = case.scene_and_variant[0].operations.vibration[0].frequency_Hz
            rate = float(eq41(f, 1e-3, b, c))
            t = np.linspace(0.0, 1e-3 / rate, 400)          # half of the 2 g, at the rate
            _write_run(case, t, 2e-3 - rate * t)
        measured = [findings.measure(c) for c in freqs]
        written = report.write_report(plan, root=tmp_path, out=tmp_path / "reports")
    text, reproduced = findings.finding_4(measured, "continuum")
    assert reproduced is expected, text
    md = next(p for p in written if p.suffix == ".md").read_text()
    row = next(line for line in md.splitlines() if line.startswith("| 4 |"))
    assert f"| {'yes' if expected else 'no'} / " in row and "g/s*" not in row, row
    assert (tmp_path / "reports" / "figures" / "duct" / "eq41.png").stat().st_size > 10_000


def test_an_emptied_drain_beats_drains_that_did_not_empty(tmp_path):
    """Finding 5 with only 7.5 deg emptying (the others stop at 4.5 s with 1.02% left): 7.5
    deg is best, though by the share left alone (1% against 1.02%) it would be within the
    5% that counts as a change."""
    m0 = 2e-3

    def mass(angle, t):
        if angle == 7.5:
            return np.maximum(m0 - m0 / 4.0 * t, 0.005 * m0)
        return m0 - 0.9898 * m0 * t / 4.5
    measured = _angle_runs(tmp_path, mass)
    text, reproduced = findings.finding_5(measured, "continuum")
    assert reproduced is True and "best by time to empty: 7.5 deg" in text, text


def _without(measured, omega):
    """The measures with the cases at a precession rate of omega (rad/s) not run."""
    def at(m):
        man = m.case.scene_and_variant[0].operations.manipulation
        return man is not None and man.precession_half_angle_deg > 0 and \
            math.isclose(man.precession_rate_rad_s, omega)
    return [findings.Measured(m.case, "missing", "run") if at(m) else m for m in measured]


def test_one_rate_without_the_minimum_decides_finding_5_before_the_other_is_run(tmp_path):
    """The paper claims the 5-10 deg minimum at 0.1 and 1 rad/s both: drains that empty
    fastest at 0 deg (rate falling with the angle) at 1 rad/s decide "no" while 0.1 rad/s is
    still missing; with the minimum at 7.5 deg the missing rate leaves it undecided."""
    m0 = 2e-3

    def falling(angle, t):
        return np.maximum(m0 - m0 / 2.0 * (1 - angle / 40) * t, 0.005 * m0)

    def peaked(angle, t):
        return np.maximum(m0 - m0 / 2.0 * (1.5 - abs(angle - 7.5) / 25) * t, 0.005 * m0)
    text, reproduced = findings.finding_5(_without(_angle_runs(tmp_path, falling), 0.1), "continuum")
    assert reproduced is False and "best by time to empty: 0 deg" in text, text
    assert "0.1 rad/s: 1 of 5 angles measured" in text, text
    text, reproduced = findings.finding_5(_without(_angle_runs(tmp_path, peaked), 0.1), "continuum")
    assert reproduced is None and "best by time to empty: 7.5 deg" in text, text


def test_finding_6_waits_for_every_angle_pair(tmp_path):
    """Finding 6 on drains whose rate at 1 rad/s is 20% below that at 0.1 rad/s (more than
    the 5% change): "yes" with all four angle pairs, no verdict while one is missing, though
    the measured pairs are printed; and the size of Eq 38's centrifugal term beside them."""
    m0 = 2e-3
    plan = study.load_study()
    cases = study.cases(plan, sweeps=[2], engines=["continuum"])
    with results_under(tmp_path):
        for case in cases:
            man = case.scene_and_variant[0].operations.manipulation
            fast = man is not None and math.isclose(man.precession_rate_rad_s, 1.0)
            t = np.linspace(0.0, 4.5, 901)
            m = np.maximum(m0 - m0 / 2.0 * (0.8 if fast else 1.0) * t, 0.005 * m0)
            _write_run(case, t, m)
        measured = [findings.measure(c) for c in cases]
    text, reproduced = findings.finding_6(measured, "continuum")
    assert reproduced is True and "1 rad/s worse in 4 of 4" in text, text
    # Eq 38 by hand: 1 rad/s^2 x the 10 mm hopper's corner, 5 sqrt(2) mm from the y axis
    assert f"at most {100 * 5e-3 * math.sqrt(2) / 9.81:.2g}% of g" in text, text
    measured[-1] = findings.Measured(measured[-1].case, "interrupted", "run")
    text, reproduced = findings.finding_6(measured, "continuum")
    assert reproduced is None and "3 of 4 angle pairs measured" in text, text


def test_the_duct_state_weights_alpha_by_volume_and_theta_by_solids(tmp_path):
    """duct_state on fields written here (foamlib): two cells in the duct, alpha 0.1 and
    0.4 in volumes 1 and 3 (mean 0.325), Theta 1 and 2 (solids-weighted (0.1 + 2.4) / 1.3),
    and a hopper cell above the duct that must not count."""
    from foamlib import FoamFieldFile

    from powderbench.duct.state import duct_state
    from powderbench.geometry import wavy_duct_heights_m
    plan = study.load_study()
    case = next(c for c in study.cases(plan, sweeps=[3], engines=["continuum"]) if c.name == "5 Hz")
    scene, variant = case.scene_and_variant
    outlet_top, duct_top, _, _ = wavy_duct_heights_m(scene.geometry)
    mid = 0.5 * (outlet_top + duct_top)
    with results_under(tmp_path):
        folder = run_dir(scene.name, "continuum", "standard", variant) / "case"
        for time, fields in {"0": {"C": [[0, mid, 0], [0, mid, 1e-4], [0, duct_top + 1e-3, 0]],
                                   "V": [1.0, 3.0, 5.0]},
                             "0.5": {"alpha.particles": [0.1, 0.4, 0.6],
                                     "Theta.particles": [1.0, 2.0, 9.0]}}.items():
            (folder / time).mkdir(parents=True, exist_ok=True)
            for name, values in fields.items():
                f = FoamFieldFile(folder / time / name)
                f.internal_field = np.array(values, dtype=float)
        state = duct_state(case, "0.5")
    assert math.isclose(state.alpha, 0.325, rel_tol=1e-12)
    assert math.isclose(state.theta_m2_s2, 2.5 / 1.3, rel_tol=1e-12)


def _write_fields(folder, fields_at):
    from foamlib import FoamFieldFile
    for time, fields in fields_at.items():
        (folder / time).mkdir(parents=True, exist_ok=True)
        for name, values in fields.items():
            FoamFieldFile(folder / time / name).internal_field = np.array(values, dtype=float)


@pytest.mark.parametrize("half_domain", [False, True])
def test_the_fullest_corner_share_counts_the_hopper_at_the_last_write(tmp_path, half_domain):
    """fullest_corner_share on fields written here: hopper cells in three quadrants holding
    solids 0.5 x 2, 0.25 x 1 and 0.25 x 1 at the last write (4.5 s), a duct cell that must
    not count and an earlier write that must not be read: the fullest holds 1/2. A half
    domain (z >= 0 only) mirrors: cells 1 (x > 0) and 1 (x < 0) of solids, so each of the
    four quadrants holds 1/4."""
    from powderbench.duct.state import fullest_corner_share
    from powderbench.geometry import wavy_duct_heights_m
    plan = study.load_study()
    case = next(c for c in study.cases(plan, sweeps=[1], engines=["continuum"])
                if c.name == "not vibrated, precessed")
    scene, variant = case.scene_and_variant
    _, duct_top, _, _ = wavy_duct_heights_m(scene.geometry)
    y, z = duct_top + 1e-3, 1e-3
    if half_domain:
        centres = [[1e-3, y, z], [-1e-3, y, z], [0, duct_top - 1e-3, z]]
        alpha, expected = [0.5, 0.5, 0.6], 0.25
    else:
        centres = [[1e-3, y, z], [-1e-3, y, z], [-1e-3, y, -z], [0, duct_top - 1e-3, 0]]
        alpha, expected = [0.5, 0.25, 0.25, 0.6], 0.5
    with results_under(tmp_path):
        folder = run_dir(scene.name, "continuum", "standard", variant) / "case"
        _write_fields(folder, {"0": {"C": centres, "V": [2.0] * len(centres)},
                               "2.25": {"alpha.particles": [0.6] * len(centres)},
                               "4.5": {"alpha.particles": alpha}})
        share = fullest_corner_share(case)
    assert math.isclose(share, expected, rel_tol=1e-12), share


def test_a_run_made_by_other_engine_code_is_stale_not_used_and_rerun(tmp_path, monkeypatch):
    """A complete 5 Hz run made under the code-hash rule by engine code that is not the
    checked-out one: stale, with the reason, not measured, counted in the report's first
    line, and re-run by --run."""
    plan = study.load_study()
    sweep3 = study.cases(plan, sweeps=[3], engines=["continuum"])
    case = next(c for c in sweep3 if c.name == "5 Hz")
    t = np.linspace(0.0, 1.0, 101)
    ran = []
    monkeypatch.setattr(study.supervise, "run_child", lambda cmd, cwd: (ran.append(cmd), (1, ""))[1])
    with results_under(tmp_path):
        _write_run(case, t, 2e-3 - 1e-3 * t, code_hash="0123456789abcdef")
        m = findings.measure(case)
        assert m.status == "stale" and not m.ok and "0123456789abcdef" in m.stale, m
        assert "0123456789abcdef" in report.cases_table([m]).source.item()
        assert report.currency_note([m]).startswith("Runs: 0 current, 1 stale, 0 missing")
        study.run_missing(plan, sweeps=[3], engines=["continuum"])
        assert len(ran) == len(sweep3), ran
        assert any("operations.vibration.0.frequency_Hz=5" in cmd for cmd in ran)


def test_every_no_has_its_why_and_a_left_out_sweep_its_reason():
    """A finding that reads no says why in the table (findings.WHY_NOT: each (finding,
    engine) the archive reads no for has its text); one whose sweep is left out says so."""
    # a verdict may be numpy's bool (a comparison of measured rates)
    row = findings.Finding(3, findings.PAPER[3], {"continuum": ("x", np.bool_(False)), "dem": ("y", True)})
    missing = findings.Finding(7, findings.PAPER[7], {"continuum": ("1 of 5", None),
                                                      "dem": ("not run: ...", None)})
    table = report.findings_table([row, missing])
    why = list(table["why not (where no, or left out)"])
    assert why[0].startswith("continuum: the walls' heat flux") and "dem:" not in why[0]
    assert why[1].startswith("sweep 4 (1.5 to 0.5 mm) not run")
    for (number, engine) in findings.WHY_NOT:
        assert 1 <= number <= 7 and engine in ("continuum", "dem")
