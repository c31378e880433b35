"""The archive is honest: `powderbench archive --verify` reruns one archived run per
engine (conical_hopper at smoke: a few CPU seconds each) into a temporary root and finds
every metric within the smoke thresholds' tolerances; and the comparison it makes can fail:
an archived copy whose discharge is 10% faster is caught. Nothing is written below
results/ or benchmarks/."""
import shutil
import subprocess
import sys

import pandas as pd
import pytest

from powderbench.comparisons import verify
from powderbench.paths import REPO, RESULTS
from powderbench.runs import RunRecord, archive
from powderbench.scenes import load_scene

SCENE, ENGINE, LEVEL = "conical_hopper", "dem", "smoke"
ARCHIVED = archive.ARCHIVE / SCENE / ENGINE / LEVEL
REARCHIVE = (f"`powderbench run {SCENE} --engine {ENGINE} --level {LEVEL} && powderbench archive "
             f"{SCENE} --level {LEVEL}` from a clean commit, then commit benchmarks/")


ENGINES = ("dem", "continuum", "analytic")


@pytest.mark.parametrize("engine", ENGINES)
def test_archived_smoke_run_is_current(engine):
    why = archive.currency(RunRecord.read(archive.ARCHIVE / SCENE / engine / LEVEL))
    assert not why, (f"benchmarks/{SCENE}/{engine}/{LEVEL} is stale ({why}): "
                     + REARCHIVE.replace(ENGINE, engine))


@pytest.mark.solver
@pytest.mark.parametrize("engine", ENGINES)
def test_verify_reruns_the_archived_smoke_run_within_tolerance(engine):
    here = RESULTS / SCENE / engine / LEVEL
    before = sorted(p.name for p in here.glob("*")) if here.exists() else []
    proc = subprocess.run([sys.executable, "-m", "powderbench.cli", "archive", "--verify",
                           SCENE, engine, LEVEL], cwd=REPO, capture_output=True, text=True,
                          timeout=600)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert f"ok   {SCENE}/{engine}/{LEVEL}" in proc.stdout
    for metric in ("drained_fraction", "mass_balance_error"):
        assert metric in proc.stdout
    after = sorted(p.name for p in here.glob("*")) if here.exists() else []
    assert after == before, "verify wrote into results/"


def test_verify_checks_the_run_it_names_not_another_variants(tmp_path):
    """A stale study variant beside the scene's own run does not block verifying the
    scene's run (the archive of slot_hopper/dem/standard holds such variants)."""
    root = tmp_path / "benchmarks"
    own = root / SCENE / "dem" / LEVEL
    shutil.copytree(archive.ARCHIVE / SCENE / "dem" / LEVEL, own)
    stale = own / "some_study_variant"
    stale.mkdir()
    rec = RunRecord.read(own)
    rec.inputs = {}
    rec.code_hash = "0" * 16
    rec.variant = stale.name
    rec.write(stale, stamp=False)
    shutil.copy(own / "timeseries.csv", stale / "timeseries.csv")
    with archive.archive_under(root):
        named = verify.verify(SCENE, "dem", LEVEL, variant=stale.name)
        assert not named[0].ok and "stale" in named[0].problem
        assert verify.runs_to_verify(load_scene(SCENE), "dem", LEVEL) == [None]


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
