"""Every scene becomes a real OpenFOAM run at the smoke level (issue 4).

Smoke checks that the pipeline works and the numbers are in a sane band, not accuracy:
each band below says where it comes from.
"""
import json
import re
import shutil
import signal
import subprocess
import sys
import time

import pandas as pd
from foamlib import FoamFieldFile
import pytest

from powderbench.paths import REPO
from powderbench.runs import TIMESERIES_COLUMNS, run_dir
from powderbench.scenes import load_scene

pytestmark = [pytest.mark.solver, pytest.mark.slow]

PB = [sys.executable, "-m", "powderbench.cli"]
SCENES = ["hall_in625", "hall_alsi10mg", "conical_hopper", "slot_hopper", "vibrated_bed", "wavy_duct"]


def run_cli(*args, timeout=900):
    return subprocess.run([*PB, *args], cwd=REPO, capture_output=True, text=True, timeout=timeout)


#: the scenes in two shares of about equal CPU (smoke, one core: the vibrated bed's 8
#: variants about 65 s, the wavy duct 21 s, the conical hopper 17 s, the others 7-12 s)
SHARES = (["vibrated_bed"], ["wavy_duct", "conical_hopper", "slot_hopper", "hall_in625", "hall_alsi10mg"])


@pytest.fixture(scope="module")
def smoke_runs():
    """All scenes at smoke, once for the module (results are reused when unchanged): two
    `powderbench run` commands at once, one per share, on the suite's two cores."""
    assert sorted(s for share in SHARES for s in share) == sorted(SCENES)
    procs = [subprocess.Popen([*PB, "run", *share, "--engine", "continuum", "--level", "smoke"],
                              cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for share in SHARES]
    outs = [p.communicate(timeout=900) for p in procs]
    for p, (out, err) in zip(procs, outs):
        assert p.returncode == 0, out + err[-3000:]
    return "".join(out for out, _ in outs)


def records(scene):
    base = run_dir(scene, "continuum", "smoke")
    paths = sorted(base.rglob("run.json"))
    return [(p.parent, json.loads(p.read_text())) for p in paths]


@pytest.mark.parametrize("scene", SCENES)
def test_smoke_run_is_complete_with_standard_outputs(smoke_runs, scene):
    found = records(scene)
    assert found, f"no run.json under {run_dir(scene, 'continuum', 'smoke')}"
    for directory, rec in found:
        assert rec["status"] == "complete", rec["message"]
        assert rec["engine"] == "continuum" and rec["cells"] > 0 and rec["steps"] > 0
        end = load_scene(scene).levels["smoke"].simulated_time_s
        # OpenFOAM's Time::run stops once less than half a step remains: within a step of endTime
        assert 0 <= end - rec["simulated_s"] <= max(1e-6 * end, 2 * rec["time_step_s"])
        # issue 4: |m_domain + m_out - m0| / m0 under 1e-3
        assert rec["mass_balance_error"] < 1e-3
        assert rec["peak_memory_MiB"] > 0 and rec["cpu_s"] > 0
        assert any(m["name"] == "two_fluid_kinetic_theory" for m in rec["models"])
        ts = pd.read_csv(directory / "timeseries.csv")
        assert list(ts.columns[:4]) == list(TIMESERIES_COLUMNS)


@pytest.mark.parametrize("scene", ["hall_in625", "hall_alsi10mg", "conical_hopper", "slot_hopper"])
def test_hoppers_start_to_drain(smoke_runs, scene):
    (directory, _), = records(scene)
    ts = pd.read_csv(directory / "timeseries.csv").dropna(subset=["mass_in_hopper_kg"])
    start, end = ts.mass_in_hopper_kg.iloc[0], ts.mass_in_hopper_kg.iloc[-1]
    drained = (start - end) / start
    # Sane band: powder leaves the hopper, and the smoke time (0.05-0.15 s) is far too
    # short to empty it (Beverloo: 0.14 kg/s for the conical hopper's 0.2 kg -> > 1 s).
    assert 1e-4 < drained < 0.6, drained
    assert (ts.mass_in_hopper_kg.diff().dropna() <= 1e-9 * start).all(), "hopper mass rose"


def test_vibrated_bed_height_is_near_the_fill(smoke_runs):
    fill = load_scene("vibrated_bed").fill.height_m
    for directory, rec in records("vibrated_bed"):
        beds = pd.read_csv(directory / "timeseries.csv").bed_height_m.dropna()
        assert len(beds) >= 10
        # Sane band at 10 mm slices: between half and five times the 20 mm fill. Five, not
        # three: the smoke run (0.05 s) sees the heat-flux wall's start-up burst (standard
        # runs: up to 80 mm in the first 0.2 s at 37.1 Hz, then 24-26 mm; smoke median 64 mm
        # at 30 Hz)
        assert 0.5 * fill < beds.median() < 5 * fill, (rec["variant"], beds.median())


def test_vibrated_bed_runs_both_vibration_models_at_each_frequency(smoke_runs):
    variants = {rec["variant"] for _, rec in records("vibrated_bed")}
    scene = load_scene("vibrated_bed")
    assert len(variants) == 2 * len(scene.sweep.values)
    theta_wall = {}
    for directory, rec in records("vibrated_bed"):
        theta = FoamFieldFile(directory / "case/0/Theta.particles")
        floor = theta.boundary_field["floor"]
        # every wall is the one Johnson-Jackson form; a still wall has zero amplitude
        assert floor["type"] == "pbVibratingWallParticleTheta"
        assert floor["dissipation"] == "consistent"
        theta_wall[rec["extra"]["vibration_model"]] = floor["amplitude"] > 0
    # the pseudo-heat flux (a vibrating floor) only in the wall_heat_flux variants
    assert theta_wall == {"wall_heat_flux": True, "sinusoidal_gravity": False}


def test_only_required_models_reach_the_case(smoke_runs):
    (in625, _), = records("hall_in625")
    (alsi, _), = records("hall_alsi10mg")
    assert "cohesive" not in (in625 / "case/constant/turbulenceProperties.particles").read_text()
    assert "cohesive" in (alsi / "case/constant/turbulenceProperties.particles").read_text()
    assert not (in625 / "case/constant/gravityMotion").exists()
    (duct, _), = records("wavy_duct")
    assert "precessing" in (duct / "case/constant/gravityMotion").read_text()


def test_result_is_reused_when_nothing_changed(smoke_runs):
    before = records("slot_hopper")[0][1]
    proc = run_cli("run", "slot_hopper", "--engine", "continuum", "--level", "smoke")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    after = records("slot_hopper")[0][1]
    assert after["wall_s"] == before["wall_s"], "a valid result was recomputed"


@pytest.mark.parametrize("interrupt_at", [1.2, 0.3], ids=["after_first_write", "before_first_write"])
def test_interrupted_run_is_recorded_and_resumes(tmp_path, interrupt_at):
    """Ctrl-C mid-run: run.json says interrupted; the next call resumes from the latest
    written time (from 0 when the interrupt came before the first write) and completes,
    with a timeseries that reaches the end time. Before the first write, the restart's
    function objects once wrote to renamed files (volFieldValue_0.dat) that the reader
    never opened, and the run was called complete with the killed run's 0.14 s of
    data out of 1 s (session 3, calibrate-c0)."""
    scene = "slot_hopper"
    # 4 times the smoke time (a --set variant, its own directory): after the first write
    # the solver still has ~2000 steps to go, so the interrupt cannot lose a race against
    # the end of the run on a loaded machine (it did once at the smoke time itself). An
    # interrupt before the first write (at 0.3 of it) leaves 0.93 of the run to go, so
    # twice the smoke time leaves it more than the smoke time's whole run, in half the CPU
    end_time = (4 if interrupt_at > 1 else 2) * load_scene(scene).levels["smoke"].simulated_time_s
    longer = ["--set", f"levels.smoke.simulated_time_s={end_time:g}"]
    out = run_dir(scene, "continuum", "smoke", f"simulated_time_s_{end_time:g}")
    shutil.rmtree(out, ignore_errors=True)  # so the old log cannot be mistaken for progress
    proc = subprocess.Popen([*PB, "run", scene, "--engine", "continuum", "--level", "smoke",
                             "--force", *longer],
                            cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    first_write = end_time / 4  # case.py: writeInterval = endTime / 4
    log = out / "case" / "log.twoPhaseEulerFoam"
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:  # until the solver is past its first field write
        times = re.findall(r"^Time = (\S+)", log.read_text(), flags=re.M) if log.exists() else []
        if times and float(times[-1]) > interrupt_at * first_write:
            break
        time.sleep(0.2)
    assert proc.poll() is None, "the run ended before it could be interrupted"
    proc.send_signal(signal.SIGINT)
    proc.communicate(timeout=60)
    rec = json.loads((out / "run.json").read_text())
    assert rec["status"] == "interrupted"
    assert rec["simulated_s"] < end_time
    proc2 = run_cli("run", scene, "--engine", "continuum", "--level", "smoke", *longer)
    assert proc2.returncode == 0, proc2.stdout + proc2.stderr[-2000:]
    rec2 = json.loads((out / "run.json").read_text())
    assert rec2["status"] == "complete"
    log = (out / "case/log.twoPhaseEulerFoam").read_text()
    starts = [line for line in log.splitlines() if line.startswith("Create mesh for time")]
    assert len(starts) == 2, starts
    assert (starts[-1] != "Create mesh for time = 0") == (interrupt_at > 1), starts
    ts = pd.read_csv(out / "timeseries.csv")
    # the whole run is in the timeseries: its last row within one output step of the end
    # (case.py writes the function objects every step; the smoke step is under 1e-3 s)
    assert ts.t_s.iloc[-1] >= end_time - 1e-3, ts.t_s.iloc[-1]
    assert ts.t_s.is_monotonic_increasing
    assert rec2["mass_balance_error"] < 1e-3
    shutil.rmtree(out)  # a --set variant: not one of the scene's own results (report tests)
