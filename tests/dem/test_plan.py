"""Particle counts, reductions, budget and time-step refusals (powderbench/dem/plan.py)."""
import math

import pytest

from powderbench.dem.physics import DemOptions, DemRefusal
from powderbench.dem.plan import plan_run
from powderbench.scenes import load_scene, parse_scene, shipped_scenes


def test_real_count_of_the_hall_funnel():
    # 50 g of 34.4 um Inconel (8501.2 kg/m3): the "about 3e8 particles"
    scene = load_scene("hall_in625")
    plan = plan_run(scene, "standard")
    m_p = 8501.2 * math.pi / 6 * 34.4e-6 ** 3
    assert plan.real_particles == pytest.approx(scene.fill.mass_kg / m_p, rel=1e-12)
    assert 2.5e8 < plan.real_particles < 3.1e8


@pytest.mark.parametrize("name", [p.stem for p in shipped_scenes()])
@pytest.mark.parametrize("level", ["smoke", "standard"])
def test_every_reduction_is_stated_and_multiplies_out(name, level):
    plan = plan_run(load_scene(name), level)
    product = math.prod(r.factor for r in plan.reductions)
    assert plan.requested_particles == pytest.approx(plan.real_particles * product, abs=0.5)
    assert plan.requested_particles <= plan.budget
    for r in plan.reductions:
        assert r.detail and r.name
    if plan.diameter_scale > 1:
        assert any(r.name == "larger particles" and r.factor == pytest.approx(plan.diameter_scale ** -3)
                   for r in plan.reductions)
    s = plan.summary()
    assert s["atmosphere"].startswith("none: dry DEM")
    assert s["time_step_fraction_of_rayleigh"] <= 0.3


def test_plane_scenes_are_periodic_slabs_and_the_box_is_narrowed():
    slot = plan_run(load_scene("slot_hopper"), "standard")
    assert any(r.name == "thin periodic slab" for r in slot.reductions)
    assert slot.slab_depth_m <= 5 * slot.diameter_m + 1e-12
    box = plan_run(load_scene("vibrated_bed"), "smoke")
    f = load_scene("vibrated_bed").levels["smoke"].dem.fill_fraction
    assert box.box_width_m == pytest.approx(0.4 * f)
    assert any(r.name == "smaller domain" for r in box.reductions)


def _with_level(name, level, **dem):
    scene = load_scene(name)
    data = scene.model_dump(mode="json")
    data["levels"][level]["dem"].update(dem)
    return parse_scene(data)


def test_budget_refusal_names_count_budget_and_a_reduction_that_fits():
    scene = _with_level("hall_in625", "standard", fill_fraction=0.2)
    with pytest.raises(DemRefusal) as err:
        plan_run(scene, "standard")
    msg = str(err.value)
    assert "levels.standard.dem.max_particles = 20000" in msg
    assert "count 160,898 exceeds" in msg and "budget of 20,000 particles" in msg
    assert "levels.standard.dem.fill_fraction <= " in msg
    assert "levels.standard.dem.diameter_scale >= " in msg
    # the reduction it proposes does fit
    fit = float(msg.split("dem.fill_fraction <= ")[1].split()[0])
    assert plan_run(_with_level("hall_in625", "standard", fill_fraction=fit), "standard")
    s_fit = float(msg.split("dem.diameter_scale >= ")[1].split()[0])
    plan = plan_run(_with_level("hall_in625", "standard", fill_fraction=0.2,
                                diameter_scale=s_fit), "standard")
    assert plan.requested_particles <= 20000


def test_time_step_refusal_gives_both_numbers():
    scene = load_scene("conical_hopper")
    with pytest.raises(DemRefusal) as err:
        plan_run(scene, "smoke", DemOptions(time_step_fraction=0.4))
    msg = str(err.value)
    plan = plan_run(scene, "smoke")
    tr = plan.time_step.rayleigh_s
    assert f"{0.4 * tr:.4g} s" in msg and f"{tr:.4g} s" in msg and "<= 0.3" in msg


def test_unknown_level_is_refused():
    with pytest.raises(DemRefusal, match="level = 'huge'"):
        plan_run(load_scene("conical_hopper"), "huge")


def test_sweep_variants_share_modulus_and_time_step_scale():
    from powderbench.dem.runner import variants
    plans = [plan_run(sc, "standard") for _, sc in variants(load_scene("vibrated_bed"))]
    assert len({p.youngs_Pa for p in plans}) == 1
    assert len({p.time_step.rayleigh_s for p in plans}) == 1
    for p in plans:
        v = p.vibrations[0]
        assert p.time_step.steps_per_period * p.dt_s == pytest.approx(1 / v.frequency_Hz)
        assert v.direction == pytest.approx((0.0, 1.0, 0.0))


def test_cohesion_only_where_the_model_selection_says():
    assert plan_run(load_scene("hall_alsi10mg"), "smoke").cohesion_J_m3 > 0
    assert plan_run(load_scene("hall_in625"), "smoke").cohesion_J_m3 is None
    assert plan_run(load_scene("conical_hopper"), "smoke").cohesion_J_m3 is None
