"""An AM part's cavity: `part-mesh` (checked and meshed) and `part` (drained under a
program, or the search over a stated design; powderbench/part/workflow.py)."""
from __future__ import annotations

import argparse

from ..slurm import add_options as slurm_options
from .common import complain


def cmd_part_mesh(args: argparse.Namespace) -> int:
    """A part's cavity checked and meshed (powderbench/part/): refusals before compute."""
    from ..part.check import check_and_mesh
    from ..part.surface import PartRefusal
    try:
        r = check_and_mesh(args.part, args.units, args.outlet, args.level)
    except PartRefusal as err:
        complain(f"REFUSED {err}")
        return 2
    except RuntimeError as err:
        complain(f"ERROR {err}")
        return 1
    m = r["mesh"]
    print(f"{args.part}: {1e9 * r['volume_m3']:.4g} mm3, thinnest {1e3 * r['thinnest_m']:.3g} mm "
          f"({r['cells_across_thinnest']:.3g} cells of {1e3 * r['cell_size_m']:g} mm); mesh "
          f"{'OK' if m['ok'] else 'FAILED ' + str(m['failed_checks']) + ' checks'}: {m['cells']} cells, "
          f"non-orthogonality {m['max_non_orthogonality_deg']:.3g} deg, skewness "
          f"{m['max_skewness']:.3g}, patches " + ", ".join(f"{k} {v}" for k, v in m["patches"].items()))
    print(f"wrote {r['directory']} (mesh.json; open case.foam in ParaView)")
    return 0 if m["ok"] else 1


def request(args: argparse.Namespace):
    from ..part.workflow import PartRequest
    return PartRequest(args.part, args.units, args.outlet, args.powder, args.level,
                       program=args.program, search=args.search,
                       search_seconds=args.search_seconds, search_index=args.search_index,
                       report_only=args.report_only, archive=args.archive,
                       regions=tuple(args.region), force=args.force)


def cmd_part(args: argparse.Namespace) -> int:
    """A part drained under a program (or the search's programs): reports/part-<name>.html."""
    from ..part import report, workflow
    from ..part.archiving import archive_done
    from ..part.surface import PartRefusal
    from ..scenes.errors import SceneError
    req = request(args)
    try:
        regions = workflow.regions(req)
        if args.search and args.executor == "slurm":
            from ..slurm import options_from
            return workflow.search_on_slurm(req, options_from(args), args.wait)
        runs, program = workflow.drain(req)
    except (PartRefusal, SceneError) as err:
        complain(f"REFUSED {err}")
        return 2
    except KeyboardInterrupt:
        complain("interrupted: the run resumes from its newest write when run again")
        return 130
    if not runs:
        complain("no run of the search exists yet: run it first (--search)")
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
        try:
            checks = workflow.dem_checks(req, runs, program)
        except PartRefusal as err:
            complain(f"REFUSED --dem-check: {err}")
            return 2
        except KeyboardInterrupt:
            complain("interrupted: the DEM cross-check reruns its unfinished program from its fill")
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


STL = "the STL of the cavity's surface (ASCII solids by name, or binary)"
LEVEL = "cell size: smoke 0.5 mm, standard 0.25 mm, fine 0.125 mm"


def part_arguments(p: argparse.ArgumentParser) -> None:
    """The part, its length unit and its outlet, the same in both commands."""
    p.add_argument("part", help=STL)
    p.add_argument("--units", choices=["mm", "m"], default="mm", help="the STL's length unit")
    p.add_argument("--outlet", default="outlet",
                   help="the drain opening: a solid's name, or a box x0,y0,z0,x1,y1,z1 in --units")


def add_part_mesh(sub) -> None:
    p = sub.add_parser("part-mesh", help="check an AM part's cavity STL and mesh it with "
                                          "snappyHexMesh: results/part-<name>/mesh/<level>/")
    part_arguments(p)
    p.add_argument("--level", default="smoke", help=LEVEL)
    p.set_defaults(func=cmd_part_mesh)


def add_part(sub) -> None:
    p = sub.add_parser("part", help="an AM part drained by the continuum under a shake-and-tilt "
                                     "program (or --search over a stated design): "
                                     "reports/part-<name>.html")
    part_arguments(p)
    p.add_argument("--powder", default="in625", help="in625 or alsi10mg (the Hall scenes' powders)")
    p.add_argument("--program", help="a program file (TOML; parts/programs/ has examples)")
    p.add_argument("--search", action="store_true",
                   help="run the search's programs (orientation x vibration x precession) and rank them")
    p.add_argument("--level", default="smoke", help=LEVEL)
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


COMMANDS = {"part-mesh": add_part_mesh, "part": add_part}
