"""How `powderbench stress` runs the matrix beyond one local pass: as a Slurm job array
(one case a task, the table a job after them), and the edges of the accepted input space
(`--edges`) into a tree and a report of their own."""
from __future__ import annotations

import math

from . import edges, runner, table
from .matrix import Case

def on_slurm(cases: list[Case], force: bool, options, wait: bool) -> int:
    """One array task per case (recording its observation only), then the table job, which
    finds every case's observation recorded and reuses it."""
    from .. import slurm
    again = ["--force"] if force else []
    tasks = [slurm.Task(slurm.python_argv("stress", "--case", c.id, "--no-table", *again),
                        c.scene, c.engine, expected_s=slurm.DEFAULT_EXPECTED_S.get(c.level, math.nan))
             for c in cases]
    report = slurm.python_argv("stress", *[a for c in cases for a in ("--case", c.id)])
    return slurm.submit_and_tell(tasks, "smoke", "powderbench-stress", options, report, wait)


def run_edges(scenes: list[str] | None, force: bool) -> list[runner.Observed]:
    """Every (named) scene's bounded inputs at their accepted extremes, run at smoke in both
    engines into results/stress-edges/, and reports/stability-edges.{md,csv}."""
    root = runner.STRESS_ROOT.parent / "stress-edges"     # beside the matrix's results/stress/
    observed = runner.run_matrix(edges.edge_cases(scenes), force=force, root=root)
    table.write(observed, name="stability-edges", title="Edges of the accepted input space")
    return observed
