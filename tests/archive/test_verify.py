"""The archive is honest: `powderbench archive --verify` reruns the archived DEM
conical_hopper smoke run (a few CPU seconds) into a temporary root and finds every metric
within the smoke thresholds' tolerances; and the comparison it makes can fail: an archived
copy whose discharge is 10% faster is caught. Nothing is written below results/ or
benchmarks/."""
import shutil
import subprocess
import sys

import pandas as pd
import pytest

from powderbench.comparisons import verify
from powderbench.paths import REPO, RESULTS
from powderbench.runs import RunRecord, archive

SCENE, ENGINE, LEVEL = "conical_hopper", "dem", "smoke"
ARCHIVED = archive.ARCHIVE / SCENE / ENGINE / LEVEL
REARCHIVE = (f"`powderbench run {SCENE} --engine {ENGINE} --level {LEVEL} && powderbench archive "
             f"{SCENE} --level {LEVEL}` from a clean commit, then commit benchmarks/")


def test_archived_smoke_run_is_current():
    why = archive.currency(RunRecord.read(ARCHIVED))
    assert not why, f"benchmarks/{SCENE}/{ENGINE}/{LEVEL} is stale ({why}): {REARCHIVE}"


@pytest.mark.solver
def test_verify_reruns_the_archived_smoke_run_within_tolerance():
    before = sorted(p.name for p in (RESULTS / SCENE / ENGINE / LEVEL).glob("*")) \
        if (RESULTS / SCENE / ENGINE / LEVEL).exists() else []
    proc = subprocess.run([sys.executable, "-m", "powderbench.cli", "archive", "--verify",
                           SCENE, ENGINE, LEVEL], cwd=REPO, capture_output=True, text=True,
                          timeout=600)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert f"ok   {SCENE}/{ENGINE}/{LEVEL}" in proc.stdout
    for metric in ("drained_fraction", "size", "steps", "mass_balance_error"):
        assert metric in proc.stdout
    after = sorted(p.name for p in (RESULTS / SCENE / ENGINE / LEVEL).glob("*")) \
        if (RESULTS / SCENE / ENGINE / LEVEL).exists() else []
    assert after == before, "verify wrote into results/"


def test_verify_catches_a_10_percent_faster_discharge(tmp_path):
    """The archived series with 10% more mass out at every time (drained fraction and
    Eq 39 rate 10% up) against the archived run itself: both outside the 5% DEM bands,
    everything else (size, steps, simulated time, mass balance) within."""
    faster = tmp_path / SCENE / ENGINE / LEVEL
    shutil.copytree(ARCHIVED, faster)
    ts = pd.read_csv(faster / "timeseries.csv")
    m0 = ts.mass_in_domain_kg.iloc[0]
    ts["mass_in_domain_kg"] = m0 - 1.1 * (m0 - ts.mass_in_domain_kg)
    ts.to_csv(faster / "timeseries.csv", index=False)
    same = verify.compare(ARCHIVED, ARCHIVED, SCENE, ENGINE, LEVEL)
    assert same.ok and all(c.deviation == 0 or c.deviation != c.deviation for c in same.checks)
    bad = verify.compare(faster, ARCHIVED, SCENE, ENGINE, LEVEL)
    failed = {c.threshold.metric for c in bad.checks if not c.ok}
    assert not bad.ok and failed == {"drained_fraction", "rate_kg_s"}, verify.report([bad])
