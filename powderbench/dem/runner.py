"""Run a scene through LIGGGHTS: `run_scene(scene, level, np)`.

Phases, each a LIGGGHTS process (`liggghts -in FILE -log FILE`, the screen to a file;
`mpirun -np N` when N > 1):
1. fill (in.fill): insert the requested particles in rounds, settle, write
   restart/settled.restart;
2. main (in.main): from a restart file, plug and lid removed, vibration and manipulation
   on; a restart file restart/main.<step>.restart every plan.restart_steps.

An interrupted run (Ctrl-C, SIGTERM, a killed process) is recorded "interrupted"; the
next call with the same scene, level and code resumes from the newest restart file. A
complete run is reused as it is (pass fresh=True to run it again).
Outputs in results/<scene>/dem/<level>[/<variant>]/: timeseries.csv and run.json
(powderbench.runs), plus the decks, meshes, logs and restart files.
"""
from __future__ import annotations

import math
import os
import shutil
import time
from dataclasses import asdict
from pathlib import Path

import numpy as np
import pandas as pd

from ..geometry.stl import in_wavy_duct_jacket as stl_in_jacket
from ..paths import REPO
from ..runs import RunRecord, archive, mass_balance_error, provenance, run_dir, supervise, write_timeseries
from ..scenes import Scene, scene_hash
from ..scenes.overrides import sweep_runs, vibrations_of
from . import outputs
from . import inputs
from .layout import Layout, build_layout
from .physics import DemOptions, DemRefusal
from .plan import MAX_SETTLED_OVERLAP, DemPlan, full_size_projection, plan_run

LIGGGHTS = "liggghts"
ENGINE = "dem"
#: files and folders a run creates (and a fresh run removes); variant folders are kept
RUN_FILES = ("meshes", "restart", "dumps", "in.fill", "in.main", "state.json", "run.json",
             "timeseries.csv", "settled.dump")
RUN_PATTERNS = ("ts.*.txt", "log.*.txt", "screen.*.txt", "restart_forced_liggghts_*.data")


class RunInterrupted(KeyboardInterrupt):
    """Ctrl-C or SIGTERM during a run; the run is recorded "interrupted" and resumable."""


#: the name the command line catches for every engine (powderbench.cli)
RefusedScene = DemRefusal


def code_hash() -> str:
    """Hash of the code that makes a DEM result (reuse is refused when it changes): this
    package and the shared geometry and runs code, by content (runs/provenance.py)."""
    return provenance.engine_code_hash(ENGINE)


def liggghts_command(np_ranks: int) -> list[str]:
    exe = shutil.which(LIGGGHTS)
    if exe is None:
        raise DemRefusal("liggghts: not found on PATH; install it with `make setup` "
                         "(Debian package liggghts 3.8.0)")
    # line-buffered output: an error followed by MPI_Abort otherwise loses its ERROR line
    stdbuf = shutil.which("stdbuf")
    exe_cmd = [stdbuf, "-oL", "-eL", exe] if stdbuf else [exe]
    if np_ranks <= 1:
        return exe_cmd
    mpirun = shutil.which("mpirun")
    if mpirun is None:
        raise DemRefusal(f"--np = {np_ranks}: mpirun not found; install openmpi-bin or use --np 1")
    cmd = [mpirun, "-np", str(np_ranks), "--oversubscribe"]
    if hasattr(os, "geteuid") and os.geteuid() == 0:
        cmd.append("--allow-run-as-root")
    return cmd + exe_cmd


# ------------------------------------------------------------------------- the run
class _Run:
    def __init__(self, scene: Scene, level: str, np_ranks: int, variant: str | None,
                 options: DemOptions, progress: bool, stop_after_chunks: int | None):
        self.scene, self.level, self.np = scene, level, max(1, int(np_ranks))
        self.variant, self.options = variant, options
        self.dir = run_dir(scene.name, ENGINE, level, variant)
        self.progress = supervise.Progress(
            f"dem {scene.name}/{level}" + (f"/{variant}" if variant else ""), progress, every_s=10.0)
        self.stop_after_chunks = stop_after_chunks
        self.peak_MiB = 0.0
        self.cpu_s = 0.0
        self.t_start = time.monotonic()
        self.prior = {"cpu_s": 0.0, "wall_s": 0.0, "peak_MiB": 0.0}
        self.started_utc = provenance.utc_now()   # kept through resumes (_run_locked)
        self.inputs: dict = {}                    # the manifest, once the fill has settled

    # --------------------------------------------------------------- bookkeeping
    def record_refusal(self, message: str) -> None:
        self.dir.mkdir(parents=True, exist_ok=True)
        self.record(None, "refused", message).write(self.dir)

    def record(self, plan: DemPlan | None, status: str, message: str = "") -> RunRecord:
        rec = RunRecord(scene=self.scene.name, scene_hash=scene_hash(self.scene), engine=ENGINE,
                        engine_version=self.version, level=self.level, code_hash=code_hash(),
                        variant=self.variant, status=status, message=message,
                        mpi_ranks=self.np, started_utc=self.started_utc)
        if plan is not None:
            rec.time_step_s = plan.dt_s
            rec.target_simulated_s = plan.target_s
            rec.models = plan.models + [{
                "name": "atmosphere", "engine": "dem", "active": False,
                "detail": "no gas: dry DEM (no drag, no buoyancy, no air pressure)",
                "reason": "LIGGGHTS runs the particles alone; the continuum models the gas"}]
            rec.warnings = list(plan.warnings)
        rec.wall_s = self.prior["wall_s"] + (time.monotonic() - self.t_start)
        rec.cpu_s = self.prior["cpu_s"] + self.cpu_s
        rec.peak_memory_MiB = max(self.prior["peak_MiB"], self.peak_MiB)
        rec.inputs = self.inputs
        return rec

    @property
    def version(self) -> str:
        return getattr(self, "_version", None) or liggghts_version() or "LIGGGHTS (unknown version)"

    def state_path(self) -> Path:
        return self.dir / "state.json"

    def read_state(self) -> dict:
        import json
        p = self.state_path()
        return json.loads(p.read_text()) if p.exists() else {}

    def write_state(self, state: dict) -> None:
        import json
        tmp = self.state_path().with_suffix(".tmp")
        tmp.write_text(json.dumps(state, indent=2))
        os.replace(tmp, self.state_path())

    def clean(self) -> None:
        for name in RUN_FILES:
            p = self.dir / name
            if p.is_dir():
                shutil.rmtree(p)
            elif p.exists():
                p.unlink()
        for pattern in RUN_PATTERNS:
            for p in self.dir.glob(pattern):
                p.unlink()

    # --------------------------------------------------------------- processes
    def liggghts(self, deck: str, seg: str, variables: dict, monitor) -> tuple[int, str]:
        cmd = liggghts_command(self.np) + ["-in", deck, "-log", f"log.{seg}.txt"]
        for k, v in variables.items():
            cmd += ["-var", k, str(v)]
        screen = self.dir / f"screen.{seg}.txt"
        try:
            outcome = supervise.run(cmd, self.dir, screen, on_tick=lambda: monitor(screen))
        except BaseException:
            # LIGGGHTS answers SIGTERM with a restart of its own; the run resumes from
            # restart/main.<step>.restart instead
            for p in self.dir.glob("restart_forced_liggghts_*.data"):
                p.unlink(missing_ok=True)
            raise
        self.cpu_s += outcome.cpu_s
        self.peak_MiB = max(self.peak_MiB, outcome.peak_memory_MiB)
        text = screen.read_text(errors="replace")
        version = outputs.engine_version(text)
        if version:
            self._version = version
        if outcome.stalled:
            # an ERROR line: the phases report it as the run's failure message, verbatim
            text += (f"\nERROR: watchdog: no new LIGGGHTS output for {supervise.WATCHDOG_S:g} s "
                     f"(wall clock) in {seg}; stopped. Last output: "
                     + " | ".join(text.strip().splitlines()[-5:]) + "\n")
            return -9, text
        return outcome.returncode, text


def liggghts_version() -> str | None:
    version = provenance.debian_version("liggghts")
    return f"LIGGGHTS-PUBLIC (Debian liggghts {version})" if version else None


def _failure(text: str, rc: int, what: str) -> str:
    errors = outputs.error_lines(text)
    if errors:
        return "; ".join(errors)
    tail = [l for l in text.strip().splitlines()[-5:]]
    return f"{what} ended with exit code {rc} and no ERROR line; last lines: " + " | ".join(tail)


# ---------------------------------------------------------------------------- API
def variants(scene: Scene) -> list[tuple[str | None, Scene]]:
    """The runs a scene asks for: one per sweep value (scenes/overrides.sweep_runs), or the
    scene itself. The wall really moves in DEM, so there are no variants per continuum
    vibration representation."""
    return sweep_runs(scene)


def run_scene(scene: Scene, level: str, np: int = 1, force: bool = False, *,
              variant: str | None = None, options: DemOptions | None = None,
              progress: bool = True, stop_after_chunks: int | None = None) -> list[RunRecord]:
    """Run `scene` at `level` through LIGGGHTS; one record per variant (the sweep values,
    or `variant` alone when given: then the scene is run as it is, without its sweep).

    Every variant is planned before any runs, so bad input is refused (RefusedScene, after
    recording status "refused") before any compute. Ctrl-C / SIGTERM raise RunInterrupted
    (a KeyboardInterrupt) after recording "interrupted". `force` runs a complete result
    again. `stop_after_chunks` interrupts the main phase after that many restart files
    (a test hook for the resume path)."""
    options = options or DemOptions()
    if int(np) != np or np < 1:
        raise DemRefusal(f"--np = {np!r}: MPI ranks must be a whole number; allowed >= 1; unit ranks")
    todo = [(variant, scene)] if variant is not None else variants(scene)
    for name, sc in todo:
        try:
            plan_run(sc, level, options)
        except DemRefusal as err:
            _Run(sc, level, np, name, options, progress, None).record_refusal(str(err))
            raise
    return [run_one(sc, level, np, variant=name, options=options, fresh=force,
                    progress=progress, stop_after_chunks=stop_after_chunks)
            for name, sc in todo]


def run_one(scene: Scene, level: str, np: int = 1, *, variant: str | None = None,
            options: DemOptions | None = None, fresh: bool = False, progress: bool = True,
            stop_after_chunks: int | None = None) -> RunRecord:
    """One run (one variant) in results/<scene>/dem/<level>[/<variant>]/."""
    options = options or DemOptions()
    run = _Run(scene, level, np, variant, options, progress, stop_after_chunks)
    try:
        with supervise.run_lock(run.dir), supervise.sigterm_interrupts():
            return _run_locked(run, fresh)
    except supervise.RunLocked as err:
        raise DemRefusal(str(err)) from None


def _run_locked(run: _Run, fresh: bool) -> RunRecord:
    try:
        plan = plan_run(run.scene, run.level, run.options)
    except DemRefusal as err:
        run.record(None, "refused", str(err)).write(run.dir)
        raise
    previous = None
    if (run.dir / "run.json").exists():
        try:
            previous = RunRecord.read(run.dir)
        except (ValueError, TypeError):
            previous = None
    same = previous is not None and _same(previous, run)
    if same and previous.status == "complete" and not fresh:
        run.progress.done(f"up to date: {run.dir / 'run.json'} (pass --force to run again)")
        return previous
    archived = None if fresh else archive.reuse(run.dir, lambda rec: _same(rec, run))
    if archived is not None:
        date, commit = archive.made_text(archived)
        run.progress.done(f"up to date: {run.dir / 'run.json'}, copied from the archive (made "
                          f"{date} at commit {commit}; pass --force to run again)")
        return archived
    if fresh or not same:
        run.clean()
    elif previous is not None and previous.status in ("interrupted", "running", "failed"):
        run.prior = {"cpu_s": previous.cpu_s, "wall_s": previous.wall_s,
                     "peak_MiB": previous.peak_memory_MiB}
        run.started_utc = previous.started_utc or run.started_utc
    layout = build_layout(plan)
    rec = run.record(plan, "running")
    rec.extra = _extra(plan, layout, run)
    rec.extra["pid"] = os.getpid()
    rec.write(run.dir)
    try:
        state = _fill_phase(run, plan, layout)
        if state.get("failed"):
            return _finish_failed(run, plan, layout, state["failed"], state)
        state = _main_phase(run, plan, layout, state)
        if state.get("failed"):
            return _finish_failed(run, plan, layout, state["failed"], state)
        return _finish(run, plan, layout, state)
    except (KeyboardInterrupt, RunInterrupted):
        state = run.read_state()
        t = state.get("last_t_s", 0.0)
        rec = run.record(plan, "interrupted",
                         f"interrupted at simulated t = {t:.4g} s of {plan.target_s:g} s; the same "
                         "command resumes from the newest restart file")
        rec.extra = _extra(plan, layout, run, state)
        rec.write(run.dir)
        run.progress.done(rec.message)
        raise RunInterrupted(rec.message) from None


def _same(previous: RunRecord, run: _Run) -> bool:
    """A recorded run is this run: same scene, level, variant and DEM options, and current
    (archive.currency: its inputs are what the code writes now, with the same LIGGGHTS)."""
    return (previous.scene_hash == scene_hash(run.scene) and previous.level == run.level
            and previous.variant == run.variant
            and previous.extra.get("options") == asdict(run.options)
            and not archive.currency(previous, run.scene))


def _extra(plan: DemPlan, layout: Layout, run: _Run, state: dict | None = None) -> dict:
    summary = plan.summary()
    summary["reductions"] = summary["reductions"] + layout.reductions
    summary["neighbor_bin_m"] = layout.neighbor_bin_m
    extra = {"dem": summary, "options": asdict(run.options), "vibration": vibrations_of(run.scene),
             "layout_notes": layout.notes, "run_dir": str(run.dir.relative_to(REPO))
             if run.dir.is_relative_to(REPO) else str(run.dir)}
    if state:
        extra["fill"] = state.get("fill")
    return extra


# --------------------------------------------------------------------------- fill
def _fill_phase(run: _Run, plan: DemPlan, layout: Layout) -> dict:
    state = run.read_state()
    if state.get("fill") and (run.dir / "restart" / "settled.restart").exists():
        state.pop("failed", None)  # a failed main phase is retried from its restart files
        if _overlap_failure(state["fill"]):
            state["failed"] = _overlap_failure(state["fill"])
        return state
    state = {"segments": []}
    inputs.write_inputs(run.dir, plan, layout)
    (run.dir / "restart").mkdir(exist_ok=True)
    (run.dir / "dumps").mkdir(exist_ok=True)

    def monitor(screen: Path) -> None:
        lines = outputs.pb_lines(_tail(screen))
        if not lines:
            run.progress.show("fill: starting")
            return
        kind, kv = lines[-1]
        if kind == "PB_FILL":
            run.progress.show(f"fill round {kv.get('round')}: {int(float(kv.get('inserted', 0))):,}"
                              f"/{plan.requested_particles:,} inserted")
        elif kind == "PB_SETTLE":
            run.progress.show(f"settling: kinetic energy {float(kv.get('ke_per_particle_J', 0)):.3g} "
                              "J per particle")

    rc, text = run.liggghts("in.fill", "fill", {}, monitor)
    pbs = outputs.pb_lines(text)
    settled = [kv for k, kv in pbs if k == "PB_SETTLED"]
    if rc != 0 or outputs.error_lines(text) or not settled:
        state["failed"] = _failure(text, rc, "the fill")
        return state
    s = settled[-1]
    ts = next((kv for k, kv in pbs if k == "PB_TIMESTEP"), {})
    rounds = [kv for k, kv in pbs if k == "PB_FILL"]
    inserted = int(float(s["atoms"]))
    state["fill"] = {
        "step0": int(float(s["step"])), "inserted": inserted,
        "requested": plan.requested_particles, "rounds": len(rounds),
        "settle_checks": sum(1 for k, _ in pbs if k == "PB_SETTLE"),
        "settled_ke_per_particle_J": float(s["ke_per_particle_J"]),
        "settle_threshold_J": float(s["threshold_J"]),
        "settled": float(s["ke_per_particle_J"]) < float(s["threshold_J"]),
        "fill_and_settle_s": int(float(s["step"])) * plan.dt_s,
        "liggghts_rayleigh_fraction": _float(ts.get("rayleigh_fraction")),
        "liggghts_hertz_fraction": _float(ts.get("hertz_fraction")),
        "particle_steps": outputs.thermo_particle_steps(
            (run.dir / "log.fill.txt").read_text(errors="replace")),
    }
    state["chunks"] = {}
    state["fill"]["max_overlap_diameters"] = outputs.max_overlap_diameters(
        outputs.read_dump_table(run.dir / "settled.dump"))
    if _overlap_failure(state["fill"]):
        state["failed"] = _overlap_failure(state["fill"])
    run.write_state(state)
    return state


def _overlap_failure(fill: dict) -> str:
    """The settled fill's overlap check (issue 7): stored elastic energy would start the
    main phase with a blast, so such a fill stops the run."""
    overlap = fill.get("max_overlap_diameters", 0.0)
    if overlap <= MAX_SETTLED_OVERLAP:
        return ""
    return (f"the settled fill has particles overlapping by {overlap:.3g} d, above "
            f"{MAX_SETTLED_OVERLAP:g} d (the largest overlap the softened modulus allows for): "
            "an overlapping insertion that did not relax")


def _float(x) -> float | None:
    try:
        return float(x)
    except (TypeError, ValueError):
        return None


def _tail(path: Path, size: int = 8192) -> str:
    try:
        with open(path, "rb") as f:
            f.seek(0, os.SEEK_END)
            n = f.tell()
            f.seek(max(0, n - size))
            return f.read().decode(errors="replace")
    except OSError:
        return ""


def _bed_measured(plan: DemPlan) -> bool:
    return inputs.bed_measured(plan)


# --------------------------------------------------------------------------- main
def _restart_points(run: _Run, state: dict) -> list[tuple[int, int]]:
    """(step, n_out) of restart files whose out-count is known, newest first."""
    known = {int(k): v for k, v in state.get("chunks", {}).items()}
    points = []
    for p in (run.dir / "restart").glob("main.*.restart"):
        try:
            step = int(p.name.split(".")[1])
        except (IndexError, ValueError):
            continue
        if step in known:
            points.append((step, known[step]))
    return sorted(points, reverse=True)


def _main_phase(run: _Run, plan: DemPlan, layout: Layout, state: dict) -> dict:
    fill = state["fill"]
    step0 = fill["step0"]
    first = inputs.main_variables(plan, layout, step0, fill["inserted"])
    step_end, nempty, stall_chunks = first["step_end"], first["nempty"], first["stall_chunks"]
    run.inputs = inputs.build_manifest(plan, layout, run.np,
                                       {"step0": step0, "inserted": fill["inserted"]})
    state["stall_chunks"] = stall_chunks
    if state.get("done"):
        return state
    while True:
        points = _restart_points(run, state)
        if points:
            start, nout0 = points[0]
            restart = f"restart/main.{start}.restart"
        else:
            start, nout0, restart = step0, 0, inputs.SETTLED_RESTART
        seg = len(state["segments"])
        state["segments"].append({"seg": seg, "start_step": start, "restart": restart})
        run.write_state(state)
        wall0 = time.monotonic()
        chunks_seen = {"n": 0}

        def monitor(screen: Path, seg=seg, start=start) -> None:
            frame = outputs.read_print_file(run.dir / f"ts.{seg}.txt")
            for k, kv in outputs.pb_lines(_tail(screen)):
                if k == "PB_CHUNK":
                    state["chunks"][str(int(float(kv["step"])))] = int(float(kv["nout"]))
            done_chunks = sum(1 for s in state["chunks"] if int(s) > start)
            if done_chunks != chunks_seen["n"]:
                chunks_seen["n"] = done_chunks
                run.write_state(state)
                _prune_restarts(run, state)
            if run.stop_after_chunks is not None and done_chunks >= run.stop_after_chunks:
                raise RunInterrupted("stopped after a restart (test hook)")
            if frame.empty:
                run.progress.show(f"discharge/vibration: starting from step {start}")
                return
            last = frame.iloc[-1]
            t = float(last["t_s"])
            state["last_t_s"] = t
            t_seg0 = (start - step0) * plan.dt_s
            elapsed = time.monotonic() - wall0
            rate = (t - t_seg0) / elapsed if elapsed > 0 else 0
            eta = (plan.target_s - t) / rate if rate > 0 else math.inf
            run.progress.show(f"t = {t:.4g}/{plan.target_s:g} s ({100 * t / plan.target_s:.0f}%), "
                              f"{int(last['n_domain']):,} particles in the domain, "
                              f"{int(last['n_out']):,} out, ETA {supervise.duration_text(eta)}")

        variables = {"restartfile": restart, "step0": step0, "step_end": step_end,
                     "nout0": nout0, "seg": seg, "nempty": nempty, "stall_chunks": stall_chunks}
        rc, text = run.liggghts("in.main", f"main{seg}", variables, monitor)
        for k, kv in outputs.pb_lines(text):
            if k == "PB_CHUNK":
                state["chunks"][str(int(float(kv["step"])))] = int(float(kv["nout"]))
        errors = outputs.error_lines(text)
        done = [kv for k, kv in outputs.pb_lines(text) if k == "PB_DONE"]
        if errors and restart.startswith("restart/main.") and "restart" in errors[0].lower():
            # an unreadable restart file (cut short by a kill): drop it, take the previous
            (run.dir / restart).unlink(missing_ok=True)
            state["chunks"].pop(str(start), None)
            run.write_state(state)
            continue
        if rc != 0 or errors or not done:
            state["failed"] = _failure(text, rc, "the main phase")
            run.write_state(state)
            return state
        state["done"] = {k: int(float(v)) if k != "t" else float(v) for k, v in done[-1].items()}
        arrested = [kv for k, kv in outputs.pb_lines(text) if k == "PB_ARRESTED"]
        if arrested:
            state["arrested"] = {"t_s": float(arrested[-1]["t"]),
                                 "passed": int(float(arrested[-1]["npass"])),
                                 "still_for_chunks": int(float(arrested[-1]["chunks"]))}
        run.write_state(state)
        return state


def _prune_restarts(run: _Run, state: dict, keep: int = 2) -> None:
    points = _restart_points(run, state)
    for step, _ in points[keep:]:
        (run.dir / "restart" / f"main.{step}.restart").unlink(missing_ok=True)


# ------------------------------------------------------------------------- finish
def _timeseries(run: _Run, plan: DemPlan, layout: Layout, state: dict) -> pd.DataFrame:
    fill = state["fill"]
    frames = []
    for s in state["segments"]:
        frames.append((s["start_step"], outputs.read_print_file(run.dir / f"ts.{s['seg']}.txt")))
    merged = outputs.merge_segments(frames)
    first = pd.DataFrame([{"step": fill["step0"], "t_s": 0.0, "atoms": fill["inserted"],
                           "n_domain": fill["inserted"], "n_out": 0, "n_passed": 0}])
    done = state.get("done")
    rows = [first, merged]
    if done and (merged.empty or done["step"] > merged["step"].iloc[-1]):
        rows.append(pd.DataFrame([{"step": done["step"], "t_s": done["t"], "atoms": done["atoms"],
                                   "n_domain": done["ndom"], "n_out": done["nout"],
                                   "n_passed": done["npass"]}]))
    frame = pd.concat([r for r in rows if not r.empty], ignore_index=True)
    frame = frame.drop_duplicates("step", keep="last").sort_values("step").reset_index(drop=True)
    m = plan.particle_mass_kg
    ts = pd.DataFrame({
        "t_s": frame["t_s"].astype(float),
        "mass_in_domain_kg": frame["n_domain"] * m,
        "mass_out_kg": frame["n_out"] * m,
        "bed_height_m": math.nan,
        "n_in_domain_count": frame["n_domain"].astype("int64"),
        "n_out_count": frame["n_out"].astype("int64"),
        "particles_in_box_count": frame["atoms"].astype("int64"),
    })
    if layout.passage_exit_m is not None:
        # particles that have left the orifice / slot / duct (below its lower end, or out)
        ts["n_passed_orifice_count"] = frame["n_passed"].astype("int64")
    if _bed_measured(plan):
        snaps = {}
        for s in state["segments"]:
            seg_snaps = outputs.read_dump_snapshots(run.dir / "dumps" / f"bed.{s['seg']}.txt")
            snaps.update({k: v for k, v in seg_snaps.items() if k >= s["start_step"]})
        if done:
            seg = state["segments"][-1]["seg"]
            snaps.update(outputs.read_dump_snapshots(run.dir / "dumps" / f"done.{seg}.txt"))
        settled = outputs.read_dump_table(run.dir / "settled.dump")
        snaps[fill["step0"]] = settled["y"].to_numpy()
        slice_m = outputs.bed_slice_m(plan.scene.levels[plan.level_name].continuum.cell_size_m, plan.diameter_m)
        ts["bed_height_m"] = outputs.bed_height_series(
            snaps, list(frame["step"]), plan.particle_volume_m3, slice_m, layout.bed_area_m2,
            layout.domain_top_m)
    return ts


def _finish(run: _Run, plan: DemPlan, layout: Layout, state: dict) -> RunRecord:
    fill = state["fill"]
    ts = _timeseries(run, plan, layout, state)
    write_timeseries(run.dir, ts)
    inserted = fill["inserted"]
    balance = (ts["n_in_domain_count"] + ts["n_out_count"] - inserted).abs()
    last = ts.iloc[-1]
    done = state["done"]
    simulated = (done["step"] - fill["step0"]) * plan.dt_s
    emptied = layout.has_outlet and done["ndom"] <= math.floor(inputs.empty_fraction(plan) * inserted)
    reached = done["step"] >= fill["step0"] + round(plan.target_s / plan.dt_s)
    status, message = "complete", ""
    warnings = list(plan.warnings)
    if balance.max() != 0:
        status = "failed"
        bad = ts[balance != 0].iloc[0]
        message = (f"particle balance broken: at t = {bad['t_s']:.4g} s, {int(bad['n_in_domain_count'])}"
                   f" in the domain + {int(bad['n_out_count'])} out != {inserted} inserted "
                   "(particles lost through a wall or counted twice)")
    arrested = state.get("arrested")
    if status == "complete" and arrested:
        # a static arch is a final state: the run is complete, and says so
        still = arrested["still_for_chunks"] * plan.restart_steps * plan.dt_s
        message = (f"flow arrested at t = {simulated:.4g} s: no particle left the orifice for "
                   f"{still:.3g} s ({arrested['passed']:,} of {inserted:,} had); an arch holds "
                   "the rest")
        warnings.append(message)
    elif status == "complete" and not (reached or emptied):
        status, message = "failed", (f"the main phase stopped at t = {simulated:.4g} s before "
                                     f"{plan.target_s:g} s without emptying")
    settled_top = float(outputs.read_dump_table(run.dir / "settled.dump")["y"].max()) + plan.radius_m
    if status == "complete" and settled_top > layout.domain_top_m + 1e-9:
        status, message = "failed", (
            f"the settled fill reaches y = {settled_top:.4g} m, above the DEM domain's top "
            f"{layout.domain_top_m:.4g} m (the container or its cut): particles sat above the walls")
    if inserted < fill["requested"]:
        warnings.append(f"inserted {inserted:,} of {fill['requested']:,} requested particles "
                        f"after {fill['rounds']} insertion rounds (read back from LIGGGHTS)")
    if not fill["settled"]:
        warnings.append("the fill did not settle below the kinetic-energy threshold within "
                        f"{plan.options.max_settle_s:g} s")
    if emptied and not reached:
        message = message or f"emptied at t = {simulated:.4g} s (under {inputs.empty_fraction(plan):g} of the fill left)"

    particle_steps = fill["particle_steps"]
    for s in state["segments"]:
        log = run.dir / f"log.main{s['seg']}.txt"
        if log.exists():
            particle_steps += outputs.thermo_particle_steps(log.read_text(errors="replace"))
    rec = run.record(plan, status, message)
    rec.warnings = warnings
    rec.particles = inserted
    rec.steps = int(done["step"])
    rec.simulated_s = simulated
    rec.mass_balance_error = mass_balance_error(float(last["mass_in_domain_kg"]),
                                                float(last["mass_out_kg"]),
                                                inserted * plan.particle_mass_kg)
    rate = particle_steps / rec.cpu_s if rec.cpu_s > 0 else 0.0
    extra = _extra(plan, layout, run, state)
    extra.update({
        "particles": {"real": plan.real_particles, "requested": plan.requested_particles,
                      "inserted": inserted, "simulated": inserted,
                      "read_back": "atom count after the fill (LIGGGHTS 'atoms'), never the request"},
        "particle_balance": {"inserted": inserted, "in_domain_end": int(last["n_in_domain_count"]),
                             "out_end": int(last["n_out_count"]),
                             "max_abs_error_particles": int(balance.max()),
                             "rule": "n_in_domain (particle centres above the outlet plane y = 0, "
                                     "or all for a closed box) + n_out (fix massflow/mesh on the "
                                     "outlet plane, count once) = inserted, every row"},
        "scene_mass_factor": plan.real_particles * plan.diameter_scale ** 3 / inserted,
        "scene_mass_factor_rule": "scene mass / simulated mass: the DEM's masses are those of "
                                  "the reduced system (fill fraction, slab depth, box width)",
        "fill_and_settle_s": fill["fill_and_settle_s"],
        "time_origin": "t_s = 0 when the orifice opens / the vibration and manipulation start "
                       "(after fill and settling)",
        "emptied": bool(emptied),
        "arrested": arrested,
        "particle_steps": particle_steps,
        "particle_steps_per_cpu_s": rate,
        "full_size_projection": full_size_projection(plan, rate),
        "segments": state["segments"],
    })
    final = run.dir / "dumps" / f"done.{state['segments'][-1]['seg']}.txt"
    if any("jacket" in n for n in layout.notes):
        try:
            if done["atoms"] == 0:
                inside = np.zeros(0, dtype=bool)
            else:
                tab = outputs.read_dump_table(final)
                inside = stl_in_jacket(layout.geometry, tab["x"].to_numpy(), tab["y"].to_numpy(),
                                       tab["z"].to_numpy())
            extra["jacket"] = {"particles_at_end": int(inside.sum()),
                               "rule": "particles between the hopper floor and the outlet "
                                       "ceiling outside the duct at the end of the run: powder "
                                       "that escaped through the vibrating duct's joints"}
            if inside.sum() > 0.05 * inserted:
                warnings.append(f"{int(inside.sum())} particles ({inside.sum() / inserted:.1%}) "
                                "escaped through the vibrating duct's joints into the jacket")
        except (OSError, ValueError, IndexError) as err:
            warnings.append(f"jacket not counted: {err}")
    if _bed_measured(plan) or layout.has_outlet:
        try:
            core = outputs.settled_core_fraction(outputs.read_dump_table(run.dir / "settled.dump"),
                                                 layout.geometry, plan.diameter_m,
                                                 plan.slab_depth_m, plan.box_width_m)
            core["bulk_density_kg_m3"] = core["solids_fraction"] * plan.density_kg_m3
            extra["settled_fill"] = core
        except (OSError, ValueError, KeyError) as err:
            warnings.append(f"settled fill not measured: {err}")
    rec.extra = extra
    rec.write(run.dir)
    run.progress.done(f"{status}: {inserted:,} particles, t = {simulated:.4g} s, "
                      f"CPU {rec.cpu_s:.1f} s, {run.dir}"
                      + (f" ({message})" if message else ""))
    if status == "complete":
        for p in (run.dir / "restart").glob("main.*.restart"):
            p.unlink()
    return rec


def _finish_failed(run: _Run, plan: DemPlan, layout: Layout, message: str, state: dict) -> RunRecord:
    rec = run.record(plan, "failed", message)
    rec.extra = _extra(plan, layout, run, state)
    rec.write(run.dir)
    run.progress.done(f"failed: {message}")
    return rec
