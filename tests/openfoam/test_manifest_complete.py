"""The input manifest is complete: on one smoke run per engine, run under
`strace -f -e trace=openat,stat`, every file of the run folder that the solver or a utility
opened is in run.json's manifest or was written by a utility before (derived from it).

Left out, and said so: time folders other than 0/ (the solver's own output and restarts),
processor*/ (decomposePar's), postProcessing/, logs, the restart/ and dumps/ folders of the
DEM, and the build's own libraries (outside the run folder; the manifest names them by the
hash of their C++ instead)."""
from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from powderbench.paths import REPO

STRACE = shutil.which("strace")
pytestmark = [pytest.mark.solver, pytest.mark.slow,
              pytest.mark.skipif(STRACE is None, reason="strace is installed by make setup")]

_LINE = re.compile(r'^(\d+)\s+openat\((?:AT_FDCWD|\d+<[^>]*>|\d+), "([^"]+)", ([A-Z_|]+)[^)]*\)\s+=\s+(-?\d+)')
_WRITES = ("O_WRONLY", "O_RDWR", "O_CREAT", "O_TRUNC")
_NOT_INPUTS = re.compile(r"^((?!0(/|$))\d+(\.\d+)?(e-?\d+)?|processor\d+|postProcessing|restart|dumps)(/|$)"
                         r"|(^|/)log\.|^screen\.|^ts\.\d+\.txt$|^state\.json$|^run\.json$")


def _opened(trace: Path, python_pid: int, cwd: Path) -> tuple[list[str], set[str]]:
    """(files below `cwd` read by a process other than powderbench's own, in order; those
    such a process wrote), relative to `cwd`."""
    read, written = [], set()
    for line in trace.read_text(errors="replace").splitlines():
        m = _LINE.match(line)
        if not m or int(m.group(1)) == python_pid or int(m.group(4)) < 0:
            continue
        path = Path(m.group(2))
        path = (cwd / path) if not path.is_absolute() else path
        try:
            rel = os.path.relpath(path.resolve(), cwd.resolve())
        except ValueError:
            continue
        if rel.startswith(".."):
            continue
        if any(flag in m.group(3) for flag in _WRITES):
            written.add(rel)
        elif rel not in written and (cwd / rel).is_file():
            read.append(rel)
    return read, written


def _traced_run(tmp_path: Path, scene: str, engine: str) -> tuple[Path, dict, int]:
    trace = tmp_path / "trace.txt"
    env = dict(os.environ, POWDERBENCH_RESULTS=str(tmp_path / "results"),
               POWDERBENCH_REPORTS=str(tmp_path / "reports"), POWDERBENCH_NO_ARCHIVE="1")
    proc = subprocess.run([STRACE, "-f", "-qq", "-e", "trace=openat,stat", "-o", str(trace),
                           sys.executable, "-m", "powderbench.cli", "run", scene, "--engine",
                           engine, "--level", "smoke"], cwd=REPO, env=env, capture_output=True,
                          text=True, timeout=1200)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    folder = tmp_path / "results" / scene / engine / "smoke"
    record = json.loads((folder / "run.json").read_text())
    assert record["status"] == "complete", record["message"]
    first = trace.read_text().split(None, 1)[0]
    return trace, record, int(first)


@pytest.mark.parametrize("scene, engine, cwd", [("conical_hopper", "continuum", "case"),
                                                ("conical_hopper", "dem", "")])
def test_every_file_the_solver_opened_is_in_the_manifest_or_derived(tmp_path, scene, engine, cwd):
    trace, record, python_pid = _traced_run(tmp_path, scene, engine)
    folder = tmp_path / "results" / scene / engine / "smoke" / cwd
    read, written = _opened(trace, python_pid, folder)
    manifest = record["inputs"]["files"]
    inputs = [f for f in read if not _NOT_INPUTS.search(f)]
    assert inputs, "the trace shows no input read: the trace or its parsing is broken"
    missing = sorted({f for f in inputs if f not in manifest and f not in written})
    assert not missing, (f"{engine}: files the solver or a utility read that the manifest "
                         f"neither lists nor derives: {missing}")
    # the manifest names no file the run did not write (what it lists, the run has)
    assert all((folder / f).exists() for f in manifest), \
        [f for f in manifest if not (folder / f).exists()]
