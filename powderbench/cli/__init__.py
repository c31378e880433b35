"""The powderbench command line: `powderbench validate|explain|run|compare|report|archive|stress|sweep|tradeoff|closures|orifice|crossover|duct-study|part-mesh|part|scaling|seeds|view|bench-overhead|bench-closure|calibrate-c0|dem-check|doctor ...`."""

# (The line above is `powderbench --help`'s description.) One module per command group,
# each contributing its subparsers and handlers as COMMANDS {name: adder}; the parser is
# assembled here, in ORDER. Workflow belongs to the packages the commands call: a module
# here parses, calls the owning package and prints. No module of powderbench imports it.
from __future__ import annotations

import argparse
import signal
import sys

from . import calibration, compare, diagnostics, part, run, scenes, seeds, stress, studies

GROUPS = (scenes, run, compare, stress, studies, part, calibration, seeds, diagnostics)
#: the subcommands as `powderbench --help` lists them
ORDER = ("validate", "scene-schema", "explain", "run", "dem-check", "calibrate-c0",
         "calibrate", "compare", "status", "report", "archive", "stress", "bench-overhead",
         "bench-closure", "sweep", "tradeoff", "closures", "orifice", "crossover",
         "duct-study", "part-mesh", "part", "view", "seeds", "scaling", "doctor")


class _Version(argparse.Action):
    """--version, asking git for the commit only when it is given."""

    def __call__(self, parser, namespace, values, option_string=None):
        from .. import __version__
        from ..runs.provenance import git_state
        commit, clean = git_state()
        print(f"powderbench {__version__} (commit {commit}"
              f"{'' if clean in (True, None) else ', modified'})")
        parser.exit()


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="powderbench", description=__doc__)
    parser.add_argument("--version", action=_Version, nargs=0,
                        help="print the release and the commit, then exit")
    sub = parser.add_subparsers(dest="command", required=True)
    adders = {name: add for group in GROUPS for name, add in group.COMMANDS.items()}
    if set(adders) != set(ORDER):
        raise RuntimeError(f"cli: ORDER and the groups' commands differ: "
                           f"{sorted(set(adders) ^ set(ORDER))}")
    for name in ORDER:
        adders[name](sub)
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
