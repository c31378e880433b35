"""The stability matrix: `stress` (its cases, or --edges of the accepted input space)."""
from __future__ import annotations

import argparse

from ..slurm import add_options as slurm_options
from .common import complain


def cmd_stress(args: argparse.Namespace) -> int:
    """The stability matrix: every case against its written expectation; exit
    1 if any case misses it."""
    from ..stress import matrix, runner, table
    if args.edges:
        return _stress_edges(args)
    try:
        cases = matrix.select(args.case, fast=args.fast)
    except KeyError as err:
        complain(f"ERROR {err.args[0]}")
        return 2
    if args.executor == "slurm":
        from ..slurm import options_from
        from ..stress.workflow import on_slurm
        return on_slurm(cases, args.force, options_from(args), args.wait)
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
    """`stress --edges` (stress/workflow.py); exit 1 if an accepted input fails at run time."""
    from ..stress.workflow import run_edges
    observed = run_edges(args.scene or None, args.force)
    failed = [o.case for o in observed if not o.passes]
    print(f"\n{len(observed) - len(failed)} of {len(observed)} edges hold"
          + (f"; failing at run time: {', '.join(failed)}" if failed else "")
          + "\nwrote reports/stability-edges.md, reports/stability-edges.csv")
    return 1 if failed else 0


def add_stress(sub) -> None:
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


COMMANDS = {"stress": add_stress}
