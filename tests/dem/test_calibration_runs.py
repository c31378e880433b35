"""The calibration tests in real LIGGGHTS runs, on a layer of about 160 beads (a few
seconds each): the physics the fits rely on, and the run's resume and reuse.

- A rough chute at 45 deg accelerates: tan 45 = 1 is above the limiting friction mu_2 of
  frictional spheres (0.6-0.7 for mu_p ~ 0.5, GDR MiDi 2004); at 10 deg (tan 0.18, below
  their static mu_s ~ 0.35) the settled layer stays at rest.
- On a flat wall of sliding friction 0.1 (tan 5.7 deg) a layer tilted to 30 deg slides.
- A run interrupted half-way is recorded interrupted, resumes from its newest restart,
  and is the same run uninterrupted: identical up to the restart, after it the same flow
  (mean speed over the window within 15%: the first force sum after a restart adds pairs
  in another order, and a 160-bead layer amplifies that rounding into velocity
  fluctuations of about 10% over 0.2 s; measured 8%).
"""
import math

import pytest

from powderbench.calibration import deck, run
from powderbench.runs import RunRecord, read_timeseries

from calibration_beads import SMALL

pytestmark = [pytest.mark.solver]


def _speeds(rec):
    ts = read_timeseries(run.test_dir(SMALL, deck.Test(rec.extra["test"]["base"],
                                                        rec.extra["test"]["angle_deg"], 0.5)))
    return ts["t_s"].to_numpy(), ts["mean_velocity_m_s"].to_numpy()


def test_a_steep_rough_chute_accelerates_and_a_shallow_one_stays_at_rest():
    steep = run.run_test(SMALL, deck.Test("rough", 45.0, 0.5), force=True, show=False)
    assert steep.complete, steep.message
    assert steep.extra["measures"]["status"] == "accelerating"
    t, u = _speeds(steep)
    # net drive g (sin - mu_2 cos) 45 deg >= 2.08 m/s2 for mu_2 <= 0.7; half of it, the
    # layer still shearing up to speed
    half = len(t) // 2
    accel = (u[-1] - u[half]) / (t[-1] - t[half])
    assert accel > 0.5 * 9.81 * (math.sin(math.pi / 4) - 0.7 * math.cos(math.pi / 4))
    shallow = run.run_test(SMALL, deck.Test("rough", 10.0, 0.5), force=True, show=False)
    assert shallow.complete and shallow.extra["measures"]["status"] == "arrested"
    assert shallow.extra["dem"]["base_particles"] > 0


def test_a_layer_slides_down_a_slippery_flat_wall():
    slippery = SMALL.model_copy(update={"dem": SMALL.dem.model_copy(update={"wall_sliding_friction": 0.1})})
    rec = run.run_test(slippery, deck.Test("flat", 30.0, 0.5), force=True, show=False)
    assert rec.complete and rec.extra["dem"]["base_particles"] == 0
    assert rec.extra["measures"]["status"] == "accelerating"


def test_an_interrupted_test_resumes_to_the_uninterrupted_result_and_is_reused():
    # 1 s: a restart is written within the first deck.RESTART_S = 0.5 s, so one exists
    # when the run is stopped at 0.5 s, with half the run still to go
    whole = run.run_test(SMALL, deck.Test("rough", 30.0, 1.0), force=True, show=False)
    resumed_test = deck.Test("rough", 30.0, 1.0)
    other = SMALL.model_copy(update={"name": "test_beads_resumed"})
    with pytest.raises(run.TestInterrupted):
        run.run_test(other, resumed_test, force=True, show=False, interrupt_after_s=0.5)
    rec = RunRecord.read(run.test_dir(other, resumed_test))
    assert rec.status == "interrupted" and "resumes" in rec.message
    done = run.run_test(other, resumed_test, show=False)
    assert done.complete and len(list(run.test_dir(other, resumed_test).glob("screen.main.*.txt"))) == 2
    ts = read_timeseries(run.test_dir(other, resumed_test))
    assert ts["t_s"].iloc[-1] == pytest.approx(1.0, abs=deck.OUTPUT_S)
    assert (ts["t_s"].diff().dropna() <= 1.01 * deck.OUTPUT_S).all()   # no gap at the resume
    first = read_timeseries(run.test_dir(SMALL, resumed_test))
    restart_t = (int(rec_restart_step(other, resumed_test)) - done_step0(other, resumed_test)) * done.time_step_s
    both = ts.merge(first, on="t_s", suffixes=("", "_whole"))
    before = both[both["t_s"] <= restart_t + 1e-9]
    assert len(before) >= 3
    assert (before["mean_velocity_m_s"] == before["mean_velocity_m_s_whole"]).all()
    assert done.extra["measures"]["mean_velocity_m_s"] == pytest.approx(
        whole.extra["measures"]["mean_velocity_m_s"], rel=0.15)
    again = run.run_test(other, resumed_test, show=False)
    assert again.wall_s == done.wall_s and again.ended_utc == done.ended_utc


def rec_restart_step(powder, test) -> int:
    return min(int(p.name.split(".")[1]) for p in (run.test_dir(powder, test) / "restart").glob("main.*.restart"))


def done_step0(powder, test) -> int:
    import json
    return json.loads((run.test_dir(powder, test) / "state.json").read_text())["step0"]
