"""`--executor slurm` against a real single-node Slurm on this machine (munged, slurmctld
and slurmd started by scripts/local-slurm.sh for this module, stopped after it): smoke
runs submitted as a job array with the report as a job after it, their results equal to
the same runs made locally (within the smoke thresholds' tolerances, comparisons/verify.py),
and `powderbench status` reporting each task."""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from powderbench.comparisons import verify
from powderbench.paths import REPO, RESULTS

SCRIPT = REPO / "scripts" / "local-slurm.sh"
RUNS = [("slot_hopper", "continuum"), ("slot_hopper", "analytic")]

needs = []
if os.geteuid() != 0:
    needs.append("the daemons need root")
if not all(shutil.which(c) for c in ("slurmctld", "slurmd", "sbatch", "munged")):
    needs.append("Slurm is not installed (make setup installs slurmctld slurmd slurm-client munge)")
# Slurm, and the continuum runs its tasks make
pytestmark = [pytest.mark.cluster, pytest.mark.solver, pytest.mark.slow,
              pytest.mark.skipif(bool(needs), reason="; ".join(needs))]


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    folder = tmp_path_factory.mktemp("slurm")
    def stop():
        subprocess.run(["bash", str(SCRIPT), "stop", str(folder)], capture_output=True, timeout=60)
    try:
        start = subprocess.run(["bash", str(SCRIPT), "start", str(folder)], capture_output=True,
                               text=True, timeout=120)
    except subprocess.TimeoutExpired:
        stop()                     # leave no daemon of a half-started cluster behind
        raise
    if start.returncode != 0:
        stop()
    assert start.returncode == 0, start.stderr
    env = dict(os.environ, SLURM_CONF=str(folder / "slurm.conf"))
    yield env
    stop()


def _cli(*args, env, timeout=900):
    return subprocess.run([sys.executable, "-m", "powderbench.cli", *args], cwd=REPO, env=env,
                          capture_output=True, text=True, timeout=timeout)


def test_runs_on_slurm_equal_the_local_ones(cluster, tmp_path):
    for scene, engine in RUNS:       # the local runs (the suite's, reused when made already)
        local = _cli("run", scene, "--engine", engine, "--level", "smoke", env=os.environ)
        assert local.returncode == 0, local.stdout + local.stderr
    env = dict(cluster, POWDERBENCH_NO_ARCHIVE="1", POWDERBENCH_RESULTS=str(tmp_path / "results"),
               POWDERBENCH_REPORTS=str(tmp_path / "reports"))
    scenes = sorted({s for s, _ in RUNS})
    engines = [a for _, e in RUNS for a in ("--engine", e)]
    sub = _cli("compare", *scenes, "--level", "smoke", *engines, "--executor", "slurm", "--wait",
               env=env)
    assert sub.returncode == 0, sub.stdout + sub.stderr
    assert "submitted 2 runs as array job" in sub.stdout
    for scene, engine in RUNS:
        verdict = verify.compare(RESULTS / scene / engine / "smoke",
                                 tmp_path / "results" / scene / engine / "smoke", scene, engine, "smoke")
        assert verdict.ok, verify.report([verdict])
    assert (tmp_path / "reports" / "report-smoke.html").exists()   # the report job ran after
    status = _cli("status", "--last", "1", env=env, timeout=60)
    lines = [line for line in status.stdout.splitlines() if line.strip().startswith("task")]
    assert len(lines) == 2 and all("COMPLETED" in line and "1 complete" in line for line in lines), \
        status.stdout
    if shutil.which("slurmdbd") and shutil.which("mariadbd"):    # accounting: sacct answers
        account = status.stdout.split("sacct:", 1)[-1]
        assert "sacct:" in status.stdout and account.count("COMPLETED") >= 2, status.stdout
        print(status.stdout)          # the sacct lines, for the record (pytest -s shows them)


def _task_state(env, job: str) -> str:
    out = subprocess.run(["scontrol", "-o", "show", "job", job], env=env, capture_output=True,
                         text=True, timeout=30).stdout
    for field in out.split():
        if field.startswith("JobState="):
            return field.split("=", 1)[1]
    return "?"


@pytest.mark.parametrize("signal_name,recorded", [("TERM", "interrupted"), ("KILL", "running")])
def test_a_stopped_job_resumes_on_resubmission(cluster, tmp_path, signal_name, recorded):
    """A job stopped mid-run, as Slurm does it: the time limit (--signal=B:TERM to the
    batch shell, which is the run itself: the run records 'interrupted') or a SIGKILL of
    the whole job (nothing runs after it: run.json stays 'running', and the solver dies
    with its supervisor). Never complete; resubmitting the same compare resumes it (the
    same started_utc) and completes it with the uninterrupted run's metrics (within the
    smoke tolerances)."""
    import json
    import time
    env = dict(cluster, POWDERBENCH_NO_ARCHIVE="1", POWDERBENCH_RESULTS=str(tmp_path / "results"),
               POWDERBENCH_REPORTS=str(tmp_path / "reports"))
    args = ("compare", "conical_hopper", "--level", "smoke", "--engine", "continuum",
            "--executor", "slurm")
    sub = _cli(*args, env=env, timeout=120)
    assert sub.returncode == 0, sub.stderr
    array = sub.stdout.split("array job ")[1].split(",")[0]
    run = tmp_path / "results" / "conical_hopper" / "continuum" / "smoke"
    log = run / "case" / "log.twoPhaseEulerFoam"
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline:            # until the solver is a third of the way
        times = [float(x.split()[2]) for x in log.read_text().splitlines()
                 if x.startswith("Time = ")] if log.exists() else []
        if times and times[-1] > 0.05:
            break
        time.sleep(1)
    else:
        pytest.fail(f"the run never got going: {_task_state(env, array + '_0')}")
    # the batch shell is the run itself (exec): SIGKILL reaches the Python supervisor
    # alone, and its solver must not outlive it
    how = ["--batch", f"--signal={signal_name}"]
    subprocess.run(["scancel", *how, f"{array}_0"], env=env, check=True, timeout=30)
    while _task_state(env, f"{array}_0") in ("RUNNING", "COMPLETING", "PENDING"):
        time.sleep(1)
    time.sleep(2)
    first = json.loads((run / "run.json").read_text())
    assert first["status"] == recorded and first["simulated_s"] < 0.15, first["status"]
    left = subprocess.run(["pgrep", "-f", "twoPhaseEulerFoam"], capture_output=True, text=True)
    for pid in left.stdout.split():       # no solver of this run outlives its job
        cwd = Path(f"/proc/{pid}/cwd")
        assert not (cwd.exists() and cwd.resolve() == (run / "case").resolve()), pid
    again = _cli(*args, "--wait", env=env, timeout=600)
    assert again.returncode == 0, again.stdout + again.stderr
    done = json.loads((run / "run.json").read_text())
    assert done["status"] == "complete" and done["simulated_s"] >= 0.15 - 1e-9
    assert done["started_utc"] == first["started_utc"]          # resumed, not started again
    local = _cli("run", "conical_hopper", "--engine", "continuum", "--level", "smoke", env=os.environ)
    assert local.returncode == 0, local.stderr
    verdict = verify.compare(RESULTS / "conical_hopper" / "continuum" / "smoke", run,
                             "conical_hopper", "continuum", "smoke")
    assert verdict.ok, verify.report([verdict])


def test_a_part_search_on_slurm_equals_the_local_runs(cluster, tmp_path):
    """`powderbench part --search --executor slurm`: the design's 8 programs (0.02 s each
    here) as one array, the report as a job after it; two of the tasks' runs equal the same
    programs run here, to 1e-9 (one core, the same binary and inputs)."""
    import json
    import pandas as pd
    roots = {k: dict(POWDERBENCH_NO_ARCHIVE="1", POWDERBENCH_RESULTS=str(tmp_path / k / "results"),
                     POWDERBENCH_REPORTS=str(tmp_path / k / "reports")) for k in ("slurm", "local")}
    common = ("part", "parts/u_bend.stl", "--search", "--search-seconds", "0.02", "--level", "smoke")
    sub = _cli(*common, "--executor", "slurm", "--wait", env=dict(cluster, **roots["slurm"]))
    assert sub.returncode == 0, sub.stdout + sub.stderr
    assert "submitted 8 runs as array job" in sub.stdout
    page = (tmp_path / "slurm" / "reports" / "part-u_bend.md").read_text()
    assert page.count("| complete |") == 8, page
    for i in (0, 7):
        local = _cli(*common, "--search-index", str(i), env=dict(os.environ, **roots["local"]))
        assert local.returncode == 0, local.stdout + local.stderr
    runs = tmp_path / "local" / "results" / "part-u_bend" / "continuum" / "smoke"
    done = sorted(p for p in runs.iterdir() if (p / "run.json").exists())
    assert len(done) == 2
    for here in done:
        there = tmp_path / "slurm" / "results" / "part-u_bend" / "continuum" / "smoke" / here.name
        assert json.loads((there / "run.json").read_text())["status"] == "complete"
        a = pd.read_csv(here / "timeseries.csv").mass_left_fraction_1.iloc[-1]
        b = pd.read_csv(there / "timeseries.csv").mass_left_fraction_1.iloc[-1]
        assert abs(a - b) <= 1e-9 * abs(a), (here.name, a, b)
