"""What the figures draw: the contact figure only the tooth's surface (within the face width, below
the top land), the harmonics figures down to a floor of 1e-6 of the largest harmonic, not round-off."""

import numpy as np

from modelgen.models.facegear.geometry.radial_limits import checked_design
from modelgen.models.facegear.geometry.tca import tooth_contact_analysis
from modelgen.parameter_sets import find
from modelgen.models.facegear.figures import contact_path, on_tooth


def test_the_contact_figure_draws_only_the_tooths_surface(tmp_path):
    values = dict(find("facegear").resolve(None, None).values)
    for modified in (False, True):
        result = tooth_contact_analysis(checked_design(values, modified=modified))
        d = result.design
        points = np.array([p.face_point for p in result.points])
        radius = np.hypot(points[:, 0], points[:, 1])
        keep = on_tooth(radius, points[:, 2], d)
        assert keep.any()
        assert np.all(radius[keep] >= d.inner_radius) and np.all(radius[keep] <= d.outer_radius)
        assert np.all(points[keep, 2] <= d.face_top + 1e-9)
        if (
            result.contact == "line"
        ):  # the standard drive's lines reach past the face width: those parts are not drawn
            r = np.concatenate([np.hypot(line[:, 0], line[:, 1]) for line in result.lines])
            z = np.concatenate([line[:, 2] for line in result.lines])
            assert (~on_tooth(r, z, d)).any()
        assert contact_path(result, tmp_path / f"contact-{modified}.png").stat().st_size > 10_000


def test_harmonics_below_the_floor_are_not_drawn():
    from modelgen.models.facegear.reproduce.runs import HARMONIC_FLOOR, _floored

    values = np.array([1.0, 1e-3, 1e-7, 1e-15])
    shown, floor = _floored(values, 1.0)
    assert floor == HARMONIC_FLOOR and np.isnan(shown[2:]).all() and np.array_equal(shown[:2], values[:2])
