"""A part's cavity mesh + a powder + a program -> a twoPhaseEulerFoam case.

The fields, phases and kinetic theory are the scenes' own (continuum/case.py), written
for the part's patches: its STL solids are walls, its outlet opens to the air. What the
program changes over time goes to the solver's two time-dependent inputs: gravity's
direction and precession per step (constant/gravityMotion, type program) and the walls'
vibration windows (the Theta condition's schedule).
"""
from __future__ import annotations

import shutil
from dataclasses import dataclass, field
from pathlib import Path

from foamlib import FoamFieldFile

from ..continuum.case import (FV_SCHEMES, LIBRARY, CaseSpec, write_dictionary, fv_solution,
                              write_constant, write_drain_stop, write_fields)
from ..scenes.schema import ContinuumLevel, Level, Operations, Scene, Vibration
from ..scenes.selection import ModelSelection, select_models
from .program import Program, StepVibration

G_M_S2 = 9.81
#: fields written per step of the program at least (the trapped map needs the last)
WRITES_PER_STEP = 2


@dataclass
class PartMesh:
    """The part's snappyHexMesh mesh in the shape CaseSpec's writers read: a full 3D
    domain (no wedge, no symmetry plane) with the STL's solids as its patches."""
    patch_names: tuple[str, ...]
    mode: str = "3d"
    volume_factor: float = 1.0

    def patches(self) -> list[str]:
        return list(self.patch_names)


@dataclass
class PartCaseSpec(CaseSpec):
    """CaseSpec for a part: its outlet is the one open patch, every other patch a wall."""
    outlet: str = "outlet"
    program: Program | None = None
    cavity_volume_m3: float = 0.0
    notes: list[str] = field(default_factory=list)

    @property
    def open_patches(self) -> list[str]:
        return [self.outlet]

    @property
    def wall_patches(self) -> list[str]:
        return [p for p in self.mesh.patches() if p != self.outlet]

    def vibration_on(self, wall: str):
        return None   # the program's windows replace the scene's constant vibration

    def _frequencies_Hz(self) -> list[float]:
        return [s.vibration.frequency_Hz for s in self.program.step if s.vibration]

    @property
    def initial_mass_kg(self) -> float:
        return (self.scene.powder.solid_density_kg_m3 * self.scene.fill.solids_fraction
                * self.cavity_volume_m3)


def part_scene(powder_scene: Scene, program: Program) -> Scene:
    """The powder's scene with the program's duration and vibrations: what the selection
    and the writers read (powder, gas, walls, fill) is the powder's, what moves is the
    program's. One closure serves the whole run, so a wall vibrated in any step counts as
    vibrated, at its highest frequency (the scenes' friction rule, selection.py)."""
    fastest: dict[str, StepVibration] = {}
    for s in program.step:
        for w in (s.vibration.walls if s.vibration else ()):
            if w not in fastest or s.vibration.frequency_Hz > fastest[w].frequency_Hz:
                fastest[w] = s.vibration
    vibration = tuple(Vibration(wall=w, frequency_Hz=v.frequency_Hz, amplitude_m=v.amplitude_m)
                      for w, v in fastest.items())
    ops = Operations(gravity_m_s2=(0.0, -G_M_S2, 0.0), run_time_s=program.duration_s,
                     vibration=vibration)
    return powder_scene.model_copy(update={"operations": ops})


def part_selection(scene: Scene, program: Program, walls: list[str]) -> ModelSelection:
    """The scene's powder-dependent choices (kinetic theory, cohesion, friction), and what
    the program turns on, each with its reason."""
    from ..scenes.selection import Choice
    base = select_models(scene)
    keep = {"two_fluid_kinetic_theory", "cohesion", "friction", "wall_friction",
            "theta_pressure_gradient"}
    sel = ModelSelection(base.geldart, "3D full domain (the part's cavity)",
                         [c for c in base.choices if c.name in keep and c.engine != "dem"])
    vibrated = sorted({w for s in program.step if s.vibration for w in s.vibration.walls})
    for w in walls:
        on = w in vibrated
        steps = [i for i, s in enumerate(program.step) if s.vibration and w in s.vibration.walls]
        sel.choices.append(Choice(
            f"vibrating_wall:{w}", "continuum", on,
            "pbVibratingWallParticleTheta with schedule windows (Eq 28-30)" if on
            else "Johnson-Jackson wall (pbVibratingWallParticleTheta at zero amplitude)",
            f"the program vibrates '{w}' in steps {steps}" if on
            else f"no step of the program vibrates '{w}'"))
    turns = [i for i, s in enumerate(program.step) if s.precession]
    sel.choices.append(Choice(
        "program_gravity", "continuum", True,
        "gravityMotion type program: each step's gravity direction"
        + (", precessed (Eq 34-37) with Eq 38's centrifugal term" if turns else ""),
        f"the program has {len(program.step)} steps" + (f"; steps {turns} precess" if turns else "")))
    return sel


def part_spec(name: str, powder_scene: Scene, program: Program, patches: list[str],
              outlet: str, cell_m: float, cavity_volume_m3: float) -> PartCaseSpec:
    scene = part_scene(powder_scene, program)
    # the scenes' drain end: 1% of the fill left (Eq 40's threshold)
    level = Level(simulated_time_s=program.duration_s, stop_at_mass_fraction=0.01,
                  continuum=ContinuumLevel(cell_size_m=cell_m))
    walls = [p for p in patches if p != outlet]
    return PartCaseSpec(name=name, scene=scene, level=level,
                        selection=part_selection(scene, program, walls),
                        mesh=PartMesh(tuple(patches)), end_time_s=program.duration_s,
                        outlet=outlet, program=program, cavity_volume_m3=cavity_volume_m3)


def gravity_program(spec: PartCaseSpec, origin_m: tuple[float, float, float]) -> dict:
    """constant/gravityMotion of type program: one entry per step."""
    steps = []
    for s in spec.program.step:
        entry = {"duration": s.duration_s, "direction": list(s.gravity_direction)}
        if s.precession:
            entry.update(halfAngle=s.precession.half_angle_deg, omega=s.precession.rate_rad_s)
        steps.append(entry)
    return {"type": "program", "steps": steps, "centrifugal": True,
            "particlePhase": "particles", "origin": list(origin_m)}


def vibration_schedule(program: Program, wall: str) -> list[list[float]]:
    """(start, end, frequency, amplitude) of every step that vibrates `wall`."""
    windows, start = [], 0.0
    for s in program.step:
        end = start + s.duration_s
        if s.vibration and wall in s.vibration.walls:
            windows.append([start, end, s.vibration.frequency_Hz, s.vibration.amplitude_m])
        start = end
    return windows


def write_part_case(case: Path, spec: PartCaseSpec, mesh_case: Path,
                    origin_m: tuple[float, float, float]) -> None:
    """The complete case in `case`, its mesh copied from part-mesh's `mesh_case`."""
    if (case / "constant" / "polyMesh").exists():
        shutil.rmtree(case / "constant" / "polyMesh")
    shutil.copytree(mesh_case / "constant" / "polyMesh", case / "constant" / "polyMesh")
    write_constant(case, spec)
    write_dictionary(case / "constant" / "gravityMotion", gravity_program(spec, origin_m))
    first = spec.program.step[0].gravity_direction
    write_dictionary(case / "constant" / "g", {"dimensions": [0, 1, -2, 0, 0, 0, 0],
                                     "value": [G_M_S2 * c for c in first]})
    write_fields(case, spec)
    _fill(case, spec.scene.fill.solids_fraction)
    with FoamFieldFile(case / "0" / "Theta.particles") as theta:
        for w in spec.wall_patches:
            windows = vibration_schedule(spec.program, w)
            if windows:
                theta["boundaryField", w, "schedule"] = windows
    _write_system(case, spec)
    write_drain_stop(case, spec, spec.initial_mass_kg)
    (case / "case.foam").touch()


def _fill(case: Path, alpha: float) -> None:
    """The whole cavity at the as-printed packing: every cell, uniform."""
    for name, value in (("alpha.particles", alpha), ("alpha.air", 1.0 - alpha)):
        with FoamFieldFile(case / "0" / name) as f:
            f.internal_field = value


def _write_system(case: Path, spec: PartCaseSpec) -> None:
    every_step = {"writeControl": "timeStep", "writeInterval": 1, "log": False,
                  "libs": ["fieldFunctionObjects"], "writeFields": False}
    functions = {
        "solidsVolume": {"type": "volFieldValue", "regionType": "all",
                         "operation": "volIntegrate", "fields": ["alpha.particles"], **every_step},
        "alphaBounds": {"type": "fieldMinMax", "fields": ["alpha.particles", "Theta.particles"],
                        "mode": "magnitude", **every_step},
        f"solidsFlux_{spec.outlet}": {"type": "surfaceFieldValue", "regionType": "patch",
                                      "name": spec.outlet, "operation": "sum",
                                      "fields": ["alphaRhoPhi.particles"], "surfaceFormat": "none",
                                      **every_step},
    }
    shortest = min(s.duration_s for s in spec.program.step)
    write_dictionary(case / "system" / "controlDict", {
        "application": "twoPhaseEulerFoam", "libs": [LIBRARY],
        "startFrom": "latestTime", "startTime": 0, "stopAt": "endTime",
        "endTime": spec.end_time_s, "deltaT": 1e-6,
        "writeControl": "adjustableRunTime", "writeInterval": shortest / WRITES_PER_STEP,
        "purgeWrite": 0, "writeFormat": "binary", "writePrecision": 10,
        "writeCompression": False, "timeFormat": "general", "timePrecision": 10,
        "runTimeModifiable": False, "adjustTimeStep": True,
        "maxCo": spec.level.continuum.max_courant,
        "maxDeltaT": spec.max_delta_t_s(), "functions": functions})
    write_dictionary(case / "system" / "fvSchemes", FV_SCHEMES)
    write_dictionary(case / "system" / "fvSolution", fv_solution(spec.level))


def centroid_m(bounds_m: list[list[float]]) -> tuple[float, float, float]:
    lo, hi = bounds_m
    return tuple(0.5 * (a + b) for a, b in zip(lo, hi))
