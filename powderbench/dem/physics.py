"""The DEM's contact parameters from a scene's powder, each by a stated rule.

Every rule here is a plain function with its formula in the docstring; tests/dem checks
them against independent Python references. The rules:

- Rayleigh time (the LIGGGHTS check/timestep/gran form):
      T_R = pi R sqrt(rho / G) / (0.1631 nu + 0.8766),   G = E / (2 (1 + nu)).
- Time step: dt = f T_R with f = `time_step_fraction` (default 0.2; the usual range is
  0.1-0.4); a time step above 0.3 T_R is refused. When a wall vibrates, dt is shortened
  so that one period is a whole number of steps (a multiple of 16), and at least
  MIN_STEPS_PER_PERIOD (20) of them: a period of fewer steps is refined to the next
  multiple of 16 above 20 (32), with a warning naming both step counts, because the wall's
  sinusoidal motion is integrated with an error of order (2 pi / steps)^2 per period
  (at 16 steps 15% of the peak speed; at 32, 4%).
- Young's modulus softened for cost: E_dem = min(E_real, E_eps), where E_eps is the
  modulus at which a head-on Hertz impact of two DEM particles at the scene's
  characteristic speed v_c overlaps by eps = `overlap_fraction` (default 1%) of the
  diameter (Hertz impact theory):
      delta_max = (15 m* v_c^2 / (16 E* sqrt(R*)))^(2/5),
      m* = m/2, R* = R/2, E* = E / (2 (1 - nu^2)).
  v_c = max(sqrt(g D_open), A omega): the speed of the flow through the narrowest opening
  D_open (Beverloo's velocity scale) or the peak speed of a vibrating wall.
  With this rule T_R ~ R eps^(5/4) / v_c, independent of the density.
  Where cohesion is on, E is also at least E_coh, the modulus at which the Hertz force at
  that overlap is `cohesion_stiffness_ratio` (3) times the sjkr cohesion force there:
  a softer particle would let cohesion pull contacts far deeper than eps d and release
  more energy per contact than the particles' weight can dissipate (measured: 1 m/s
  particles in a "settling" fill at Bo ~ 1000).
- Sliding friction from the continuum's friction angle (Mohr-Coulomb):
      mu_s = tan(phi)   (particle-particle, powder.friction_angle_deg)
      mu_w = tan(phi_w) (particle-wall, powder.wall_friction_angle_deg, phi when absent)
- Restitution: the scene's powder.restitution (particle-particle) and
  powder.wall_restitution (particle-wall), unchanged by any reduction (dimensionless).
- Rolling friction: EPSD2 with a constant mu_r = `rolling_friction` (default 0.05; the
  scenes give no rolling resistance, 0.05 is a usual value for near-spherical grains).
- Cohesion (LIGGGHTS sjkr, F = k A with A the contact area, pi R delta for equal spheres):
  the Bond number Bo = F_coh / (m g) is kept when particles are enlarged by s. At fixed
  delta/d this needs k_dem = s k_real. k_real is powder.cohesion.energy_density_J_m3 when
  given, otherwise k_real = F_ip / (pi R eps d) from powder.cohesion.interparticle_force_N
  at the reference overlap eps d of the softening rule.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

#: the time step may be at most this fraction of the Rayleigh time
MAX_TIME_STEP_FRACTION = 0.3
#: a vibration period is resolved by at least this many time steps (issue 7); fewer are
#: refined (not refused: the finer step is always safe, only dearer)
MIN_STEPS_PER_PERIOD = 20


@dataclass(frozen=True)
class DemOptions:
    """Engine knobs that are not part of a scene, each with a stated default."""

    time_step_fraction: float = 0.2     # dt / Rayleigh time
    time_step_s: float | None = None    # an explicit time step instead (still checked)
    overlap_fraction: float = 0.01      # softening rule: impact overlap / diameter
    rolling_friction: float = 0.05      # EPSD2 coefficient mu_r
    slab_diameters: float = 5.0         # periodic slab depth, in DEM diameters, at most
    settle_speed_fraction: float = 0.02  # settled: rms speed < this x sqrt(g d)
    max_settle_s: float = 0.5           # give up settling after this simulated time
    stall_s: float = 0.1                # arrested flow: nothing through the orifice for
                                        # max(stall_s, 4 x free fall through the domain)
    empty_fraction: float = 0.005       # a hopper counts as emptied below this share
    seed: int = 32452843                # insertion seed (a prime > 10000)
    cohesion_stiffness_ratio: float = 3.0  # Hertz / cohesion force at eps d, at least
    insertion_overlap_check: bool = True  # LIGGGHTS insert/pack overlapcheck; off only to
                                        # test that an overlapping insertion is caught

    def __post_init__(self) -> None:
        check_seed(self.seed)


class DemRefusal(ValueError):
    """A scene/level/option the DEM will not run; the message names field, value,
    allowed range and unit."""


#: the seeds of the particle template and distribution (dem/deck.py): LIGGGHTS wants every
#: random seed of an insertion different
TEMPLATE_SEEDS = (15485863, 15485867)


def check_seed(seed) -> None:
    """LIGGGHTS takes a prime above 10000 as a random seed, different from the others."""
    ok = isinstance(seed, int) and seed > 10000 and seed not in TEMPLATE_SEEDS and \
        all(seed % k for k in range(2, math.isqrt(seed) + 1))
    if not ok:
        raise DemRefusal(f"options.seed = {seed!r}: allowed a prime > 10000 other than "
                         f"{' and '.join(map(str, TEMPLATE_SEEDS))} (the particle template's); "
                         "unit 1 (e.g. 32452843, 49979687, 86028121)")


def shear_modulus(youngs_modulus_Pa: float, poisson_ratio: float) -> float:
    return youngs_modulus_Pa / (2.0 * (1.0 + poisson_ratio))


def rayleigh_time_s(radius_m: float, density_kg_m3: float, youngs_modulus_Pa: float,
                    poisson_ratio: float) -> float:
    """T_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766) (as LIGGGHTS check/timestep/gran)."""
    G = shear_modulus(youngs_modulus_Pa, poisson_ratio)
    return math.pi * radius_m * math.sqrt(density_kg_m3 / G) / (0.1631 * poisson_ratio + 0.8766)


def effective_modulus(youngs_modulus_Pa: float, poisson_ratio: float) -> float:
    """E* of two particles of the same material."""
    return youngs_modulus_Pa / (2.0 * (1.0 - poisson_ratio ** 2))


def hertz_impact_overlap_m(diameter_m: float, density_kg_m3: float, youngs_modulus_Pa: float,
                           poisson_ratio: float, speed_m_s: float) -> float:
    """Maximum overlap of a head-on Hertz impact of two equal spheres at relative speed v."""
    r = diameter_m / 2
    m = density_kg_m3 * math.pi / 6 * diameter_m ** 3
    m_eff, r_eff = m / 2, r / 2
    e_eff = effective_modulus(youngs_modulus_Pa, poisson_ratio)
    return (15 * m_eff * speed_m_s ** 2 / (16 * e_eff * math.sqrt(r_eff))) ** 0.4


def youngs_modulus_for_overlap(diameter_m: float, density_kg_m3: float, poisson_ratio: float,
                               speed_m_s: float, overlap_fraction: float) -> float:
    """E at which hertz_impact_overlap_m equals overlap_fraction x diameter."""
    r = diameter_m / 2
    m = density_kg_m3 * math.pi / 6 * diameter_m ** 3
    delta = overlap_fraction * diameter_m
    e_eff = 15 * (m / 2) * speed_m_s ** 2 / (16 * math.sqrt(r / 2) * delta ** 2.5)
    return e_eff * 2.0 * (1.0 - poisson_ratio ** 2)


def softened_youngs_modulus(real_Pa: float, diameter_m: float, density_kg_m3: float,
                            poisson_ratio: float, speed_m_s: float,
                            overlap_fraction: float) -> float:
    """E_dem = min(E_real, E at which the impact overlap is overlap_fraction of d)."""
    return min(real_Pa, youngs_modulus_for_overlap(diameter_m, density_kg_m3, poisson_ratio,
                                                   speed_m_s, overlap_fraction))


def hertz_force_N(diameter_m: float, youngs_modulus_Pa: float, poisson_ratio: float,
                  overlap_m: float) -> float:
    """F = 4/3 E* sqrt(R*) delta^1.5 for two equal spheres."""
    return 4.0 / 3.0 * effective_modulus(youngs_modulus_Pa, poisson_ratio) * \
        math.sqrt(diameter_m / 4) * overlap_m ** 1.5


def sjkr_force_N(diameter_m: float, energy_density_J_m3: float, overlap_m: float) -> float:
    """F = k A with the contact area A = pi R delta (equal spheres, to first order)."""
    return energy_density_J_m3 * math.pi * diameter_m / 2 * overlap_m


def youngs_modulus_for_cohesion(diameter_m: float, poisson_ratio: float,
                                energy_density_J_m3: float, overlap_fraction: float,
                                ratio: float) -> float:
    """E at which hertz_force_N(eps d) = ratio x sjkr_force_N(eps d)."""
    delta = overlap_fraction * diameter_m
    f = ratio * sjkr_force_N(diameter_m, energy_density_J_m3, delta)
    e_eff = f / (4.0 / 3.0 * math.sqrt(diameter_m / 4) * delta ** 1.5)
    return e_eff * 2.0 * (1.0 - poisson_ratio ** 2)


def sliding_friction(friction_angle_deg: float) -> float:
    """mu = tan(phi): the Coulomb friction equivalent of a friction angle."""
    return math.tan(math.radians(friction_angle_deg))


def cohesion_energy_density(scale: float, diameter_real_m: float, overlap_fraction: float,
                            energy_density_J_m3: float | None,
                            interparticle_force_N: float | None) -> tuple[float, str]:
    """k_dem for sjkr with the law it follows (see the module docstring)."""
    if energy_density_J_m3 is not None:
        return scale * energy_density_J_m3, (
            f"k_dem = s k = {scale:g} x {energy_density_J_m3:g} J/m3 (powder.cohesion."
            "energy_density_J_m3), keeping the Bond number F/(m g) at fixed delta/d")
    if interparticle_force_N is None:
        raise DemRefusal(
            "powder.cohesion = (missing): DEM cohesion (sjkr) needs "
            "powder.cohesion.energy_density_J_m3 (J/m3, >= 0) or "
            "powder.cohesion.interparticle_force_N (N, > 0)")
    r = diameter_real_m / 2
    k_real = interparticle_force_N / (math.pi * r * overlap_fraction * diameter_real_m)
    return scale * k_real, (
        f"k_real = F_ip / (pi R eps d) = {interparticle_force_N:g} N / (pi x {r:g} m x "
        f"{overlap_fraction:g} x {diameter_real_m:g} m) = {k_real:.4g} J/m3; "
        f"k_dem = s k_real with s = {scale:g}, keeping the Bond number F/(m g)")


@dataclass(frozen=True)
class TimeStep:
    dt_s: float
    rayleigh_s: float
    fraction: float              # dt / T_R actually used
    steps_per_period: int | None  # when a wall vibrates
    rule: str
    refined: str = ""            # why dt was refined below f T_R for a vibration, if it was


def choose_time_step(rayleigh_s: float, options: DemOptions,
                     vibration_period_s: float | None = None) -> TimeStep:
    """dt = f T_R (or the explicit option), shortened to divide a vibration period."""
    if options.time_step_s is not None:
        dt, rule = options.time_step_s, f"explicit time step {options.time_step_s:g} s"
        field, value, unit = "time_step_s", options.time_step_s, "s"
    else:
        f = options.time_step_fraction
        if not 0 < f:
            raise DemRefusal(f"options.time_step_fraction = {f!r}: out of range; allowed in "
                             f"(0, {MAX_TIME_STEP_FRACTION}]; unit 1 (of the Rayleigh time)")
        dt, rule = f * rayleigh_s, f"dt = {f:g} x Rayleigh time"
        field, value, unit = "time_step_fraction", f, "1"
    if dt > MAX_TIME_STEP_FRACTION * rayleigh_s * (1 + 1e-12):
        raise DemRefusal(
            f"options.{field} = {value!r}: the time step {dt:.4g} s would be "
            f"{dt / rayleigh_s:.3g} of the Rayleigh time {rayleigh_s:.4g} s; allowed "
            f"<= {MAX_TIME_STEP_FRACTION} x Rayleigh time = "
            f"{MAX_TIME_STEP_FRACTION * rayleigh_s:.4g} s; unit {unit}")
    steps = None
    refined = ""
    if vibration_period_s:
        natural = vibration_period_s / dt
        steps = 16 * math.ceil(max(natural, MIN_STEPS_PER_PERIOD) / 16)
        if natural < MIN_STEPS_PER_PERIOD:
            refined = (f"vibration period {vibration_period_s:.4g} s is {natural:.3g} time steps "
                       f"of {dt:.4g} s, under {MIN_STEPS_PER_PERIOD}: the time step is refined "
                       f"to period / {steps} = {vibration_period_s / steps:.4g} s "
                       f"({vibration_period_s / steps / rayleigh_s:.3g} of the Rayleigh time), "
                       f"{steps / natural:.3g} x the cost")
        dt = vibration_period_s / steps
        rule += f", shortened to {steps} steps per vibration period"
    return TimeStep(dt, rayleigh_s, dt / rayleigh_s, steps, rule, refined)
