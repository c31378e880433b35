"""A continuum run's inputs, as the project writes them, and their manifest (runs/manifest.py).

The runner writes the case with write_inputs' writers, between the utilities that need
them; `manifest` writes the same files again into a scratch folder, with the values the
run derived from its mesh (the fill's top and bottom, the initial mass), so that the
currency check compares what the code checked out now would write with what the run had.
"""
from __future__ import annotations

import re
import tempfile
from pathlib import Path

from ..paths import REPO
from ..runs import manifest, provenance
from ..scenes import Scene, select_models
from .case import CaseSpec, write_case, write_drain_stop, write_fill
from .mesh import mesh_plan
from .outputs import READER_VERSION

#: the values the run derives from its mesh (runner.plan_fill), as the manifest keeps them
DERIVED = ("fill_top_m", "fill_bottom_m", "initial_mass_kg")
#: project-built code: the solver overlay, and each user library a case may load by name
SOLVER_TREE = REPO / "openfoam" / "solver" / "twoPhaseEulerFoam"
LIBRARY_TREES = {f"lib{name}.so": REPO / "openfoam" / "src" / name
                 for name in ("powderbenchGranular", "pbSlopeForce", "pbMuITotalPressure",
                              "pbCappedRadial")}
#: how the solver is built from OpenFOAM's source (the overlay and the -D__restrict__= fix)
BUILD_SCRIPT = REPO / "scripts" / "build-openfoam.sh"


def case_spec(scene: Scene, level_name: str, name: str | None, vibration_model: str | None,
              np_ranks: int) -> CaseSpec:
    from .runner import fill_floor_m
    level = scene.levels[level_name]
    return CaseSpec(name=name or scene.name, scene=scene, level=level,
                    selection=select_models(scene), mesh=mesh_plan(scene, level),
                    vibration_model=vibration_model, end_time_s=level.simulated_time_s,
                    hopper_floor_m=fill_floor_m(scene), mpi_ranks=np_ranks)


def write_inputs(case: Path, spec: CaseSpec, derived: dict) -> None:
    """Every file the project writes into a case, in the runner's order: the case, then
    the fill and the drain stop from the values derived from the mesh."""
    write_case(case, spec)
    write_fill(case, spec, derived["fill_top_m"], derived["fill_bottom_m"])
    write_drain_stop(case, spec, derived["initial_mass_kg"])


def command_lines(case: Path, spec: CaseSpec) -> list[str]:
    """The OpenFOAM commands a run launches, in order (runner._run_variant)."""
    cmds = [["blockMesh"]]
    if (case / "system" / "topoSetDict").exists():
        cmds.append(["topoSet"])
    cmds += [["postProcess", "-func", "writeCellCentres", "-time", "0"],
             ["postProcess", "-func", "writeCellVolumes", "-time", "0"], ["setFields"]]
    n = max(1, spec.mpi_ranks)
    if n > 1:
        cmds += [["decomposePar", "-force"],
                 ["mpirun", "--oversubscribe", "-np", str(n), "twoPhaseEulerFoam", "-parallel"],
                 ["reconstructPar"]]
    else:
        cmds.append(["twoPhaseEulerFoam"])
    return [manifest.command_text(c) for c in cmds]


def loaded_libraries(case: Path) -> list[str]:
    """The user libraries controlDict's `libs` names (the project's, by file name)."""
    text = (case / "system" / "controlDict").read_text(errors="replace")
    return sorted(set(re.findall(r'"?(lib\w+\.so)"?', text)) & set(LIBRARY_TREES))


def solver_identity(case: Path) -> dict:
    """Debian package versions, and the C++ of the solver and of each project library the
    case loads (comments and whitespace left out, paths not hashed)."""
    sources = {"twoPhaseEulerFoam": manifest.source_tree_hash(SOLVER_TREE),
               "build-openfoam.sh": manifest.content_hash(
                   manifest.shell_without_comments(BUILD_SCRIPT.read_text()).encode())}
    for lib in loaded_libraries(case):
        sources[lib] = manifest.source_tree_hash(LIBRARY_TREES[lib])
    return {"packages": dict(provenance.engine_packages("continuum")), "sources": sources}


def build_manifest(spec: CaseSpec, derived: dict) -> dict:
    """The manifest of a run of `spec` that derived `derived` from its mesh, the inputs
    written into a scratch folder by the code checked out now."""
    with tempfile.TemporaryDirectory(prefix="pb-inputs-") as tmp:
        case = Path(tmp)
        write_inputs(case, spec, derived)
        files = manifest.folder_files(case)
        return manifest.build(files, command_lines(case, spec),
                              {k: derived[k] for k in DERIVED}, solver_identity(case),
                              READER_VERSION, spec.scene)

