"""The Beverloo law of a hopper's discharge (shared/reference/targets.md 'Other
references'), from the scene alone:

- orifice of diameter D0 (3D):  W  = C  rho_b sqrt(g) (D0 - k d)^(5/2)   [kg/s]
- slot of width W0 (2D):        W' = C' rho_b sqrt(g) (W0 - k d)^(3/2)   [kg/s per m of depth]

Nominal C = 0.58, k = 1.5 (Beverloo, Leniger & van de Velde 1961, as quoted by Nedderman
1992); the band spans C 0.55-0.65 and k 1.3-3. Slot: C' = 1.03, k = 1.5 (Nedderman 1992),
band from k 1.3-3 only. rho_b = fill.solids_fraction x powder.solid_density_kg_m3, d =
powder.mean_diameter_m (the real powder), g = |gravity|.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from ..scenes import Scene
from ..scenes.geometry import ConicalFunnel, SlotHopper

BEVERLOO_3D = dict(C=0.58, k=1.5, C_range=(0.55, 0.65), k_range=(1.3, 3.0))
BEVERLOO_SLOT = dict(C=1.03, k=1.5, C_range=(1.03, 1.03), k_range=(1.3, 3.0))
#: the law is stated for particles above about 0.4 mm: finer powders drain slower, held
#: back by the air that must flow into the hopper and by cohesion (Nedderman 1992, ch. 10)
SMALLEST_DIAMETER_M = 0.4e-3


@dataclass(frozen=True)
class Law:
    name: str          # "Beverloo 3D" or "Beverloo 2D"
    opening_m: float   # D0 or W0
    symbol: str        # "D0" or "W0"
    exponent: float    # 5/2 or 3/2
    params: dict       # BEVERLOO_3D or BEVERLOO_SLOT
    bulk_density_kg_m3: float
    gravity_m_s2: float
    diameter_m: float

    def rate(self, C: float | None = None, k: float | None = None) -> float:
        """kg/s (3D) or kg/s per m of depth (2D); 0 where the opening is under k d."""
        c = self.params["C"] if C is None else C
        kk = self.params["k"] if k is None else k
        free = self.opening_m - kk * self.diameter_m
        return c * self.bulk_density_kg_m3 * math.sqrt(self.gravity_m_s2) * free ** self.exponent \
            if free > 0 else 0.0

    def band(self) -> tuple[float, float]:
        values = [self.rate(c, k) for c in self.params["C_range"] for k in self.params["k_range"]]
        return min(values), max(values)

    def formula(self) -> str:
        p = self.params
        return (f"{p['C']:g} x {self.bulk_density_kg_m3:.4g} kg/m3 x sqrt({self.gravity_m_s2:.3g}) x "
                f"({self.symbol} {1000 * self.opening_m:.4g} mm - {p['k']:g} x "
                f"{1e6 * self.diameter_m:.4g} um)^{self.exponent:g}"
                + ("" if self.exponent == 2.5 else " per m depth"))


def gravity(scene: Scene) -> float:
    return math.sqrt(sum(c * c for c in scene.operations.gravity_m_s2))


def bulk_density(scene: Scene) -> float:
    return scene.fill.solids_fraction * scene.powder.solid_density_kg_m3


def law(scene: Scene, diameter_m: float | None = None) -> Law | None:
    """The scene's Beverloo law; None for a scene that is not a hopper."""
    geo = scene.geometry
    if isinstance(geo, ConicalFunnel):
        args = ("Beverloo 3D", 2 * geo.orifice_radius_m, "D0", 2.5, BEVERLOO_3D)
    elif isinstance(geo, SlotHopper):
        args = ("Beverloo 2D", geo.slot_width_m, "W0", 1.5, BEVERLOO_SLOT)
    else:
        return None
    d = scene.powder.mean_diameter_m if diameter_m is None else diameter_m
    return Law(*args, bulk_density(scene), gravity(scene), d)
