"""Both engines at a rank count other than 1 or 2 (3 ranks on this 2-core machine, MPI
oversubscribed), on the slot hopper's smoke runs, and what a user opens of them.

- Continuum: the metrics equal the serial run's within the smoke thresholds' tolerances
  (comparisons/verify.py, the check the archive's reruns pass); measured here: mass out
  equal to 1e-5. The case is reconstructed (fields in the case's own time folders, no
  processor*/ left) and has a case.foam for ParaView.
- DEM: a domain decomposition changes the order of the contact sums, and 453 colliding
  particles amplify that as a new insertion seed does (measured: mass out 6.11-6.64 g over
  five seeds, 6.29 g at 2 ranks, 6.47 g at 3; the Eq 39 rate 7% from the serial run's).
  So the 3-rank metrics must lie inside the spread of serial runs over insertion seeds,
  widened by the smoke tolerance, not within the tolerance of one serial run. Its
  particle frames are VTK with velocities.
"""
from __future__ import annotations

import os
import subprocess
import sys

import pytest
from foamlib import FoamFile

from powderbench import engines
from powderbench.comparisons import collect, verify
from powderbench.paths import REPO, RESULTS
from powderbench.runs import RunRecord

pytestmark = [pytest.mark.solver, pytest.mark.slow]

RANKS = 3
SCENE = "slot_hopper"
#: insertion seeds of the serial DEM ensemble, besides the default (primes, dem/physics.py)
SEEDS = (49979687, 86028121, 104395301)


def _cli(*args, env):
    return subprocess.run([sys.executable, "-m", "powderbench.cli", *args], cwd=REPO, env=env,
                          capture_output=True, text=True, timeout=900)


def _at_once(commands):
    """`powderbench` commands (argument lists) two at a time, each asserted to succeed:
    the serial runs are one core each, and 3 ranks alone already fill both cores."""
    todo = list(commands)
    while todo:
        batch, todo = todo[:2], todo[2:]
        procs = [subprocess.Popen([sys.executable, "-m", "powderbench.cli", *args], cwd=REPO,
                                  env=e, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
                 for args, e in batch]
        for p in procs:
            out = p.communicate(timeout=900)[0]
            assert p.returncode == 0, out


@pytest.fixture(scope="module")
def parallel_root(tmp_path_factory):
    root = tmp_path_factory.mktemp("mpi")
    env = dict(os.environ, POWDERBENCH_NO_ARCHIVE="1", POWDERBENCH_RESULTS=str(root))
    smoke = (SCENE, "--level", "smoke")
    # the serial runs (the suite's own, reused when made already) and the serial seed
    # members, two at a time; then each engine at 3 ranks alone
    _at_once([(("run", *smoke, "--engine", "continuum"), os.environ),
              (("run", *smoke, "--engine", "dem"), os.environ)]
             + [(("run", *smoke, "--engine", "dem", "--seed", str(seed)), env) for seed in SEEDS])
    for engine in ("continuum", "dem"):
        par = _cli("run", *smoke, "--engine", engine, "--np", str(RANKS), env=env)
        assert par.returncode == 0, par.stdout + par.stderr
    return root


def test_continuum_parallel_metrics_equal_serial(parallel_root):
    run = parallel_root / SCENE / "continuum" / "smoke"
    assert RunRecord.read(run).mpi_ranks == RANKS
    verdict = verify.compare(RESULTS / SCENE / "continuum" / "smoke", run, SCENE, "continuum", "smoke")
    assert verdict.ok, verify.report([verdict])


# (the run row's column, the smoke thresholds' name for it)
@pytest.mark.parametrize("metric,threshold", [("rate", "rate_kg_s"), ("drained_fraction", "drained_fraction")])
def test_dem_parallel_metrics_inside_the_seed_spread(parallel_root, metric, threshold):
    run = parallel_root / SCENE / "dem" / "smoke"
    assert RunRecord.read(run).mpi_ranks == RANKS
    tolerance = engines.get("dem").tolerances[threshold][0]
    members = [_row(RESULTS / SCENE / "dem" / "smoke", None)] + \
        [_row(parallel_root / SCENE / "dem" / "smoke" / f"seed_{s}", f"seed_{s}") for s in SEEDS]
    values = [m[metric] for m in members]
    value = _row(run, None)[metric]
    assert min(values) * (1 - tolerance) <= value <= max(values) * (1 + tolerance), (value, values)


def _row(directory, variant):
    return collect.run_row(collect.read_run(directory, SCENE, "dem", "smoke", variant))


def test_continuum_case_is_decomposed_and_reconstructed(parallel_root):
    case = parallel_root / SCENE / "continuum" / "smoke" / "case"
    decomposition = FoamFile(case / "system" / "decomposeParDict")
    assert decomposition["numberOfSubdomains"] == RANKS
    assert (case / "log.decomposePar").read_text().count("Processor ") >= RANKS
    assert not list(case.glob("processor*"))
    assert (case / "case.foam").exists()
    rec = RunRecord.read(case.parent)
    last = max((p for p in case.iterdir() if p.is_dir() and _is_time(p.name)), key=lambda p: float(p.name))
    assert abs(float(last.name) - rec.simulated_s) <= 1e-6 + 1e-6 * rec.simulated_s
    assert (last / "alpha.particles").exists() and rec.extra.get("reconstructed") is True


def test_dem_writes_particle_frames(parallel_root):
    frames = sorted(p for p in (parallel_root / SCENE / "dem" / "smoke" / "dumps").glob("particles_*.vtk")
                    if "boundingBox" not in p.name)
    assert len(frames) >= 5
    text = frames[-1].read_text()
    # LIGGGHTS writes vx vy vz as one vector field "v"
    assert "POINTS" in text and "\nv 3 " in text and "\nradius 1 " in text


def _is_time(name: str) -> bool:
    try:
        float(name)
    except ValueError:
        return False
    return True


def test_report_pictures_of_the_parallel_runs(parallel_root, tmp_path):
    # the report's pictures (powderbench/pictures.py) from what the runs left: the
    # reconstructed case's alpha field and the DEM's frames
    from powderbench.pictures import read_vtk_frame
    from powderbench.scenes import load_scene
    scene = load_scene(SCENE)
    run = parallel_root / SCENE / "continuum" / "smoke"
    png = engines.get("continuum").picture(run, scene, "alpha", tmp_path / "c.png")
    assert png and png.stat().st_size > 10_000
    dem = parallel_root / SCENE / "dem" / "smoke"
    png = engines.get("dem").picture(dem, scene, "particles", tmp_path / "d.png")
    assert png and png.stat().st_size > 10_000
    frame = read_vtk_frame(sorted((dem / "dumps").glob("particles_[0-9]*.vtk"))[0])
    n = len(frame["points"])
    # every particle of the first main-phase frame is inside the hopper, and every field
    # has one row per particle
    assert n == RunRecord.read(dem).particles
    assert frame["v"].shape == (n, 3) and frame["radius"].shape == (n, 1)


def test_both_engines_open_in_a_real_vtk_reader(parallel_root):
    # what ParaView opens, through VTK's own readers: the reconstructed continuum case by
    # its case.foam (vtkOpenFOAMReader) and a DEM frame (vtkPolyDataReader); counts and
    # field ranges against the runs' own records
    vtk = pytest.importorskip("vtk")
    from vtk.util.numpy_support import vtk_to_numpy
    run = parallel_root / SCENE / "continuum" / "smoke"
    rec = RunRecord.read(run)
    reader = vtk.vtkOpenFOAMReader()
    reader.SetFileName(str(run / "case" / "case.foam"))
    reader.UpdateInformation()
    times = vtk_to_numpy(reader.GetTimeValues())
    assert abs(times[-1] - rec.simulated_s) < 1e-6 * max(1.0, rec.simulated_s) + 1e-9
    reader.EnableAllCellArrays()
    reader.UpdateTimeStep(times[-1])
    reader.Update()
    blocks = reader.GetOutput().NewIterator()
    blocks.InitTraversal()
    mesh = blocks.GetCurrentDataObject()
    assert mesh.GetNumberOfCells() == rec.cells
    alpha = vtk_to_numpy(mesh.GetCellData().GetArray("alpha.particles"))
    assert alpha.min() >= 0 and alpha.max() <= 0.62 + 0.01
    dem = parallel_root / SCENE / "dem" / "smoke"
    frame = sorted((dem / "dumps").glob("particles_[0-9]*.vtk"))[0]
    points = vtk.vtkPolyDataReader()
    points.SetFileName(str(frame))
    points.Update()
    cloud = points.GetOutput()
    assert cloud.GetNumberOfPoints() == RunRecord.read(dem).particles
    radius = vtk_to_numpy(cloud.GetPointData().GetArray("radius"))
    d = RunRecord.read(dem).extra["dem"]["diameter_m"]
    assert abs(radius.min() - d / 2) < 1e-9 and abs(radius.max() - d / 2) < 1e-9
    speed = abs(vtk_to_numpy(cloud.GetPointData().GetArray("v"))).max()
    assert 0 <= speed < 10.0     # m/s: a free fall through the 0.1 m hopper reaches 1.4


def test_view_prints_the_paraview_command(parallel_root):
    env = dict(os.environ, POWDERBENCH_NO_ARCHIVE="1", POWDERBENCH_RESULTS=str(parallel_root))
    view = _cli("view", SCENE, "--level", "smoke", env=env)
    assert view.returncode == 0, view.stderr
    assert view.stdout.startswith("paraview ") and "case.foam" in view.stdout
    assert "particles_..vtk" in view.stdout and "walls.stl" in view.stdout and "plug.stl" not in view.stdout
    # each run folder says how to open it, with paths relative to the folder
    for engine, wanted in (("continuum", "case/case.foam"), ("dem", "dumps/particles_..vtk")):
        note = (parallel_root / SCENE / engine / "smoke" / "README.txt").read_text()
        assert wanted in note.split("paraview ", 1)[1].splitlines()[0], note
        assert f"powderbench view {SCENE} --level smoke" in note
