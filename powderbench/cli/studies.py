"""The studies over many runs: `sweep` (one scene's ladder), `tradeoff`, `closures`,
`orifice`, `crossover`, `duct-study`."""
from __future__ import annotations

import argparse

from .. import engines
from ..scenes import SceneError
from ..slurm import add_options as slurm_options
from .common import complain


def kind_option(p: argparse.ArgumentParser) -> None:
    # kept in step with tradeoff.sweep.KINDS without importing the trade-off package here
    p.add_argument("--kind", choices=("all", "ladder", "knobs"), default="all",
                   help="which rungs: the resolution ladders, the speed knobs' rungs, or all "
                        "(default)")


def cmd_sweep(args: argparse.Namespace) -> int:
    """Run one scene's ladder through one engine, then its GCI lines."""
    from ..tradeoff import report as tradeoff_report
    from ..tradeoff.sweep import sweep, sweep_on_slurm
    if args.executor == "slurm":
        from ..slurm import options_from
        return sweep_on_slurm([args.scene], (args.engine,), force=args.force, np_ranks=args.np,
                              options=options_from(args), wait=args.wait, kind=args.kind)
    try:
        tasks = sweep([args.scene], (args.engine,), jobs=args.jobs, force=args.force,
                      np_ranks=args.np, kind=args.kind)
    except SceneError as err:
        complain(f"INVALID {err}")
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
    from ..tradeoff import report as tradeoff_report
    from ..tradeoff.sweep import TRADEOFF_SCENES, sweep
    scenes = args.scenes or list(TRADEOFF_SCENES)
    wall, status = None, 0
    if args.executor == "slurm" and not args.report_only:
        from ..slurm import options_from
        from ..tradeoff.sweep import sweep_on_slurm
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
    from ..reporting import markdown_table
    from ..tradeoff import closures
    study = closures.load_study()
    failed = closures.run_missing(study, jobs=args.jobs, force=args.force) if args.run else 0
    table = closures.table_text(closures.study_frame(study))
    print(markdown_table(table.drop(columns=["what"])))
    return 1 if failed else 0


def cmd_orifice(args: argparse.Namespace) -> int:
    """The orifice study (studies/orifice.toml): run what is missing, print the fit."""
    from ..reporting import markdown_table
    from ..tradeoff import orifice
    study = orifice.load_study()
    failed = orifice.run_missing(study, jobs=args.jobs) if args.run else 0
    print(markdown_table(orifice.table_text(orifice.study_frame(study))))
    return 1 if failed else 0


def cmd_crossover(args: argparse.Namespace) -> int:
    """The crossover study (studies/crossover.toml): run what is missing, print the table
    and the crossover diameter."""
    from ..reporting import markdown_table
    from ..tradeoff import crossover
    study = crossover.load_study()
    failed = crossover.run_missing(study, jobs=args.jobs, engines_=args.engine or crossover.ENGINES) \
        if args.run else 0
    frame = crossover.study_frame(study)
    print(markdown_table(crossover.table_text(frame)))
    print(crossover.crossover_text(frame))
    return 1 if failed else 0


def cmd_duct_study(args: argparse.Namespace) -> int:
    """The duct study (studies/duct.toml): run what is missing in study order, then write
    reports/duct.{html,md} from what exists."""
    from ..duct import report, study
    plan = study.load_study()
    failed = study.run_missing(plan, args.sweep or None, args.engine or None) if args.run else 0
    report.write_report(plan)
    return 1 if failed else 0


def rung_options(p: argparse.ArgumentParser) -> None:
    """--jobs, --np and --force of the commands that run ladders' rungs."""
    p.add_argument("--jobs", type=int, default=1, help="rungs at a time (default 1)")
    p.add_argument("--np", type=int, default=1, help="MPI ranks per rung (default 1)")
    p.add_argument("--force", action="store_true", help="rerun even finished rungs")


def add_sweep(sub) -> None:
    p = sub.add_parser("sweep", help="run a scene's resolution ladder ([ladder] table) through "
                                      "one engine; results/<scene>/<engine>/ladder<i>/")
    p.add_argument("scene")
    p.add_argument("--engine", choices=engines.models(), required=True)
    rung_options(p)
    kind_option(p)
    slurm_options(p)
    p.set_defaults(func=cmd_sweep)


def add_tradeoff(sub) -> None:
    p = sub.add_parser("tradeoff", help="the ladders of the hopper, funnel and vibrated-bed "
                                         "scenes through both engines, then reports/tradeoff."
                                         "{html,md} with the GCI and break-even tables")
    p.add_argument("scenes", nargs="*", help="scenes (default: conical_hopper slot_hopper "
                                             "hall_in625 vibrated_bed)")
    rung_options(p)
    p.add_argument("--report-only", action="store_true", help="write the report from the "
                                                              "results as they are (no runs)")
    kind_option(p)
    slurm_options(p)
    p.set_defaults(func=cmd_tradeoff)


def add_closures(sub) -> None:
    p = sub.add_parser("closures", help="the continuum hoppers' closure study "
                                         "(studies/closures.toml): its table; --run runs what "
                                         "is missing")
    p.add_argument("--run", action="store_true", help="run the missing rungs first")
    p.add_argument("--jobs", type=int, default=1, help="rungs at a time (default 1)")
    p.add_argument("--force", action="store_true", help="rerun even finished rungs")
    p.set_defaults(func=cmd_closures)


def add_orifice(sub) -> None:
    p = sub.add_parser("orifice", help="each engine's Beverloo scaling over four openings "
                                        "(studies/orifice.toml): the fitted empty annulus k; "
                                        "--run runs what is missing")
    p.add_argument("--run", action="store_true", help="run the missing openings first")
    p.add_argument("--jobs", type=int, default=1, help="runs at a time (default 1)")
    p.set_defaults(func=cmd_orifice)


def add_crossover(sub) -> None:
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


def add_duct_study(sub) -> None:
    p = sub.add_parser("duct-study", help="the paper's section 4 findings over whole drains of the "
                                           "wavy duct (studies/duct.toml): reports/duct.html; --run "
                                           "runs what is missing, sweep by sweep")
    p.add_argument("--run", action="store_true", help="run the missing cases first, in study order")
    p.add_argument("--sweep", type=int, action="append", default=[], metavar="N",
                   help="only sweep N (1-5, repeatable)")
    p.add_argument("--engine", action="append", default=[], choices=list(engines.models()),
                   help="only this engine (repeatable)")
    p.set_defaults(func=cmd_duct_study)


COMMANDS = {"sweep": add_sweep, "tradeoff": add_tradeoff, "closures": add_closures,
            "orifice": add_orifice, "crossover": add_crossover, "duct-study": add_duct_study}
