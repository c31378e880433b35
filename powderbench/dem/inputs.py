"""A DEM run's inputs, as the project writes them, and their manifest (runs/manifest.py).

The decks and wall meshes depend on the plan and layout alone; the main phase's command
line also takes two values the fill decided (the step it settled at and the particles it
inserted), which the manifest keeps as derived values so that the inputs can be written
again without running LIGGGHTS.
"""
from __future__ import annotations

import math
import tempfile
from pathlib import Path

from ..geometry.stl import write_stl
from ..runs import manifest, provenance
from .deck import fill_deck, main_deck
from .layout import Layout
from .outputs import READER_VERSION
from .plan import DemPlan

#: what the fill decides for the main phase (runner._fill_phase), as the manifest keeps it
DERIVED = ("step0", "inserted")
#: the restart the main phase starts from; a resumed run restarts from a later one of its own
SETTLED_RESTART = "restart/settled.restart"


def write_inputs(folder: Path, plan: DemPlan, layout: Layout) -> None:
    """The wall meshes and both decks."""
    for m in layout.meshes:
        write_stl(folder / m.file, m.triangles, m.name)
    (folder / "in.fill").write_text(fill_deck(plan, layout))
    (folder / "in.main").write_text(main_deck(plan, layout, bed_measured(plan)))


def bed_measured(plan: DemPlan) -> bool:
    return "bed_height" in plan.scene.measure


def empty_fraction(plan: DemPlan) -> float:
    """The share of the fill below which the run ends as emptied: the level's
    stop_at_mass_fraction, else the option empty_fraction."""
    level = plan.scene.levels[plan.level_name].stop_at_mass_fraction
    return level if level is not None else plan.options.empty_fraction


def main_variables(plan: DemPlan, layout: Layout, step0: int, inserted: int) -> dict:
    """The main phase's -var values for its first segment (from the settled restart)."""
    steps_total = max(1, round(plan.target_s / plan.dt_s))
    nempty = math.floor(empty_fraction(plan) * inserted) if layout.has_outlet else -1
    stall_chunks = 1_000_000_000
    if layout.passage_exit_m is not None:
        stall_s = max(plan.options.stall_s,
                      4 * math.sqrt(2 * layout.domain_top_m / plan.gravity_magnitude))
        stall_chunks = max(2, math.ceil(stall_s / (plan.restart_steps * plan.dt_s)))
    return {"restartfile": SETTLED_RESTART, "step0": step0, "step_end": step0 + steps_total,
            "nout0": 0, "seg": 0, "nempty": nempty, "stall_chunks": stall_chunks}


def command(deck: str, seg: str, variables: dict, np_ranks: int) -> list[str]:
    """A LIGGGHTS command line as the runner launches it, by executable name."""
    cmd = ["liggghts", "-in", deck, "-log", f"log.{seg}.txt"]
    for k, v in variables.items():
        cmd += ["-var", k, str(v)]
    return (["mpirun", "-np", str(np_ranks), "--oversubscribe"] + cmd) if np_ranks > 1 else cmd


def build_manifest(plan: DemPlan, layout: Layout, np_ranks: int, derived: dict) -> dict:
    with tempfile.TemporaryDirectory(prefix="pb-inputs-") as tmp:
        folder = Path(tmp)
        write_inputs(folder, plan, layout)
        files = manifest.folder_files(folder)
    variables = main_variables(plan, layout, derived["step0"], derived["inserted"])
    commands = [command("in.fill", "fill", {}, np_ranks),
                command("in.main", "main0", variables, np_ranks)]
    solver = {"packages": dict(provenance.engine_packages("dem")), "sources": {}}
    return manifest.build(files, [manifest.command_text(c) for c in commands],
                          {k: derived[k] for k in DERIVED}, solver, READER_VERSION, plan.scene)
