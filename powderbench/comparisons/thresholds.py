"""Regression thresholds at the smoke level.

tests/compare/thresholds_smoke.toml lists, per scene, engine, case (variant) and metric,
the expected value, its tolerance and where the value came from. `make test` checks the
smoke results against it (tests/compare/test_thresholds.py) and fails with a table of every
metric outside its band; `make rebaseline` rewrites it from fresh smoke runs and prints the
old and new values side by side, so an intended change is one reviewed commit.

Metrics (all exist at smoke, where a hopper has rarely drained enough for Eq 39):
- drained_fraction   hoppers: 1 - m_end/m0 above the orifice. A discharge rate 10% off
                     moves it 10%.
- rate_kg_s          Eq 39, where the smoke run already has a pseudo-steady window
                     (kg/s, or kg/s per m of depth for plane scenes).
- bed_mean_m         vibrated bed: the whole-cycle mean bed height; bed_median_m: median.
- mass_balance_error the run's |m_domain + m_out - m0| / m0: an upper limit (1e-3, the
                     continuum runner's own limit), not a band.
- size               cells (continuum) or particles (DEM): exact.
- steps              time steps; simulated_s: the simulated time reached.
Costs (wall, CPU, memory) are not thresholded: they depend on the machine and its load.

Tolerances are each engine's own (Engine.tolerances, absolute_tolerance): the engines are
deterministic on one machine (the same binary, inputs and rank count give the same
numbers), so the bands only have to absorb a different CPU or libm changing rounding,
which granular flow amplifies over a run: 3% for the continuum's flow metrics and 2% for
its bed heights; 5% (flow) and 3% (bed) for the DEM; every band stays below the 10% a real
change in the discharge rate would move them, and tests/compare proves such a change is
caught. Absolute floors keep near-zero values (nothing drained yet) from demanding exact
zeros: 1e-5 of the fill for the continuum, two particles' worth for the DEM. The analytic
engine's closed-form numbers get floating-point bands.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import tomllib
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from .. import engines
from ..engines import MASS_BALANCE_LIMIT
from ..paths import REPO, RESULTS, shown
from ..runs import provenance
from ..scenes import shipped_scenes
from . import collect

LEVEL = "smoke"
THRESHOLDS = REPO / "tests" / "compare" / "thresholds_smoke.toml"

#: the thresholded metrics; each engine's tolerances are its Engine.tolerances
METRICS = ("drained_fraction", "rate_kg_s", "bed_mean_m", "bed_median_m", "mass_balance_error",
           "size", "steps", "simulated_s")
WHY = {
    "drained_fraction": "share of the fill out of the hopper at the end of the smoke run; moves with the discharge rate",
    "rate_kg_s": "Eq 39 pseudo-steady discharge rate",
    "bed_mean_m": "bed height, time-weighted mean over whole vibration cycles",
    "bed_median_m": "bed height, median of the run's samples",
    "mass_balance_error": f"upper limit {MASS_BALANCE_LIMIT:g} (the continuum runner's own)",
    "size": "cells or particles, exact: a changed mesh or fill is a changed benchmark",
    "steps": "time steps taken",
    "simulated_s": "simulated time reached",
}
ROW_COLUMN = {"rate_kg_s": "rate"}


@dataclass
class Threshold:
    scene: str
    engine: str
    variant: str
    metric: str
    expected: float
    rel_tol: float
    abs_tol: float
    kind: str          # "band": |value - expected| <= max(rel_tol |expected|, abs_tol); "max": value <= expected
    source: str
    why: str = ""

    @property
    def key(self) -> tuple[str, str, str, str]:
        return (self.scene, self.engine, self.variant, self.metric)

    def tolerance(self) -> float:
        return max(self.rel_tol * abs(self.expected), self.abs_tol)

    def band(self) -> str:
        if self.kind == "max":
            return f"<= {self.expected:.4g}"
        return f"{self.expected:.6g} ± {self.tolerance():.3g}"


@dataclass
class Check:
    threshold: Threshold
    value: float | None
    ok: bool
    problem: str = ""

    @property
    def deviation(self) -> float:
        t = self.threshold
        if self.value is None or not math.isfinite(self.value) or t.kind == "max" or not t.expected:
            return math.nan
        return (self.value - t.expected) / abs(t.expected)


def _value(metric: str, row: dict) -> float:
    v = row.get(ROW_COLUMN.get(metric, metric))
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


def metrics_of(row: dict) -> dict[str, float]:
    """The thresholded metrics a complete smoke run has (NaN ones are left out)."""
    out = {}
    for metric in METRICS:
        v = _value(metric, row)
        if math.isfinite(v):
            out[metric] = v
    return out


def _rows(root: Path, scenes: list[str] | None = None) -> dict[tuple[str, str, str], dict]:
    frame = collect.summary_frame(LEVEL, scenes, root)
    return {(r["scene"], r["engine"], r["variant"]): r for r in frame.to_dict("records")}


def cpu_model() -> str:
    return provenance.machine()["cpu_model"]


def baseline(root: Path = RESULTS, scenes: list[str] | None = None) -> tuple[list[Threshold], list[str]]:
    """Thresholds from the smoke results under root; and the runs that could not be used."""
    out, skipped = [], []
    for (scene, engine, variant), row in sorted(_rows(root, scenes).items()):
        where = f"{scene}/{engine}/{LEVEL}" + (f"/{variant}" if variant else "")
        if row.get("own") is False:
            skipped.append(f"{where}: not one of the scene's own cases (a --set variant)")
            continue
        if row["status"] != "complete":
            skipped.append(f"{where}: {row['status']}, not complete ({row.get('message', '')})")
            continue
        # the checkout's own path is machine-specific: sources name paths inside the repo
        version = str(row.get("engine_version", "")).replace(f"{REPO}/", "")
        # when and where the file was rebaselined is stated once, in its header (dump)
        source = (f"results/{where}/run.json, {version}, code {row.get('code_hash', '')}, "
                  f"{row.get('mpi_ranks', 1)} rank(s), run {row.get('written', '')}")
        out += thresholds_from(row, source)
    return out, skipped


def thresholds_from(row: dict, source: str) -> list[Threshold]:
    """The thresholds a complete run's summary row sets (its values as the expected ones,
    with the engine's tolerances and absolute floors)."""
    engine = engines.get(row["engine"])
    out = []
    for metric, value in metrics_of(row).items():
        if metric not in engine.tolerances:
            continue
        rel, kind = engine.tolerances[metric]
        expected = MASS_BALANCE_LIMIT if kind == "max" else value
        why = WHY[metric] + (f"; baseline value {value:.3g}" if kind == "max" else "")
        out.append(Threshold(row["scene"], engine.name, row["variant"], metric, expected, rel,
                             engine.absolute_tolerance(metric, row), kind, source, why))
    return out


def load(path: Path = THRESHOLDS) -> list[Threshold]:
    data = tomllib.loads(path.read_text())
    return [Threshold(**{k: t.get(k, "") for k in Threshold.__dataclass_fields__}) for t in data.get("threshold", [])]


def _toml_value(v) -> str:
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=False)
    if isinstance(v, float):
        return repr(v) if math.isfinite(v) else ("inf" if v > 0 else "-inf") if math.isinf(v) else "nan"
    return str(v)


def dump(thresholds: list[Threshold], path: Path = THRESHOLDS) -> None:
    st = collect.stamp(LEVEL)
    head = [f"# Regression thresholds at the {LEVEL} level: written by `make rebaseline`",
            "# (powderbench/comparisons/thresholds.py), checked by `make test`",
            "# (tests/compare/test_thresholds.py). Edit by rebaselining, not by hand.",
            f"# Rebaselined at commit {st.commit} on {st.date}, {cpu_model()}.",
            "# band: |value - expected| <= max(rel_tol |expected|, abs_tol); max: value <= expected.",
            "# Why these metrics and tolerances: see the docstring of thresholds.py.", ""]
    body = []
    for t in thresholds:
        body.append("[[threshold]]")
        for k in Threshold.__dataclass_fields__:
            body.append(f"{k} = {_toml_value(getattr(t, k))}")
        body.append("")
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".toml.tmp")
    tmp.write_text("\n".join(head + body))
    tmp.replace(path)


def check(thresholds: list[Threshold], root: Path = RESULTS) -> list[Check]:
    """Every threshold against the current smoke results under root."""
    scenes = sorted({t.scene for t in thresholds})
    known = {p.stem for p in shipped_scenes()}
    rows = _rows(root, [s for s in scenes if s in known] or None)
    checks = []
    for t in thresholds:
        row = rows.get((t.scene, t.engine, t.variant))
        checks.append(check_row(t, row) if row is not None else
                      Check(t, None, False, "no such run at smoke"))
    return checks


def check_row(t: Threshold, row: dict) -> Check:
    """One threshold against one run's summary row."""
    if row["status"] != "complete":
        return Check(t, None, False, f"run {row['status']}: {str(row.get('message', ''))[:160]}")
    v = _value(t.metric, row)
    if not math.isfinite(v):
        return Check(t, None, False, "metric missing from the run")
    ok = v <= t.expected if t.kind == "max" else abs(v - t.expected) <= t.tolerance()
    return Check(t, v, ok, "" if ok else "outside its band")


def format_checks(checks: list[Check]) -> str:
    rows = [{"scene": c.threshold.scene, "engine": c.threshold.engine, "case": c.threshold.variant or "–",
             "metric": c.threshold.metric, "expected": c.threshold.band(),
             "value": "–" if c.value is None else f"{c.value:.6g}",
             "deviation": "–" if not math.isfinite(c.deviation) else f"{100 * c.deviation:+.2f}%",
             "result": "ok" if c.ok else f"FAIL: {c.problem}"} for c in checks]
    if not rows:
        return "(no thresholds)"
    return pd.DataFrame(rows).to_string(index=False)


def side_by_side(old: list[Threshold], new: list[Threshold]) -> str:
    o = {t.key: t for t in old}
    n = {t.key: t for t in new}
    rows = []
    for key in sorted(set(o) | set(n)):
        a, b = o.get(key), n.get(key)
        change = math.nan
        if a and b and a.expected:
            change = (b.expected - a.expected) / abs(a.expected)
        rows.append({"scene": key[0], "engine": key[1], "case": key[2] or "–", "metric": key[3],
                     "old": "–" if a is None else f"{a.expected:.6g}",
                     "new": "–" if b is None else f"{b.expected:.6g}",
                     "change": ("added" if a is None else "removed" if b is None else
                                "same" if a.expected == b.expected else f"{100 * change:+.3g}%")})
    return pd.DataFrame(rows).to_string(index=False) if rows else "(none)"


def run_smoke(force: bool = False, np_ranks: int = 1, workers: int = 1) -> None:
    from .orchestrate import plan_jobs, run_jobs
    jobs, _ = plan_jobs(None)
    run_jobs(jobs, LEVEL, np_ranks, force, workers)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m powderbench.comparisons.thresholds",
                                     description="check or rebaseline the smoke thresholds")
    parser.add_argument("action", choices=("check", "rebaseline"), nargs="?", default="check")
    parser.add_argument("--no-run", action="store_true", help="use the smoke results as they are")
    parser.add_argument("--force", action="store_true", help="rerun the smoke scenes first")
    parser.add_argument("--jobs", type=int, default=1)
    parser.add_argument("--file", type=Path, default=THRESHOLDS)
    args = parser.parse_args(argv)
    if not args.no_run:
        run_smoke(args.force, 1, args.jobs)
    if args.action == "check":
        checks = check(load(args.file))
        print(format_checks(checks))
        bad = sum(not c.ok for c in checks)
        print(f"\n{len(checks) - bad} of {len(checks)} thresholds ok" + (f", {bad} FAILED" if bad else ""))
        return 1 if bad else 0
    old = load(args.file) if args.file.exists() else []
    new, skipped = baseline()
    dump(new, args.file)
    print(side_by_side(old, new))
    for s in skipped:
        print(f"not baselined: {s}")
    print(f"\nwrote {shown(args.file)}: "
          f"{len(new)} thresholds; review with `git diff {args.file.name}` and commit it")
    return 0


if __name__ == "__main__":
    sys.exit(main())
