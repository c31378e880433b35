"""Checks and measurements of the suite itself: `dem-check`, `bench-overhead`,
`bench-closure`, `scaling`, `doctor`."""
from __future__ import annotations

import argparse

from .. import engines


def cmd_dem_check(args: argparse.Namespace) -> int:
    from ..dem.checks import main as check
    return check(args.scenes, args.level)


def cmd_bench_closure(args: argparse.Namespace) -> int:
    import statistics
    from ..continuum.benchmark import closure_overhead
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
    from ..continuum.benchmark import main as bench
    return bench(args.steps, args.repeats)


def cmd_scaling(args: argparse.Namespace) -> int:
    """Strong scaling: the run at each rank count (reused when made), then the table."""
    from .. import scaling
    ranks = sorted(set([1] + (args.ranks or [2])))
    if not args.report_only:
        scaling.run_ranks(args.scene, args.engine, args.level, ranks)
    print(scaling.text(scaling.table(args.scene, args.engine, args.level, ranks),
                       args.scene, args.engine, args.level))
    return 0


def cmd_doctor(args: argparse.Namespace) -> int:
    from ..doctor import run_checks
    checks = run_checks()
    width = max(len(c.name) for c in checks)
    for c in checks:
        print(f"{'ok     ' if c.ok else 'MISSING'} {c.name:<{width}}  {c.detail}")
        if not c.ok:
            print(f"        fix: {c.fix}")
    return 0 if all(c.ok for c in checks) else 1


def add_dem_check(sub) -> None:
    p = sub.add_parser("dem-check", help="DEM checks at a level: Beverloo ratio of the hoppers, "
                                         "bed expansion with Gamma, particle balance")
    p.add_argument("scenes", nargs="*", help="scenes (default: conical_hopper slot_hopper "
                                             "vibrated_bed)")
    p.add_argument("--level", default="standard")
    p.set_defaults(func=cmd_dem_check)


def add_bench_overhead(sub) -> None:
    p = sub.add_parser("bench-overhead", help="wall-time ratio: project solver + user library "
                                               "vs the packaged solver, same case, one run")
    p.add_argument("--steps", type=int, default=150)
    p.add_argument("--repeats", type=int, default=3)
    p.set_defaults(func=cmd_bench_overhead)


def add_bench_closure(sub) -> None:
    p = sub.add_parser("bench-closure", help="wall-time ratio: mu(I) + wall friction vs the "
                                              "stock frictional closure, same case, one run")
    p.add_argument("scene", nargs="?", default="conical_hopper")
    p.add_argument("--level", default="smoke")
    p.add_argument("--repeats", type=int, default=3)
    p.set_defaults(func=cmd_bench_closure)


def add_scaling(sub) -> None:
    p = sub.add_parser("scaling", help="strong scaling of one run: wall time, speed-up and "
                                        "efficiency t1 / (N tN) at 1 and --ranks MPI ranks")
    p.add_argument("scene")
    p.add_argument("--engine", required=True, choices=list(engines.models()))
    p.add_argument("--level", default="standard")
    p.add_argument("--ranks", type=int, action="append", default=[], metavar="N",
                   help="rank counts besides 1 (repeatable; default 2)")
    p.add_argument("--report-only", action="store_true", help="only print what the runs measured")
    p.set_defaults(func=cmd_scaling)


def add_doctor(sub) -> None:
    p = sub.add_parser("doctor", help="report what is installed and how to fix what is missing")
    p.set_defaults(func=cmd_doctor)


COMMANDS = {"dem-check": add_dem_check, "bench-overhead": add_bench_overhead,
            "bench-closure": add_bench_closure, "scaling": add_scaling, "doctor": add_doctor}
