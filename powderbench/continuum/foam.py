"""Running OpenFOAM commands in the project's run environment.

The environment comes from scripts/openfoam-run-env.sh (one source of truth for shell and
Python): WM_PROJECT_DIR=/usr/share/openfoam, the project's build/bin first on PATH (its
fixed twoPhaseEulerFoam shadows the packaged one) and build/lib on LD_LIBRARY_PATH.
"""
from __future__ import annotations

import re
import subprocess
from pathlib import Path

from ..paths import PROJECT_SOLVER, REPO

RUN_ENV = REPO / "scripts" / "openfoam-run-env.sh"


def foam_command(cmd: list[str], np: int = 1) -> list[str]:
    """argv that runs `cmd` in the run environment (under mpirun when np > 1)."""
    argv = [str(c) for c in cmd]
    if np > 1:
        argv = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(np), *argv, "-parallel"]
    return ["bash", "-c", 'source "$0" && exec "$@"', str(RUN_ENV), *argv]


def run_utility(cmd: list[str], case: Path, log_name: str, timeout_s: float = 600) -> str:
    """Run a short OpenFOAM utility (blockMesh, setFields, ...) to case/log.<name>.

    Raises RuntimeError with the log's last lines if it fails, so the caller can record
    the utility's own message."""
    log_path = case / f"log.{log_name}"
    with open(log_path, "w") as log:
        proc = subprocess.run(foam_command(cmd), cwd=case, stdout=log, stderr=subprocess.STDOUT,
                              timeout=timeout_s)
    text = log_path.read_text(errors="replace")
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(map(str, cmd))} failed (exit {proc.returncode}):\n"
                           + fatal_message(text))
    return text


def fatal_message(log: str, context_lines: int = 12) -> str:
    """The FOAM FATAL ERROR block of a log if there is one, else its last lines."""
    m = re.search(r"--> FOAM FATAL (IO )?ERROR.*", log, flags=re.S)
    if m:
        return "\n".join(m.group(0).strip().splitlines()[:context_lines])
    # not the start-up banner's "Floating point exception trapping enabled"
    fpe = re.search(r"Floating point exception(?! trapping).*", log, flags=re.S)
    if fpe:
        return "\n".join(fpe.group(0).strip().splitlines()[:context_lines])
    stack = re.search(r"^#0 .*", log, flags=re.S | re.M)
    if stack and "sigFpe" in stack.group(0):
        times = re.findall(r"^Time = (\S+)", log, flags=re.M)
        at = f" at t = {times[-1]} s" if times else ""
        return "\n".join([f"floating point exception (SIGFPE){at}; the solver's stack:"]
                         + stack.group(0).strip().splitlines()[:context_lines])
    return "\n".join(log.strip().splitlines()[-context_lines:])


def solver_version() -> str:
    return f"OpenFOAM v1912 twoPhaseEulerFoam (project build {PROJECT_SOLVER}, -D__restrict__=)"
