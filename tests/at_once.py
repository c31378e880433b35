"""Independent solver runs of one test fixture, two at a time on the suite's 2 cores.

Each call runs in a Python process of its own (spawned, so nothing of the test process's
state is shared): a run's CPU time is what its supervisor measures over its own children
(resource.RUSAGE_CHILDREN, runs/supervise.py), which threads of one process would mix.
The results come back in the order of the calls; the first exception is raised."""
from __future__ import annotations

import multiprocessing
from concurrent.futures import ProcessPoolExecutor
from typing import Any, Callable

WORKERS = 2


def at_once(calls: list[tuple[Callable, tuple, dict]], workers: int = WORKERS) -> list[Any]:
    """[(function, args, kwargs)], each `function` importable (a module's top level)."""
    if len(calls) <= 1 or workers <= 1:
        return [fn(*args, **kwargs) for fn, args, kwargs in calls]
    with ProcessPoolExecutor(min(workers, len(calls)),
                             mp_context=multiprocessing.get_context("spawn")) as pool:
        futures = [pool.submit(fn, *args, **kwargs) for fn, args, kwargs in calls]
        return [f.result() for f in futures]


def dem_scene(name: str, level: str, **kwargs):
    """dem.runner.run_scene of a shipped scene, by name (for at_once)."""
    from powderbench.dem.runner import run_scene
    from powderbench.scenes import load_scene
    return run_scene(load_scene(name), level, **kwargs)


def in_threads(calls: list[tuple[Callable, tuple, dict]], workers: int = WORKERS) -> list[Any]:
    """at_once for calls whose work is a process they start and wait for (a case run by
    tests/openfoam/foamutil.py), with nothing measured in this process: threads suffice."""
    from concurrent.futures import ThreadPoolExecutor
    with ThreadPoolExecutor(max(1, min(workers, len(calls)))) as pool:
        futures = [pool.submit(fn, *args, **kwargs) for fn, args, kwargs in calls]
        return [f.result() for f in futures]
