"""The analytic engine (powderbench/analytic/): the Beverloo law written as a run through
the one engine interface (powderbench/engines.py), and 'not applicable' where the law has
no valid model. Runs go below tmp_path (results_under), never into the checkout's results/."""
from __future__ import annotations

import math

import pytest

from powderbench import engines
from powderbench.analytic import beverloo
from powderbench.cli import main
from powderbench.comparisons import collect, orchestrate, report
from powderbench.runs import archive
from powderbench.runs.record import results_under
from powderbench.scenes import load_scene

ANALYTIC = engines.get("analytic")


def test_every_registered_engine_answers_the_interface():
    for name in engines.NAMES:
        e = engines.get(name)
        assert e.name == name and e.role in (engines.MODEL, engines.REFERENCE)
        assert e.code_hash()
        assert issubclass(e.RefusedScene, Exception)
    assert engines.models() == ("continuum", "dem") and engines.references() == ("analytic",)


@pytest.mark.parametrize("scene_name", ["conical_hopper", "slot_hopper"])
def test_a_run_drains_at_the_beverloo_rate_and_empties_at_m0_over_it(tmp_path, scene_name):
    """Eq 39 on the run recovers the law's rate to 1e-9 (a straight line is fitted exactly)
    and Eq 40 the time m0 / W at which 1% is left, to the sampling step (level time / 200)."""
    scene = load_scene(scene_name)
    law = beverloo.law(scene)
    with results_under(tmp_path):
        record, = ANALYTIC.run(scene, "standard")
    assert record.status == "complete" and record.engine == "analytic"
    assert record.mass_balance_error == 0.0
    run = collect.read_run(tmp_path / scene_name / "analytic" / "standard", scene_name,
                           "analytic", "standard", None)
    row = collect.run_row(run)
    assert row["rate"] == pytest.approx(law.rate(), rel=1e-9)      # kg/s, or kg/s per m
    depth = getattr(scene.geometry, "depth_m", 1.0) if law.exponent == 1.5 else 1.0
    t_empty = 0.99 * scene.fill.mass_kg / (law.rate() * depth)
    step = scene.levels["standard"].simulated_time_s / 200
    if t_empty < scene.levels["standard"].simulated_time_s:
        assert row["time_to_empty_s"] == pytest.approx(t_empty, abs=step)
    assert row["role"] == engines.REFERENCE and math.isnan(row["size"])


@pytest.mark.parametrize("scene_name, fragment", [
    ("hall_in625", "air drag and cohesion"), ("hall_alsi10mg", "air drag and cohesion"),
    ("vibrated_bed", "discharge rate"), ("wavy_duct", "hopper's orifice or slot")])
def test_no_valid_model_is_not_applicable_never_refused_or_failed(scene_name, fragment, capsys):
    scene = load_scene(scene_name)
    assert fragment in ANALYTIC.not_applicable(scene)
    with pytest.raises(engines.NotApplicable, match=fragment):
        ANALYTIC.run(scene, "smoke")
    assert main(["run", scene_name, "--engine", "analytic"]) == 0   # nothing is written
    assert "NOT APPLICABLE" in capsys.readouterr().out
    assert not any(j.engine == "analytic" and j.scene == scene_name
                   for j in orchestrate.plan_jobs([scene_name])[0])


def test_report_names_not_applicable_apart_from_failures(tmp_path):
    results = tmp_path / "results"
    with results_under(results):
        ANALYTIC.run(load_scene("conical_hopper"), "smoke")
    with archive.archive_under(tmp_path / "benchmarks"):
        report.write_report("smoke", ["conical_hopper", "hall_in625"], root=results,
                            out=tmp_path / "reports")
    md = (tmp_path / "reports" / "report-smoke.md").read_text()
    not_complete = md.split("## Not complete")[1].split("## ")[0]
    unfit = md.split("## Not applicable")[1].split("## ")[0]
    assert "hall_in625 analytic" in unfit and "air drag" in unfit
    assert "analytic" not in not_complete                # the conical run is complete
    assert "| conical_hopper | – | analytic | complete |" in md


def test_the_options_an_engine_does_not_take_are_refused_before_any_run(capsys):
    assert main(["run", "conical_hopper", "--engine", "analytic", "--dt-fraction", "0.1"]) == 2
    assert "--dt-fraction applies to --engine dem only" in capsys.readouterr().err
