"""The one supervisor both engines' solvers run under (powderbench/runs/supervise.py),
checked with real processes: a watchdog that stops a silent process group, the whole
tree stopped with an interrupted caller, memory summed over the tree, one holder per run
directory."""
import os
import signal
import subprocess
import sys
import time

import pytest

from powderbench.runs import supervise

PY = sys.executable


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except OSError:
        return False
    # a zombie has exited: /proc shows state Z
    with open(f"/proc/{pid}/stat") as f:
        return f.read().rsplit(")", 1)[1].split()[0] != "Z"


def test_exit_code_and_cpu(tmp_path):
    # 0.3 s of busy work in the child: its CPU (user + system) is accounted, within a
    # factor that a loaded 2-core machine allows
    code = "import time, sys\nt = time.process_time()\nwhile time.process_time() - t < 0.3: pass\nsys.exit(3)"
    out = supervise.run([PY, "-c", code], tmp_path, tmp_path / "log", tick_s=0.05)
    assert out.returncode == 3 and not out.stalled
    assert 0.25 <= out.cpu_s <= 2.0
    assert out.peak_memory_MiB > 1.0      # a Python interpreter's resident set


def test_watchdog_stops_a_silent_process_and_its_child(tmp_path):
    # the parent starts a child and both sleep silently: after watchdog_s without output
    # the whole session is stopped, the child included
    code = ("import subprocess, sys, time\n"
            f"c = subprocess.Popen([{PY!r}, '-c', 'import time; time.sleep(60)'])\n"
            "print(c.pid, flush=True)\ntime.sleep(60)")
    t0 = time.monotonic()
    out = supervise.run([PY, "-c", code], tmp_path, tmp_path / "log", tick_s=0.1, watchdog_s=1.5)
    assert out.stalled and out.returncode == -9
    assert time.monotonic() - t0 < 20           # 1.5 s of silence + at most the 10 s grace
    child = int((tmp_path / "log").read_text().split()[0])
    time.sleep(0.2)
    assert not _alive(child)


def test_progress_marker_keeps_a_quiet_process_alive(tmp_path):
    # progress is what on_tick returns: a counter that moves keeps the watchdog away even
    # though the log never grows
    ticks = {"n": 0}

    def tick():
        ticks["n"] += 1
        return ticks["n"]

    out = supervise.run([PY, "-c", "import time; time.sleep(2.5)"], tmp_path, tmp_path / "log",
                        on_tick=tick, tick_s=0.1, watchdog_s=1.0)
    assert not out.stalled and out.returncode == 0


def test_interrupted_caller_stops_the_group(tmp_path):
    code = "import time; print('started', flush=True); time.sleep(60)"

    def tick():
        if "started" in (tmp_path / "log").read_text():
            raise KeyboardInterrupt
        return None

    with pytest.raises(KeyboardInterrupt):
        supervise.run([PY, "-c", code], tmp_path, tmp_path / "log", on_tick=tick, tick_s=0.05)
    # no python sleeping 60 s is left in a session of its own below this test
    left = subprocess.run(["pgrep", "-f", "time.sleep\\(60\\)"], capture_output=True, text=True)
    mine = [int(p) for p in left.stdout.split() if _alive(int(p))
            and os.getsid(int(p)) != os.getsid(0)]
    assert not mine


def test_a_run_directory_has_one_holder(tmp_path):
    with supervise.run_lock(tmp_path / "run"):
        holder = subprocess.run(
            [PY, "-c", "import sys; from pathlib import Path; from powderbench.runs import supervise\n"
                       "try:\n    with supervise.run_lock(Path(sys.argv[1])): sys.exit(0)\n"
                       "except supervise.RunLocked as e:\n    print(e); sys.exit(7)",
             str(tmp_path / "run")], capture_output=True, text=True,
            env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)})
        assert holder.returncode == 7, holder.stderr
        assert "another powderbench run holds" in holder.stdout
    # released with the holder: the next one gets it
    with supervise.run_lock(tmp_path / "run"):
        pass


def test_durations():
    assert supervise.duration_text(65) == "1m05s"
    assert supervise.duration_text(3725) == "1h02m"
    assert supervise.eta_text(0.0, 1.0, 10.0) == "?"
    assert supervise.eta_text(0.5, 1.0, 10.0) == "0m10s"


def test_a_solver_dies_with_a_killed_supervisor(tmp_path):
    # the supervisor (a Python process running supervise.run) is SIGKILLed, so no handler
    # of it runs: the solver, in a session of its own, still ends (PR_SET_PDEATHSIG)
    pid_file = tmp_path / "solver.pid"
    solver = f"import os, time; open({str(pid_file)!r}, 'w').write(str(os.getpid())); time.sleep(60)"
    supervisor = subprocess.Popen(
        [PY, "-c", "import sys; from pathlib import Path; from powderbench.runs import supervise\n"
                   f"supervise.run([{PY!r}, '-c', {solver!r}], Path({str(tmp_path)!r}), "
                   f"Path({str(tmp_path / 'log')!r}))"],
        env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)})
    for _ in range(100):
        if pid_file.exists() and pid_file.read_text():
            break
        time.sleep(0.1)
    solver_pid = int(pid_file.read_text())
    assert _alive(solver_pid)
    supervisor.kill()
    supervisor.wait()
    for _ in range(50):
        if not _alive(solver_pid):
            break
        time.sleep(0.1)
    assert not _alive(solver_pid)


def test_an_interrupted_study_asks_its_child_to_stop(tmp_path):
    # run_child's caller is interrupted: the child gets SIGTERM (its handler runs: a run
    # records "interrupted"), not SIGKILL
    marker = tmp_path / "stopped"
    child = ("import signal, sys, time\n"
             f"signal.signal(signal.SIGTERM, lambda *a: (open({str(marker)!r}, 'w').write('term'), sys.exit(0)))\n"
             "print('ready', flush=True)\ntime.sleep(60)")
    import threading
    timer = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        supervise.run_child([PY, "-c", child], tmp_path, grace_s=10)
    timer.cancel()
    assert marker.read_text() == "term"


def test_a_process_writing_its_own_outputs_is_alive_though_its_log_is_silent(tmp_path):
    # the part DEM prints a thermo line every 1/5 of a step (minutes apart on a loaded
    # machine: a lattice run was stopped so) but appends to left.txt in its folder every
    # 1/100: without on_tick, growth of a file in cwd is progress too
    code = ("import time\nfor i in range(25):\n"
            "    open('left.txt', 'a').write(f'{i}\\n'); time.sleep(0.1)")
    out = supervise.run([PY, "-c", code], tmp_path, tmp_path / "log", tick_s=0.05, watchdog_s=1.0)
    assert not out.stalled and out.returncode == 0
