"""The stressed quantity a case names, as the run reached it: a case that does not reach
the extreme it names fails, saying what bound first.

- courant_max: the largest "Courant Number ... max" the continuum solver logged;
- alpha_max:   the largest solids fraction the continuum run recorded (its fieldMinMax);
- dt_rayleigh: the DEM's time step as a fraction of the Rayleigh time, as LIGGGHTS itself
               reported it for the fill (the smallest over the case's runs);
- steps_per_period: time steps per vibration period, the fewest over the case's runs
               (the DEM's planned steps; the continuum's logged steps over its periods).
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

from ..runs.record import RunRecord

_COURANT = re.compile(r"^Courant Number mean: \S+ max: (\S+)", re.M)
_TIME = re.compile(r"^Time = (\S+)", re.M)


@dataclass(frozen=True)
class Reach:
    quantity: str          # "courant_max" or "alpha_max"
    at_least: float        # the value the case must reach
    bound_first: str = ""  # what stops it otherwise, for the message

    def text(self) -> str:
        return f"{self.quantity} >= {self.at_least:g}"


def courant_max(case_dirs: list[Path], records: list[RunRecord], scene=None) -> float:
    found = []
    for d in case_dirs:
        log = d / "log.twoPhaseEulerFoam"
        if log.exists():
            found += [float(x) for x in _COURANT.findall(log.read_text(errors="replace"))]
    return max(found) if found else math.nan


def alpha_max(case_dirs: list[Path], records: list[RunRecord], scene=None) -> float:
    found = [(r.extra.get("bounds") or {}).get("alpha_max") for r in records]
    found = [x for x in found if x is not None]
    return max(found) if found else math.nan


def dt_rayleigh(case_dirs: list[Path], records: list[RunRecord], scene=None) -> float:
    found = [(r.extra.get("fill") or {}).get("liggghts_rayleigh_fraction") for r in records]
    found = [x for x in found if x is not None]
    return min(found) if found else math.nan


def steps_per_period(case_dirs: list[Path], records: list[RunRecord], scene=None) -> float:
    vib = [v for v in (scene.operations.vibration if scene else ()) if v.frequency_Hz > 0]
    frequency = vib[0].frequency_Hz if vib else None
    found = [float(p) for r in records
             if (p := (r.extra.get("dem") or {}).get("steps_per_vibration_period"))]
    for d in case_dirs if frequency else []:
        log = d / "log.twoPhaseEulerFoam"
        times = [float(t) for t in _TIME.findall(log.read_text(errors="replace"))] if log.exists() else []
        if times and times[-1] > 0:   # a resumed run logs its recomputed steps again
            found.append(len(set(times)) / (max(times) * frequency))
    return min(found) if found else math.nan


READERS = {"courant_max": courant_max, "alpha_max": alpha_max, "dt_rayleigh": dt_rayleigh,
           "steps_per_period": steps_per_period}


def reached(reach: Reach, case_dirs: list[Path], records: list[RunRecord], scene=None) -> float:
    """The quantity as the case's runs reached it; `scene` is the case's own (its
    overrides applied)."""
    return READERS[reach.quantity](case_dirs, records, scene)


def verdict(reach: Reach, value: float) -> tuple[bool, str]:
    if math.isfinite(value) and value >= reach.at_least:
        return True, f"reached {reach.quantity} = {value:.4g} (>= {reach.at_least:g})"
    why = f": {reach.bound_first}" if reach.bound_first else ""
    return False, (f"did not reach {reach.quantity} {reach.at_least:g} (reached "
                   f"{value:.4g}){why}")
