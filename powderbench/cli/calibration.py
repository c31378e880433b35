"""Calibration: `calibrate-c0` (the continuum's cohesion factor against a Hall time) and
`calibrate` (a powder's DEM tests and fits; powderbench/calibration/)."""
from __future__ import annotations

import argparse

from ..calibration.closure_names import CHUTE_CLOSURES
from ..scenes import SceneError, load_scene
from .common import complain


def cmd_calibrate_c0(args: argparse.Namespace) -> int:
    from ..calibration.options import OptionRefused, c0_target
    from ..continuum.calibrate import calibrate
    try:
        scene = load_scene(args.scene)
    except SceneError as err:
        complain(f"INVALID {err}")
        return 1
    try:
        target = c0_target(scene, args.level, args.time_to_empty, args.rung, args.match_rung)
    except OptionRefused as err:
        complain(f"ERROR {err}")
        return 2
    if target.reference:
        print(target.reference)
    return calibrate(target.scene, target.level, target.time_to_empty_s, args.c0_low,
                     args.c0_high, args.max_runs, args.rel_tol)


def cmd_calibrate(args: argparse.Namespace) -> int:
    """The powder's DEM calibration tests, the mu(I) and wall-friction fits, and the
    calibrated powder file (powders/calibrated/<name>.toml)."""
    from ..calibration import calibrate as cal
    from ..calibration.options import OptionRefused, check_chute_options
    from ..calibration.powder import load_powder
    from ..calibration.run import TestInterrupted
    try:
        powder = load_powder(args.powder)
        check_chute_options(powder, args.check_angle, args.check_closure, args.check_cells)
    except SceneError as err:
        complain(f"INVALID {err}")
        return 1
    except OptionRefused as err:    # a check the powder file does not list would run nothing
        complain(f"INVALID {err}")
        return 2
    if args.hoppers:
        from ..calibration import hoppers
        failed = hoppers.run_missing(args.jobs) if args.run else 0
        print("\n".join(hoppers.table_lines(hoppers.table())))
        return 1 if failed else 0
    try:
        records = cal.run_all(powder, force=args.force) if not args.report_only else \
            cal.recorded(powder)
    except TestInterrupted as err:
        complain(f"INTERRUPTED {err}")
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
        complain(f"{r.status.upper()} {r.level}: {r.message.strip()[:300]}")
    return 1 if failed else 0


def add_calibrate_c0(sub) -> None:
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


def add_calibrate(sub) -> None:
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


COMMANDS = {"calibrate-c0": add_calibrate_c0, "calibrate": add_calibrate}
