"""Tooth contact analysis held to the geometry itself: contact points on both surfaces, line
contact of the standard drive, no edge contact of the modified one."""

import numpy as np
import pytest

from modelgen.models.facegear.geometry.surfaces import numeric


def test_modified_drive_contact_points_lie_on_both_surfaces_with_collinear_normals(modified):
    f = numeric()
    design = modified.design
    p, s = design.pinion, design.shaper
    assert modified.contact == "point"
    for point in modified.points:
        th1, u1, ths, phs, ph2 = point.unknowns
        c, sn = np.cos(point.phi_1), np.sin(point.phi_1)
        r1 = np.array(f["flank_r"](th1, u1, p.r_b, p.theta_o, p.a, p.rho_0), dtype=float)
        n1 = np.array(f["flank_n"](th1, u1, p.r_b, p.theta_o, p.a, p.rho_0), dtype=float)
        rot = np.array([[c, -sn, 0], [sn, c, 0], [0, 0, 1]])
        pinion_point = rot @ r1 + np.array([0, -design.offset, 0])
        pinion_normal = rot @ n1
        r2 = np.array(f["face_r"](ths, phs, s.r_b, s.theta_o, design.ratio), dtype=float)
        n2 = np.array(f["face_n"](ths, phs, s.r_b, s.theta_o, design.ratio), dtype=float)
        c2, s2 = np.cos(ph2), np.sin(ph2)
        A = np.array([[c2, 0, -s2], [-s2, 0, -c2], [0, 1, 0]])  # S_m -> S_2
        assert np.max(np.abs(A.T @ r2 - pinion_point)) < 1e-9  # mm
        assert np.linalg.norm(np.cross(A.T @ n2, pinion_normal)) < 1e-9
        assert np.dot(A.T @ n2, pinion_normal) > 0


def test_standard_drive_has_line_contact_across_the_face_width_and_a_constant_arm(standard):
    assert standard.contact == "line"
    design = standard.design
    active = standard.in_active()
    arms = standard.arm[active]
    assert np.ptp(arms) / arms.mean() < 0.005  # the line's centroid barely moves
    for line in standard.lines:
        radius = np.hypot(line[:, 0], line[:, 1])
        assert radius.min() < design.inner_radius + 0.5 and radius.max() > design.outer_radius - 0.5
    assert np.max(np.abs(standard.transmission_error)) < 1e-9  # conjugate: no transmission error


def test_modified_drive_has_no_edge_contact_and_the_calibrated_arm_range(modified):
    assert modified.edge_contacts() == []
    arms = modified.arm[modified.in_active()]
    # the calibration's outcome, as the README reports it (target 48.8 .. 56.0 mm)
    assert arms.min() == pytest.approx(49.8, abs=0.1)
    assert arms.max() == pytest.approx(56.5, abs=0.1)
    te = modified.transmission_error
    assert np.ptp(te[modified.in_active()]) > 1e-4  # the modification predesigns a parabolic error
