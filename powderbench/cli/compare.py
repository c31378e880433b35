"""Both engines side by side and what is kept of them: `compare`, `status` (its Slurm
submissions), `report`, `archive`."""
from __future__ import annotations

import argparse

from .. import engines
from ..slurm import add_options as slurm_options
from .common import scenes_argument

SHIPPED = "shipped scene names (default: all)"


def report_sections() -> list:
    """The comparison report's added sections: the calibrated powder in the hoppers."""
    from ..calibration import hoppers
    return [hoppers.report_section()]


def cmd_compare(args: argparse.Namespace) -> int:
    from ..comparisons.orchestrate import compare, compare_on_slurm
    chosen = tuple(args.engine) if args.engine else engines.NAMES
    if args.executor == "slurm":
        from ..slurm import options_from
        return compare_on_slurm(args.level, args.scenes or None, force=args.force,
                                np_ranks=args.np, names_of_engines=chosen,
                                options=options_from(args), wait=args.wait)
    return compare(args.level, args.scenes or None, force=args.force, np_ranks=args.np,
                   workers=args.jobs, names_of_engines=chosen, sections=report_sections)


def cmd_status(args: argparse.Namespace) -> int:
    from ..slurm import status_lines
    print("\n".join(status_lines(last=args.last)))
    return 0


def cmd_report(args: argparse.Namespace) -> int:
    from ..comparisons.report import write_report
    for path in write_report(args.level, args.scenes or None, sections=report_sections()):
        print(f"wrote {path}")
    return 0


def cmd_archive(args: argparse.Namespace) -> int:
    """Copy complete, current runs of results/ into benchmarks/ (committed), or rerun one
    archived run and compare (--verify)."""
    from ..paths import RESULTS, shown
    from ..runs import archive
    if args.verify:
        from ..comparisons import verify
        verdicts = verify.verify(*args.verify, variant=args.variant)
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


def level_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--level", default="standard", help="fidelity level (default: standard)")


def add_compare(sub) -> None:
    p = sub.add_parser("compare", help="every scene through both engines at a level (valid results "
                                        "reused), then the report in reports/")
    scenes_argument(p, SHIPPED)
    level_option(p)
    p.add_argument("--force", action="store_true", help="rerun even valid results")
    p.add_argument("--np", type=int, default=1, help="MPI ranks per run (default 1)")
    p.add_argument("--jobs", type=int, default=1, help="runs at a time (default 1)")
    p.add_argument("--engine", action="append", choices=engines.NAMES, default=[],
                   help="only this engine (repeatable; default: every engine)")
    slurm_options(p)
    p.set_defaults(func=cmd_compare)


def add_status(sub) -> None:
    p = sub.add_parser("status", help="the last Slurm submissions: each task's state")
    p.add_argument("--last", type=int, default=3, help="how many submissions (default 3)")
    p.set_defaults(func=cmd_status)


def add_report(sub) -> None:
    p = sub.add_parser("report", help="write reports/report-<level>.{html,md}, summary-<level>.csv and figures "
                                       "from the results as they are")
    scenes_argument(p, SHIPPED)
    level_option(p)
    p.set_defaults(func=cmd_report)


def add_archive(sub) -> None:
    p = sub.add_parser("archive", help="copy complete runs of results/ into the committed "
                                        "benchmarks/ (run.json with provenance, timeseries.csv), "
                                        "or --verify one archived run by running it again")
    scenes_argument(p, "shipped scene names, or part-<name> for a part's runs (powderbench "
                       "part; default: all)")
    p.add_argument("--level", default=None, help="only this level (default: every level)")
    p.add_argument("--allow-dirty", action="store_true",
                   help="archive runs made from a tree with uncommitted changes (recorded)")
    p.add_argument("--verify", nargs=3, metavar=("SCENE", "ENGINE", "LEVEL"),
                   help="rerun the archived run into a temporary folder and compare its metrics "
                        "within the smoke thresholds' tolerances")
    p.add_argument("--variant", default=None,
                   help="with --verify: this archived variant (a study's or a --set one) instead "
                        "of the scene's own runs")
    p.set_defaults(func=cmd_archive)


COMMANDS = {"compare": add_compare, "status": add_status, "report": add_report,
            "archive": add_archive}
