"""The stressed quantity a case names, as the run reached it: a case that does not reach
the extreme it names, or does not run long enough for it to act, fails, saying what
bound first.

Each reader takes the case's run folders (results/stress/<case>/<scene>/<engine>/<level>/
<variant>), their records and the case's own scene, and gives the value over the runs
that is least favourable to the case (the smallest, or the largest for an upper bound):

- courant_max: the largest "Courant Number ... max" the continuum solver logged;
- alpha_max:   the largest solids fraction the continuum run recorded (its fieldMinMax);
- dt_rayleigh: the DEM's time step as a fraction of the Rayleigh time, as LIGGGHTS itself
               reported it for the fill;
- steps_per_period: time steps per vibration period (the DEM's planned steps; the
               continuum's logged steps over its periods);
- vibration_periods: vibration periods simulated (simulated time x frequency);
- drained_fraction: share of the fill that has left the domain, 1 - m_end / m0;
- relaxation_times: simulated time over the fill's free-fall time sqrt(2 H / g), H the
               continuum fill's height (its run.json): the time a settled or arrested bed
               needs to rearrange under gravity;
- simulated_s: simulated time, for an extreme that acts from the start and needs a
               stated multiple of a relaxation time (the case says which);
- precession_turn_deg: the angle the precessing gravity turned through (omega t);
- gap_diameters: the duct gap over the DEM's particle diameter (an upper bound);
- fill_speed_m_s: the DEM fill's mean particle speed at its kinetic-energy peak,
               sqrt(2 KE_max / m), from LIGGGHTS's thermo output of the fill: particles
               inserted at rest reach only their free-fall speed, overlapping ones are
               blown apart by the stored elastic energy.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from ..runs.record import RunRecord

_COURANT = re.compile(r"^Courant Number mean: \S+ max: (\S+)", re.M)
_TIME = re.compile(r"^Time = (\S+)", re.M)
_INSERTED_MASS = re.compile(r"a total of \d+ particle templates \(mass (\S+)\) inserted")
_THERMO_HEADER = re.compile(r"^\s*Step\s+Atoms\s+KinEng", re.M)


@dataclass(frozen=True)
class Reach:
    quantity: str                  # a name in READERS
    at_least: float | None = None  # the value the case must reach ...
    bound_first: str = ""          # what stops it otherwise, for the message
    at_most: float | None = None   # ... or, for an extreme below a value, stay under

    def __post_init__(self) -> None:
        if self.quantity not in READERS:
            raise ValueError(f"stressed quantity {self.quantity!r}: allowed {', '.join(READERS)}")
        if (self.at_least is None) == (self.at_most is None):
            raise ValueError(f"stressed quantity {self.quantity}: give at_least or at_most")

    def text(self) -> str:
        if self.at_most is not None:
            return f"{self.quantity} <= {self.at_most:g}"
        return f"{self.quantity} >= {self.at_least:g}"


def _worst(values: list[float], reach: Reach) -> float:
    values = [v for v in values if v is not None and math.isfinite(v)]
    if not values:
        return math.nan
    return max(values) if reach.at_most is not None else min(values)


def _log(run_dir: Path) -> str:
    log = run_dir / "case" / "log.twoPhaseEulerFoam"
    return log.read_text(errors="replace") if log.exists() else ""


def courant_max(run_dirs, records, scene, reach) -> float:
    found = [float(x) for d in run_dirs for x in _COURANT.findall(_log(d))]
    return max(found) if found else math.nan


def alpha_max(run_dirs, records, scene, reach) -> float:
    found = [(r.extra.get("bounds") or {}).get("alpha_max") for r in records]
    found = [x for x in found if x is not None]
    return max(found) if found else math.nan


def dt_rayleigh(run_dirs, records, scene, reach) -> float:
    return _worst([(r.extra.get("fill") or {}).get("liggghts_rayleigh_fraction")
                   for r in records], reach)


def _frequency(scene) -> float | None:
    vib = [v for v in (scene.operations.vibration if scene else ()) if v.frequency_Hz > 0]
    return vib[0].frequency_Hz if vib else None


def steps_per_period(run_dirs, records, scene, reach) -> float:
    frequency = _frequency(scene)
    found = [float(p) for r in records
             if (p := (r.extra.get("dem") or {}).get("steps_per_vibration_period"))]
    for d in run_dirs if frequency else []:
        times = [float(t) for t in _TIME.findall(_log(d))]
        if times and times[-1] > 0:   # a resumed run logs its recomputed steps again
            found.append(len(set(times)) / (max(times) * frequency))
    return _worst(found, reach)


def vibration_periods(run_dirs, records, scene, reach) -> float:
    frequency = _frequency(scene)
    return _worst([r.simulated_s * frequency for r in records], reach) if frequency else math.nan


def drained_fraction(run_dirs, records, scene, reach) -> float:
    found = []
    for d in run_dirs:
        path = d / "timeseries.csv"
        if path.exists():
            mass = pd.read_csv(path)["mass_in_domain_kg"].dropna()
            if len(mass) and mass.iloc[0] > 0:
                found.append(1.0 - mass.iloc[-1] / mass.iloc[0])
    return _worst(found, reach)


def relaxation_times(run_dirs, records, scene, reach) -> float:
    g = math.sqrt(sum(c * c for c in scene.operations.gravity_m_s2)) if scene else 9.81
    found = []
    for r in records:
        top, bottom = r.extra.get("fill_top_m"), r.extra.get("fill_bottom_m")
        if top is not None and bottom is not None and top > bottom:
            found.append(r.simulated_s / math.sqrt(2 * (top - bottom) / g))
    return _worst(found, reach)


def simulated_s(run_dirs, records, scene, reach) -> float:
    return _worst([r.simulated_s for r in records], reach)


def precession_turn_deg(run_dirs, records, scene, reach) -> float:
    m = scene.operations.manipulation if scene else None
    if m is None:
        return math.nan
    return _worst([math.degrees(m.precession_rate_rad_s * r.simulated_s) for r in records], reach)


def gap_diameters(run_dirs, records, scene, reach) -> float:
    gap = getattr(scene.geometry, "duct_gap_m", None) if scene else None
    ds = [(r.extra.get("dem") or {}).get("diameter_m") for r in records]
    return _worst([gap / d for d in ds if d], reach) if gap else math.nan


def fill_speed_m_s(run_dirs, records, scene, reach) -> float:
    found = []
    for d in run_dirs:
        log = d / "log.fill.txt"
        text = log.read_text(errors="replace") if log.exists() else ""
        mass = [float(m) for m in _INSERTED_MASS.findall(text)]
        energies = []
        for block in _THERMO_HEADER.split(text)[1:]:
            for line in block.splitlines()[1:]:
                if line.startswith("Loop time"):
                    break
                cols = line.split()      # INFO lines of the insertion interleave the rows
                if len(cols) >= 3 and cols[0].isdigit():
                    energies.append(float(cols[2]))
        if mass and energies:
            found.append(math.sqrt(2 * max(energies) / mass[-1]))
    return _worst(found, reach)


READERS = {"courant_max": courant_max, "alpha_max": alpha_max, "dt_rayleigh": dt_rayleigh,
           "steps_per_period": steps_per_period, "vibration_periods": vibration_periods,
           "drained_fraction": drained_fraction, "relaxation_times": relaxation_times,
           "simulated_s": simulated_s,
           "precession_turn_deg": precession_turn_deg, "gap_diameters": gap_diameters,
           "fill_speed_m_s": fill_speed_m_s}


def reached(reach: Reach, run_dirs: list[Path], records: list[RunRecord], scene=None) -> float:
    """The quantity as the case's runs reached it; `scene` is the case's own (its
    overrides applied)."""
    return READERS[reach.quantity](run_dirs, records, scene, reach)


def verdict(reach: Reach, value: float) -> tuple[bool, str]:
    if reach.at_most is not None:
        ok, sign, target = math.isfinite(value) and value <= reach.at_most, "<=", reach.at_most
    else:
        ok, sign, target = math.isfinite(value) and value >= reach.at_least, ">=", reach.at_least
    if ok:
        return True, f"reached {reach.quantity} = {value:.4g} ({sign} {target:g})"
    why = f": {reach.bound_first}" if reach.bound_first else ""
    return False, (f"did not reach {reach.quantity} {sign} {target:g} (reached "
                   f"{value:.4g}){why}")
