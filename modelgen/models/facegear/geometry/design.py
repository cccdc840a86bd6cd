"""Design data of a face-gear drive (the paper's Table 1, reconstructed), in mm and radians."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from modelgen.errors import ParameterError
from modelgen.models.facegear.geometry.surfaces import Flank


def involute(angle: float) -> float:
    return math.tan(angle) - angle


@dataclass(frozen=True)
class FaceGearDesign:
    """The pinion, the shaper that generates the face gear, and the face gear's extent."""

    teeth_pinion: int
    teeth_face_gear: int
    teeth_shaper: int
    module: float  # mm
    pressure_angle: float  # rad
    addendum: float  # coefficient (times the module)
    dedendum: float  # coefficient; also the shaper's addendum, which cuts the face gear's root
    inner_radius: float  # mm
    outer_radius: float  # mm
    modification: float = 0.0  # 1/mm: the pinion's parabolic profile modification

    @property
    def pitch(self) -> float:
        """Angular pitch of the pinion (one mesh cycle of pinion rotation), rad."""
        return 2.0 * math.pi / self.teeth_pinion

    def pitch_radius(self, teeth: int) -> float:
        return self.module * teeth / 2.0

    @property
    def pinion(self) -> Flank:
        r_p = self.pitch_radius(self.teeth_pinion)
        r_b = r_p * math.cos(self.pressure_angle)
        return Flank(
            r_b,
            math.pi / (2 * self.teeth_pinion) - involute(self.pressure_angle),  # eq 32
            self.modification,
            r_b * math.tan(self.pressure_angle),
        )

    @property
    def shaper(self) -> Flank:
        r_b = self.pitch_radius(self.teeth_shaper) * math.cos(self.pressure_angle)
        return Flank(r_b, math.pi / (2 * self.teeth_shaper) - involute(self.pressure_angle))  # eq 32

    @property
    def ratio(self) -> float:
        """m_2s = N_g / N_s (eq 29)."""
        return self.teeth_face_gear / self.teeth_shaper

    @property
    def offset(self) -> float:
        """E = r_ps - r_p: the pinion axis's shift along the face-gear axis (internal tangency)."""
        return self.pitch_radius(self.teeth_shaper) - self.pitch_radius(self.teeth_pinion)

    @property
    def pitch_plane(self) -> float:
        """y_m of the face gear's pitch plane (the shaper's pitch circle touches it)."""
        return -self.pitch_radius(self.teeth_shaper)

    @property
    def face_top(self) -> float:
        """y_m of the face-gear tooth's top land."""
        return self.pitch_plane + self.addendum * self.module

    @property
    def shaper_tip_theta(self) -> float:
        """Involute parameter of the shaper's tip circle (radius r_ps + dedendum * m)."""
        r_a = self.pitch_radius(self.teeth_shaper) + self.dedendum * self.module
        return math.sqrt((r_a / self.shaper.r_b) ** 2 - 1.0)

    @property
    def pinion_tip_radius(self) -> float:
        return self.pitch_radius(self.teeth_pinion) + self.addendum * self.module

    def standard(self) -> "FaceGearDesign":
        """The standard drive: a shaper identical to the pinion, no modification."""
        return FaceGearDesign(
            self.teeth_pinion,
            self.teeth_face_gear,
            self.teeth_pinion,
            self.module,
            self.pressure_angle,
            self.addendum,
            self.dedendum,
            self.inner_radius,
            self.outer_radius,
            0.0,
        )


def design_from_parameters(values: Mapping[str, Any], *, modified: bool) -> FaceGearDesign:
    """The design of the parameter set: modified (its shaper and modification) or standard."""
    if abs(values.get("shaft_angle_deg", 90.0) - 90.0) > 1e-12:
        raise ParameterError(
            f"parameter 'shaft_angle_deg' = {values['shaft_angle_deg']} is refused for the TCA: "
            "the generation of eq 34 is written for a 90 deg face-gear drive"
        )
    design = FaceGearDesign(
        teeth_pinion=int(values["teeth_pinion"]),
        teeth_face_gear=int(values["teeth_face_gear"]),
        teeth_shaper=int(values["teeth_shaper"]),
        module=float(values["module_mm"]),
        pressure_angle=math.radians(values["pressure_angle_deg"]),
        addendum=float(values["addendum_coefficient"]),
        dedendum=float(values["dedendum_coefficient"]),
        inner_radius=float(values["face_gear_inner_radius_mm"]),
        outer_radius=float(values["face_gear_outer_radius_mm"]),
        modification=float(values.get("profile_modification_per_mm", 0.0)),
    )
    if design.teeth_shaper < design.teeth_pinion:
        raise ParameterError(
            f"parameter 'teeth_shaper' = {design.teeth_shaper} is refused: the shaper needs at least "
            f"as many teeth as the pinion (teeth_pinion = {design.teeth_pinion})"
        )
    return design if modified else design.standard()
