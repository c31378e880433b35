"""Reference values each engine is compared with (shared/reference/targets.md), from the
scene alone: never from a run.

Beverloo: the law and its band (analytic/beverloo.py), for d above about 0.4 mm; for the
Hall powders (34-42 um) it is indicative.

Hall flow (targets.md): ASTM B213, 50 g; a vendor guide gives 20-30 s / 50 g for IN625
(weak source): 1.67-2.5 g/s, nominal 50 g / 25 s. None for AlSi10Mg.

Paper's cost (section 4, wavy duct): 21 h 44 min CPU on 12 cores for 63,756 cells and
55.0 s simulated (0.5 mm) to 2 h 14 min for 150,108 cells and 2.8 s (2 mm): 0.27 and 0.23
core-seconds per cell per simulated second.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from ..analytic.beverloo import law
from ..scenes import Scene
from ..scenes.geometry import SlotHopper, VibratedBox


@dataclass(frozen=True)
class Reference:
    name: str              # e.g. "Beverloo 3D"
    value: float           # SI; kg/s (3D) or kg/s/m (2D) for rates
    low: float
    high: float
    unit: str
    formula: str           # the formula with its numbers, for the report

    def relative_difference(self, x: float | None) -> float:
        if x is None or not math.isfinite(x) or not self.value:
            return math.nan
        return (x - self.value) / self.value


def is_plane(scene: Scene) -> bool:
    """Scenes whose rates are per metre of depth (the slot hopper; the vibrated box)."""
    return isinstance(scene.geometry, (SlotHopper, VibratedBox))


def rate_unit(scene: Scene) -> str:
    return "kg/s/m" if is_plane(scene) else "kg/s"


def beverloo(scene: Scene, diameter_m: float | None = None) -> Reference | None:
    """The Beverloo rate of a hopper scene (None for scenes that are not hoppers)."""
    found = law(scene, diameter_m)
    if found is None:
        return None
    low, high = found.band()
    return Reference(found.name, found.rate(), low, high, rate_unit(scene), found.formula())


HALL_IN625 = Reference("Hall flow (vendor guide)", 0.050 / 25.0, 0.050 / 30.0, 0.050 / 20.0, "kg/s",
                       "50 g in 20-30 s, typical for IN625 (vendor guide, weak source; targets.md)")


def rate_references(scene: Scene) -> list[Reference]:
    refs = [r for r in (beverloo(scene),) if r is not None]
    if scene.name == "hall_in625":
        refs.append(HALL_IN625)
    return refs


#: core-seconds per cell per simulated second, the paper's wavy duct (section 4)
PAPER_CONTINUUM_COST = {
    "0.5 mm": (21 * 3600 + 44 * 60) * 12 / 63756 / 55.0,
    "2 mm": (2 * 3600 + 14 * 60) * 12 / 150108 / 2.8,
}


def gamma(amplitude_m: float, frequency_Hz: float, g: float = 9.81) -> float:
    """Dimensionless acceleration Gamma = A omega^2 / g (targets.md)."""
    return amplitude_m * (2 * math.pi * frequency_Hz) ** 2 / g
