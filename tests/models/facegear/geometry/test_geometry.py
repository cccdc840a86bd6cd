"""Face-gear generation, TCA, radial limits and the arm series, held to the geometry itself."""

import numpy as np
import pytest

from modelgen.errors import ParameterError
from modelgen.models.facegear.geometry.arm import fit_arm
from modelgen.models.facegear.geometry.radial_limits import checked_design, radial_limits
from modelgen.models.facegear.geometry.surfaces import broadcast, numeric
from modelgen.models.facegear.geometry.tca import tooth_contact_analysis
from modelgen.models.facegear.parameter_file import load_parameters


@pytest.fixture(scope="module")
def values():
    return dict(load_parameters().values)


@pytest.fixture(scope="module")
def modified(values):
    return tooth_contact_analysis(checked_design(values, modified=True))


@pytest.fixture(scope="module")
def standard(values):
    return tooth_contact_analysis(checked_design(values, modified=False), samples=31)


def test_generated_face_gear_points_satisfy_the_equation_of_meshing(values):
    design = checked_design(values, modified=True)
    f, s = numeric(), design.shaper
    rng = np.random.default_rng(1)
    theta = rng.uniform(0.05, design.shaper_tip_theta, 500)
    phi = rng.uniform(-0.3, 0.3, 500)
    u = f["meshing_u"](theta, phi, s.r_b, s.theta_o, design.ratio)
    assert np.max(np.abs(f["meshing"](u, theta, phi, s.r_b, s.theta_o, design.ratio))) < 1e-12

    # independently: the shaper point (theta, u) carried by the generating motion (eq 34, finite
    # differences in phi_s) moves tangentially to the face gear, so the envelope condition holds
    def M2s(ph):
        p2 = ph / design.ratio
        return np.array(
            [
                [np.cos(ph) * np.cos(p2), -np.sin(ph) * np.cos(p2), -np.sin(p2)],
                [-np.cos(ph) * np.sin(p2), np.sin(ph) * np.sin(p2), -np.cos(p2)],
                [np.sin(ph), np.cos(ph), 0.0],
            ]
        )

    h = 1e-6
    for k in range(0, 500, 25):
        r_s = np.array(f["flank_r"](theta[k], u[k], s.r_b, s.theta_o, 0.0, 0.0), dtype=float)
        n_s = np.array(f["flank_n"](theta[k], u[k], s.r_b, s.theta_o, 0.0, 0.0), dtype=float)
        velocity = (M2s(phi[k] + h) @ r_s - M2s(phi[k] - h) @ r_s) / (2 * h)
        assert abs(np.dot(M2s(phi[k]) @ n_s, velocity)) < 1e-8 * np.linalg.norm(velocity)
        face = broadcast(f["face_r"](theta[k], phi[k], s.r_b, s.theta_o, design.ratio)).reshape(-1)
        assert np.max(np.abs(face - M2s(phi[k]) @ r_s)) < 1e-9  # mm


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


def test_reference_arm_series_is_the_tca_fit(values, modified):
    fit = fit_arm(modified, values["contact_ratio"], values["arm_harmonics"])
    assert np.allclose(
        np.array(values["arm_harmonic_amplitudes"]) * 1e3, fit.series.sin, rtol=1e-5, atol=1e-6
    )
    assert np.allclose(
        np.array(values["arm_harmonic_cos_amplitudes"]) * 1e3, fit.series.cos, rtol=1e-5, atol=1e-6
    )
    # the arm jumps at the transfer to the next pair, so a 5-term series is off there (Gibbs)
    assert fit.rms_error < 0.015 and fit.max_error < 0.07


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
