"""`powderbench run SCENE --engine continuum`: write, mesh, fill, run, read back.

A run writes results/<scene>/continuum/<level>/[<variant>/] with case/ (the OpenFOAM
case), timeseries.csv and run.json. A run interrupted by Ctrl-C or a killed process is
recorded "interrupted" and resumes from the case's latest written time on the next call;
a solver error, NaN or out-of-bounds field is recorded "failed" with the solver's message.
"""
from __future__ import annotations

import re
import shutil
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from foamlib import FoamFieldFile

from ..geometry import wavy_duct_heights_m
from ..runs import archive, provenance, supervise
from ..runs.limits import ALPHA_SLACK, MASS_BALANCE_LIMIT
from ..runs.record import RunRecord, children_cpu_s, children_peak_memory_MiB, run_dir, write_timeseries
from ..scenes import Scene, scene_hash, select_models
from ..scenes.overrides import sweep_runs, vibrations_of
from ..scenes.geometry import ConicalFunnel, SlotHopper, VibratedBox, WavyDuct
from . import outputs
from . import inputs
from .case import CaseSpec, _slices, write_case, write_drain_stop, write_fill
from .foam import fatal_message, foam_command, run_utility, solver_version
from .mesh import UnsupportedGeometry, mesh_plan



class RefusedScene(ValueError):
    """The continuum side cannot represent this scene; nothing was meshed."""


@dataclass
class Variant:
    name: str | None
    scene: Scene
    vibration_model: str | None


def code_hash() -> str:
    """Hash of the code that makes a continuum result: this package, the shared scene,
    geometry and runs code, the C++ sources and the build scripts, by content
    (runs/provenance.py), so that the same commit hashes the same on any machine."""
    return provenance.engine_code_hash("continuum")


def variants(scene: Scene) -> list[Variant]:
    """One case per vibration representation the scene asks for and per sweep value
    (scenes/overrides.sweep_runs names them as every engine does)."""
    models = sorted({m for v in scene.operations.vibration if v.frequency_Hz > 0 and v.amplitude_m > 0
                     for m in v.models}) or [None]
    out = []
    for swept_name, swept in sweep_runs(scene):
        for model in models:
            # the variant's scene asks for its one representation only, so that run.json's
            # model list says what this case ran
            one = swept if model is None else _with_models(swept, model)
            parts = [swept_name] if swept_name else []
            if model is not None and len(models) > 1:
                parts.append(model)
            out.append(Variant("_".join(parts) or None, one, model))
    return out


def _with_models(scene: Scene, model: str) -> Scene:
    data = scene.model_dump()
    for v in data["operations"]["vibration"]:
        if model in v["models"]:
            v["models"] = [model]
    return Scene.model_validate(data)


def refuse_if_unrepresentable(scene: Scene, level_name: str) -> None:
    if level_name not in scene.levels:
        raise RefusedScene(f"--level {level_name}: scene '{scene.name}' has levels "
                           f"{', '.join(scene.levels)}")
    try:
        mesh_plan(scene, scene.levels[level_name])
    except UnsupportedGeometry as err:
        raise RefusedScene(str(err)) from None
    sel = select_models(scene)
    if sel.is_active("cohesion", "continuum") and scene.powder.cohesion.interparticle_force_N is None:
        raise RefusedScene("powder.cohesion.interparticle_force_N = None: required (N, > 0) when "
                           "the continuum's cohesion is on (Eq 25 needs F_ip); cohesion is on "
                           f"because {next(c.reason for c in sel.choices if c.name == 'cohesion')}")


def fill_floor_m(scene: Scene) -> float:
    """Height below which the initial fill does not reach (powder rests on a closed
    orifice or slot; the receiving region below is empty)."""
    g = scene.geometry
    if isinstance(g, (ConicalFunnel, SlotHopper)):
        return g.outlet_height_m()
    if isinstance(g, VibratedBox):
        return 0.0
    if isinstance(g, WavyDuct):  # the fill rests on the hopper floor, at the duct's top
        return wavy_duct_heights_m(g)[1]
    raise UnsupportedGeometry(g.kind)


def plan_fill(case: Path, spec: CaseSpec) -> tuple[float, float, float]:
    """(fill top height, fill bottom height, initial solids mass in kg) from the real mesh."""
    run_utility(["postProcess", "-func", "writeCellCentres", "-time", "0"], case, "writeCellCentres")
    run_utility(["postProcess", "-func", "writeCellVolumes", "-time", "0"], case, "writeCellVolumes")
    y = np.asarray(FoamFieldFile(case / "0/Cy").internal_field, dtype=float)
    vol = np.asarray(FoamFieldFile(case / "0/V").internal_field, dtype=float)
    fill = spec.scene.fill
    rho, alpha = spec.scene.powder.solid_density_kg_m3, fill.solids_fraction
    floor = fill_floor_m(spec.scene)
    order = np.argsort(y)
    y, vol = y[order], vol[order]
    inside = y >= floor
    mass = np.cumsum(np.where(inside, vol, 0.0)) * rho * alpha * spec.mesh.volume_factor
    if fill.height_m is not None:
        top = floor + fill.height_m
    else:
        # the fill box selects whole rows of cells (by centre height): take the row whose
        # cumulative mass is nearest the requested mass
        rows = np.unique(y)
        row_mass = np.array([mass[np.searchsorted(y, r, side="right") - 1] for r in rows])
        if row_mass[-1] < fill.mass_kg:
            raise RefusedScene(f"fill.mass_kg = {fill.mass_kg} kg does not fit: the geometry holds "
                               f"{row_mass[-1]:.4g} kg at solids fraction {alpha}")
        top = float(rows[int(np.argmin(np.abs(row_mass - fill.mass_kg)))])
    # box selection is by cell centre; nudge the top to include the last cell's centre
    top += 1e-9
    m0 = float(rho * alpha * spec.mesh.volume_factor * vol[(y >= floor) & (y <= top)].sum())
    for name in ("C", "Cx", "Cy", "Cz", "V"):
        (case / "0" / name).unlink(missing_ok=True)
    return top, floor, m0


def run_solver(case: Path, spec: CaseSpec, np_ranks: int, label: str) -> tuple[int, str, int, float]:
    """Run twoPhaseEulerFoam with progress and the watchdog; (exit code, log, steps,
    peak memory of the solver's processes in MiB)."""
    log_path = case / "log.twoPhaseEulerFoam"
    start_t = outputs.latest_time(case)
    progress = supervise.Progress(f"continuum {label}")
    seen = {"steps": 0, "t": start_t, "offset": log_path.stat().st_size if log_path.exists() else 0}
    t0 = time.monotonic()

    def tick() -> int:
        # new "Time =" lines since the last tick: the step count is the watchdog's progress
        with open(log_path, errors="replace") as f:
            f.seek(seen["offset"])
            chunk = f.read()
            seen["offset"] = f.tell()
        times = re.findall(r"^Time = (\S+)", chunk, flags=re.M)
        if times:
            seen["steps"] += len(times)
            seen["t"] = float(times[-1])
            elapsed = time.monotonic() - t0
            progress.show(f"t = {seen['t']:.5g} / {spec.end_time_s:g} s, {seen['steps']} steps, "
                          f"{seen['steps'] / elapsed if elapsed else 0:.1f} steps/s, ETA "
                          + supervise.eta_text(seen["t"] - start_t, spec.end_time_s - start_t, elapsed))
        return seen["steps"]

    try:
        outcome = supervise.run(foam_command(["twoPhaseEulerFoam"], np_ranks), case, log_path,
                                append=True, on_tick=tick, tick_s=1.0)
    finally:
        progress.close()
    log = log_path.read_text(errors="replace")
    if outcome.stalled:
        log += f"\nwatchdog: no new time step for {supervise.WATCHDOG_S:.0f} s at t = {seen['t']} s"
    return outcome.returncode, log, seen["steps"], outcome.peak_memory_MiB


def run_variant(scene: Scene, level_name: str, variant: Variant, np_ranks: int = 1,
                force: bool = False) -> RunRecord:
    """One case, holding its run directory; a directory another process holds is refused."""
    out = run_dir(scene.name, "continuum", level_name, variant.name)
    try:
        with supervise.run_lock(out), supervise.sigterm_interrupts():
            return _run_variant(scene, level_name, variant, np_ranks, force)
    except supervise.RunLocked as err:
        raise RefusedScene(str(err)) from None


def _run_variant(scene: Scene, level_name: str, variant: Variant, np_ranks: int,
                 force: bool) -> RunRecord:
    sel = select_models(variant.scene)
    out = run_dir(scene.name, "continuum", level_name, variant.name)
    case = out / "case"
    spec = inputs.case_spec(variant.scene, level_name, variant.name, variant.vibration_model,
                            np_ranks)
    record = RunRecord(scene=scene.name, scene_hash=scene_hash(variant.scene), engine="continuum",
                       engine_version=solver_version(), level=level_name, code_hash=code_hash(),
                       variant=variant.name, cells=spec.mesh.cell_count(), mpi_ranks=np_ranks,
                       target_simulated_s=spec.end_time_s,
                       models=[c.__dict__ for c in sel.for_engine("continuum")],
                       warnings=list(sel.warnings))
    record.extra["vibration"] = vibrations_of(variant.scene)
    if variant.vibration_model:
        record.extra["vibration_model"] = variant.vibration_model
    previous = _previous(out)
    if previous and previous.complete and not force and _same(previous, record, variant.scene):
        return previous
    archived = None if force else archive.reuse(out, lambda rec: _same(rec, record, variant.scene))
    if archived is not None:
        return archived
    resume = (previous is not None and previous.status in ("interrupted", "running")
              and _same(previous, record, variant.scene) and case.exists() and not force)
    cpu0 = children_cpu_s()
    wall0 = time.monotonic()
    if resume:
        record.extra = previous.extra
        record.wall_s, record.cpu_s = previous.wall_s, previous.cpu_s
        record.inputs = previous.inputs
        record.started_utc = previous.started_utc
        # the solver restarts from the latest written time (startFrom latestTime); what the
        # killed run's function objects wrote from that time on is recomputed
        outputs.discard_from(case, outputs.latest_time(case if np_ranks <= 1 else case / "processor0"))
    else:
        record.write(out)  # "running" before the old case goes: a stale "complete" never outlives it
        shutil.rmtree(case, ignore_errors=True)
        case.mkdir(parents=True)
        write_case(case, spec)
        run_utility(["blockMesh"], case, "blockMesh")
        if (case / "system/topoSetDict").exists():
            run_utility(["topoSet"], case, "topoSet")
        top, floor, m0 = plan_fill(case, spec)
        write_fill(case, spec, top, floor)
        write_drain_stop(case, spec, m0)
        record.inputs = inputs.build_manifest(spec, {"fill_top_m": top, "fill_bottom_m": floor,
                                                     "initial_mass_kg": m0})
        run_utility(["setFields"], case, "setFields")
        record.extra.update(initial_mass_kg=m0, fill_top_m=top, fill_bottom_m=floor,
                            requested_fill_mass_kg=scene.fill.mass_kg,
                            volume_factor=spec.mesh.volume_factor, mesh_mode=spec.mesh.mode)
        if np_ranks > 1:
            run_utility(["decomposePar", "-force"], case, "decomposePar")
    record.status = "running"
    record.write(out)
    label = f"{scene.name}/{level_name}" + (f"/{variant.name}" if variant.name else "")
    try:
        rc, log, steps, peak_MiB = run_solver(case, spec, np_ranks, label)
        record.peak_memory_MiB = max(record.peak_memory_MiB, peak_MiB)
    except KeyboardInterrupt:
        _finish(record, out, case, spec, cpu0, wall0, status="interrupted",
                message="interrupted by the user; the next run resumes from the latest written time")
        raise
    status = "complete" if rc == 0 else "failed"
    if np_ranks > 1:
        _reconstruct(case, record)
    _finish(record, out, case, spec, cpu0, wall0, status=status,
            message="" if rc == 0 else fatal_message(log), steps_this_run=steps)
    return record


def _reconstruct(case: Path, record: RunRecord) -> None:
    """Fields of a parallel run into the case's own time folders, so that ParaView and
    the post-processing utilities open it as a serial case; the processor folders go
    once that worked (an interrupted run keeps them: it resumes from them)."""
    try:
        run_utility(["reconstructPar"], case, "reconstructPar")
    except RuntimeError as err:
        record.warnings.append(f"reconstructPar failed, the fields stay in processor*/: {err}")
        return
    for proc_dir in case.glob("processor*"):
        shutil.rmtree(proc_dir, ignore_errors=True)
    record.extra["reconstructed"] = True


def _drain_stopped(case: Path) -> bool:
    """Whether runTimeControl ended the run because the domain drained (write_drain_stop):
    its condition's line in the solver log."""
    log = case / "log.twoPhaseEulerFoam"
    if not log.exists():
        return False
    with open(log, "rb") as f:           # the end of the log: a long run's is tens of MB
        f.seek(max(0, log.stat().st_size - 200_000))
        tail = f.read().decode(errors="replace")
    return "drained condition satisfied" in tail and "Stopping calculation" in tail


def _last_log_time(case: Path) -> float:
    log = case / "log.twoPhaseEulerFoam"
    times = re.findall(r"^Time = (\S+)", log.read_text(errors="replace"), flags=re.M) if log.exists() else []
    return float(times[-1]) if times else 0.0


def _previous(out: Path) -> RunRecord | None:
    try:
        return RunRecord.read(out)
    except (FileNotFoundError, ValueError, TypeError):
        return None


def _same(previous: RunRecord, record: RunRecord, scene: Scene) -> bool:
    """A recorded run is this run: the same scene, level and ranks, and current (its inputs
    are what the code writes now, its solver is the one installed: archive.currency)."""
    return ((previous.scene_hash, previous.level, previous.mpi_ranks)
            == (record.scene_hash, record.level, record.mpi_ranks)
            and not archive.currency(previous, scene))


def _finish(record: RunRecord, out: Path, case: Path, spec: CaseSpec, cpu0: float, wall0: float,
            status: str, message: str, steps_this_run: int = 0) -> None:
    record.wall_s += time.monotonic() - wall0
    record.cpu_s += children_cpu_s() - cpu0
    record.peak_memory_MiB = max(record.peak_memory_MiB, children_peak_memory_MiB())
    m0 = record.extra["initial_mass_kg"]
    balance = outputs.mass_balance(case, spec.scene.powder.solid_density_kg_m3,
                                   spec.mesh.volume_factor, spec.open_patches, m0)
    frame = balance.frame
    solver_s = _last_log_time(case)   # read once: the log of a long run is tens of MB
    if not frame.empty:
        # the solver's own last time: function-object rows can lag the final step
        record.simulated_s = max(float(frame.t_s.iloc[-1]), solver_s)
        record.steps = len(frame)
        record.time_step_s = record.simulated_s / record.steps if record.steps else None
        record.mass_balance_error = balance.error
    if spec.hopper_floor_m > 0:
        hopper = outputs.read_table(case, "solidsVolumeHopper", "volFieldValue.dat")
        frame["mass_in_hopper_kg"] = np.interp(frame.t_s, hopper["t"], hopper[1]) * \
            spec.scene.powder.solid_density_kg_m3 * spec.mesh.volume_factor
    series = outputs.downsample(frame)
    if "bed_height" in spec.scene.measure:
        beds = outputs.bed_heights(case, _slices(spec))
        series = series.merge(beds, on="t_s", how="outer").sort_values("t_s")
    write_timeseries(out, series)
    worst = outputs.bounds(case)
    record.extra["bounds"] = worst
    problems = []
    alpha_max = spec.scene.powder.alpha_max
    if worst.get("nan_seen"):
        problems.append("NaN or Inf in alpha.particles or Theta.particles")
    if worst and (worst["alpha_min"] < 0 or worst["alpha_max"] > alpha_max + ALPHA_SLACK):
        problems.append(f"alpha.particles left [0, alphaMax + {ALPHA_SLACK}] = [0, "
                        f"{alpha_max + ALPHA_SLACK}]: min {worst['alpha_min']:.4g}, "
                        f"max {worst['alpha_max']:.4g}")
    if worst and worst["theta_min"] < 0:
        problems.append(f"Theta.particles < 0: {worst['theta_min']:.4g}")
    if record.mass_balance_error is not None and record.mass_balance_error > MASS_BALANCE_LIMIT:
        problems.append(f"mass balance error {record.mass_balance_error:.3g} > {MASS_BALANCE_LIMIT}")
    # OpenFOAM ends once less than half a time step remains (Time::run), so a complete run
    # may stop up to one step short of endTime; a drained run ends where it drained
    last_dt = float(np.diff(frame.t_s.to_numpy()[-2:])[0]) if len(frame) > 1 else 0.0
    drained = status == "complete" and _drain_stopped(case)
    if drained:
        record.extra["drained_stop"] = {"t_s": record.simulated_s,
                                        "mass_fraction": spec.level.stop_at_mass_fraction}
    if status == "complete" and not drained and \
            record.simulated_s < spec.end_time_s - max(1e-6 * spec.end_time_s, last_dt):
        problems.append(f"solver stopped at t = {record.simulated_s} s before endTime {spec.end_time_s} s")
    if status == "complete" and not frame.empty and \
            float(frame.t_s.iloc[-1]) < solver_s - max(1e-6 * spec.end_time_s, 2 * last_dt):
        problems.append(f"the function-object tables end at t = {float(frame.t_s.iloc[-1]):.6g} s "
                        f"but the solver reached {solver_s:.6g} s: the run's output is incomplete")
    if status == "complete" and problems:
        status, message = "failed", "; ".join(problems)
    elif problems:
        record.warnings.extend(problems)
    record.status, record.message = status, message
    record.write(out)


def run_scene(scene: Scene, level_name: str, np_ranks: int = 1, force: bool = False,
              variant: str | None = None) -> list[RunRecord]:
    """Every variant of a scene at a level; one variant's failure does not stop the others.

    `variant` names a scene changed by the user (`powderbench run --set FIELD=VALUE`): its
    results go below results/<scene>/continuum/<level>/<variant>/."""
    refuse_if_unrepresentable(scene, level_name)
    records = []
    todo = variants(scene)
    if variant:
        todo = [Variant("_".join(filter(None, (variant, v.name))), v.scene, v.vibration_model)
                for v in todo]
    for variant in todo:
        try:
            records.append(run_variant(scene, level_name, variant, np_ranks, force))
        except RuntimeError as err:  # a utility (blockMesh, setFields, ...) failed
            record = RunRecord(scene=scene.name, scene_hash=scene_hash(variant.scene),
                               engine="continuum", engine_version=solver_version(),
                               level=level_name, code_hash=code_hash(), variant=variant.name,
                               status="failed", message=str(err))
            record.write(run_dir(scene.name, "continuum", level_name, variant.name))
            records.append(record)
    return records
