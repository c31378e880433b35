"""LIGGGHTS decks of one calibration test: a layer of the powder in a box periodic along
and across the flow, settled on its base, then tilted by the test's angle.

The base is rough (the settled layer's bottom particles, frozen: GDR MiDi 2004's rough
inclined plane) or flat (a plane wall of the wall material, for the wall friction).
Gravity is tilted instead of the box, so the flow runs along +x and the base is z = 0.

Machine-readable lines the runner reads: PB_SETTLED, PB_DONE.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from ..dem.physics import TEMPLATE_SEEDS, rayleigh_time_s
from .powder import PowderFile

#: atom types: 1 particles, 2 the base and ceiling walls
N_TYPES = 2
#: the fill packing the particle count is computed at (a poured, settled random packing)
FILL_PACKING = 0.58
#: base particles: those settled with their centre below this many diameters
BASE_DIAMETERS = 1.0
#: the box is this many layer depths tall (room for a dilated layer; a ceiling wall)
HEADROOM = 3.0
#: thermo output (mean velocity) and dump frames, in simulated seconds
OUTPUT_S = 0.05
DUMP_S = 0.1
RESTART_S = 0.5
#: settled: kinetic energy per particle below this fraction of m g d / 2 ... (0.02^2)
SETTLE_SPEED_FRACTION = 0.02
SETTLE_MAX_S = 1.0
INSERT_SEED = 32452843


@dataclass(frozen=True)
class Test:
    """One calibration run: the base ('rough' or 'flat') and the inclination."""
    base: str
    angle_deg: float
    simulated_time_s: float

    @property
    def name(self) -> str:
        kind = "chute" if self.base == "rough" else "wall"
        return f"{kind}_{self.angle_deg:g}deg"


def time_step_s(powder: PowderFile) -> float:
    m, dem = powder.material, powder.dem
    return dem.time_step_fraction * rayleigh_time_s(m.mean_diameter_m / 2, m.solid_density_kg_m3,
                                                    dem.youngs_modulus_Pa, m.poisson_ratio)


def particle_count(powder: PowderFile) -> int:
    c = powder.chute
    layer = c.layer_diameters * c.length_diameters * c.width_diameters * FILL_PACKING / (math.pi / 6)
    base = BASE_DIAMETERS * c.length_diameters * c.width_diameters * FILL_PACKING / (math.pi / 6)
    return math.ceil(layer + base)


def box_m(powder: PowderFile) -> tuple[float, float, float]:
    d, c = powder.material.mean_diameter_m, powder.chute
    return (c.length_diameters * d, c.width_diameters * d,
            HEADROOM * (c.layer_diameters + BASE_DIAMETERS) * d)


def steps(seconds: float, dt: float) -> int:
    return max(1, round(seconds / dt))


def window_s(powder: PowderFile, test: Test) -> float:
    """The last part of a test its steady state is measured over: the chute's window, at
    most half the test."""
    return min(powder.chute.steady_window_s, 0.5 * test.simulated_time_s)


def base_top_m(powder: PowderFile, test: Test) -> float:
    """Where the flowing layer starts: the top of the frozen particles, or the flat wall."""
    return (BASE_DIAMETERS + 0.5) * powder.material.mean_diameter_m if test.base == "rough" else 0.0


def _g(x: float) -> str:
    return f"{x:.10g}"


def _pair(pp: float, pw: float) -> str:
    return f"{N_TYPES} {_g(pp)} {_g(pw)} {_g(pw)} {_g(pw)}"


def _physics(powder: PowderFile, dt: float) -> list[str]:
    d, dem, m = powder.material.mean_diameter_m, powder.dem, powder.material
    lx, ly, lz = box_m(powder)
    model = "model hertz tangential history rolling_friction epsd2"
    return [
        f"neighbor {_g(0.25 * d)} bin",
        "neigh_modify delay 0",
        "fix m1 all property/global youngsModulus peratomtype "
        + " ".join([_g(dem.youngs_modulus_Pa)] * N_TYPES),
        "fix m2 all property/global poissonsRatio peratomtype " + " ".join([_g(m.poisson_ratio)] * N_TYPES),
        "fix m3 all property/global coefficientRestitution peratomtypepair "
        + _pair(dem.restitution, dem.wall_restitution),
        "fix m4 all property/global coefficientFriction peratomtypepair "
        + _pair(dem.sliding_friction, dem.wall_sliding_friction),
        "fix m5 all property/global coefficientRollingFriction peratomtypepair "
        + _pair(dem.rolling_friction, dem.rolling_friction),
        f"pair_style gran {model}",
        "pair_coeff * *",
        f"timestep {_g(dt)}",
        f"fix floor all wall/gran {model} primitive type 2 zplane 0.0",
        f"fix ceiling all wall/gran {model} primitive type 2 zplane {_g(lz)}",
    ]


def _header(powder: PowderFile) -> list[str]:
    lx, ly, lz = box_m(powder)
    return ["atom_style granular", "atom_modify map array sort 0 0", "boundary p p f",
            "newton off", "communicate single vel yes", "units si"] + \
        [f"region simbox block 0 {_g(lx)} 0 {_g(ly)} 0 {_g(lz)} units box",
         f"create_box {N_TYPES} simbox"]


def fill_deck(powder: PowderFile, test: Test) -> str:
    """Pour the layer onto the base under normal gravity, settle it, freeze the rough
    base, and write restart/settled.restart (the groups travel in the restart file)."""
    d, m = powder.material.mean_diameter_m, powder.material
    dt = time_step_s(powder)
    lx, ly, lz = box_m(powder)
    chunk = steps(0.02, dt)
    mass = m.solid_density_kg_m3 * math.pi / 6 * d ** 3
    ke_limit = 0.5 * mass * SETTLE_SPEED_FRACTION ** 2 * 9.81 * d
    rounds = math.ceil(SETTLE_MAX_S / (chunk * dt))
    lines = [f"# powderbench calibration {test.name}: fill and settle (powders/{powder.name}.toml)",
             "# generated by powderbench.calibration.deck; do not edit"]
    lines += _header(powder) + _physics(powder, dt)
    lines += [
        "fix grav all gravity 9.81 vector 0 0 -1",
        f"region ins block 0 {_g(lx)} 0 {_g(ly)} {_g(0.5 * d)} {_g(lz - 0.5 * d)} units box",
        f"fix pts all particletemplate/sphere {TEMPLATE_SEEDS[0]} atom_type 1 density constant "
        f"{_g(m.solid_density_kg_m3)} radius constant {_g(d / 2)}",
        f"fix pdd all particledistribution/discrete {TEMPLATE_SEEDS[1]} 1 pts 1.0",
        "fix integr all nve/sphere",
        f"fix ins all insert/pack seed {INSERT_SEED} distributiontemplate pdd maxattempt 300 "
        "insert_every once overlapcheck yes all_in yes vel constant 0 0 0 region ins "
        f"particles_in_region {particle_count(powder)} ntry_mc 20000",
        "thermo_style custom step atoms ke cpu",
        f"thermo {chunk}",
        "thermo_modify lost ignore norm no",
        "run 1",
        "unfix ins",
        f"run {steps(math.sqrt(2 * lz / 9.81), dt)}",
        f"variable sround loop {rounds}",
        "label settle",
        f"run {chunk}",
        f'if "$(ke/atoms) < {_g(ke_limit)}" then "jump SELF settled"',
        "next sround",
        "jump SELF settle",
        "label settled",
    ]
    # LIGGGHTS 3.8 has no `group ... empty`: a flat base is a region below the floor
    base_top = BASE_DIAMETERS * d if test.base == "rough" else -d
    lines += [f"region baseR block INF INF INF INF INF {_g(base_top)} units box",
              "group base region baseR"]
    lines += ["group flow subtract all base",
              'print "PB_SETTLED step=$(step) atoms=$(atoms) base=$(count(base)) '
              'ke_per_particle_J=$(ke/atoms)"',
              "write_restart restart/settled.restart"]
    return "\n".join(lines) + "\n"


def main_deck(powder: PowderFile, test: Test, restart: str, end_step: int) -> str:
    """From a restart (the settled layer or a later one), tilt gravity by the angle on the
    flowing particles and run to `end_step`, with the layer's mean velocity along the flow
    in the thermo output, particle frames in dumps/ and a restart every RESTART_S."""
    dt = time_step_s(powder)
    th = math.radians(test.angle_deg)
    lines = [f"# powderbench calibration {test.name}: the tilted layer (powders/{powder.name}.toml)",
             "# generated by powderbench.calibration.deck; do not edit"]
    lines += ["atom_style granular", "atom_modify map array sort 0 0", "newton off",
              "communicate single vel yes", "units si", f"read_restart {restart}"]
    lines += _physics(powder, dt)
    lines += [
        "velocity base set 0 0 0",
        "fix integr flow nve/sphere",
        f"fix grav flow gravity 9.81 vector {_g(math.sin(th))} 0 {_g(-math.cos(th))}",
        "compute vflow flow reduce ave vx",
        "thermo_style custom step atoms c_vflow ke cpu",
        f"thermo {steps(OUTPUT_S, dt)}",
        "thermo_modify lost ignore norm no",
        f"dump frames flow custom {steps(DUMP_S, dt)} dumps/flow.*.dump id z vx radius",
        f"restart {steps(RESTART_S, dt)} restart/main.*.restart",
        f"run {end_step} upto",
        'print "PB_DONE step=$(step) atoms=$(atoms)"',
    ]
    return "\n".join(lines) + "\n"
