"""Speed knobs ([ladder.knobs], tradeoff/knobs.py) on runs written here with a known answer:
the conical hopper's continuum maxCo at 0.15, 0.3 (its default: the standard level's own
run) and 0.6 with Eq 39 rates 100, 101 and 104 g/s at 20, 10 and 5 CPU s per simulated s.
Against the most converged rung (0.15): errors 0, +1% and +4%; speed-ups over the default
0.5, 1 and 2; within 5% the cheapest setting is 0.6 (2x), within 1% the default."""
import math

import numpy as np
import pandas as pd
import pytest

from powderbench import engines
from powderbench.comparisons import seeds
from powderbench.runs import RunRecord, run_dir, write_timeseries
from powderbench.runs.record import results_under
from powderbench.scenes import load_scene, scene_hash
from powderbench.tradeoff import knobs, sweep
from powderbench.tradeoff.rungs import knob_rungs


def _write(scene, level, rate_kg_s, cpu_per_sim_s, engine="continuum", variant=None):
    t = np.linspace(0.0, 1.0, 200)
    out = run_dir(scene.name, engine, level, variant)
    write_timeseries(out, pd.DataFrame({"t_s": t, "mass_in_domain_kg": 0.2 - rate_kg_s * t,
                                        "mass_out_kg": rate_kg_s * t}))
    RunRecord(scene=scene.name, scene_hash=scene_hash(scene), engine=engine,
              engine_version="test", level=level, code_hash=engines.get(engine).code_hash(),
              status="complete", simulated_s=1.0, cpu_s=cpu_per_sim_s, variant=variant).write(out)


def test_rungs_skip_the_default_and_name_their_levels():
    scene = load_scene("conical_hopper")
    courant = [r for r in knob_rungs(scene, "continuum") if r.knob == "continuum.max_courant"]
    assert [r.level_name for r in courant] == ["max_courant_0", "max_courant_1", "max_courant_2"]
    assert [knobs.is_default(scene, r) for r in courant] == [False, True, False]
    assert courant[2].scene.levels["max_courant_2"].continuum.max_courant == 0.6
    dt = [r for r in knob_rungs(scene, "dem") if r.knob == "dem.time_step_fraction"]
    assert dt[0].option_dict == {"time_step_fraction": 0.1}
    planned = {t.rung.level_name for t in sweep.plan(["conical_hopper"])[0] if t.rung.kind == "knob"}
    assert "max_courant_1" not in planned and "max_courant_0" in planned


def test_error_speed_up_and_ranking(tmp_path):
    scene = load_scene("conical_hopper")
    courant = {r.value: r for r in knob_rungs(scene, "continuum") if r.knob == "continuum.max_courant"}
    with results_under(tmp_path):
        _write(courant[0.15].scene, "max_courant_0", 0.100, 20.0)
        _write(scene, "standard", 0.101, 10.0)
        _write(courant[0.6].scene, "max_courant_2", 0.104, 5.0)
        frame = knobs.knob_frame(["conical_hopper"], root=tmp_path)
    g = frame[frame.knob == "continuum.max_courant"].set_index("value")
    assert np.allclose(g.error.loc[[0.15, 0.3, 0.6]], [0.0, 0.01, 0.04], atol=1e-6)
    assert np.allclose(g.speed_up.loc[[0.15, 0.3, 0.6]], [0.5, 1.0, 2.0])
    best5 = knobs.ranking(frame, 0.05).iloc[0]
    assert best5.knob == "continuum.max_courant" and best5.value == 0.6 and math.isclose(best5.speed_up, 2.0)
    best1 = knobs.ranking(frame, 0.0100001)
    assert best1[best1.knob == "continuum.max_courant"].iloc[0].value == 0.3
    # the other knobs share the default run only: nothing measured to rank them by
    assert set(knobs.ranking(frame, 0.05).knob) == {"continuum.max_courant"}
    rec = knobs.recommendation(frame).set_index(["engine", "tolerance"])
    assert rec.loc[("continuum", 0.05)].setting.startswith("continuum.max_courant = 0.6")
    assert rec.loc[("continuum", 0.05)].speed_up == 2.0
    assert rec.loc[("continuum", 0.01)].setting == "the standard level"
    assert "x2.00" in knobs.largest_speed_ups(frame)


def test_a_sweep_of_one_kind_plans_only_those_rungs():
    """`--kind ladder` runs the resolution rungs alone (the knobs' reference), `--kind knobs`
    the knob rungs alone; the conical hopper has 4 continuum and 3 DEM ladder rungs."""
    kinds = {k: [t.rung for t in sweep.plan(["conical_hopper"], kind=k)[0]] for k in sweep.KINDS}
    assert {r.kind for r in kinds["knobs"]} == {"knob"}
    assert "knob" not in {r.kind for r in kinds["ladder"]}
    assert [r.engine for r in kinds["ladder"]].count("continuum") == 4
    assert [r.engine for r in kinds["ladder"]].count("dem") == 3
    assert len(kinds["all"]) == len(kinds["ladder"]) + len(kinds["knobs"])


def test_a_dem_knob_inside_the_seed_spread_is_chance(tmp_path):
    """The DEM's standard case at 150 g/s with members at 147 and 153 (sd 2.0%); the time-step
    fraction at 0.1, 0.2 (default) and 0.3 gives 151, 150 and 149 g/s: effects of 0.7% and
    1.3% against the 0.1 rung, inside 2 sd = 4%, so the table calls them chance."""
    scene = load_scene("conical_hopper")
    dt = {r.value: r for r in knob_rungs(scene, "dem") if r.knob == "dem.time_step_fraction"}
    with results_under(tmp_path):
        _write(scene, "standard", 0.150, 10.0, engine="dem")
        for seed, rate in zip(seeds.EXTRA_SEEDS, (0.147, 0.153)):
            _write(scene, "standard", rate, 10.0, engine="dem", variant=seeds.variant("", seed))
        _write(dt[0.1].scene, "time_step_fraction_0", 0.151, 20.0, engine="dem")
        _write(dt[0.3].scene, "time_step_fraction_2", 0.149, 6.7, engine="dem")
        frame = knobs.knob_frame(["conical_hopper"], root=tmp_path)
    g = frame[frame.knob == "dem.time_step_fraction"].set_index("value")
    assert np.allclose(g.seed_sd_rel, 0.02, rtol=1e-6) and (g.seed_members == 3).all()
    assert g.inside_seed_spread.all()
    # equal steps of 1 g/s do not shrink: "divergent", usable only where its 1.3% band fits
    assert (g.ladder_verdict == "divergent").all()
    assert g.ladder_band.iloc[0] == pytest.approx(0.02 / 1.51, rel=1e-6)
    assert "dem.time_step_fraction" not in set(knobs.ranking(frame, 0.01).get("knob", ()))
    best = knobs.ranking(frame, 0.05).set_index("knob").loc["dem.time_step_fraction"]
    assert best.value == 0.3 and best.effect_inside_spread
    text = knobs.ranking_text(frame)
    row = text[(text.knob == "dem.time_step_fraction") & (text.tolerance == "5%")].iloc[0]
    assert row["against the DEM seed spread"].endswith("chance alone")
    table = knobs.table_text(frame)
    marked = table[table.knob == "dem.time_step_fraction"]["vs converged rung"]
    assert marked.str.endswith("(inside the seed spread)").all()


def test_a_rung_never_run_is_missing_not_failed(tmp_path):
    # a rung with no run.json has not failed: the report must not tell the user it did
    scene = load_scene("conical_hopper")
    with results_under(tmp_path):
        _write(scene, "standard", 0.101, 10.0)
        frame = knobs.knob_frame(["conical_hopper"], root=tmp_path)
    g = frame[frame.knob == "continuum.max_courant"].set_index("value")
    assert g.status.loc[0.15] == "missing" and g.status.loc[0.6] == "missing"
    assert g.status.loc[0.3] == "complete"
