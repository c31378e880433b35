"""The optional [ladder] table of a scene (issue 8): shipped ladders are valid, bad ones are
refused naming field, value, allowed range and unit, and a rung is an ordinary level of a
one-level scene whose hash does not depend on the other rungs."""
import pytest

from powderbench.scenes import SceneError, parse_scene, scene_hash
from powderbench.scenes.loading import load_scene
from powderbench.tradeoff.rungs import representative_h, rungs

LADDERED = ("conical_hopper", "slot_hopper", "hall_in625", "vibrated_bed")


def problems_of(data):
    with pytest.raises(SceneError) as info:
        parse_scene(data)
    return info.value.problems


@pytest.mark.parametrize("name", LADDERED)
def test_shipped_ladders_are_valid_with_three_rungs_each(name):
    scene = load_scene(name)
    for engine in ("continuum", "dem"):
        rs = rungs(scene, engine)
        assert len(rs) >= 3
        assert [r.level_name for r in rs] == [f"ladder{i}" for i in range(len(rs))]
        hs = [r.h for r in rs]
        assert hs == sorted(hs, reverse=True)          # coarse to fine
        ratios = [a / b for a, b in zip(hs, hs[1:])]
        assert min(ratios) >= 1.5 * (1 - 1e-4)


def test_scene_without_ladder_has_no_rungs_and_hash_ignores_ladder(scene_data):
    data = scene_data("conical_hopper")
    with_ladder = parse_scene(data)
    data.pop("ladder")
    without = parse_scene(data)
    assert rungs(without, "continuum") == [] and rungs(without, "dem") == []
    # adding a ladder keeps every existing result of the scene valid
    assert scene_hash(with_ladder) == scene_hash(without)


def test_rung_scene_holds_one_level_built_from_standard():
    scene = load_scene("conical_hopper")
    r = rungs(scene, "continuum")[1]
    assert set(r.scene.levels) == {"ladder1"} and r.scene.ladder is None
    lv = r.scene.levels["ladder1"]
    assert lv.continuum.cell_size_m == scene.ladder.continuum.cell_size_m[1]
    assert lv.simulated_time_s == scene.ladder.continuum.simulated_time_s
    assert lv.dem == scene.levels["standard"].dem
    assert lv.continuum.max_courant == scene.levels["standard"].continuum.max_courant
    # a rung's hash depends on its own level only: editing another rung keeps it
    data = scene.model_dump(mode="json")
    data["ladder"]["continuum"]["cell_size_m"][2] = 1.3334e-3
    other = parse_scene(data)
    assert scene_hash(rungs(other, "continuum")[1].scene) == scene_hash(r.scene)


def test_vibrated_bed_ladder_runs_one_frequency_and_one_model():
    scene = load_scene("vibrated_bed")
    for engine in ("continuum", "dem"):
        for r in rungs(scene, engine):
            assert r.scene.sweep is None
            assert r.scene.operations.vibration[0].frequency_Hz == scene.ladder.sweep_value
            assert r.scene.operations.vibration[0].models == ("wall_heat_flux",)


def test_ratio_below_minimum_is_refused(scene_data):
    data = scene_data("slot_hopper")
    data["ladder"]["continuum"]["cell_size_m"] = [4e-3, 3e-3, 2.25e-3]
    (p,) = problems_of(data)
    assert p.field == "ladder.continuum.cell_size_m" and p.value == [4e-3, 3e-3, 2.25e-3]
    text = str(p)
    assert "1.33333" in text and ">= 1.5" in text and "unit 1 (ratio of m)" in text


def test_non_constant_ratio_is_refused(scene_data):
    data = scene_data("slot_hopper")
    data["ladder"]["continuum"]["cell_size_m"] = [6e-3, 4e-3, 2e-3]
    (p,) = problems_of(data)
    assert "not constant" in str(p) and "1.5, 2" in str(p)


def test_two_rungs_and_wrong_order_are_refused(scene_data):
    data = scene_data("slot_hopper")
    data["ladder"]["continuum"]["cell_size_m"] = [4e-3, 2e-3]
    assert "at least 3 rungs" in str(problems_of(data)[0])
    data["ladder"]["continuum"]["cell_size_m"] = [2e-3, 4e-3, 8e-3]
    assert "decreasing (coarse to fine)" in str(problems_of(data)[0])


def test_dem_ladder_bounds_and_single_knob(scene_data):
    data = scene_data("conical_hopper")
    data["ladder"]["dem"]["fill_fraction"] = [0.5, 1.0, 2.0]
    (p,) = problems_of(data)
    assert p.field == "ladder.dem.fill_fraction" and "(0, 1]" in str(p) and "unit 1" in str(p)
    data = scene_data("hall_in625")
    data["ladder"]["dem"]["fill_fraction"] = [0.001, 0.002, 0.004]
    (p,) = problems_of(data)
    assert "varies one knob" in str(p)
    data = scene_data("hall_in625")
    data["ladder"]["dem"]["diameter_scale"] = [100.0, 50.0, 25.0]
    (p,) = problems_of(data)
    assert "would not pass the opening" in str(p)


def test_sweep_scene_needs_sweep_value_and_known_model(scene_data):
    data = scene_data("vibrated_bed")
    del data["ladder"]["sweep_value"]
    (p,) = problems_of(data)
    assert p.field == "ladder.sweep_value" and "37.1" in str(p)
    data = scene_data("conical_hopper")
    data["ladder"]["vibration_model"] = "wall_heat_flux"
    (p,) = problems_of(data)
    assert p.field == "ladder.vibration_model"


def test_unknown_ladder_key_is_refused(scene_data):
    data = scene_data("slot_hopper")
    data["ladder"]["continuum_cell_sizes_m"] = [1.0]
    assert any(p.field.startswith("ladder.continuum_cell_sizes_m") for p in problems_of(data))


def test_representative_h_from_cell_counts():
    hs = representative_h([(4e-3, 100), (2e-3, 400), (1e-3, 1600)])
    assert hs == pytest.approx([4e-3, 2e-3, 1e-3])
    assert representative_h([(4e-3, None), (2e-3, 400)]) == [4e-3, 2e-3]
