"""The benchmark archive (powderbench/runs/archive.py, provenance.py): content-based code
hashes, run.json provenance, which run a reader takes, copying runs in, decimation and the
size budget. Everything is written below tmp_path (archive_under, a results root of the
test's own): nothing here reads or writes the checkout's results/ or benchmarks/, except
the size-budget test, which only measures benchmarks/."""
from __future__ import annotations

import json
import math
import os
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from powderbench import engines
from powderbench.comparisons import collect, metrics
from powderbench.continuum import runner as continuum_runner
from powderbench.dem import runner as dem_runner
from powderbench.paths import REPO
from powderbench.runs import RunRecord, archive, provenance, write_timeseries
from powderbench.scenes import load_scene, scene_hash

SCENE = "conical_hopper"


# ---------------------------------------------------------------------- code hashes
@pytest.fixture
def repo_copy(tmp_path) -> Path:
    """The sources both engines hash, copied into a folder of the test's own, with a
    stand-in solver binary below build/bin (the real tree is never edited)."""
    dst = tmp_path / "repo"
    skip = shutil.ignore_patterns("__pycache__", "lnInclude", "linux64*")
    shutil.copytree(REPO / "powderbench", dst / "powderbench", ignore=skip)
    shutil.copytree(REPO / "openfoam", dst / "openfoam", ignore=skip)
    shutil.copytree(REPO / "scripts", dst / "scripts")
    (dst / "build" / "bin").mkdir(parents=True)
    (dst / "build" / "bin" / "twoPhaseEulerFoam").write_bytes(b"\x7fELF stand-in")
    return dst


def test_code_hash_is_the_same_in_another_folder(repo_copy):
    for engine in ("continuum", "dem"):
        assert provenance.engine_code_hash(engine, repo_copy) == provenance.engine_code_hash(engine)


def test_runners_hash_through_provenance():
    assert continuum_runner.code_hash() == provenance.engine_code_hash("continuum")
    assert dem_runner.code_hash() == provenance.engine_code_hash("dem")


def test_binary_mtime_changes_no_hash(repo_copy):
    before = {e: provenance.engine_code_hash(e, repo_copy) for e in ("continuum", "dem")}
    binary = repo_copy / "build" / "bin" / "twoPhaseEulerFoam"
    os.utime(binary, (1e9, 1e9))
    binary.write_bytes(b"\x7fELF rebuilt")
    for c in (repo_copy / "openfoam").rglob("*.C"):
        os.utime(c, (2e9, 2e9))          # touched, not changed
    assert {e: provenance.engine_code_hash(e, repo_copy) for e in before} == before


@pytest.mark.parametrize("engine, source", [
    ("continuum", "openfoam/src/powderbenchGranular/powderbenchGranular.C"),
    ("continuum", "openfoam/src/powderbenchGranular/Make/files"),
    ("dem", "powderbench/dem/deck.py")])
def test_a_source_change_marks_only_its_engine(repo_copy, engine, source):
    before = {e: provenance.engine_code_hash(e, repo_copy) for e in ("continuum", "dem")}
    path = repo_copy / source
    path.write_text(path.read_text() + "\n// changed\n")
    other = "dem" if engine == "continuum" else "continuum"
    assert provenance.engine_code_hash(engine, repo_copy) != before[engine]
    assert provenance.engine_code_hash(other, repo_copy) == before[other]


def test_archive_code_changes_no_hash(repo_copy):
    before = {e: provenance.engine_code_hash(e, repo_copy) for e in ("continuum", "dem")}
    module = repo_copy / "powderbench" / "runs" / "archive.py"
    module.write_text(module.read_text() + "\n# changed\n")
    assert {e: provenance.engine_code_hash(e, repo_copy) for e in before} == before


# ----------------------------------------------------------------------- run.json
def _record(**kw) -> RunRecord:
    scene = load_scene(SCENE)
    base = dict(scene=SCENE, scene_hash=scene_hash(scene), engine="dem", engine_version="test",
                level="smoke", code_hash=archive.current_code_hash("dem"), status="complete",
                particles=100, steps=10, simulated_s=0.1, cpu_s=1.0)
    base.update(kw)
    return RunRecord(**base)


def test_new_run_json_carries_provenance(tmp_path):
    _record().write(tmp_path)
    data = json.loads((tmp_path / "run.json").read_text())
    assert data["schema_version"] == provenance.SCHEMA_VERSION == 3
    assert data["commit"] and data["tree_clean"] in (True, False)
    assert data["machine"]["cores"] == os.cpu_count() and data["machine"]["cpu_model"]
    assert set(data["packages"]) == {"liggghts", "openmpi-bin"}
    assert data["scene_file_hash"] == scene_hash(load_scene(SCENE))
    assert data["started_utc"] <= data["ended_utc"]          # ISO 8601 UTC sorts as time


def test_old_run_json_stays_readable(tmp_path):
    old = {k: v for k, v in json.loads(json.dumps(_record().__dict__)).items()
           if k not in ("schema_version", "commit", "tree_clean", "scene_file_hash", "packages",
                        "machine", "started_utc", "ended_utc", "archive")}
    (tmp_path / "run.json").write_text(json.dumps(old))
    rec = RunRecord.read(tmp_path)
    assert rec.schema_version == 1 and rec.commit == "" and rec.tree_clean is None
    # without the scene file's hash its own scene hash decides: the current scene's here
    assert archive.currency(rec) == ""
    rec.scene_hash = "0000000000000000"
    assert "no scene-file hash" in archive.currency(rec)


# ----------------------------------------------------------------- which run
def _put(root: Path, rec: RunRecord, rows: int = 50) -> Path:
    d = root / rec.scene / rec.engine / rec.level / (rec.variant or "")
    t = np.linspace(0.0, 1.0, rows)
    write_timeseries(d, pd.DataFrame({"t_s": t, "mass_in_domain_kg": 1 - 0.5 * t,
                                      "mass_out_kg": 0.5 * t}))
    rec.write(d, stamp=False)
    return d


def _stamped(**kw) -> RunRecord:
    rec = _record(**kw)
    provenance.stamp(rec)
    rec.tree_clean = True
    rec.ended_utc = "2025-01-02T03:04:05Z"
    return rec


def test_pick_prefers_current_results_then_current_archive(tmp_path):
    results, stored = tmp_path / "results", tmp_path / "benchmarks"
    here = _put(results, _stamped())
    there = _put(stored, _stamped(commit="abc1234"))
    assert archive.pick(here, there) == archive.Pick(here, "run")
    _put(results, _stamped(code_hash="older"))               # results/ of other code
    assert archive.pick(here, there) == archive.Pick(there, "archive")
    _put(results, _stamped(status="failed"))                 # a failed rerun
    assert archive.pick(here, there) == archive.Pick(there, "archive")


def test_stale_archived_run_is_named_never_mixed_in(tmp_path):
    results, stored = tmp_path / "results", tmp_path / "benchmarks"
    there = _put(stored, _stamped(code_hash="older", commit="abc1234"))
    choice = archive.pick(results / SCENE / "dem" / "smoke", there)
    assert choice.directory == there and choice.origin == "archive"
    assert "dem code changed" in choice.stale and "abc1234" in choice.stale
    assert "2025-01-02 03:04:05 UTC" in choice.stale
    with archive.archive_under(stored):
        run = next(r for r in collect.find_runs("smoke", [SCENE], results) if r.engine == "dem")
    assert run.status == "stale" and run.origin == "archive"


def test_report_rows_say_where_each_number_comes_from(tmp_path):
    results, stored = tmp_path / "results", tmp_path / "benchmarks"
    _put(stored, _stamped(commit="abc1234"))
    _put(results, _stamped(commit="def5678", engine="continuum", cells=10,
                           code_hash=archive.current_code_hash("continuum")))
    with archive.archive_under(stored):
        frame = collect.summary_frame("smoke", [SCENE], results)
    by = frame.set_index("engine")
    assert by.loc["dem", "source"] == "archive" and by.loc["dem", "run_commit"] == "abc1234"
    assert by.loc["dem", "run_date"] == "2025-01-02 03:04:05 UTC"
    assert by.loc["continuum", "source"] == "run" and by.loc["continuum", "run_commit"] == "def5678"
    assert by.loc["dem", "status"] == "complete"


def test_a_results_root_of_its_own_sees_no_archive(tmp_path):
    assert archive.for_results(tmp_path / "results") is None


def test_runner_reuse_copies_an_accepted_archived_run(tmp_path, monkeypatch):
    results, stored = tmp_path / "results", tmp_path / "benchmarks"
    monkeypatch.setattr(archive, "RESULTS", results)
    there = _put(stored, _stamped(commit="abc1234"))
    out = results / SCENE / "dem" / "smoke"
    with archive.archive_under(stored):
        assert archive.reuse(out, lambda rec: False) is None
        assert archive.reuse(tmp_path / "elsewhere" / SCENE / "dem" / "smoke", lambda rec: True) is None
        rec = archive.reuse(out, lambda rec: rec.commit == "abc1234")
    assert rec is not None and rec.commit == "abc1234"
    assert (out / "timeseries.csv").read_bytes() == (there / "timeseries.csv").read_bytes()
    assert RunRecord.read(out).commit == "abc1234"


# ------------------------------------------------------------------- copying in
@pytest.mark.parametrize("status", ["failed", "interrupted", "refused", "running"])
def test_incomplete_runs_are_refused(tmp_path, status):
    d = _put(tmp_path / "results", _stamped(status=status, message="boom"))
    with archive.archive_under(tmp_path / "benchmarks"):
        o = archive.archive_run(d, tmp_path / "results")
    assert o.action == "refused" and f"status {status}" in o.why
    assert not (tmp_path / "benchmarks").exists()


def test_dirty_and_stale_runs_are_refused_unless_allowed(tmp_path):
    results = tmp_path / "results"
    with archive.archive_under(tmp_path / "benchmarks") as stored:
        rec = _stamped()
        rec.tree_clean = False
        d = _put(results, rec)
        assert "dirty" in archive.archive_run(d, results).why
        o = archive.archive_run(d, results, allow_dirty=True)
        assert o.action == "archived"
        assert RunRecord.read(o.destination).archive["allow_dirty"] is True
        d = _put(results, _stamped(code_hash="older"))
        assert "stale" in archive.archive_run(d, results).why
        d = _put(results, _stamped())
        o = archive.archive_run(d, results)
        kept = RunRecord.read(o.destination)
        assert o.action == "archived" and kept.archive["allow_dirty"] is False
        assert kept.archive["source"] == f"results/{SCENE}/dem/smoke"
        assert kept.ended_utc == "2025-01-02T03:04:05Z"        # the run's, not the copy's
        assert archive.archive_run(d, results).action == "unchanged"
        assert sorted(p.name for p in o.destination.iterdir()) == ["run.json", "timeseries.csv"]
        assert o.destination == stored / SCENE / "dem" / "smoke"


# ------------------------------------------------------------------ decimation
def _draining(rows: int) -> pd.DataFrame:
    """A hopper draining from 1 kg: a quadratic start-up over 0.1 s, then 0.8 kg/s with
    1e-4 kg noise, to empty near 1.3 s; run to 1.5 s."""
    rng = np.random.default_rng(1)
    t = np.linspace(0.0, 1.5, rows)
    out = np.where(t < 0.1, 0.8 * t ** 2 / 0.2, 0.8 * (t - 0.05))
    m = np.clip(1.0 - out, 0.0, None) + rng.normal(0.0, 1e-4, rows) * (out < 1.0)
    return pd.DataFrame({"t_s": t, "mass_in_domain_kg": np.clip(m, 0.0, None),
                         "mass_out_kg": 1.0 - np.clip(m, 0.0, None)})


def test_decimation_keeps_ends_and_row_budget():
    full = _draining(5000)
    kept = archive.decimate(full)
    assert len(kept) <= archive.MAX_ROWS
    assert kept.t_s.iloc[0] == full.t_s.iloc[0] and kept.t_s.iloc[-1] == full.t_s.iloc[-1]
    small = _draining(300)
    assert archive.decimate(small) is small                   # within budget: untouched


def test_decimated_series_keeps_eq39_and_eq40():
    """Eq 39 and Eq 40 each to 0.1% of their values, on 5000 rows cut to 400 (measured:
    1.6e-5 and 9.2e-5)."""
    full = _draining(5000)
    kept = archive.decimate(full)
    r_full, r_kept = metrics.discharge_rate(full), metrics.discharge_rate(kept)
    assert r_kept.rate_kg_s == pytest.approx(r_full.rate_kg_s, rel=1e-3)
    assert r_full.rate_kg_s == pytest.approx(0.8, rel=1e-2)
    t_full, t_kept = metrics.time_to_empty_s(full), metrics.time_to_empty_s(kept)
    assert math.isfinite(t_full) and t_kept == pytest.approx(t_full, rel=1e-3)


def test_a_column_on_its_own_times_keeps_its_rows():
    """The continuum writes bed heights at other times than the masses (an outer merge):
    each column is decimated on its own samples, so the whole-cycle bed mean survives to
    0.1% (measured: 1.6e-6) and its spread to 5% (measured: 1.6%)."""
    full = _draining(5000)
    bed_t = np.linspace(0.0, 1.5, 1200) + 1e-4
    bed = pd.DataFrame({"t_s": bed_t, "bed_height_m": 0.02 + 0.002 * np.sin(2 * np.pi * 20 * bed_t)})
    merged = full.merge(bed, on="t_s", how="outer").sort_values("t_s").reset_index(drop=True)
    kept = archive.decimate(merged)
    assert kept.bed_height_m.notna().sum() <= archive.MAX_ROWS
    assert kept.mass_in_domain_kg.notna().sum() <= archive.MAX_ROWS
    a = metrics.bed_height_over_cycles(merged, 20.0)
    b = metrics.bed_height_over_cycles(kept, 20.0)
    assert b.mean_m == pytest.approx(a.mean_m, rel=1e-3)
    assert b.std_m == pytest.approx(a.std_m, rel=5e-2)


# ----------------------------------------------------------------- the real archive
def test_archive_stays_within_its_size_budget():
    size = archive.size_bytes(archive.ARCHIVE)
    assert size <= archive.BUDGET_BYTES, f"benchmarks/ is {size / 1e6:.2f} MB, over 20 MB"


def test_archive_holds_only_small_outputs():
    if not archive.ARCHIVE.exists():
        pytest.skip("no benchmarks/ yet")
    names = {p.name for p in archive.ARCHIVE.rglob("*") if p.is_file()}
    assert names <= set(archive.ARCHIVED_FILES) | {"README.md"}, names
    for run_json in archive.ARCHIVE.rglob("run.json"):
        rec = RunRecord.read(run_json.parent)
        assert rec.complete and rec.schema_version >= 2 and rec.commit and rec.archive
        assert rec.tree_clean is True or rec.archive["allow_dirty"] is True


def test_a_ladder_rung_is_read_from_the_archive_with_its_commit(tmp_path):
    from powderbench.tradeoff import analysis
    from powderbench.tradeoff.rungs import rungs
    rung = rungs(load_scene(SCENE), "dem")[0]
    results, stored = tmp_path / "results", tmp_path / "benchmarks"
    _put(stored, _stamped(level=rung.level_name, scene_hash=scene_hash(rung.scene), commit="abc1234"))
    with archive.archive_under(stored):
        got = analysis.read_rung(rung, results)
        assert (got.status, got.source, got.commit) == ("complete", "archive", "abc1234")
        assert got.date == "2025-01-02 03:04:05 UTC"
        _put(stored, _stamped(level=rung.level_name, scene_hash="other", commit="abc1234"))
        got = analysis.read_rung(rung, results)
        assert got.status == "stale" and "scene changed" in got.message


def test_every_run_a_scene_asks_for_is_listed_missing_until_made(tmp_path):
    """A scene's own variants (the runner's names, engines.variant_names) that neither
    results/ nor the archive holds are 'missing' runs; a study's run at the same level does
    not stand in for them."""
    results, stored = tmp_path / "results", tmp_path / "benchmarks"
    bed = load_scene("vibrated_bed")
    asked = engines.variant_names("dem", bed)
    assert asked == ["frequency_Hz_20.1", "frequency_Hz_25", "frequency_Hz_30", "frequency_Hz_37.1"]
    _put(results, _stamped(scene="vibrated_bed", scene_hash=scene_hash(bed), variant=asked[0]))
    _put(stored, _stamped(scene="vibrated_bed", scene_hash=scene_hash(bed),
                          variant="frequency_Hz_37.1+diameter_scale_2"))
    with archive.archive_under(stored):
        runs = [r for r in collect.find_runs("smoke", ["vibrated_bed"], results) if r.engine == "dem"]
    status = {r.variant: r.status for r in runs}
    assert status == {asked[0]: "complete", asked[1]: "missing", asked[2]: "missing",
                      asked[3]: "missing", "frequency_Hz_37.1+diameter_scale_2": "complete"}
    assert len(engines.variant_names("continuum", bed)) == 8   # 4 frequencies x 2 representations


def test_report_keeps_study_runs_out_of_the_scene_table(tmp_path):
    from powderbench.comparisons import report
    results, stored = tmp_path / "results", tmp_path / "benchmarks"
    _put(results, _stamped())
    _put(results, _stamped(variant="orifice_radius_m_0.009"))
    with archive.archive_under(stored):
        report.write_report("smoke", [SCENE], root=results, out=tmp_path / "reports")
    md = (tmp_path / "reports" / "report-smoke.md").read_text()
    summary, others = md.split("## Other runs at this level")
    others = others.split("## Cost")[0]
    assert "orifice_radius_m_0.009" not in summary and "orifice_radius_m_0.009" in others
    assert "1 other run at this level" in md
    assert f"**{SCENE} continuum: missing**" in summary


def test_every_registered_engine_can_be_archived(tmp_path):
    results = tmp_path / "results"
    for engine in engines.NAMES:
        _put(results, _stamped(engine=engine, code_hash=archive.current_code_hash(engine)))
    found = {p.relative_to(results).parts[1] for p in archive.runs_below(results)}
    assert found == set(engines.NAMES)


def test_a_run_of_the_current_variant_is_current_without_a_file_hash():
    # a run that could not record its scene file's hash (its process held an older schema
    # while the file gained a key) is still current when its own scene hash is the hash of
    # the variant the shipped scene builds now; any other scene hash is stale
    from powderbench import engines
    from powderbench.runs import RunRecord, archive
    from powderbench.scenes import load_scene, scene_hash
    scene = load_scene("vibrated_bed")
    name, variant_scene = engines.get("dem").variant_scenes(scene)[0]
    rec = RunRecord(scene="vibrated_bed", scene_hash=scene_hash(variant_scene), engine="dem",
                    engine_version="test", level="standard",
                    code_hash=engines.get("dem").code_hash(), variant=name, status="complete")
    rec.scene_file_hash = None
    assert archive.currency(rec) == ""
    rec.scene_hash = "0000000000000000"
    assert "no scene-file hash" in archive.currency(rec)


# ------------------------------------------------------------------- part runs
def test_a_part_run_is_archived_by_its_code_alone_and_as_it_finishes(tmp_path, monkeypatch):
    """A part (powderbench part) has no scene file: its run is current while its engine's
    code is (the part runner checks its inputs hash on reuse), stale once that code is
    not; `--archive` (part/archiving.py) archives a complete run of results/ as it
    finishes and leaves one of another results root, or an unfinished one, alone."""
    from powderbench.part.archiving import archive_done
    from powderbench.part.run import PartRun
    results, stored = tmp_path / "results", tmp_path / "benchmarks"
    monkeypatch.setattr(archive, "RESULTS", results)
    monkeypatch.setattr("powderbench.part.archiving.RESULTS", results)
    part = dict(scene="part-lattice", scene_hash="inputs-key", variant="still-0123abcd")
    assert archive.currency(_stamped(**part)) == ""
    assert "dem code changed" in archive.currency(_stamped(code_hash="older", **part))
    done = _put(results, _stamped(**part))
    elsewhere = _put(tmp_path / "own-root", _stamped(**part))
    running = _put(results, _stamped(status="running", **{**part, "variant": "other-4567cdef"}))
    with archive.archive_under(stored):
        said = archive_done(PartRun(RunRecord.read(done), done, pd.DataFrame()))
        assert said.startswith("archived ") and said.endswith("still-0123abcd")
        assert (stored / "part-lattice" / "dem" / "smoke" / "still-0123abcd" / "run.json").is_file()
        assert archive_done(PartRun(RunRecord.read(elsewhere), elsewhere, pd.DataFrame())) == ""
        assert archive_done(PartRun(RunRecord.read(running), running, pd.DataFrame())) == ""
        assert archive_done(PartRun(RunRecord.read(done), done, pd.DataFrame())).startswith("unchanged")
