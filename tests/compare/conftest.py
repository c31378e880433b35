"""tests/compare runs last in a whole-suite run: its smoke results are the ones the engine
tests (tests/continuum, tests/dem) have just made, reused rather than run a second time."""
import subprocess
import sys
from pathlib import Path

import pytest

from powderbench import engines
from powderbench.paths import REPO
from powderbench.scenes import shipped_scenes

HERE = Path(__file__).resolve().parent


def pytest_collection_modifyitems(session, config, items):
    mine = [i for i in items if HERE in Path(str(i.fspath)).resolve().parents]
    if mine and len(mine) < len(items):
        others = [i for i in items if i not in mine]
        items[:] = others + mine


SCENES = [p.stem for p in shipped_scenes()]


@pytest.fixture(scope="session")
def smoke_results():
    """Every shipped scene at smoke through every engine (reused when still valid), for
    this directory's thresholds and report: in a whole-suite run the engine tests have made
    them, run alone a module makes them first. A failing engine is not an error here: its
    thresholds then fail, naming the run."""
    out = {}
    for engine in engines.NAMES:
        proc = subprocess.run([sys.executable, "-m", "powderbench.cli", "run", *SCENES,
                               "--engine", engine, "--level", "smoke"],
                              cwd=REPO, capture_output=True, text=True, timeout=1800)
        out[engine] = proc
    return out
