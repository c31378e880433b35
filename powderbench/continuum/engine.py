"""The continuum engine as every command sees it (powderbench.engines.Engine): how a scene
is run through runner.py and how its run.json reads, and the failed record of a solver
that died before its first output. It makes no result (a failed record is never reused),
so the engine code hash leaves it out (runs/provenance.py NOT_RESULT_CODE); the stability
matrix's own hash covers it."""
from __future__ import annotations

import math
from pathlib import Path

from typing import TYPE_CHECKING

from .. import engines
from ..engines import Engine, model_tolerances, number as _number
from ..scenes import Scene

if TYPE_CHECKING:      # the runner and the records load when a run needs them
    from ..runs.record import RunRecord


class ContinuumEngine(Engine):
    name = label = "continuum"
    size_unit, throughput_unit = "cells", "cell-steps/CPU s"
    color, marker = "#1f77b4", "o"
    @property
    def RefusedScene(self):
        from .runner import RefusedScene
        return RefusedScene
    # 3% flow, 2% bed: the same binary and inputs give the same numbers; the bands absorb a
    # different CPU or libm, which granular flow amplifies. Steps: adaptive Courant step.
    tolerances = model_tolerances(flow=0.03, bed=0.02, steps=0.05, simulated=1e-4)

    def absolute_tolerance(self, metric: str, row: dict) -> float:
        return 1e-5 if metric == "drained_fraction" else 0.0

    def run(self, scene, level, np_ranks=1, *, force=False, variant=None, options=None):
        from . import runner
        if options:
            raise self.RefusedScene(f"options {', '.join(sorted(options))}: the continuum "
                                    "engine takes none (set the scene's fields with --set)")
        try:
            return self.note_how_to_open(runner.run_scene(scene, level, np_ranks, force=force,
                                                          variant=variant))
        except (self.RefusedScene, KeyboardInterrupt):
            raise
        except Exception as err:    # noqa: BLE001 - the runner's own code failed after the solver
            failed = self._recorded_failure(scene, level, variant, err)
            if not failed:
                raise          # not a dead solver: a fault of the code, with its traceback
            return failed

    def _recorded_failure(self, scene, level, variant, err) -> list[RunRecord]:
        """A solver that dies before its first output leaves the runner's readers nothing
        to read: the variant it left "running" is recorded failed, with the solver's own
        last lines, so that no record stays "running" and no traceback reaches the user.
        Only the records converted here are returned (none: the error was not this)."""
        import traceback

        from ..runs.record import RunRecord, run_dir
        from .foam import fatal_message
        out = []
        for name in self.variants(scene):
            name = "_".join(filter(None, (variant, name))) or None
            folder = run_dir(scene.name, self.name, level, name)
            try:
                record = RunRecord.read(folder)
            except (OSError, ValueError, TypeError):
                continue
            if record.status != "running":
                continue
            log = folder / "case" / "log.twoPhaseEulerFoam"
            text = log.read_text(errors="replace") if log.exists() else ""
            if not text:
                continue      # the solver never started: not a dead solver
            record.status = "failed"
            where = traceback.extract_tb(err.__traceback__)[-1]
            record.message = (f"{fatal_message(text)}\n(then reading its outputs failed: "
                              f"{type(err).__name__}: {err}, at {Path(where.filename).name}:"
                              f"{where.lineno})")
            record.write(folder)
            out.append(record)
        return out

    def variants(self, scene: Scene) -> list[str]:
        from . import runner
        return [v.name or "" for v in runner.variants(scene)]

    def variant_scenes(self, scene: Scene):
        from . import runner
        return [(v.name or "", v.scene) for v in runner.variants(scene)]

    def code_hash(self) -> str:
        from . import runner
        return runner.code_hash()

    def input_manifest(self, scene, record):
        from . import inputs
        spec = inputs.case_spec(scene, record.level, record.variant,
                                record.extra.get("vibration_model"), record.mpi_ranks)
        return inputs.build_manifest(spec, record.inputs.get("derived", {}))

    def bounds(self, record: RunRecord, alpha_max: float) -> tuple[bool, str]:
        b = record.extra.get("bounds") or {}
        if not b:
            return False, "no bounds recorded (the solver wrote no fieldMinMax)"
        problems = []
        lo, hi = b.get("alpha_min", math.nan), b.get("alpha_max", math.nan)
        tmin = b.get("theta_min", math.nan)
        slack = engines.ALPHA_SLACK     # read here: a stress knob may set it for one case
        parts = [f"alpha [{lo:.3g}, {hi:.4g}] (<= {alpha_max + slack:g})", f"Theta min {tmin:.3g}"]
        if b.get("nan_seen") or not all(map(math.isfinite, (lo, hi, tmin))):
            problems.append("NaN/Inf")
        if lo < 0 or hi > alpha_max + slack:
            problems.append("alpha out of range")
        if tmin < 0:
            problems.append("Theta < 0")
        mass_ok, mass_text = super().bounds(record, alpha_max)
        parts.append(mass_text.split("; OUT")[0])
        if not mass_ok:
            problems.append("mass balance")
        return not problems, ", ".join(parts) + (f"; OUT: {', '.join(problems)}" if problems else "")

    def viewer_files(self, run_dir: Path) -> list[Path]:
        foam = run_dir / "case" / "case.foam"
        return [foam] if foam.exists() else []

    @staticmethod
    def cell_centres(case: Path, time_dirs: list[Path]) -> None:
        """Write the cell centres C into each time folder lacking them (the pictures read
        them beside alpha.particles)."""
        from .foam import run_utility
        for time_dir in time_dirs:
            if not (time_dir / "C").exists():
                run_utility(["postProcess", "-func", "writeCellCentres", "-time", time_dir.name],
                            case, "writeCellCentres.picture")

    def picture(self, run_dir: Path, scene: Scene, title: str, out: Path) -> Path | None:
        from ..pictures import continuum_figure, picked_times
        try:
            self.cell_centres(run_dir / "case", picked_times(run_dir / "case"))
            return continuum_figure(run_dir / "case", f"{title}: solids fraction",
                                    scene.powder.alpha_max, scene.geometry.kind == "conical_funnel", out)
        except (RuntimeError, OSError, ValueError) as err:    # no picture is no failure
            print(f"no picture of {title}: {err}")
            return None

    def size(self, record: RunRecord) -> float:
        return float(record.cells) if record.cells else math.nan

    def throughput(self, record: RunRecord) -> float:
        cpu = _number(record.cpu_s)
        return record.cells * (record.steps or 0) / cpu if record.cells and cpu > 0 else math.nan

    def vibration_model(self, record: RunRecord, frequency_Hz) -> str:
        return record.extra.get("vibration_model") or ""


ENGINE = ContinuumEngine()
