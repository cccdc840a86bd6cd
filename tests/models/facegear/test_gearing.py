"""The design formulas of Sect. 2.4-2.5 against hand values and the reference file."""

import math

import numpy as np
import pytest

from modelgen.models.facegear import gearing


def test_tregold_contact_ratio_of_reference_design_is_about_1_5():
    icr = gearing.tregold_contact_ratio(19, 42, 2.5, 25.0, 90.0, 1.0)
    assert icr == pytest.approx(1.50, abs=0.01)


def test_formative_gears_of_a_90_degree_drive():
    # gamma = 90 deg: tan(gamma_p) = N_p/N_g, so N_vp = N_p sqrt(1 + (N_p/N_g)^2) (eqs 37-38);
    # a spur pair of those formative gears (eq 39 by hand) must give the same ratio
    Np, Ng, m, a = 19, 42, 2.5e-3, math.radians(25)
    Nvp = Np * math.sqrt(1 + (Np / Ng) ** 2)
    Nvg = Ng * math.sqrt(1 + (Ng / Np) ** 2)

    def term(N):
        r = m * N / 2
        return N * (math.tan(math.acos(r * math.cos(a) / (r + m))) - math.tan(a))

    assert gearing.tregold_contact_ratio(Np, Ng, 2.5, 25.0, 90.0, 1.0) == pytest.approx(
        (term(Nvp) + term(Nvg)) / (2 * math.pi), rel=1e-12
    )


def test_support_stiffness_matches_reference_notes():
    kp = gearing.support_stiffness(2.06e11, [(0.247, 0.025)], 0.1235, 0.1235, 2e10)
    kg = gearing.support_stiffness(2.06e11, [(0.060, 0.030)], 0.030, 0.030, 2e10)
    assert kp == pytest.approx(1.257e7, rel=1e-3)
    assert kg == pytest.approx(1.668e9, rel=1e-3)


def test_equivalent_diameter_of_a_uniform_shaft_is_its_diameter():
    # eq 42 read as a diameter: one step over the whole span gives that step's diameter back
    assert gearing.equivalent_diameter([(0.2, 0.03)], 0.2) == pytest.approx(0.03, rel=1e-14)
    two = gearing.equivalent_diameter([(0.1, 0.02), (0.1, 0.04)], 0.2)
    assert 0.02 < two < 0.04


def test_symmetric_shaft_stiffness_is_6EI_over_L_cubed():
    E, D, L = 2e11, 0.02, 0.1
    inertia = math.pi * D**4 / 64
    assert gearing.shaft_bending_stiffness(E, D, L, L) == pytest.approx(6 * E * inertia / L**3, rel=1e-12)


def test_torsional_steps_act_in_series():
    one = gearing.torsional_stiffness(8e10, [(0.1, 0.03)])
    assert gearing.torsional_stiffness(8e10, [(0.1, 0.03), (0.1, 0.03)]) == pytest.approx(one / 2, rel=1e-12)


@pytest.mark.parametrize("icr", [1.2, 1.5058, 1.7, 1.93])
def test_mesh_stiffness_series_converges_to_the_rectangular_wave(icr):
    """Eq 40: double contact (2 k_tp) over the first (ICR - 1) of the period from theta = 0."""
    k0 = 3e8
    k_tp = k0 / icr
    theta = np.linspace(0, 2 * np.pi, 4001)
    phase = theta / (2 * np.pi)
    wave = np.where(phase % 1.0 < icr - 1.0, 2 * k_tp, k_tp)
    # away from the jumps the series converges pointwise; the error falls as harmonics grow
    edges = np.minimum.reduce([np.abs(phase - 0), np.abs(phase - (icr - 1)), np.abs(phase - 1)])
    inside = edges > 0.03
    errors = []
    for n in (25, 100, 400):
        series = gearing.rectangular_mesh_stiffness(k0, icr, n)
        assert series.mean == k0
        errors.append(np.max(np.abs(series(theta) - wave)[inside]) / k_tp)
    assert errors[-1] < 0.01
    assert errors[2] < errors[0]
    # the L2 error over the whole period vanishes too (Parseval)
    series = gearing.rectangular_mesh_stiffness(k0, icr, 400)
    assert np.sqrt(np.mean((series(theta) - wave) ** 2)) / k_tp < 0.03


def test_mesh_stiffness_series_refuses_contact_ratio_outside_eq_40():
    with pytest.raises(ValueError, match="contact ratio"):
        gearing.rectangular_mesh_stiffness(3e8, 2.0, 5)


def test_mesh_damping_formula():
    assert gearing.mesh_damping(0.05, 4e8, 0.25) == pytest.approx(2 * 0.05 * math.sqrt(1e8))
