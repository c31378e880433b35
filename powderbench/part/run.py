"""`powderbench part PART.stl --program P.toml`: the part's cavity meshed (check.py), filled
at the as-printed packing and drained by the continuum under the program, into
results/part-<name>/continuum/<level>/<program>/ with run.json (provenance, cost, mesh
quality), timeseries.csv (the mass left, Eq 24 over the cavity) and the trapped-powder
map of the last fields (trapped.py). A run whose inputs and code are unchanged is reused,
from results/ or from the benchmark archive (benchmarks/part-<name>/..., `powderbench
archive`: run.json and timeseries.csv, no fields, so no map); an interrupted one resumes
from its newest write."""
from __future__ import annotations

import hashlib
import json
import math
import re
import shutil
import time
from dataclasses import dataclass
from pathlib import Path

import pandas as pd
from foamlib import FoamFile

from ..continuum import outputs
from ..continuum.foam import fatal_message, solver_version
from ..continuum.runner import code_hash, run_solver
from ..paths import RESULTS
from ..runs import archive, supervise
from ..runs.record import RunRecord, children_cpu_s, read_timeseries, write_timeseries
from ..scenes.loading import scene_hash
from .case import centroid_m, part_spec, write_part_case
from .check import check_and_mesh
from .powders import powder_scene
from .program import Program, check_walls
from .trapped import TRAPPED_ALPHA, trapped_map

#: Eq 40's threshold: the part counts as empty at 1% of its fill
EMPTY_FRACTION = 0.01
#: the start-up of every part run, and its time-step cap (_solve says why)
STARTUP_S = 0.01
STARTUP_MAX_DT_S = 2e-5


@dataclass
class PartRun:
    record: RunRecord
    directory: Path
    series: pd.DataFrame      # t_s, mass_in_domain_kg, mass_out_kg, mass_left_fraction_1
    stale: str = ""           # why a run shown is not of these inputs and code ('' when it is)

    @property
    def origin(self) -> str:
        """'archive' for a run read from benchmarks/ or copied out of it, 'run' for one made here."""
        return archive.origin_of(self.record, self.directory)

    @property
    def fraction_left(self) -> float:
        return float(self.series.mass_left_fraction_1.iloc[-1]) if len(self.series) else float("nan")

    @property
    def time_to_empty_s(self) -> float | None:
        """First time 1% of the fill is left, None where the program ends first."""
        hit = self.series[self.series.mass_left_fraction_1 <= EMPTY_FRACTION]
        return float(hit.t_s.iloc[0]) if len(hit) else None


def program_slug(program: Program) -> str:
    """A directory name from the program's name and a hash of its steps (two programs of
    one name but other steps never share a run)."""
    stem = re.sub(r"[^a-z0-9]+", "_", program.name.lower()).strip("_")[:40] or "program"
    digest = hashlib.sha256(program.model_dump_json().encode()).hexdigest()[:8]
    return f"{stem}-{digest}"


def run_dir(part: str, level: str, program: Program, root: Path = RESULTS) -> Path:
    return root / f"part-{part}" / "continuum" / level / program_slug(program)


#: the part modules that write a run's case: their text is part of the run's inputs
CASE_WRITERS = ("case.py", "run.py", "powders.py")


def inputs_hash(mesh: dict, spec) -> str:
    """What a run is made from: the mesh, the part's scene (powder, packing, the program's
    vibrations), the models chosen, the program, and the code that writes the case."""
    writers = "".join(hashlib.sha256((Path(__file__).parent / f).read_bytes()).hexdigest()
                      for f in CASE_WRITERS)
    payload = json.dumps({"mesh": mesh["mesh"], "volume_m3": mesh["volume_m3"],
                          "outlet": mesh["outlet"], "scene": scene_hash(spec.scene),
                          "models": spec.selection.to_dict(), "writers": writers,
                          "program": spec.program.model_dump()}, sort_keys=True, default=str)
    return hashlib.sha256(payload.encode()).hexdigest()[:16]


def _prepared(stl: Path, units: str, outlet: str, powder: str, program: Program, level: str,
              root: Path):
    """The part meshed (refusals first) and the run's spec, folder and inputs hash."""
    scene = powder_scene(powder)                 # refused by name before any compute
    mesh = check_and_mesh(stl, units, outlet, level, root)
    patches = list(mesh["mesh"]["patches"])
    check_walls(program, patches, mesh["outlet"])
    name = Path(mesh["directory"]).parent.parent.name.removeprefix("part-")
    spec = part_spec(name, scene, program, patches, mesh["outlet"], mesh["cell_size_m"],
                     mesh["mesh"]["volume_m3"])
    return spec, mesh, run_dir(name, level, program, root), inputs_hash(mesh, spec)


def _current(rec: RunRecord | None, key: str) -> bool:
    return bool(rec and rec.complete and rec.scene_hash == key and rec.code_hash == code_hash())


def run_part(stl: Path, units: str, outlet: str, powder: str, program: Program, level: str,
             root: Path = RESULTS, force: bool = False) -> PartRun:
    """Mesh (refusals first), write, run or reuse, and measure one program on the part."""
    spec, mesh, out, key = _prepared(stl, units, outlet, powder, program, level, root)
    out.mkdir(parents=True, exist_ok=True)
    with supervise.run_lock(out):
        previous = _previous(out)
        if not force and _current(previous, key):
            return PartRun(previous, out, read_timeseries(out))
        archived = None if force else archive.reuse(out, lambda rec: _current(rec, key))
        if archived is not None:
            return PartRun(archived, out, read_timeseries(out))
        return _run(out, spec, mesh, key, Path(mesh["directory"]), previous)


def stored_run(stl: Path, units: str, outlet: str, powder: str, program: Program, level: str,
               root: Path = RESULTS) -> PartRun | None:
    """The program's run as it is stored, running none: a current one of results/, else of
    the archive; else whatever exists (running, failed, or of other inputs or code, with
    `stale` saying so); None where the program never ran."""
    spec, mesh, out, key = _prepared(stl, units, outlet, powder, program, level, root)
    base = archive.for_results(root)
    places = [out] + ([base / out.relative_to(root)] if base is not None else [])
    found = [(d, _previous(d)) for d in places]
    for d, rec in found:
        if _current(rec, key):
            return PartRun(rec, d, read_timeseries(d))
    for d, rec in found:
        if rec is not None:
            why = ("" if not rec.complete else
                   "made by other continuum code" if rec.code_hash != code_hash() else
                   "made from other inputs (mesh, powder, program or case writers)")
            series = read_timeseries(d) if (d / "timeseries.csv").exists() else pd.DataFrame(
                {"t_s": [0.0], "mass_left_fraction_1": [1.0]})
            return PartRun(rec, d, series, why)
    return None


def _previous(out: Path) -> RunRecord | None:
    try:
        return RunRecord.read(out)
    except (FileNotFoundError, ValueError, TypeError):
        return None


def _run(out: Path, spec, mesh: dict, key: str, mesh_case: Path,
         previous: RunRecord | None) -> PartRun:
    case = out / "case"
    resumable = (previous is not None and previous.scene_hash == key
                 and previous.code_hash == code_hash() and not previous.complete)
    if not resumable and case.exists():
        shutil.rmtree(case)
    case.mkdir(parents=True, exist_ok=True)
    write_part_case(case, spec, mesh_case, centroid_m(mesh["bounds_m"]))
    record = previous if resumable else RunRecord(
        scene=f"part-{spec.name}", scene_hash=key, engine="continuum",
        engine_version=solver_version(), level=mesh["level"],
        code_hash=code_hash(), variant=out.name, cells=mesh["mesh"]["cells"],
        target_simulated_s=spec.end_time_s, models=spec.selection.to_dict()["choices"],
        extra={"mesh": mesh["mesh"], "program": spec.program.model_dump(),
               "powder": spec.scene.powder.name,
               "as_printed_solids_fraction": spec.scene.fill.solids_fraction,
               "initial_mass_kg": spec.initial_mass_kg})
    record.status = "running"
    record.write(out)
    restart = outputs.latest_time(case)
    if restart > 0:
        outputs.discard_from(case, restart)
    cpu0, wall0 = children_cpu_s(), time.monotonic()
    status, message, steps = "failed", "", 0
    try:
        with supervise.sigterm_interrupts():
            code, log, steps, peak = _solve(case, spec, f"part-{spec.name}/{out.name}")
        record.peak_memory_MiB = max(record.peak_memory_MiB, peak)
        drained = "drained condition satisfied" in log
        if code == 0:
            status = "complete"
            message = "drained to 1% of the fill" if drained else "the program ran to its end"
        else:
            message = fatal_message(log)
    except KeyboardInterrupt:
        status, message = "interrupted", "stopped before the program's end; resumes from its newest write"
    series = _series(case, spec)
    record.status, record.message = status, message
    record.steps += steps
    record.cpu_s += children_cpu_s() - cpu0
    record.wall_s += time.monotonic() - wall0
    record.simulated_s = float(series.t_s.iloc[-1]) if len(series) else 0.0
    if len(series):
        last = series.iloc[-1]
        record.mass_balance_error = abs(last.mass_in_domain_kg + last.mass_out_kg
                                        - spec.initial_mass_kg) / spec.initial_mass_kg
        write_timeseries(out, series)
    if status == "complete":
        trapped = trapped_map(case, out, spec.scene.powder.solid_density_kg_m3)
        record.extra["trapped"] = trapped
    record.write(out)
    if status == "interrupted":
        raise KeyboardInterrupt
    return PartRun(record, out, series)


def _solve(case: Path, spec, label: str) -> tuple[int, str, int, float]:
    """The solver over the program, its first STARTUP_S under a time step of at most
    STARTUP_MAX_DT_S (a separate solver run ending with a write, then the rest resumed
    from it): started from rest at the as-printed packing with its walls vibrated, the
    U-bend blew up at t = 3.2e-4 s once the step grew past about 5e-5 s, and ran on at
    the Courant-limited 7.5e-5 s after 0.01 s at 2e-5 s."""
    steps = 0
    peak = 0.0
    if outputs.latest_time(case) < STARTUP_S - 1e-12 and spec.end_time_s > STARTUP_S:
        with FoamFile(case / "system" / "controlDict") as control:
            normal = {k: control[k] for k in ("endTime", "maxDeltaT", "writeInterval")}
            control["endTime"] = STARTUP_S
            control["maxDeltaT"] = min(normal["maxDeltaT"], STARTUP_MAX_DT_S)
            control["writeInterval"] = STARTUP_S
        try:
            code, log, steps, peak = run_solver(case, spec, 1, label)
        finally:
            with FoamFile(case / "system" / "controlDict") as control:
                for k, v in normal.items():
                    control[k] = v
        if code != 0 or "drained condition satisfied" in log:
            return code, log, steps, peak
    _land_writes_on_the_end(case, spec.end_time_s)
    code, log, more, peak2 = run_solver(case, spec, 1, label)
    return code, log, steps + more, max(peak, peak2)


def _land_writes_on_the_end(case: Path, end_s: float) -> None:
    """OpenFOAM counts adjustableRunTime writes from the time a run starts at, so after the
    start-up (or a resume) the case's interval would pass the program's end unwritten and
    the trapped map would show an earlier time: the interval is shrunk to divide what is
    left into whole intervals, the last at the end."""
    left = end_s - outputs.latest_time(case)
    with FoamFile(case / "system" / "controlDict") as control:
        base = float(control["writeInterval"])
        if left > 0:
            control["writeInterval"] = left / max(1, math.ceil(left / base - 1e-9))


def _series(case: Path, spec) -> pd.DataFrame:
    """Mass left in the cavity (Eq 24) and through the outlet, every step."""
    balance = outputs.mass_balance(case, spec.scene.powder.solid_density_kg_m3, 1.0,
                                   spec.open_patches, spec.initial_mass_kg)
    frame = balance.frame[["t_s", "mass_in_domain_kg", "mass_out_kg"]].copy()
    frame["mass_left_fraction_1"] = frame.mass_in_domain_kg / spec.initial_mass_kg
    return outputs.downsample(frame)


__all__ = ["PartRun", "run_part", "stored_run", "run_dir", "program_slug", "EMPTY_FRACTION", "TRAPPED_ALPHA"]
