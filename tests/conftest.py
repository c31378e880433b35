"""The suite's runs and reports go to roots of its own below build/ (git-ignored, kept
between suite runs so a second `make test` reuses its smoke runs), never into the user's
results/ or reports/; the session fails if those changed while it ran (so run no study in
the same checkout while the suite runs)."""
import os
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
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
