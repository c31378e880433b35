"""Scene + level + model selection -> a complete twoPhaseEulerFoam case directory.

Only the sub-models the selection turns on are written into the case; everything else
is the stock v1912 kinetic-theory set-up of the paper (section 2) and of OpenFOAM's
fluidisedBed tutorial (targets.md: the values the paper leaves out).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

from foamlib import FoamFieldFile, FoamFile

from ..runs.measures import bed_slice_thickness_m
from ..scenes.schema import Level, Scene
from ..scenes.selection import ModelSelection
from .mesh import OPEN_PATCHES, MeshPlan, block_mesh_dict

LIBRARY = '"libpowderbenchGranular.so"'
AIR_MOLAR_MASS_KG_KMOL = 28.9
UNIVERSAL_GAS_CONSTANT_J_KMOL_K = 8314.46
# Stock kinetic-theory values the paper does not give (targets.md, fluidisedBed tutorial)
FRICTION_FR, FRICTION_ETA, FRICTION_P, ALPHA_DELTA_MIN = 0.05, 2, 5, 0.05
# notes/openfoam.md: at an orifice the frictional viscosity jumps to maxNut once alpha
# passes alphaMinFriction; 1000 m2/s (stock) crashed the Hall funnel, 0.1 ran.
MAX_NUT_M2_S = 0.1
THETA_FLOOR_M2_S2 = 1e-8   # inflow value of Theta at open boundaries (kineticTheory bounds >= 0)
# maxCo and the step cap without vibration are the level's ([levels.X.continuum]
# max_courant, max_time_step_s: by default 0.3 and 2e-4 s, the fluidisedBed tutorial's
# step, also the funnel's mean step, notes/openfoam.md)
#: bed-profile samples per vibration cycle, and steps per sample under vibration: the
#: cap is a whole fraction of the sample interval, so adjustableRunTime never stretches
#: or splits steps to land on a sample (48 steps per cycle, >= the 40 the paper's runs had)
SAMPLES_PER_CYCLE = 16
STEPS_PER_SAMPLE = 3
#: the controlDict function that ends a run once the domain has drained (write_drain_stop)
DRAIN_STOP = "stopWhenDrained"


@dataclass
class CaseSpec:
    """Everything that varies between the cases of one scene (its variants)."""
    name: str
    scene: Scene
    level: Level
    selection: ModelSelection
    mesh: MeshPlan
    vibration_model: str | None = None     # "wall_heat_flux" or "sinusoidal_gravity"
    end_time_s: float = 0.0
    hopper_floor_m: float = 0.0           # the orifice plane: the fill rests above it
    mpi_ranks: int = 1
    warnings: list[str] = field(default_factory=list)

    @property
    def open_patches(self) -> list[str]:
        return [p for p in self.mesh.patches() if p in OPEN_PATCHES]

    @property
    def wall_patches(self) -> list[str]:
        return [p for p in self.mesh.patches() if p not in OPEN_PATCHES + ("front", "back", "symmetry")]

    def vibration_on(self, wall: str):
        for v in self.scene.operations.vibration:
            if v.wall == wall and v.frequency_Hz > 0 and v.amplitude_m > 0:
                return v
        return None

    def _frequencies_Hz(self) -> list[float]:
        return [v.frequency_Hz for v in self.scene.operations.vibration if v.frequency_Hz > 0]

    def max_delta_t_s(self) -> float:
        return min([self.level.continuum.max_time_step_s]
                   + [1.0 / (SAMPLES_PER_CYCLE * STEPS_PER_SAMPLE * f)
                                      for f in self._frequencies_Hz()])

    def sample_interval_s(self) -> float:
        """Output interval of the bed profile: SAMPLES_PER_CYCLE per vibration cycle."""
        return min([1.0 / (SAMPLES_PER_CYCLE * f) for f in self._frequencies_Hz()]
                   + [self.end_time_s / 50.0])


def _tokens(value):
    """'Gauss limitedLinear 1' -> ('Gauss', 'limitedLinear', 1): foamlib writes a multi-word
    entry from a tuple of tokens."""
    if isinstance(value, dict):
        return {k: _tokens(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_tokens(v) for v in value]
    if isinstance(value, tuple):
        return tuple(_tokens(v) for v in value)
    if isinstance(value, str) and " " in value and not value.startswith('"'):
        return tuple(_number(t) for t in value.split())
    return value


def _number(token: str):
    try:
        return int(token)
    except ValueError:
        try:
            return float(token)
        except ValueError:
            return token


def write_dictionary(path: Path, entries: dict) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    f = FoamFile(path)
    with f:
        for key, value in entries.items():
            f[key] = _tokens(value)


def _field(path: Path, dims: list[int], internal, boundary: dict) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    f = FoamFieldFile(path)
    with f:
        f.dimensions = dims
        f.internal_field = internal
        f.boundary_field = boundary


def _side_patches(spec: CaseSpec) -> dict:
    if spec.mesh.mode == "3d":  # no front/back in 3D; a half domain has a symmetry plane
        return {p: {"type": "symmetry"} for p in spec.mesh.patches() if p == "symmetry"}
    kind = "empty" if spec.mesh.mode == "planar" else "wedge"
    return {"front": {"type": kind}, "back": {"type": kind}}


def _specularity(spec: CaseSpec, wall: str) -> float:
    walls = spec.scene.walls
    chosen = walls.get(wall, walls.get("default"))
    if chosen is None:
        raise ValueError(f"walls.{wall}.specularity (1, in (0, 1]) is needed by the continuum "
                         "Johnson-Jackson walls; give walls.default or walls." + wall)
    return chosen.specularity


def _boundaries(spec: CaseSpec, wall_bc, open_bc) -> dict:
    out = {w: wall_bc(w) for w in spec.wall_patches}
    out.update({p: open_bc(p) for p in spec.open_patches})
    out.update(_side_patches(spec))
    return out


def gas_temperature_K(spec: CaseSpec) -> float:
    """Isothermal perfect gas at the scene's density and pressure: T = p M / (R rho)."""
    gas = spec.scene.gas
    return gas.pressure_Pa * AIR_MOLAR_MASS_KG_KMOL / (UNIVERSAL_GAS_CONSTANT_J_KMOL_K * gas.density_kg_m3)


def write_fields(case: Path, spec: CaseSpec) -> None:
    p0 = spec.scene.gas.pressure_Pa
    T = gas_temperature_K(spec)
    zero = [0.0, 0.0, 0.0]
    powder = spec.scene.powder
    zero_grad = {"type": "zeroGradient"}

    _field(case / "0/alpha.particles", [0, 0, 0, 0, 0, 0, 0], 0.0, _boundaries(
        spec, lambda w: zero_grad,
        lambda p: {"type": "inletOutlet", "phi": "phi.particles", "inletValue": 0.0, "value": 0.0}))
    _field(case / "0/alpha.air", [0, 0, 0, 0, 0, 0, 0], 1.0, _boundaries(
        spec, lambda w: zero_grad,
        lambda p: {"type": "inletOutlet", "phi": "phi.air", "inletValue": 1.0, "value": 1.0}))

    def particle_wall(w):
        bc = {"type": "pbJohnsonJacksonParticleSlip",
              "specularityCoefficient": _specularity(spec, w), "value": zero}
        if spec.selection.is_active("wall_friction", "continuum"):
            bc["wallFrictionAngle"] = powder.wall_friction_angle_deg
        return bc
    _field(case / "0/U.particles", [0, 1, -1, 0, 0, 0, 0], zero, _boundaries(
        spec, particle_wall,
        lambda p: {"type": "inletOutlet", "phi": "phi.particles", "inletValue": zero, "value": zero}))
    _field(case / "0/U.air", [0, 1, -1, 0, 0, 0, 0], zero, _boundaries(
        spec, lambda w: {"type": "noSlip"},
        lambda p: {"type": "pressureInletOutletVelocity", "phi": "phi.air", "value": zero}))

    def theta_wall(w):
        bc = {"restitutionCoefficient": powder.wall_restitution,
              "specularityCoefficient": _specularity(spec, w), "value": THETA_FLOOR_M2_S2}
        v = spec.vibration_on(w)
        heated = v is not None and spec.vibration_model == "wall_heat_flux"
        # One Johnson-Jackson form on every wall: the dissipation with rho_p (stock's lacks
        # it, its coefficient is in m2/kg, not 1/m); a still wall is the same condition at
        # zero amplitude (openfoam/README.md)
        return {"type": "pbVibratingWallParticleTheta", **bc,
                "frequency": v.frequency_Hz if heated else 0.0,
                "amplitude": v.amplitude_m if heated else 0.0,
                "dissipation": "consistent"}
    _field(case / "0/Theta.particles", [0, 2, -2, 0, 0, 0, 0], THETA_FLOOR_M2_S2, _boundaries(
        spec, theta_wall,
        lambda p: {"type": "inletOutlet", "phi": "phi.particles",
                   "inletValue": THETA_FLOOR_M2_S2, "value": THETA_FLOOR_M2_S2}))

    for phase in ("particles", "air"):
        _field(case / f"0/T.{phase}", [0, 0, 0, 1, 0, 0, 0], T, _boundaries(
            spec, lambda w: zero_grad,
            lambda p, ph=phase: {"type": "inletOutlet", "phi": f"phi.{ph}",
                                 "inletValue": T, "value": T}))
        for name, dims in ((f"nut.{phase}", [0, 2, -1, 0, 0, 0, 0]),
                           (f"alphat.{phase}", [1, -1, -1, 0, 0, 0, 0])):
            _field(case / f"0/{name}", dims, 0.0, _boundaries(
                spec, lambda w: {"type": "calculated", "value": 0.0},
                lambda p: {"type": "calculated", "value": 0.0}))

    _field(case / "0/p", [1, -1, -2, 0, 0, 0, 0], p0, _boundaries(
        spec, lambda w: {"type": "calculated", "value": p0},
        lambda p: {"type": "calculated", "value": p0}))
    _field(case / "0/p_rgh", [1, -1, -2, 0, 0, 0, 0], p0, _boundaries(
        spec, lambda w: {"type": "fixedFluxPressure", "value": p0},
        lambda p: {"type": "prghPressure", "p": ("uniform", p0), "value": p0}))


def write_constant(case: Path, spec: CaseSpec) -> None:
    scene, powder, gas = spec.scene, spec.scene.powder, spec.scene.gas
    write_dictionary(case / "constant/g", {"dimensions": [0, 1, -2, 0, 0, 0, 0],
                                 "value": list(scene.operations.gravity_m_s2)})
    write_dictionary(case / "constant/phaseProperties", {
        "phases": ["particles", "air"],
        "particles": {"residualAlpha": 1e-6, "diameterModel": "constant",
                      "constantCoeffs": {"d": powder.mean_diameter_m}, "alphaMax": powder.alpha_max},
        "air": {"residualAlpha": 0, "diameterModel": "constant", "constantCoeffs": {"d": 1}},
        "blending": {"default": {"type": "none", "continuousPhase": "air"}},
        "sigma": [["particles", "and", "air"], 0],
        "aspectRatio": [], "virtualMass": [], "lift": [], "phaseTransfer": [],
        "wallLubrication": [], "turbulentDispersion": [],
        "drag": [["particles", "in", "air"], {"type": "GidaspowErgunWenYu", "residualRe": 1e-3,
                                               "swarmCorrection": {"type": "none"}}],
        "heatTransfer": [["particles", "in", "air"], {"type": "RanzMarshall", "residualAlpha": 1e-3}],
        "pMin": 1e4,
    })
    thermo = {"type": "heRhoThermo", "mixture": "pureMixture", "transport": "const",
              "thermo": "hConst", "specie": "specie", "energy": "sensibleInternalEnergy"}
    write_dictionary(case / "constant/thermophysicalProperties.particles", {
        "thermoType": {**thermo, "equationOfState": "rhoConst"},
        "mixture": {"specie": {"molWeight": 100}, "equationOfState": {"rho": powder.solid_density_kg_m3},
                    "thermodynamics": {"Cp": 6000, "Hf": 0}, "transport": {"mu": 0, "Pr": 1}}})
    # Air of constant density (the scene's): the air's pressure varies by tens of Pa in
    # these scenes (0.01% of its density), and as a perfect gas its energy equation cooled
    # dilute cells next to the powder to 217 K where nothing cools air (max |U_air| 2 m/s,
    # p within 17 Pa), changing its density and drag; rhoConst decouples the energy
    # equation from the flow.
    write_dictionary(case / "constant/thermophysicalProperties.air", {
        "thermoType": {**thermo, "equationOfState": "rhoConst"},
        "mixture": {"specie": {"molWeight": AIR_MOLAR_MASS_KG_KMOL},
                    "equationOfState": {"rho": gas.density_kg_m3},
                    "thermodynamics": {"Cp": 1007, "Hf": 0},
                    "transport": {"mu": gas.viscosity_Pa_s, "Pr": 0.7}}})
    motion = gravity_motion(spec)
    if motion is not None:
        write_dictionary(case / "constant/gravityMotion", motion)
    # The Theta part of the particle-pressure gradient, P grad(Theta), which v1912 leaves
    # out (openfoam/solver/twoPhaseEulerFoam/granularTemperaturePressure.H), in every case
    write_dictionary(case / "constant/granularPressureGradient",
           {"thetaGradient": True, "particlePhase": "particles",
            "alphaDense": spec.level.continuum.theta_gradient_dilute_alpha})
    write_dictionary(case / "constant/turbulenceProperties.air", {"simulationType": "laminar"})
    write_dictionary(case / "constant/turbulenceProperties.particles", {
        "simulationType": "RAS",
        "RAS": {"RASModel": "kineticTheory", "turbulence": True, "printCoeffs": True,
                "kineticTheoryCoeffs": kinetic_theory_coeffs(spec),
                "phasePressureCoeffs": {"preAlphaExp": 500, "expMax": 1000,
                                        "alphaMax": powder.alpha_max, "g0": 1000}}})


def gravity_motion(spec: CaseSpec) -> dict | None:
    """constant/gravityMotion of the project's solver (openfoam/solver/twoPhaseEulerFoam/
    gravityMotion.H), or None for constant gravity (the stock behaviour)."""
    if spec.vibration_model == "sinusoidal_gravity":
        shaken = [v for v in spec.scene.operations.vibration if v.frequency_Hz > 0 and v.amplitude_m > 0]
        v = shaken[0]
        if len(shaken) > 1:
            spec.warnings.append("sinusoidal gravity represents one vibration only: "
                                 f"'{v.wall}' at {v.frequency_Hz} Hz")
        return {"type": "sinusoidal", "frequency": v.frequency_Hz, "amplitude": v.amplitude_m}
    m = spec.scene.operations.manipulation
    if spec.selection.is_active("precessing_gravity") or spec.selection.is_active("centrifugal"):
        return {"type": "precessing", "halfAngle": m.precession_half_angle_deg,
                "omega": m.precession_rate_rad_s, "axis": list(m.axis),
                "centrifugal": spec.selection.is_active("centrifugal"),
                "particlePhase": "particles", "origin": list(m.origin_m),
                "rotationAxis": list(m.axis)}
    return None


def kinetic_theory_coeffs(spec: CaseSpec) -> dict:
    powder = spec.scene.powder
    model = next(c for c in spec.selection.choices if c.name == "friction").key
    coeffs = {"Fr": FRICTION_FR, "eta": FRICTION_ETA, "p": FRICTION_P,
              "phi": powder.friction_angle_deg, "alphaDeltaMin": ALPHA_DELTA_MIN}
    if model == "muI":
        r = powder.rheology
        coeffs.update({"muS": r.mu_s, "mu2": r.mu_2, "I0": r.I0})
    friction = {"frictionalStressModel": model, f"{model}Coeffs": coeffs}
    if spec.selection.is_active("cohesion", "continuum"):
        # the library's `cohesive` decorator adds Eq 25-27 to the wrapped friction model
        cohesion = powder.cohesion
        if cohesion.interparticle_force_N is None:
            raise ValueError("powder.cohesion.interparticle_force_N (N, > 0) is required when "
                             "cohesion is on: Eq 25 needs F_ip")
        friction = {"frictionalStressModel": "cohesive",
                    "cohesiveCoeffs": {**friction, "C0": cohesion.c0,
                                       "Fip": cohesion.interparticle_force_N}}
    return {"equilibrium": False, "e": powder.restitution, "alphaMax": powder.alpha_max,
            "alphaMinFriction": powder.alpha_min_friction, "residualAlpha": 1e-4,
            "maxNut": MAX_NUT_M2_S,
            "viscosityModel": "Gidaspow", "conductivityModel": "Gidaspow",
            "granularPressureModel": "Lun", "radialModel": "SinclairJackson", **friction}


def _slices(spec: CaseSpec) -> list[tuple[float, float]]:
    """(bottom, top) heights of the bed-profile slices (runs/measures.py definition)."""
    thickness = bed_slice_thickness_m(spec.level.continuum.cell_size_m, spec.scene.powder.mean_diameter_m)
    top = getattr(spec.scene.geometry, "height_m", None) or spec.scene.geometry.total_height_m
    n = math.ceil(top / thickness - 1e-9)
    return [(i * thickness, min(top, (i + 1) * thickness)) for i in range(n)]


def write_system(case: Path, spec: CaseSpec) -> None:
    write_dictionary(case / "system/blockMeshDict", block_mesh_dict(spec.mesh))
    functions = {
        "solidsVolume": {"type": "volFieldValue", "libs": ["fieldFunctionObjects"],
                         "regionType": "all", "operation": "volIntegrate",
                         "fields": ["alpha.particles"], "writeFields": False,
                         "writeControl": "timeStep", "writeInterval": 1, "log": False},
        "alphaBounds": {"type": "fieldMinMax", "libs": ["fieldFunctionObjects"],
                        "fields": ["alpha.particles", "Theta.particles"], "mode": "magnitude",
                        "writeControl": "timeStep", "writeInterval": 1, "log": False},
    }
    for patch in spec.open_patches:
        functions[f"solidsFlux_{patch}"] = {
            "type": "surfaceFieldValue", "libs": ["fieldFunctionObjects"], "regionType": "patch",
            "name": patch, "operation": "sum", "fields": ["alphaRhoPhi.particles"],
            "writeFields": False, "surfaceFormat": "none",
            "writeControl": "timeStep", "writeInterval": 1, "log": False}
    if spec.hopper_floor_m > 0:
        # mass above the orifice plane: the discharge measure shared with DEM, free of the
        # time the jet takes to cross the receiving region below
        functions["solidsVolumeHopper"] = {**functions["solidsVolume"], "regionType": "cellZone",
                                           "name": "hopper"}
    if "bed_height" in spec.scene.measure:
        for i, _ in enumerate(_slices(spec)):
            functions[f"slice{i:03d}"] = {
                "type": "volFieldValue", "libs": ["fieldFunctionObjects"],
                "regionType": "cellZone", "name": f"slice{i:03d}", "operation": "volAverage",
                "fields": ["alpha.particles"], "writeFields": False,
                "writeControl": "adjustableRunTime", "writeInterval": spec.sample_interval_s(),
                "log": False}
    write_dictionary(case / "system/controlDict", {
        "application": "twoPhaseEulerFoam", "libs": [LIBRARY],
        "startFrom": "latestTime", "startTime": 0, "stopAt": "endTime",
        "endTime": spec.end_time_s, "deltaT": 1e-5,
        "writeControl": "adjustableRunTime", "writeInterval": spec.end_time_s / 4,
        "purgeWrite": 0, "writeFormat": "binary", "writePrecision": 10,
        "writeCompression": False, "timeFormat": "general", "timePrecision": 10,
        "runTimeModifiable": False, "adjustTimeStep": True,
        "maxCo": spec.level.continuum.max_courant,
        "maxDeltaT": spec.max_delta_t_s(), "functions": functions})
    write_dictionary(case / "system/fvSchemes", FV_SCHEMES)
    write_dictionary(case / "system/fvSolution", fv_solution(spec.level))
    write_dictionary(case / "system/decomposeParDict", decomposition(spec))
    big = 10.0
    actions = []
    if spec.hopper_floor_m > 0:
        actions.append({"name": "hopper", "type": "cellZoneSet", "action": "new", "source": "boxToCell",
                        "box": ([-big, spec.hopper_floor_m, -big], [big, big, big])})
    if "bed_height" in spec.scene.measure:
        actions += [{"name": f"slice{i:03d}", "type": "cellZoneSet", "action": "new",
                     "source": "boxToCell", "box": ([-big, lo, -big], [big, hi, big])}
                    for i, (lo, hi) in enumerate(_slices(spec))]
    if actions:
        write_dictionary(case / "system/topoSetDict", {"actions": actions})


def write_fill(case: Path, spec: CaseSpec, fill_top_m: float, fill_bottom_m: float) -> None:
    alpha = spec.scene.fill.solids_fraction
    big = 10.0
    write_dictionary(case / "system/setFieldsDict", {
        "defaultFieldValues": ["volScalarFieldValue", "alpha.particles", 0.0,
                               "volScalarFieldValue", "alpha.air", 1.0],
        "regions": ["boxToCell", {"box": ([-big, fill_bottom_m, -big], [big, fill_top_m, big]),
                                  "fieldValues": ["volScalarFieldValue", "alpha.particles", alpha,
                                                  "volScalarFieldValue", "alpha.air", 1.0 - alpha]}]})


def write_drain_stop(case: Path, spec: CaseSpec, initial_mass_kg: float) -> None:
    """With level.stop_at_mass_fraction set, OpenFOAM's runTimeControl ends the run (and
    writes the fields) once the solids volume of the whole domain (the solidsVolume
    function object) falls below that share of the fill's."""
    fraction = spec.level.stop_at_mass_fraction
    if fraction is None:
        return
    volume = fraction * initial_mass_kg / (spec.scene.powder.solid_density_kg_m3 * spec.mesh.volume_factor)
    f = FoamFile(case / "system/controlDict")
    with f:
        f["functions", DRAIN_STOP] = _tokens({
            "type": "runTimeControl", "libs": ["utilityFunctionObjects"],
            "conditions": {"drained": {"type": "minMax", "functionObject": "solidsVolume",
                                       "fields": ["volIntegrate(alpha.particles)"],
                                       "mode": "minimum", "value": volume}},
            "satisfiedAction": "end"})


def decomposition(spec: CaseSpec) -> dict:
    """decomposeParDict for spec.mpi_ranks: hierarchical slabs across the mesh's longest
    extent (Debian's scotch is a stub, notes/openfoam.md; the meshes are one cell deep in
    z, so z is never cut)."""
    mesh_dict = spec.mesh.block_mesh_dict() if hasattr(spec.mesh, "block_mesh_dict") \
        else block_mesh_dict(spec.mesh)
    xs = [v[0] for v in mesh_dict["vertices"]]
    ys = [v[1] for v in mesh_dict["vertices"]]
    n = max(1, spec.mpi_ranks)
    along_x = max(xs) - min(xs) >= max(ys) - min(ys)
    return {"numberOfSubdomains": n, "method": "hierarchical",
            "coeffs": {"n": [n, 1, 1] if along_x else [1, n, 1], "order": "xyz"}}


def write_case(case: Path, spec: CaseSpec) -> None:
    write_constant(case, spec)
    write_fields(case, spec)
    write_system(case, spec)
    # ParaView's OpenFOAM reader opens a case through an empty <name>.foam file
    (case / "case.foam").touch()


# Schemes and solvers of the fluidisedBed tutorial, with upwind alpha start-up guarded by
# vanLeer (notes: high-order alpha schemes diverge in some starts).
FV_SCHEMES = {
    "ddtSchemes": {"default": "Euler"},
    "gradSchemes": {"default": "Gauss linear"},
    "divSchemes": {
        # Gauss linear for the stress terms (whatever their generated names), bounded
        # schemes for every convection term as in the fluidisedBed tutorial.
        "default": "Gauss linear",
        '"div\\(phi,alpha.*\\)"': "Gauss vanLeer",
        '"div\\(phir,alpha.*\\)"': "Gauss vanLeer",
        '"div\\(alphaRhoPhi.*,U.*\\)"': "Gauss limitedLinearV 1",
        '"div\\(phi.*,U.*\\)"': "Gauss limitedLinearV 1",
        '"div\\(alphaRhoPhi.*,(h|e).*\\)"': "Gauss limitedLinear 1",
        '"div\\(alphaRhoPhi.*,K.*\\)"': "Gauss limitedLinear 1",
        '"div\\(alphaPhi.*,p\\)"': "Gauss limitedLinear 1",
        "div(alphaRhoPhi.particles,Theta.particles)": "Gauss limitedLinear 1",
    },
    "laplacianSchemes": {"default": "Gauss linear corrected", "bounded": "Gauss linear corrected"},
    "interpolationSchemes": {"default": "linear"},
    "snGradSchemes": {"default": "corrected", "bounded": "corrected"},
}

def fv_solution(level: Level) -> dict:
    """fvSolution of one case, built from its level: the fluidisedBed tutorial's solvers
    and PIMPLE loop, with the p_rgh / p_rghFinal tolerance and nOuterCorrectors of
    [levels.X.continuum] (pressure_tolerance, outer_correctors)."""
    c = level.continuum
    pressure = {"solver": "GAMG", "smoother": "DIC", "tolerance": c.pressure_tolerance,
                "relTol": 0}
    return {
        "solvers": {
            '"alpha.*"': {"nAlphaCorr": 1, "nAlphaSubCycles": 2, "smoothLimiter": 0.1,
                          "implicitPhasePressure": True, "solver": "smoothSolver",
                          "smoother": "symGaussSeidel", "tolerance": 1e-9, "relTol": 0,
                          "minIter": 1},
            "p_rgh": pressure,
            "p_rghFinal": dict(pressure),
            '"U.*"': {"solver": "smoothSolver", "smoother": "symGaussSeidel", "tolerance": 1e-5,
                      "relTol": 0, "minIter": 1},
            '"(h|e).*"': {"solver": "smoothSolver", "smoother": "symGaussSeidel",
                          "tolerance": 1e-6, "relTol": 0, "minIter": 1},
            '"Theta.*"': {"solver": "smoothSolver", "smoother": "symGaussSeidel",
                          "tolerance": 1e-6, "relTol": 0, "minIter": 1},
        },
        "PIMPLE": {"nOuterCorrectors": c.outer_correctors, "nCorrectors": 1,
                   "nNonOrthogonalCorrectors": 0},
        "relaxationFactors": {"equations": {'".*"': 1}},
    }
