"""`powderbench stress --edges` (powderbench/stress/edges.py): the edge search finds the
bounds validation states, to its 1% resolution, on the accepted side:

- the vibrated bed's frequency at 1.25 mm amplitude stops at the peak wall speed of
  3.2 m/s, f = 3.2 / (2 pi A) = 407.4 Hz, below Gamma = 1000 at sqrt(1000 g / A) / (2 pi)
  = 445.9 Hz (scenes/checks.py MAX_WALL_SPEED_M_S, GAMMA_MAX);
- its fill height stops a 10 mm smoke cell under the box's 0.4 m, and at one cell above
  its floor;
- a field validation does not bound is searched to 1e6 times its shipped value and says so.
One edge also runs for real (the slot hopper's smallest accepted slot, DEM at smoke) and
must hold: complete within bounds, or be refused before compute.
"""
import math

import pytest

from powderbench.scenes import load_scene
from powderbench.scenes.checks import GAMMA_MAX, MAX_WALL_SPEED_M_S
from powderbench.stress import edges, runner


def test_the_search_finds_the_stated_bounds():
    bed = load_scene("vibrated_bed")
    a = bed.operations.vibration[0].amplitude_m
    f_max = min(math.sqrt(GAMMA_MAX * 9.81 / a), MAX_WALL_SPEED_M_S / a) / (2 * math.pi)
    f, how = edges.edge_value(bed, "operations.vibration.0.frequency_Hz", "up")
    assert f <= f_max and f > f_max / edges.RESOLUTION, (f, f_max, how)
    # the fill stays a coarsest cell (the smoke level's 10 mm) below the 0.4 m top
    top = bed.geometry.height_m - bed.levels["smoke"].continuum.cell_size_m
    h, _ = edges.edge_value(bed, "fill.height_m", "up")
    assert h <= top and h > top / edges.RESOLUTION
    low, _ = edges.edge_value(bed, "fill.height_m", "down")
    assert low >= 0.01 and low < 0.01 * edges.RESOLUTION
    low, how = edges.edge_value(bed, "operations.vibration.0.amplitude_m", "down")
    assert math.isclose(low, a / edges.REACH) and "accepted down" in how


@pytest.mark.solver
def test_an_edge_runs_and_holds(tmp_path):
    case = next(c for c in edges.edge_cases(["slot_hopper"])
                if c.id == "edge_slot_hopper_slot_width_m_down_dem")
    obs = runner.run_case(case, root=tmp_path)
    assert obs.met, (obs.observed, obs.why, obs.message)
