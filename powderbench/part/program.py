"""A shake-and-tilt program: a sequence of steps, each held for a time, as data (TOML).

Each step holds an orientation (the direction gravity points in the part's frame), and
may vibrate some of the part's walls (sinusoidal, wall-normal: the scenes' vibrating
wall) and precess gravity about that direction (the scenes' precession, Eq 34-38). A
program file is validated like a scene: every quantity carries its unit in its key,
unknown keys are refused with the nearest valid one, ranges are named.

    name = "upright, then inverted and shaken"
    [[step]]
    duration_s = 0.5
    gravity_direction = [0, -1, 0]
    [[step]]
    duration_s = 1.0
    gravity_direction = [0, 1, 0]
    vibration = { walls = ["walls"], frequency_Hz = 20, amplitude_m = 1.25e-4 }
    precession = { half_angle_deg = 10, rate_rad_s = 1 }
"""
from __future__ import annotations

import math
import tomllib
from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator

from ..scenes.errors import Problem, SceneError, problems_from_validation
from ..scenes.quantities import Real, positive, quantity

#: a program's steps together run at most this long (a part is drained in seconds)
MAX_PROGRAM_S = 120.0


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class StepVibration(_Strict):
    walls: tuple[str, ...] = Field(description="the part's wall patches that vibrate (STL solids)")
    frequency_Hz: Real = positive("Hz", "vibration frequency")
    amplitude_m: Real = positive("m", "wall-normal displacement amplitude")


class StepPrecession(_Strict):
    half_angle_deg: Real = quantity("deg", "cone half-angle of gravity about the step's direction",
                                     gt=0, le=90)
    rate_rad_s: Real = quantity("rad/s", "precession rate", ge=0, le=100)


class Step(_Strict):
    duration_s: Real = quantity("s", "how long the step is held", gt=0, le=MAX_PROGRAM_S)
    gravity_direction: tuple[Real, Real, Real] = Field(
        description="the direction gravity points in the part's frame (any length)")
    vibration: StepVibration | None = None
    precession: StepPrecession | None = None

    @field_validator("gravity_direction")
    @classmethod
    def _unit_direction(cls, v):
        if not all(math.isfinite(c) for c in v):
            raise ValueError("not a finite vector; allowed any non-zero (x, y, z), unit 1")
        norm = math.sqrt(sum(c * c for c in v))
        if norm == 0:
            raise ValueError("a zero vector has no direction; allowed any non-zero (x, y, z), unit 1")
        return tuple(c / norm for c in v)


class Program(_Strict):
    name: str
    step: tuple[Step, ...] = Field(description="the steps, in order")

    @property
    def duration_s(self) -> float:
        return sum(s.duration_s for s in self.step)

    @field_validator("step")
    @classmethod
    def _not_too_long(cls, steps):
        if not steps:
            raise ValueError("no steps; allowed one [[step]] or more")
        total = sum(s.duration_s for s in steps)
        if total > MAX_PROGRAM_S:
            raise ValueError(f"the steps last {total:g} s together; allowed at most {MAX_PROGRAM_S:g} s")
        return steps


def parse_program(data: dict, source: str = "program") -> Program:
    try:
        return Program.model_validate(data)
    except ValidationError as err:
        raise SceneError(source, problems_from_validation(err, Program)) from None


def load_program(path: Path) -> Program:
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text())
    except FileNotFoundError:
        raise SceneError(str(path), [Problem("file", str(path), "no such program file")]) from None
    except tomllib.TOMLDecodeError as err:
        raise SceneError(str(path), [Problem("file", str(path), f"not valid TOML: {err}")]) from None
    return parse_program(data, str(path))


def check_walls(program: Program, patches: list[str], outlet: str) -> None:
    """A step may vibrate only walls the part has (its STL solids, the outlet excepted)."""
    walls = [p for p in patches if p != outlet]
    problems = [Problem(f"step.{i}.vibration.walls", w, f"no such wall; the part's: {', '.join(walls)}")
                for i, s in enumerate(program.step) if s.vibration for w in s.vibration.walls
                if w not in walls]
    if problems:
        raise SceneError(program.name, problems)
