"""`levels.X.stop_at_mass_fraction`: a run ends once the mass in the domain falls below that
share of the fill (Eq 40's drain criterion, so a whole-drain study pays for no time after
the drain), in both engines, and the run is complete, not "stopped before endTime".

The slot hopper's smoke run drains 17% of its fill in its 0.15 s, so a stop at 90% of the
fill ends it early. The continuum's runTimeControl ends the run at the first step whose
solids volume is below the threshold: the last row is below it, the one before is not.
The DEM counts particles (one size), so its last row is at or below the threshold."""
from __future__ import annotations

import pytest

from powderbench import engines
from powderbench.runs import RunRecord, read_timeseries, run_dir
from powderbench.runs.record import results_under
from powderbench.scenes import load_scene
from powderbench.scenes.overrides import apply_overrides

pytestmark = [pytest.mark.solver]

FRACTION = 0.9


@pytest.mark.parametrize("engine", ["continuum", "dem"])
def test_run_ends_when_drained(engine, tmp_path):
    scene, variant = apply_overrides(load_scene("slot_hopper"),
                                     [f"levels.smoke.stop_at_mass_fraction={FRACTION}"])
    with results_under(tmp_path):
        engines.get(engine).run(scene, "smoke", variant=variant)
        out = run_dir("slot_hopper", engine, "smoke", variant)
    rec = RunRecord.read(out)
    ts = read_timeseries(out)
    assert rec.status == "complete", rec.message
    assert rec.simulated_s < 0.9 * rec.target_simulated_s       # ended early
    m0 = rec.extra["initial_mass_kg"] if engine == "continuum" else ts.mass_in_domain_kg.iloc[0]
    share = ts.mass_in_domain_kg.to_numpy() / m0
    assert share[-1] <= FRACTION + 1e-12
    if engine == "continuum":
        assert share[-2] > FRACTION                              # the first step below it
        assert rec.extra["drained_stop"]["mass_fraction"] == FRACTION
    else:
        assert "emptied" in rec.message
