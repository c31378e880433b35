"""One ladder rung through the child process that `powderbench sweep` and `make tradeoff`
start for every rung (and every Slurm task of a trade-off): the slot hopper's coarsest
DEM rung (566 particles, a few CPU seconds), into a results root of the module's own.
The rung runs once; the seed test adds its two seed members beside it."""
import json
import os
import subprocess
import sys

import pytest

from powderbench.paths import REPO

pytestmark = [pytest.mark.solver]


@pytest.fixture(scope="module")
def rung(tmp_path_factory):
    """(results root, its environment, the rung child's output)."""
    root = tmp_path_factory.mktemp("rung")
    env = dict(os.environ, POWDERBENCH_RESULTS=str(root), POWDERBENCH_NO_ARCHIVE="1")
    proc = subprocess.run([sys.executable, "-m", "powderbench.tradeoff.sweep", "rung",
                           "slot_hopper", "dem", "0"], cwd=REPO, env=env, capture_output=True,
                          text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    return root, env, proc.stdout


def test_a_rung_child_runs_its_rung_and_records_it(rung):
    root, _, stdout = rung
    assert "complete slot_hopper/dem/ladder0:" in stdout, stdout
    record = json.loads((root / "slot_hopper" / "dem" / "ladder0" / "run.json").read_text())
    assert record["status"] == "complete" and record["level"] == "ladder0"


def test_seed_members_of_a_rung_give_its_spread(rung):
    """`powderbench seeds SCENE --level ladder0 --run`: the rung with the two extra insertion
    seeds. A new seed is a new packing, so the three rates differ (sd > 0); 566 particles
    drain a few hundred through the Eq 39 window, whose counting noise is about 1/sqrt(300)
    = 6%, so an sd above 30% would mean the seed changed more than the packing."""
    root, env, _ = rung
    proc = subprocess.run([sys.executable, "-m", "powderbench.cli", "seeds", "slot_hopper",
                           "--level", "ladder0", "--run"], cwd=REPO, env=env,
                          capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    line = proc.stdout.strip().splitlines()[-1]
    assert line.startswith("slot_hopper ladder0: rate over 3 seeds"), proc.stdout
    sd = float(line.rsplit("sd ", 1)[1].rstrip("%"))
    assert 0.0 < sd < 30.0, line
    assert sorted(p.name for p in (root / "slot_hopper" / "dem" / "ladder0").glob("seed_*")) == \
        ["seed_49979687", "seed_86028121"]
