"""reports/duct.{html,md}: the findings table (finding | paper | continuum | DEM |
reproduced?), every case's measures, the share of the fill left against time over the
whole drain per sweep, pictures of where the powder is at the end (where the runs' fields
are in results/), and the study's cost beside the paper's."""
from __future__ import annotations

import html
import math
from pathlib import Path

import numpy as np
import pandas as pd

from .. import engines
from ..comparisons import metrics
from ..comparisons.collect import stamp
from ..paths import REPORTS, RESULTS, shown
from ..reporting import (cell, footer, html_gallery, html_page_start, html_table, markdown_figures,
                         markdown_table, pyplot)
from ..scenes import load_scene
from ..scenes.overrides import apply_overrides
from . import findings as fnd
from .study import LEVEL, Study, load_study

#: the paper's CPU time per run on 12 Xeon cores at 2.0 GHz (targets.md): 2 h 14 min at
#: the 2 mm separation these drains use, 21 h 44 min at 0.5 mm
PAPER_CORE_HOURS_2MM = 12 * (2 + 14 / 60)
PAPER_CORE_HOURS_05MM = 12 * (21 + 44 / 60)


def _verdict(value, text: str = "") -> str:
    """yes, no; for an undecided finding "not run" where the study runs no case of it for
    that engine, else "not yet" (its cases are missing or cannot decide it)."""
    if value is None and text.startswith("not run"):
        return "not run"
    return {True: "yes", False: "no", None: "not yet"}[value]


def findings_table(found: list[fnd.Finding]) -> pd.DataFrame:
    rows = []
    for f in found:
        cont, dem = f.by_engine.get("continuum", ("", None)), f.by_engine.get("dem", ("", None))
        rows.append({"finding": f.number, "paper": f.paper, "continuum": cont[0], "DEM": dem[0],
                     "reproduced? (continuum / DEM)": f"{_verdict(cont[1], cont[0])} / {_verdict(dem[1], dem[0])}",
                     "why not (where no, or left out)": fnd.why(f.number, f.by_engine)})
    return pd.DataFrame(rows)


def cases_table(measured: list[fnd.Measured]) -> pd.DataFrame:
    return pd.DataFrame([{
        "sweep": m.case.sweep, "case": m.case.name, "engine": m.case.engine, "status": m.status,
        "fill (g)": cell(1e3 * m.m0_kg, ".3g"), "max mass flow (g/s)": cell(1e3 * m.rate_kg_s, ".3g"),
        "time to empty (s)": fnd._t(m) if m.ok else "–",
        "left at end": cell(100 * m.left_share, ".2g", "%"),
        "last stage / flow before it": cell(m.last_stage_ratio, ".2g"),
        "simulated (s)": cell(m.simulated_s, ".3g"), "CPU (min)": cell(m.cpu_s / 60, ".1f"),
        "source": m.origin + (f", stale: {m.stale}" if m.stale else "")} for m in measured])


def currency_note(measured: list[fnd.Measured]) -> str:
    """How many of the study's runs are current, stale (with the reasons) or missing."""
    stale = [m for m in measured if m.status == "stale"]
    missing = [m for m in measured if m.status == "missing"]
    reasons = sorted({m.stale.split(" since the run")[0] for m in stale})
    return (f"Runs: {sum(m.ok for m in measured)} current, {len(stale)} stale, {len(missing)} "
            f"missing, {len(measured) - len(stale) - len(missing) - sum(m.ok for m in measured)} "
            "other (failed, running)" + (f". Stale because: {'; '.join(reasons)}" if reasons else ""))


def drain_figure(measured: list[fnd.Measured], sweep: str, st, out: Path) -> Path | None:
    runs = [m for m in measured if m.case.sweep == sweep and m.ok]
    if not runs:
        return None
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7.2, 4.6))
    for m in runs:
        ts = m.ts
        style = "-" if m.case.engine == "continuum" else "--"
        ax.plot(ts.t_s, ts.mass_in_domain_kg / m.m0_kg, style, label=f"{m.case.name} ({m.case.engine})")
    ax.axhline(0.01, color="k", lw=0.8, ls=":", label="1% of the fill (Eq 40)")
    ax.set_yscale("log")
    ax.set_ylim(3e-3, 1.2)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("mass in the domain / fill (Eq 24)")
    ax.set_title(f"duct study: {sweep}")
    ax.legend(fontsize=7, loc="lower left")
    footer(fig, str(st))
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def rate_figure(measured: list[fnd.Measured], sweep_start: str, st, out: Path) -> Path | None:
    """The maximum mass flow against the swept quantity (frequency: with the Eq 41 fit;
    gap: with the no-flow law's), per engine, from the complete runs."""
    by_frequency = sweep_start == "frequency"
    runs = [m for m in measured if m.case.sweep.startswith(sweep_start) and m.ok]
    if len(runs) < 2:
        return None
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for engine in sorted({m.case.engine for m in runs}):
        mine = [m for m in runs if m.case.engine == engine]
        x = np.array([fnd.frequency_Hz(m) if by_frequency else 1e3 * fnd.gap_m(m) for m in mine])
        y = np.array([m.rate_kg_s if math.isfinite(m.rate_kg_s) else 0.0 for m in mine])
        order = np.argsort(x)
        x, y = x[order], y[order]
        color = engines.get(engine).color
        ax.plot(x, 1e3 * y, "o", color=color, label=f"{engine}: maximum mass flow (Eq 39)")
        xx = np.linspace(x.min(), x.max(), 200)
        if by_frequency:
            fit = metrics.fit_eq41(x, y)
            if fit is not None:
                ax.plot(xx, 1e3 * metrics.eq41(xx, fit.a, fit.b, fit.c), "-", color=color,
                        label=str(fit).split(" (")[0])
        elif (y > 0).sum() >= 3:
            a, g0, sd = fnd.no_flow_gap(list(1e-3 * x[y > 0]), list(y[y > 0]))
            ax.plot(xx, 1e3 * fnd.no_flow_law(1e-3 * xx, a, g0), "-", color=color,
                    label=f"W ~ (g - g0)^2.5, g0 = {1e3 * g0:.2g} mm")
    if by_frequency:
        from matplotlib.ticker import ScalarFormatter
        ax.set_xscale("log")
        ax.xaxis.set_major_formatter(ScalarFormatter())
        ax.xaxis.set_minor_formatter(ScalarFormatter())
    ax.set_xlabel("vibration frequency f (Hz)" if by_frequency else "wall separation g (mm)")
    ax.set_ylabel("maximum mass flow (g/s)")
    ax.set_title(f"duct study: {'Eq 41' if by_frequency else 'no-flow separation'}", fontsize=10)
    ax.legend(fontsize=7)
    footer(fig, str(st))
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def write_report(study: Study | None = None, root: Path = RESULTS, out: Path = REPORTS) -> list[Path]:
    study = study or load_study()
    st = stamp(LEVEL)
    measured = fnd.measure_all(study)
    found = fnd.findings(measured)
    figs_dir = out / "figures" / "duct"
    figs_dir.mkdir(parents=True, exist_ok=True)
    for old in figs_dir.glob("*.png"):
        old.unlink()
    figures = []
    for i, sweep in enumerate(study.sweeps, start=1):
        p = drain_figure(measured, sweep.name, st, figs_dir / f"drain_{i}.png")
        if p:
            figures.append((f"sweep {i}: {sweep.name}", p))
    for start, name in (("frequency", "eq41"), ("separation", "no_flow")):
        p = rate_figure(measured, start, st, figs_dir / f"{name}.png")
        if p:
            figures.append((f"maximum mass flow against {'frequency' if start == 'frequency' else 'gap'}", p))
    for m in measured:      # where the powder is at the end of the first sweep's drains
        if m.ok and m.case.sweep == study.sweeps[0].name:
            _, variant = m.case.scene_and_variant
            engine = engines.get(m.case.engine)
            title = f"{m.case.name} ({engine.label})"
            p = engine.picture(root / study.scene / m.case.engine / LEVEL / (variant or ""),
                               m.case.scene_and_variant[0], title,
                               figs_dir / f"picture_{m.case.engine}_{len(figures)}.png")
            if p:
                figures.append((title, p))
    done = [m for m in measured if m.ok]
    cpu_h, drains = study_cost(study, done)
    cost = (f"{len(done)} of {len(measured)} cases complete, {cpu_h:.2f} CPU-hours on this "
            f"machine (2 cores); the paper: {PAPER_CORE_HOURS_2MM:.0f} core-hours per run at 2 mm "
            f"({PAPER_CORE_HOURS_2MM * len(drains):.0f} for these {len(drains)} drains) and "
            f"{PAPER_CORE_HOURS_05MM:.0f} at 0.5 mm, on 12 Xeon cores at 2.0 GHz")
    table, case_rows = findings_table(found), cases_table(measured)
    method = [
        "Every measure is over the whole domain (Eq 24): the maximum mass flow (Eq 39), the Eq 40 "
        "time to empty (1% of the fill), the share left at the end. Every drain ends at 1% of the "
        "fill (levels.standard.stop_at_mass_fraction) or at its simulated time.",
        "Maximum mass flow: the duct's rate falls with the head (no steady period), so Eq 39 is "
        f"the steepest straight-line fit over any window in which the mass falls by "
        f"{100 * metrics.MAX_FLOW_SHARE:g}% of the fill; windows span mass, not time, so a 1 s run "
        "and a whole drain of the same case give the same number.",
        "Last stage: the time from 10% to 1% of the fill over what the flow from 30% to 10% would "
        "take for it; a liquid's head-driven drain gives 2.1, and above "
        f"{fnd.SLOWED:g} the last stage is slowed (finding 1). A drain cut short counts as slowed "
        "when a lower bound of its whole stage is above that: the time it spent plus the rest at "
        f"its final rate (the last {100 * fnd.FINAL_WINDOW:g}% of its time in the stage), a bound "
        "while the flow does not speed up again; it never counts as not slowed. A rate or time changes beyond "
        f"{100 * fnd.CHANGE:g}%; an emptied drain beats one that did not empty, and drains that did "
        "not empty are ranked by what they left. A drain arrested above 10% of the fill (an arch, "
        "recorded by the DEM) has no last stage (finding 1: no); precession removes its powder if "
        "the precessed drain gets below 10%, not if it arrests too (finding 2). Findings 5 and 6 "
        "hold at both rates: one rate measured at every angle without the 5-10 deg minimum decides "
        "finding 5; finding 6 waits for every angle pair. Where fields are in results/, findings 2 "
        "and 5 give the share of the hopper's powder in its fullest corner at the end (25%: the "
        "four alike), and finding 6 the size of Eq 38's centrifugal term against g. A plateau is |d ln m / d ln f| + one sd < "
        f"{fnd.PLATEAU_SLOPE:g} at the highest frequency (above it by more than one sd: no). No flow "
        f"is a rate under {100 * fnd.NO_FLOW:g}% of the widest gap's, or under 1% of the fill drained "
        "in the run, or an arch; where every gap flows, g0 of W ~ (g - g0)^2.5 (Beverloo, a square "
        f"opening) fitted to at least {fnd.MIN_FIT_GAPS} gaps' rates decides, "
        "as the paper inferred its no-flow gap from the trend. A rate marked * drained under a fifth "
        "of the fill: Eq 39's window, not the maximum flow.",
        fill_note(study, measured),
        "Cases: studies/duct.toml; runs: `powderbench duct-study --run` (reused, resumed, archived "
        "as each finishes).",
    ]
    runs = currency_note(measured)
    md = ["# powderbench duct study", "", f"_{st}_", "", runs + ".", "", cost + ".", "", "## Findings", "",
          markdown_table(table), "", "## Cases", "", markdown_table(case_rows), "", "## Figures", ""]
    md += markdown_figures(figures, "figures/duct")
    md += ["## How the numbers are made", ""] + [f"- {m}" for m in method] + [
        "", "Regenerate: `powderbench duct-study`."]
    md_path = out / "duct.md"
    md_path.write_text("\n".join(md) + "\n")
    h = html_page_start("powderbench duct study", "powderbench duct study", str(st), runs + ". " + cost)
    h.append("<h2>Findings</h2>")
    h.append(html_table(table, "the paper's section 4 findings against the whole-drain runs"))
    h.append(html_gallery(figures))
    h.append("<h2>Cases</h2>")
    h.append(html_table(case_rows, str(st)))
    h.append("<h2>How the numbers are made</h2><ul>" + "".join(f"<li>{html.escape(m)}</li>" for m in method)
             + "</ul></body></html>")
    html_path = out / "duct.html"
    html_path.write_text("\n".join(h) + "\n")
    print(markdown_table(table))
    print(runs)
    print(cost)
    print(f"wrote {shown(html_path)}, {shown(md_path)}")
    return [html_path, md_path]


def fill_note(study: Study, measured: list[fnd.Measured]) -> str:
    """What the fill does to the findings (the issue's Eq 24 note): the packed duct's share
    of it, and where the powder left at the end of the continuum's drains is."""
    scene, _ = apply_overrides(load_scene(study.scene), list(study.base))
    g, fill = scene.geometry, scene.fill
    duct_kg = g.duct_gap_m ** 2 * g.duct_length_m() * fill.solids_fraction * scene.powder.solid_density_kg_m3
    share = duct_kg / fill.mass_kg
    hopper = [m.left_in_hopper_share for m in measured
              if m.ok and m.case.engine == "continuum" and m.simulated_s > 1.5
              and math.isfinite(m.left_in_hopper_share)]
    where = (f"; at the end of the continuum's drains {100 * min(hopper):.0f}-{100 * max(hopper):.0f}% "
             "of what is left is in the hopper, so the last stage measures what the hopper holds"
             if hopper else "")
    return (f"Fill: the paper's {1e3 * fill.mass_kg:g} g. A duct packed at the fill's solids "
            f"fraction ({fill.solids_fraction:g}) holds {1e3 * duct_kg:.2g} g, {100 * share:.1f}% of "
            f"it at the {1e3 * g.duct_gap_m:g} mm gap, inside the last stage's 9% (findings 1 and 2: "
            f"Eq 24 reaches 1% only once the duct has drained too){where}. The maximum flow "
            f"(findings 3, 4 and 7) is fitted over a fifth of the fill while the duct runs full, so "
            f"it holds for any fill above five times the duct's ({1e3 * 5 * duct_kg:.2g} g); the time "
            f"to empty (findings 5 and 6) grows with the fill. A fill under "
            f"{1e3 * duct_kg / 0.09:.2g} g would put the packed duct's own powder above the last "
            "stage's 9% and make that stage the duct's.")


def study_cost(study, done) -> tuple[float, list]:
    """(CPU hours, the drains) of the complete cases, each run counted once: two sweeps
    that ask for the same drain share one run."""
    runs = {(m.case.engine, m.case.sets): m for m in done}.values()
    # a drain runs the study base's simulated time (the 1 s frequency and gap cases are rates)
    base, _ = apply_overrides(load_scene(study.scene), list(study.base))
    drain_s = base.levels[LEVEL].simulated_time_s
    drains = [m for m in runs if m.case.scene_and_variant[0].levels[LEVEL].simulated_time_s == drain_s]
    return sum(m.cpu_s for m in runs) / 3600, drains

