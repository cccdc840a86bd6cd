"""Face-gear generation held to the geometry itself: the generated points satisfy the equation of
meshing."""

import numpy as np

from modelgen.models.facegear.geometry.radial_limits import checked_design
from modelgen.models.facegear.geometry.surfaces import broadcast, numeric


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
