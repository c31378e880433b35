"""DEM guards of the stability matrix: vibration periods under 20 steps are
refined, zero gravity is refused, a duct under 3 diameters warns of jamming, an
overlapping insertion is measurable, and a silent LIGGGHTS process is stopped."""

import pandas as pd
import pytest

from powderbench.dem import physics, runner
from powderbench.dem.deck import fill_deck
from powderbench.dem.layout import build_layout
from powderbench.dem.outputs import max_overlap_diameters
from powderbench.dem.physics import DemOptions, DemRefusal
from powderbench.dem.plan import plan_run
from powderbench.runs import supervise
from powderbench.scenes import load_scene
from powderbench.scenes.overrides import apply_overrides


def test_a_period_under_20_steps_is_refined_with_a_message():
    tr = 5e-5
    dt = 0.2 * tr
    ts = physics.choose_time_step(tr, DemOptions(), vibration_period_s=16 * dt)
    assert ts.steps_per_period == 32 and ts.dt_s == pytest.approx(16 * dt / 32)
    assert "16 time steps" in ts.refined and "under 20" in ts.refined and "/ 32" in ts.refined
    ts = physics.choose_time_step(tr, DemOptions(), vibration_period_s=19.9 * dt)
    assert ts.steps_per_period == 32 and ts.refined
    ts = physics.choose_time_step(tr, DemOptions(), vibration_period_s=20 * dt)
    assert ts.steps_per_period == 32 and not ts.refined   # 20 steps round up to 32 anyway
    ts = physics.choose_time_step(tr, DemOptions(), vibration_period_s=100 * dt)
    assert ts.steps_per_period >= 100 and not ts.refined


def test_kilohertz_micron_vibration_is_refined_in_the_plan():
    # the plan of a vibrated scene: the vibrated bed at 10 kHz, 1 um
    bed = load_scene("vibrated_bed")
    data = bed.model_dump(mode="json")
    data["sweep"] = None
    data.pop("ladder", None)
    data["operations"]["vibration"][0].update(frequency_Hz=10000.0, amplitude_m=1e-6)
    from powderbench.scenes import parse_scene
    plan = plan_run(parse_scene(data, "test"), "smoke")
    assert plan.time_step.steps_per_period >= 20
    assert any("under 20: the time step is refined" in w for w in plan.warnings)


def test_zero_gravity_is_refused_naming_field_range_and_unit():
    scene, _ = apply_overrides(load_scene("conical_hopper"), ["operations.gravity_m_s2=[0.0, 0.0, 0.0]"])
    with pytest.raises(DemRefusal) as err:
        plan_run(scene, "smoke")
    msg = str(err.value)
    assert "operations.gravity_m_s2" in msg and "(0.0, 0.0, 0.0)" in msg
    assert "|g| > 0" in msg and "m/s2" in msg


def test_a_duct_under_3_diameters_warns_of_jamming_and_is_not_refused():
    scene, _ = apply_overrides(load_scene("wavy_duct"), ["levels.smoke.dem.diameter_scale=10"])
    plan = plan_run(scene, "smoke")
    assert any("jamming is expected" in w and "geometry.duct_gap_m" in w for w in plan.warnings)
    normal, _ = apply_overrides(load_scene("wavy_duct"), [])
    assert not any("jamming" in w for w in plan_run(normal, "smoke").warnings)


def test_max_overlap_in_diameters():
    d = 1e-3
    t = pd.DataFrame({"x": [0.0, 0.9 * d, 5 * d], "y": [0.0] * 3, "z": [0.0] * 3,
                      "radius": [d / 2] * 3})
    assert max_overlap_diameters(t) == pytest.approx(0.1)
    t.loc[1, "x"] = 1.2 * d
    assert max_overlap_diameters(t) == 0.0
    assert max_overlap_diameters(t.iloc[:1]) == 0.0


def test_insertion_overlap_check_reaches_the_deck_and_warns():
    scene = load_scene("conical_hopper")
    plan = plan_run(scene, "smoke")
    assert "overlapcheck yes" in fill_deck(plan, build_layout(plan))
    plan = plan_run(scene, "smoke", DemOptions(insertion_overlap_check=False))
    assert "overlapcheck no" in fill_deck(plan, build_layout(plan))
    assert any("inserted overlapping" in w for w in plan.warnings)


def test_the_watchdog_stops_a_silent_process(tmp_path, monkeypatch):
    monkeypatch.setattr(supervise, "WATCHDOG_S", 1.5)
    monkeypatch.setattr(runner, "liggghts_command", lambda np: ["bash", "-c", "echo started; sleep 60"])
    run = runner._Run(load_scene("conical_hopper"), "smoke", 1, None, DemOptions(), False, None)
    run.dir = tmp_path
    rc, text = run.liggghts("in.fill", "fill", {}, lambda screen: None)
    assert rc != 0
    from powderbench.dem.outputs import error_lines
    errors = error_lines(text)
    assert errors and "watchdog" in errors[0] and "started" in errors[0]


def _refusal_before_compute(tmp_path, scene_name: str, *sets: str) -> str:
    """The DEM engine's refusal of a scene with these --set overrides, checked to have
    written nothing (no run folder, no solver started)."""
    from powderbench import engines
    from powderbench.runs.record import results_under
    scene, _ = apply_overrides(load_scene(scene_name), list(sets))
    dem = engines.get("dem")
    out = tmp_path / scene_name
    with results_under(out), pytest.raises(dem.RefusedScene) as err:
        dem.run(scene, "smoke")
    assert not out.exists() or not any(out.iterdir())
    return str(err.value)


def test_a_contact_softer_than_liggghts_accepts_is_refused_before_compute(tmp_path):
    # the Hall funnel's smallest orifice validation accepts (0.121 mm): v_c = sqrt(g D)
    # = 0.049 m/s softens E to 1.8e6 Pa, under LIGGGHTS' 5e6 Pa in SI units; E grows with D,
    # so the opening that reaches the floor is 0.121 mm x 5e6 / 1.83e6 = 0.33 mm
    msg = _refusal_before_compute(tmp_path, "hall_in625", "geometry.orifice_radius_m=0.000121")
    assert "geometry.orifice_radius_m = 0.000121 m" in msg and "5e+06 Pa" in msg
    assert "allowed for this powder: geometry.orifice_radius_m >= 0.00033" in msg
    ok, _ = apply_overrides(load_scene("hall_in625"), ["geometry.orifice_radius_m=0.00034"])
    assert plan_run(ok, "smoke").youngs_Pa >= 5e6


def test_a_slab_thinner_than_the_neighbour_cutoff_is_refused_before_compute(tmp_path):
    # 17.9 mm beads pass the slot hopper's 18 mm slot, but not into its 15 mm periodic slab:
    # insert/pack placed none and LIGGGHTS divided by the zero atom count
    msg = _refusal_before_compute(tmp_path, "slot_hopper", "powder.mean_diameter_m=0.0179")
    assert "powder.mean_diameter_m = 0.0179 m" in msg and "0.015 m deep" in msg
    assert "allowed: a DEM diameter <= 0.012 m" in msg
    # the vibrated bed's 1.75 mm beads in a 2.1 mm slab (1.2 d) failed in LIGGGHTS: refused
    assert "neighbour cutoff" in _refusal_before_compute(tmp_path, "vibrated_bed", "geometry.depth_m=0.0021")


def test_a_wall_too_fast_for_liggghts_stiffness_ceiling_is_refused(tmp_path):
    # 400 Hz at 1.25 mm: A omega = 3.14 m/s stiffens E to 2.6e9 Pa, over LIGGGHTS' 1e9 Pa;
    # E grows with v_c^2, so the fastest wall it accepts is 3.14 x sqrt(1e9 / 2.6e9) = 1.95 m/s
    msg = _refusal_before_compute(tmp_path, "vibrated_bed", "operations.vibration.0.frequency_Hz=400")
    assert "1e+09 Pa" in msg and "A (2 pi f) <= 1.95 m/s" in msg
