"""The continuum watchdog (continuum/runner.py run_solver): a solver whose simulated time
stops advancing for supervise.WATCHDOG_S of wall clock is killed, and the run comes back failed
(exit -9) with the solver's last output and the watchdog's line, never as a hang.

The solver is replaced by a Python process that prints two OpenFOAM time lines and then
stalls; WATCHDOG_S is shortened to 2 s (shipped: 300 s). No OpenFOAM needed; ~4 s."""
from __future__ import annotations

import sys
import time
from types import SimpleNamespace

from powderbench.continuum import runner
from powderbench.runs import supervise

STALLING_SOLVER = ("import time\n"
                   "print('Time = 0.001', flush=True)\n"
                   "print('Time = 0.002', flush=True)\n"
                   "print('solving the next step ...', flush=True)\n"
                   "time.sleep(120)\n")


def test_a_stalled_solver_is_stopped_and_reported(tmp_path, monkeypatch):
    monkeypatch.setattr(supervise, "WATCHDOG_S", 2.0)
    monkeypatch.setattr(runner, "foam_command",
                        lambda cmd, np_ranks: [sys.executable, "-c", STALLING_SOLVER])
    (tmp_path / "0").mkdir()
    spec = SimpleNamespace(end_time_s=1.0)
    t0 = time.monotonic()
    rc, log, steps, _ = runner.run_solver(tmp_path, spec, 1, "stall")
    waited = time.monotonic() - t0
    assert rc == -9
    assert steps == 2
    assert "watchdog: no new time step for 2 s at t = 0.002 s" in log
    assert "solving the next step" in log          # the solver's last output is kept
    # stopped after the watchdog period, long before the stalled process would end (120 s);
    # the bound allows the 1 s polling and a loaded machine
    assert 2.0 <= waited < 30.0, waited
