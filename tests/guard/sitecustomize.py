"""Installs the tier guard (solver_guard.py) in a Python child of an unmarked test: the
test's environment puts this folder on PYTHONPATH and names the test in
POWDERBENCH_SOLVER_GUARD. Without that variable (any other Python started with this
folder on its path) it does nothing."""
import os

if os.environ.get("POWDERBENCH_SOLVER_GUARD"):
    import solver_guard

    solver_guard.install(os.environ["POWDERBENCH_SOLVER_GUARD"])
