"""Running the draining box (repose.py) in LIGGGHTS: reused when done (results/, else
the archive), with progress; an interrupted run is recorded so and rerun from the start."""
from __future__ import annotations

import math
import re
import time
from pathlib import Path

from ..dem.runner import liggghts_command
from ..runs import RunRecord, archive, run_dir, supervise, write_timeseries
from . import deck, repose
from .powder import PowderFile, ReposeTest
from .run import TestInterrupted

_THERMO = re.compile(r"^\s*(\d+)\s+(\d+)\s+\S+\s+\S+\s*$", re.M)


def _tick(powder: PowderFile, test: ReposeTest, screen: Path, progress) -> int | None:
    """The run's phase and simulated time after the opening, from its screen output."""
    text = screen.read_text(errors="replace") if screen.exists() else ""
    steps = _THERMO.findall(text)
    if not steps:
        progress.show("filling")
        return None
    step = int(steps[-1][0])
    settled = re.search(r"PB_SETTLED step=(\d+)", text)
    if settled is None:
        progress.show(f"filling and settling, step {step}")
    else:
        t = (step - int(settled[1])) * deck.time_step_s(powder)
        progress.show(f"draining: t = {t:.3g} / {test.simulated_time_s:g} s after the side opened")
    return step


def write_series(powder: PowderFile, out: Path) -> None:
    """timeseries.csv of the drain from the screen output: the mass in the box (its
    particles, the frozen base included, of one size) and their kinetic energy against the
    time since the side opened."""
    import pandas as pd
    text = (out / "screen.repose.txt").read_text(errors="replace")
    settled = re.search(r"PB_SETTLED step=(\d+)", text)
    after = text[settled.end():] if settled else ""
    rows = [line.split() for line in after.splitlines() if _THERMO.match(line)]
    step0, dt = int(settled[1]) if settled else 0, deck.time_step_s(powder)
    d = powder.material.mean_diameter_m
    particle_kg = powder.material.solid_density_kg_m3 * math.pi / 6 * d ** 3
    frame = pd.DataFrame({"t_s": [(int(r[0]) - step0) * dt for r in rows],
                          "mass_in_domain_kg": [int(r[1]) * particle_kg for r in rows],
                          "kinetic_energy_J": [float(r[2]) for r in rows]})
    write_timeseries(out, frame.drop_duplicates("t_s", keep="last"))


def _record(powder: PowderFile, test: ReposeTest, status: str, message: str = "") -> RunRecord:
    return RunRecord(scene=f"calibration/{powder.name}", scene_hash=repose.test_hash(powder, test),
                     engine="dem", engine_version="LIGGGHTS-PUBLIC 3.8.0", level=repose.LEVEL,
                     code_hash=repose.code_hash(), status=status, message=message,
                     particles=repose.particle_count(powder, test), time_step_s=deck.time_step_s(powder),
                     target_simulated_s=test.simulated_time_s)


def run_repose(powder: PowderFile, test: ReposeTest, force: bool = False, show: bool = True) -> RunRecord:
    """Run (or reuse from results/ or the archive) the draining box; its record."""
    out = run_dir(f"calibration/{powder.name}", "dem", repose.LEVEL)
    out.mkdir(parents=True, exist_ok=True)

    def same(rec: RunRecord) -> bool:
        return rec.scene_hash == repose.test_hash(powder, test) and rec.code_hash == repose.code_hash()
    progress = supervise.Progress(f"calibration {powder.name} repose", enabled=show)
    with supervise.run_lock(out):
        if not force and (out / "run.json").exists():
            prev = RunRecord.read(out)
            if prev.complete and same(prev):
                progress.done(f"up to date: {out / 'run.json'}")
                return prev
        archived = None if force else archive.reuse(out, same)
        if archived is not None:
            progress.done(f"up to date: {out / 'run.json'}, copied from the archive")
            return archived
        (out / "heap.dump").unlink(missing_ok=True)
        rec = _record(powder, test, "running")
        rec.write(out)
        (out / "in.repose").write_text(repose.repose_deck(powder, test))
        wall0 = time.monotonic()
        screen = out / "screen.repose.txt"
        try:
            o = supervise.run(liggghts_command(1) + ["-in", "in.repose", "-log", "log.repose.txt"], out,
                              screen, on_tick=lambda: _tick(powder, test, screen, progress))
        except KeyboardInterrupt:
            rec = _record(powder, test, "interrupted", "interrupted; the same command reruns it from the start")
            rec.wall_s = time.monotonic() - wall0
            rec.write(out)
            raise TestInterrupted(rec.message) from None
        text = screen.read_text(errors="replace")
        done = re.search(r"PB_DONE step=\d+ atoms=(\d+) heap=(\d+) ke_per_particle_J=(\S+)", text)
        rec.cpu_s, rec.wall_s = o.cpu_s, time.monotonic() - wall0
        if o.returncode != 0 or not done or not (out / "heap.dump").exists():
            rec.status = "failed"
            rec.message = f"exit {o.returncode}: " + (
                [x for x in text.splitlines() if x.startswith("ERROR")] or [text[-800:]])[-1]
            rec.write(out)
            return rec
        write_series(powder, out)
        found = repose.surface_angle(repose.read_heap(out / "heap.dump"), repose.box_m(powder, test)[0],
                              powder.material.mean_diameter_m)
        found["at_rest"] = float(done[3]) < repose.ke_limit_J(powder)
        found["ke_per_particle_J"] = float(done[3])
        found["heap_particles"] = int(done[2])
        rec.status = "complete"
        rec.simulated_s = test.simulated_time_s
        rec.particles = int(done[1])
        rec.extra = {"test": {"base": "repose", **test.model_dump()}, "measures": found,
                     "rules": repose.__doc__.split("\n\n")[1].replace("\n", " ")}
        rec.write(out)
        progress.done(f"angle of repose {found['angle_deg']:.1f} +- {found['angle_se_deg']:.1f} deg"
                      + ("" if found["at_rest"] else " (the heap is still moving)"))
        return rec
