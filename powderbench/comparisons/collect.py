"""Finished runs as rows of metrics: reads results/<scene>/<engine>/<level>[/<variant>]/
{run.json, timeseries.csv} and the scene files, nothing else (notes/design.md).

One row per run (variant). Rates are made comparable between engines: kg/s for 3D
scenes; kg/s per metre of depth for plane scenes (the continuum's depth is the scene's,
the DEM's its periodic slab, extra.dem.slab_depth_m). A DEM run with a reduced fill
(extra.dem.reductions 'smaller fill') keeps the orifice, so its rate compares, but its
time to empty does not: it is reported and not compared.
"""
from __future__ import annotations

import datetime as _dt
import math
import re
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from .. import engines
from ..analytic import beverloo
from ..engines import NAMES as ENGINES, variant_names
from ..paths import REPO, RESULTS, shown
from ..runs import RunRecord, archive, provenance, read_timeseries
from ..scenes import Scene, SceneError, load_scene, shipped_scenes
from . import metrics, references, seeds

VIBRATION_MODELS = ("wall_heat_flux", "sinusoidal_gravity")


# ------------------------------------------------------------------------ provenance
@dataclass(frozen=True)
class Stamp:
    level: str
    commit: str
    date: str

    def __str__(self) -> str:
        return f"level {self.level} | commit {self.commit} | {self.date}"


def git_commit(repo: Path = REPO) -> str:
    commit, clean = provenance.git_state(repo)
    return commit + ("+uncommitted" if clean is False else "")


def stamp(level: str) -> Stamp:
    now = _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    return Stamp(level, git_commit(), now)


# ------------------------------------------------------------------------------ runs
@dataclass
class Run:
    scene: str
    engine: str
    level: str
    variant: str | None
    directory: Path
    record: RunRecord | None = None
    ts: pd.DataFrame | None = None
    status: str = "missing"
    message: str = ""
    written: float | None = None        # run.json mtime (epoch s)
    origin: str = "run"                 # "run" (made here) or "archive" (runs/archive.py)

    @property
    def key(self) -> str:
        """The variant without the continuum's vibration-model suffix: what a DEM run of the
        same physical case is called."""
        v = self.variant or ""
        for m in VIBRATION_MODELS:
            v = re.sub(rf"(^|_){m}$", "", v)
        return v


def read_run(directory: Path, scene: str, engine: str, level: str, variant: str | None) -> Run:
    run = Run(scene, engine, level, variant, directory)
    if not (directory / "run.json").exists():
        # never run (or never started): not a failure of anything
        run.message = f"no result in {shown(directory)}"
        return run
    try:
        run.record = RunRecord.read(directory)
        run.written = (directory / "run.json").stat().st_mtime
    except (OSError, ValueError, TypeError) as err:
        run.status, run.message = "failed", f"run.json unreadable: {err}"
        return run
    run.status, run.message = run.record.status, run.record.message
    if run.status == "running":
        run.message = run.message or "not finished (running now, or stopped without a record)"
    try:
        run.ts = read_timeseries(directory)
    except (OSError, pd.errors.ParserError, pd.errors.EmptyDataError) as err:
        if run.status == "complete":
            run.status, run.message = "failed", f"timeseries.csv unreadable: {err}"
    return run


def find_runs(level: str, scenes: list[str] | None = None, root: Path = RESULTS,
              names_of_engines: tuple[str, ...] = ENGINES) -> list[Run]:
    """Every run at `level` below root, or in the archive where root has no current run
    (archive.pick; an archived run of other code or scene is 'stale'); each run the scene
    asks of an engine (engines.variant_names) and neither holds is a 'missing' run; an
    engine with no valid model of the scene gives one 'not applicable' run, with its reason."""
    names = scenes or [p.stem for p in shipped_scenes()]
    stored = archive.for_results(root)
    out = []
    for scene in names:
        asked, unfit = _asked(scene, level)
        for engine in names_of_engines:
            base = root / scene / engine / level
            if engine in unfit:
                out.append(Run(scene, engine, level, None, base, status=engines.NOT_APPLICABLE,
                               message=unfit[engine]))
                continue
            kept = stored / scene / engine / level if stored else None
            found, slots = [], []
            if (base / "run.json").exists() or (kept is not None and (kept / "run.json").exists()):
                slots.append(None)
            slots += sorted(set(archive.variants_in(base)) | set(archive.variants_in(kept)))
            for variant in slots:
                here = base / variant if variant else base
                there = (kept / variant if variant else kept) if kept is not None else None
                choice = archive.pick(here, there)
                run = read_run(choice.directory, scene, engine, level, variant)
                run.origin = choice.origin
                if choice.stale:
                    run.status, run.message = "stale", choice.stale
                found.append(run)
            have = {run.variant or "" for run in found}
            for variant in asked.get(engine, [""] if not found else []):
                if variant not in have:
                    here = base / variant if variant else base
                    found.append(Run(scene, engine, level, variant or None, here, status="missing",
                                     message=f"no result in {shown(here)}"))
            out.extend(found)
    return out


def _asked(scene_name: str, level: str) -> tuple[dict[str, list[str]], dict[str, str]]:
    """({engine: the variant names a shipped scene asks of it at `level`}, {engine: why it
    has no valid model of the scene}); empty for a scene that does not load (its runs are
    still listed) and at a level the scene file does not define (a ladder rung's)."""
    try:
        scene = load_scene(scene_name)
    except (SceneError, FileNotFoundError):
        return {}, {}
    if level not in scene.levels:
        return {}, {}
    unfit = {e: why for e in ENGINES if (why := engines.get(e).not_applicable(scene))}
    return {e: variant_names(e, scene) for e in ENGINES if e not in unfit}, unfit


def levels_present(root: Path = RESULTS) -> list[str]:
    order = {"smoke": 0, "standard": 1, "fine": 2}
    found = set()
    for base in filter(None, (root, archive.for_results(root))):
        found |= {p.parent.name if p.parent.parent.name in ENGINES else p.parent.parent.name
                  for p in base.glob("*/*/*/run.json")} | \
                 {p.parent.parent.name for p in base.glob("*/*/*/*/run.json")
                  if p.parent.parent.parent.name in ENGINES}
    return sorted(found, key=lambda x: (order.get(x, 9), x))


# -------------------------------------------------------------------------- metrics
_SCENES: dict[str, Scene | None] = {}


def scene_of(name: str) -> Scene | None:
    if name not in _SCENES:
        try:
            _SCENES[name] = load_scene(name)
        except SceneError:
            _SCENES[name] = None
    return _SCENES[name]


def _variant_value(variant: str | None, field_name: str) -> float | None:
    m = re.search(rf"(?:^|[_+]){field_name}_(-?[0-9.]+(?:e[-+]?[0-9]+)?)", variant or "")
    return float(m.group(1)) if m else None


def vibration_of(scene: Scene, variant: str | None, record=None) -> tuple[float | None, float | None]:
    """(frequency Hz, amplitude m) of the run's first vibration: as its run.json records
    it, else (runs recorded before run.json carried it) from the variant name
    (frequency_Hz_25, amplitude_m_0, as the runners name sweeps and --set) or the scene."""
    recorded = (record.extra.get("vibration") if record is not None else None)
    if recorded is not None:
        return ((recorded[0]["frequency_Hz"], recorded[0]["amplitude_m"]) if recorded
                else (None, None))
    vib = scene.operations.vibration[0] if scene.operations.vibration else None
    f = _variant_value(variant, "frequency_Hz")
    a = _variant_value(variant, "amplitude_m")
    f = f if f is not None else (vib.frequency_Hz if vib else None)
    a = a if a is not None else (vib.amplitude_m if vib else None)
    return f, a


def own_keys(scene: Scene) -> set[str]:
    """The cases a scene itself asks for (its sweep values, named as the runners name them:
    '<field>_<value>'; '' without a sweep). Runs of other variants (`powderbench run --set`)
    are reported, but left out of cost ratios and thresholds."""
    if scene.sweep is None:
        return {""}
    leaf = scene.sweep.field.rsplit(".", 1)[-1]
    return {f"{leaf}_{v:g}" for v in scene.sweep.values}


def _num(x) -> float:
    try:
        return float(x) if x is not None else math.nan
    except (TypeError, ValueError):
        return math.nan


def run_row(run: Run) -> dict:
    """The metrics of one run (NaN where a metric does not apply or does not exist yet)."""
    scene = scene_of(run.scene)
    rec = run.record
    made_date, made_commit = archive.made_text(rec)
    if not made_date and run.written:
        made_date = _dt.datetime.fromtimestamp(run.written, _dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    row = {"scene": run.scene, "engine": run.engine, "level": run.level,
           "variant": run.variant or "", "key": run.key, "status": run.status,
           "message": run.message, "directory": shown(run.directory),
           "source": run.origin if rec is not None else "", "run_date": made_date,
           "run_commit": made_commit}
    if scene is None:
        return row
    # an engine's "not applicable" stands for every case the scene asks for
    row["own"] = run.key in own_keys(scene) or run.status == engines.NOT_APPLICABLE
    f, a = vibration_of(scene, run.variant, rec)
    engine = engines.get(run.engine)
    row.update(frequency_Hz=f if (f and a) else math.nan,
               gamma=references.gamma(a, f, beverloo.gravity(scene)) if (f and a) else math.nan,
               vibration_model=engine.vibration_model(rec, f) if rec is not None else "",
               rate_unit=references.rate_unit(scene), role=engine.role)
    if rec is None:
        return row
    depth = engine.depth_m(rec, scene) if references.is_plane(scene) else 1.0
    fill_factor = engine.fill_fraction(rec)
    row.update(depth_m=depth, fill_fraction=fill_factor,
               dem_diameter_m=(rec.extra.get("dem") or {}).get("diameter_m", math.nan))
    ts = run.ts
    if ts is not None and len(ts):
        col = metrics.mass_column(ts, metrics.whole_domain(scene))
        rate = metrics.discharge_rate(ts, col) if "discharge" in scene.measure else None
        row.update(rate=rate.rate_kg_s / depth if rate else math.nan,
                   rate_stderr=rate.stderr_kg_s / depth if rate else math.nan,
                   rate_window=f"{rate.t_start_s:.3g}-{rate.t_end_s:.3g} s" if rate else "",
                   rate_points=rate.points if rate else math.nan,
                   rate_column=col)
        halves = metrics.discharge_rate_halves(ts, col) if rate else None
        row.update(rate_first_half=halves.first_kg_s / depth if halves else math.nan,
                   rate_second_half=halves.second_kg_s / depth if halves else math.nan,
                   rate_drift=halves.drift if halves else math.nan)
        if "discharge" in scene.measure or "time_to_empty" in scene.measure:
            row["drained_fraction"] = metrics.drained_fraction(ts, col)
            row["time_to_empty_s"] = metrics.time_to_empty_s(ts, column=col)
            if col != metrics.mass_column(ts):      # the hopper's share, as a second column
                row["drained_fraction_hopper"] = metrics.drained_fraction(ts)
            row["time_to_empty_comparable"] = not fill_factor < 1.0   # NaN: never reduced
        if "bed_height" in scene.measure:
            bed = metrics.bed_height_over_cycles(ts, f if (f and a) else None)
            beds = ts.bed_height_m.dropna()
            row.update(bed_mean_m=bed.mean_m if bed else math.nan,
                       bed_std_m=bed.std_m if bed else math.nan,
                       bed_cycles=bed.cycles if bed else math.nan,
                       bed_rule=bed.rule if bed else "",
                       bed_median_m=float(beds.median()) if len(beds) else math.nan)
        row["mass_balance_max"] = metrics.mass_balance_max(ts)
    cpu, sim = _num(rec.cpu_s), _num(rec.simulated_s)
    per_sim = cpu / sim if sim > 0 else math.nan
    full_cpu, full_rule = engine.full_run(rec, scene)
    row.update(mass_balance_error=_num(rec.mass_balance_error), size=engine.size(rec),
               size_unit=engine.size_unit,
               cells=_num(rec.cells), particles=_num(rec.particles), steps=_num(rec.steps),
               time_step_s=_num(rec.time_step_s), simulated_s=sim,
               target_simulated_s=_num(rec.target_simulated_s), wall_s=_num(rec.wall_s), cpu_s=cpu,
               cpu_per_sim_s=per_sim, throughput=engine.throughput(rec),
               throughput_unit=engine.throughput_unit,
               peak_MiB=_num(rec.peak_memory_MiB), mpi_ranks=rec.mpi_ranks,
               full_run_cpu_s=full_cpu, full_run_rule=full_rule,
               models=", ".join(m["name"] for m in rec.models if m.get("active")),
               engine_version=rec.engine_version, code_hash=rec.code_hash,
               scene_hash=rec.scene_hash,
               written=(_dt.datetime.fromtimestamp(run.written, _dt.timezone.utc)
                        .strftime("%Y-%m-%d %H:%M UTC") if run.written else ""))
    return row


def _add_references(frame: pd.DataFrame) -> pd.DataFrame:
    for col in ("reference", "reference_value", "reference_low", "reference_high", "diff_reference",
                "in_reference_band", "hall_value", "diff_hall"):
        frame[col] = math.nan if col not in ("reference",) else ""
    frame["in_reference_band"] = frame["in_reference_band"].astype(object)
    for i, row in frame.iterrows():
        scene = scene_of(row.scene)
        if scene is None:
            continue
        for ref in references.rate_references(scene):
            rate = row.get("rate", math.nan)
            if ref.name.startswith("Beverloo"):
                frame.loc[i, "reference"] = ref.name
                frame.loc[i, "reference_value"] = ref.value
                frame.loc[i, "reference_low"] = ref.low
                frame.loc[i, "reference_high"] = ref.high
                frame.loc[i, "diff_reference"] = ref.relative_difference(rate)
                frame.at[i, "in_reference_band"] = (bool(ref.low <= rate <= ref.high)
                                                    if math.isfinite(_num(rate)) else None)
            else:
                frame.loc[i, "hall_value"] = ref.value
                frame.loc[i, "diff_hall"] = ref.relative_difference(rate)
    return frame


def _add_engine_differences(frame: pd.DataFrame) -> pd.DataFrame:
    """Continuum against DEM, signed: (continuum - DEM) / DEM, for the same scene and case
    (variant without the vibration-model suffix)."""
    for col in ("diff_rate_vs_dem", "diff_bed_vs_dem", "diff_tte_vs_dem"):
        frame[col] = math.nan
    dem = frame[(frame.engine == "dem") & (frame.status == "complete")].set_index(["scene", "key"])
    for i, row in frame[(frame.engine == "continuum") & (frame.status == "complete")].iterrows():
        if (row.scene, row.key) not in dem.index:
            continue
        other = dem.loc[(row.scene, row.key)]
        if isinstance(other, pd.DataFrame):
            other = other.iloc[0]
        for col, diff in (("rate", "diff_rate_vs_dem"), ("bed_mean_m", "diff_bed_vs_dem")):
            a, b = _num(row.get(col)), _num(other.get(col))
            if math.isfinite(a) and math.isfinite(b) and b != 0:
                frame.loc[i, diff] = (a - b) / b
        a, b = _num(row.get("time_to_empty_s")), _num(other.get("time_to_empty_s"))
        if other.get("time_to_empty_comparable") is True and math.isfinite(a) and math.isfinite(b):
            frame.loc[i, "diff_tte_vs_dem"] = (a - b) / b
    return frame


def _add_cost_ratios(frame: pd.DataFrame) -> pd.DataFrame:
    """DEM / continuum, per scene: CPU s per simulated s at this level (mean over the
    complete runs of each engine), and projected CPU s of a full run (DEM: the full-size
    projection in run.json; continuum: this mesh for operations.run_time_s)."""
    frame["cost_ratio_dem_continuum"] = math.nan
    frame["full_run_cost_ratio_dem_continuum"] = math.nan
    done = frame[(frame.status == "complete") & (frame.get("own", True) == True)]  # noqa: E712
    for scene, group in done.groupby("scene"):
        c = group[group.engine == "continuum"]
        d = group[group.engine == "dem"]
        if c.empty or d.empty:
            continue
        mask = frame.scene == scene
        frame.loc[mask, "cost_ratio_dem_continuum"] = d.cpu_per_sim_s.mean() / c.cpu_per_sim_s.mean()
        frame.loc[mask, "full_run_cost_ratio_dem_continuum"] = \
            d.full_run_cpu_s.mean() / c.full_run_cpu_s.mean()
    return frame


def summary_frame(level: str, scenes: list[str] | None = None, root: Path = RESULTS,
                  extra_failures: dict | None = None) -> pd.DataFrame:
    """The summary table: one row per run at `level`, every metric, reference and cost.
    `extra_failures` {(scene, engine): message} marks jobs that failed without a record."""
    runs = find_runs(level, scenes, root)
    rows = []
    for run in runs:
        msg = (extra_failures or {}).get((run.scene, run.engine))
        if msg and run.status in ("missing", "running"):
            run.status, run.message = "failed", msg
        rows.append(run_row(run))
    frame = pd.DataFrame(rows)
    frame = _add_references(frame)
    frame = _add_engine_differences(frame)
    frame = _add_cost_ratios(frame)
    return seeds.annotate(frame)


def eq41_fits(frame: pd.DataFrame) -> list[dict]:
    """Eq 41 fits of the discharge rate against frequency, for every scene, engine and
    vibration model with rates at 3 or more frequencies."""
    out = []
    if "rate" not in frame or "frequency_Hz" not in frame:
        return out
    ok = frame[(frame.status == "complete") & frame.rate.notna() & frame.frequency_Hz.notna()]
    for (scene, engine, model), g in ok.groupby(["scene", "engine", "vibration_model"], dropna=False):
        fit = metrics.fit_eq41(g.frequency_Hz, g.rate)
        if fit is not None:
            out.append({"scene": scene, "engine": engine, "vibration_model": model, "fit": fit,
                        "frequencies": list(g.frequency_Hz), "rates": list(g.rate)})
    return out


__all__ = ["Run", "Stamp", "find_runs", "levels_present", "read_run", "run_row", "summary_frame",
           "eq41_fits", "stamp", "git_commit", "scene_of", "vibration_of"]
