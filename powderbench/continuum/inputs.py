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
#: how the solver is built from OpenFOAM's source (the overlay and the -D__restrict__= fix):
#: the script's section 3, between these headers (the libraries' own flags are in their
#: Make/options, hashed with their C++)
BUILD_SCRIPT = REPO / "scripts" / "build-openfoam.sh"
RECIPE_FROM, RECIPE_TO = "# 3. ", "# 4. "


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
    return {"packages": dict(provenance.engine_packages("continuum")),
            "sources": solver_sources(REPO, loaded_libraries(case))}


def solver_sources(checkout: Path, libraries: list[str]) -> dict:
    """{name: hash} of the project-built code below `checkout`: the solver overlay, the
    build recipe and each library named (scripts/rebuild-manifests.py calls it on an older
    commit's tree)."""
    recipe = build_recipe((checkout / BUILD_SCRIPT.relative_to(REPO)).read_text())
    sources = {"twoPhaseEulerFoam": manifest.source_tree_hash(checkout / SOLVER_TREE.relative_to(REPO)),
               "solver build recipe": manifest.content_hash(recipe.encode())}
    for lib in libraries:
        sources[lib] = manifest.source_tree_hash(checkout / LIBRARY_TREES[lib].relative_to(REPO))
    return sources


def build_recipe(script: str) -> str:
    """Section 3 of scripts/build-openfoam.sh (how the solver is built), its comments left
    out; the whole script when the section headers are not found."""
    lines = script.splitlines()
    start = next((i for i, l in enumerate(lines) if l.startswith(RECIPE_FROM)), 0)
    end = next((i for i, l in enumerate(lines) if l.startswith(RECIPE_TO)), len(lines))
    return manifest.shell_without_comments("\n".join(lines[start:end]))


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

