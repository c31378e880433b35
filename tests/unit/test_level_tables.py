"""The engine tables of a level ([levels.X.continuum], [levels.X.dem]) and of the ladder
([ladder.continuum], [ladder.dem]): validated with field, value, allowed range and unit,
read by the continuum case writer, reachable with --set."""
import re

import pytest

from powderbench.continuum.case import CaseSpec, fv_solution, write_case
from powderbench.continuum.mesh import mesh_plan
from powderbench.continuum.runner import fill_floor_m, variants
from powderbench.scenes import SceneError, parse_scene, select_models
from powderbench.scenes.loading import load_scene
from powderbench.scenes.overrides import apply_overrides
from powderbench.scenes.schema import ContinuumLevel, DemLevel, Level
from powderbench.stress.matrix import CASES
from scene_problems import only_problem


@pytest.mark.parametrize("key,value,allowed,unit", [
    ("max_courant", 0, "allowed in (0, 0.6]", "unit 1"),
    ("max_courant", 0.75, "allowed in (0, 0.6]", "unit 1"),
    ("outer_correctors", 0, "allowed in [1, 50]", "unit 1"),
    ("outer_correctors", 51, "allowed in [1, 50]", "unit 1"),
    ("max_time_step_s", 0, "allowed > 0 s", "unit s"),
    ("pressure_tolerance", 1, "allowed in (0, 1)", "unit 1"),
    ("pressure_tolerance", -1e-8, "allowed in (0, 1)", "unit 1"),
    ("theta_gradient_dilute_alpha", 0.5, "allowed in (0, 0.5)", "unit 1"),
    ("cell_size_m", -1e-3, "allowed > 0 m", "unit m"),
])
def test_continuum_knobs_are_validated_with_field_value_range_and_unit(scene_data, key, value,
                                                                      allowed, unit):
    data = scene_data("conical_hopper")
    data["levels"]["smoke"]["continuum"][key] = value
    p = only_problem(data)
    assert p.field == f"levels.smoke.continuum.{key}" and p.value == value
    text = str(p)
    assert f"levels.smoke.continuum.{key} = {value!r}" in text
    assert allowed in text and unit in text


def test_outer_correctors_must_be_an_integer(scene_data):
    data = scene_data("conical_hopper")
    data["levels"]["smoke"]["continuum"]["outer_correctors"] = 2.5
    p = only_problem(data)
    assert p.field == "levels.smoke.continuum.outer_correctors"
    assert "integer" in str(p) and "[1, 50]" in str(p)


@pytest.mark.parametrize("key,value,allowed", [
    ("diameter_scale", 0.5, "allowed >= 1"),
    ("fill_fraction", 0, "allowed in (0, 1]"),
    ("fill_fraction", 1.5, "allowed in (0, 1]"),
    ("max_particles", 0, "allowed > 0"),
])
def test_dem_knobs_are_validated_with_field_value_range_and_unit(scene_data, key, value, allowed):
    data = scene_data("conical_hopper")
    data["levels"]["standard"]["dem"][key] = value
    p = only_problem(data)
    assert p.field == f"levels.standard.dem.{key}" and p.value == value
    assert allowed in str(p) and "unit 1" in str(p)


def test_a_level_without_its_continuum_table_is_refused_naming_it(scene_data):
    data = scene_data("conical_hopper")
    del data["levels"]["fine"]["continuum"]
    p = only_problem(data)
    assert p.field == "levels.fine.continuum"
    assert "missing" in str(p) and "cell_size_m" in str(p)


def test_a_continuum_table_without_cell_size_is_refused(scene_data):
    data = scene_data("conical_hopper")
    data["levels"]["fine"]["continuum"] = {"max_courant": 0.3}
    p = only_problem(data)
    assert p.field == "levels.fine.continuum.cell_size_m"
    assert "missing" in str(p) and "> 0 m" in str(p) and "unit m" in str(p)


def test_the_dem_table_is_optional_with_its_defaults(scene_data):
    data = scene_data("conical_hopper")
    del data["levels"]["fine"]["dem"]
    level = parse_scene(data).levels["fine"]
    assert level.dem == DemLevel()
    assert (level.dem.diameter_scale, level.dem.fill_fraction, level.dem.max_particles) == \
        (1.0, 1.0, 20000)


def test_continuum_defaults_are_the_former_constants():
    c = ContinuumLevel(cell_size_m=1e-3)
    assert (c.theta_gradient_dilute_alpha, c.max_courant, c.max_time_step_s,
            c.pressure_tolerance, c.outer_correctors) == (0.1, 0.3, 2e-4, 1e-8, 3)


@pytest.mark.parametrize("where,table,key", [
    ("levels.smoke", "dem", "fill_fraction"), ("levels.smoke", "dem", "max_particles"),
    ("ladder", "continuum", "cell_size_m"), ("ladder", "dem", "simulated_time_s")])
def test_a_key_of_the_flat_layout_names_its_table(scene_data, where, table, key):
    """The former layout wrote the tables' keys flat, prefixed <table>_ (the level's
    cell_size_m without one): the message says where the key lives now."""
    data = scene_data("conical_hopper")
    node = data
    for part in where.split("."):
        node = node[part]
    flat = f"{table}_{key}"
    node[flat] = node.get(table, {}).pop(key, 0.5)
    p = only_problem(data)
    assert p.field == f"{where}.{flat}" and "unknown key" in str(p)
    assert f"write it as {where}.{table}.{key}" in str(p)


def test_the_cell_size_at_the_top_of_a_level_names_the_continuum_table(scene_data):
    data = scene_data("conical_hopper")
    data["levels"]["smoke"]["cell_size_m"] = data["levels"]["smoke"]["continuum"]["cell_size_m"]
    p = only_problem(data)
    assert "write it as levels.smoke.continuum.cell_size_m" in str(p)


def test_ladder_tables_are_validated(scene_data):
    data = scene_data("conical_hopper")
    data["ladder"]["dem"]["simulated_time_s"] = 0
    p = only_problem(data)
    assert p.field == "ladder.dem.simulated_time_s" and "> 0 s" in str(p) and "unit s" in str(p)
    data = scene_data("conical_hopper")
    data["ladder"]["continuum"]["simulated_time_s"] = -1.0
    p = only_problem(data)
    assert p.field == "ladder.continuum.simulated_time_s" and "> 0 s" in str(p)


def test_set_reaches_the_engine_tables():
    scene, variant = apply_overrides(load_scene("hall_in625"), [
        "levels.smoke.continuum.max_courant=0.5", "levels.smoke.dem.fill_fraction=0.01"])
    assert scene.levels["smoke"].continuum.max_courant == 0.5
    assert scene.levels["smoke"].dem.fill_fraction == 0.01
    assert variant == "max_courant_0.5+fill_fraction_0.01"
    with pytest.raises(SceneError) as info:
        apply_overrides(load_scene("hall_in625"), ["levels.smoke.continuum.outer_correctors=0"])
    assert "levels.smoke.continuum.outer_correctors = 0" in str(info.value)
    assert "[1, 50]" in str(info.value)


def test_the_courant_stress_case_sets_its_own_level_by_overrides():
    (case,) = [c for c in CASES if c.id == "c_courant_at_limit"]
    assert case.knobs == {}
    assert f"levels.{case.level}.continuum.max_courant=0.6" in case.overrides
    assert f"levels.{case.level}.continuum.max_time_step_s=2e-3" in case.overrides
    scene, _ = apply_overrides(load_scene(case.scene), list(case.overrides))
    level = scene.levels[case.level].continuum
    assert (level.max_courant, level.max_time_step_s) == (0.6, 2e-3)


def _written(tmp_path, scene, level_name="smoke"):
    level = scene.levels[level_name]
    v = variants(scene)[0]
    spec = CaseSpec(name=v.name or scene.name, scene=v.scene, level=level,
                    selection=select_models(v.scene), mesh=mesh_plan(v.scene, level),
                    vibration_model=v.vibration_model, end_time_s=level.simulated_time_s,
                    hopper_floor_m=fill_floor_m(v.scene))
    write_case(tmp_path, spec)
    return ((tmp_path / "system/controlDict").read_text(),
            (tmp_path / "system/fvSolution").read_text())


def _entry(text, key):
    return [float(x) for x in re.findall(rf"^\s*{key}\s+([^;\s]+);", text, re.M)]


def test_case_writer_reads_the_continuum_knobs(tmp_path):
    scene, _ = apply_overrides(load_scene("conical_hopper"), [
        "levels.smoke.continuum.max_courant=0.55", "levels.smoke.continuum.max_time_step_s=5e-4",
        "levels.smoke.continuum.pressure_tolerance=1e-7",
        "levels.smoke.continuum.outer_correctors=5"])
    control, solution = _written(tmp_path, scene)
    assert _entry(control, "maxCo") == [0.55] and _entry(control, "maxDeltaT") == [5e-4]
    assert _entry(solution, "nOuterCorrectors") == [5]
    p_rgh = solution[solution.index("p_rgh"):solution.index('"U.*"')]
    assert _entry(p_rgh, "tolerance") == [1e-7, 1e-7]      # p_rgh and p_rghFinal
    # the other solvers keep theirs
    assert 1e-9 in _entry(solution, "tolerance") and 1e-5 in _entry(solution, "tolerance")


def test_case_writer_defaults(tmp_path):
    control, solution = _written(tmp_path, load_scene("conical_hopper"))
    assert _entry(control, "maxCo") == [0.3] and _entry(control, "maxDeltaT") == [2e-4]
    assert _entry(solution, "nOuterCorrectors") == [3]


def test_vibration_still_caps_the_step_below_the_level_cap(tmp_path):
    scene, _ = apply_overrides(load_scene("vibrated_bed"),
                               ["levels.smoke.continuum.max_time_step_s=1e-2"])
    control, _ = _written(tmp_path, scene)
    f = scene.operations.vibration[0].frequency_Hz
    assert _entry(control, "maxDeltaT") == [pytest.approx(1.0 / (48 * f))]


def test_fv_solution_is_built_per_level_not_shared():
    a = fv_solution(Level(simulated_time_s=1.0, continuum={"cell_size_m": 1e-3,
                                                            "pressure_tolerance": 1e-6}))
    b = fv_solution(Level(simulated_time_s=1.0, continuum={"cell_size_m": 1e-3}))
    assert a["solvers"]["p_rgh"]["tolerance"] == 1e-6
    assert b["solvers"]["p_rgh"]["tolerance"] == b["solvers"]["p_rghFinal"]["tolerance"] == 1e-8
    a["solvers"]["p_rgh"]["tolerance"] = 0.5
    assert fv_solution(Level(simulated_time_s=1.0, continuum={"cell_size_m": 1e-3}))[
        "solvers"]["p_rgh"]["tolerance"] == 1e-8
