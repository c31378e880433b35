"""The DEM engine as every command sees it (powderbench.engines.Engine): how a scene is
run through runner.py and how its run.json reads (the periodic slab, the reduced fill, the
full-size projection). It makes no result, so the engine code hash leaves it out
(runs/provenance.py NOT_RESULT_CODE)."""
from __future__ import annotations

import math

from typing import TYPE_CHECKING

from ..engines import Engine, model_tolerances, number
from ..scenes import Scene
from .physics import DemOptions

if TYPE_CHECKING:      # the runner and the records load when a run needs them
    from ..runs.record import RunRecord


#: LIGGGHTS' floor on Young's modulus in SI units ("youngsModulus >= 5e6 required for SI
#: units", src/global_properties.cpp), without its 'soft_particles yes' override
LIGGGHTS_MIN_YOUNGS_PA = 5e6
#: and its ceiling ("youngsModulus <= 1e9 required for SI units"), without 'hard_particles yes'
LIGGGHTS_MAX_YOUNGS_PA = 1e9
#: a periodic slab must hold the neighbour cutoff, the contact distance d plus the 0.25 d
#: skin (dem/deck.py): the vibrated bed's DEM failed at 1.2 d (LIGGGHTS' region neighbour
#: list assertion; none inserted at 1.0 d) and ran at 1.3 and 1.5 d
SLAB_CUTOFF_DIAMETERS = 1.25


class DemEngine(Engine):
    name, label = "dem", "DEM"
    size_unit, throughput_unit = "particles", "particle-steps/CPU s"
    color, marker = "#d62728", "s"
    options = {"dt_fraction": "time step as a fraction of the Rayleigh time (default 0.2)",
               "seed": "insertion seed, a prime > 10000 (default 32452843); a seed ensemble "
                       "runs each seed as its own --set variant or study"}
    @property
    def RefusedScene(self):
        from .runner import RefusedScene
        return RefusedScene
    # 5% flow, 3% bed: collisions amplify rounding faster than the continuum; steps: a
    # fixed step, the fill's length varies
    tolerances = model_tolerances(flow=0.05, bed=0.03, steps=0.02, simulated=1e-3)

    def absolute_tolerance(self, metric: str, row: dict) -> float:
        if metric == "drained_fraction":     # two particles' worth
            n = row.get("particles")
            return 2.0 / n if n and math.isfinite(n) and n > 0 else 1e-3
        return 1.0 if metric == "steps" else 0.0

    def run(self, scene, level, np_ranks=1, *, force=False, variant=None, options=None):
        """`options`: DemOptions fields, or the command line's names for them."""
        aliases = {"dt_fraction": "time_step_fraction"}
        opts = {aliases.get(k, k): v for k, v in (options or {}).items()}
        if isinstance(opts.get("seed"), float) and opts["seed"].is_integer():
            opts["seed"] = int(opts["seed"])        # the command line reads numbers as floats
        fields = set(DemOptions.__dataclass_fields__)
        unknown = sorted(set(opts) - fields)
        if unknown:
            raise self.RefusedScene(f"options {', '.join(unknown)}: the DEM engine takes "
                                    f"{', '.join(sorted(fields))}")
        dem_options = DemOptions(**opts)
        self._refuse_before_compute(scene, level, dem_options)
        from . import runner
        return self.note_how_to_open(runner.run_scene(scene, level, np_ranks, force=force,
                                                      variant=variant, options=dem_options))

    def _refuse_before_compute(self, scene, level, options) -> None:
        """What LIGGGHTS would stop on, refused from each run's plan before any compute: a
        plane scene's periodic slab thinner than the neighbour cutoff, and a Young's
        modulus outside the range LIGGGHTS accepts in SI units. The overlap rule scales
        the modulus with v_c^2 (v_c = sqrt(g D_open), or the peak wall speed), so the
        opening or the wall speed that reaches a bound follows from the plan's own."""
        from .plan import plan_run
        for _, case in self.variant_scenes(scene):
            try:
                plan = plan_run(case, level, options)
            except self.RefusedScene:
                continue       # the runner refuses it itself, and records the refusal
            cutoff = SLAB_CUTOFF_DIAMETERS * plan.diameter_m
            if plan.slab_depth_m is not None and plan.slab_depth_m < cutoff:
                raise self.RefusedScene(
                    f"powder.mean_diameter_m = {case.powder.mean_diameter_m:.4g} m: the DEM's "
                    f"periodic slab ({plan.slab_depth_m:.4g} m deep) is thinner than its neighbour "
                    f"cutoff, {SLAB_CUTOFF_DIAMETERS:g} DEM diameters ({cutoff:.4g} m at "
                    f"levels.{level}.dem.diameter_scale); allowed: a DEM diameter <= "
                    f"{plan.slab_depth_m / SLAB_CUTOFF_DIAMETERS:.4g} m, or a deeper geometry.depth_m")
            if plan.youngs_Pa > LIGGGHTS_MAX_YOUNGS_PA:
                vib = [v for v in case.operations.vibration if v.frequency_Hz > 0 and v.amplitude_m > 0]
                where = "operations.vibration.0.amplitude_m" if vib else "powder.youngs_modulus_Pa"
                value = vib[0].amplitude_m if vib else case.powder.youngs_modulus_Pa
                # E grows with v_c^2: the fastest wall LIGGGHTS accepts
                v_max = plan.characteristic_speed_m_s * math.sqrt(LIGGGHTS_MAX_YOUNGS_PA / plan.youngs_Pa)
                raise self.RefusedScene(
                    f"{where} = {value:.4g}: the DEM stiffens Young's modulus for an impact at "
                    f"v_c = {plan.characteristic_speed_m_s:.3g} m/s ({plan.speed_rule}) to "
                    f"{plan.youngs_Pa:.3g} Pa, over the {LIGGGHTS_MAX_YOUNGS_PA:g} Pa LIGGGHTS "
                    f"accepts in SI units; allowed for this powder: a peak wall speed A (2 pi f) "
                    f"<= {v_max:.3g} m/s")
            if plan.youngs_Pa >= LIGGGHTS_MIN_YOUNGS_PA:
                continue
            field = case.geometry.passage_field()
            value = float(getattr(case.geometry, field.rsplit(".", 1)[1]))
            raise self.RefusedScene(
                f"{field} = {value:.4g} m: the DEM softens Young's modulus for an impact at "
                f"v_c = {plan.characteristic_speed_m_s:.3g} m/s ({plan.speed_rule}) to "
                f"{plan.youngs_Pa:.3g} Pa, under the {LIGGGHTS_MIN_YOUNGS_PA:g} Pa LIGGGHTS "
                f"accepts in SI units; allowed for this powder: {field} >= "
                f"{value * LIGGGHTS_MIN_YOUNGS_PA / plan.youngs_Pa:.3g} m (or a faster wall)")

    def variants(self, scene: Scene) -> list[str]:
        from . import runner
        return [name or "" for name, _ in runner.variants(scene)]

    def variant_scenes(self, scene: Scene):
        from . import runner
        return [(name or "", sc) for name, sc in runner.variants(scene)]

    def code_hash(self) -> str:
        from . import runner
        return runner.code_hash()

    def input_manifest(self, scene, record):
        from . import inputs
        from .layout import build_layout
        from .physics import DemOptions
        from .plan import plan_run
        plan = plan_run(scene, record.level, DemOptions(**(record.extra.get("options") or {})))
        return inputs.build_manifest(plan, build_layout(plan), record.mpi_ranks,
                                     record.inputs.get("derived", {}))

    @staticmethod
    def _facts(record: RunRecord) -> dict:
        return record.extra.get("dem", {}) or {}

    def bounds(self, record: RunRecord, alpha_max: float) -> tuple[bool, str]:
        pb = record.extra.get("particle_balance") or {}
        n = pb.get("max_abs_error_particles")
        parts = [f"particle balance error {n}" if n is not None else "particle balance ?"]
        ov = (record.extra.get("fill") or {}).get("max_overlap_diameters")
        if ov is not None:
            parts.append(f"settled overlap {ov:.2g} d")
        return n == 0, ", ".join(parts) + ("" if n == 0 else "; OUT: particle balance")

    def viewer_files(self, run_dir):
        # ParaView opens particles_<step>.vtk as one time series through the group name
        frames = [f for f in (run_dir / "dumps").glob("particles_*.vtk") if "boundingBox" not in f.name]
        group = [run_dir / "dumps" / "particles_..vtk"] if frames else []
        # the walls of the main phase: the plug and lid that hold the fill are gone by then
        walls = [m for m in sorted((run_dir / "meshes").glob("*.stl")) if m.stem not in ("plug", "lid")]
        return group + walls

    def picture(self, run_dir, scene: Scene, title: str, out):
        from ..pictures import particles_figure
        return particles_figure(run_dir, f"{title}: particles by speed", out)

    def size(self, record: RunRecord) -> float:
        return float(record.particles) if record.particles else math.nan

    def throughput(self, record: RunRecord) -> float:
        measured = number(record.extra.get("particle_steps_per_cpu_s"))
        if measured > 0:
            return measured
        cpu = number(record.cpu_s)
        return record.particles * (record.steps or 0) / cpu if record.particles and cpu > 0 else math.nan

    def depth_m(self, record: RunRecord, scene: Scene) -> float:
        return self._facts(record).get("slab_depth_m") or super().depth_m(record, scene)

    def fill_fraction(self, record: RunRecord) -> float:
        reductions = {r.get("name"): r.get("factor") for r in self._facts(record).get("reductions", [])}
        return reductions.get("smaller fill", 1.0) or 1.0

    def vibration_model(self, record: RunRecord, frequency_Hz) -> str:
        return "moving wall" if frequency_Hz else ""

    def full_run(self, record: RunRecord, scene: Scene) -> tuple[float, str]:
        projection = record.extra.get("full_size_projection") or {}
        cpu = projection.get("cpu_s")
        return (float(cpu) if cpu is not None else math.nan), projection.get("rule", "")


ENGINE = DemEngine()
