"""The trade-off report: reports/tradeoff.md and tradeoff.html with PNG figures in
reports/tradeoff_figures/. Regenerated from results/ by `powderbench tradeoff` (and
`--report-only`); never committed. Every table and figure is stamped with the level, the
commit and the date (comparisons/collect.Stamp), and every rung row names its own level,
the commit its result was made with, the date it ended and whether it was run here or
taken from the archive (benchmarks/, runs/archive.py).
"""
from __future__ import annotations

import html
import math
from pathlib import Path

import numpy as np
import pandas as pd

from ..comparisons import collect
from .. import engines
from ..paths import REPORTS, RESULTS, shown
from ..reporting import (footer, html_gallery, html_page_start, html_table, length_text,
                         markdown_figures, markdown_table, pyplot, rate_text, seconds_text, sig)
from . import analysis, c0_transfer, closures, crossover, knobs, orifice, snapshots
from .analysis import METRICS, SceneTradeoff
from .sweep import TRADEOFF_SCENES

STAMP_LEVEL = "ladder rungs"


SNAPSHOT_TIME_S = 0.4    # mid-window of the closure study's 0.8 s rungs


def closure_snapshots(study, root: Path, figs: Path, cap_rows: list) -> list[tuple[str, Path]]:
    """Per scene, the stock and mu(I) rungs near the orifice at SNAPSHOT_TIME_S, from the
    cases in results/ (an archived run has no fields and no row); appends to cap_rows the
    largest particle viscosity each rung reached against the maxNut cap."""
    from ..continuum.case import MAX_NUT_M2_S
    from ..scenes import load_scene
    from ..scenes.overrides import apply_overrides
    out = []
    for scene_name in study.cell_sizes_m:
        scene = load_scene(scene_name)
        rows = []
        for c in study.candidates[:2]:
            for h in sorted(study.sizes_for(scene_name, c.name), reverse=True):
                _, variant = apply_overrides(scene, closures.rung_sets(study, c, h, scene_name))
                case = root / scene_name / "continuum" / closures.BASE_LEVEL / variant / "case"
                rows.append((f"{c.name}, {1e3 * h:.3g} mm", case, h))
        for label, case, _ in rows:
            seen = snapshots.viscosity_against_cap(case, MAX_NUT_M2_S)
            if seen is not None:
                cap_rows.append({"scene": scene_name, "rung": label,
                                 "largest particle viscosity (m2/s)": f"{seen[0]:.3g}",
                                 f"cells at the cap ({MAX_NUT_M2_S:g} m2/s)": seen[1]})
        p = snapshots.figure(rows, SNAPSHOT_TIME_S, snapshots.orifice_window(scene.geometry),
                             f"{scene_name} near the orifice", figs / f"closure_{scene_name}.png")
        if p is not None:
            out.append((f"closure study, {scene_name} near the orifice", p))
    return out


ORIFICE_PROSE = (
    "Each hopper's Eq 39 rate at six openings (studies/orifice.toml; the continuum at the "
    "closure study's finest rung); the rate over the first half of each Eq 39 window (where "
    "the fill is deepest) is fitted to W^(1/n) = a (D - k d), n = 5/2 for the "
    "conical orifice and 3/2 for the slot (per m). A packing of grains leaves an empty "
    "annulus about k = 1.5 diameters wide at the edge of the opening (Beverloo et al. 1961); "
    "a continuum has no grain at the edge (with a rate-independent friction it has no "
    "length scale at all, so W ~ D^n exactly), so its k should be near 0. C is a^n / "
    "(rho_b sqrt(g)) with the DEM's measured bulk density for both engines; the last two "
    "ratios are the rate at the shipped opening over Beverloo with its published C at "
    "k = 1.5 and at k = 0.")


C0_PROSE = (
    "Eq 25's cohesive pressure scales with |grad alpha|, which grows as 1/dx at a sharp free "
    "surface, so C0 calibrated on one mesh may belong to the mesh, not to the powder. "
    "`powderbench calibrate-c0 hall_alsi10mg --rung I --match-rung 2` finds, on rung I, the "
    "C0 whose Eq 39 rate equals the finest rung's rate at the paper's C0 = 7.5; a C0 near "
    "7.5 on every rung makes it a property of the powder, one that moves with the mesh a "
    "property of the mesh.")


def _save(fig, stamp: str, path: Path, bottom: float) -> Path:
    """Lay out above the stamp footer, write the PNG and free the figure."""
    fig.tight_layout(rect=(0, bottom, 1, 1))
    footer(fig, stamp)
    fig.savefig(path)
    pyplot().close(fig)
    return path


def value_text(x, key: str, unit: str) -> str:
    if key == "rate":
        return rate_text(x, unit)
    if key == "bed_mean_m":
        return length_text(x)
    return seconds_text(x)


def _pct(x) -> str:
    x = float(x) if x is not None else math.nan
    return "–" if not math.isfinite(x) else f"{100 * x:.3g}%"


# ------------------------------------------------------------------------------ tables
def gci_rows(results: list[SceneTradeoff]) -> pd.DataFrame:
    rows = []
    for st in results:
        for engine, lad in st.ladders.items():
            for key, c in lad.convergence.items():
                unit = analysis.metric_unit(st.scene, key)
                hs = ", ".join(sig(h, 3) for h in c.h) if all(math.isfinite(h) for h in c.h) else "–"
                fs = ", ".join(value_text(v, key, unit) for v in c.f) if all(
                    math.isfinite(v) for v in c.f) else "–"
                rows.append({"scene": st.scene.name, "engine": engine, "metric": METRICS[key][0],
                             "h (fine→coarse)": hs, "values (fine→coarse)": fs,
                             "r21, r32": f"{c.r21:.3g}, {c.r32:.3g}" if math.isfinite(c.r21) else "–",
                             "observed p": f"{c.p:.3g}" if c.p is not None else "–",
                             "verdict": c.verdict,
                             "extrapolated": value_text(c.extrapolated, key, unit) if c.has_estimate
                             else f"none ({c.verdict})" if c.verdict != "converged" else "–",
                             "GCI fine": _pct(c.gci_fine) if c.gci_fine is not None else "–",
                             "why": c.reason})
    return pd.DataFrame(rows)


def rung_rows(st: SceneTradeoff) -> pd.DataFrame:
    rows = []
    keys = analysis.scene_metrics(st.scene)
    for engine, lad in st.ladders.items():
        refs = {k: analysis.all_references(st.scene, k, engine, st.ladders) for k in keys}
        for r in lad.results:
            row = {"engine": engine, "level": r.level_text, "status": r.status,
                   "size": (f"{r.size:,.0f} {engines.get(engine).size_unit}"
                            if math.isfinite(r.size) else "–"),
                   "h": sig(r.h, 3),
                   "time step": sig(r.record.time_step_s) + " s" if r.record and r.record.time_step_s else "–",
                   "simulated": seconds_text(r.simulated_s), "CPU": seconds_text(r.cpu_s)}
            for k in keys:
                unit = analysis.metric_unit(st.scene, k)
                v = r.values.get(k, math.nan)
                row[METRICS[k][0]] = value_text(v, k, unit) if math.isfinite(v) else \
                    ("–" + (f" ({r.notes[k]})" if k in r.notes else ""))
                for ref in refs[k]:
                    row[f"{METRICS[k][0].split(' (')[0]} vs {ref.name}"] = _pct(analysis.relative_error(v, ref))
            if engine == "dem":
                row["DEM seed sd"] = (f"{100 * r.seed['seed_sd_rel']:.2f}% ({r.seed['seed_members']} seeds)"
                                      if r.seed else "–")
            row.update(source=r.source or "–", commit=r.commit, date=r.date)
            if not r.complete:
                row["status"] = f"{r.status}: {r.message[:160]}"
            rows.append(row)
    # each engine compares with its own references, so a column one engine lacks is "–"
    return pd.DataFrame(rows).fillna("–")


def break_even_rows(st: SceneTradeoff) -> pd.DataFrame:
    rows = []
    for b in st.break_even:
        hi = "∞" if not math.isfinite(b.tolerance_high) else _pct(b.tolerance_high)
        rows.append({"error tolerance": f"{_pct(b.tolerance_low)} – {hi}",
                     "cheapest continuum": f"{b.continuum.level_text}: {seconds_text(b.continuum.cpu_s)}"
                     if b.continuum else "none reaches it",
                     "cheapest DEM": f"{b.dem.level_text}: {seconds_text(b.dem.cpu_s)}" if b.dem
                     else "none reaches it",
                     "cheaper": b.cheaper,
                     "by": f"x{b.factor:.3g}" if math.isfinite(b.factor) else "only one engine"})
    return pd.DataFrame(rows)


def projection_rows(projs) -> pd.DataFrame:
    return pd.DataFrame([{
        "scene": p.scene, "real d": length_text(p.real_diameter_m),
        "real particles": f"{p.real_particles:.3g}" if math.isfinite(p.real_particles) else "–",
        "DEM full size (run.json projection)": seconds_text(p.dem_full_cpu_s),
        "DEM full size (ladder's diameter fit)": seconds_text(p.dem_fit_cpu_s),
        "continuum measured": seconds_text(p.continuum_cpu_s),
        "DEM / continuum": (f"x{p.dem_full_cpu_s / p.continuum_cpu_s:.3g}"
                            if math.isfinite(p.dem_full_cpu_s) and p.continuum_cpu_s > 0 else "–"),
        "DEM from": p.source, "continuum from": p.continuum_source, "rule": p.dem_rule}
        for p in projs])


def fit_rows(fits) -> pd.DataFrame:
    return pd.DataFrame([{"scene": f.scene, "engine": f.engine,
                          "CPU s per simulated s against": f.x_name,
                          "log-log slope": f"{f.slope:.3g}", "points": f.points,
                          "range": f"{sig(min(f.xs))} – {sig(max(f.xs))}"} for f in fits])


# ----------------------------------------------------------------------------- figures
def tradeoff_figure(st: SceneTradeoff, stamp: str, out: Path) -> Path | None:
    pts = [p for p in st.points if math.isfinite(p.error) and p.error > 0 and p.cpu_s > 0]
    if not pts:
        return None
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7.2, 4.8))
    for engine in engines.models():
        mine = [p for p in pts if p.engine == engine]
        if not mine:
            continue
        ref = st.refs.get(engine)
        ax.loglog([p.cpu_s for p in mine], [100 * p.error for p in mine], "o-",
                  color=engines.get(engine).color, label=f"{engine} (vs {ref.name if ref else '–'})")
        for p in mine:
            ax.annotate(p.level, (p.cpu_s, 100 * p.error), fontsize=7, xytext=(3, 3),
                        textcoords="offset points")
    front = [p for p in st.front if p.error > 0]
    if front:
        xs, ys = [], []
        for p in front:
            if xs:
                xs.append(p.cpu_s)
                ys.append(ys[-1])
            xs.append(p.cpu_s)
            ys.append(100 * p.error)
        ax.loglog(xs, ys, "--", color="0.4", lw=1, label="Pareto front (both engines)")
    ax.set_xlabel("CPU s of the rung")
    ax.set_ylabel(f"|error| of {METRICS[st.key][0]}, %")
    ax.set_title(f"{st.scene.name}: cost against error")
    ax.legend(fontsize=8)
    return _save(fig, stamp, out / f"tradeoff_{st.scene.name}.png", bottom=0.05)


def convergence_figure(st: SceneTradeoff, stamp: str, out: Path) -> Path | None:
    plt = pyplot()
    key = st.key
    unit = analysis.metric_unit(st.scene, key)
    fig, axes = plt.subplots(1, len(st.ladders), figsize=(4.2 * max(1, len(st.ladders)), 3.8),
                             squeeze=False)
    drawn = False
    for ax, (engine, lad) in zip(axes[0], st.ladders.items()):
        ok = [r for r in lad.complete if math.isfinite(r.values.get(key, math.nan))]
        if ok:
            drawn = True
            ax.semilogx([r.h for r in ok], [r.values[key] for r in ok], "o-", color=engines.get(engine).color)
        c = lad.convergence.get(key)
        if c is not None and c.has_estimate:
            ax.axhline(c.extrapolated, color="0.3", ls="--", lw=1, label="Richardson")
            ax.legend(fontsize=7)
        for ref in analysis.fixed_references(st.scene, key)[:2]:
            ax.axhline(ref.value, color="0.6", ls=":", lw=1)
            ax.annotate(ref.name, (0.02, ref.value), xycoords=("axes fraction", "data"), fontsize=7)
        ax.set_xlabel("h (" + ("m" if engine == "continuum" or lad.results[0].rung.knob ==
                               "dem.diameter_scale" else "1/fill") + ")")
        ax.set_ylabel(f"{METRICS[key][0]}, {unit}")
        ax.set_title(f"{engine}: {c.verdict if c else '–'}", fontsize=9)
    if not drawn:
        plt.close(fig)
        return None
    fig.suptitle(f"{st.scene.name}: {METRICS[key][0]} along the ladders", fontsize=10)
    return _save(fig, stamp, out / f"convergence_{st.scene.name}.png", bottom=0.06)


def scaling_figure(fits, stamp: str, out: Path) -> Path | None:
    if not fits:
        return None
    plt = pyplot()
    names = ["cells", "particles", "diameter_m"]
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.9))
    for ax, name in zip(axes, names):
        for f in (f for f in fits if f.x_name == name):
            line = ax.loglog(f.xs, f.ys, "o", label=f"{f.scene}: slope {f.slope:.2f}")[0]
            lo, hi = min(f.xs), max(f.xs)
            ax.loglog([lo, hi], [f.at(lo), f.at(hi)], "-", color=line.get_color(), lw=1)
        ax.set_xlabel({"cells": "cells", "particles": "DEM particles",
                       "diameter_m": "DEM particle diameter, m"}[name])
        ax.set_ylabel("CPU s per simulated s")
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7)
    fig.suptitle("cost scaling (log-log, fitted slopes)", fontsize=10)
    return _save(fig, stamp, out / "tradeoff_scaling.png", bottom=0.06)


def crossover_figure(frame: pd.DataFrame, stamp: str, out: Path) -> Path | None:
    """Error against Beverloo and CPU per run against d, the cost fits and the crossover."""
    measured = frame[frame.cpu_s.notna()]
    if measured.empty:
        return None
    plt = pyplot()
    fig, (ax_e, ax_c) = plt.subplots(1, 2, figsize=(10, 3.9))
    fits = crossover.fits_of(frame)
    for engine, g in measured.groupby("engine"):
        g = g.sort_values("diameter_m")
        # the DEM's error bar: one seed sd of its rate, as a share of Beverloo's
        bar = 100 * g.seed_sd_rel * g.ratio if engine == "dem" else None
        ax_e.errorbar(1e3 * g.diameter_m, 100 * g.error, yerr=bar, fmt="o-", capsize=3,
                      label=engine + (" (bars: seed sd)" if engine == "dem" else ""))
        line = ax_c.loglog(1e3 * g.diameter_m, g.cpu_s, "o", label=engine)[0]
        fit = fits.get(engine)
        if fit:
            d = np.geomspace(0.5e-3, 3e-3, 50)
            ax_c.loglog(1e3 * d, fit.at(d), "-", lw=1, color=line.get_color(),
                        label=f"{engine}: CPU ~ d^{fit.b:.2f}")
    c = crossover.crossover_of(frame)
    if c and math.isfinite(c.d_m):
        ax_c.axvline(1e3 * c.d_m, color="k", lw=0.8)
        if math.isfinite(c.low_m):
            ax_c.axvspan(1e3 * c.low_m, 1e3 * c.high_m, color="k", alpha=0.1,
                         label=f"crossover {1e3 * c.d_m:.2f} mm (68% band)")
    ax_e.set_xlabel("bead diameter d, mm")
    ax_e.set_ylabel("|Eq 39 rate - Beverloo| / Beverloo, %")
    ax_c.set_xticks([0.5, 1, 1.5, 2, 3], ["0.5", "1", "1.5", "2", "3"])
    ax_c.minorticks_off()
    ax_c.set_xlabel("bead diameter d, mm")
    ax_c.set_ylabel("CPU s per run")
    for ax in (ax_e, ax_c):
        ax.legend(fontsize=7)
    fig.suptitle("conical hopper: the beads made smaller at fixed geometry", fontsize=10)
    return _save(fig, stamp, out / "tradeoff_crossover.png", bottom=0.06)


# ------------------------------------------------------------------------------ text
def gci_text(results: list[SceneTradeoff]) -> str:
    """The GCI table for the console: one line per ladder and metric."""
    lines = []
    for st in results:
        for engine, lad in st.ladders.items():
            for key, c in lad.convergence.items():
                unit = analysis.metric_unit(st.scene, key)
                vals = " ".join(value_text(v, key, unit) for v in c.f) if all(
                    math.isfinite(v) for v in c.f) else "–"
                lines.append(
                    f"{st.scene.name:<15} {engine:<9} {METRICS[key][0].split(' (')[0]:<15} "
                    f"{c.verdict:<15} p = {c.p:.3g}" if c.p is not None else
                    f"{st.scene.name:<15} {engine:<9} {METRICS[key][0].split(' (')[0]:<15} "
                    f"{c.verdict:<15} p = –")
                if c.has_estimate:
                    lines[-1] += (f", extrapolated {value_text(c.extrapolated, key, unit)}, "
                                  f"GCI_fine {_pct(c.gci_fine)}")
                lines[-1] += f"  [fine→coarse: {vals}; r {c.r21:.3g}/{c.r32:.3g}]  {c.reason}"
    return "\n".join(lines)


def break_even_text(results: list[SceneTradeoff]) -> str:
    out = []
    for st in results:
        out.append(analysis.break_even_sentence(st.break_even, st.scene.name))
        for _, row in break_even_rows(st).iterrows():
            out.append("    " + " | ".join(f"{k}: {v}" for k, v in row.items()))
    return "\n".join(out)


CROSSOVER_PROSE = (
    "The conical hopper's beads made smaller at fixed geometry (studies/crossover.toml): "
    "each size run by both engines, the continuum at the standard mesh for 1 s, the DEM at "
    "a quarter of the fill for 0.5 s (its ladder's cheapest rung). The error is against "
    "Beverloo at that size (k 1.5, C 0.58); the cost is the run's CPU s (one core, the DEM's "
    "fill and settling included), fitted as a power law of d per engine; the crossover is "
    "where the fits meet, its band the 16th to 84th percentile over the fits' parameters "
    "drawn from their covariance. Beverloo holds for D above about 6 d and d above about "
    "0.4 mm (D/d runs 8 to 24 here); the dry DEM holds while the air's drag and cohesion "
    "are small against the weight (glass beads down to about 0.1 mm). Runs: "
    "`powderbench crossover --run`.")

KNOBS_PROSE = ("Each knob ([ladder.knobs] of a scene) is varied alone from the standard level. "
               "Its error is against the knob's most converged rung (smallest h: the smallest "
               "Courant number, time step, tolerance or overlap, the most correctors); its speed-up "
               "is the default setting's CPU s per simulated s over the rung's. The ranking gives, "
               "per tolerance, the cheapest setting within it. Rungs: `make tradeoff`.")


def rung_currency(results) -> str:
    """How many ladder rungs are current (complete), stale (with the reasons) or missing."""
    rungs = [r for s in results for lad in s.ladders.values() for r in lad.results]
    stale = [r for r in rungs if r.status == "stale"]
    why = sorted({r.message.split(": ", 1)[-1].split(" since the run")[0] for r in stale})
    counts = {k: sum(r.status == k for r in rungs) for k in ("complete", "stale", "missing")}
    return (f"Ladder rungs: {counts['complete']} current, {counts['stale']} stale, "
            f"{counts['missing']} missing, {len(rungs) - sum(counts.values())} other"
            + (f"; stale because: {'; '.join(why)}" if why else ""))


def write_report(scenes=TRADEOFF_SCENES, root: Path = RESULTS, out: Path = REPORTS,
                 wall_s: float | None = None) -> tuple[list[Path], list[SceneTradeoff]]:
    st_ = collect.stamp(STAMP_LEVEL)
    stamp = str(st_)
    results, fits, projs = analysis.analyse(list(scenes), root)
    figs = out / "tradeoff_figures"
    figs.mkdir(parents=True, exist_ok=True)
    for old in figs.glob("*.png"):
        old.unlink()
    figures: list[tuple[str, Path]] = []
    for st in results:
        for title, fn in ((f"{st.scene.name}: CPU against error", tradeoff_figure),
                          (f"{st.scene.name}: convergence", convergence_figure)):
            p = fn(st, stamp, figs)
            if p:
                figures.append((title, p))
    p = scaling_figure(fits, stamp, figs)
    if p:
        figures.append(("cost scaling", p))
    gci_table = gci_rows(results)
    notes = [
        "Rungs run as ordinary levels (ladder0 = coarsest) built from the scene's [ladder] table "
        "and its standard level; results in results/<scene>/<engine>/ladder<i>/.",
        "Convergence: Richardson extrapolation and Roache's GCI on the three finest complete "
        "rungs (Celik et al. 2008 notation, Fs = 1.25). Only a monotone ladder with a plausible "
        "observed order (0.5–4) and GCI_32 / (r21^p GCI_21) within 0.1 of 1 is called "
        "asymptotic and given an extrapolated value; every other verdict prints none.",
        "Errors are |value − reference| / reference. Reference per scene and engine, best "
        "first: the figure targets.md gives (IN625 Hall flow, vendor guide, weak source), "
        "Beverloo (hoppers), the other engine's extrapolated value, else the other engine's "
        "finest rung (then it carries that rung's own error).",
        "Break-even: for each error tolerance the cheapest rung of each engine that meets it; "
        "'cheaper' and the factor compare those two.",
        "Cost: CPU s of the rung (one core), fill and settling included for DEM; scaling fits "
        "use CPU s per simulated s.",
        "vibrated_bed: the ladders run at one point of the frequency sweep (ladder.sweep_value) "
        "and, for the continuum, one vibration representation (ladder.vibration_model); the "
        "other frequencies and the sinusoidal-gravity model are not laddered.",
        "hall_in625: 50 g take about 25 s to drain, far beyond a cheap ladder, so only the "
        "discharge rate is laddered; the time to empty is reported as not reached.",
    ]
    for st in results:
        for engine, lad in st.ladders.items():
            notes.append(f"{st.scene.name} {engine}: {lad.h_rule}")
            if lad.time_step_note:
                notes.append(f"{st.scene.name} {engine}: {lad.time_step_note}")
    scenes_md, scenes_html = [], []
    for st in results:
        ref_lines = [f"{e}: {r.name} = {value_text(r.value, st.key, r.unit)} ({r.detail})"
                     for e, r in st.refs.items() if r is not None]
        rr, be = rung_rows(st), break_even_rows(st)
        sentence = analysis.break_even_sentence(st.break_even, st.scene.name)
        scenes_md += [f"## {st.scene.name}", "", f"_{stamp}_", "",
                      f"**Recommendation.** {st.recommendation}", "", f"**Break-even.** {sentence}", "",
                      "References for the error: " + "; ".join(ref_lines) if ref_lines else
                      "No reference available.", "", "### Rungs", "", markdown_table(rr) if len(rr) else
                      "no rungs", "", "### Break-even", "", markdown_table(be) if len(be) else
                      "no rung with both a cost and an error", ""]
        scenes_html += [f"<h2>{html.escape(st.scene.name)}</h2>",
                        f"<p class='stamp'>{html.escape(stamp)}</p>",
                        f"<p><b>Recommendation.</b> {html.escape(st.recommendation)}</p>",
                        f"<p><b>Break-even.</b> {html.escape(sentence)}</p>",
                        "<p>References for the error: " + html.escape("; ".join(ref_lines) or "none") + "</p>",
                        html_table(rr, f"rungs of {st.scene.name}; {stamp}") if len(rr) else "",
                        html_table(be, f"break-even of {st.scene.name}; {stamp}") if len(be) else ""]
    study = closures.load_study()
    study_table = closures.table_text(closures.study_frame(study, root))
    cap_rows: list = []
    snapshot_figures = closure_snapshots(study, root, figs, cap_rows)
    cap_md = (["Particle viscosity against the maxNut cap (every written time of each rung's "
               "case; a cap that never binds cannot make the bed a viscous liquid):", "",
               markdown_table(pd.DataFrame(cap_rows)), ""] if cap_rows else [])
    study_md = ["## Closure study (continuum hoppers)", "", f"_{stamp}_", "",
                "Each candidate cause of the continuum's non-converging, head-dependent "
                "discharge changed one at a time (studies/closures.toml; "
                f"{study.simulated_time_s:g} s per rung, mesh ratio 1.5); 'halves drift' is the "
                "Eq 39 rate over the second half of its window against the first (a granular "
                "discharge: 0; the DEM is the control). Negative results stay in the table. "
                "'finest cell / d' below 1: the finest rung's cells are smaller than a particle, "
                "where a continuum closure (a local average over many particles) is applied "
                "beyond its derivation; convergence there is of the equations, not evidence "
                "that they describe the beads.", "",
                markdown_table(study_table.drop(columns=["what"])), ""] + [
                f"- **{c.name}**: {c.what}" for c in study.candidates] + [""] + cap_md + [
                line for title, p in snapshot_figures
                for line in (f"![{title}](tradeoff_figures/{p.name})", "")]
    openings_table = orifice.table_text(orifice.study_frame(root=root))
    c0_table = c0_transfer.table_text(c0_transfer.transfer_frame(root=root))
    c0_md = ["## Cohesion factor across meshes (hall_alsi10mg)", "", f"_{stamp}_", "", C0_PROSE, "",
             markdown_table(c0_table) if len(c0_table) else "no ladder", ""]
    orifice_md = ["## Orifice study: the empty annulus (Beverloo scaling per engine)", "",
                  f"_{stamp}_", "", ORIFICE_PROSE, "", markdown_table(openings_table), ""]
    knob_frame = knobs.knob_frame(scenes, root)
    knob_table, knob_rank = knobs.table_text(knob_frame), knobs.ranking_text(knob_frame)
    knob_rec, knob_top = knobs.recommendation_text(knob_frame), knobs.largest_speed_ups(knob_frame)
    knobs_md = ["## Speed knobs: what each buys", "", f"_{stamp}_", "", KNOBS_PROSE, "",
                "### Recommendation per tolerance", "", f"**{knob_top}**", "",
                markdown_table(knob_rec) if len(knob_rec) else "no knob rung measured yet", "",
                "### Each knob's cheapest setting per tolerance", "",
                markdown_table(knob_rank) if len(knob_rank) else "no knob has a measured ladder yet", "",
                markdown_table(knob_table) if len(knob_table) else "", ""]
    size_frame = crossover.study_frame(root=root)
    size_table, size_text = crossover.table_text(size_frame), crossover.crossover_text(size_frame)
    p = crossover_figure(size_frame, stamp, figs)
    if p:
        figures.append(("crossover particle size", p))
    crossover_md = ["## Crossover particle size (conical hopper)", "", f"_{stamp}_", "",
                    CROSSOVER_PROSE, "", f"**{size_text}**", "", markdown_table(size_table), ""]
    pr, fr = projection_rows(projs), fit_rows(fits)
    timing = f" Ladders run in {wall_s / 60:.1f} min wall." if wall_s else ""
    md = ["# powderbench: cost against accuracy", "", f"_{stamp}_", "",
          f"Scenes: {', '.join(s.scene.name for s in results)}.{timing}", "",
          rung_currency(results) + ".", "",
          "## Grid convergence (every ladder)", "", f"_{stamp}_", "",
          markdown_table(gci_table) if len(gci_table) else "no ladders", ""] + knobs_md + crossover_md + study_md + orifice_md + c0_md + scenes_md + [
          "## Cost scaling", "", f"_{stamp}_", "", markdown_table(fr) if len(fr) else "no fits", "",
          "## DEM at the real particle size against the continuum", "", f"_{stamp}_", "",
          markdown_table(pr) if len(pr) else "no runs", "", "## Figures", ""]
    md += markdown_figures(figures, "tradeoff_figures")
    md += ["## How the numbers are made", ""] + [f"- {n}" for n in notes] + [
        "", "Regenerate: `make tradeoff` (runs missing rungs) or `powderbench tradeoff --report-only`."]
    md_path = out / "tradeoff.md"
    md_path.write_text("\n".join(md) + "\n")
    h = html_page_start("powderbench trade-off", "powderbench: cost against accuracy", stamp,
                        ", ".join(s.scene.name for s in results) + "." + timing)
    h += ["<h2>Grid convergence (every ladder)</h2>",
          html_table(gci_table, stamp) if len(gci_table) else "<p>no ladders</p>",
          html_gallery(figures)]
    h += ["<h2>Speed knobs: what each buys</h2>", f"<p>{html.escape(KNOBS_PROSE)}</p>",
          f"<p><b>{html.escape(knob_top)}</b></p>",
          html_table(knob_rec, stamp) if len(knob_rec) else "",
          html_table(knob_rank, stamp) if len(knob_rank) else "<p>no knob has a measured ladder yet</p>",
          html_table(knob_table, stamp) if len(knob_table) else ""]
    h += ["<h2>Crossover particle size (conical hopper)</h2>",
          f"<p>{html.escape(CROSSOVER_PROSE)}</p>", f"<p><b>{html.escape(size_text)}</b></p>",
          html_table(size_table, stamp)]
    h += ["<h2>Closure study (continuum hoppers)</h2>",
          html_table(study_table.drop(columns=["what"]), stamp),
          "<ul>" + "".join(f"<li><b>{html.escape(c.name)}</b>: {html.escape(c.what)}</li>"
                           for c in study.candidates) + "</ul>",
          html_gallery(snapshot_figures, "Pictures near the orifice"),
          "<h2>Orifice study: the empty annulus (Beverloo scaling per engine)</h2>",
          f"<p>{html.escape(ORIFICE_PROSE)}</p>", html_table(openings_table, stamp),
          "<h2>Cohesion factor across meshes (hall_alsi10mg)</h2>",
          f"<p>{html.escape(C0_PROSE)}</p>", html_table(c0_table, stamp) if len(c0_table) else ""]
    h += scenes_html
    h += ["<h2>Cost scaling</h2>", html_table(fr, stamp) if len(fr) else "<p>no fits</p>",
          "<h2>DEM at the real particle size against the continuum</h2>",
          html_table(pr, stamp) if len(pr) else "<p>no runs</p>",
          "<h2>How the numbers are made</h2><ul>" + "".join(f"<li>{html.escape(n)}</li>" for n in notes)
          + "</ul></body></html>"]
    html_path = out / "tradeoff.html"
    html_path.write_text("\n".join(h) + "\n")
    return [html_path, md_path], results


def main(scenes=TRADEOFF_SCENES, wall_s: float | None = None) -> int:
    paths, results = write_report(scenes, wall_s=wall_s)
    print("\nGCI and observed orders (three finest rungs of every ladder):")
    print(gci_text(results))
    print("\nBreak-even (error tolerance -> cheapest rung of each engine):")
    print(break_even_text(results))
    print("\nSpeed knobs: " + knobs.largest_speed_ups(knobs.knob_frame(scenes)))
    print("\nRecommendations:")
    for st in results:
        print("  " + st.recommendation)
    for p in paths:
        print(f"wrote {shown(p)}")
    return 0
