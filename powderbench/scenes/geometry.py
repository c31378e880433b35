"""Geometry kinds of a scene, in physical terms only.

Each kind names its walls (so operations such as vibration can refer to them), states
its narrowest passage (which must be wider than the particles) and its symmetry (from
which the continuum side chooses axisymmetric, 2D or 3D). Meshers and STL writers for
both engines read these same classes.

Coordinates: y is up, gravity points along -y unless a scene says otherwise.
"""
from __future__ import annotations

import math
from typing import ClassVar, Literal

from pydantic import BaseModel, ConfigDict

from .quantities import Count, Real, Switch, positive, quantity


class _Geometry(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    #: names a scene may use for walls of this kind (not a scene key)
    walls: ClassVar[tuple[str, ...]] = ()

    def passage_m(self) -> float:
        """Narrowest opening the powder must pass, in metres."""
        raise NotImplementedError

    def passage_field(self) -> str:
        """Scene field that sets the narrowest opening (for error messages)."""
        raise NotImplementedError

    def symmetry(self) -> str:
        """'axisymmetric', 'planar' or 'mirror' (a symmetry plane through a 3D body)."""
        raise NotImplementedError

    def consistency_problems(self) -> list[tuple[str, float, str]]:
        """(field, value, message) for dimensions that contradict each other."""
        return []

    def fill_capacity_m3(self) -> float:
        """Volume the initial fill may occupy (above the orifice or slot, or the whole box)."""
        raise NotImplementedError


class ConicalFunnel(_Geometry):
    """A cone draining through a cylindrical orifice into a cylindrical receiving region.

    The Hall flowmeter funnel of the paper (section 3.1, Fig. 1) and the DEM-sized
    conical hopper are both of this kind.
    """

    kind: Literal["conical_funnel"]
    walls: ClassVar[tuple[str, ...]] = ("cone", "orifice", "outlet")
    top_radius_m: Real = positive("m", "radius of the cone at its top (the inlet)")
    cone_half_angle_deg: Real = quantity("deg", "wall angle to the vertical", gt=0, lt=90)
    orifice_radius_m: Real = positive("m", "radius of the orifice at the cone's apex")
    orifice_length_m: Real = quantity("m", "length of the cylindrical orifice", ge=0)
    outlet_radius_m: Real = positive("m", "radius of the receiving region below the orifice")
    total_height_m: Real = positive("m", "height from the outlet's bottom to the inlet")

    def cone_height_m(self) -> float:
        drop = self.top_radius_m - self.orifice_radius_m
        return drop / math.tan(math.radians(self.cone_half_angle_deg))

    def outlet_height_m(self) -> float:
        return self.total_height_m - self.cone_height_m() - self.orifice_length_m

    def fill_capacity_m3(self) -> float:
        # orifice cylinder + cone frustum between the orifice and the top radius
        r, R, h = self.orifice_radius_m, self.top_radius_m, self.cone_height_m()
        return math.pi * r * r * self.orifice_length_m + math.pi * h * (R * R + R * r + r * r) / 3

    def passage_m(self) -> float:
        return 2 * self.orifice_radius_m

    def passage_field(self) -> str:
        return "geometry.orifice_radius_m"

    def symmetry(self) -> str:
        return "axisymmetric"

    def consistency_problems(self) -> list[tuple[str, float, str]]:
        problems = []
        if self.orifice_radius_m >= self.top_radius_m:
            problems.append(("geometry.orifice_radius_m", self.orifice_radius_m,
                             f"must be < geometry.top_radius_m = {self.top_radius_m} m"))
        elif self.outlet_height_m() <= 0:
            problems.append(("geometry.total_height_m", self.total_height_m,
                             f"must be > cone height + orifice length = "
                             f"{self.cone_height_m() + self.orifice_length_m:.6g} m"))
        if self.outlet_radius_m < self.orifice_radius_m:
            problems.append(("geometry.outlet_radius_m", self.outlet_radius_m,
                             f"must be >= geometry.orifice_radius_m = {self.orifice_radius_m} m"))
        return problems


class SlotHopper(_Geometry):
    """A plane (wedge) hopper draining through a slot, of a given depth.

    Modelled in 2D by the continuum side and as a thin periodic slab by DEM.
    """

    kind: Literal["slot_hopper"]
    walls: ClassVar[tuple[str, ...]] = ("hopper", "slot", "outlet")
    top_width_m: Real = positive("m", "full width of the hopper at its top")
    wall_angle_deg: Real = quantity("deg", "hopper wall angle to the vertical", gt=0, lt=90)
    slot_width_m: Real = positive("m", "full width of the slot")
    slot_length_m: Real = quantity("m", "length of the slot's straight section", ge=0)
    outlet_width_m: Real = positive("m", "width of the receiving region below the slot")
    total_height_m: Real = positive("m", "height from the outlet's bottom to the top")
    depth_m: Real = positive("m", "out-of-plane depth (periodic in DEM)")

    def hopper_height_m(self) -> float:
        drop = (self.top_width_m - self.slot_width_m) / 2
        return drop / math.tan(math.radians(self.wall_angle_deg))

    def outlet_height_m(self) -> float:
        return self.total_height_m - self.hopper_height_m() - self.slot_length_m

    def fill_capacity_m3(self) -> float:
        area = self.slot_width_m * self.slot_length_m + \
            0.5 * (self.slot_width_m + self.top_width_m) * self.hopper_height_m()
        return area * self.depth_m

    def passage_m(self) -> float:
        return self.slot_width_m

    def passage_field(self) -> str:
        return "geometry.slot_width_m"

    def symmetry(self) -> str:
        return "planar"

    def consistency_problems(self) -> list[tuple[str, float, str]]:
        problems = []
        if self.slot_width_m >= self.top_width_m:
            problems.append(("geometry.slot_width_m", self.slot_width_m,
                             f"must be < geometry.top_width_m = {self.top_width_m} m"))
        elif self.outlet_height_m() <= 0:
            problems.append(("geometry.total_height_m", self.total_height_m,
                             f"must be > hopper height + slot length = "
                             f"{self.hopper_height_m() + self.slot_length_m:.6g} m"))
        return problems


class VibratedBox(_Geometry):
    """A rectangular box with a vibrating floor (paper section 3.2.1, Fig. 3)."""

    kind: Literal["vibrated_box"]
    walls: ClassVar[tuple[str, ...]] = ("floor", "side_walls")
    width_m: Real = positive("m", "inner width")
    height_m: Real = positive("m", "inner height; the top is open to the atmosphere")
    depth_m: Real = positive("m", "out-of-plane depth")

    def fill_capacity_m3(self) -> float:
        return self.width_m * self.height_m * self.depth_m

    def passage_m(self) -> float:
        return min(self.width_m, self.depth_m)

    def passage_field(self) -> str:
        return "geometry.depth_m"

    def symmetry(self) -> str:
        # A box far thinner than it is wide behaves as a plane problem.
        return "planar" if self.depth_m <= 0.1 * self.width_m else "none"


class WavyDuct(_Geometry):
    """The paper's section-4 "Morimoto" duct: a square hopper feeding a wavy duct of
    square section, which drains into an outlet box. Half the domain is modelled
    across a mirror plane when `half_domain` is true."""

    kind: Literal["wavy_duct"]
    walls: ClassVar[tuple[str, ...]] = ("duct", "hopper", "outlet")
    duct_gap_m: Real = positive("m", "wall separation of the duct, the same in both directions")
    wave_amplitude_m: Real = quantity("m", "amplitude of the wall waviness", ge=0)
    wavelength_m: Real = positive("m", "wavelength of the wall waviness")
    wavelengths: Count = quantity("1", "number of wavelengths along the duct", ge=1)
    hopper_width_m: Real = positive("m", "width and depth of the square hopper")
    hopper_height_m: Real = positive("m", "height of the hopper")
    outlet_width_m: Real = positive("m", "width and depth of the outlet box")
    outlet_height_m: Real = positive("m", "height of the outlet box")
    half_domain: Switch = True

    def duct_length_m(self) -> float:
        return self.wavelengths * self.wavelength_m

    def fill_capacity_m3(self) -> float:
        # the fill sits in the square hopper above the duct
        return self.hopper_width_m ** 2 * self.hopper_height_m

    def passage_m(self) -> float:
        return self.duct_gap_m

    def passage_field(self) -> str:
        return "geometry.duct_gap_m"

    def symmetry(self) -> str:
        return "mirror" if self.half_domain else "none"

    def consistency_problems(self) -> list[tuple[str, float, str]]:
        if self.duct_gap_m >= self.hopper_width_m:
            return [("geometry.duct_gap_m", self.duct_gap_m,
                     f"must be < geometry.hopper_width_m = {self.hopper_width_m} m")]
        return []


GEOMETRY_KINDS = {cls.model_fields["kind"].annotation.__args__[0]: cls
                  for cls in (ConicalFunnel, SlotHopper, VibratedBox, WavyDuct)}
