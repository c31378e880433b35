"""A scene and a level turned into the DEM run's numbers, before any compute is spent.

`plan_run(scene, level)` decides the particle size and count (with every reduction
stated), the contact parameters (physics.py) and the time step, and refuses what it
will not run: a particle count above the level's budget (with the count, the budget and
a reduction that would fit), a time step above 0.3 of the Rayleigh time (with both
numbers), a fill the DEM cannot place.

The reductions, each recorded with its factor on the particle count:
- larger particles: d_dem = s d (levels.*.dem.diameter_scale), count / s^3;
- thin periodic slab (plane scenes): front and back walls become periodic boundaries
  and the depth is at most `slab_diameters` DEM diameters;
- smaller fill (hoppers and the duct): levels.*.dem.fill_fraction of the fill, since the
  discharge rate does not depend on the head (Beverloo; Mankoc et al. 2007);
- smaller domain (the vibrated box): the box is dem.fill_fraction as wide, with the same
  fill height and both side walls, since the bed height under vibration is local.
"""
from __future__ import annotations

import math
import re
from dataclasses import asdict, dataclass, field

from ..scenes import Scene, select_models
from ..scenes.geometry import SlotHopper, VibratedBox, WavyDuct
from . import physics
from .physics import DemOptions, DemRefusal

#: at most this many rows in timeseries.csv per run (and bed-height snapshots)
OUTPUT_ROWS = 100
#: restart files written over a run (the resume granularity)
RESTARTS_PER_RUN = 20
#: a duct narrower than this many DEM diameters is expected to jam (issue 7): warned
MIN_DUCT_GAP_DIAMETERS = 3.0
#: the settled fill's largest particle-particle overlap, in diameters, at most: 5 x the
#: 1% impact overlap the softened modulus is chosen for (physics.py); a larger overlap
#: is stored elastic energy the main phase would release as a blast
MAX_SETTLED_OVERLAP = 0.05


@dataclass(frozen=True)
class Reduction:
    name: str
    factor: float          # particle count after / before
    detail: str


@dataclass(frozen=True)
class VibrationPlan:
    wall: str
    frequency_Hz: float
    amplitude_m: float
    direction: tuple[float, float, float]

    @property
    def period_s(self) -> float:
        return 1.0 / self.frequency_Hz

    @property
    def peak_speed_m_s(self) -> float:
        return self.amplitude_m * 2 * math.pi * self.frequency_Hz


@dataclass
class DemPlan:
    scene: Scene
    level_name: str
    options: DemOptions
    diameter_real_m: float
    diameter_scale: float
    diameter_m: float
    density_kg_m3: float
    particle_mass_kg: float
    particle_volume_m3: float
    real_particles: float
    requested_particles: int
    budget: int
    reductions: list[Reduction]
    fill_fraction: float
    slab_depth_m: float | None          # plane scenes: periodic depth
    box_width_m: float | None           # vibrated box: (reduced) inner width
    characteristic_speed_m_s: float
    speed_rule: str
    youngs_real_Pa: float
    youngs_Pa: float
    youngs_rule: str
    poisson: float
    restitution: float
    wall_restitution: float
    friction: float
    wall_friction: float
    friction_rule: str
    rolling_friction: float
    cohesion_J_m3: float | None
    cohesion_rule: str
    time_step: physics.TimeStep
    vibrations: list[VibrationPlan]
    gravity_m_s2: tuple[float, float, float]
    target_s: float
    output_steps: int
    restart_steps: int
    models: list[dict]
    warnings: list[str] = field(default_factory=list)

    @property
    def dt_s(self) -> float:
        return self.time_step.dt_s

    @property
    def radius_m(self) -> float:
        return self.diameter_m / 2

    @property
    def gravity_magnitude(self) -> float:
        return math.sqrt(sum(c * c for c in self.gravity_m_s2))

    @property
    def scene_mass_factor(self) -> float:
        """Scene mass / simulated mass (before the insertion is read back)."""
        return self.real_particles * self.diameter_scale ** 3 / self.requested_particles

    def summary(self) -> dict:
        return {
            "diameter_real_m": self.diameter_real_m, "diameter_scale": self.diameter_scale,
            "diameter_m": self.diameter_m, "density_kg_m3": self.density_kg_m3,
            "particle_mass_kg": self.particle_mass_kg,
            "particles_real": self.real_particles, "particles_requested": self.requested_particles,
            "particle_budget": self.budget,
            "reductions": [asdict(r) for r in self.reductions],
            "slab_depth_m": self.slab_depth_m, "box_width_m": self.box_width_m,
            "characteristic_speed_m_s": self.characteristic_speed_m_s,
            "characteristic_speed_rule": self.speed_rule,
            "youngs_modulus_real_Pa": self.youngs_real_Pa, "youngs_modulus_Pa": self.youngs_Pa,
            "youngs_modulus_rule": self.youngs_rule, "poisson_ratio": self.poisson,
            "restitution": self.restitution, "wall_restitution": self.wall_restitution,
            "sliding_friction": self.friction, "wall_sliding_friction": self.wall_friction,
            "friction_rule": self.friction_rule, "rolling_friction": self.rolling_friction,
            "rolling_friction_rule": "EPSD2, constant mu_r (not in the scene)",
            "cohesion_energy_density_J_m3": self.cohesion_J_m3, "cohesion_rule": self.cohesion_rule,
            "time_step_s": self.dt_s, "rayleigh_time_s": self.time_step.rayleigh_s,
            "time_step_fraction_of_rayleigh": self.time_step.fraction,
            "time_step_rule": self.time_step.rule,
            "steps_per_vibration_period": self.time_step.steps_per_period,
            "vibrations": [asdict(v) for v in self.vibrations],
            "gravity_m_s2": list(self.gravity_m_s2),
            "target_simulated_s": self.target_s, "output_steps": self.output_steps,
            "restart_steps": self.restart_steps,
            "atmosphere": "none: dry DEM, the gas is not modelled (no drag, no buoyancy)",
        }


def _sweep_speeds(scene: Scene) -> list[float]:
    """Peak wall speeds A omega of every vibration of the scene and of its sweep values,
    so that all variants of a sweep share one softened modulus and time step."""
    speeds = [v.amplitude_m * 2 * math.pi * v.frequency_Hz for v in scene.operations.vibration]
    if scene.sweep is not None:
        m = re.fullmatch(r"operations\.vibration\.(\d+)\.(frequency_Hz|amplitude_m)",
                         scene.sweep.field)
        if m and int(m.group(1)) < len(scene.operations.vibration):
            v = scene.operations.vibration[int(m.group(1))]
            for value in scene.sweep.values:
                f, a = (value, v.amplitude_m) if m.group(2) == "frequency_Hz" else \
                    (v.frequency_Hz, value)
                speeds.append(a * 2 * math.pi * f)
    return speeds


def _fill_mass_kg(scene: Scene) -> float:
    g, fill = scene.geometry, scene.fill
    if fill.mass_kg is not None:
        return fill.mass_kg
    if isinstance(g, VibratedBox):
        return scene.powder.solid_density_kg_m3 * fill.solids_fraction * fill.height_m * \
            g.width_m * g.depth_m
    raise DemRefusal(f"fill.height_m = {fill.height_m!r}: the DEM places a fill by height only "
                     f"in a vibrated_box; for geometry kind '{g.kind}' give fill.mass_kg "
                     "(kg, > 0)")


def _fmt_count(n: float) -> str:
    return f"{n:,.0f}" if n < 1e7 else f"{n:.3g}"


def plan_run(scene: Scene, level_name: str, options: DemOptions | None = None) -> DemPlan:
    options = options or DemOptions()
    if level_name not in scene.levels:
        raise DemRefusal(f"level = {level_name!r}: not a level of scene '{scene.name}'; allowed: "
                         f"{', '.join(scene.levels)}")
    level = scene.levels[level_name]
    where = f"levels.{level_name}.dem"
    g, powder = scene.geometry, scene.powder
    sel = select_models(scene)
    warnings: list[str] = list(sel.warnings)

    s = level.dem.diameter_scale
    d_real = powder.mean_diameter_m
    d = d_real * s
    rho = powder.solid_density_kg_m3
    v_p = math.pi / 6 * d ** 3
    m_p = rho * v_p
    mass_scene = _fill_mass_kg(scene)
    n_real = mass_scene / (rho * math.pi / 6 * d_real ** 3)

    reductions: list[Reduction] = []
    n = n_real
    if s > 1:
        n /= s ** 3
        reductions.append(Reduction(
            "larger particles", 1 / s ** 3,
            f"d = {s:g} x {d_real:g} m = {d:.4g} m ({where}.diameter_scale); the count "
            f"falls by s^3; restitution, friction and rolling friction unchanged "
            f"(dimensionless); cohesion energy density x s (Bond number kept); Young's "
            f"modulus from the softening rule at the DEM diameter"))
    slab = None
    width = None
    if isinstance(g, (SlotHopper, VibratedBox)):
        slab = min(g.depth_m, options.slab_diameters * d)
        reductions.append(Reduction(
            "thin periodic slab", slab / g.depth_m,
            f"front and back walls replaced by periodic boundaries in z; depth {slab:.4g} m "
            f"= {slab / d:.3g} DEM diameters (scene depth {g.depth_m:g} m, at most "
            f"{options.slab_diameters:g} diameters)"))
        n *= slab / g.depth_m
    f = level.dem.fill_fraction
    if isinstance(g, VibratedBox):
        width = g.width_m * f
        if f < 1:
            reductions.append(Reduction(
                "smaller domain", f,
                f"box {width:.4g} m wide instead of {g.width_m:g} m ({where}.fill_fraction), "
                f"same fill height and both side walls: the bed height under vibration is a "
                f"local measure"))
        n *= f
        if width < 10 * d:
            raise DemRefusal(f"{where}.fill_fraction = {f!r}: the box would be {width:.3g} m "
                             f"wide, under 10 DEM diameters ({10 * d:.3g} m); allowed >= "
                             f"{10 * d / g.width_m:.3g}; unit 1")
    elif f < 1:
        reductions.append(Reduction(
            "smaller fill", f,
            f"{f:g} of the fill ({where}.fill_fraction): the discharge rate does not "
            f"depend on the head (Beverloo; Mankoc et al. 2007); the time to empty does"))
        n *= f
    if isinstance(g, WavyDuct):
        reductions.append(Reduction(
            "full domain", 1.0,
            "no mirror plane: precessing gravity breaks the mirror symmetry and a DEM mirror "
            "would be a frictionless wall; the half domain is not used"))
    n_req = int(round(n))
    if n_req < 1:
        raise DemRefusal(f"{where}.fill_fraction = {f!r}: the DEM would insert no particle "
                         f"(real count {_fmt_count(n_real)}, reduced {n:.3g}); raise it; unit 1")
    budget = level.dem.max_particles
    if n_req > budget:
        raise DemRefusal(_budget_message(where, level, n_real, n_req, budget, reductions, g, d_real))

    # contact parameters -----------------------------------------------------------
    gmag = math.sqrt(sum(c * c for c in scene.operations.gravity_m_s2))
    if gmag == 0:
        # the fill is poured and settled under gravity (deck.fill_deck: settled below a
        # kinetic energy of m (0.02 sqrt(g d))^2 / 2), and a hopper's stall time is a
        # free-fall time: with g = 0 the fill would float and never settle
        raise DemRefusal(f"operations.gravity_m_s2 = {tuple(scene.operations.gravity_m_s2)}: "
                         "zero gravity; the DEM pours and settles its fill under gravity, so "
                         "an unsettled fill would float; allowed |g| > 0; unit m/s2")
    passage = g.passage_m()
    v_flow = math.sqrt(gmag * passage)
    speeds = _sweep_speeds(scene)
    v_wall = max(speeds, default=0.0)
    v_c = max(v_flow, v_wall)
    speed_rule = (f"v_c = max(sqrt(g D_open) = sqrt({gmag:.4g} x {passage:g} m) = {v_flow:.4g} "
                  f"m/s, peak wall speed A omega = {v_wall:.4g} m/s"
                  + (" over the scene's sweep" if scene.sweep and len(speeds) > 1 else "") + ")")
    e_real, nu = powder.youngs_modulus_Pa, powder.poisson_ratio
    e_eps = physics.youngs_modulus_for_overlap(d, rho, nu, v_c, options.overlap_fraction)
    mu = physics.sliding_friction(powder.friction_angle_deg)
    phi_w = powder.wall_friction_angle_deg or powder.friction_angle_deg
    mu_w = physics.sliding_friction(phi_w)
    friction_rule = (f"mu_s = tan(powder.friction_angle_deg = {powder.friction_angle_deg:g} deg) "
                     f"= {mu:.4g}; wall mu_w = tan({phi_w:g} deg) = {mu_w:.4g}"
                     + ("" if powder.wall_friction_angle_deg else
                        " (powder.wall_friction_angle_deg absent: the internal angle)"))
    cohesive = sel.is_active("cohesion", "dem")
    if cohesive:
        k, cohesion_rule = physics.cohesion_energy_density(
            s, d_real, options.overlap_fraction, powder.cohesion.energy_density_J_m3,
            powder.cohesion.interparticle_force_N)
    else:
        k, cohesion_rule = None, "off (model selection: see models)"
    e_soft = e_eps
    youngs_rule = (f"E = min(E_real = {e_real:.4g} Pa, E at which a head-on Hertz impact at "
                   f"v_c = {v_c:.4g} m/s overlaps {options.overlap_fraction:g} d = {e_eps:.4g} Pa")
    if k:
        e_coh = physics.youngs_modulus_for_cohesion(d, nu, k, options.overlap_fraction,
                                                    options.cohesion_stiffness_ratio)
        e_soft = max(e_eps, e_coh)
        youngs_rule += (f", raised to E_coh = {e_coh:.4g} Pa if larger: the Hertz force at "
                        f"{options.overlap_fraction:g} d is {options.cohesion_stiffness_ratio:g} "
                        "x the cohesion force there")
    youngs_rule += ")"
    e_dem = min(e_real, e_soft)

    rayleigh = physics.rayleigh_time_s(d / 2, rho, e_dem, nu)
    vibs = [VibrationPlan(v.wall, v.frequency_Hz, v.amplitude_m,
                          tuple(-c / gmag + 0.0 for c in scene.operations.gravity_m_s2) if gmag > 0
                          else (0.0, 1.0, 0.0))
            for v in scene.operations.vibration if v.frequency_Hz > 0 and v.amplitude_m > 0]
    if len({v.frequency_Hz for v in vibs}) > 1:
        warnings.append("walls vibrate at different frequencies: the time step divides the "
                        "first one's period only")
    ts = physics.choose_time_step(rayleigh, options, vibs[0].period_s if vibs else None)
    if ts.refined:
        warnings.append(f"operations.vibration.0.frequency_Hz = {vibs[0].frequency_Hz:g} Hz: "
                        + ts.refined)
    if not options.insertion_overlap_check:
        warnings.append("options.insertion_overlap_check = False: particles are inserted "
                        "overlapping; their elastic energy is dissipated while the fill "
                        "settles, and the settled fill's overlap is checked (at most "
                        f"{MAX_SETTLED_OVERLAP:g} d) before the main phase")

    target = level.simulated_time_s
    out_steps = max(1, round(target / OUTPUT_ROWS / ts.dt_s))
    if vibs and out_steps % 2 == 0:
        out_steps += 1  # odd against a multiple of 16: samples cycle through >= 16 phases
    total_steps = target / ts.dt_s
    restart_unit = ts.steps_per_period if vibs else out_steps
    restart_steps = restart_unit * max(1, round(total_steps / RESTARTS_PER_RUN / restart_unit))

    if isinstance(g, WavyDuct) and passage / d < MIN_DUCT_GAP_DIAMETERS:
        warnings.append(f"geometry.duct_gap_m = {passage:g} m is {passage / d:.3g} DEM "
                        f"diameters ({d:.4g} m), under {MIN_DUCT_GAP_DIAMETERS:g}: jamming is "
                        "expected, and an arrested flow is a result of the run, not a crash")
    elif passage / d < 5:
        warnings.append(f"the narrowest opening is {passage / d:.3g} DEM diameters: flow may "
                        "arch and stop (Beverloo holds above about 5-6 d)")
    return DemPlan(
        scene=scene, level_name=level_name, options=options,
        diameter_real_m=d_real, diameter_scale=s, diameter_m=d, density_kg_m3=rho,
        particle_mass_kg=m_p, particle_volume_m3=v_p, real_particles=n_real,
        requested_particles=n_req, budget=budget, reductions=reductions, fill_fraction=f,
        slab_depth_m=slab, box_width_m=width, characteristic_speed_m_s=v_c,
        speed_rule=speed_rule, youngs_real_Pa=e_real, youngs_Pa=e_dem, youngs_rule=youngs_rule,
        poisson=nu, restitution=powder.restitution, wall_restitution=powder.wall_restitution,
        friction=mu, wall_friction=mu_w, friction_rule=friction_rule,
        rolling_friction=options.rolling_friction, cohesion_J_m3=k, cohesion_rule=cohesion_rule,
        time_step=ts, vibrations=vibs, gravity_m_s2=tuple(scene.operations.gravity_m_s2),
        target_s=target, output_steps=out_steps, restart_steps=restart_steps,
        models=[asdict(c) for c in sel.for_engine("dem")], warnings=warnings)


def _budget_message(where, level, n_real, n_req, budget, reductions, g, d_real) -> str:
    applied = "; ".join(f"{r.name} x {r.factor:.3g}" for r in reductions) or "none"
    fits = []
    f = level.dem.fill_fraction
    f_fit = f * budget / n_req
    f_fit = math.floor(f_fit * 10 ** (2 - math.floor(math.log10(f_fit)))) / \
        10 ** (2 - math.floor(math.log10(f_fit)))
    fits.append(f"{where}.fill_fraction <= {f_fit:.3g} (now {f:g})")
    s = level.dem.diameter_scale
    s_fit = math.ceil(s * (n_req / budget) ** (1 / 3) * 100) / 100
    if s_fit * d_real < g.passage_m() / 5:
        fits.append(f"{where}.diameter_scale >= {s_fit:.4g} (now {s:g})")
    fits.append(f"{where}.max_particles >= {n_req} (now {budget})")
    return (f"{where}.max_particles = {budget}: the reduced particle count {n_req:,} exceeds "
            f"the level's budget of {budget:,} particles (real count {_fmt_count(n_real)}; "
            f"reductions applied: {applied}); a reduction that would fit: " + ", or ".join(fits)
            + "; unit 1 (particles)")


def full_size_projection(plan: DemPlan, particle_steps_per_cpu_s: float) -> dict:
    """CPU time a run without any reduction would need at the measured throughput:
    the real particle count at the real diameter, with E and dt from the same rules,
    for operations.run_time_s of simulated time (fill and settling not counted),
    assuming cost linear in particles x steps on one core."""
    scene, powder = plan.scene, plan.scene.powder
    d = plan.diameter_real_m
    e = physics.softened_youngs_modulus(powder.youngs_modulus_Pa, d, plan.density_kg_m3,
                                        plan.poisson, plan.characteristic_speed_m_s,
                                        plan.options.overlap_fraction)
    rayleigh = physics.rayleigh_time_s(d / 2, plan.density_kg_m3, e, plan.poisson)
    dt = min(plan.time_step.fraction, physics.MAX_TIME_STEP_FRACTION) * rayleigh
    steps = scene.operations.run_time_s / dt
    particle_steps = plan.real_particles * steps
    cpu = particle_steps / particle_steps_per_cpu_s if particle_steps_per_cpu_s > 0 else math.inf
    return {"particles": plan.real_particles, "diameter_m": d, "youngs_modulus_Pa": e,
            "time_step_s": dt, "simulated_s": scene.operations.run_time_s, "steps": steps,
            "particle_steps": particle_steps,
            "particle_steps_per_cpu_s": particle_steps_per_cpu_s, "cpu_s": cpu,
            "cpu_years": cpu / (365.25 * 86400),
            "rule": "real count and diameter, E and dt by the same rules, operations.run_time_s "
                    "simulated, cost linear in particle-steps at this run's measured rate "
                    "(one core; fill and settling not counted)"}
