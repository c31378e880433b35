"""The DEM's spread over insertion seeds: `seeds` (each scene's own DEM cases, or a
trade-off rung, with the extra seeds of comparisons/seeds.py)."""
from __future__ import annotations

import argparse

from .. import engines
from ..scenes import load_scene
from .common import complain, scene_args


def cmd_seeds(args: argparse.Namespace) -> int:
    """The DEM's seed members of each scene's own cases at a level (comparisons/seeds.py):
    run what is missing (--run), then print each case's spread."""
    from ..comparisons import collect, seeds
    names = scene_args(args.scenes)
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
    from ..comparisons import seeds
    from ..paths import RESULTS
    from ..scenes import scene_hash
    from ..tradeoff.rungs import knob_rungs, rungs
    from ..tradeoff.study_runs import seed_spread
    engine, failed = engines.get("dem"), 0
    for name in names:
        scene = load_scene(name)
        dem_rungs = rungs(scene, "dem") + knob_rungs(scene, "dem")
        found = [r for r in dem_rungs if r.level_name == level]
        if not found:
            known = sorted(set(scene.levels) | {r.level_name for r in dem_rungs})
            complain(f"INVALID {name}: level = {level!r} is neither a level of the scene nor "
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


def add_seeds(sub) -> None:
    p = sub.add_parser("seeds", help="the DEM's spread over insertion seeds: each scene's own DEM "
                                      "cases with two more seeds (variants seed_<N>)")
    p.add_argument("scenes", nargs="*")
    p.add_argument("--level", default="standard")
    p.add_argument("--run", action="store_true", help="run the missing members first")
    p.set_defaults(func=cmd_seeds)


COMMANDS = {"seeds": add_seeds}
