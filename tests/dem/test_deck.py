"""LIGGGHTS input decks (powderbench/dem/deck.py) and the `powderbench run` refusals,
before any compute."""
import pytest

from powderbench.cli import main
from powderbench.dem.deck import contact_model, fill_deck, main_deck
from powderbench.dem.layout import build_layout
from powderbench.dem.plan import plan_run
from powderbench.dem.runner import variants
from powderbench.runs import RunRecord, run_dir
from powderbench.runs.record import results_under
from powderbench.scenes import load_scene
from powderbench.scenes.overrides import apply_overrides


def decks(name, level="smoke", scene=None):
    plan = plan_run(scene or load_scene(name), level)
    layout = build_layout(plan)
    return plan, fill_deck(plan, layout), main_deck(plan, layout, "bed_height" in plan.scene.measure)


def test_contact_model_and_materials():
    plan, fill, main = decks("conical_hopper")
    assert "pair_style gran model hertz tangential history rolling_friction epsd2" in fill
    assert "cohesion" not in fill
    assert f"coefficientFriction peratomtypepair 3 {plan.friction:.10g}" in fill
    assert "mesh_plug all mesh/surface file meshes/plug.stl type 3" in fill  # never cohesive
    assert f"youngsModulus peratomtype {plan.youngs_Pa:.10g}" in main
    assert f"timestep {plan.dt_s:.10g}" in fill and f"timestep {plan.dt_s:.10g}" in main
    plan, fill, _ = decks("hall_alsi10mg")
    assert "cohesion sjkr" in contact_model(plan) and "cohesionEnergyDensity" in fill


def test_plug_and_lid_only_during_the_fill_and_a_cut_keeps_its_cap():
    _, fill, main = decks("conical_hopper", "standard")  # the full funnel, not cut
    assert "mesh_plug" in fill and "mesh_lid" in fill
    assert "mesh_plug" not in main and "mesh_lid" not in main
    assert "massflow/mesh mesh mesh_outlet vec_side 0 -1 0 count once" in main
    assert "read_restart ${restartfile}" in main and "create_box" not in main
    plan, fill, main = decks("hall_in625")  # 0.1 g in the Hall funnel: cut above the fill
    layout = build_layout(plan)
    assert any(r["name"] == "smaller domain" for r in layout.reductions)
    assert "mesh_plug" not in main and "mesh_lid all mesh/surface file meshes/lid.stl type 3" in main


def test_vibrating_wall_wiggles_at_the_scenes_amplitude_and_period():
    name, scene = variants(load_scene("vibrated_bed"))[2]
    plan, fill, main = decks("vibrated_bed", scene=scene)
    v = scene.operations.vibration[0]
    assert f"wiggle amplitude 0 {v.amplitude_m:.10g} 0 period {1 / v.frequency_Hz:.10g}" in main
    assert "wiggle" not in fill
    assert "boundary f f p" in fill  # the periodic slab
    assert "dump bed all custom" in main


def test_precession_and_centrifugal_only_in_the_main_phase():
    _, fill, main = decks("wavy_duct")
    assert "vector v_gx v_gy v_gz" in main and "addforce v_fcx v_fcy v_fcz" in main
    assert "v_gx" not in fill and "gravity 9.81 vector 0 -1 0" in fill


def test_set_override_is_validated_with_field_range_and_unit():
    scene = load_scene("vibrated_bed")
    sc, name = apply_overrides(scene, ["operations.vibration.0.frequency_Hz=30"])
    assert name == "frequency_Hz_30" and sc.sweep is None
    assert sc.operations.vibration[0].frequency_Hz == 30.0
    from powderbench.scenes import SceneError
    with pytest.raises(SceneError) as err:
        apply_overrides(scene, ["operations.vibration.0.frequency_Hz=-3"])
    assert "operations.vibration.0.frequency_Hz = -3" in str(err.value) and "Hz" in str(err.value)
    with pytest.raises(SceneError, match="no such scene field"):
        apply_overrides(scene, ["operations.vibration.0.frequncy_Hz=3"])


def test_cli_refuses_a_time_step_above_03_before_any_compute(capsys, tmp_path):
    with results_under(tmp_path):
        code = main(["run", "conical_hopper", "--engine", "dem", "--level", "smoke",
                     "--dt-fraction", "0.45", "--set", "operations.run_time_s=3.0"])
        where = run_dir("conical_hopper", "dem", "smoke", "run_time_s_3_dt_fraction_0.45")  # options name a folder of their own
    text = capsys.readouterr().err
    assert code == 1 and "REFUSED conical_hopper" in text
    assert "of the Rayleigh time" in text and "<= 0.3" in text
    assert tmp_path in where.parents
    rec = RunRecord.read(where)
    assert rec.status == "refused" and "Rayleigh" in rec.message
    assert not (where / "in.fill").exists()


def test_cli_refuses_an_over_budget_level(capsys, tmp_path):
    from powderbench.scenes.loading import SCENE_DIR
    text = (SCENE_DIR / "hall_in625.toml").read_text().replace(
        'name = "hall_in625"', 'name = "hall_in625_budget_test"')
    path = tmp_path / "hall_budget.toml"
    lines = text.split("[levels.smoke]")
    # the first one after [levels.smoke] is its [levels.smoke.dem] fill_fraction
    smoke = lines[1].replace("\nfill_fraction = 0.002\n", "\nfill_fraction = 0.05\n", 1)
    assert smoke != lines[1]
    path.write_text(lines[0] + "[levels.smoke]" + smoke)
    with results_under(tmp_path / "results"):
        code = main(["run", str(path), "--engine", "dem", "--level", "smoke"])
    out = capsys.readouterr().err
    assert code == 1 and "exceeds the level's budget" in out and "levels.smoke.dem.fill_fraction <= " in out
    assert (tmp_path / "results" / "hall_in625_budget_test").is_dir()


def test_continuum_engine_is_pluggable(monkeypatch, capsys):
    import powderbench.engines as engines
    monkeypatch.setitem(engines.ENGINES, "continuum", "powderbench.continuum_not_there.runner")
    assert main(["run", "conical_hopper", "--engine", "continuum"]) == 2
    assert "not implemented yet" in capsys.readouterr().err
