"""reports/part-<name>.{html,md}: a part's programs ranked by what they leave, their
mass-time curves, the trapped-powder map of each (PNG here, VTK in its run directory),
the trapped pockets, the models that ran and why, the cost, and the model's known limits."""
from __future__ import annotations

import html
import shutil
from pathlib import Path

import pandas as pd

from ..paths import REPORTS, shown
from ..reporting import (html_gallery, html_page_start, html_table, markdown_figures,
                         markdown_table, pyplot)
from .search import rank

LIMITS = [
    "Without vibration the powder in a channel a few mm wide drains as a Newtonian liquid whose "
    "kinematic viscosity is the frictional closure's cap, maxNut = 0.1 m2/s: the outflow scales "
    "as 1/maxNut and is 0.9 times a liquid's g w^2 / (28.45 nu) in a square duct "
    "(scripts/part-maxnut-probe.py on the U-bend: 7.0e-7, 7.0e-6 and 6.9e-5 m/s at maxNut 1, "
    "0.1 and 0.01). What an unvibrated program leaves is that regularisation's, not the "
    "powder's: the continuum has no mechanism that arrests a non-cohesive powder (no arching) "
    "nor a rate it would pour at through a few mm, so rank unvibrated programs by neither.",
    "What a program leaves is the continuum's solids fraction above 0.1 at the program's end; "
    "the DEM cross-check of the best and the worst program (--dem-check, part/dem.py: the same "
    "cavity and program, larger particles) is what to trust where they disagree.",
    "The walls' vibration enters as the granular heat flux of Eq 28-30 only: the walls do not "
    "move, so vibration heats and dilates the powder and packs none of it.",
    "Vibrated, the continuum moves powder against gravity that shaken spheres do not: the "
    "U-bend held with its outlet on top and vibrated loses 46% of its fill upwards in 0.5 s in "
    "the continuum and none in the DEM with its walls shaken at 2 g (README, Bring your own "
    "part). The more of a vibrated program's drain runs uphill, the more optimistic its "
    "residual here.",
    "The smoke level resolves a channel by 3 cells across; its numbers rank programs, they do "
    "not converge a residual.",
]


def _pct(x: float) -> str:
    return f"{100 * x:.4g}%"


def _made(run) -> str:
    """Where the run was read from and when it was made (the archive's runs outlive results/)."""
    when = (run.record.ended_utc or run.record.started_utc)[:10]
    return f"{'archive' if run.origin == 'archive' else 'here'}, {when} at {run.record.commit[:8]}"


def ranking_table(runs) -> pd.DataFrame:
    rows = []
    for i, r in enumerate(rank(runs), start=1):
        t = r.record.extra.get("trapped") or {}
        empty = r.time_to_empty_s
        rows.append({
            "rank": i, "program": r.record.extra["program"]["name"],
            "status": r.record.status + (f" (STALE: {r.stale})" if r.stale else ""),
            "made": _made(r),
            "end_s": f"{r.record.simulated_s:.3g}",
            "fill left": _pct(r.fraction_left),
            "time to 1% (s)": f"{empty:.3g}" if empty is not None else "not reached",
            "trapped cells": f"{t.get('trapped_cells', '-')} of {t.get('cells', '-')}",
            "pockets": t.get("pocket_count", "-"),
            "mass balance": f"{r.record.mass_balance_error:.1e}" if r.record.mass_balance_error is not None else "-",
            "CPU min": f"{r.record.cpu_s / 60:.2f}"})
    return pd.DataFrame(rows)


def pockets_table(t: dict | None) -> pd.DataFrame:
    """A map's pockets (trapped.py's or dem_map.py's figures), largest first."""
    t = t or {}
    return pd.DataFrame([{
        "pocket": i, "cells": p["cells"], "mass (mg)": f"{1e6 * p['mass_kg']:.3g}",
        "centre (mm)": ", ".join(f"{1e3 * c:.2f}" for c in p["centre_m"]),
        "spans (mm)": " to ".join("(" + ", ".join(f"{1e3 * c:.2f}" for c in p[k]) + ")"
                                  for k in ("lowest_m", "highest_m"))}
        for i, p in enumerate(t.get("pockets", []), start=1)])


def models_table(run) -> pd.DataFrame:
    return pd.DataFrame([{"model": c["name"], "active": "yes" if c["active"] else "no",
                          "what": c["detail"], "why": c["reason"]} for c in run.record.models])


def dem_table(checks) -> pd.DataFrame:
    rows = []
    for role, cont, dem in checks:
        plan = dem.record.extra.get("plan", {}) if dem else {}
        rows.append({
            "checked": role, "program": cont.record.extra["program"]["name"],
            "continuum left": _pct(cont.fraction_left),
            "DEM left": _pct(dem.fraction_left) if dem else "not run",
            "DEM status": (dem.record.status + (f" (STALE: {dem.stale})" if dem.stale else ""))
                          if dem else "-",
            "DEM made": _made(dem) if dem else "-",
            "DEM particles": dem.record.particles if dem else "-",
            "DEM d (um)": f"{1e6 * plan['diameter_m']:.4g}" if plan else "-",
            "DEM CPU min": f"{dem.record.cpu_s / 60:.2f}" if dem else "-"})
    return pd.DataFrame(rows)


def dem_verdict(checks) -> str:
    """Does the DEM rank the best and the worst program as the continuum does, by how much."""
    by_role = {role: (cont, dem) for role, cont, dem in checks}
    if "best" not in by_role:
        return " ".join(f"'{c.record.extra['program']['name']}': the DEM leaves "
                        + (f"{_pct(d.fraction_left)}" if d else "(not run)")
                        + f" where the continuum leaves {_pct(c.fraction_left)}." for _, c, d in checks)
    (best, dem_best), (worst, dem_worst) = by_role["best"], by_role["worst"]
    if dem_best is None or dem_worst is None:
        return "The DEM cross-check has not run both the best and the worst program yet."
    b, w = dem_best.fraction_left, dem_worst.fraction_left
    text = (f"The DEM {'ranks them the same way' if b < w else 'does not rank them the same way'}: "
            f"the continuum's best leaves {_pct(b)} in the DEM against its {_pct(best.fraction_left)}, "
            f"the worst {_pct(w)} against {_pct(worst.fraction_left)}.")
    if "best without vibration" in by_role and by_role["best without vibration"][1] is not None:
        cont, dem = by_role["best without vibration"]
        text += (f" Without vibration ('{cont.record.extra['program']['name']}') the DEM leaves "
                 f"{_pct(dem.fraction_left)} where the continuum leaves {_pct(cont.fraction_left)}"
                 + (": the DEM ranks it above the continuum's best" if dem.fraction_left < b else "")
                 + ".")
    return text


def dem_map_text(role: str) -> str:
    return (f"Trapped pockets of {'the best' if role == 'best' else 'this'} program in the DEM: "
            "its particles left at the end binned into the continuum's cells of the part "
            "(part/dem_map.py), cells above a solids fraction of 0.1, as the continuum's map:")


def _dem_maps(checks, figs: Path) -> list[tuple[str, str, dict, Path]]:
    """(role, program, map figures, PNG) of each DEM run whose files are here (an archived
    one has its count of particles left, not where they lie)."""
    from .dem_map import dem_trapped_map
    out = []
    for i, (role, cont, dem) in enumerate(checks, start=1):
        if dem is None:
            continue
        mesh_dir = dem.directory.parents[2] / "mesh" / dem.record.level
        rho_s = dem.record.extra["plan"]["density_kg_m3"]
        png = figs / f"dem_trapped_{i}.png"
        found = dem_trapped_map(dem.directory, mesh_dir, rho_s, png)
        if found is not None:
            out.append((role, cont.record.extra["program"]["name"], found, png))
    return out


def regions_table(runs, checks, regions) -> pd.DataFrame:
    """Each named region's share of its fill left, per program and engine (regions.py); a
    run without its files here (read from the archive) says so."""
    from .regions import continuum_shares, dem_shares
    dems = {id(c): (role, d) for role, c, d in checks if d is not None}
    rows = []
    for r in rank(runs):
        name = r.record.extra["program"]["name"]
        engines = [("continuum", r, continuum_shares(r.directory, regions))]
        if id(r) in dems:
            role, d = dems[id(r)]
            engines.append((f"DEM ({role})", d, dem_shares(d.directory, regions)))
        for engine, run, shares in engines:
            row = {"program": name, "engine": engine, "whole part": _pct(run.fraction_left)}
            for reg in regions:
                value = None if shares is None else shares[reg.name]
                row[reg.name] = ("no fields here (archived or unfinished run)" if shares is None else
                                 "-" if value is None else _pct(value))
            rows.append(row)
    return pd.DataFrame(rows)


REGIONS_TEXT = ("Share of each named region's fill left at the end (--region; the continuum's "
                "solids in the cells whose centres lie in the box, the DEM's particles: "
                "part/regions.py; the DEM's start is its fill before settling, so settling into "
                "a region shows above 100%).")


def mass_figure(runs, png: Path, checks=()) -> Path:
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for r in rank(runs):
        ax.plot(r.series.t_s, 100 * r.series.mass_left_fraction_1,
                label=r.record.extra["program"]["name"])
    for role, cont, dem in checks:
        if dem is not None:
            ax.plot(dem.series.t_s, 100 * dem.series.mass_left_fraction_1, ls="--",
                    label=f"DEM, {role}: {cont.record.extra['program']['name']}")
    ax.axhline(1.0, color="0.5", ls=":", lw=1)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("fill left in the part (%)")
    ax.set_ylim(0, 105)
    ax.legend(fontsize=7.5)
    fig.tight_layout()
    fig.savefig(png)
    plt.close(fig)
    return png


def write_report(runs, out: Path = REPORTS, checks=(), regions=()) -> Path:
    ordered = rank(runs)
    name = ordered[0].record.scene           # part-<name>
    figs = out / "figures" / name
    figs.mkdir(parents=True, exist_ok=True)
    figures = [("fill left against time (dashed: the DEM cross-check)",
                mass_figure(runs, figs / "mass.png", checks))]
    unmapped = []
    for i, r in enumerate(ordered, start=1):
        t = r.record.extra.get("trapped")
        if t and (r.directory / t["png"]).is_file():
            target = figs / f"trapped_{i}.png"
            shutil.copyfile(r.directory / t["png"], target)
            figures.append((f"{i}. {r.record.extra['program']['name']}: where the powder stays", target))
        elif t:
            unmapped.append(r.record.extra["program"]["name"])
    # an archived run keeps its map's numbers (run.json) but not the fields its picture is of
    no_map = (f"No map picture for {len(unmapped)} program(s) read from the archive without "
              f"their fields ({'; '.join(unmapped)}): the same command with `--force` runs them "
              "again and remakes them." if unmapped else "")
    unmapped_dem = [c.record.extra["program"]["name"] for _, c, d in checks
                    if d is not None and not (d.directory / "final.dump").is_file()]
    if unmapped_dem:
        no_map += (" " if no_map else "") + (
            f"No DEM map for {len(unmapped_dem)} DEM run(s) read from the archive "
            f"({'; '.join(unmapped_dem)}): the archive keeps their count of particles left, not "
            "where the particles lie.")
    best, worst = ordered[0], ordered[-1]
    mesh = best.record.extra["mesh"]
    cpu_min = sum(r.record.cpu_s for r in runs) / 60
    lead = (f"{len(runs)} program(s) on {name.removeprefix('part-')} at {best.record.level} "
            f"({mesh['cells']} cells, checkMesh {'OK' if mesh['ok'] else 'FAILED'}); "
            f"{best.record.extra['powder']} at a solids fraction of "
            f"{best.record.extra['as_printed_solids_fraction']:g} (as printed), "
            f"{1e6 * best.record.extra['initial_mass_kg']:.4g} mg; {cpu_min:.1f} CPU-min in all.")
    if len(runs) > 1:
        lead += (f" Best: '{best.record.extra['program']['name']}' leaves {_pct(best.fraction_left)}; "
                 f"worst: '{worst.record.extra['program']['name']}' leaves {_pct(worst.fraction_left)}.")
    ranking, models = ranking_table(runs), models_table(best)
    pockets = pockets_table(best.record.extra.get("trapped"))
    dem_maps = _dem_maps(checks, figs)
    figures += [(f"DEM, {role}: {prog}: where the powder stays", png) for role, prog, _, png in dem_maps]
    dem_best, dem_role = next(((m, role) for role, _, m, _ in dem_maps
                               if role in ("best", "this program")), (None, ""))
    md = [f"# powderbench part: {name}", "", lead, "", "## Programs, best first", "",
          markdown_table(ranking), "", "## Trapped pockets of the best program", ""]
    md += [markdown_table(pockets) if len(pockets) else "none above alpha 0.1", ""]
    where = regions_table(runs, checks, regions) if regions else None
    if where is not None:
        md += ["## Named regions", "", REGIONS_TEXT, "", markdown_table(where), ""]
    if checks:
        md += ["## DEM cross-check", "", dem_verdict(checks), "", markdown_table(dem_table(checks)), "",
               "Reductions of the DEM runs: "
               + "; ".join(next(d for _, _, d in checks if d).record.extra["reductions"])
               if any(d for _, _, d in checks) else "", ""]
        if dem_best is not None:
            md += [dem_map_text(dem_role), "", markdown_table(pockets_table(dem_best)), ""]
    md += ["## Models", "", markdown_table(models), "", "## Known limits", ""]
    md += [f"- {x}" for x in LIMITS] + ["", "## Figures", ""]
    md += markdown_figures(figures, f"figures/{name}") + ([no_map, ""] if no_map else [])
    md += [f"VTK of each map (ParaView): the `case/VTK/` folder of each run under "
           f"results/{name}/continuum/{best.record.level}/."]
    md_path = out / f"{name}.md"
    md_path.write_text("\n".join(md) + "\n")
    h = html_page_start(f"powderbench {name}", f"powderbench part: {name}",
                        f"{best.record.commit[:10]} {best.record.ended_utc}", lead)
    h.append("<h2>Programs, best first</h2>")
    h.append(html_table(ranking, "ranked by the share of the fill left at the end"))
    h.append("<h2>Trapped pockets of the best program</h2>")
    h.append(html_table(pockets, "cells above alpha 0.1 joined by shared faces") if len(pockets)
             else "<p>none above alpha 0.1</p>")
    if where is not None:
        h.append("<h2>Named regions</h2>" + html_table(where, REGIONS_TEXT))
    if checks:
        h.append("<h2>DEM cross-check</h2><p>" + html.escape(dem_verdict(checks)) + "</p>")
        h.append(html_table(dem_table(checks), "the same cavity and program in LIGGGHTS (part/dem.py)"))
        dems = [d for _, _, d in checks if d]
        if dems:
            h.append("<p>Reductions: " + html.escape("; ".join(dems[0].record.extra["reductions"])) + "</p>")
        if dem_best is not None:
            h.append(f"<p>{html.escape(dem_map_text(dem_role))}</p>")
            h.append(html_table(pockets_table(dem_best), "DEM cells above alpha 0.1 joined by shared faces"))
    h.append(html_gallery(figures))
    if no_map:
        h.append(f"<p>{html.escape(no_map)}</p>")
    h.append("<h2>Models</h2>" + html_table(models, "what ran and why"))
    h.append("<h2>Known limits</h2><ul>" + "".join(f"<li>{html.escape(x)}</li>" for x in LIMITS)
             + "</ul>")
    h.append(f"<p>VTK of each map: results/{html.escape(name)}/continuum/"
             f"{html.escape(best.record.level)}/&lt;program&gt;/case/VTK/</p></body></html>")
    html_path = out / f"{name}.html"
    html_path.write_text("\n".join(h) + "\n")
    return Path(shown(html_path))
