"""The analytic engine: a hopper's discharge from the Beverloo law (beverloo.py) written as
a run, timeseries.csv and run.json like the other engines', so that every table and figure
can carry the law beside them. It is a reference, not a competitor (role "reference").

The run: the scene's fill mass leaves at the law's constant rate from t = 0 until the
hopper is empty, sampled at RATE_POINTS times over the level's simulated time. Where the
law has no valid model it answers not applicable with the reason: a scene without an
orifice (the vibrated bed, the duct), or a powder under 0.4 mm (the Hall funnels).
"""
from __future__ import annotations

import math
import time
from dataclasses import asdict
from typing import TYPE_CHECKING

from ..engines import REFERENCE, Engine, NotApplicable
from ..scenes import Scene, scene_hash
from ..scenes.overrides import apply_overrides
from ..scenes.selection import Choice
from . import beverloo

if TYPE_CHECKING:      # numpy, pandas and the records load when a run needs them
    from ..runs.record import RunRecord

NAME = "analytic"
RATE_POINTS = 201


class AnalyticEngine(Engine):
    name = NAME
    label = "analytic"
    role = REFERENCE
    color, marker = "0.25", "_"
    # a closed-form law: only the last digits of floating point may move
    tolerances = {"drained_fraction": (1e-9, "band"), "rate_kg_s": (1e-9, "band"),
                  "mass_balance_error": (0.0, "max"), "steps": (0.0, "band"),
                  "simulated_s": (1e-9, "band")}

    def not_applicable(self, scene: Scene) -> str | None:
        if "discharge" not in scene.measure:
            return f"the scene measures {', '.join(scene.measure)}: the Beverloo law gives a discharge rate"
        law = beverloo.law(scene)
        if law is None:
            return (f"geometry {scene.geometry.kind}: the Beverloo law is for a hopper's orifice "
                    "or slot")
        d = scene.powder.mean_diameter_m
        if d < beverloo.SMALLEST_DIAMETER_M:
            return (f"powder.mean_diameter_m = {d:.3g} m is under the law's "
                    f"{beverloo.SMALLEST_DIAMETER_M:g} m: air drag and cohesion hold fine powders back")
        if law.rate() <= 0:
            return (f"{law.symbol} = {law.opening_m:.4g} m is at most k d = "
                    f"{law.params['k'] * d:.4g} m: the law gives no flow")
        return None

    def models(self, scene: Scene) -> list[Choice]:
        law = beverloo.law(scene)
        why = self.not_applicable(scene)
        detail = law.formula() if law else "Beverloo law"
        return [Choice("beverloo", NAME, why is None, detail,
                       why or "a hopper of a coarse powder: its discharge rate is Beverloo's")]

    def variants(self, scene: Scene) -> list[str]:
        return [name for name, _ in _variants(scene)]

    def code_hash(self) -> str:
        from ..runs import provenance
        return provenance.engine_code_hash(NAME)

    def run(self, scene, level, np_ranks=1, *, force=False, variant=None, options=None):
        if options:
            raise self.RefusedScene(f"options {', '.join(sorted(options))}: the analytic engine "
                                    "takes none")
        if level not in scene.levels:
            raise self.RefusedScene(f"level = {level!r}: the scene has {', '.join(scene.levels)}")
        why = self.not_applicable(scene)
        if why:
            raise NotApplicable(why)
        if scene.fill.mass_kg is None:
            raise self.RefusedScene("fill.mass_kg: the analytic engine needs the fill as a mass "
                                    "(kg, > 0); fill.height_m alone does not give it")
        todo = [(variant, scene)] if variant else _variants(scene)
        return [_run_one(one, scene.name, level, name or None) for name, one in todo]

    def size(self, record: RunRecord) -> float:
        return math.nan

    def variant_scenes(self, scene: Scene):
        return _variants(scene)

    def input_manifest(self, scene, record):
        return _manifest(scene, record.level)


def _variants(scene: Scene) -> list[tuple[str, Scene]]:
    if scene.sweep is None:
        return [("", scene)]
    out = []
    for value in scene.sweep.values:
        one, name = apply_overrides(scene, [f"{scene.sweep.field}={value!r}"])
        out.append((name, one))
    return out


def _run_one(scene: Scene, scene_name: str, level: str, variant: str | None) -> RunRecord:
    import numpy as np
    import pandas as pd

    from ..runs import provenance
    from ..runs.record import RunRecord, run_dir, write_timeseries
    t0, cpu0 = time.monotonic(), time.process_time()
    out = run_dir(scene_name, NAME, level, variant)
    record = RunRecord(scene=scene_name, scene_hash=scene_hash(scene), engine=NAME,
                       engine_version="Beverloo law", level=level, variant=variant,
                       code_hash=provenance.engine_code_hash(NAME),
                       target_simulated_s=scene.levels[level].simulated_time_s)
    law = beverloo.law(scene)
    depth = getattr(scene.geometry, "depth_m", 1.0) if law.exponent == 1.5 else 1.0
    rate_kg_s = law.rate() * depth
    m0 = scene.fill.mass_kg
    end = record.target_simulated_s
    t = np.unique(np.append(np.linspace(0.0, end, RATE_POINTS), min(m0 / rate_kg_s, end)))
    left = np.clip(m0 - rate_kg_s * t, 0.0, None)
    write_timeseries(out, pd.DataFrame({"t_s": t, "mass_in_domain_kg": left,
                                        "mass_out_kg": m0 - left}))
    record.status, record.steps, record.simulated_s = "complete", len(t), float(t[-1])
    record.mass_balance_error = 0.0
    record.models = [asdict(c) for c in ENGINE.models(scene)]
    record.extra = {"law": law.name, "C": law.params["C"], "k": law.params["k"],
                    "rate_kg_s": rate_kg_s, "initial_mass_kg": m0}
    record.wall_s, record.cpu_s = time.monotonic() - t0, time.process_time() - cpu0
    record.inputs = _manifest(scene, level)
    record.write(out)
    return record


def _law_inputs(scene: Scene, level: str) -> dict:
    """The scene values the run uses, as the law reads them: its input."""
    law = beverloo.law(scene)
    depth = getattr(scene.geometry, "depth_m", 1.0) if law.exponent == 1.5 else 1.0
    return {"law": law.name, "formula": law.formula(), "params": law.params,
            "rate_kg_s": law.rate() * depth, "initial_mass_kg": scene.fill.mass_kg,
            "simulated_time_s": scene.levels[level].simulated_time_s, "points": RATE_POINTS}


def _manifest(scene: Scene, level: str) -> dict:
    import json

    from ..runs import manifest
    values = json.dumps(_law_inputs(scene, level), sort_keys=True, default=str).encode()
    return manifest.build({"law-inputs.json": manifest.content_hash(values)}, [], {},
                          {"packages": {}, "sources": {}}, 1, scene)


ENGINE = AnalyticEngine()
