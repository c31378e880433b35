"""Where the project keeps its builds and outputs (all git-ignored, rebuilt by commands).

POWDERBENCH_RESULTS and POWDERBENCH_REPORTS move the run and report roots: the test suite
keeps its own below build/ (tests/conftest.py), so a user's results/ and reports/ are
never touched by it."""
import os
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
THIRD_PARTY = REPO / "third_party"          # Debian's OpenFOAM source package, extracted
BUILD = REPO / "build"
BUILD_BIN = BUILD / "bin"                   # the project's own solver and utilities
BUILD_LIB = BUILD / "lib"                   # the project's OpenFOAM user library
PROJECT_SOLVER = BUILD_BIN / "twoPhaseEulerFoam"
USER_LIBRARY = BUILD_LIB / "libpowderbenchGranular.so"
RESULTS = Path(os.environ.get("POWDERBENCH_RESULTS") or REPO / "results").resolve()  # <scene>/<engine>/<level>/
REPORTS = Path(os.environ.get("POWDERBENCH_REPORTS") or REPO / "reports").resolve()


def shown(path: Path) -> str:
    """A path as messages print it: inside the checkout relative to it, else whole."""
    path = Path(path)
    return str(path.relative_to(REPO)) if path.is_relative_to(REPO) else str(path)
