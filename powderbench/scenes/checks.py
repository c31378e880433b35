"""Checks that relate several fields of a parsed scene.

Each returns Problems rather than raising, so that `powderbench validate` reports every
problem of a scene in one go.
"""
from __future__ import annotations

import math

from .errors import Problem
from .schema import Scene

REQUIRED_LEVELS = ("smoke", "standard")


def packing_problems(scene: Scene) -> list[Problem]:
    p = scene.powder
    out = []
    if p.alpha_min_friction >= p.alpha_max:
        out.append(Problem("powder.alpha_min_friction", p.alpha_min_friction,
                           f"must be < powder.alpha_max = {p.alpha_max}; allowed in (0, "
                           f"{p.alpha_max}); unit 1 (solids volume fraction)"))
    if scene.fill.solids_fraction > p.alpha_max:
        out.append(Problem("fill.solids_fraction", scene.fill.solids_fraction,
                           f"must be <= powder.alpha_max = {p.alpha_max}; unit 1"))
    return out


def rheology_problems(scene: Scene) -> list[Problem]:
    """mu(I) needs its three parameters, ordered mu_2 > mu_s (the rise with I)."""
    r = scene.powder.rheology
    out = []
    if r.closure == "muI":
        for key in ("mu_s", "mu_2", "I0"):
            if getattr(r, key) is None:
                out.append(Problem(f"powder.rheology.{key}", None,
                                   "required by closure 'muI'; allowed > 0; unit 1"))
    if r.mu_s is not None and r.mu_2 is not None and r.mu_2 <= r.mu_s:
        out.append(Problem("powder.rheology.mu_2", r.mu_2,
                           f"must be > powder.rheology.mu_s = {r.mu_s}; unit 1"))
    if r.wall_friction == "on" and scene.powder.wall_friction_angle_deg is None:
        out.append(Problem("powder.wall_friction_angle_deg", None,
                           "required by powder.rheology.wall_friction = 'on'; allowed in "
                           "(0, 90); unit deg"))
    return out


def size_problems(scene: Scene) -> list[Problem]:
    d = scene.powder.mean_diameter_m
    out = []
    passage = scene.geometry.passage_m()
    if passage <= d:
        out.append(Problem(scene.geometry.passage_field(), passage if "radius" not in
                           scene.geometry.passage_field() else passage / 2,
                           f"the opening ({passage:.6g} m across) must be larger than the "
                           f"particle diameter powder.mean_diameter_m = {d:.6g} m; unit m"))
    for field, value, message in scene.geometry.consistency_problems():
        out.append(Problem(field, value, message))
    return out


#: the largest dimensionless vibration acceleration Gamma = A (2 pi f)^2 / g accepted: the
#: stability matrix's 10 kHz case runs at 400; a bed far beyond is a gas the models here
#: were not built for, and its time steps shrink with 1/f
GAMMA_MAX = 1000.0
#: peak wall speed A omega: the wavy duct's continuum held at 3.22 m/s (1.25 mm at 410 Hz)
#: and failed at 3.50 m/s (445 Hz) on a negative gas temperature within 0.2 ms; the
#: vibrated box held to 12.6 m/s and failed at 15.6 m/s the same way
MAX_WALL_SPEED_M_S = 3.2
#: a vibration's amplitude at most this share of the geometry's height
AMPLITUDE_SHARE = 0.25
#: vibration cycles a level may ask for: the continuum takes 48 steps a cycle, so at most
#: 4.8 million steps
MAX_CYCLES_PER_LEVEL = 1e5


def geometry_height_m(geometry) -> float:
    """The geometry's overall height (m), whatever its kind."""
    if hasattr(geometry, "total_height_m"):
        return geometry.total_height_m
    if hasattr(geometry, "wavelengths"):      # the wavy duct: hopper, duct and outlet box
        return geometry.hopper_height_m + geometry.wavelengths * geometry.wavelength_m + \
            geometry.outlet_height_m
    return geometry.height_m


def _vibration_size_problems(scene: Scene, i: int, v) -> list[Problem]:
    where, out = f"operations.vibration.{i}", []
    if not (v.frequency_Hz > 0 and v.amplitude_m > 0):
        return out
    g = math.sqrt(sum(c * c for c in scene.operations.gravity_m_s2)) or 9.81
    omega = 2 * math.pi * v.frequency_Hz
    gamma = v.amplitude_m * omega ** 2 / g
    if gamma > GAMMA_MAX:
        out.append(Problem(f"{where}.amplitude_m", v.amplitude_m,
                           f"Gamma = A (2 pi f)^2 / g = {gamma:.4g} at {v.frequency_Hz:g} Hz; allowed "
                           f"Gamma <= {GAMMA_MAX:g}, i.e. amplitude <= {GAMMA_MAX * g / omega ** 2:.4g} m "
                           "at this frequency; unit m"))
    speed = v.amplitude_m * omega
    if speed > MAX_WALL_SPEED_M_S:
        out.append(Problem(f"{where}.amplitude_m", v.amplitude_m,
                           f"peak wall speed A (2 pi f) = {speed:.4g} m/s at {v.frequency_Hz:g} Hz; "
                           f"allowed <= {MAX_WALL_SPEED_M_S:g} m/s, i.e. amplitude <= "
                           f"{MAX_WALL_SPEED_M_S / omega:.4g} m at this frequency; unit m"))
    height = geometry_height_m(scene.geometry)
    if v.amplitude_m > AMPLITUDE_SHARE * height:
        out.append(Problem(f"{where}.amplitude_m", v.amplitude_m,
                           f"larger than {AMPLITUDE_SHARE:g} of the geometry's height "
                           f"({height:.4g} m); allowed <= {AMPLITUDE_SHARE * height:.4g} m; unit m"))
    for name, level in scene.levels.items():
        cycles = level.simulated_time_s * v.frequency_Hz
        if cycles > MAX_CYCLES_PER_LEVEL:
            out.append(Problem(f"levels.{name}.simulated_time_s", level.simulated_time_s,
                               f"{cycles:.4g} cycles of the {v.frequency_Hz:g} Hz vibration; allowed "
                               f"<= {MAX_CYCLES_PER_LEVEL:g} cycles, i.e. <= "
                               f"{MAX_CYCLES_PER_LEVEL / v.frequency_Hz:.4g} s at this frequency; unit s"))
    return out


def operation_problems(scene: Scene) -> list[Problem]:
    out = []
    walls = scene.geometry.walls
    for i, v in enumerate(scene.operations.vibration):
        out += _vibration_size_problems(scene, i, v)
        where = f"operations.vibration.{i}"
        if v.wall not in walls:
            out.append(Problem(f"{where}.wall", v.wall,
                               f"not a wall of geometry kind '{scene.geometry.kind}'; "
                               f"allowed: {', '.join(walls)}"))
        if v.frequency_Hz > 0 and v.amplitude_m == 0:
            out.append(Problem(f"{where}.amplitude_m", v.amplitude_m,
                               f"a vibration at frequency_Hz = {v.frequency_Hz} needs an "
                               "amplitude; allowed > 0 m; unit m"))
        if v.amplitude_m > 0 and v.frequency_Hz == 0:
            out.append(Problem(f"{where}.frequency_Hz", v.frequency_Hz,
                               f"a vibration of amplitude_m = {v.amplitude_m} needs a "
                               "frequency; allowed > 0 Hz; unit Hz"))
    for name in scene.walls:
        if name not in walls and name != "default":
            out.append(Problem(f"walls.{name}", name,
                               f"not a wall of geometry kind '{scene.geometry.kind}'; "
                               f"allowed: default, {', '.join(walls)}"))
    g = scene.operations.gravity_m_s2
    if scene.operations.manipulation is not None and sum(c * c for c in g) == 0:
        out.append(Problem("operations.gravity_m_s2", g,
                           "a manipulation precesses gravity, which must then be non-zero; unit m/s2"))
    return out


def top_area_m2(geometry) -> float:
    """The cross-section of the fill region at its top: its widest (the funnel and the
    slot hopper widen upwards; the boxes are prisms)."""
    kind = geometry.kind
    if kind == "conical_funnel":
        return math.pi * geometry.top_radius_m ** 2
    if kind == "slot_hopper":
        return geometry.top_width_m * geometry.depth_m
    if kind == "wavy_duct":
        return geometry.hopper_width_m ** 2
    return geometry.width_m * geometry.depth_m


def _coarsest_cell(scene: Scene) -> tuple[str, float]:
    """(field, value) of the largest continuum cell over the scene's levels."""
    name, level = max(scene.levels.items(), key=lambda kv: kv[1].continuum.cell_size_m)
    return f"levels.{name}.continuum.cell_size_m", level.continuum.cell_size_m


def fill_problems(scene: Scene) -> list[Problem]:
    """The fill fits in the geometry below a headspace of one coarsest continuum cell, and
    is at least one layer of those cells. A fill in the top row of cells, against the open
    top, compacts past alphaMax + 0.01 in its first 0.01 s (the conical hopper full: 0.6302;
    0.5624 one row lower); a smaller one fills no cell, and the continuum starts empty."""
    f = scene.fill
    if (f.mass_kg is None) == (f.height_m is None):
        return [Problem("fill", {"mass_kg": f.mass_kg, "height_m": f.height_m},
                        "give exactly one of fill.mass_kg (kg, > 0) and fill.height_m (m, > 0)")]
    height = geometry_height_m(scene.geometry)
    cell_field, cell = _coarsest_cell(scene) if scene.levels else ("", 0.0)
    layer = f"one layer of the coarsest continuum cells ({cell_field} = {cell:g} m)"
    headspace = f"below a headspace of one of those cells ({cell_field} = {cell:g} m)"
    if f.height_m is not None:
        highest = height - cell
        if f.height_m > highest:
            return [Problem("fill.height_m", f.height_m,
                            f"does not fit: the geometry is {height:.4g} m high, and the fill stays "
                            f"{headspace}; allowed [{cell:.4g}, {highest:.4g}] m")]
        if f.height_m < cell:
            return [Problem("fill.height_m", f.height_m,
                            f"is less than {layer}; allowed [{cell:.4g}, {highest:.4g}] m")]
    if f.mass_kg is not None:
        per_m3 = f.solids_fraction * scene.powder.solid_density_kg_m3
        capacity = max(0.0, scene.geometry.fill_capacity_m3() - top_area_m2(scene.geometry) * cell) * per_m3
        # one cell high over the geometry's mean cross-section
        smallest = scene.geometry.fill_capacity_m3() * per_m3 * min(1.0, cell / height)
        if f.mass_kg > capacity:
            return [Problem("fill.mass_kg", f.mass_kg,
                            f"does not fit: the geometry holds {capacity:.4g} kg of this powder at "
                            f"fill.solids_fraction = {f.solids_fraction} {headspace}; allowed "
                            f"[{smallest:.4g}, {capacity:.4g}] kg")]
        if f.mass_kg < smallest:
            return [Problem("fill.mass_kg", f.mass_kg,
                            f"is less than {layer} over the geometry's mean cross-section at "
                            f"fill.solids_fraction = {f.solids_fraction}; allowed "
                            f"[{smallest:.4g}, {capacity:.4g}] kg")]
    return []


def level_problems(scene: Scene) -> list[Problem]:
    out = [Problem(f"levels.{name}", None, "required level is missing")
           for name in REQUIRED_LEVELS if name not in scene.levels]
    passage = scene.geometry.passage_m()
    if passage <= scene.powder.mean_diameter_m:
        return out  # size_problems already names the root cause
    for name, level in scene.levels.items():
        d_dem = scene.powder.mean_diameter_m * level.dem.diameter_scale
        if d_dem >= passage:
            out.append(Problem(f"levels.{name}.dem.diameter_scale", level.dem.diameter_scale,
                               f"scaled DEM particles ({d_dem:.6g} m) would not pass the "
                               f"opening of {passage:.6g} m; allowed < "
                               f"{passage / scene.powder.mean_diameter_m:.6g}; unit 1"))
    return out


def sweep_problems(scene: Scene) -> list[Problem]:
    if scene.sweep is None:
        return []
    node: object = scene
    for part in scene.sweep.field.split("."):
        if part.isdigit() and isinstance(node, tuple) and int(part) < len(node):
            node = node[int(part)]
        elif hasattr(node, part) and part in type(node).model_fields:
            node = getattr(node, part)
        else:
            return [Problem("sweep.field", scene.sweep.field,
                            f"'{part}' is not a field of the scene at that place")]
    if not isinstance(node, (int, float)) or isinstance(node, bool):   # a switch is no number
        return [Problem("sweep.field", scene.sweep.field, "must name a numeric scene field")]
    return []


#: a ladder needs three rungs for an observed order (Roache), refined by a constant ratio of
#: at least 1.5 (smaller ratios leave the differences between rungs inside the noise)
LADDER_MIN_RUNGS = 3
LADDER_MIN_RATIO = 1.5
LADDER_RATIO_TOLERANCE = 0.02    # relative: "constant" ratio up to rounding in the file


def _inside(v: float, lower: float, upper: float | None, lower_inclusive: bool) -> bool:
    return (v >= lower if lower_inclusive else v > lower) and (upper is None or v <= upper)


def _bounds(lower: float, upper: float | None, lower_inclusive: bool) -> str:
    if upper is None:
        return f"{'>=' if lower_inclusive else '>'} {lower:g}"
    return f"{'[' if lower_inclusive else '('}{lower:g}, {upper:g}]"


def _ratio_problems(field: str, values: tuple[float, ...], unit: str, increasing: bool,
                    lower: float, upper: float | None = None,
                    lower_inclusive: bool = False) -> list[Problem]:
    """Problems of one ladder list: enough rungs, inside the bounds, ordered coarse to
    fine, with one refinement ratio >= LADDER_MIN_RATIO."""
    bounds = _bounds(lower, upper, lower_inclusive)
    if any(not _inside(v, lower, upper, lower_inclusive) for v in values):
        return [Problem(field, list(values), f"every rung must be {bounds}; unit {unit}"
                        .replace("be (", "be in (").replace("be [", "be in ["))]
    if len(values) < LADDER_MIN_RUNGS:
        return [Problem(field, list(values), f"needs at least {LADDER_MIN_RUNGS} rungs (an "
                        f"observed order needs three); allowed: {LADDER_MIN_RUNGS} or more "
                        f"values {bounds}; unit {unit}")]
    ratios = [b / a if increasing else a / b for a, b in zip(values, values[1:])]
    order = "increasing (coarse to fine)" if increasing else "decreasing (coarse to fine)"
    if any(r <= 1 for r in ratios):
        return [Problem(field, list(values), f"must be strictly {order}; unit {unit}")]
    r0 = ratios[0]
    if r0 < LADDER_MIN_RATIO * (1 - 1e-4):  # 1e-4: a ratio written with 5 digits
        return [Problem(field, list(values), f"refinement ratio {r0:.6g} between rungs 0 and 1; "
                        f"allowed >= {LADDER_MIN_RATIO:g}; unit 1 (ratio of {unit})")]
    if any(abs(r / r0 - 1) > LADDER_RATIO_TOLERANCE for r in ratios):
        shown = ", ".join(f"{r:.4g}" for r in ratios)
        return [Problem(field, list(values), f"refinement ratios {shown} are not constant; "
                        f"allowed: one ratio >= {LADDER_MIN_RATIO:g} within "
                        f"{100 * LADDER_RATIO_TOLERANCE:g}%, e.g. h, h/r, h/r^2; unit 1 "
                        f"(ratio of {unit})")]
    return []


def ladder_problems(scene: Scene) -> list[Problem]:
    lad = scene.ladder
    if lad is None:
        return []
    out = []
    if lad.base_level not in scene.levels:
        return [Problem("ladder.base_level", lad.base_level,
                        f"not a level of the scene; allowed: {', '.join(scene.levels)}")]
    if lad.continuum.cell_size_m is not None:
        out += _ratio_problems("ladder.continuum.cell_size_m", lad.continuum.cell_size_m, "m",
                               increasing=False, lower=0.0)
    # (values, finer is larger, lower bound, upper bound, lower bound allowed)
    dem = {"diameter_scale": (lad.dem.diameter_scale, False, 1.0, None, True),
           "fill_fraction": (lad.dem.fill_fraction, True, 0.0, 1.0, False)}
    varying = [k for k, (v, *_) in dem.items() if v is not None and len(v) > 1]
    if len(varying) > 1:
        out.append(Problem("ladder.dem.diameter_scale", list(lad.dem.diameter_scale),
                           "a DEM ladder varies one knob, so that its refinement ratio is "
                           "defined: give ladder.dem.fill_fraction (or this) as one value; "
                           "unit 1"))
    for key, (values, increasing, lower, upper, inclusive) in dem.items():
        if values is None:
            continue
        if key in varying:
            out += _ratio_problems(f"ladder.dem.{key}", values, "1", increasing, lower, upper, inclusive)
        elif any(not _inside(v, lower, upper, inclusive) for v in values):
            out.append(Problem(f"ladder.dem.{key}", list(values),
                               f"must be {_bounds(lower, upper, inclusive)}; unit 1"))
    if lad.dem.diameter_scale:
        passage, d = scene.geometry.passage_m(), scene.powder.mean_diameter_m
        big = max(lad.dem.diameter_scale)
        if big * d >= passage:
            out.append(Problem("ladder.dem.diameter_scale", list(lad.dem.diameter_scale),
                               f"the largest DEM particles ({big * d:.6g} m) would not pass the "
                               f"opening of {passage:.6g} m; allowed < {passage / d:.6g}; unit 1"))
    for knob, values in lad.knobs.items():
        if len(values) < LADDER_MIN_RUNGS or len(set(values)) != len(values) or min(values) <= 0:
            out.append(Problem(f"ladder.knobs.{knob}", list(values),
                               f"a speed knob needs at least {LADDER_MIN_RUNGS} distinct values, "
                               "each > 0 (the convergence of its metric is judged on them)"))
    if scene.sweep is not None and lad.sweep_value is None and \
            (lad.continuum.cell_size_m or varying or lad.knobs):
        out.append(Problem("ladder.sweep_value", None,
                           f"the scene sweeps {scene.sweep.field}: say at which value the "
                           f"ladder runs; allowed: a number, e.g. one of "
                           f"{', '.join(f'{v:g}' for v in scene.sweep.values)}"))
    if lad.sweep_value is not None and scene.sweep is None:
        out.append(Problem("ladder.sweep_value", lad.sweep_value,
                           "the scene has no [sweep]; remove ladder.sweep_value"))
    models = {m for v in scene.operations.vibration for m in v.models}
    if lad.vibration_model is not None and lad.vibration_model not in models:
        out.append(Problem("ladder.vibration_model", lad.vibration_model,
                           f"the scene's vibrations use {', '.join(sorted(models)) or 'no model'}; "
                           "allowed: one of those"))
    return out


ALL_CHECKS = (packing_problems, rheology_problems, size_problems, operation_problems, fill_problems,
              level_problems, sweep_problems, ladder_problems)


def scene_problems(scene: Scene) -> list[Problem]:
    return [p for check in ALL_CHECKS for p in check(scene)]
