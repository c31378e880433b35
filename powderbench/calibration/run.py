"""Running one calibration test in LIGGGHTS: resumable, with progress, reused when done.

A test lives in results/calibration/<powder>/dem/<test>/ (an archived twin under
benchmarks/ is reused like any run). The fill writes restart/settled.restart; the tilted
phase writes a restart every RESTART_S, and the same command resumes from the newest.
The measures (measure.py) go into run.json, so an archived test needs no dumps.
"""
from __future__ import annotations

import json
import math
import re
import shutil
import time
from pathlib import Path

import pandas as pd

from ..dem.runner import liggghts_command
from ..paths import REPO
from ..runs import RunRecord, archive, provenance, run_dir, supervise, write_timeseries
from . import deck, measure
from .powder import PowderFile, content_hash

#: the code a calibration result depends on: the decks, the measures and the DEM's physics
#: rules (this module starts, resumes and records runs, and makes no result)
CODE_FILES = ("powderbench/calibration/deck.py", "powderbench/calibration/measure.py",
              "powderbench/dem/physics.py")

class TestInterrupted(KeyboardInterrupt):
    pass


def code_hash() -> str:
    return provenance.source_hash([REPO / f for f in CODE_FILES])


def stale(rec: RunRecord) -> str:
    """'' when a calibration test was made by the calibration code checked out now."""
    return "" if rec.code_hash == code_hash() else \
        f"calibration code changed since the run (code hash {rec.code_hash}; now {code_hash()})"


def test_dir(powder: PowderFile, test: deck.Test) -> Path:
    return run_dir(f"calibration/{powder.name}", "dem", test.name)


def test_hash(powder: PowderFile, test: deck.Test) -> str:
    # the layer's box and the measuring window make a DEM result; the angle lists and the
    # continuum's check time do not
    layer = ("length_diameters", "width_diameters", "layer_diameters", "simulated_time_s",
             "steady_window_s")
    return content_hash(powder.material, powder.dem,
                        {k: v for k, v in powder.chute.model_dump().items() if k in layer},
                        {"base": test.base, "angle_deg": test.angle_deg,
                         "simulated_time_s": test.simulated_time_s})


def _same(rec: RunRecord, powder: PowderFile, test: deck.Test) -> bool:
    return rec.scene_hash == test_hash(powder, test) and rec.code_hash == code_hash()


def _thermo_rows(directory: Path) -> pd.DataFrame:
    # the screen files, line-buffered (LIGGGHTS's log files are block-buffered)
    return measure.thermo_rows(sorted(directory.glob("screen.main.*.txt")))


def _newest_restart(directory: Path) -> tuple[str, int] | None:
    found = []
    for p in (directory / "restart").glob("main.*.restart"):
        try:
            found.append((int(p.name.split(".")[1]), p))
        except (IndexError, ValueError):
            continue
    if not found:
        return None
    step, path = max(found)
    return f"restart/{path.name}", step


def _record(powder: PowderFile, test: deck.Test, status: str, message: str = "") -> RunRecord:
    return RunRecord(scene=f"calibration/{powder.name}", scene_hash=test_hash(powder, test),
                     engine="dem", engine_version="LIGGGHTS-PUBLIC 3.8.0", level=test.name,
                     code_hash=code_hash(), status=status, message=message,
                     particles=deck.particle_count(powder), time_step_s=deck.time_step_s(powder),
                     target_simulated_s=test.simulated_time_s)


def run_test(powder: PowderFile, test: deck.Test, force: bool = False, show: bool = True,
             interrupt_after_s: float | None = None) -> RunRecord:
    """Run (or reuse, or resume) one test; the record, complete or failed.
    `interrupt_after_s`: stop as Ctrl-C would once the tilted phase has passed that
    simulated time (the resume test)."""
    out = test_dir(powder, test)
    out.mkdir(parents=True, exist_ok=True)
    progress = supervise.Progress(f"calibration {powder.name} {test.name}", enabled=show)
    with supervise.run_lock(out):
        previous = None
        if (out / "run.json").exists():
            try:
                previous = RunRecord.read(out)
            except (ValueError, TypeError):
                previous = None
        same = previous is not None and _same(previous, powder, test)
        if same and previous.complete and not force:
            progress.done(f"up to date: {out / 'run.json'}")
            return previous
        archived = None if force else archive.reuse(out, lambda r: _same(r, powder, test))
        if archived is not None:
            progress.done(f"up to date: {out / 'run.json'}, copied from the archive")
            return archived
        if force or not same:
            for child in ("restart", "dumps"):
                shutil.rmtree(out / child, ignore_errors=True)
            for f in list(out.glob("log.*.txt")) + list(out.glob("in.*")) + [out / "state.json"]:
                f.unlink(missing_ok=True)
        prior = (previous.cpu_s, previous.wall_s) if same and previous is not None else (0.0, 0.0)
        return _run(powder, test, out, progress, prior, interrupt_after_s)


def _run(powder, test, out: Path, progress, prior, interrupt_after_s=None) -> RunRecord:
    dt = deck.time_step_s(powder)
    (out / "restart").mkdir(exist_ok=True)
    (out / "dumps").mkdir(exist_ok=True)
    state_path = out / "state.json"
    state = json.loads(state_path.read_text()) if state_path.exists() else {}
    cpu, wall0 = prior[0], time.monotonic() - prior[1]
    rec = _record(powder, test, "running")
    rec.write(out)
    cmd = liggghts_command(1)
    try:
        if "step0" not in state:
            (out / "in.fill").write_text(deck.fill_deck(powder, test))
            o = supervise.run(cmd + ["-in", "in.fill", "-log", "log.fill.txt"], out, out / "screen.fill.txt",
                              on_tick=lambda: progress.show("filling and settling"))
            cpu += o.cpu_s
            text = _text(out / "screen.fill.txt")
            m = re.search(r"PB_SETTLED step=(\d+) atoms=(\d+) base=(\d+)", text)
            if o.returncode != 0 or not m:
                return _failed(powder, test, out, cpu, wall0, f"fill failed (exit {o.returncode}): "
                               + _last_error(text))
            state = {"step0": int(m[1]), "atoms": int(m[2]), "base": int(m[3])}
            state_path.write_text(json.dumps(state))
        end = state["step0"] + deck.steps(test.simulated_time_s, dt)
        newest = _newest_restart(out)
        restart, at = newest if newest else ("restart/settled.restart", state["step0"])
        if at < end:
            k = len(list(out.glob("log.main.*.txt")))
            (out / f"in.main.{k}").write_text(deck.main_deck(powder, test, restart, end))
            log = out / f"log.main.{k}.txt"

            def tick():
                rows = _thermo_rows(out) if log.exists() else None
                if rows is None or rows.empty:
                    progress.show("tilting")
                    return None
                t = (rows.step.iloc[-1] - state["step0"]) * dt
                if interrupt_after_s is not None and t >= interrupt_after_s and \
                        _newest_restart(out) is not None:
                    raise KeyboardInterrupt
                progress.show(f"t = {t:.3g} / {test.simulated_time_s:g} s, mean speed "
                              f"{rows.u.iloc[-1]:.3g} m/s, ETA "
                              f"{supervise.eta_text(t - (at - state['step0']) * dt, test.simulated_time_s - (at - state['step0']) * dt, time.monotonic() - started)}")
                return int(rows.step.iloc[-1])
            started = time.monotonic()
            # a test that is to be interrupted is watched closely, so it is caught in time
            o = supervise.run(cmd + ["-in", f"in.main.{k}", "-log", log.name], out, out / f"screen.main.{k}.txt",
                              on_tick=tick, tick_s=2.0 if interrupt_after_s is None else 0.2)
            cpu += o.cpu_s
            screen = _text(out / f"screen.main.{k}.txt")
            if o.returncode != 0 or "PB_DONE" not in screen:
                return _failed(powder, test, out, cpu, wall0, f"tilted phase failed (exit {o.returncode}"
                               + (", stalled" if o.stalled else "") + "): " + _last_error(screen))
    except KeyboardInterrupt:
        rows = _thermo_rows(out)
        t = (rows.step.iloc[-1] - state.get("step0", 0)) * dt if not rows.empty else 0.0
        rec = _record(powder, test, "interrupted",
                      f"interrupted at simulated t = {t:.4g} s of {test.simulated_time_s:g} s; the "
                      "same command resumes from the newest restart file")
        rec.cpu_s, rec.wall_s = cpu, time.monotonic() - wall0
        rec.write(out)
        progress.done(rec.message)
        raise TestInterrupted(rec.message) from None
    return _finish(powder, test, out, state, cpu, time.monotonic() - wall0, progress)


def _text(path: Path) -> str:
    return path.read_text(errors="replace") if path.exists() else ""


def _last_error(text: str) -> str:
    """LIGGGHTS's ERROR line where there is one, else the output's tail."""
    errors = [line for line in text.splitlines() if line.startswith("ERROR")]
    return errors[-1] if errors else text[-1500:]


def _failed(powder, test, out, cpu, wall0, message) -> RunRecord:
    rec = _record(powder, test, "failed", message)
    rec.cpu_s, rec.wall_s = cpu, time.monotonic() - wall0
    rec.write(out)
    return rec


def _finish(powder: PowderFile, test: deck.Test, out: Path, state: dict, cpu: float,
            wall: float, progress) -> RunRecord:
    dt = deck.time_step_s(powder)
    d = powder.material.mean_diameter_m
    rows = _thermo_rows(out)
    t = (rows.step.to_numpy() - state["step0"]) * dt
    series = pd.DataFrame({"t_s": t, "mean_velocity_m_s": rows.u.to_numpy(),
                           "kinetic_energy_J": rows.ke.to_numpy()})
    write_timeseries(out, series)
    lx, ly, _ = deck.box_m(powder)
    window_s = deck.window_s(powder, test)
    window_from = state["step0"] + deck.steps(test.simulated_time_s - window_s, dt)
    frames = [measure.read_frame(p) for p in sorted((out / "dumps").glob("flow.*.dump"))
              if int(p.name.split(".")[1]) >= window_from]
    found, prof = measure.test_measures(t, rows.u.to_numpy(), frames, window_s, lx * ly, d,
                                        powder.material.solid_density_kg_m3, test.angle_deg,
                                        deck.base_top_m(powder, test))
    rec = _record(powder, test, "complete")
    rec.steps = int(rows.step.iloc[-1] - state["step0"]) if not rows.empty else 0
    rec.simulated_s = float(t[-1]) if len(t) else 0.0
    rec.cpu_s, rec.wall_s = cpu, wall
    rec.particles = state["atoms"]
    rec.extra = {
        "test": {"base": test.base, "angle_deg": test.angle_deg, "mu": math.tan(math.radians(test.angle_deg))},
        "dem": {**powder.dem.model_dump(), "diameter_m": d, "time_step_s": dt,
                "base_particles": state["base"], "box_m": [lx, ly, deck.box_m(powder)[2]]},
        "measures": found,
        "profile": prof,
        "rules": {"status": measure.__doc__.split("\n\n")[1].strip()},
    }
    rec.write(out)
    progress.done(f"{found['status']}: mean speed {found['mean_velocity_m_s']:.3g} m/s, "
                  f"I = {found.get('inertial_number', math.nan):.3g} +- "
                  f"{found.get('inertial_number_sd', math.nan):.2g}")
    return rec
