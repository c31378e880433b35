"""Model only what a scene requires: the model set of each engine, each with its reason.

Everything here is decided from the scene alone, so `powderbench explain`, the engine
adapters and the report all agree on what was active and why.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

from .geldart import GeldartClass, classify
from .schema import Scene

# Paper section 3.2.4: the Schaeffer-type friction of Eq 20 stays reasonable for large
# particles (1.75 mm) vibrated below 40 Hz; for fine powders or faster vibration the
# Srivastava-Sundaresan form (Eq 32) accounts for strain-rate fluctuations.
SS_FRICTION_BELOW_DIAMETER_M = 100e-6
SS_FRICTION_FROM_FREQUENCY_HZ = 40.0


@dataclass(frozen=True)
class Choice:
    name: str       # a stable key, e.g. "cohesion", "vibrating_wall:floor"
    engine: str     # "continuum", "dem" or "both"
    active: bool
    detail: str     # what exactly runs (model names, equations, parameters)
    reason: str     # why, from the scene
    key: str = ""   # the model's name where an engine selects one by it (prose stays free)


@dataclass
class ModelSelection:
    geldart: GeldartClass
    continuum_geometry: str
    choices: list[Choice] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)

    def is_active(self, name: str, engine: str | None = None) -> bool:
        return any(c.active for c in self.choices if c.name == name and
                   (engine is None or c.engine in (engine, "both")))

    def for_engine(self, engine: str) -> list[Choice]:
        return [c for c in self.choices if c.engine in (engine, "both")]

    def to_dict(self) -> dict:
        return {"geldart_group": self.geldart.group, "geldart_reason": self.geldart.reason,
                "continuum_geometry": self.continuum_geometry,
                "choices": [asdict(c) for c in self.choices], "warnings": list(self.warnings)}


def _active_vibrations(scene: Scene):
    return [v for v in scene.operations.vibration if v.frequency_Hz > 0 and v.amplitude_m > 0]


def _gravity_magnitude(scene: Scene) -> float:
    return math.sqrt(sum(c * c for c in scene.operations.gravity_m_s2))


def _is_manipulated(scene: Scene) -> bool:
    m = scene.operations.manipulation
    return m is not None and (m.precession_half_angle_deg > 0 or m.precession_rate_rad_s > 0)


def continuum_geometry(scene: Scene) -> tuple[str, list[str]]:
    """The continuum mesh's dimensionality from the scene's symmetry, and warnings."""
    sym = scene.geometry.symmetry()
    if _is_manipulated(scene):
        if sym in ("axisymmetric", "mirror"):
            return ("3D full domain", [
                f"the geometry is {sym}, but precessing gravity has components across that "
                "symmetry, so the continuum runs the full 3D domain"])
        return ("3D full domain" if sym != "planar" else "2D (one cell deep)", [])
    return {"axisymmetric": ("axisymmetric wedge (1 degree, wedge patches)", []),
            "planar": ("2D (one cell deep, empty front and back)", []),
            "mirror": ("3D half domain (symmetry plane)", []),
            "none": ("3D full domain", [])}[sym]


def select_models(scene: Scene) -> ModelSelection:
    powder, gas = scene.powder, scene.gas
    geldart = classify(powder.solid_density_kg_m3 - gas.density_kg_m3, powder.mean_diameter_m)
    geometry_text, warnings = continuum_geometry(scene)
    sel = ModelSelection(geldart, geometry_text, warnings=list(warnings))
    add = sel.choices.append

    add(Choice("two_fluid_kinetic_theory", "continuum", True,
               "twoPhaseEulerFoam (project build), kineticTheory: Gidaspow viscosity and "
               "conductivity, Lun pressure, Sinclair-Jackson g0, GidaspowErgunWenYu drag",
               "the paper's base model (section 2, Eq 2-23) for every scene"))

    add(Choice("dem_contact", "dem", True,
               "Hertz with tangential history and rolling friction (epsd2)",
               "dense granular contacts of spheres; dry DEM, the gas is not modelled"))

    # Cohesion: Geldart A and C powders are cohesive (paper 3.1); the scene may override.
    vibrations = _active_vibrations(scene)
    mode = powder.cohesion.mode
    cohesive = geldart.cohesive if mode == "auto" else mode == "on"
    if mode == "auto":
        why = f"Geldart group {geldart.group} ({geldart.reason}): " + (
            "cohesive forces matter" if cohesive else "gravity dominates cohesion")
    else:
        why = (f"scene overrides (powder.cohesion.mode = '{mode}'); Geldart group "
               f"{geldart.group} alone would turn it {'on' if geldart.cohesive else 'off'}")
    add(Choice("cohesion", "continuum", cohesive,
               f"cohesive pressure and viscosity, Eq 25-27, C0 = {powder.cohesion.c0:g}", why))
    add(Choice("cohesion", "dem", cohesive,
               "LIGGGHTS cohesion sjkr (cohesion energy density)", why))
    if cohesive and vibrations:
        sel.warnings.append("cohesion with vibration: the paper limits its cohesion model to "
                            "unvibrated Hall flow (section 3.1.2); agglomerate break-up is not modelled")
    if cohesive and powder.cohesion.interparticle_force_N is None:
        sel.warnings.append("cohesion is on but powder.cohesion.interparticle_force_N (N) is not "
                            "given: the continuum cohesion model needs F_ip (Eq 25)")

    # Walls: the vibrating-wall condition only where a wall vibrates.
    g = _gravity_magnitude(scene)
    vibrating = {v.wall: v for v in vibrations}
    for wall in scene.geometry.walls:
        v = vibrating.get(wall)
        spec = scene.walls.get(wall, scene.walls.get("default"))
        spec_text = f"specularity {spec.specularity:g}" if spec else "specularity not given"
        if v is None:
            add(Choice(f"johnson_jackson_wall:{wall}", "continuum", True,
                       f"Johnson-Jackson slip and Theta walls (project's fixed slip; the Theta "
                       f"wall's dissipation with rho_p, as every wall), {spec_text}",
                       "wall does not vibrate"))
            continue
        vrms = v.amplitude_m * 2 * math.pi * v.frequency_Hz / math.sqrt(2)
        gamma = v.amplitude_m * (2 * math.pi * v.frequency_Hz) ** 2 / g if g > 0 else math.inf
        shaking = (f"wall '{wall}' vibrates at {v.frequency_Hz:g} Hz, amplitude "
                   f"{v.amplitude_m:g} m (V_rms = {vrms:.4g} m/s, Gamma = {gamma:.3g})")
        add(Choice(f"vibrating_wall:{wall}", "continuum", "wall_heat_flux" in v.models,
                   f"pseudo-heat-flux Theta wall, Eq 28-30, on '{wall}' only, {spec_text}, "
                   "Johnson-Jackson dissipation with rho_p (dissipation consistent, as every wall)",
                   shaking if "wall_heat_flux" in v.models else
                   "scene asks only for the sinusoidal-gravity representation"))
        add(Choice(f"sinusoidal_gravity:{wall}", "continuum", "sinusoidal_gravity" in v.models,
                   "g(1 - a w^2 sin(w t)) body force on both phases, Eq 31",
                   shaking + "; run as the paper's comparison model" if "sinusoidal_gravity" in
                   v.models else "scene does not ask for the sinusoidal-gravity comparison"))
        add(Choice(f"vibrating_wall:{wall}", "dem", True,
                   f"fix move/mesh wiggle on '{wall}' at the scene's amplitude and frequency",
                   shaking))
    # The same particle momentum equation in every scene: the full grad(p_s)
    add(Choice("theta_pressure_gradient", "continuum", True,
               "particle momentum gets -P grad(Theta) (Lun P), the part of grad p_s that v1912 "
               "twoPhaseEulerFoam leaves out (project solver, granularPressureGradient), faded "
               "out below the level's continuum.theta_gradient_dilute_alpha (default 0.1)",
               "every scene solves the same momentum equations; a heated wall pushes a packed "
               "bed only through grad(Theta), and where the powder is too dilute for kinetic "
               "theory's Theta to be set by collisions the force is faded out"))
    unknown_walls = sorted(set(vibrating) - set(scene.geometry.walls))
    if unknown_walls:  # validation refuses these; kept so explain never drops one silently
        sel.warnings.append(f"vibration on walls the geometry lacks: {unknown_walls}")

    # Friction: Srivastava-Sundaresan where vibration meets fine powder or high frequency,
    # unless the scene names its closure.
    fine = powder.mean_diameter_m < SS_FRICTION_BELOW_DIAMETER_M
    fast = any(v.frequency_Hz >= SS_FRICTION_FROM_FREQUENCY_HZ for v in vibrations)
    use_ss = bool(vibrations) and (fine or fast)
    rheology = powder.rheology
    if rheology.closure != "auto":
        closure = rheology.closure
        why = f"named by the scene (powder.rheology.closure = '{closure}')"
    else:
        closure = "SrivastavaSundaresan" if use_ss else "JohnsonJacksonSchaeffer"
        if use_ss:
            why = ("vibrated " + ("fine powder (d < 100 um)" if fine else "at >= 40 Hz") +
                   ": strain-rate fluctuations theta/d^2 matter (paper 3.2.4)")
        elif vibrations:
            why = "vibrated, but coarse particles below 40 Hz: Eq 20 remains reasonable (paper 3.2.4)"
        else:
            why = "no vibration: no granular-temperature-driven strain fluctuations to add"
    detail = {
        "SrivastavaSundaresan": "Srivastava-Sundaresan frictional viscosity, Eq 32",
        "JohnsonJacksonSchaeffer": "JohnsonJacksonSchaeffer frictional stress (stock), Eq 19-20",
        "muI": (f"mu(I) frictional viscosity, partially regularised (Barker & Gray 2017), "
                f"mu_s {rheology.mu_s}, mu_2 {rheology.mu_2}, I0 {rheology.I0}"
                + (f" ({rheology.source})" if rheology.source else "")
                + "; pressure Eq 19"),
    }[closure]
    add(Choice("friction", "continuum", True, detail, why, key=closure))

    # The Coulomb part of the Johnson-Jackson wall: on where the scene gives a wall angle.
    angle = powder.wall_friction_angle_deg
    wall_on = rheology.wall_friction == "on" or (rheology.wall_friction == "auto" and angle is not None)
    add(Choice("wall_friction", "continuum", wall_on,
               f"Johnson-Jackson wall with Coulomb friction N_f tan({angle:g} deg)" if wall_on else
               "Johnson-Jackson wall, collisional part only (stock)",
               ("powder.wall_friction_angle_deg given" if rheology.wall_friction == "auto"
                else f"powder.rheology.wall_friction = '{rheology.wall_friction}'") if wall_on else
               ("no powder.wall_friction_angle_deg" if rheology.wall_friction == "auto"
                else "powder.rheology.wall_friction = 'off'")))

    # Manipulation: precessing gravity on both phases and the centrifugal term on solids.
    m = scene.operations.manipulation
    precess = m is not None and m.precession_half_angle_deg > 0
    spin = m is not None and m.precession_rate_rad_s > 0
    add(Choice("precessing_gravity", "both", precess,
               (f"gravity on a cone of half-angle {m.precession_half_angle_deg:g} deg at "
                f"{m.precession_rate_rad_s:g} rad/s, Eq 34-37, both phases") if precess else
               "gravity fixed", "scene manipulates the part" if precess else
               "scene does not tilt the part"))
    add(Choice("centrifugal", "continuum", spin,
               f"-rho w x (w x r), Eq 38, particle phase only, w = {m.precession_rate_rad_s:g} rad/s"
               if spin else "none",
               "the part rotates" if spin else "the part does not rotate"))
    return sel
