"""A powder file (powders/<name>.toml): the material, the one DEM parameter set every
calibration test uses unchanged, and the tests that calibrate it.

Validated like a scene: every quantity carries its unit and range, and a bad file is
refused with field, value, range and unit before any test runs.
"""
from __future__ import annotations

import hashlib
import json
import tomllib
from pathlib import Path

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from ..paths import REPO
from .closure_names import CHUTE_CLOSURES
from ..scenes.errors import Problem, SceneError, problems_from_validation
from ..scenes.quantities import Real, fraction, positive, quantity

POWDER_DIR = REPO / "powders"


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Material(_Strict):
    solid_density_kg_m3: Real = positive("kg/m3", "density of the solid material")
    mean_diameter_m: Real = positive("m", "particle diameter (monodisperse)")
    poisson_ratio: Real = quantity("1", "Poisson's ratio", gt=0, lt=0.5)


class DemSet(_Strict):
    youngs_modulus_Pa: Real = quantity("Pa", "DEM Young's modulus (softened)", ge=5e6, le=1e11)
    restitution: Real = fraction("particle-particle restitution", inclusive_upper=True)
    wall_restitution: Real = fraction("particle-wall restitution", inclusive_upper=True)
    sliding_friction: Real = quantity("1", "particle-particle sliding friction", ge=0, le=2)
    wall_sliding_friction: Real = quantity("1", "particle-wall sliding friction", ge=0, le=2)
    rolling_friction: Real = quantity("1", "EPSD2 rolling friction", ge=0, le=1)
    time_step_fraction: Real = quantity("1", "time step / Rayleigh time", gt=0, le=0.3)


class ChuteTests(_Strict):
    angles_deg: list[Real]
    length_diameters: Real = quantity("1", "periodic length along the flow, in diameters", ge=5, le=60)
    width_diameters: Real = quantity("1", "periodic width across the flow, in diameters", ge=3, le=60)
    layer_diameters: Real = quantity("1", "flowing layer depth at the fill packing, in diameters",
                                      ge=4, le=60)
    simulated_time_s: Real = quantity("s", "simulated time of each angle", gt=0, le=60)
    steady_window_s: Real = quantity("s", "the last part of a run the steady flow is measured over",
                                      gt=0, le=30)
    continuum_time_s: Real = quantity("s", "simulated time of the continuum's run of each steady "
                                       "chute (the fit's check)", default=8.0, gt=0, le=60)
    continuum_restitution: tuple[Literal["dem", "effective"], ...] = Field(
        ("dem", "effective"),
        description="the kinetic-theory restitution of the continuum's chutes: the DEM's normal "
                    "one, and/or the effective one of frictional spheres (calibration/restitution.py)")
    continuum_closure: tuple[Literal[CHUTE_CLOSURES], ...] = Field(
        ("muI",),
        description="the frictional closure of the continuum's chutes: the engine's mu(I) on the "
                    "frictional pressure, and/or mu(I) on the whole particle pressure; either with "
                    "the Sinclair-Jackson g0prime made consistent with its capped g0 ('CappedG0'; "
                    "calibration/continuum_chute.py CLOSURES)")
    continuum_cell_diameters: tuple[Real, ...] = Field(
        (1.0,),
        description="the cell size of the continuum's chutes, in particle diameters (several: a "
                    "mesh ladder of the check), each in [0.25, 2]")

    @model_validator(mode="after")
    def _cells(self):
        sizes = self.continuum_cell_diameters
        bad = [c for c in sizes if not 0.25 <= c <= 2]
        if bad or not sizes or len(set(sizes)) < len(sizes):
            raise ValueError(f"continuum_cell_diameters = {list(sizes)}: allowed one or more "
                             "different cell sizes in [0.25, 2] particle diameters")
        return self

    @model_validator(mode="after")
    def _angles(self):
        bad = [a for a in self.angles_deg if not 0 < a < 60]
        if bad or not self.angles_deg:
            raise ValueError(f"angles_deg = {self.angles_deg}: allowed one or more angles in "
                             "(0, 60) deg")
        if self.steady_window_s >= self.simulated_time_s:
            raise ValueError(f"steady_window_s = {self.steady_window_s} s: allowed below "
                             f"simulated_time_s = {self.simulated_time_s} s")
        return self


class WallTests(_Strict):
    angles_deg: list[Real]
    simulated_time_s: Real = quantity("s", "simulated time of each angle", gt=0, le=60)

    @model_validator(mode="after")
    def _angles(self):
        if not self.angles_deg or any(not 0 < a < 60 for a in self.angles_deg):
            raise ValueError(f"angles_deg = {self.angles_deg}: allowed one or more angles in "
                             "(0, 60) deg")
        return self


class ReposeTest(_Strict):
    length_diameters: Real = quantity("1", "draining box length (the opened side's distance from "
                                       "the back wall), in diameters", ge=10, le=80)
    width_diameters: Real = quantity("1", "periodic width across, in diameters", ge=3, le=40)
    height_diameters: Real = quantity("1", "settled fill height, in diameters", ge=5, le=60)
    simulated_time_s: Real = quantity("s", "simulated time after the side opens", gt=0, le=30)


class PowderFile(_Strict):
    name: str
    description: str = ""
    source: str = ""
    material: Material
    dem: DemSet
    chute: ChuteTests
    wall: WallTests
    repose: ReposeTest | None = None


def powder_path(name: str) -> Path:
    path = POWDER_DIR / f"{name}.toml"
    if not path.exists():
        known = ", ".join(sorted(p.stem for p in POWDER_DIR.glob("*.toml")))
        raise SceneError(name, [Problem("powder", name, f"no such powder file; shipped: {known}")])
    return path


def load_powder(name: str) -> PowderFile:
    path = powder_path(name)
    try:
        data = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as err:
        raise SceneError(str(path), [Problem("file", str(path), f"not valid TOML: {err}")]) from None
    return parse_powder(data, str(path))


def parse_powder(data: dict, source: str = "powder") -> PowderFile:
    """Validate a powder file's data; raise SceneError listing every problem."""
    try:
        return PowderFile.model_validate(data)
    except ValidationError as err:
        raise SceneError(source, problems_from_validation(err, PowderFile)) from None


def content_hash(*parts) -> str:
    """Hash of validated content (pydantic models or plain data), for reuse checks."""
    data = [p.model_dump(mode="json") if isinstance(p, BaseModel) else p for p in parts]
    return hashlib.sha256(json.dumps(data, sort_keys=True).encode()).hexdigest()[:16]
