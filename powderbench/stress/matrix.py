"""The stability matrix as data: small variants of the shipped scenes at the
extremes, each with the outcome it must have written beside it.

A case is a shipped scene, `--set` overrides of its fields (the same dotted FIELD=VALUE
as `powderbench run --set`, so a case can be rerun by hand), optional engine knobs
(settings that are not scene fields) and an expectation:

- "completes": the run finishes and stays within bounds (0 <= alpha <= alphaMax + 0.01,
  Theta >= 0, no NaN/Inf, mass balance < 1e-3; DEM: exact particle count balance);
- "warns":     completes within bounds, and a warning or message contains `fragment`;
- "refused":   nothing runs; the refusal message contains `fragment`;
- "stops":     the run stops (status failed) with a message containing `fragment`;
- "rests":     completes within bounds, and the settled bed's largest particle speed at
               the end (stress/rest.py) is below `speed_limit_m_s`;
- "not applicable": the engine has no valid model of the case, and says so with a reason
               containing `fragment` (nothing runs, and it is neither refused nor failed);
- "holds":     an accepted input's contract (stress/edges.py): it completes within
               bounds, or is refused or not applicable before any compute; never a run
               that fails.

A case may carry `known`: a miss of the model that is measured and explained elsewhere
(the README, the models document); it is shown as a known miss and
does not fail `make stress`, and a known case that starts to meet its expectation fails
until the note is removed.

Cases are cheap: the smoke level, shortened further by overriding levels.smoke.* where a
case's time step is small. `fast` cases (refusals and a few runs of seconds) run in
`make test`; all run in `make stress`.
"""
from __future__ import annotations

import hashlib
import json
from dataclasses import asdict, dataclass, field

from .reach import Reach

OUTCOMES = ("completes", "warns", "refused", "stops", "rests", "not applicable", "holds")

#: Inconel 625 in the scenes: rho_s = 8501.2 kg/m3 against air at 1.2 kg/m3
_INCONEL_DIFFERENCE = 8501.2 - 1.2
_DENSITY_100X_SMALLER = 1.2 + _INCONEL_DIFFERENCE / 100   # 86.2 kg/m3


@dataclass(frozen=True)
class Expect:
    outcome: str
    fragment: str = ""      # required (case-insensitive) in the message / warnings
    speed_limit_m_s: float | None = None   # "rests": the bed's largest speed stays below

    def __post_init__(self) -> None:
        if self.outcome not in OUTCOMES:
            raise ValueError(f"expected outcome {self.outcome!r}: allowed {', '.join(OUTCOMES)}")
        if self.outcome == "rests":
            if not (self.speed_limit_m_s and self.speed_limit_m_s > 0):
                raise ValueError("expected outcome 'rests' needs a speed limit in m/s (> 0)")
        elif self.outcome not in ("completes", "holds") and not self.fragment:
            raise ValueError(f"expected outcome {self.outcome!r} needs a message fragment")

    def text(self) -> str:
        if self.outcome == "holds":
            return "holds (completes within bounds, or refused before compute)"
        if self.outcome == "rests":
            return f"rests (bed speed < {1e3 * self.speed_limit_m_s:.3g} mm/s)"
        return self.outcome + (f' "{self.fragment}"' if self.fragment else "")


@dataclass(frozen=True)
class Case:
    id: str
    engine: str                       # a name in powderbench.engines.ENGINES
    scene: str                        # a shipped scene
    what: str                         # the extreme, in words
    expect: Expect
    overrides: tuple[str, ...] = ()   # FIELD=VALUE, as powderbench run --set
    #: engine settings that are not scene fields, "module.NAME": value, set for this case
    #: only (e.g. the continuum's granular-temperature floor); they are part of the case's hash
    knobs: dict = field(default_factory=dict)
    options: dict = field(default_factory=dict)   # the engine's run options (Engine.run)
    fast: bool = False
    level: str = "smoke"
    #: the stressed quantities and the values the run must reach (stress/reach.py); every
    #: case that runs has one, and one that says it ran long enough for its extreme to act
    reaches: tuple[Reach, ...] = ()
    #: a measured miss of the model, with where it is explained: reported as a known miss
    #: and not failing `make stress`; if the case starts to meet its expectation that is
    #: reported too (the note is then out of date), as a failure
    known: str = ""

    def hash(self) -> str:
        """Of everything that changes the run or its judgement (not the wording of `what`
        or of `known`)."""
        fields = {k: v for k, v in asdict(self).items() if k not in ("what", "known")}
        return hashlib.sha256(json.dumps(fields, sort_keys=True, default=str)
                              .encode()).hexdigest()[:16]


_CASE = "powderbench.continuum.case"
_MU_I = ('powder.rheology.closure="muI"', "powder.rheology.mu_s=0.382", "powder.rheology.mu_2=0.643",
         "powder.rheology.I0=0.279", "powder.wall_friction_angle_deg=28.5")

# How long a case runs, so that its extreme acts (the stressed quantities below check it):
# - a discharge runs until 20% of its fill has left the domain (levels.smoke.
#   stop_at_mass_fraction = 0.8, under a time cap); an initial state in a discharge is
#   flushed out with it, so that is its relaxation too;
# - a vibration runs at least 20 periods;
# - a bed that does not drain (a closed box, an arrested cohesive powder) runs at least 10
#   free-fall times over its fill height, sqrt(2 H / g): the time it needs to rearrange.
_DRAIN_20 = Reach("drained_fraction", 0.2, "the time cap came before 20% of the fill had left")
_TEN_RELAXATIONS = Reach("relaxation_times", 10.0, "the run is shorter than 10 free-fall times")
_TWENTY_PERIODS = Reach("vibration_periods", 20.0, "the run is shorter than 20 periods")


def _drain(cap_s: float) -> tuple[str, ...]:
    return ("levels.smoke.stop_at_mass_fraction=0.8", f"levels.smoke.simulated_time_s={cap_s:g}")


# 5 g of Inconel in the Hall funnel: 20% leaves in about 0.3 s of the continuum's smoke
# mesh, against 2 s for the scene's 50 g
_HALL_5G = ("fill.mass_kg=0.005",) + _drain(1.5)
_CONICAL = _drain(0.6)

# A settled bed on a closed floor (the vibrated box without vibration, 100 mm square, 4 mm
# cells, 1 s = 16 free-fall times over the 18.3 mm fill): at rest means its largest speed
# stays under 1% of sqrt(g d) = 131 mm/s for 1.75 mm dolomite. Tilting gravity by 15
# degrees (below atan(mu_s) = 20.9 deg of mu(I) and the 28.5 deg internal angle) asks the
# friction to hold a shear at rest; a bed whose viscosity is capped at maxNut = 0.1 m2/s
# flows like that liquid instead, at a surface speed g sin(15) h^2 / (2 maxNut) = 4.3 mm/s
# for h = 18.3 mm.
_REST = ("operations.vibration=[]", "geometry.width_m=0.1", "geometry.height_m=0.1",
         "levels.standard.simulated_time_s=1.0")
_TILT_15 = ("operations.gravity_m_s2=[2.539, -9.476, 0.0]",)
_AT_REST = Expect("rests", speed_limit_m_s=0.01 * (9.81 * 1.75e-3) ** 0.5)
_SLUMPS = ("the surface layer (alpha between alpha_min_friction and the fill's) has almost no "
           "frictional pressure, so no strength: it slumps toward level in under 1 s in every "
           "closure; with maxNut 0.1 the body below creeps too (README, stability)")

# The precessing duct on the duct study's geometry (2 mm gap, 1 mm cells: half the smoke
# mesh's cells), at 10 rad/s so that gravity turns through 90 degrees in 0.157 s
_DUCT_TURN = ("geometry.duct_gap_m=0.002", "levels.smoke.continuum.cell_size_m=0.001",
              "operations.manipulation.precession_rate_rad_s=10", "levels.smoke.simulated_time_s=0.16")
_QUARTER_TURN = Reach("precession_turn_deg", 90.0, "the run ended before gravity turned 90 deg")

# Vibration at 1 kHz with the scene's Gamma = 3.14 (amplitude 1.25 mm x (25 / 1000)^2):
# 20 periods in 0.02 s
_VIB_1KHZ = ("operations.vibration.0.frequency_Hz=1000", "operations.vibration.0.amplitude_m=7.8125e-07",
             "levels.smoke.simulated_time_s=0.02")

CASES: tuple[Case, ...] = (
    # ------------------------------------------------------------------- continuum
    Case("c_alpha_at_max", "continuum", "hall_in625",
         "initial solids fraction at the packing limit alphaMax = 0.62, 5 g drained 20%",
         Expect("completes"), ("fill.solids_fraction=0.62",) + _HALL_5G,
         reaches=(Reach("alpha_max", 0.6199), _DRAIN_20)),
    Case("c_alpha_below_max", "continuum", "hall_in625",
         "initial solids fraction alphaMax - 1e-3 = 0.619, 5 g drained 20%",
         Expect("completes"), ("fill.solids_fraction=0.619",) + _HALL_5G,
         reaches=(Reach("alpha_max", 0.6189), _DRAIN_20)),
    Case("c_theta_zero", "continuum", "hall_in625",
         "granular temperature initialised to 0 (and 0 at the inflow), 5 g drained 20%",
         Expect("completes"), _HALL_5G, knobs={f"{_CASE}.THETA_FLOOR_M2_S2": 0.0},
         reaches=(_DRAIN_20,)),
    Case("c_vib_10kHz", "continuum", "vibrated_bed",
         "floor vibrated at 10 kHz, 1 um (Gamma = 400), both representations, 20 periods",
         Expect("completes"),
         ("operations.vibration.0.frequency_Hz=10000", "operations.vibration.0.amplitude_m=1e-6",
          "levels.smoke.simulated_time_s=0.002"),
         reaches=(Reach("steps_per_period", 40.0, "the time-step cap or the output times "
                        "stretched the steps"), _TWENTY_PERIODS)),
    Case("c_vib_zero_amplitude", "continuum", "vibrated_bed",
         "vibration at 25 Hz with zero amplitude",
         Expect("refused", "needs an amplitude"), ("operations.vibration.0.amplitude_m=0",),
         fast=True),
    # 5 um AlSi10Mg is arrested by its cohesion: no 20% to wait for, so 10 relaxations
    Case("c_d_5um", "continuum", "hall_alsi10mg",
         "5 um AlSi10Mg (Geldart C, cohesive) in the Hall funnel, 5 g, 10 free-fall times",
         Expect("completes"), ("powder.mean_diameter_m=5e-6", "fill.mass_kg=0.005",
                               "levels.smoke.simulated_time_s=0.7"),
         reaches=(_TEN_RELAXATIONS,)),
    Case("c_d_5mm", "continuum", "conical_hopper",
         "5 mm beads in the conical hopper (24 mm orifice, 4 mm cells), drained 20%",
         Expect("completes"), ("powder.mean_diameter_m=5e-3",) + _CONICAL, reaches=(_DRAIN_20,)),
    # cohesion off: hall_in625 gives no F_ip, and the Geldart class (A at this density)
    # would switch cohesion on; the case isolates the density. A powder this light drains
    # at its Stokes settling speed, (rho_s - rho_g) g d^2 / (18 mu_g) = 3 mm/s for 34 um:
    # 20% of the fill would take about 140 s, so 10 free-fall times over its fill instead
    Case("c_density_100x_smaller", "continuum", "hall_in625",
         f"rho_s - rho_g 100 x smaller than Inconel's (rho_s = {_DENSITY_100X_SMALLER:g} kg/m3), "
         "10 free-fall times", Expect("completes"),
         (f"powder.solid_density_kg_m3={_DENSITY_100X_SMALLER:g}", 'powder.cohesion.mode="off"',
          "fill.mass_kg=5e-4", "levels.smoke.simulated_time_s=1.0"), reaches=(_TEN_RELAXATIONS,)),
    # the Courant number at the largest value validation accepts, with the step cap lifted
    # (or it binds before the Courant number does; the case runs the smoke level,
    # Case.level); at 0.75 and above the mass balance fails by 20% drained (scenes/schema.py)
    Case("c_courant_at_limit", "continuum", "hall_in625",
         "maxCo 0.6, 2 x the scenes' 0.3 and the largest accepted, 5 g drained 20%",
         Expect("completes"),
         ("levels.smoke.continuum.max_courant=0.6", "levels.smoke.continuum.max_time_step_s=2e-3")
         + _HALL_5G,
         reaches=(Reach("courant_max", 0.54, "the time-step cap bound first"), _DRAIN_20)),
    Case("c_courant_above_limit", "continuum", "hall_in625",
         "maxCo 0.75, above the accepted 0.6 (the mass balance fails there by 20% drained)",
         Expect("refused", "levels.smoke.continuum.max_courant"),
         ("levels.smoke.continuum.max_courant=0.75",), fast=True),
    Case("c_precession_20deg", "continuum", "wavy_duct",
         "gravity precessing on a 20 degree cone at 10 rad/s, a quarter turn", Expect("completes"),
         ("operations.manipulation.precession_half_angle_deg=20",) + _DUCT_TURN,
         reaches=(_QUARTER_TURN,)),
    Case("c_precession_10rad_s", "continuum", "wavy_duct",
         "precession at 10 rad/s on the scene's 10 degree cone, a quarter turn", Expect("completes"),
         _DUCT_TURN, reaches=(_QUARTER_TURN,)),
    Case("c_cohesion_vibration", "continuum", "vibrated_bed",
         "cohesion (F_ip of AlSi10Mg) with a vibrated floor: the paper's stated limit; "
         "1 kHz at Gamma 3.14, 20 periods",
         Expect("warns", "cohesion with vibration"),
         ('powder.cohesion.mode="on"', "powder.cohesion.interparticle_force_N=1.1e-6") + _VIB_1KHZ,
         reaches=(_TWENTY_PERIODS,)),
    # mu(I) with Coulomb wall friction (Jop et al. 2006 glass beads) at its extremes
    Case("c_mui_alpha_at_max", "continuum", "conical_hopper",
         "mu(I) + wall friction, initial solids fraction at alphaMax = 0.62, drained 20%",
         Expect("completes"), _MU_I + ("fill.solids_fraction=0.62",) + _CONICAL,
         reaches=(Reach("alpha_max", 0.6199), _DRAIN_20)),
    # cohesion off: 30 um glass is Geldart A, and the case isolates the inertial number
    Case("c_mui_small_inertial_number", "continuum", "conical_hopper",
         "mu(I) + wall friction with 30 um beads: I ~ 1e-3 and below, the regularised branch, "
         "drained 20%",
         Expect("completes"), _MU_I + ("powder.mean_diameter_m=3e-5", 'powder.cohesion.mode="off"')
         + _CONICAL, reaches=(_DRAIN_20,)),
    Case("c_cohesive_without_force", "continuum", "conical_hopper",
         "30 um glass (Geldart A: cohesion on) without powder.cohesion.interparticle_force_N",
         Expect("refused", "interparticle_force_N"), ("powder.mean_diameter_m=3e-5",), fast=True),
    Case("c_mui_large_inertial_number", "continuum", "conical_hopper",
         "mu(I) + wall friction with 6 mm beads (4 across the orifice): I ~ 1 at the orifice, "
         "drained 20%",
         Expect("completes"), _MU_I + ("powder.mean_diameter_m=6e-3",) + _CONICAL,
         reaches=(_DRAIN_20,)),
    # a settled bed stays at rest: flat, then tilted (friction must hold a shear)
    Case("c_rest_flat", "continuum", "vibrated_bed",
         "settled bed on a closed floor, no vibration, 1 s (stock closure)",
         _AT_REST, _REST, level="standard", reaches=(_TEN_RELAXATIONS,)),
    Case("c_rest_tilted_stock", "continuum", "vibrated_bed",
         "settled bed, gravity tilted 15 deg, 1 s (stock closure, maxNut 0.1 m2/s)",
         _AT_REST, _REST + _TILT_15, level="standard", known=_SLUMPS, reaches=(_TEN_RELAXATIONS,)),
    Case("c_rest_tilted_mui", "continuum", "vibrated_bed",
         "settled bed, gravity tilted 15 deg, 1 s (mu(I) + wall friction, maxNut 0.1 m2/s)",
         _AT_REST, _REST + _TILT_15 + _MU_I, level="standard", known=_SLUMPS,
         reaches=(_TEN_RELAXATIONS,)),
    Case("c_rest_tilted_mui_maxnut_10", "continuum", "vibrated_bed",
         "settled bed, gravity tilted 15 deg, 1 s (mu(I) + wall friction, maxNut 10 m2/s)",
         _AT_REST, _REST + _TILT_15 + _MU_I, knobs={f"{_CASE}.MAX_NUT_M2_S": 10.0},
         level="standard", known=_SLUMPS, reaches=(_TEN_RELAXATIONS,)),
    Case("c_rest_tilted_mui_maxnut_10_dense", "continuum", "vibrated_bed",
         "as c_rest_tilted_mui_maxnut_10, the fill at alpha 0.58 (p_f above the bed's weight)",
         _AT_REST, _REST + _TILT_15 + _MU_I + ("fill.solids_fraction=0.58",),
         knobs={f"{_CASE}.MAX_NUT_M2_S": 10.0}, level="standard", known=_SLUMPS,
         reaches=(_TEN_RELAXATIONS,)),
    # ------------------------------------------------------------------------ DEM
    Case("d_dt_at_limit", "dem", "conical_hopper",
         "time step at the stated limit, 0.3 Rayleigh times (allowed: at most 0.3), drained 20%",
         Expect("completes"), options={"time_step_fraction": 0.3}, fast=True,
         reaches=(Reach("dt_rayleigh", 0.2999), _DRAIN_20)),
    Case("d_dt_above_limit", "dem", "conical_hopper",
         "time step 0.31 Rayleigh times, above the stated 0.3",
         Expect("refused", "of the Rayleigh time"), options={"time_step_fraction": 0.31},
         fast=True),
    # with the overlap check on, this fill's particles peak at 0.25 m/s, falling from where
    # they were inserted (d_dt_at_limit's fill log); twice the scene's characteristic speed
    # sqrt(g D) = 0.485 m/s is reached only by particles blown apart by stored overlap energy
    Case("d_insert_overlap", "dem", "conical_hopper",
         "insertion without the overlap check: particles inserted inside each other, drained 20%",
         Expect("warns", "inserted overlapping"),
         options={"insertion_overlap_check": False},
         reaches=(Reach("fill_speed_m_s", 0.97, "no particle was inserted inside another"),
                  _DRAIN_20)),
    Case("d_vib_period_short", "dem", "vibrated_bed",
         "10 kHz, 1 um: the period is 7 time steps of 0.2 T_R, under 20",
         Expect("warns", "under 20: the time step is refined"),
         ("operations.vibration.0.frequency_Hz=10000", "operations.vibration.0.amplitude_m=1e-6",
          "levels.smoke.simulated_time_s=0.005"),
         reaches=(Reach("steps_per_period", 20.0), _TWENTY_PERIODS)),
    Case("d_zero_gravity", "dem", "conical_hopper", "zero gravity",
         Expect("refused", "zero gravity"), ("operations.gravity_m_s2=[0.0, 0.0, 0.0]",),
         fast=True),
    # a duct this narrow may jam, so no 20% to wait for: 10 free-fall times through the
    # 7.5 mm duct, sqrt(2 x 7.5 mm / g) = 39 ms
    Case("d_gap_under_3d", "dem", "wavy_duct",
         "duct gap 1 mm = 2.9 DEM diameters (dem.diameter_scale 10), 0.4 s",
         Expect("warns", "jamming is expected"),
         ("levels.smoke.dem.diameter_scale=10", "levels.smoke.simulated_time_s=0.4"),
         reaches=(Reach("gap_diameters", at_most=3.0), Reach("simulated_s", 0.39))),
    # --------------------------------------------- a solver that aborts, per engine
    # a corrupt input written on purpose: the run must end "failed" with the solver's own
    # message, never a traceback and never a record left "running"
    Case("c_solver_abort", "continuum", "hall_in625",
         "corrupt case: controlDict loads a user library that does not exist, so the "
         "solver dies at start-up on the library's wall conditions",
         Expect("stops", "FOAM FATAL IO ERROR"), knobs={f"{_CASE}.LIBRARY": '"libno_such_library.so"'},
         fast=True),
    Case("d_solver_abort", "dem", "conical_hopper",
         "corrupt deck: one atom type declared for three materials",
         Expect("stops", "per-atomtype property matrix"), knobs={"powderbench.dem.deck.N_TYPES": 1},
         fast=True),
    # -------------------------------------------------------------------- analytic
    Case("a_orifice_at_kd", "analytic", "conical_hopper",
         "orifice diameter 4.5 mm = k d: Beverloo's free opening D - k d is zero",
         Expect("not applicable", "the law gives no flow"), ("geometry.orifice_radius_m=0.00225",),
         fast=True),
    Case("a_powder_0.1mm", "analytic", "conical_hopper",
         "0.1 mm beads, under the 0.4 mm the law is stated for",
         Expect("not applicable", "air drag and cohesion"), ("powder.mean_diameter_m=1e-4",),
         fast=True),
    Case("a_no_orifice", "analytic", "vibrated_bed", "a closed box: no orifice to discharge through",
         Expect("not applicable", "discharge rate"), fast=True),
)


def select(ids: list[str] | None = None, fast: bool = False) -> list[Case]:
    """The cases by id (all when none given), only the fast ones when asked; an unknown
    id is an error naming the known ones."""
    by_id = {c.id: c for c in CASES}
    if ids:
        unknown = [i for i in ids if i not in by_id]
        if unknown:
            raise KeyError(f"--case {', '.join(unknown)}: no such stress case; allowed: "
                           + ", ".join(by_id))
        cases = [by_id[i] for i in ids]
    else:
        cases = list(CASES)
    return [c for c in cases if c.fast] if fast else cases
