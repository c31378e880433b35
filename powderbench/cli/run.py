"""One engine's runs: `run` (scenes through an engine) and `view` (the ParaView command
that opens them)."""
from __future__ import annotations

import argparse

from .. import engines
from ..scenes import SceneError, load_scene
from ..scenes.overrides import apply_overrides
from .common import complain, scene_args, scenes_argument


def run_options() -> dict[str, tuple[list[str], str]]:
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


def option_text(value: float) -> str:
    return str(int(value)) if float(value).is_integer() and abs(value) >= 1 else f"{value:g}"


def cmd_run(args: argparse.Namespace) -> int:
    """Run scenes through one engine; one scene's failure does not stop the next."""
    try:
        engine = engines.get(args.engine)
    except NotImplementedError as err:
        complain(f"ERROR {err}")
        return 2
    known = run_options()
    options = {k: getattr(args, k) for k in known if getattr(args, k, None) is not None}
    for key in sorted(set(options) - set(engine.options)):
        complain(f"ERROR --{key.replace('_', '-')} applies to --engine {' or '.join(known[key][0])} only")
        return 2
    failed = 0
    for name in scene_args(args.scenes):
        try:
            scene = load_scene(name)
            variant = None
            if args.set:
                scene, variant = apply_overrides(scene, args.set)
            # a run with options of its own goes to a folder of its own, beside the
            # default run (an ensemble over --seed keeps every member)
            variant = "_".join(filter(None, [variant] + [f"{k}_{option_text(options[k])}" for k in sorted(options)])) or None
            records = engine.run(scene, args.level, args.np, force=args.force, variant=variant,
                                 options=options)
        except engines.NotApplicable as why:
            print(f"NOT APPLICABLE {name} ({args.engine}): {why}")
            continue
        except (SceneError, engine.RefusedScene) as err:
            complain(f"REFUSED {name}: {err}")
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


def cmd_view(args: argparse.Namespace) -> int:
    """The ParaView command that opens a run (both engines' runs of a scene side by side
    when --engine is not given)."""
    from ..runs import run_dir
    files = []
    names = [args.engine] if args.engine else list(engines.models())
    for name in names:
        directory = run_dir(args.scene, name, args.level, args.variant)
        if args.variant and not directory.is_dir():
            near = engines.same_sweep_value(args.variant, (p.name for p in directory.parent.glob("*")))
            directory = directory.parent / near[0] if near else directory
        found = engines.get(name).viewer_files(directory)
        if not found:
            complain(f"ERROR {directory}: no {name} files to open (run it first: powderbench run "
                     f"{args.scene} --engine {name} --level {args.level})")
        files += found
    if not files:
        return 1
    import shlex
    print("paraview " + " ".join(shlex.quote(str(f)) for f in files))
    return 0


def add_run(sub) -> None:
    p = sub.add_parser("run", help="run scenes through one engine; results/<scene>/<engine>/<level>/")
    scenes_argument(p)
    p.add_argument("--engine", choices=engines.NAMES, required=True)
    p.add_argument("--level", default="smoke", help="fidelity level of the scene (default: smoke)")
    p.add_argument("--np", type=int, default=1, help="MPI ranks (default 1)")
    p.add_argument("--force", action="store_true", help="rerun even if a valid result exists")
    p.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                   help="override a scene field (dotted, e.g. operations.vibration.0."
                        "frequency_Hz=30); runs that one variant instead of the scene's sweep, "
                        "in results/<scene>/<engine>/<level>/<field>_<value>/")
    for key, (takers, text) in run_options().items():
        p.add_argument(f"--{key.replace('_', '-')}", type=float, default=None,
                       help=f"{' and '.join(takers)}: {text}")
    p.set_defaults(func=cmd_run)


def add_view(sub) -> None:
    p = sub.add_parser("view", help="print the ParaView command that opens a run's fields "
                                     "(continuum case.foam, DEM particle frames and walls)")
    p.add_argument("scene")
    p.add_argument("--engine", choices=list(engines.models()), help="default: every model engine")
    p.add_argument("--level", default="standard")
    p.add_argument("--variant", default=None)
    p.set_defaults(func=cmd_view)


COMMANDS = {"run": add_run, "view": add_view}
