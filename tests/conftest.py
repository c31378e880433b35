"""The suite's runs and reports go to roots of its own below build/ (git-ignored, kept
between suite runs so a second `make test` reuses its smoke runs), never into the user's
results/ or reports/; the session fails if those changed while it ran (so run no study in
the same checkout while the suite runs).

Tiers (markers in pyproject.toml): a test that starts OpenFOAM, LIGGGHTS or mpirun is
marked `solver`, one that needs Slurm `cluster`; `make test-fast` deselects both. A test
marked neither runs under the guard of guard/solver_guard.py (its fixtures' set-up and
tear-down included, and the powderbench commands it starts): starting a solver fails it,
naming the marker it needs."""
import os
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
GUARD = Path(__file__).resolve().parent / "guard"
sys.path.insert(0, str(GUARD))
import solver_guard  # noqa: E402
# set before any powderbench module is imported (paths.py reads them once), whatever the
# shell exported: a user's own roots (e.g. results on scratch) are never the suite's
os.environ["POWDERBENCH_RESULTS"] = str(REPO / "build" / "test-results")
os.environ["POWDERBENCH_REPORTS"] = str(REPO / "build" / "test-reports")
USER_ROOTS = (REPO / "results", REPO / "reports")


def _listing() -> dict:
    out = {}
    for root in USER_ROOTS:
        if root.is_dir():
            for p in root.rglob("*"):
                if p.is_file() and not p.is_symlink():
                    st = p.stat()
                    out[str(p)] = (st.st_size, st.st_mtime_ns)
    return out


def pytest_sessionstart(session):
    session.config._user_roots_before = _listing()


def pytest_sessionfinish(session, exitstatus):
    before = getattr(session.config, "_user_roots_before", None)
    if before is None:
        return
    after = _listing()
    changed = sorted(k for k in set(before) | set(after) if before.get(k) != after.get(k))
    if changed:
        print(f"\nthe suite changed {len(changed)} file(s) of the user's results/ or reports/, "
              f"e.g. {changed[:5]}")
        session.exitstatus = pytest.ExitCode.TESTS_FAILED


# ------------------------------------------------------------------ the tier guard
TIER_MARKERS = {"solver", "cluster"}


def _unmarked(item) -> bool:
    return not any(m.name in TIER_MARKERS for m in item.iter_markers())


def _guard_phase(item):
    """One phase (set-up, call, tear-down) of a test: an unmarked test's under the guard,
    in this process and, through the environment, in the Python processes it starts."""
    if not _unmarked(item):
        yield
        return
    saved = {k: os.environ.get(k) for k in (solver_guard.SOLVER_GUARD_ENV, "PYTHONPATH")}
    os.environ[solver_guard.SOLVER_GUARD_ENV] = item.nodeid
    os.environ["PYTHONPATH"] = os.pathsep.join(p for p in (str(GUARD), saved["PYTHONPATH"]) if p)
    solver_guard.install(item.nodeid)
    try:
        yield
    finally:
        solver_guard.uninstall()
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_setup(item):
    yield from _guard_phase(item)


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_call(item):
    yield from _guard_phase(item)


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_teardown(item):
    yield from _guard_phase(item)
