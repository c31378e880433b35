"""The draining box (calibration/repose.py) in real LIGGGHTS runs, 20 x 6 x 12 diameters
of 3 mm beads, 2.5 s after the side opens (about 1.5 CPU minutes each).

- Frictional glass spheres (sliding 0.543, rolling 0.05, the glass beads' DEM set) come
  to rest as a wedge at 20-32 deg, its surface a straight line (slope's standard error
  under 2 deg): monodisperse glass beads stand at 22-28 deg in experiments and in DEM
  with rolling resistance (Zhou, Wright, Yang, Xu & Yu 1999, Physica A 269, 536), a few
  degrees more in a short box (measured 28.8 deg here, 26.1 in a 30 d box).
- Nearly frictionless spheres (sliding 0.05, no rolling resistance) drain far flatter:
  under 18 deg and at least 10 deg below the frictional heap (measured 13.9 deg, still
  creeping at 2.5 s), so the friction, not the box, holds the heap. A 3 d wide box does
  not show it: its monodisperse packing locked and stood at 24 deg frictionless.
"""
import pytest

from powderbench.calibration import repose_run
from powderbench.calibration.powder import ReposeTest

from at_once import at_once
from calibration_beads import SMALL

pytestmark = [pytest.mark.solver, pytest.mark.slow]

BEADS = SMALL
BOX = ReposeTest(length_diameters=20.0, width_diameters=6.0, height_diameters=12.0, simulated_time_s=2.5)


def test_frictional_beads_rest_at_their_angle_of_repose_and_slippery_ones_drain_flatter():
    slippery = BEADS.model_copy(update={"name": "test_slippery", "dem": BEADS.dem.model_copy(update={
        "sliding_friction": 0.05, "wall_sliding_friction": 0.05, "rolling_friction": 0.0})})
    # the two boxes at once, each in a process of its own (tests/at_once.py)
    rec, flat = at_once([(repose_run.run_repose, (beads, BOX), {"force": True, "show": False})
                         for beads in (BEADS, slippery)])
    assert rec.complete, rec.message
    m = rec.extra["measures"]
    assert m["at_rest"]
    assert 20.0 < m["angle_deg"] < 32.0, m
    assert m["angle_se_deg"] < 2.0
    assert flat.complete, flat.message
    a = flat.extra["measures"]["angle_deg"]
    assert a < 18.0 and a < m["angle_deg"] - 10.0, (a, m["angle_deg"])
