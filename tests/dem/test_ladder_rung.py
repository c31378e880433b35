"""One ladder rung through the child process that `powderbench sweep` and `make tradeoff`
start for every rung (and every Slurm task of a trade-off): the slot hopper's coarsest
DEM rung (566 particles, a few CPU seconds), into a results root of the test's own."""
import json
import os
import subprocess
import sys

from powderbench.paths import REPO


def test_a_rung_child_runs_its_rung_and_records_it(tmp_path):
    env = dict(os.environ, POWDERBENCH_RESULTS=str(tmp_path), POWDERBENCH_NO_ARCHIVE="1")
    proc = subprocess.run([sys.executable, "-m", "powderbench.tradeoff.sweep", "rung",
                           "slot_hopper", "dem", "0"], cwd=REPO, env=env, capture_output=True,
                          text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    assert "complete slot_hopper/dem/ladder0:" in proc.stdout, proc.stdout
    record = json.loads((tmp_path / "slot_hopper" / "dem" / "ladder0" / "run.json").read_text())
    assert record["status"] == "complete" and record["level"] == "ladder0"
