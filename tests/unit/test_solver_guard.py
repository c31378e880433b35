"""The tier guard (tests/guard/solver_guard.py, installed by tests/conftest.py around
every test marked neither `solver` nor `cluster`): this test is unmarked, so starting a
solver here, or in a Python child, or looking one up on PATH, must fail naming the
marker. No solver is started (the guard refuses before the process exists)."""
import shutil
import subprocess
import sys

import pytest

import solver_guard
from powderbench.continuum.foam import foam_command


@pytest.mark.parametrize("argv, kind", [
    (foam_command(["blockMesh"]), "solver"),
    (foam_command(["twoPhaseEulerFoam"], 3), "solver"),
    (["/usr/bin/stdbuf", "-oL", "-eL", "/usr/bin/liggghts"], "solver"),
    (["mpirun", "-np", "3", "--oversubscribe", "liggghts"], "solver"),
    ("foamDictionary -entry a system/controlDict", "solver"),
    (["bash", "scripts/local-slurm.sh", "start", "/tmp/x"], "cluster"),
    (["sbatch", "--parsable", "job.sh"], "cluster"),
    (["bash", "-c", "echo started; sleep 60"], None),       # a stand-in solver
    ([sys.executable, "-c", "print(1)"], None),
    (["dpkg-query", "-W", "-f=${Version}", "liggghts"], None),  # asks about it, starts nothing
    (["git", "rev-parse", "--short", "HEAD"], None),
])
def test_commands_are_classified(argv, kind):
    assert solver_guard.classify(argv) == kind


def test_an_unmarked_test_cannot_start_a_solver():
    with pytest.raises(solver_guard.SolverNotMarked, match="needs the 'solver' marker"):
        subprocess.run(["liggghts", "-h"], capture_output=True)
    with pytest.raises(solver_guard.SolverNotMarked, match="needs the 'solver' marker"):
        subprocess.run(foam_command(["blockMesh"]), capture_output=True)
    with pytest.raises(solver_guard.SolverNotMarked, match="needs the 'cluster' marker"):
        shutil.which("sbatch")
    with pytest.raises(solver_guard.SolverNotMarked, match="needs the 'solver' marker"):
        shutil.which("liggghts")
    assert subprocess.run(["true"]).returncode == 0          # anything else runs
    assert shutil.which("sh")


def test_nor_can_a_powderbench_command_it_starts():
    child = subprocess.run([sys.executable, "-c", "import subprocess; subprocess.run(['mpirun', '--version'])"],
                           capture_output=True, text=True, timeout=60)
    assert child.returncode != 0
    assert "SolverNotMarked" in child.stderr and "test_nor_can_a_powderbench_command_it_starts" in child.stderr


@pytest.mark.solver
def test_a_marked_test_is_not_guarded():
    assert subprocess.Popen._execute_child is solver_guard._installed.get("execute",
                                                                          subprocess.Popen._execute_child)
    assert not solver_guard._installed
