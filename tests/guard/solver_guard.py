"""The tier guard: a test not marked `solver` (or `cluster`) that starts OpenFOAM,
LIGGGHTS, mpirun or Slurm fails, naming the command and the marker it needs.

tests/conftest.py installs it around every unmarked test: any process started through
subprocess (Popen, run, the engines' supervise.run) is looked at before it starts, and
shutil.which refuses to look a solver up. The same guard reaches the powderbench
commands a test starts as child processes (`python -m powderbench.cli run ...`): the
environment carries SOLVER_GUARD_ENV and this folder on PYTHONPATH, where
sitecustomize.py installs the guard in the child before it runs anything.
Standard library only."""
from __future__ import annotations

import os
import shlex
import shutil
import subprocess

#: set (to the test's id) in the environment of an unmarked test and of its children
SOLVER_GUARD_ENV = "POWDERBENCH_SOLVER_GUARD"

#: sourcing the run environment is how every OpenFOAM program is started, by the package
#: (continuum/foam.py) and by the tests (tests/openfoam/foamutil.py)
OPENFOAM_RUN_ENV = "openfoam-run-env.sh"
LIGGGHTS = {"liggghts", "lmp", "lmp_serial", "lmp_mpi", "lmp_auto"}
MPI = {"mpirun", "mpiexec", "orterun"}
SLURM = {"sbatch", "srun", "salloc", "squeue", "sinfo", "scontrol", "sacct", "scancel",
         "slurmctld", "slurmd", "slurmdbd", "munged", "local-slurm.sh"}
#: OpenFOAM programs the project or its tests name (any name ending in Foam too)
OPENFOAM = {"blockMesh", "checkMesh", "setFields", "topoSet", "decomposePar", "reconstructPar",
            "snappyHexMesh", "surfaceCheck", "surfaceFeatureExtract", "foamDictionary",
            "postProcess", "foamToVTK", "foamListTimes", "mapFields", "createPatch",
            "extrudeMesh", "pbReconstructCheck", "pbReconstructCheckUnfixed"}
#: programs that start the program named after their options
WRAPPERS = {"stdbuf", "nice", "env", "timeout", "nohup", "time", "exec", "ionice", "taskset"}


class SolverNotMarked(BaseException):
    """A BaseException, so that no engine's `except Exception` records it as a failed run
    and carries on: the test itself fails, with this message."""


def _kind(name: str) -> str | None:
    base = os.path.basename(name)
    if base in LIGGGHTS:
        return "solver"
    if base in MPI:
        return "solver"
    if base in OPENFOAM or (base.endswith("Foam") and base[:1].isalpha()):
        return "solver"
    if base in SLURM:
        return "cluster"
    return None


def classify(args) -> str | None:
    """'solver' or 'cluster' when the command starts one, else None."""
    if isinstance(args, (str, bytes, os.PathLike)):
        text = os.fsdecode(args)
        try:
            argv = shlex.split(text)
        except ValueError:
            argv = text.split()
    else:
        argv = [os.fsdecode(a) for a in args]
    if not argv:
        return None
    if any(a.endswith(OPENFOAM_RUN_ENV) for a in argv):
        return "solver"
    head = os.path.basename(argv[0])
    if head in ("bash", "sh", "dash") and "-c" in argv[1:]:
        script = argv[argv.index("-c") + 1] if argv.index("-c") + 1 < len(argv) else ""
        for part in script.replace("&&", ";").replace("||", ";").replace("|", ";").split(";"):
            kind = classify(part)
            if kind:
                return kind
        return None
    if head in ("bash", "sh", "dash") and len(argv) > 1:
        return _kind(argv[1])                     # bash scripts/local-slurm.sh start ...
    i = 0
    while i < len(argv) and os.path.basename(argv[i]) in WRAPPERS:
        i += 1                                    # stdbuf -oL -eL liggghts
        while i < len(argv) and (argv[i].startswith("-") or "=" in argv[i]):
            i += 1
    return _kind(argv[i]) if i < len(argv) else None


def _message(what: str, kind: str, test: str) -> str:
    return (f"{test or 'this test'} starts {what}, which needs the '{kind}' marker: "
            f"mark the test or its module (pytestmark = [pytest.mark.{kind}]); "
            f"`make test-fast` (-m \"not solver and not cluster\") must run without it")


_installed: dict = {}


def install(test: str = "") -> None:
    """Guard this process's subprocess and shutil.which (undone by uninstall)."""
    if _installed:
        return
    execute, which = subprocess.Popen._execute_child, shutil.which

    def guarded_execute(self, args, *rest, **kw):
        kind = classify(args)
        if kind:
            shown = args if isinstance(args, str) else " ".join(map(os.fsdecode, args))
            raise SolverNotMarked(_message(f"`{shown[:200]}`", kind, test))
        return execute(self, args, *rest, **kw)

    def guarded_which(cmd, *a, **kw):
        kind = _kind(os.fsdecode(cmd))
        if kind:
            raise SolverNotMarked(_message(f"a lookup of {cmd!r} on PATH", kind, test))
        return which(cmd, *a, **kw)

    _installed.update(execute=execute, which=which)
    subprocess.Popen._execute_child = guarded_execute
    shutil.which = guarded_which


def uninstall() -> None:
    if not _installed:
        return
    subprocess.Popen._execute_child = _installed.pop("execute")
    shutil.which = _installed.pop("which")
