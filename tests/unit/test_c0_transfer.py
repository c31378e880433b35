"""The C0 transfer between meshes (powderbench/tradeoff/c0_transfer.py) from SYNTHETIC
trials: the C0 matching a reference rate is interpolated in log C0 between the bracketing
trials (exact for a rate linear in log C0, 1e-12); no bracket gives no C0; the command
refuses a rung the scene's ladder lacks before any run, naming the range."""
from __future__ import annotations

import math

import pytest

from powderbench import cli
from powderbench.tradeoff import c0_transfer


def rate(c0: float) -> float:
    return 0.010 - 0.002 * math.log(c0)     # falls as cohesion grows


def test_matching_c0_is_exact_for_a_rate_linear_in_log_c0():
    points = [(c, rate(c)) for c in (0.5, 2.0, 7.5, 30.0)]
    assert c0_transfer.matching_c0(points, rate(4.0)) == pytest.approx(4.0, rel=1e-12)
    assert c0_transfer.matching_c0(points, rate(7.5)) == pytest.approx(7.5, rel=1e-12)


def test_no_bracket_gives_no_c0():
    points = [(c, rate(c)) for c in (2.0, 7.5)]
    assert math.isnan(c0_transfer.matching_c0(points, rate(50.0)))
    assert math.isnan(c0_transfer.matching_c0([], rate(1.0)))


def test_calibrate_refuses_a_rung_the_ladder_lacks(capsys):
    args = cli.build_parser().parse_args(["calibrate-c0", "hall_alsi10mg", "--rung", "3",
                                          "--match-rung", "2"])
    assert args.func(args) == 2
    out = capsys.readouterr().err
    assert "--rung 3" in out and "rungs 0-2" in out


def test_trial_scene_is_the_one_calibrate_runs():
    scene = c0_transfer.load_scene("hall_alsi10mg")
    trial = c0_transfer.with_c0(scene, 3.0)
    assert trial.powder.cohesion.c0 == 3.0 and trial.powder.cohesion.mode == "on"
    assert c0_transfer.trial_name(3.0) == "c0_3"


def test_trials_with_rounded_names_are_found_by_their_exact_c0(tmp_path, monkeypatch):
    """calibrate-c0 names its trial folders with 4 significant figures (c0_2.739 for
    sqrt(0.5 * 15)); the exact value, which the scene hash needs, is rebuilt from the
    bounds. A folder whose run is of another scene (a wrong hash) is not used."""
    import numpy as np
    import pandas as pd
    from powderbench.runs import RunRecord, archive, write_timeseries
    from powderbench.scenes import scene_hash
    from powderbench.tradeoff.rungs import rungs
    monkeypatch.setattr(archive, "current_code_hash", lambda engine: "synthetic")
    scene = c0_transfer.load_scene("hall_alsi10mg")
    rung = rungs(scene, "continuum")[0]
    t = np.linspace(0.0, 0.5, 200)
    c_mid = math.sqrt(0.5 * 15.0)
    for c0, hash_of in ((0.5, 0.5), (15.0, 15.0), (c_mid, c_mid), (math.sqrt(15.0 * c_mid), 99.0)):
        d = tmp_path / scene.name / "continuum" / rung.level_name / c0_transfer.trial_name(c0)
        m = 0.03 - rate(c0) * t
        write_timeseries(d, pd.DataFrame({"t_s": t, "mass_in_domain_kg": m, "mass_out_kg": 0.03 - m}))
        RunRecord(scene=scene.name, scene_hash=scene_hash(c0_transfer.with_c0(rung.scene, hash_of)),
                  engine="continuum", engine_version="synthetic", level=rung.level_name,
                  code_hash="synthetic", status="complete", steps=len(t), simulated_s=0.5,
                  target_simulated_s=0.5, cpu_s=1.0, wall_s=1.0).write(d)
    found = c0_transfer.trials(scene, 0, root=tmp_path)
    assert [c for c, _ in found] == pytest.approx([0.5, c_mid, 15.0], rel=1e-15)
    assert [w for _, w in found] == pytest.approx([rate(0.5), rate(c_mid), rate(15.0)], rel=1e-9)
