"""A scene's [ladder] as ordinary levels: rung i of an engine is level `ladder<i>`, built
from the ladder's base level with only the ladder's knob changed, in a scene that holds
that one level. The engines run it like any level, so results land in
results/<scene>/<engine>/ladder<i>/ with the usual run.json and timeseries.csv, and reuse
(by scene and code hash) and resume come from the runners themselves.

Each rung's scene keeps only its own level and drops the ladder, so that editing one rung
(or another level) does not invalidate the others' results. A scene with a sweep runs its
ladder at one sweep value (ladder.sweep_value), and a scene with several continuum
vibration representations at one of them (ladder.vibration_model): a ladder is about
resolution, not about the sweep.
"""
from __future__ import annotations

from dataclasses import dataclass

from .. import engines
from ..scenes import Scene
from ..scenes.overrides import set_field
from ..scenes.schema import Level

#: the competing engines (a reference engine has no ladder and no study runs)
ENGINES = engines.models()

#: mesh dimension of the continuum's meshes for the representative cell size h = (A/N)^(1/D):
#: wedges and plane scenes are one cell deep, so 2 (the wavy duct, 3D, has no ladder)
CONTINUUM_MESH_DIMENSION = 2


@dataclass(frozen=True)
class Rung:
    scene_name: str
    engine: str
    index: int
    level_name: str           # "ladder<i>"
    level: Level
    scene: Scene              # the scene this rung runs (one level: level_name)
    knob: str                 # the ladder field that varies, e.g. "continuum.cell_size_m"
    value: float              # its value at this rung
    h: float                  # refinement parameter, -> 0 at the limit the ladder tends to
    h_rule: str
    #: engine run options of this rung (a DEM option knob), as (name, value) pairs
    options: tuple = ()
    kind: str = "ladder"      # "ladder": a resolution rung; "knob": a speed-knob rung

    @property
    def label(self) -> str:
        return f"{self.scene_name}/{self.engine}/{self.level_name}"

    @property
    def option_dict(self) -> dict:
        return dict(self.options)


def level_name(index: int) -> str:
    return f"ladder{index}"


def dem_knob(scene: Scene) -> str | None:
    """The DEM knob the ladder varies (checks.py allows one)."""
    lad = scene.ladder
    if lad is None:
        return None
    for key in ("diameter_scale", "fill_fraction"):
        values = getattr(lad.dem, key)
        if values is not None and len(values) > 1:
            return f"dem.{key}"
    return None


def has_ladder(scene: Scene, engine: str) -> bool:
    lad = scene.ladder
    if lad is None:
        return False
    return bool(lad.continuum.cell_size_m) if engine == "continuum" else dem_knob(scene) is not None


def _pick(values: tuple[float, ...] | None, i: int, default: float) -> float:
    if not values:
        return default
    return values[i] if len(values) > 1 else values[0]


def _rung_scene(scene: Scene, name: str, level: Level) -> Scene:
    data = scene.model_dump(mode="python")
    data["ladder"] = None
    lad = scene.ladder
    if scene.sweep is not None and lad.sweep_value is not None:
        set_field(data, scene.sweep.field, lad.sweep_value)
    data["sweep"] = None
    if lad.vibration_model is not None:
        for v in data["operations"]["vibration"]:
            if lad.vibration_model in v["models"]:
                v["models"] = [lad.vibration_model]
    data["levels"] = {name: level.model_dump(mode="python")}
    # the scene itself passed every check (load_scene); the rung's own values were checked
    # with the ladder (checks.ladder_problems); the rung scene lacks the required smoke and
    # standard levels on purpose (see the module docstring), so no full re-check here
    return Scene.model_validate(data)


def rungs(scene: Scene, engine: str) -> list[Rung]:
    """The rungs of one engine, coarse to fine ([] when the scene has no such ladder)."""
    if not has_ladder(scene, engine):
        return []
    lad = scene.ladder
    base = scene.levels[lad.base_level]
    out = []
    if engine == "continuum":
        time_s = lad.continuum.simulated_time_s or base.simulated_time_s
        for i, h in enumerate(lad.continuum.cell_size_m):
            level = base.model_copy(update={
                "continuum": base.continuum.model_copy(update={"cell_size_m": h}),
                "simulated_time_s": time_s})
            name = level_name(i)
            out.append(Rung(scene.name, engine, i, name, level, _rung_scene(scene, name, level),
                            "continuum.cell_size_m", h, h,
                            "h = continuum cell size (m); the limit h -> 0 is the mesh-"
                            "converged continuum solution"))
        return out
    knob = dem_knob(scene)
    n = len(getattr(lad.dem, knob.removeprefix("dem.")))
    time_s = lad.dem.simulated_time_s or base.simulated_time_s
    for i in range(n):
        s = _pick(lad.dem.diameter_scale, i, base.dem.diameter_scale)
        f = _pick(lad.dem.fill_fraction, i, base.dem.fill_fraction)
        dem = {"diameter_scale": s, "fill_fraction": f}
        if lad.dem.max_particles:
            dem["max_particles"] = lad.dem.max_particles
        level = base.model_copy(update={"dem": base.dem.model_copy(update=dem),
                                        "simulated_time_s": time_s})
        name = level_name(i)
        if knob == "dem.diameter_scale":
            h, rule = s * scene.powder.mean_diameter_m, (
                "h = DEM particle diameter (m); the limit h -> 0 stands for the real powder "
                f"(d = {scene.powder.mean_diameter_m:g} m) where that is far below the coarse rungs")
        else:
            h, rule = 1.0 / f, ("h = 1 / dem.fill_fraction (the fill or box-width reduction); "
                                "the limit h -> 0 is an unlimited fill / an unbounded box, "
                                "which the pseudo-steady rate and the local bed height stand for")
        out.append(Rung(scene.name, engine, i, name, level, _rung_scene(scene, name, level),
                        knob, s if knob == "dem.diameter_scale" else f, h, rule))
    return out


#: each speed knob: where it is set ("continuum" / "dem": the base level's engine table;
#: "option": a DEM run option), and h, the refinement parameter (-> 0 at the limit the
#: knob's rungs tend to), from its value
KNOBS = {
    "continuum.max_courant": ("continuum", lambda v: v, "h = maxCo"),
    "continuum.max_time_step_s": ("continuum", lambda v: v, "h = the time-step cap (s)"),
    "continuum.pressure_tolerance": ("continuum", lambda v: v, "h = the p_rgh tolerance"),
    "continuum.outer_correctors": ("continuum", lambda v: 1.0 / v, "h = 1 / nOuterCorrectors"),
    "dem.diameter_scale": ("dem", lambda v: v, "h = DEM diameter / powder diameter"),
    "dem.fill_fraction": ("dem", lambda v: 1.0 / v, "h = 1 / fill fraction"),
    "dem.time_step_fraction": ("option", lambda v: v, "h = dt / Rayleigh time"),
    "dem.overlap_fraction": ("option", lambda v: v,
                             "h = impact overlap / d (the contact softening): 0 is the real stiffness"),
    "dem.slab_diameters": ("option", lambda v: 1.0 / v, "h = 1 / slab depth in diameters"),
}


def knob_level_name(knob: str, index: int) -> str:
    return f"{knob.split('.', 1)[1]}_{index}"


def knob_rungs(scene: Scene, engine: str) -> list[Rung]:
    """The speed-knob rungs of one engine ([ladder.knobs]), knob by knob, each value
    varied alone from the base level: level `<knob>_<i>` (e.g. max_courant_0), or for a
    DEM run option the base level itself run with that option."""
    lad = scene.ladder
    if lad is None or not lad.knobs:
        return []
    base = scene.levels[lad.base_level]
    out = []
    for knob, values in lad.knobs.items():
        if not knob.startswith(f"{engine}."):
            continue
        where, h_of, rule = KNOBS[knob]
        key = knob.split(".", 1)[1]
        for i, value in enumerate(values):
            options: tuple = ()
            if where == "option":
                level, options = base, ((key, value),)
            else:
                table = getattr(base, where)
                cast = int(value) if isinstance(getattr(table, key), int) else value
                level = base.model_copy(update={where: table.model_copy(update={key: cast})})
            name = knob_level_name(knob, i)
            out.append(Rung(scene.name, engine, i, name, level, _rung_scene(scene, name, level),
                            knob, value, h_of(value), rule, options, "knob"))
    return out


def representative_h(rungs_cells: list[tuple[float, int | None]]) -> list[float]:
    """Continuum: the representative cell size of each rung from its real cell count,
    h_i = h_0 (N_0 / N_i)^(1/D) (Celik et al. 2008), anchored at the coarsest nominal size:
    the mesh generator rounds cell counts up per block, so the real ratio is not exactly
    the nominal one. Falls back to the nominal size where the count is missing."""
    if not rungs_cells or any(n is None or n <= 0 for _, n in rungs_cells):
        return [h for h, _ in rungs_cells]
    h0, n0 = rungs_cells[0]
    return [h0 * (n0 / n) ** (1.0 / CONTINUUM_MESH_DIMENSION) for _, n in rungs_cells]


__all__ = ["Rung", "rungs", "knob_rungs", "KNOBS", "has_ladder", "dem_knob", "level_name",
           "representative_h", "ENGINES"]
