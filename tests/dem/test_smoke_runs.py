"""Every shipped scene at smoke in a real LIGGGHTS run (about 2-3 minutes on one core).

Asserted for every run: timeseries.csv with the standard columns, run.json complete, the
exact particle balance (in the domain + out = inserted, at every output time), the count
read back from LIGGGHTS, under a minute of CPU per scene, and a sane band:
- hoppers and funnels: the settled fill's solids fraction in [0.3, 0.66] ([0.05, 0.66]
  for the cohesive powder); no particle reaches the outlet plane before free fall from the
  orifice could bring it there; non-cohesive powder leaves the orifice at a rate (10-50% of
  the fill through it) within a factor 4 of Beverloo (a sanity band; the 20% check runs at
  standard, `powderbench dem-check`); the cohesive AlSi10Mg (Bo = F_ip/(m g) ~ 1000 kept
  by the scaling, orifice 8.5 DEM diameters) may arch at once, and never flows faster than
  4 x Beverloo;
- the wavy duct: nothing has left the duct within the smoke time, shorter than the free
  fall through it;
- the vibrated bed: the settled bed height within 30% of the scene's 20 mm fill (smoke
  slices are 10 mm thick), and under vibration between 0.8 and 3 times the settled height.
"""
import math

import numpy as np
import pandas as pd
import pytest

from powderbench.dem.checks import beverloo_rate_kg_s
from powderbench.dem.runner import RunInterrupted, run_one, run_scene
from powderbench.geometry.outline import wavy_duct_heights_m
from powderbench.runs import TIMESERIES_COLUMNS, RunRecord, read_timeseries, run_dir
from powderbench.scenes import load_scene, shipped_scenes

from at_once import at_once, dem_scene

pytestmark = [pytest.mark.solver, pytest.mark.slow]

SCENES = [p.stem for p in shipped_scenes()]
CPU_LIMIT_S = 60.0


@pytest.fixture(scope="module")
def smoke():
    """Every scene's smoke runs, two scenes at a time, each in a process of its own; a
    complete, current result is reused (tests/cluster has made the slot hopper's, and a
    second `make test` makes none), as `powderbench run` and tests/compare reuse it."""
    records = at_once([(dem_scene, (name, "smoke"), {"progress": False}) for name in SCENES])
    return dict(zip(SCENES, records))


def _runs(smoke, name):
    for rec in smoke[name]:
        d = run_dir(name, "dem", "smoke", rec.variant)
        yield rec, d, read_timeseries(d)


@pytest.mark.parametrize("name", SCENES)
def test_outputs_status_balance_and_cost(smoke, name):
    records = smoke[name]
    assert records
    for rec, d, ts in _runs(smoke, name):
        assert rec.status == "complete", rec.message
        assert list(ts.columns[:4]) == list(TIMESERIES_COLUMNS)
        assert ts["t_s"].iloc[0] == 0.0 and ts["t_s"].iloc[-1] >= 0.999 * rec.target_simulated_s \
            or rec.extra["emptied"]
        inserted = rec.extra["particles"]["inserted"]
        assert inserted == rec.particles > 0
        assert (ts["n_in_domain_count"] + ts["n_out_count"] == inserted).all()
        m = rec.extra["dem"]["particle_mass_kg"]
        assert np.allclose(ts["mass_in_domain_kg"] + ts["mass_out_kg"], inserted * m, rtol=1e-12)
        assert rec.mass_balance_error == pytest.approx(0.0, abs=1e-12)
        assert rec.extra["particles"]["real"] > 0 and rec.extra["dem"]["reductions"] is not None
        assert rec.extra["full_size_projection"]["cpu_s"] > 0
        assert 0 < rec.peak_memory_MiB < 2048
        assert rec.engine_version.startswith("LIGGGHTS-PUBLIC 3.8")
        assert any(m["name"] == "atmosphere" and not m["active"] for m in rec.models)
        liggghts_fraction = rec.extra["fill"]["liggghts_rayleigh_fraction"]
        assert liggghts_fraction == pytest.approx(rec.extra["dem"]["time_step_fraction_of_rayleigh"],
                                                  rel=1e-6)
    assert sum(r.cpu_s for r in records) < CPU_LIMIT_S


@pytest.mark.parametrize("name", ["conical_hopper", "slot_hopper", "hall_in625", "hall_alsi10mg"])
def test_hoppers_discharge_sanely(smoke, name):
    scene = load_scene(name)
    cohesive = name == "hall_alsi10mg"
    for rec, d, ts in _runs(smoke, name):
        assert (rec.extra["dem"]["cohesion_energy_density_J_m3"] is not None) == cohesive
        fill = rec.extra["settled_fill"]
        assert (0.05 if cohesive else 0.3) <= fill["solids_fraction"] <= 0.66
        n0 = ts["n_in_domain_count"].iloc[0]
        passed = ts["n_passed_orifice_count"].to_numpy()
        t = ts["t_s"].to_numpy()
        m = rec.extra["dem"]["particle_mass_kg"]
        w, _, _ = beverloo_rate_kg_s(scene.geometry, fill["bulk_density_kg_m3"],
                                     rec.extra["dem"]["diameter_m"], 9.81,
                                     rec.extra["dem"]["slab_depth_m"])
        if cohesive:
            assert passed[-1] * m / t[-1] < 4.0 * w
        else:
            assert passed[-1] > 0.1 * n0
            sel = (passed >= 0.1 * n0) & (passed <= 0.5 * n0)
            assert sel.sum() >= 3
            rate = np.polyfit(t[sel], passed[sel] * m, 1)[0]
            assert 0.25 < rate / w < 4.0
        # nothing reaches y = 0 before free fall from the orifice's lower end allows
        h = scene.geometry.outlet_height_m()
        early = t < math.sqrt(2 * h / 9.81) * 0.95
        assert (ts["n_out_count"][early] == 0).all()


def test_wavy_duct_smoke_keeps_its_powder_upstream(smoke):
    g = load_scene("wavy_duct").geometry
    y_out, y_duct, _, _ = wavy_duct_heights_m(g)
    for rec, d, ts in _runs(smoke, "wavy_duct"):
        t_fall = math.sqrt(2 * (y_duct - y_out) / 9.81)
        assert ts["t_s"].iloc[-1] < t_fall
        assert (ts["n_passed_orifice_count"] == 0).all() and (ts["n_out_count"] == 0).all()


def test_vibrated_bed_smoke_stays_in_band(smoke):
    fill_height = load_scene("vibrated_bed").fill.height_m
    for rec, d, ts in _runs(smoke, "vibrated_bed"):
        h = ts["bed_height_m"].to_numpy()
        assert np.isfinite(h).all()
        assert abs(h[0] - fill_height) <= 0.3 * fill_height
        assert (h >= 0.8 * h[0]).all() and (h <= 3.0 * h[0]).all()
        assert (ts["mass_out_kg"] == 0).all()


def test_interrupted_run_resumes_from_a_restart_to_the_same_result(smoke):
    scene = load_scene("conical_hopper")
    with pytest.raises(RunInterrupted):
        run_one(scene, "smoke", variant="resume_test", fresh=True, progress=False,
                stop_after_chunks=2)
    d = run_dir("conical_hopper", "dem", "smoke", "resume_test")
    rec = RunRecord.read(d)
    assert rec.status == "interrupted" and "resumes" in rec.message
    assert list((d / "restart").glob("main.*.restart"))
    rec = run_one(scene, "smoke", variant="resume_test", progress=False)
    assert rec.status == "complete" and len(rec.extra["segments"]) == 2
    a = read_timeseries(run_dir("conical_hopper", "dem", "smoke"))
    b = read_timeseries(d)
    merged = pd.merge(a, b, on="t_s", suffixes=("_a", "_b"))
    assert len(merged) == len(a) == len(b)
    assert (merged["n_out_count_a"] == merged["n_out_count_b"]).all()  # deterministic resume


def test_a_complete_run_is_reused_not_rerun(smoke):
    rec = run_scene(load_scene("slot_hopper"), "smoke", 1, progress=False)[0]
    assert rec.status == "complete" and rec.wall_s == smoke["slot_hopper"][0].wall_s
