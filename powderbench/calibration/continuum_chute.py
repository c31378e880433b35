"""The DEM chute through the continuum: the same layer (the DEM's hold-up and packing),
periodic along the flow, on a rough base, inclined by the same angle, with the
calibrated mu(I); its depth-averaged velocity against the DEM's (the fit is
checked where it was made before it is used where it was not).

The case is the continuum engine's own (continuum/case.py) for a plane box without
vibration, whose two side walls become one cyclic pair; the base is the box floor, a
Johnson-Jackson wall of specularity 1 (a rough base: every collision diffuse). The mesh
keeps the normal part of gravity, g cos(theta); the part along the slope is a body force
alpha (rho_s - rho_air) g sin(theta) on the particles (a coded fvOption): OpenFOAM's
p_rgh = p - rho g.r is not periodic along a slope (rho g.r grows along it), and with the
whole tilted gravity in g the periodic layer stood still. The air is left undriven: it
is dragged by the particles, and its own weight along the slope, balanced by the
hydrostatic pressure in a real chute, is the buoyancy term already taken out. The depth-averaged velocity is a function object,
weightedVolAverage of U.particles weighted by alpha.particles.
"""
from __future__ import annotations

import math
import shutil
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from foamlib import FoamFile

from ..continuum import outputs
from ..continuum.case import CaseSpec, write_dictionary, write_case, write_fill
from ..continuum.foam import fatal_message, run_utility, solver_version
from ..continuum.mesh import Block2D, MeshPlan, block_mesh_dict
from ..continuum.runner import plan_fill, run_solver
from ..runs import RunRecord, archive, provenance, run_dir, supervise, write_timeseries
from ..scenes import scene_hash, select_models
from ..scenes.loading import parse_scene
from .powder import PowderFile
from .restitution import kinetic_restitution

#: the layer is resolved by cells of this many diameters (the DEM profile's bin width)
CELL_DIAMETERS = 1.0
#: columns along the periodic direction (a cyclic pair needs more than one)
COLUMNS = 4
#: the domain is this many layer thicknesses tall (air above the layer)
HEADROOM = 2.5
#: a rough base: fully diffuse collisions
BASE_SPECULARITY = 1.0
CODE_FILES = ("powderbench/calibration/continuum_chute.py",
              "openfoam/src/pbSlopeForce/pbSlopeForce.C",
              "openfoam/src/pbSlopeForce/pbSlopeForce.H",
              "powderbench/calibration/restitution.py")
PERIODIC = ("periodic_minus", "periodic_plus")
_TOTAL_PRESSURE = ("openfoam/src/pbMuITotalPressure/muITotalPressureFrictionalStress.C",
                   "openfoam/src/pbMuITotalPressure/muITotalPressureFrictionalStress.H")
_CAPPED_G0 = ("openfoam/src/pbCappedRadial/SinclairJacksonCappedRadial.C",
              "openfoam/src/pbCappedRadial/SinclairJacksonCappedRadial.H")


@dataclass(frozen=True)
class ChuteClosure:
    """A chute's closure: the frictional stress model and radial distribution written into
    the case, the libraries that hold them and the sources in its code hash."""
    frictional: str
    radial: str
    sources: tuple[str, ...] = ()
    libraries: tuple[str, ...] = ()


#: the chute's closures: the engine's mu(I) on the frictional pressure (the scene's), mu(I)
#: on the whole particle pressure (openfoam/pbMuITotalPressure), each also with the
#: Sinclair-Jackson g0prime made the derivative of the capped g0 (openfoam/pbCappedRadial)
CLOSURES = {
    "muI": ChuteClosure("muI", "SinclairJackson"),
    "muITotalPressure": ChuteClosure("muITotalPressure", "SinclairJackson", _TOTAL_PRESSURE,
                                     ("libpbMuITotalPressure.so",)),
    "muICappedG0": ChuteClosure("muI", "SinclairJacksonCapped", _CAPPED_G0,
                                ("libpbCappedRadial.so",)),
    "muITotalPressureCappedG0": ChuteClosure(
        "muITotalPressure", "SinclairJacksonCapped", _TOTAL_PRESSURE + _CAPPED_G0,
        ("libpbMuITotalPressure.so", "libpbCappedRadial.so")),
}


def code_hash(closure: str = "muI") -> str:
    """The continuum engine's hash with this module's source (and the closure's, when it is
    not the engine's): a chute run is stale when any changes."""
    from ..paths import REPO
    return provenance.source_hash([REPO / f for f in CODE_FILES + CLOSURES[closure].sources]) + "+" + \
        provenance.engine_code_hash("continuum")


def stale(rec: RunRecord) -> str:
    """'' when a continuum chute was made by the code checked out now."""
    now = code_hash(rec.extra.get("closure", "muI"))
    return "" if rec.code_hash == now else \
        f"continuum or chute code changed since the run (code hash {rec.code_hash}; now {now})"


def level_name(angle_deg: float, restitution: str = "dem", closure: str = "muI",
               cell_diameters: float = CELL_DIAMETERS) -> str:
    """The run's folder: chute_<angle>deg, with _e_effective for the effective restitution,
    _<closure> for a closure other than the engine's mu(I) and _cells<n> for cells other than
    CELL_DIAMETERS diameters."""
    return (f"chute_{angle_deg:g}deg" + ("" if restitution == "dem" else f"_e_{restitution}")
            + ("" if closure == "muI" else f"_{closure}")
            + ("" if math.isclose(cell_diameters, CELL_DIAMETERS) else f"_cells{cell_diameters:g}"))


def chute_scene(powder: PowderFile, rheology: dict, angle_deg: float, holdup_kg_m2: float,
                packing: float, simulated_time_s: float, restitution: str = "dem",
                cell_diameters: float = CELL_DIAMETERS):
    """The layer as a scene of the continuum: a plane box, gravity rotated by the angle,
    kinetic theory with the DEM's restitution or the effective one (restitution.py), square
    cells cell_diameters across."""
    e = kinetic_restitution(restitution, powder.dem.restitution, powder.dem.sliding_friction)
    d = powder.material.mean_diameter_m
    layer = holdup_kg_m2 / (powder.material.solid_density_kg_m3 * packing)
    cell = cell_diameters * d
    height = math.ceil(HEADROOM * layer / cell) * cell
    width = COLUMNS * cell
    th = math.radians(angle_deg)
    data = {
        "name": f"chute_{powder.name}_{angle_deg:g}deg".replace(".", "p"),   # scene names: [a-z0-9_]
        "description": "a calibration chute of the continuum (powderbench.calibration)",
        "source": f"powders/{powder.name}.toml [chute], the DEM layer's hold-up and packing",
        "measure": ["discharge"],
        "geometry": {"kind": "vibrated_box", "width_m": width, "height_m": height, "depth_m": 10 * d},
        "powder": {"name": powder.name, "solid_density_kg_m3": powder.material.solid_density_kg_m3,
                   "mean_diameter_m": d, "restitution": e,
                   "wall_restitution": powder.dem.wall_restitution,
                   "friction_angle_deg": math.degrees(math.atan(rheology["mu_s"])),
                   "alpha_max": 0.62, "alpha_min_friction": 0.5,
                   "youngs_modulus_Pa": powder.dem.youngs_modulus_Pa,
                   "poisson_ratio": powder.material.poisson_ratio,
                   "rheology": {"closure": "muI", "mu_s": rheology["mu_s"], "mu_2": rheology["mu_2"],
                                "I0": rheology["I0"], "source": rheology.get("source", "")}},
        "gas": {"density_kg_m3": 1.2, "viscosity_Pa_s": 1.8e-5},
        "walls": {"default": {"specularity": BASE_SPECULARITY}},
        "fill": {"mass_kg": holdup_kg_m2 * width * 10 * d, "solids_fraction": packing},
        "operations": {"gravity_m_s2": [0.0, -9.81 * math.cos(th), 0.0],
                       "run_time_s": simulated_time_s},
        "levels": {name: {"simulated_time_s": simulated_time_s, "continuum": {"cell_size_m": cell}}
                   for name in ("smoke", "standard")},
    }
    return parse_scene(data, data["name"])


def _periodic_mesh(scene) -> MeshPlan:
    g = scene.geometry
    cell = scene.levels["standard"].continuum.cell_size_m
    half = g.width_m / 2
    block = Block2D(((-half, 0.0), (half, 0.0), (half, g.height_m), (-half, g.height_m)),
                    (COLUMNS, round(g.height_m / cell)), ("floor", PERIODIC[1], "atmosphere", PERIODIC[0]))
    return MeshPlan([block], "planar", depth_m=g.depth_m)


def _make_cyclic(case: Path, mesh: MeshPlan) -> None:
    """The side patches as one cyclic pair, in the mesh and in every field."""
    d = block_mesh_dict(mesh)
    boundary = []
    for name, entry in d["boundary"]:
        if name in PERIODIC:
            other = PERIODIC[1 - PERIODIC.index(name)]
            entry = {"type": "cyclic", "neighbourPatch": other, "faces": entry["faces"]}
        boundary.append((name, entry))
    d["boundary"] = boundary
    write_dictionary(case / "system/blockMeshDict", d)
    for path in sorted((case / "0").iterdir()):
        if path.is_file():
            f = FoamFile(path)
            with f:
                for name in PERIODIC:
                    f["boundaryField", name] = {"type": "cyclic"}


def _add_layer_velocity(case: Path) -> None:
    f = FoamFile(case / "system/controlDict")
    with f:
        f["functions", "layerVelocity"] = {
            "type": "volFieldValue", "libs": ["fieldFunctionObjects"], "regionType": "all",
            "operation": "weightedVolAverage", "weightField": "alpha.particles",
            "fields": ["U.particles"], "writeFields": False, "writeControl": "timeStep",
            "writeInterval": 1, "log": False}


def _add_slope_force(case: Path, scene, angle_deg: float) -> None:
    """constant/fvOptions: the along-slope gravity on the particles, less the air's
    buoyancy (module docstring), and the library that has it."""
    rho_s, rho_air = scene.powder.solid_density_kg_m3, scene.gas.density_kg_m3
    a = 9.81 * math.sin(math.radians(angle_deg)) * (1.0 - rho_air / rho_s)
    write_dictionary(case / "constant/fvOptions", {"slopeForce": {
        "type": "pbSlopeForce", "selectionMode": "all", "fields": ["U.particles"],
        "acceleration": [a, 0.0, 0.0]}})
    f = FoamFile(case / "system/controlDict")
    with f:
        f["libs"] = [*f["libs"], '"libpbSlopeForce.so"']


def _use_closure(case: Path, closure: str) -> None:
    """constant/turbulenceProperties.particles: the closure's frictional and radial models in
    place of the engine's mu(I) and Sinclair-Jackson (the coefficients stay muICoeffs), and
    its libraries in controlDict."""
    chosen = CLOSURES[closure]
    if not chosen.libraries:
        return
    f = FoamFile(case / "constant/turbulenceProperties.particles")
    with f:
        for key, engine, value in ((("RAS", "kineticTheoryCoeffs", "frictionalStressModel"), "muI",
                                    chosen.frictional),
                                   (("RAS", "kineticTheoryCoeffs", "radialModel"), "SinclairJackson",
                                    chosen.radial)):
            if f[key] != engine:
                raise RuntimeError(f"closure = {closure!r}: the chute's case has {key[-1]} "
                                   f"{f[key]!r}, not {engine}")
            f[key] = value
    c = FoamFile(case / "system/controlDict")
    with c:
        c["libs"] = [*c["libs"], *(f'"{lib}"' for lib in chosen.libraries)]


def library_ready() -> None:
    """Build the chute's fvOption and closures (openfoam/src/, the one build) when missing."""
    import subprocess
    from ..paths import REPO
    if not all((REPO / "build/lib" / n).exists()
               for n in ("libpbSlopeForce.so", *(lib for c in CLOSURES.values() for lib in c.libraries))):
        subprocess.run(["bash", str(REPO / "scripts/build-openfoam.sh")], check=True)


def run_chute(powder: PowderFile, rheology: dict, angle_deg: float, holdup_kg_m2: float,
              packing: float, simulated_time_s: float, window_s: float,
              force: bool = False, restitution: str = "dem", closure: str = "muI",
              cell_diameters: float = CELL_DIAMETERS) -> RunRecord:
    """One continuum chute (reused when done): run.json with its depth-averaged velocity
    over the last window_s, timeseries.csv with the velocity against time."""
    if closure not in CLOSURES:
        raise ValueError(f"closure = {closure!r}: allowed {', '.join(CLOSURES)}")
    scene = chute_scene(powder, rheology, angle_deg, holdup_kg_m2, packing, simulated_time_s,
                        restitution, cell_diameters)
    level_dir = level_name(angle_deg, restitution, closure, cell_diameters)
    out = run_dir(f"calibration/{powder.name}", "continuum", level_dir)
    record = RunRecord(scene=f"calibration/{powder.name}", scene_hash=scene_hash(scene),
                       engine="continuum", engine_version=solver_version(),
                       level=level_dir, code_hash=code_hash(closure), extra={"closure": closure},
                       target_simulated_s=simulated_time_s,
                       models=[c.__dict__ for c in select_models(scene).for_engine("continuum")])
    def same(rec: RunRecord) -> bool:
        return (rec.scene_hash, rec.code_hash) == (record.scene_hash, record.code_hash)
    if (out / "run.json").exists() and not force:
        previous = RunRecord.read(out)
        if previous.complete and same(previous):
            return previous
    archived = None if force else archive.reuse(out, same)
    if archived is not None:
        return archived
    library_ready()
    with supervise.run_lock(out):
        case = out / "case"
        shutil.rmtree(case, ignore_errors=True)
        case.mkdir(parents=True)
        mesh = _periodic_mesh(scene)
        level = scene.levels["standard"]
        spec = CaseSpec(name=scene.name, scene=scene, level=level, selection=select_models(scene),
                        mesh=mesh, end_time_s=simulated_time_s)
        wall0 = time.monotonic()
        record.write(out)
        try:
            write_case(case, spec)
            _make_cyclic(case, mesh)
            _add_layer_velocity(case)
            _add_slope_force(case, scene, angle_deg)
            _use_closure(case, closure)
            run_utility(["blockMesh"], case, "blockMesh")
            top, floor, m0 = plan_fill(case, spec)
            write_fill(case, spec, top, floor)
            run_utility(["setFields"], case, "setFields")
            rc, log, steps, peak = run_solver(case, spec, 1, record.level)
        except RuntimeError as err:
            record.status, record.message = "failed", str(err)
            record.write(out)
            return record
        except KeyboardInterrupt:
            record.status, record.message = "interrupted", "interrupted; the next call runs it again"
            record.write(out)
            raise
        table = outputs.read_table(case, "layerVelocity", "volFieldValue.dat")
        record.wall_s = time.monotonic() - wall0
        record.cpu_s = _cpu(case, record.wall_s)
        record.cells = mesh.cell_count()
        record.steps = steps
        record.peak_memory_MiB = peak
        if rc != 0 or table.empty:
            record.status, record.message = "failed", fatal_message(log) or "no layerVelocity table"
            record.write(out)
            return record
        solids = outputs.read_table(case, "solidsVolume", "volFieldValue.dat")
        series = pd.DataFrame({"t_s": table["t"], "mean_velocity_m_s": table[1]})
        series["mass_in_domain_kg"] = np.interp(series.t_s, solids["t"], solids[1]) * \
            powder.material.solid_density_kg_m3 if not solids.empty else math.nan
        write_timeseries(out, series)
        late = series[series.t_s >= series.t_s.iloc[-1] - window_s]
        record.simulated_s = float(series.t_s.iloc[-1])
        record.extra = {"angle_deg": angle_deg, "holdup_kg_m2": holdup_kg_m2, "packing": packing,
                        "closure": closure, "cell_diameters": cell_diameters,
                        "restitution_choice": restitution, "kinetic_restitution": scene.powder.restitution,
                        "fill_top_m": top, "initial_mass_kg": m0, "rheology": rheology,
                        "mean_velocity_m_s": float(late.mean_velocity_m_s.mean()),
                        "mass_balance_error": float(abs(series.mass_in_domain_kg.iloc[-1] - m0) / m0),
                        "window_s": window_s,
                        "relative_change_over_window": _change(late, window_s)}
        record.status = "complete"
        record.write(out)
        return record


def _change(late: pd.DataFrame, window_s: float) -> float:
    mean = float(late.mean_velocity_m_s.mean())
    if len(late) < 3 or mean == 0:
        return math.nan
    return float(np.polyfit(late.t_s, late.mean_velocity_m_s, 1)[0]) * window_s / mean


def _cpu(case: Path, wall_s: float) -> float:
    """The solver's own ExecutionTime (its last line in the log), else the wall time."""
    import re
    log = case / "log.twoPhaseEulerFoam"
    found = re.findall(r"ExecutionTime = (\S+) s", log.read_text(errors="replace")) if log.exists() else []
    return float(found[-1]) if found else wall_s
