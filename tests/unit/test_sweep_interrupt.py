"""An interrupted trade-off sweep stops its rungs: a SIGTERM to `powderbench tradeoff` alone
(kill, a scheduler) reaches the rung processes, which record 'interrupted' and resume on
the next call, instead of computing on after the parent has said they stopped."""
import _thread
import sys
import threading
import time
from types import SimpleNamespace

import pytest

from powderbench.tradeoff import sweep

# a stand-in rung: waits, and on SIGTERM writes where it was told and exits as a runner does
SLEEPER = ("import signal, sys, time, pathlib\n"
           "def stop(*_):\n"
           "    pathlib.Path(sys.argv[1]).write_text('interrupted')\n"
           "    sys.exit(130)\n"
           "signal.signal(signal.SIGTERM, stop)\n"
           "time.sleep(60)\n")


def test_an_interrupt_stops_the_running_rungs_and_starts_no_more(tmp_path, monkeypatch):
    monkeypatch.setattr(sweep, "LOGS", tmp_path / "logs")
    started = []

    def command(task, force, np_ranks):
        marker = tmp_path / f"{task.rung.level_name}.stopped"
        started.append(marker)
        return [sys.executable, "-c", SLEEPER, str(marker)]

    monkeypatch.setattr(sweep, "_command", command)
    tasks = [sweep.Task(SimpleNamespace(scene_name="s", engine="continuum", level_name=f"rung{i}",
                                        index=i, kind="ladder", knob="h", value=1.0, label=f"s/{i}"))
             for i in range(4)]
    threading.Timer(2.0, _thread.interrupt_main).start()
    t0 = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        sweep.run_tasks(tasks, jobs=2)
    # two rungs were running; both were told to stop (each wrote its marker) within the
    # runner's grace, and the other two never started
    assert len(started) == 2, started
    assert all(m.read_text() == "interrupted" for m in started)
    assert time.monotonic() - t0 < 30
