"""`powderbench scaling` (powderbench/scaling.py): the table's speed-up t1 / tN and parallel
efficiency t1 / (N tN) from the wall times the runs recorded, on two records written here
(the serial run at its level, the 2-rank run as the variant np_2): 100 s and 60 s give a
speed-up of 1.667 and an efficiency of 0.833."""
import math

import numpy as np
import pandas as pd

from powderbench import engines, scaling
from powderbench.runs import RunRecord, run_dir, write_timeseries
from powderbench.runs.record import results_under
from powderbench.scenes import load_scene, scene_hash


def test_efficiency_from_recorded_wall_times(tmp_path):
    scene = load_scene("slot_hopper")
    t = np.linspace(0, 0.15, 50)
    with results_under(tmp_path):
        for ranks, wall in ((1, 100.0), (2, 60.0)):
            out = run_dir(scene.name, "continuum", "smoke", scaling.variant_for(ranks))
            write_timeseries(out, pd.DataFrame({"t_s": t, "mass_in_domain_kg": 0.08 - 0.2 * t,
                                                "mass_out_kg": 0.2 * t}))
            RunRecord(scene=scene.name, scene_hash=scene_hash(scene), engine="continuum",
                      engine_version="test", level="smoke",
                      code_hash=engines.get("continuum").code_hash(),
                      variant=scaling.variant_for(ranks), status="complete", wall_s=wall,
                      cpu_s=wall * ranks, mpi_ranks=ranks, simulated_s=0.15).write(out)
        frame = scaling.table(scene.name, "continuum", "smoke", [1, 2])
    two = frame[frame.ranks == 2].iloc[0]
    assert math.isclose(two.speed_up, 100 / 60) and math.isclose(two.efficiency, 100 / 120)
    assert abs(two.metric_vs_serial) < 1e-12
