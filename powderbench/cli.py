"""The powderbench command line: `powderbench validate|explain|run|compare|report|archive|stress|sweep|tradeoff|closures|orifice|crossover|duct-study|part-mesh|part|scaling|seeds|view|bench-overhead|bench-closure|calibrate-c0|dem-check|doctor ...`."""
from __future__ import annotations

import argparse
import math
import signal
import sys

from .scenes import SceneError, load_scene, select_models, shipped_scenes
from . import engines
from .calibration.closure_names import CHUTE_CLOSURES
from .scenes.overrides import apply_overrides
from .slurm import add_options as slurm_options


def _run_options() -> dict[str, tuple[list[str], str]]:
    """{option: (engines that take it, help)} over the engines that load: each is a --flag
    of `powderbench run` (Engine.options)."""
    out: dict[str, tuple[list[str], str]] = {}
    for name in engines.NAMES:
        try:
            options = engines.get(name).options
        except NotImplementedError:
            continue
        for key, text in options.items():
            out.setdefault(key, ([], text))[0].append(name)
    return out


def _option_text(value: float) -> str:
    return str(int(value)) if float(value).is_integer() and abs(value) >= 1 else f"{value:g}"


class _Version(argparse.Action):
    """--version, asking git for the commit only when it is given."""

    def __call__(self, parser, namespace, values, option_string=None):
        from . import __version__
        from .runs.provenance import git_state
        commit, clean = git_state()
        print(f"powderbench {__version__} (commit {commit}"
              f"{'' if clean in (True, None) else ', modified'})")
        parser.exit()


def kind_option(p: argparse.ArgumentParser) -> None:
    # kept in step with tradeoff.sweep.KINDS without importing the trade-off package here
    p.add_argument("--kind", choices=("all", "ladder", "knobs"), default="all",
                   help="which rungs: the resolution ladders, the speed knobs' rungs, or all "
                        "(default)")


def _complain(text: str) -> None:
    """INVALID, REFUSED and ERROR lines go to stderr; results and tables to stdout."""
    print(text, file=sys.stderr)


def _scene_args(names: list[str]) -> list[str]:
    return names or [p.stem for p in shipped_scenes()]


def cmd_validate(args: argparse.Namespace) -> int:
    failed = 0
    for name in _scene_args(args.scenes):
        try:
            scene = load_scene(name)
        except SceneError as err:
            failed += 1
            _complain(f"INVALID {err}")
            continue
        print(f"ok      {scene.name}: {scene.geometry.kind}, {scene.powder.name}, "
              f"levels {', '.join(scene.levels)}")
    return 1 if failed else 0


def cmd_explain(args: argparse.Namespace) -> int:
    status = 0
    for name in _scene_args(args.scenes):
        try:
            scene = load_scene(name)
        except SceneError as err:
            _complain(f"INVALID {err}")
            status = 1
            continue
        sel = select_models(scene)
        print(f"{scene.name}: {scene.description}")
        print(f"  Geldart group {sel.geldart.group}: {sel.geldart.reason}")
        print(f"  continuum geometry: {sel.continuum_geometry}")
        for engine in engines.NAMES:
            unfit = engines.get(engine).not_applicable(scene)
            print(f"  {engine}:" + (f" not applicable: {unfit}" if unfit else ""))
            for c in engines.get(engine).models(scene):
                mark = "on " if c.active else "off"
                print(f"    [{mark}] {c.name}: {c.detail}\n          why: {c.reason}")
        for w in sel.warnings:
            print(f"  warning: {w}")
        print()
    return status


def cmd_scene_schema(args: argparse.Namespace) -> int:
    """The scene files' JSON schema (from the pydantic model), for editors that validate
    TOML against one (e.g. taplo, Even Better TOML)."""
    import json
    from .scenes.schema import Scene
    schema = Scene.model_json_schema()
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    text = json.dumps(schema, indent=2) + "\n"
    if args.output == "-":
        sys.stdout.write(text)
    else:
        from pathlib import Path
        Path(args.output).write_text(text)
        print(f"wrote {args.output}")
    return 0


def cmd_doctor(args: argparse.Namespace) -> int:
    from .doctor import run_checks
    checks = run_checks()
    width = max(len(c.name) for c in checks)
    for c in checks:
        print(f"{'ok     ' if c.ok else 'MISSING'} {c.name:<{width}}  {c.detail}")
        if not c.ok:
            print(f"        fix: {c.fix}")
    return 0 if all(c.ok for c in checks) else 1


def cmd_run(args: argparse.Namespace) -> int:
    """Run scenes through one engine; one scene's failure does not stop the next."""
    try:
        engine = engines.get(args.engine)
    except NotImplementedError as err:
        _complain(f"ERROR {err}")
        return 2
    known = _run_options()
    options = {k: getattr(args, k) for k in known if getattr(args, k, None) is not None}
    for key in sorted(set(options) - set(engine.options)):
        _complain(f"ERROR --{key.replace('_', '-')} applies to --engine {' or '.join(known[key][0])} only")
        return 2
    failed = 0
    for name in _scene_args(args.scenes):
        try:
            scene = load_scene(name)
            variant = None
            if args.set:
                scene, variant = apply_overrides(scene, args.set)
            # a run with options of its own goes to a folder of its own, beside the
            # default run (an ensemble over --seed keeps every member)
            variant = "_".join(filter(None, [variant] + [f"{k}_{_option_text(options[k])}" for k in sorted(options)])) or None
            records = engine.run(scene, args.level, args.np, force=args.force, variant=variant,
                                 options=options)
        except engines.NotApplicable as why:
            print(f"NOT APPLICABLE {name} ({args.engine}): {why}")
            continue
        except (SceneError, engine.RefusedScene) as err:
            _complain(f"REFUSED {name}: {err}")
            failed += 1
            continue
        except KeyboardInterrupt:
            print(f"\ninterrupted: {name} is recorded as interrupted and resumes on the next run")
            return 130
        for r in records:
            where = f"{r.scene}/{r.engine}/{r.level}" + (f"/{r.variant}" if r.variant else "")
            line = (f"{r.status:<11} {where}: {r.simulated_s:.4g} s simulated in {r.steps} steps, "
                    f"cpu {r.cpu_s:.1f} s, peak {r.peak_memory_MiB:.0f} MiB")
            if r.mass_balance_error is not None:
                line += f", mass balance {r.mass_balance_error:.2g}"
            print(line + (f"\n            {r.message}" if r.message else ""))
            failed += r.status != "complete"
    return 1 if failed else 0


def cmd_dem_check(args: argparse.Namespace) -> int:
    from .dem.checks import main as check
    return check(args.scenes, args.level)


def cmd_calibrate_c0(args: argparse.Namespace) -> int:
    from .continuum.calibrate import calibrate
    from .tradeoff import c0_transfer
    from .tradeoff.rungs import rungs
    try:
        scene = load_scene(args.scene)
    except SceneError as err:
        _complain(f"INVALID {err}")
        return 1
    ladder = rungs(scene, "continuum")
    for name in ("rung", "match_rung"):
        value = getattr(args, name)
        if value is not None and not 0 <= value < len(ladder):
            _complain(f"ERROR --{name.replace('_', '-')} {value}: {scene.name} has "
                  + (f"continuum rungs 0-{len(ladder) - 1} (ladder.continuum.cell_size_m)"
                     if ladder else "no continuum [ladder]"))
            return 2
    time_to_empty = args.time_to_empty
    if args.match_rung is not None:
        rate, why = c0_transfer.reference_rate_kg_s(scene, args.match_rung)
        if why:
            _complain(f"ERROR --match-rung {args.match_rung}: no current Eq 39 rate ({why}); run it "
                  f"first: python -m powderbench.tradeoff.sweep rung {scene.name} continuum "
                  f"{args.match_rung}")
            return 2
        time_to_empty = scene.fill.mass_kg / rate
        print(f"reference: {ladder[args.match_rung].level_name} "
              f"(h = {ladder[args.match_rung].level.continuum.cell_size_m:g} m) at C0 = "
              f"{scene.powder.cohesion.c0:g}: {1e3 * rate:.4g} g/s")
    if time_to_empty is None:
        _complain("ERROR give --time-to-empty (s) or --match-rung")
        return 2
    level = args.level
    if args.rung is not None:
        scene, level = ladder[args.rung].scene, ladder[args.rung].level_name
    return calibrate(scene, level, time_to_empty, args.c0_low, args.c0_high,
                     args.max_runs, args.rel_tol)


def cmd_calibrate(args: argparse.Namespace) -> int:
    """The powder's DEM calibration tests, the mu(I) and wall-friction fits, and the
    calibrated powder file (powders/calibrated/<name>.toml)."""
    from .calibration import calibrate as cal
    from .calibration.powder import load_powder
    from .calibration.run import TestInterrupted
    try:
        powder = load_powder(args.powder)
    except SceneError as err:
        _complain(f"INVALID {err}")
        return 1
    unknown = [a for a in args.check_angle or () if not any(math.isclose(a, s) for s in powder.chute.angles_deg)]
    if unknown:
        _complain(f"INVALID --check-angle = {unknown[0]:g} deg: allowed the powder's chute angles "
                  f"{', '.join(f'{a:g}' for a in sorted(powder.chute.angles_deg))} deg")
        return 2
    # a check the powder file does not list would run nothing: refused, naming the file's list
    chute = powder.chute
    for option, given, listed, same, unit in (
            ("--check-closure", args.check_closure, chute.continuum_closure, str.__eq__, ""),
            ("--check-cells", args.check_cells, chute.continuum_cell_diameters, math.isclose,
             " particle diameters")):
        for g in given or ():
            if not any(same(g, x) for x in listed):
                _complain(f"INVALID {option} = {g:g}{unit}" if unit else f"INVALID {option} = {g}")
                _complain(f"  allowed the powder file's chute list: "
                          f"{', '.join(x if isinstance(x, str) else f'{x:g}' for x in listed)}{unit} "
                          f"(powders/{powder.name}.toml)")
                return 2
    if args.hoppers:
        from .calibration import hoppers
        failed = hoppers.run_missing(args.jobs) if args.run else 0
        print("\n".join(hoppers.table_lines(hoppers.table())))
        return 1 if failed else 0
    try:
        records = cal.run_all(powder, force=args.force) if not args.report_only else \
            cal.recorded(powder)
    except TestInterrupted as err:
        _complain(f"INTERRUPTED {err}")
        return 130
    result = cal.calibrate(powder, records)
    failed = [r for r in records if not r.complete]
    # the continuum's check needs the chutes' fit, not the draining box
    if not [r for r in failed if r in result.chutes + result.walls] and not args.no_continuum:
        cal.check_continuum(result, force=args.force, run_missing=not args.report_only,
                            angles_deg=args.check_angle, closures=args.check_closure,
                            cells=args.check_cells)
    path = None
    if args.check_angle or args.check_closure or args.check_cells:
        print("--check-angle / --check-closure / --check-cells: a partial check; the calibrated "
              "file is written by a run over every angle, closure and cell size")
    elif not failed and not args.report_only:
        path = cal.write_calibrated(result)
    cal.print_summary(result, path)
    report = cal.write_report(result)
    print(f"wrote {report}")
    for r in failed:
        _complain(f"{r.status.upper()} {r.level}: {r.message.strip()[:300]}")
    return 1 if failed else 0


def cmd_compare(args: argparse.Namespace) -> int:
    from .comparisons.orchestrate import compare, compare_on_slurm
    chosen = tuple(args.engine) if args.engine else engines.NAMES
    if args.executor == "slurm":
        from .slurm import options_from
        return compare_on_slurm(args.level, args.scenes or None, force=args.force,
                                np_ranks=args.np, names_of_engines=chosen,
                                options=options_from(args), wait=args.wait)
    return compare(args.level, args.scenes or None, force=args.force, np_ranks=args.np,
                   workers=args.jobs, names_of_engines=chosen, sections=_report_sections)


def _report_sections() -> list:
    """The comparison report's added sections: the calibrated powder in the hoppers."""
    from .calibration import hoppers
    return [hoppers.report_section()]


def cmd_status(args: argparse.Namespace) -> int:
    from .slurm import status_lines
    print("\n".join(status_lines(last=args.last)))
    return 0


def cmd_report(args: argparse.Namespace) -> int:
    from .comparisons.report import write_report
    for path in write_report(args.level, args.scenes or None, sections=_report_sections()):
        print(f"wrote {path}")
    return 0


def cmd_archive(args: argparse.Namespace) -> int:
    """Copy complete, current runs of results/ into benchmarks/ (committed), or rerun one
    archived run and compare (--verify)."""
    from .paths import RESULTS, shown
    from .runs import archive
    if args.verify:
        from .comparisons import verify
        verdicts = verify.verify(*args.verify)
        print(verify.report(verdicts))
        return 0 if verdicts and all(v.ok for v in verdicts) else 1
    dirs = archive.runs_below(RESULTS, args.scenes or None, args.level)
    if not dirs:
        print(f"nothing to archive: no run.json below {shown(RESULTS)}/"
              + (f" for {', '.join(args.scenes)}" if args.scenes else "")
              + (f" at level {args.level}" if args.level else ""))
        return 1
    refused = 0
    for d in dirs:
        o = archive.archive_run(d, RESULTS, allow_dirty=args.allow_dirty)
        refused += o.action == "refused"
        print(f"{o.action:<9} {d.relative_to(RESULTS)}" + (f": {o.why}" if o.why and o.action == "refused" else ""))
    size = archive.size_bytes()
    over = size > archive.BUDGET_BYTES
    print(f"{shown(archive.root())}/: "
          f"{size / 1e6:.2f} MB of the {archive.BUDGET_BYTES / 1e6:.0f} MB budget"
          + (" (OVER: tests/unit/test_archive.py fails)" if over else "")
          + "; commit it with `git add benchmarks`")
    return 1 if over or refused else 0


def cmd_stress(args: argparse.Namespace) -> int:
    """The stability matrix: every case against its written expectation; exit
    1 if any case misses it."""
    from .stress import matrix, runner, table
    if args.edges:
        return _stress_edges(args)
    try:
        cases = matrix.select(args.case, fast=args.fast)
    except KeyError as err:
        _complain(f"ERROR {err.args[0]}")
        return 2
    if args.executor == "slurm":
        from . import slurm
        force = ["--force"] if args.force else []
        tasks = [slurm.Task(slurm.python_argv("stress", "--case", c.id, "--no-table", *force),
                            c.scene, c.engine, expected_s=slurm.DEFAULT_EXPECTED_S.get(c.level, math.nan))
                 for c in cases]
        # the table job finds every case's observation recorded and reuses it
        report = slurm.python_argv("stress", *[a for c in cases for a in ("--case", c.id)])
        return slurm.submit_and_tell(tasks, "smoke", "powderbench-stress", slurm.options_from(args),
                                     report, args.wait)
    observed = runner.run_matrix(cases, force=args.force)
    if args.no_table:
        return 1 if any(not o.passes for o in observed) else 0
    frame = table.write(table.collect())
    shown = frame[frame["case"].isin([c.id for c in cases])]
    with __import__("pandas").option_context("display.max_colwidth", 60, "display.width", 200):
        print(shown[["case", "engine", "expected", "observed", "met", "stressed quantity",
                     "time step reached", "message"]].to_string(index=False))
    missed = [o.case for o in observed if not o.passes]
    known = [o.case for o in observed if o.verdict == "known miss"]
    print(f"\n{len(observed) - len(missed) - len(known)} of {len(observed)} cases meet their "
          "expectation" + (f"; known misses: {', '.join(known)}" if known else "")
          + (f"; missed: {', '.join(missed)}" if missed else "")
          + "\nwrote reports/stability.md, reports/stability.csv")
    return 1 if missed else 0


def _stress_edges(args: argparse.Namespace) -> int:
    """`stress --edges`: every scene's bounded inputs at their accepted extremes, run at
    smoke in both engines (stress/edges.py), into results/stress-edges/ and
    reports/stability-edges.{md,csv}; exit 1 if an accepted input fails at run time."""
    from .stress import edges, runner, table
    cases = edges.edge_cases(args.scene or None)
    root = runner.STRESS_ROOT.parent / "stress-edges"
    observed = runner.run_matrix(cases, force=args.force, root=root)
    table.write(observed, name="stability-edges", title="Edges of the accepted input space")
    failed = [o.case for o in observed if not o.passes]
    print(f"\n{len(observed) - len(failed)} of {len(observed)} edges hold"
          + (f"; failing at run time: {', '.join(failed)}" if failed else "")
          + "\nwrote reports/stability-edges.md, reports/stability-edges.csv")
    return 1 if failed else 0


def cmd_bench_closure(args: argparse.Namespace) -> int:
    import statistics
    from .continuum.benchmark import closure_overhead
    result = closure_overhead(args.scene, args.level, args.repeats + 1)
    # the first interleaved round meets the runner's finished cases, which end at once (they
    # start from their latest time); it only clears them, so it is dropped
    times = {name: values[1:] for name, values in result["times_s"].items()}
    med = {name: statistics.median(values) for name, values in times.items()}
    print(f"{args.scene} at {args.level}, solver only, {args.repeats} interleaved repeats")
    for name, values in times.items():
        print(f"  {name:<20} wall s: " + ", ".join(f"{v:.2f}" for v in values)
              + f"  (median {med[name]:.2f})")
    print(f"ratio mu(I) + wall friction / stock JohnsonJacksonSchaeffer: "
          f"{med['muI + wall friction'] / med['stock']:.3f} (target <= 1.10)")
    return 0


def cmd_bench_overhead(args: argparse.Namespace) -> int:
    from .continuum.benchmark import main as bench
    return bench(args.steps, args.repeats)


def cmd_sweep(args: argparse.Namespace) -> int:
    """Run one scene's ladder through one engine, then its GCI lines."""
    from .tradeoff import report as tradeoff_report
    from .tradeoff.sweep import sweep, sweep_on_slurm
    if args.executor == "slurm":
        from .slurm import options_from
        return sweep_on_slurm([args.scene], (args.engine,), force=args.force, np_ranks=args.np,
                              options=options_from(args), wait=args.wait, kind=args.kind)
    try:
        tasks = sweep([args.scene], (args.engine,), jobs=args.jobs, force=args.force,
                      np_ranks=args.np, kind=args.kind)
    except SceneError as err:
        _complain(f"INVALID {err}")
        return 1
    if not tasks:
        return 1
    results, _, _ = tradeoff_report.analysis.analyse([args.scene])
    for st in results:   # this engine's ladder only
        st.ladders = {e: lad for e, lad in st.ladders.items() if e == args.engine}
    print("\nGCI and observed orders (three finest rungs):")
    print(tradeoff_report.gci_text(results))
    return 0 if all(t.status == "complete" for t in tasks) else 1


def cmd_tradeoff(args: argparse.Namespace) -> int:
    """The ladders of the trade-off scenes through both engines, then reports/tradeoff.*"""
    from .tradeoff import report as tradeoff_report
    from .tradeoff.sweep import TRADEOFF_SCENES, sweep
    scenes = args.scenes or list(TRADEOFF_SCENES)
    wall, status = None, 0
    if args.executor == "slurm" and not args.report_only:
        from .slurm import options_from
        from .tradeoff.sweep import sweep_on_slurm
        return sweep_on_slurm(scenes, force=args.force, np_ranks=args.np,
                              options=options_from(args), wait=args.wait, kind=args.kind)
    if not args.report_only:
        import time
        t0 = time.monotonic()
        try:
            tasks = sweep(scenes, jobs=args.jobs, force=args.force, np_ranks=args.np,
                          kind=args.kind)
        except KeyboardInterrupt:
            print("interrupted: writing the report of what exists")
            tasks, status = [], 130
        wall = time.monotonic() - t0
        status = status or (0 if all(t.status == "complete" for t in tasks) else 1)
    tradeoff_report.main(scenes, wall_s=wall)
    return status


def cmd_closures(args: argparse.Namespace) -> int:
    """The closure study (studies/closures.toml): run what is missing, print its table."""
    from .reporting import markdown_table
    from .tradeoff import closures
    study = closures.load_study()
    failed = closures.run_missing(study, jobs=args.jobs, force=args.force) if args.run else 0
    table = closures.table_text(closures.study_frame(study))
    print(markdown_table(table.drop(columns=["what"])))
    return 1 if failed else 0


def cmd_duct_study(args: argparse.Namespace) -> int:
    """The duct study (studies/duct.toml): run what is missing in study order, then write
    reports/duct.{html,md} from what exists."""
    from .duct import report, study
    plan = study.load_study()
    failed = study.run_missing(plan, args.sweep or None, args.engine or None,
                               refresh=args.refresh) if args.run else 0
    report.write_report(plan)
    return 1 if failed else 0


def cmd_part_mesh(args: argparse.Namespace) -> int:
    """A part's cavity checked and meshed (powderbench/part/): refusals before compute."""
    from .part.check import check_and_mesh
    from .part.surface import PartRefusal
    try:
        r = check_and_mesh(args.part, args.units, args.outlet, args.level)
    except PartRefusal as err:
        _complain(f"REFUSED {err}")
        return 2
    except RuntimeError as err:
        _complain(f"ERROR {err}")
        return 1
    m = r["mesh"]
    print(f"{args.part}: {1e9 * r['volume_m3']:.4g} mm3, thinnest {1e3 * r['thinnest_m']:.3g} mm "
          f"({r['cells_across_thinnest']:.3g} cells of {1e3 * r['cell_size_m']:g} mm); mesh "
          f"{'OK' if m['ok'] else 'FAILED ' + str(m['failed_checks']) + ' checks'}: {m['cells']} cells, "
          f"non-orthogonality {m['max_non_orthogonality_deg']:.3g} deg, skewness "
          f"{m['max_skewness']:.3g}, patches " + ", ".join(f"{k} {v}" for k, v in m["patches"].items()))
    print(f"wrote {r['directory']} (mesh.json; open case.foam in ParaView)")
    return 0 if m["ok"] else 1


def cmd_part(args: argparse.Namespace) -> int:
    """A part drained under a program (or the search's programs): reports/part-<name>.html."""
    from .part import report, run as part_run, search
    from .part.archiving import archive_done
    from .part.program import load_program
    from .part.surface import PartRefusal
    from .scenes.errors import SceneError
    try:
        regions = _part_regions(args)
        if args.search and args.executor == "slurm":
            return _part_search_on_slurm(args)
        if args.search and args.report_only:
            runs = search.searched_runs(args.part, args.units, args.outlet, args.powder,
                                        args.level, args.search_seconds)
        elif args.search:
            runs = search.search_programs(args.part, args.units, args.outlet, args.powder,
                                          args.level, args.search_seconds, args.search_index,
                                          force=args.force, keep=args.archive)
        elif args.program:
            program = load_program(args.program)
            runs = [part_run.run_part(args.part, args.units, args.outlet, args.powder,
                                      program, args.level, force=args.force)]
            said = archive_done(runs[0]) if args.archive else ""
            if said:
                print(said)
        else:
            _complain("REFUSED give --program PROGRAM.toml (parts/programs/ has examples) or --search")
            return 2
    except (PartRefusal, SceneError) as err:
        _complain(f"REFUSED {err}")
        return 2
    except KeyboardInterrupt:
        _complain("interrupted: the run resumes from its newest write when run again")
        return 130
    if not runs:
        _complain("no run of the search exists yet: run it first (--search)")
        return 1
    for r in runs:
        left = r.fraction_left
        empty = r.time_to_empty_s
        print(f"{r.record.extra['program']['name']}: {r.record.status}, {100 * left:.4g}% of the fill "
              f"left at {r.record.simulated_s:.3g} s, "
              + (f"empty (1%) at {empty:.3g} s" if empty is not None else "not empty (1%)")
              + f", {r.record.cpu_s / 60:.2f} CPU-min")
    checks = []
    if args.dem_check and args.search_index is None:
        from .part import dem
        try:
            if args.search:
                checks = dem.cross_check(args.part, args.units, args.outlet, args.powder,
                                         args.level, runs, run=not args.report_only)
            else:
                checks = [("this program", runs[0], dem.run_part_dem(
                    args.part, args.units, args.outlet, args.powder, program, args.level,
                    force=args.force))]
        except PartRefusal as err:
            _complain(f"REFUSED --dem-check: {err}")
            return 2
        except KeyboardInterrupt:
            _complain("interrupted: the DEM cross-check reruns its unfinished program from its fill")
            return 130
        for role, cont, d in checks:
            said = archive_done(d) if args.archive and d is not None else ""
            print(f"DEM, {role}: {cont.record.extra['program']['name']}: "
                  + (f"{d.record.status}, {100 * d.fraction_left:.4g}% left (continuum "
                     f"{100 * cont.fraction_left:.4g}%), {d.record.particles} particles, "
                     f"{d.record.cpu_s / 60:.2f} CPU-min" if d else "not run"))
            if said:
                print(f"  {said}")
    if args.search_index is None:
        print(f"wrote {report.write_report(runs, checks=checks, regions=regions)}")
    return 0 if all(r.record.status == "complete" for r in runs) and \
        all(d and d.record.status == "complete" for _, _, d in checks) else 1


def _part_regions(args: argparse.Namespace) -> list:
    """--region boxes parsed and checked against the part's bounds before any run."""
    from .part.check import check_and_mesh
    from .part.regions import check_regions, parse_region
    regions = [parse_region(text, args.units) for text in args.region]
    if regions:
        check_regions(regions, check_and_mesh(args.part, args.units, args.outlet, args.level)["bounds_m"])
    return regions


def _part_search_on_slurm(args: argparse.Namespace) -> int:
    """The search as a job array (one program per task) and its report as a job after it;
    the part is meshed here first, so a bad part is refused before anything is queued."""
    from pathlib import Path as _Path
    from .part import search
    from .slurm import Task, options_from, python_argv, submit_and_tell
    mesh, programs = search.prepare(args.part, args.units, args.outlet, args.level,
                                    args.search_seconds)
    name = _Path(mesh["directory"]).parent.parent.name
    common = [str(_Path(args.part).resolve()), "--units", args.units, "--outlet", args.outlet,
              "--powder", args.powder, "--level", args.level, "--search"]
    if args.search_seconds is not None:
        common += ["--search-seconds", repr(args.search_seconds)]
    if args.archive:
        common.append("--archive")
    tasks = [Task(python_argv("part", *common, "--search-index", str(i)), name, "continuum",
                  level=args.level) for i in range(len(programs))]
    return submit_and_tell(tasks, args.level, f"pb-{name}", options_from(args),
                           python_argv("part", *common, "--report-only",
                                       *[a for text in args.region for a in ("--region", text)]),
                           args.wait)


def cmd_view(args: argparse.Namespace) -> int:
    """The ParaView command that opens a run (both engines' runs of a scene side by side
    when --engine is not given)."""
    from .runs import run_dir
    files = []
    names = [args.engine] if args.engine else list(engines.models())
    for name in names:
        directory = run_dir(args.scene, name, args.level, args.variant)
        if args.variant and not directory.is_dir():
            near = engines.same_sweep_value(args.variant, (p.name for p in directory.parent.glob("*")))
            directory = directory.parent / near[0] if near else directory
        found = engines.get(name).viewer_files(directory)
        if not found:
            _complain(f"ERROR {directory}: no {name} files to open (run it first: powderbench run "
                      f"{args.scene} --engine {name} --level {args.level})")
        files += found
    if not files:
        return 1
    import shlex
    print("paraview " + " ".join(shlex.quote(str(f)) for f in files))
    return 0


def cmd_scaling(args: argparse.Namespace) -> int:
    """Strong scaling: the run at each rank count (reused when made), then the table."""
    from . import scaling
    ranks = sorted(set([1] + (args.ranks or [2])))
    if not args.report_only:
        scaling.run_ranks(args.scene, args.engine, args.level, ranks)
    print(scaling.text(scaling.table(args.scene, args.engine, args.level, ranks),
                       args.scene, args.engine, args.level))
    return 0


def cmd_seeds(args: argparse.Namespace) -> int:
    """The DEM's seed members of each scene's own cases at a level (comparisons/seeds.py):
    run what is missing (--run), then print each case's spread."""
    from .comparisons import collect, seeds
    names = _scene_args(args.scenes)
    rung_names = [n for n in names if args.level not in load_scene(n).levels]
    if rung_names:
        return _rung_seeds(rung_names, args.level, args.run)
    failed = 0
    if args.run:
        engine = engines.get("dem")
        for name in names:
            for case, one in engine.variant_scenes(load_scene(name)):
                for seed in seeds.EXTRA_SEEDS:
                    records = engine.run(one, args.level, options={"seed": seed},
                                         variant=seeds.variant(case, seed))
                    failed += sum(not r.complete for r in records)
    frame = collect.summary_frame(args.level, names)
    shown = frame[(frame.engine == "dem") & frame.seed_members.notna()]
    for _, r in shown.iterrows():
        unit = "mm" if r.seed_metric == "bed_mean_m" else r.rate_unit
        scale = 1000.0 if r.seed_metric == "bed_mean_m" else 1.0
        print(f"{r.scene} {r.variant or '-'}: {r.seed_metric} {scale * r[r.seed_metric]:.5g} {unit}; "
              f"{int(r.seed_members)} seeds {scale * r.seed_min:.5g}-{scale * r.seed_max:.5g} {unit}, "
              f"sd {100 * r.seed_sd_rel:.2f}%")
    if shown.empty:
        print(f"no DEM case at level {args.level} has seed members yet (run with --run)")
    return 1 if failed else 0


def _rung_seeds(names: list[str], level: str, run: bool) -> int:
    """Seed members of a trade-off rung (`--level ladder0`, or a knob rung's level): the
    rung's own scene and options with each extra seed, in results/<scene>/dem/<rung>/seed_<N>/."""
    from .comparisons import seeds
    from .paths import RESULTS
    from .scenes import scene_hash
    from .tradeoff.rungs import knob_rungs, rungs
    from .tradeoff.study_runs import seed_spread
    engine, failed = engines.get("dem"), 0
    for name in names:
        scene = load_scene(name)
        dem_rungs = rungs(scene, "dem") + knob_rungs(scene, "dem")
        found = [r for r in dem_rungs if r.level_name == level]
        if not found:
            known = sorted(set(scene.levels) | {r.level_name for r in dem_rungs})
            _complain(f"INVALID {name}: level = {level!r} is neither a level of the scene nor "
                      f"one of its DEM rungs (allowed: {', '.join(known)})")
            return 2
        rung = found[0]
        if run:
            for seed in seeds.EXTRA_SEEDS:
                records = engine.run(rung.scene, level, options={**(rung.option_dict or {}), "seed": seed},
                                     variant=seeds.variant("", seed))
                failed += sum(not r.complete for r in records)
        spread = seed_spread(name, level, None, scene_hash(rung.scene), RESULTS)
        if spread:
            print(f"{name} {level}: {spread['seed_metric']} over {spread['seed_members']} seeds "
                  f"{spread['seed_min']:.5g}-{spread['seed_max']:.5g}, sd {100 * spread['seed_sd_rel']:.2f}%")
        else:
            print(f"{name} {level}: no complete rung with seed members yet (run with --run; the "
                  f"rung itself: powderbench sweep {name} --engine dem)")
    return 1 if failed else 0


def cmd_orifice(args: argparse.Namespace) -> int:
    """The orifice study (studies/orifice.toml): run what is missing, print the fit."""
    from .reporting import markdown_table
    from .tradeoff import orifice
    study = orifice.load_study()
    failed = orifice.run_missing(study, jobs=args.jobs) if args.run else 0
    print(markdown_table(orifice.table_text(orifice.study_frame(study))))
    return 1 if failed else 0


def cmd_crossover(args: argparse.Namespace) -> int:
    """The crossover study (studies/crossover.toml): run what is missing, print the table
    and the crossover diameter."""
    from .reporting import markdown_table
    from .tradeoff import crossover
    study = crossover.load_study()
    failed = crossover.run_missing(study, jobs=args.jobs, engines_=args.engine or crossover.ENGINES) \
        if args.run else 0
    frame = crossover.study_frame(study)
    print(markdown_table(crossover.table_text(frame)))
    print(crossover.crossover_text(frame))
    return 1 if failed else 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="powderbench", description=__doc__)
    parser.add_argument("--version", action=_Version, nargs=0,
                        help="print the release and the commit, then exit")
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("validate", help="check scene files before any compute is spent")
    p.add_argument("scenes", nargs="*", help="scene files or shipped scene names (default: all)")
    p.set_defaults(func=cmd_validate)
    p = sub.add_parser("scene-schema", help="write the scene files' JSON schema (for editors)")
    p.add_argument("output", nargs="?", default="-", help="file to write (default: stdout)")
    p.set_defaults(func=cmd_scene_schema)
    p = sub.add_parser("explain", help="print the models each engine will use, and why")
    p.add_argument("scenes", nargs="*", help="scene files or shipped scene names (default: all)")
    p.set_defaults(func=cmd_explain)
    p = sub.add_parser("run", help="run scenes through one engine; results/<scene>/<engine>/<level>/")
    p.add_argument("scenes", nargs="*", help="scene files or shipped scene names (default: all)")
    p.add_argument("--engine", choices=engines.NAMES, required=True)
    p.add_argument("--level", default="smoke", help="fidelity level of the scene (default: smoke)")
    p.add_argument("--np", type=int, default=1, help="MPI ranks (default 1)")
    p.add_argument("--force", action="store_true", help="rerun even if a valid result exists")
    p.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                   help="override a scene field (dotted, e.g. operations.vibration.0."
                        "frequency_Hz=30); runs that one variant instead of the scene's sweep, "
                        "in results/<scene>/<engine>/<level>/<field>_<value>/")
    for key, (takers, text) in _run_options().items():
        p.add_argument(f"--{key.replace('_', '-')}", type=float, default=None,
                       help=f"{' and '.join(takers)}: {text}")
    p.set_defaults(func=cmd_run)
    p = sub.add_parser("dem-check", help="DEM checks at a level: Beverloo ratio of the hoppers, "
                                         "bed expansion with Gamma, particle balance")
    p.add_argument("scenes", nargs="*", help="scenes (default: conical_hopper slot_hopper "
                                             "vibrated_bed)")
    p.add_argument("--level", default="standard")
    p.set_defaults(func=cmd_dem_check)
    p = sub.add_parser("calibrate-c0", help="find the cohesion factor C0 whose pseudo-steady "
                                             "rate matches a measured Hall time to empty")
    p.add_argument("scene")
    p.add_argument("--time-to-empty", type=float, default=None, help="measured time, s")
    p.add_argument("--level", default="standard")
    p.add_argument("--rung", type=int, default=None,
                   help="calibrate on this continuum rung of the scene's [ladder] instead of --level")
    p.add_argument("--match-rung", type=int, default=None,
                   help="target: the Eq 39 rate of this continuum rung at the scene's own C0 "
                        "(does C0 carry between meshes?) instead of --time-to-empty")
    p.add_argument("--c0-low", type=float, default=0.5)
    p.add_argument("--c0-high", type=float, default=50.0)
    p.add_argument("--max-runs", type=int, default=6)
    p.add_argument("--rel-tol", type=float, default=0.02, help="relative tolerance on the rate")
    p.set_defaults(func=cmd_calibrate_c0)
    p = sub.add_parser("calibrate", help="a powder's DEM calibration tests (chutes on a rough base, "
                                          "a flat wall), the mu(I) and wall-friction fits, and "
                                          "powders/calibrated/<name>.toml")
    p.add_argument("powder", help="a powder file's name (powders/<name>.toml)")
    p.add_argument("--force", action="store_true", help="run every test again")
    p.add_argument("--report-only", action="store_true",
                   help="fit and report the tests already run (results/ or the archive); run none")
    p.add_argument("--no-continuum", action="store_true",
                   help="skip the continuum's run of the steady chutes with the fitted mu(I)")
    p.add_argument("--hoppers", action="store_true",
                   help="the calibrated powder in the hoppers (studies/calibration.toml): DEM, "
                        "continuum before and after, at two openings each")
    p.add_argument("--check-angle", type=float, action="append", metavar="DEG",
                   help="run the continuum's chute check at this angle only (repeatable; the "
                        "others are read as they stand; the calibrated file is not rewritten)")
    p.add_argument("--check-closure", action="append", choices=CHUTE_CLOSURES,
                   help="run the continuum's chute check with this closure only (repeatable, as "
                        "--check-angle)")
    p.add_argument("--check-cells", type=float, action="append", metavar="D",
                   help="run the continuum's chute check at this cell size only, in particle "
                        "diameters (repeatable, as --check-angle; one of the powder file's "
                        "chute.continuum_cell_diameters)")
    p.add_argument("--run", action="store_true", help="with --hoppers: run the missing runs first")
    p.add_argument("--jobs", type=int, default=1, help="with --hoppers --run: runs at a time")
    p.set_defaults(func=cmd_calibrate)
    p = sub.add_parser("compare", help="every scene through both engines at a level (valid results "
                                        "reused), then the report in reports/")
    p.add_argument("scenes", nargs="*", help="shipped scene names (default: all)")
    p.add_argument("--level", default="standard", help="fidelity level (default: standard)")
    p.add_argument("--force", action="store_true", help="rerun even valid results")
    p.add_argument("--np", type=int, default=1, help="MPI ranks per run (default 1)")
    p.add_argument("--jobs", type=int, default=1, help="runs at a time (default 1)")
    p.add_argument("--engine", action="append", choices=engines.NAMES, default=[],
                   help="only this engine (repeatable; default: every engine)")
    slurm_options(p)
    p.set_defaults(func=cmd_compare)
    p = sub.add_parser("status", help="the last Slurm submissions: each task's state")
    p.add_argument("--last", type=int, default=3, help="how many submissions (default 3)")
    p.set_defaults(func=cmd_status)
    p = sub.add_parser("report", help="write reports/report-<level>.{html,md}, summary-<level>.csv and figures "
                                       "from the results as they are")
    p.add_argument("scenes", nargs="*", help="shipped scene names (default: all)")
    p.add_argument("--level", default="standard", help="fidelity level (default: standard)")
    p.set_defaults(func=cmd_report)
    p = sub.add_parser("archive", help="copy complete runs of results/ into the committed "
                                        "benchmarks/ (run.json with provenance, timeseries.csv), "
                                        "or --verify one archived run by running it again")
    p.add_argument("scenes", nargs="*", help="shipped scene names, or part-<name> for a part's "
                                             "runs (powderbench part; default: all)")
    p.add_argument("--level", default=None, help="only this level (default: every level)")
    p.add_argument("--allow-dirty", action="store_true",
                   help="archive runs made from a tree with uncommitted changes (recorded)")
    p.add_argument("--verify", nargs=3, metavar=("SCENE", "ENGINE", "LEVEL"),
                   help="rerun the archived run into a temporary folder and compare its metrics "
                        "within the smoke thresholds' tolerances")
    p.set_defaults(func=cmd_archive)
    p = sub.add_parser("stress", help="the stability matrix: scenes at the extremes through both "
                                       "engines, each against its written expectation; "
                                       "reports/stability.{md,csv}")
    p.add_argument("--fast", action="store_true", help="only the fast cases (those make test runs)")
    p.add_argument("--edges", action="store_true",
                   help="instead of the matrix: every scene's bounded inputs at the farthest values "
                        "validation accepts, at smoke in both engines (reports/stability-edges.*)")
    p.add_argument("--scene", action="append", default=[],
                   help="--edges: only this scene (repeatable)")
    p.add_argument("--case", action="append", default=[], metavar="ID",
                   help="run only this case (repeatable)")
    p.add_argument("--force", action="store_true", help="rerun even recorded cases")
    p.add_argument("--no-table", action="store_true",
                   help="record the cases' observations only (a Slurm task; the table job "
                        "writes reports/stability.*)")
    slurm_options(p)
    p.set_defaults(func=cmd_stress)
    p = sub.add_parser("bench-overhead", help="wall-time ratio: project solver + user library "
                                               "vs the packaged solver, same case, one run")
    p.add_argument("--steps", type=int, default=150)
    p.add_argument("--repeats", type=int, default=3)
    p.set_defaults(func=cmd_bench_overhead)
    p = sub.add_parser("bench-closure", help="wall-time ratio: mu(I) + wall friction vs the "
                                              "stock frictional closure, same case, one run")
    p.add_argument("scene", nargs="?", default="conical_hopper")
    p.add_argument("--level", default="smoke")
    p.add_argument("--repeats", type=int, default=3)
    p.set_defaults(func=cmd_bench_closure)
    p = sub.add_parser("sweep", help="run a scene's resolution ladder ([ladder] table) through "
                                      "one engine; results/<scene>/<engine>/ladder<i>/")
    p.add_argument("scene")
    p.add_argument("--engine", choices=engines.models(), required=True)
    p.add_argument("--jobs", type=int, default=1, help="rungs at a time (default 1)")
    p.add_argument("--np", type=int, default=1, help="MPI ranks per rung (default 1)")
    p.add_argument("--force", action="store_true", help="rerun even finished rungs")
    kind_option(p)
    slurm_options(p)
    p.set_defaults(func=cmd_sweep)
    p = sub.add_parser("tradeoff", help="the ladders of the hopper, funnel and vibrated-bed "
                                         "scenes through both engines, then reports/tradeoff."
                                         "{html,md} with the GCI and break-even tables")
    p.add_argument("scenes", nargs="*", help="scenes (default: conical_hopper slot_hopper "
                                             "hall_in625 vibrated_bed)")
    p.add_argument("--jobs", type=int, default=1, help="rungs at a time (default 1)")
    p.add_argument("--np", type=int, default=1, help="MPI ranks per rung (default 1)")
    p.add_argument("--force", action="store_true", help="rerun even finished rungs")
    p.add_argument("--report-only", action="store_true", help="write the report from the "
                                                              "results as they are (no runs)")
    kind_option(p)
    slurm_options(p)
    p.set_defaults(func=cmd_tradeoff)
    p = sub.add_parser("closures", help="the continuum hoppers' closure study "
                                         "(studies/closures.toml): its table; --run runs what "
                                         "is missing")
    p.add_argument("--run", action="store_true", help="run the missing rungs first")
    p.add_argument("--jobs", type=int, default=1, help="rungs at a time (default 1)")
    p.add_argument("--force", action="store_true", help="rerun even finished rungs")
    p.set_defaults(func=cmd_closures)
    p = sub.add_parser("orifice", help="each engine's Beverloo scaling over four openings "
                                        "(studies/orifice.toml): the fitted empty annulus k; "
                                        "--run runs what is missing")
    p.add_argument("--run", action="store_true", help="run the missing openings first")
    p.add_argument("--jobs", type=int, default=1, help="runs at a time (default 1)")
    p.set_defaults(func=cmd_orifice)
    p = sub.add_parser("crossover", help="the conical hopper's beads made smaller "
                                          "(studies/crossover.toml): each engine's error against "
                                          "Beverloo and cost per size, and the diameter below "
                                          "which the continuum is the cheaper; --run runs what is "
                                          "missing, smallest size last")
    p.add_argument("--run", action="store_true", help="run the missing sizes first")
    p.add_argument("--jobs", type=int, default=1, help="runs at a time (default 1)")
    p.add_argument("--engine", action="append", choices=engines.models(),
                   help="only this engine (repeatable)")
    p.set_defaults(func=cmd_crossover)
    p = sub.add_parser("duct-study", help="the paper's section 4 findings over whole drains of the "
                                           "wavy duct (studies/duct.toml): reports/duct.html; --run "
                                           "runs what is missing, sweep by sweep")
    p.add_argument("--run", action="store_true", help="run the missing cases first, in study order")
    p.add_argument("--refresh", action="store_true",
                   help="with --run, also re-run the complete cases made by other engine code "
                        "(without it they are used and the report names their code)")
    p.add_argument("--sweep", type=int, action="append", default=[], metavar="N",
                   help="only sweep N (1-5, repeatable)")
    p.add_argument("--engine", action="append", default=[], choices=list(engines.models()),
                   help="only this engine (repeatable)")
    p.set_defaults(func=cmd_duct_study)
    p = sub.add_parser("part-mesh", help="check an AM part's cavity STL and mesh it with "
                                          "snappyHexMesh: results/part-<name>/mesh/<level>/")
    p.add_argument("part", help="the STL of the cavity's surface (ASCII solids by name, or binary)")
    p.add_argument("--units", choices=["mm", "m"], default="mm", help="the STL's length unit")
    p.add_argument("--outlet", default="outlet",
                   help="the drain opening: a solid's name, or a box x0,y0,z0,x1,y1,z1 in --units")
    p.add_argument("--level", default="smoke", help="cell size: smoke 0.5 mm, standard 0.25 mm, "
                                                      "fine 0.125 mm")
    p.set_defaults(func=cmd_part_mesh)
    p = sub.add_parser("part", help="an AM part drained by the continuum under a shake-and-tilt "
                                     "program (or --search over a stated design): "
                                     "reports/part-<name>.html")
    p.add_argument("part", help="the STL of the cavity's surface (ASCII solids by name, or binary)")
    p.add_argument("--units", choices=["mm", "m"], default="mm", help="the STL's length unit")
    p.add_argument("--outlet", default="outlet",
                   help="the drain opening: a solid's name, or a box x0,y0,z0,x1,y1,z1 in --units")
    p.add_argument("--powder", default="in625", help="in625 or alsi10mg (the Hall scenes' powders)")
    p.add_argument("--program", help="a program file (TOML; parts/programs/ has examples)")
    p.add_argument("--search", action="store_true",
                   help="run the search's programs (orientation x vibration x precession) and rank them")
    p.add_argument("--level", default="smoke", help="cell size: smoke 0.5 mm, standard 0.25 mm, "
                                                      "fine 0.125 mm")
    p.add_argument("--search-seconds", type=float, default=None, metavar="S",
                   help="--search: each program's length in s (default: the level's, 0.5 s)")
    p.add_argument("--search-index", type=int, default=None, metavar="N",
                   help="--search: run program N (0-7, or 0-3 for a part drained at its bottom) of the design only (a Slurm task does)")
    p.add_argument("--report-only", action="store_true",
                   help="--search: the report from the runs stored in results/ or benchmarks/, "
                        "running none")
    p.add_argument("--dem-check", action="store_true",
                   help="also run the program in the DEM on the reduced part (with --search: the "
                        "best, the worst and the best without vibration), locally; with "
                        "--search --report-only, report the DEM runs in results/")
    p.add_argument("--archive", action="store_true",
                   help="copy each complete run into benchmarks/ as it finishes (a search that "
                        "spans sittings keeps each sitting's runs; commit benchmarks/ after it)")
    p.add_argument("--region", action="append", default=[], metavar="NAME=x0,y0,z0,x1,y1,z1",
                   help="a named box of the part (in --units): the report gives the share of its "
                        "fill each program leaves there, in both engines (repeatable)")
    p.add_argument("--force", action="store_true",
                   help="run again even if a current run is stored (results/ or benchmarks/): "
                        "remakes the fields, and so the map, of an archived run")
    slurm_options(p)
    p.set_defaults(func=cmd_part)
    p = sub.add_parser("view", help="print the ParaView command that opens a run's fields "
                                     "(continuum case.foam, DEM particle frames and walls)")
    p.add_argument("scene")
    p.add_argument("--engine", choices=list(engines.models()), help="default: every model engine")
    p.add_argument("--level", default="standard")
    p.add_argument("--variant", default=None)
    p.set_defaults(func=cmd_view)
    p = sub.add_parser("seeds", help="the DEM's spread over insertion seeds: each scene's own DEM "
                                      "cases with two more seeds (variants seed_<N>)")
    p.add_argument("scenes", nargs="*")
    p.add_argument("--level", default="standard")
    p.add_argument("--run", action="store_true", help="run the missing members first")
    p.set_defaults(func=cmd_seeds)
    p = sub.add_parser("scaling", help="strong scaling of one run: wall time, speed-up and "
                                        "efficiency t1 / (N tN) at 1 and --ranks MPI ranks")
    p.add_argument("scene")
    p.add_argument("--engine", required=True, choices=list(engines.models()))
    p.add_argument("--level", default="standard")
    p.add_argument("--ranks", type=int, action="append", default=[], metavar="N",
                   help="rank counts besides 1 (repeatable; default 2)")
    p.add_argument("--report-only", action="store_true", help="only print what the runs measured")
    p.set_defaults(func=cmd_scaling)
    p = sub.add_parser("doctor", help="report what is installed and how to fix what is missing")
    p.set_defaults(func=cmd_doctor)
    return parser


def _interrupt(signum, frame):
    raise KeyboardInterrupt(f"signal {signum}")


def _interruptible() -> None:
    """Ctrl-C (SIGINT) and `kill` (SIGTERM) both stop a run as 'interrupted', resumable.
    SIGINT is restored explicitly: a shell starts background jobs (`cmd &`, scripts run
    from one) with SIGINT ignored, and Python then never raises KeyboardInterrupt, so a
    `kill -INT` did nothing and the run went on to complete."""
    signal.signal(signal.SIGINT, signal.default_int_handler)
    signal.signal(signal.SIGTERM, _interrupt)


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    _interruptible()
    try:
        return args.func(args)
    except KeyboardInterrupt as why:
        # commands without their own handler (calibrate-c0, sweep, ...): the runners have
        # already recorded the run in progress as 'interrupted'; say so instead of a traceback
        print(f"interrupted ({why or 'Ctrl-C'}): finished runs are kept and the interrupted "
              f"one resumes when the same command is run again", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
