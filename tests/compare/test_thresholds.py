"""Regression thresholds at smoke (issue 6): the committed file against the smoke results.

The smoke runs are the ones the engine tests make (tests/continuum, tests/dem): this module
calls the same `powderbench run ... --level smoke`, which reuses a result whose scene,
level and code are unchanged, so `make test` does not run anything twice. The thresholds
must be able to fail: a copy of real results with the discharge 10% faster, or the bed
10% higher, is caught, while the unchanged copy passes.
"""
import shutil

import pandas as pd
import pytest

from powderbench.comparisons import thresholds as th
from powderbench.paths import REPO, RESULTS
from powderbench.scenes import shipped_scenes

SCENES = [p.stem for p in shipped_scenes()]


@pytest.fixture(scope="module")
def committed():
    assert th.THRESHOLDS.exists(), f"{th.THRESHOLDS} missing: run `make rebaseline` and commit it"
    return th.load()


def test_thresholds_name_no_path_of_the_machine_that_made_them(committed):
    """The file is committed: a source names paths inside the repository only."""
    text = th.THRESHOLDS.read_text()
    assert str(REPO) not in text and "/work/" not in text and "/home/" not in text


def test_thresholds_cover_every_scene_with_its_key_metrics(committed):
    by_scene = {}
    for t in committed:
        by_scene.setdefault((t.scene, t.engine), set()).add(t.metric)
        assert t.source and t.kind in ("band", "max")
        assert t.kind == "max" or t.rel_tol < 0.10, "a band as wide as a 10% change cannot catch it"
    for scene in SCENES:
        metrics = by_scene.get((scene, "continuum"), set())
        assert {"size", "mass_balance_error"} <= metrics, (scene, metrics)
        assert metrics & {"drained_fraction", "bed_mean_m"}, (scene, metrics)


@pytest.mark.solver
def test_smoke_results_are_within_their_thresholds(smoke_results, committed):
    checks = th.check(committed)
    bad = [c for c in checks if not c.ok]
    assert not bad, (f"{len(bad)} of {len(checks)} smoke metrics outside their band "
                     f"(an intended change? `make rebaseline` and commit the file):\n"
                     + th.format_checks(bad))


def _copy_results(tmp_path, scene, engine):
    src = RESULTS / scene / engine / "smoke"
    for run_json in src.rglob("run.json"):
        if "case" in run_json.relative_to(src).parts:
            continue
        dst = tmp_path / run_json.parent.relative_to(RESULTS)
        dst.mkdir(parents=True, exist_ok=True)
        shutil.copy2(run_json, dst / "run.json")
        if (run_json.parent / "timeseries.csv").exists():
            shutil.copy2(run_json.parent / "timeseries.csv", dst / "timeseries.csv")
    return tmp_path / scene / engine / "smoke"


def _pick(committed, metric):
    for t in committed:
        if t.metric == metric and t.engine == "continuum":
            return t
    pytest.fail(f"no continuum threshold on {metric} in {th.THRESHOLDS}")


@pytest.mark.solver
def test_a_discharge_10_percent_faster_is_caught(smoke_results, committed, tmp_path):
    target = _pick(committed, "rate_kg_s")
    mine = [t for t in committed if (t.scene, t.engine) == (target.scene, target.engine)]
    base = _copy_results(tmp_path, target.scene, target.engine)
    assert all(c.ok for c in th.check(mine, root=tmp_path)), "the unchanged copy must pass"
    ts = pd.read_csv(base / "timeseries.csv")
    for col in ("mass_in_hopper_kg", "mass_in_domain_kg"):
        if col in ts:   # the drained mass 10% larger at every time: the rate 10% higher
            m0 = ts[col].dropna().iloc[0]
            ts[col] = m0 - 1.10 * (m0 - ts[col])
    ts.to_csv(base / "timeseries.csv", index=False)
    failed = {c.threshold.metric for c in th.check(mine, root=tmp_path) if not c.ok}
    assert {"rate_kg_s", "drained_fraction"} <= failed, failed
    table = th.format_checks([c for c in th.check(mine, root=tmp_path) if not c.ok])
    assert "rate_kg_s" in table and "+10.00%" in table


@pytest.mark.solver
def test_a_bed_10_percent_higher_is_caught(smoke_results, committed, tmp_path):
    target = _pick(committed, "bed_mean_m")
    mine = [t for t in committed if (t.scene, t.engine, t.variant) == (target.scene, target.engine, target.variant)]
    base = _copy_results(tmp_path, target.scene, target.engine) / target.variant
    ts = pd.read_csv(base / "timeseries.csv")
    ts["bed_height_m"] *= 1.10
    ts.to_csv(base / "timeseries.csv", index=False)
    failed = {c.threshold.metric for c in th.check(mine, root=tmp_path) if not c.ok}
    assert {"bed_mean_m", "bed_median_m"} <= failed, failed


def test_a_missing_or_failed_run_fails_its_thresholds(committed, tmp_path):
    target = _pick(committed, "size")
    (check,) = th.check([target], root=tmp_path)      # empty results tree
    assert not check.ok and ("missing" in check.problem or "no such run" in check.problem)
