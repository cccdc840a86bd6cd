"""The radial limits: a design outside them is refused; they move the right way."""

import pytest

from modelgen.errors import ParameterError
from modelgen.models.facegear.geometry.radial_limits import checked_design, radial_limits


@pytest.mark.parametrize(
    ("key", "value", "message"),
    [
        (
            "face_gear_inner_radius_mm",
            47.0,
            r"'face_gear_inner_radius_mm' = 47 is refused: below 47\.683 mm the shaper",
        ),
        (
            "face_gear_outer_radius_mm",
            61.0,
            r"'face_gear_outer_radius_mm' = 61 is refused: beyond 59\.720 mm the face-gear tooth is pointed",
        ),
        ("shaft_angle_deg", 80.0, r"'shaft_angle_deg' = 80.0 is refused for the TCA"),
        ("teeth_shaper", 17, r"'teeth_shaper' = 17 is refused: the shaper needs at least as many teeth"),
    ],
)
def test_design_outside_the_limits_is_refused(values, key, value, message):
    with pytest.raises(ParameterError, match=message):
        checked_design(dict(values, **{key: value}), modified=True)


def test_limits_move_the_right_way(values):
    base = radial_limits(checked_design(values, modified=True))
    assert (
        47.5
        < base.undercut_radius
        < values["face_gear_inner_radius_mm"]
        < values["face_gear_outer_radius_mm"]
        < base.pointed_radius
    )
    bigger = radial_limits(
        checked_design(dict(values, pressure_angle_deg=20.0, face_gear_inner_radius_mm=52.0), modified=True)
    )
    assert bigger.undercut_radius > base.undercut_radius  # a smaller pressure angle undercuts sooner
