"""Gear-design formulas of the seed paper (Sect. 2.4-2.5): plain numbers in, plain numbers out.

Tregold's contact ratio (eqs 37-39), the rectangular mesh-stiffness series (eq 40), shaft and
bearing support stiffness (eqs 41-44), and the mesh damping from a damping ratio.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from modelgen.fourier import FourierSeries


def pitch_radius(module_mm: float, teeth: int) -> float:
    """Pitch radius in m of a gear with `teeth` teeth of module `module_mm`."""
    return module_mm * 1e-3 * teeth / 2.0


def tregold_contact_ratio(
    teeth_pinion: int,
    teeth_face_gear: int,
    module_mm: float,
    pressure_angle_deg: float,
    shaft_angle_deg: float,
    addendum_coefficient: float,
) -> float:
    """Contact ratio ICR by Tregold's approximation (eqs 37-39).

    The pitch cones (eq 37) give the formative spur gears (eq 38), whose addendum and base
    circles give the spur-gear contact ratio (eq 39).
    """
    m12 = teeth_face_gear / teeth_pinion
    gamma = math.radians(shaft_angle_deg)
    # eq 37: gamma_p = arccot((m12 + cos g)/sin g), gamma_g = arccot((1 + m12 cos g)/(m12 sin g))
    gamma_p = math.atan2(math.sin(gamma), m12 + math.cos(gamma))
    gamma_g = math.atan2(m12 * math.sin(gamma), 1.0 + m12 * math.cos(gamma))
    alpha = math.radians(pressure_angle_deg)
    module = module_mm * 1e-3
    total = 0.0
    for teeth, cone in ((teeth_pinion, gamma_p), (teeth_face_gear, gamma_g)):
        formative = teeth / math.cos(cone)  # eq 38
        pitch = module * formative / 2.0
        base = pitch * math.cos(alpha)
        addendum = pitch + addendum_coefficient * module
        alpha_a = math.acos(base / addendum)  # eq 39, cos(alpha_a) = r_b / r_a
        total += formative * (math.tan(alpha_a) - math.tan(alpha))
    return total / (2.0 * math.pi)


def rectangular_mesh_stiffness(k_0: float, contact_ratio: float, harmonics: int) -> FourierSeries:
    """Eq 40: the rectangular-wave mesh stiffness as a Fourier series in the mesh phase.

    Double-tooth contact (2 k_tp) occupies the first (ICR - 1) of each mesh period, starting at
    theta = 0; single-tooth contact (k_tp = k_0 / ICR) the rest. The printed phase of eq 40,
    phi_r = (1 - cos)/sin, is tan(phi_r); taking arctan of it loses the sign of the amplitude
    whenever sin(2 pi r (ICR-1)) < 0, so the phase here is atan2(1 - cos, sin).
    """
    if not 1.0 <= contact_ratio < 2.0:
        raise ValueError(f"eq 40 needs 1 <= contact ratio < 2, got {contact_ratio}")
    k_tp = k_0 / contact_ratio
    c = contact_ratio - 1.0
    cos_coef, sin_coef = [], []
    for r in range(1, harmonics + 1):
        angle = 2.0 * math.pi * r * c
        amplitude = k_tp * math.sqrt(max(2.0 - 2.0 * math.cos(angle), 0.0)) / (math.pi * r)
        phase = math.atan2(1.0 - math.cos(angle), math.sin(angle))
        # k_r cos(r theta - phi_r) = k_r cos(phi_r) cos(r theta) + k_r sin(phi_r) sin(r theta)
        cos_coef.append(amplitude * math.cos(phase))
        sin_coef.append(amplitude * math.sin(phase))
    return FourierSeries(k_0, tuple(cos_coef), tuple(sin_coef))


def equivalent_diameter(steps: Sequence[tuple[float, float]], span: float) -> float:
    """Eq 42 for a stepped shaft of (length, diameter) steps: D_e^4 = l / sum(l_i / D_i^4).

    As printed, eq 42 calls the result r_e^4, but with diameters on the right it is a diameter.
    """
    return (span / sum(length / diameter**4 for length, diameter in steps)) ** 0.25


def shaft_bending_stiffness(youngs_modulus: float, diameter: float, L_l: float, L_r: float) -> float:
    """Eq 41: lateral stiffness at the gear of a shaft on two bearings at distances L_l, L_r."""
    inertia = math.pi * (diameter / 2.0) ** 4 / 4.0
    return 3.0 * youngs_modulus * inertia * (L_l + L_r) / (L_l * L_r) ** 3 * ((L_l - L_r) ** 2 + L_l * L_r)


def support_stiffness(
    youngs_modulus: float,
    steps: Sequence[tuple[float, float]],
    L_l: float,
    L_r: float,
    bearing_stiffness: float,
) -> float:
    """Eqs 41-44: shaft bending (with eq 42's equivalent diameter) in series with the bearings."""
    diameter = equivalent_diameter(steps, L_l + L_r)
    k_b = shaft_bending_stiffness(youngs_modulus, diameter, L_l, L_r)
    return k_b * bearing_stiffness / (k_b + bearing_stiffness)  # eq 44


def torsional_stiffness(shear_modulus: float, steps: Sequence[tuple[float, float]]) -> float:
    """Eq 45 with the steps of one shaft in series (as printed it adds them in parallel)."""
    return 1.0 / sum(32.0 * length / (math.pi * shear_modulus * diameter**4) for length, diameter in steps)


def mesh_damping(damping_ratio: float, k_0: float, effective_mass: float) -> float:
    """c_m = 2 zeta sqrt(k_0 m_e)."""
    return 2.0 * damping_ratio * math.sqrt(k_0 * effective_mass)
