"""The trade-off report (powderbench/tradeoff/report.py, analysis.py) written end to end from
SYNTHETIC rung results: no solver runs, so CI catches a crash in the report or the analysis
(one reached main before: an undefined figure helper crashed `--report-only`).

Each rung gets a run.json and a timeseries.csv whose mass falls linearly at a known rate
R(h) = R_inf (1 + C h^p). Eq 39 (a straight-line fit) returns that rate exactly, so the
three-rung Richardson extrapolation must recover p and R_inf (Roache 1998; Celik et al.
2008, J. Fluids Eng. 130, 078001): on exact power-law data to round-off, and the
tolerances below (0.05 on p, 0.5% on R_inf) are the brief's, far looser than that.

Every test also checks that nothing is read from the real results/ folder: the report must
honour its `root` (a long sweep may be writing results/ while CI runs).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from powderbench.paths import RESULTS
from powderbench.runs import RunRecord, write_timeseries
from powderbench.runs.record import results_under
from powderbench.scenes import load_scene, scene_hash
from powderbench.tradeoff import analysis
from powderbench.tradeoff.report import write_report
from powderbench.tradeoff.rungs import ENGINES, representative_h, rungs

SCENE = "conical_hopper"
N_POINTS = 200            # output times per run
DELAY_S = 0.05            # the orifice opens after this (a start-up before Eq 39's onset)
CELLS_COARSEST = 400      # continuum: N_i = N_0 (h_0 / h_i)^2, rounded
PARTICLES_FULL = 5700     # DEM particles at fill fraction 1
#: the synthetic rate law of each engine: R(h) = R_inf (1 + C h^p); continuum h in m (the
#: representative cell size), DEM h = 1 / fill. C h^p stays below 0.2 on every rung, so
#: GCI_32 / (r^p GCI_21) = f1 / f2 is within gci.ASYMPTOTIC_TOLERANCE of 1.
LAW = {"continuum": dict(r_inf=0.150, c=2.0e4, p=2.0),
       "dem": dict(r_inf=0.156, c=0.02, p=1.0)}


def law_rate(engine: str, index: int, h: float) -> float:
    """The rate of rung `index` (0 = coarsest) at refinement h: the power law LAW."""
    k = LAW[engine]
    return k["r_inf"] * (1.0 + k["c"] * h ** k["p"])


# --------------------------------------------------------------------------- helpers
def write_ladder(root: Path, scene, engine: str, rate=law_rate, skip=()) -> dict[str, float]:
    """Write results/<scene>/<engine>/ladder<i>/{run.json, timeseries.csv} for every rung
    of `engine` (none for the indices in `skip`: a rung that never ran).

    The analysis takes the continuum's h from the real cell counts (rungs.representative_h),
    so the counts are the nominal ratio squared, rounded, and the rate is computed at the h
    the analysis will compute from them. run.json carries the rung's own scene hash, else
    the analysis calls the rung stale. Returns {level name: rate written}."""
    rs = rungs(scene, engine)
    if engine == "continuum":
        cells = [round(CELLS_COARSEST * (rs[0].value / r.value) ** 2) for r in rs]
        hs = representative_h([(r.value, n) for r, n in zip(rs, cells)])
        sizes = dict(cells=cells, particles=[None] * len(rs))
    else:
        hs = [r.h for r in rs]
        sizes = dict(cells=[None] * len(rs),
                     particles=[round(PARTICLES_FULL * r.level.dem.fill_fraction) for r in rs])
    written = {}
    for i, (r, h) in enumerate(zip(rs, hs)):
        if i in skip:
            continue
        t_end = r.level.simulated_time_s
        size = sizes["cells"][i] or sizes["particles"][i]
        directory = root / SCENE / engine / r.level_name
        written[r.level_name] = rate(engine, i, h)
        write_timeseries(directory, draining_series(scene, engine, t_end, written[r.level_name]))
        RunRecord(
            scene=r.scene_name, scene_hash=scene_hash(r.scene), engine=engine,
            engine_version="synthetic", level=r.level_name, code_hash="synthetic",
            status="complete", cells=sizes["cells"][i], particles=sizes["particles"][i],
            # continuum: Courant-limited step, falls with h; DEM: fixed by the contact time
            time_step_s=1e-4 * h / hs[0] if engine == "continuum" else 1e-5,
            steps=N_POINTS, simulated_s=t_end, target_simulated_s=t_end,
            cpu_s=(0.2 if engine == "continuum" else 0.05) * size * t_end,  # ∝ size
            wall_s=1.0).write(directory)
    return written


def draining_series(scene, engine: str, t_end: float, rate_kg_s: float) -> pd.DataFrame:
    """Mass linear in time after DELAY_S, staying above 10% of m0 to the end so Eq 39's
    window (draining period less its first third) is the whole linear part. Every rung
    starts from the scene's fill (not the DEM's reduced one): Eq 39 is a slope only."""
    t = np.linspace(0.0, t_end, N_POINTS)
    m0 = scene.fill.mass_kg
    m = m0 - rate_kg_s * np.clip(t - DELAY_S, 0.0, None)
    assert m[-1] > 0.1 * m0, "synthetic rung drains below 10% of m0: Eq 39's window moves"
    frame = {"t_s": t, "mass_in_domain_kg": m, "mass_out_kg": m0 - m, "bed_height_m": np.nan}
    if engine == "continuum":
        frame["mass_in_hopper_kg"] = m  # the continuum's measured column (metrics.mass_column)
    return pd.DataFrame(frame)


#: continuum rates / R_inf of an oscillating ladder, coarse to fine; its three finest rungs
#: (the ones the GCI uses) are 1.06, 0.97, 1.02: f2 - f1 and f3 - f2 change sign
OSCILLATING = (1.10, 1.06, 0.97, 1.02)


def continuum_rungs() -> int:
    return len(rungs(load_scene(SCENE), "continuum"))


def oscillating(engine: str, index: int, h: float) -> float:
    """A continuum rate that goes down then up on refinement (OSCILLATING, whatever the
    number of rungs the scene's ladder has). DEM keeps its converging law."""
    if engine == "dem":
        return law_rate(engine, index, h)
    return LAW["continuum"]["r_inf"] * OSCILLATING[len(OSCILLATING) - continuum_rungs() + index]


@pytest.fixture
def reads_of_real_results(monkeypatch):
    """Paths under the real results/ the code tried to read: recorded, and answered as if
    absent, so the real folder's contents never shape the test."""
    seen: list[Path] = []
    real_root = RESULTS.resolve()
    read_text, read_csv = Path.read_text, pd.read_csv

    def is_real(p) -> bool:
        try:
            return Path(p).resolve().is_relative_to(real_root)
        except TypeError:
            return False

    def guarded_read_text(self, *a, **k):
        if is_real(self):
            seen.append(Path(self))
            raise FileNotFoundError(self)
        return read_text(self, *a, **k)

    def guarded_read_csv(path, *a, **k):
        if is_real(path):
            seen.append(Path(path))
            raise FileNotFoundError(path)
        return read_csv(path, *a, **k)

    monkeypatch.setattr(Path, "read_text", guarded_read_text)
    monkeypatch.setattr(pd, "read_csv", guarded_read_csv)
    return seen


@pytest.fixture
def scene():
    return load_scene(SCENE)


def report(root: Path, out: Path):
    """write_report on the synthetic root, with run_dir() moved there too (the standard-run
    fallback of the full-size projection); returns the md text, the html text and results."""
    with results_under(root):
        paths, results = write_report(scenes=[SCENE], root=root, out=out)
    assert sorted(p.name for p in paths) == ["tradeoff.html", "tradeoff.md"]
    for p in paths:
        assert p.exists() and p.stat().st_size > 0, p
    return (out / "tradeoff.md").read_text(), (out / "tradeoff.html").read_text(), results


def gci_row(md: str, engine: str, metric: str = "discharge rate (Eq 39)") -> str:
    rows = [line for line in md.splitlines()
            if line.startswith(f"| {SCENE} | {engine} | {metric} |")]
    assert len(rows) == 1, f"expected one GCI row for {engine}, got {rows}"
    return rows[0]


# ----------------------------------------------------------------------------- tests
def test_report_from_converging_ladders(tmp_path, scene, reads_of_real_results):
    root, out = tmp_path / "results", tmp_path / "reports"
    rates = {e: write_ladder(root, scene, e) for e in ENGINES}

    results, _, projections = analysis.analyse([SCENE], root)
    (st,) = results
    for engine in ENGINES:
        lad = st.ladders[engine]
        assert [r.status for r in lad.results] == ["complete"] * len(lad.results)
        # Eq 39 on exactly linear mass is the written slope (to fit round-off)
        for r in lad.results:
            assert r.values["rate"] == pytest.approx(rates[engine][r.rung.level_name], rel=1e-9)
        c = lad.convergence["rate"]
        assert c.verdict == "asymptotic", c.reason
        assert c.p == pytest.approx(LAW[engine]["p"], abs=0.05)
        assert c.extrapolated == pytest.approx(LAW[engine]["r_inf"], rel=5e-3)
        assert 0 < c.gci_fine < 0.2
        # the rungs never empty: Eq 40 has no value, so that ladder is "insufficient"
        assert lad.convergence["time_to_empty_s"].verdict == "insufficient"
    # cell counts chosen so that the representative h is the nominal one (4 digits: 1.3333e-3)
    cont = st.ladders["continuum"].results
    assert [r.h for r in cont] == pytest.approx([r.rung.value for r in cont], rel=1e-4)
    assert projections == []   # no hall_in625 / wavy_duct results under the synthetic root

    md, page, results = report(root, out)
    row = gci_row(md, "continuum")
    assert "| asymptotic |" in row and "| 2 |" in row       # observed p printed to 3 digits
    assert "150 g/s" in row                                 # the extrapolated R_inf
    assert "| asymptotic |" in gci_row(md, "dem")
    assert "**Break-even.**" in md and "### Break-even" in md
    assert f"## {SCENE}" in md
    st = results[0]
    assert st.break_even and st.recommendation.startswith(f"{SCENE} (discharge rate")
    assert f"**Recommendation.** {st.recommendation}" in md
    assert "Recommendation." in page and "Grid convergence" in page
    pngs = sorted(p.name for p in (out / "tradeoff_figures").glob("*.png"))
    assert pngs == [f"convergence_{SCENE}.png", f"tradeoff_{SCENE}.png", "tradeoff_scaling.png"]
    for p in (out / "tradeoff_figures").glob("*.png"):
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert f"tradeoff_figures/{p.name}" in md
    assert page.count("<img ") == page.count("<img src='data:image/png;base64,") > 0
    assert reads_of_real_results == [], sorted(set(map(str, reads_of_real_results)))


def test_oscillating_continuum_ladder_has_no_extrapolation(tmp_path, scene, reads_of_real_results):
    """Continuum rates 1.06, 0.97, 1.02 x R_inf coarse to fine: the differences change sign, so
    gci.assess says "oscillatory" with no observed order and no extrapolated value, and the
    report prints "none (oscillatory)" instead of a number."""
    root, out = tmp_path / "results", tmp_path / "reports"
    for e in ENGINES:
        write_ladder(root, scene, e, rate=oscillating)

    md, _, results = report(root, out)
    c = results[0].ladders["continuum"].convergence["rate"]
    assert c.verdict != "asymptotic"
    assert c.verdict == "oscillatory", c.reason
    assert c.p is None and c.extrapolated is None and c.gci_fine is None
    assert results[0].ladders["continuum"].best_estimate("rate") is None
    row = gci_row(md, "continuum")
    assert "| oscillatory |" in row and "| none (oscillatory) |" in row
    assert "differences change sign" in row
    assert "| asymptotic |" in gci_row(md, "dem")           # the other ladder is unaffected
    assert f"**Recommendation.** {results[0].recommendation}" in md
    assert reads_of_real_results == [], sorted(set(map(str, reads_of_real_results)))


def test_missing_rung_is_named_and_insufficient(tmp_path, scene, reads_of_real_results):
    """Only the coarsest and finest continuum rungs ran (the others have no run.json): two
    rungs cannot make a GCI, the ladder is "insufficient" and names the missing rungs; the
    report still writes, the rung rows say missing."""
    n = continuum_rungs()
    root, out = tmp_path / "results", tmp_path / "reports"
    write_ladder(root, scene, "continuum", skip=set(range(1, n - 1)))
    write_ladder(root, scene, "dem")

    md, _, results = report(root, out)
    lad = results[0].ladders["continuum"]
    assert [r.status for r in lad.results] == ["complete"] + ["missing"] * (n - 2) + ["complete"]
    c = lad.convergence["rate"]
    assert c.verdict == "insufficient" and not c.has_estimate
    assert f"2 of {n} rungs" in c.reason and "ladder1: missing" in c.reason
    row = gci_row(md, "continuum")
    assert "| insufficient |" in row and "ladder1: missing" in row
    assert f"missing: no result in results/{SCENE}/continuum/ladder1" in md
    assert "| asymptotic |" in gci_row(md, "dem")
    assert reads_of_real_results == [], sorted(set(map(str, reads_of_real_results)))


def test_analysis_honours_root_without_results_under(tmp_path, scene, reads_of_real_results):
    """analyse(root=...) alone (no results_under) must not read the real results/: neither
    the rungs' ladder.json provenance nor the standard runs the projection falls back to."""
    root = tmp_path / "results"
    for e in ENGINES:
        write_ladder(root, scene, e)
    results, _, projections = analysis.analyse([SCENE], root)
    assert results[0].ladders["continuum"].convergence["rate"].verdict == "asymptotic"
    assert projections == []
    assert reads_of_real_results == [], sorted(set(map(str, reads_of_real_results)))


def test_break_even_names_the_tolerance_where_the_cheaper_engine_changes():
    """A cheap, coarse continuum (10% error for 10 s, 5% for 100 s) against a DEM that is
    better but dearer (2% for 50 s): above 10% the continuum is cheaper by x5, from 2% to
    10% the DEM (x2 at 5%, alone below 5%), so the break-even is 10%, exactly where the
    continuum's coarsest rung meets the tolerance (numbers chosen by hand)."""
    from powderbench.tradeoff.analysis import Point, break_even, break_even_sentence

    def pt(engine, cpu, err):
        return Point(engine, "l", "l", cpu, err, 1.0, "c", "d")

    rows = break_even([pt("continuum", 10, 0.10), pt("continuum", 100, 0.05), pt("dem", 50, 0.02)])
    text = break_even_sentence(rows, "x")
    assert "at error tolerances above 10% continuum is cheaper (by x5 " in text, text
    assert "from 2% to 10% DEM is cheaper (by x2 where both reach it; in part only it reaches)" in text
    assert "Break-even at 10% error" in text and "no rung is better than 2%" in text
