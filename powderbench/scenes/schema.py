"""The scene schema: one physical problem in SI units, with nothing about any engine.

Field-level ranges are declared with units (quantities.py) and enforced by pydantic;
checks that relate several fields (packing limits in order, an orifice wider than the
particles, a vibration with an amplitude) live in checks.py so that every problem of a
scene is reported at once, each with field, value, allowed range and unit.
"""
from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal, Union

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from .geometry import ConicalFunnel, SlotHopper, VibratedBox, WavyDuct
from .quantities import Count, Real, fraction, positive, quantity


class _Strict(BaseModel):
    # Unknown keys are errors (with the nearest valid name), never silently ignored.
    model_config = ConfigDict(extra="forbid", frozen=True)


class Cohesion(_Strict):
    mode: Literal["auto", "on", "off"] = Field(
        "auto", description="auto: on for Geldart A and C powders, off for B and D")
    c0: Real = quantity("1", "factor C0 of the cohesive pressure, paper Eq 25", default=7.5, ge=0)
    interparticle_force_N: Real | None = quantity(
        "N", "inter-particle cohesion force F_ip of Eq 25", default=None, gt=0)
    energy_density_J_m3: Real | None = quantity(
        "J/m3", "cohesion energy density for DEM (LIGGGHTS sjkr)", default=None, ge=0)


FRICTIONAL_CLOSURES = ("JohnsonJacksonSchaeffer", "SrivastavaSundaresan", "muI")


class Rheology(_Strict):
    """How the continuum closes the dense (frictional) stress and the wall; the DEM
    resolves contacts and needs none of it."""
    closure: Literal["auto", "JohnsonJacksonSchaeffer", "SrivastavaSundaresan", "muI"] = Field(
        "auto", description="frictional closure by name; auto: the paper's choice "
                            "(Srivastava-Sundaresan where vibration meets fine powder or "
                            ">= 40 Hz, JohnsonJacksonSchaeffer otherwise)")
    wall_friction: Literal["auto", "on", "off"] = Field(
        "auto", description="Coulomb part of the Johnson-Jackson wall (N_f tan delta); "
                            "auto: on where powder.wall_friction_angle_deg is given")
    mu_s: Real | None = quantity("1", "mu(I) static friction coefficient", default=None, gt=0)
    mu_2: Real | None = quantity("1", "mu(I) limiting friction coefficient", default=None, gt=0)
    I0: Real | None = quantity("1", "mu(I) inertial-number constant", default=None, gt=0)
    source: str = Field("", description="where the mu(I) values come from")


class Powder(_Strict):
    name: str
    solid_density_kg_m3: Real = positive("kg/m3", "density of the solid material")
    mean_diameter_m: Real = positive("m", "mean (Sauter) particle diameter")
    restitution: Real = fraction("particle-particle restitution coefficient", inclusive_upper=True)
    wall_restitution: Real = fraction("particle-wall restitution coefficient",
                                       default=0.8, inclusive_upper=True)
    friction_angle_deg: Real = quantity("deg", "internal friction angle", gt=0, lt=90)
    wall_friction_angle_deg: Real | None = quantity(
        "deg", "wall friction angle; the internal angle when absent", default=None, gt=0, lt=90)
    alpha_max: Real = fraction("random close packing limit of the solids fraction")
    alpha_min_friction: Real = fraction("solids fraction above which friction acts")
    youngs_modulus_Pa: Real = positive("Pa", "Young's modulus of the solid", default=2.0e11)
    poisson_ratio: Real = quantity("1", "Poisson's ratio of the solid", default=0.3, gt=0, lt=0.5)
    cohesion: Cohesion = Cohesion()
    rheology: Rheology = Rheology()
    calibrated: str | None = Field(
        None, description="a calibrated powder (powders/calibrated/<name>.toml, written by "
                          "`powderbench calibrate <name>`): its mu(I) and wall friction angle")

    @model_validator(mode="before")
    @classmethod
    def _take_calibration(cls, data):
        """A powder naming a calibration takes its mu(I) closure and wall friction angle;
        giving them as well would leave two answers, so that is refused."""
        if not isinstance(data, dict) or not data.get("calibrated"):
            return data
        name = data["calibrated"]
        if not (CALIBRATED_DIR / f"{name}.toml").exists():
            return data          # the field's own check names the missing file
        taken = calibrated_values(name)
        # a value the scene leaves at its default (as a --set variant's dump carries it) is unset
        unset = {"rheology": (None, Rheology().model_dump(mode="json")), "wall_friction_angle_deg": (None,)}
        clash = [k for k in taken if data.get(k) not in unset[k] + (taken[k],)]
        if clash:
            raise ValueError(f"calibrated = '{name}' sets {' and '.join(clash)}; give them in "
                             "the scene or by the calibration, not both")
        return {**data, **taken}

    @field_validator("calibrated")
    @classmethod
    def _calibration_exists(cls, name):
        if name is not None and not (CALIBRATED_DIR / f"{name}.toml").exists():
            raise ValueError(f"no powders/calibrated/{name}.toml; make it with "
                             f"`powderbench calibrate {name}`")
        return name


#: where `powderbench calibrate` writes calibrated powders
CALIBRATED_DIR = Path(__file__).resolve().parents[2] / "powders" / "calibrated"


def calibrated_values(name: str) -> dict:
    """The scene fields a calibrated powder sets: powder.rheology (mu(I)) and
    powder.wall_friction_angle_deg, from powders/calibrated/<name>.toml."""
    import tomllib
    path = CALIBRATED_DIR / f"{name}.toml"
    if not path.exists():
        raise ValueError(f"calibrated = '{name}': no powders/calibrated/{name}.toml; make it "
                         f"with `powderbench calibrate {name}`")
    cal = tomllib.loads(path.read_text())
    out = {}
    r = cal.get("rheology")
    if r:
        out["rheology"] = {"closure": "muI", "mu_s": r["mu_s"], "mu_2": r["mu_2"], "I0": r["I0"],
                           "source": r.get("source", f"powders/calibrated/{name}.toml")}
    w = cal.get("wall")
    if w:
        out["wall_friction_angle_deg"] = w["friction_angle_deg"]
    if not out:
        raise ValueError(f"calibrated = '{name}': powders/calibrated/{name}.toml has neither a "
                         "fitted mu(I) nor a wall friction angle (see its comments)")
    return out


class Gas(_Strict):
    density_kg_m3: Real = positive("kg/m3", "gas density", default=1.2)
    viscosity_Pa_s: Real = positive("Pa s", "gas dynamic viscosity", default=1.8e-5)
    pressure_Pa: Real = positive("Pa", "ambient pressure", default=1.0e5)


class Wall(_Strict):
    specularity: Real = fraction("Johnson-Jackson specularity coefficient", inclusive_upper=True)


class Fill(_Strict):
    mass_kg: Real | None = quantity("kg", "mass of powder filled in", default=None, gt=0)
    height_m: Real | None = quantity("m", "height of the settled fill", default=None, gt=0)
    solids_fraction: Real = fraction("solids fraction of the settled fill", default=0.55)


class Vibration(_Strict):
    wall: str
    frequency_Hz: Real = quantity("Hz", "vibration frequency", default=0.0, ge=0)
    amplitude_m: Real = quantity("m", "vibration displacement amplitude", default=0.0, ge=0)
    models: tuple[Literal["wall_heat_flux", "sinusoidal_gravity"], ...] = Field(
        ("wall_heat_flux",),
        description="continuum representations to run: the pseudo-heat-flux wall (Eq 28-30) "
                    "and/or the sinusoidal gravity (Eq 31)")


class Manipulation(_Strict):
    precession_half_angle_deg: Real = quantity(
        "deg", "half-angle of the cone gravity precesses on, Eq 34-37", default=0.0, ge=0, lt=90)
    precession_rate_rad_s: Real = quantity("rad/s", "precession rate omega", default=0.0, ge=0)
    axis: tuple[Real, Real, Real] = quantity("1", "axis gravity precesses about",
                                             default=(0.0, 1.0, 0.0))
    origin_m: tuple[Real, Real, Real] = quantity("m", "origin of the precession",
                                                 default=(0.0, 0.0, 0.0))


class Operations(_Strict):
    gravity_m_s2: tuple[Real, Real, Real] = quantity("m/s2", "gravity vector",
                                                     default=(0.0, -9.81, 0.0))
    run_time_s: Real = positive("s", "simulated time of a full run")
    vibration: tuple[Vibration, ...] = ()
    manipulation: Manipulation | None = None


class ContinuumLevel(_Strict):
    """The continuum's resolution and solver settings of one level ([levels.X.continuum])."""

    cell_size_m: Real = positive("m", "continuum mesh spacing")
    theta_gradient_dilute_alpha: Real = quantity(
        "1", "solids fraction below which the -P grad(Theta) force fades out "
        "(to 0 at half of it)", default=0.1, gt=0, lt=0.5)
    # above 0.6 the mass balance fails: the Hall funnel (5 g, to 20% drained) loses 1.0e-3
    # of its mass at 0.75 and 3.9e-2 at 1.0, against 4e-5 at 0.3-0.6 (c_courant_at_limit)
    max_courant: Real = quantity("1", "largest Courant number of the adaptive time step "
                                  "(controlDict maxCo)", default=0.3, gt=0, le=0.6)
    max_time_step_s: Real = positive(
        "s", "time step cap without vibration (controlDict maxDeltaT); with vibration the "
        "cap is also at most 1/(48 f)", default=2e-4)
    pressure_tolerance: Real = quantity(
        "1", "p_rgh and p_rghFinal solver tolerance (fvSolution)", default=1e-8, gt=0, lt=1)
    outer_correctors: Count = quantity("1", "PIMPLE nOuterCorrectors", default=3, ge=1, le=50)


class DemLevel(_Strict):
    """The DEM's reductions of one level ([levels.X.dem])."""

    diameter_scale: Real = quantity(
        "1", "DEM particle diameter / powder mean diameter", default=1.0, ge=1)
    fill_fraction: Real = fraction("share of the fill DEM inserts", default=1.0,
                                    inclusive_upper=True)
    max_particles: Count = quantity("1", "particle budget of this level", default=20000, gt=0)


class Level(_Strict):
    """One fidelity level. The resolution knobs are physical lengths and factors; each
    engine adapter turns them into its own mesh or particle set, reading its own table
    ([levels.X.continuum], [levels.X.dem])."""

    simulated_time_s: Real = positive("s", "simulated time at this level")
    stop_at_mass_fraction: Real | None = quantity(
        "1", "end the run early once the mass in the domain falls below this share of the "
        "fill (Eq 40 takes 0.01); simulated_time_s stays the longest it runs",
        default=None, gt=0, lt=1)
    continuum: ContinuumLevel
    dem: DemLevel = DemLevel()


class Sweep(_Strict):
    field: str = Field(description="dotted scene field the sweep varies, e.g. "
                                   "operations.vibration.0.frequency_Hz")
    values: tuple[Real, ...]


class ContinuumLadder(_Strict):
    """The continuum rungs of a ladder ([ladder.continuum]): the mesh is refined."""

    cell_size_m: tuple[Real, ...] | None = quantity(
        "m", "continuum mesh spacing of each rung, coarse to fine", default=None)
    simulated_time_s: Real | None = quantity(
        "s", "simulated time of every continuum rung (default: the base level's)",
        default=None, gt=0)


class DemLadder(_Strict):
    """The DEM rungs of a ladder ([ladder.dem]): one reduction is undone step by step."""

    diameter_scale: tuple[Real, ...] | None = quantity(
        "1", "DEM diameter / powder diameter of each rung, coarse to fine (or one value for all)",
        default=None)
    fill_fraction: tuple[Real, ...] | None = quantity(
        "1", "DEM fill (box-width) share of each rung, coarse to fine (or one value for all)",
        default=None)
    simulated_time_s: Real | None = quantity(
        "s", "simulated time of every DEM rung (default: the base level's)", default=None, gt=0)
    max_particles: Count | None = quantity(
        "1", "particle budget of every DEM rung (default: the base level's)", default=None, gt=0)


#: the speed knobs a [ladder.knobs] entry may vary, each alone from the base level: the
#: continuum's solver settings ([levels.X.continuum]), the DEM's reductions
#: ([levels.X.dem]) and its run options (dem/physics.py DemOptions)
Knob = Literal["continuum.max_courant", "continuum.max_time_step_s",
               "continuum.pressure_tolerance", "continuum.outer_correctors",
               "dem.diameter_scale", "dem.fill_fraction",
               "dem.time_step_fraction", "dem.overlap_fraction", "dem.slab_diameters"]


class Ladder(_Strict):
    """Resolution ladders of one scene: the rungs `powderbench sweep` runs, coarse
    to fine, each an ordinary level built from `base_level` with only the ladder's knob
    changed. Continuum rungs ([ladder.continuum]) refine the mesh; DEM rungs ([ladder.dem])
    undo one reduction (larger particles or a smaller fill / narrower box) step by step. A
    constant ratio between rungs (>= 1.5, checks.py) is what Richardson extrapolation and
    Roache's GCI assume."""

    base_level: str = Field("standard", description="level the rungs are built from")
    continuum: ContinuumLadder = ContinuumLadder()
    dem: DemLadder = DemLadder()
    sweep_value: Real | None = Field(
        None, description="value of the scene's sweep field the ladder runs at (a scene with "
                          "a sweep runs its ladder at one point of it)")
    vibration_model: Literal["wall_heat_flux", "sinusoidal_gravity"] | None = Field(
        None, description="the one continuum vibration representation the ladder runs")
    knobs: dict[Knob, tuple[Real, ...]] = Field(
        default_factory=dict, description="speed knobs, each varied alone from the base level "
        "over these values (the trade-off report measures what each buys: speed against error)")


Measure = Literal["discharge", "time_to_empty", "bed_height"]
Geometry = Annotated[Union[ConicalFunnel, SlotHopper, VibratedBox, WavyDuct],
                     Field(discriminator="kind")]


class Scene(_Strict):
    name: str = Field(pattern=r"^[a-z0-9_]+$")
    description: str
    source: str = Field(description="where the scene's numbers come from")
    geometry: Geometry
    powder: Powder
    gas: Gas = Gas()
    walls: dict[str, Wall] = Field(default_factory=dict)
    fill: Fill
    operations: Operations
    measure: tuple[Measure, ...]
    sweep: Sweep | None = None
    levels: dict[str, Level]
    ladder: Ladder | None = None
