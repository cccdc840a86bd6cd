"""Modes with their mesh participation and damping, and the Campbell diagram's crossings."""

import math

import numpy as np
import pytest

import modelgen
from modelgen.analysis.resonance import (
    campbell_crossings,
    campbell_orders,
    contact_system,
    modes,
    parametric_inputs,
    quasi_static_content,
)


@pytest.fixture(scope="module")
def unmodified():
    return modelgen.load_model(case="unmodified", backend="c")


def test_mode_frequencies_are_the_models_natural_frequencies(unmodified):
    found = modes(unmodified)
    assert np.allclose([m.frequency for m in found], unmodified.natural_frequencies(), rtol=1e-9)


def test_support_modes_normal_to_the_line_of_action_store_nothing_in_the_mesh(unmodified):
    share = np.array([m.mesh_participation for m in modes(unmodified)])
    # k_x = k_y (eq 44): modes 2 and 4 (1294, 7065 Hz) are pure support translations
    assert abs(share[1]) < 1e-9 and abs(share[3]) < 1e-9
    assert np.all(share[[0, 2, 4]] > 1e-3)
    # the shares of the mesh spring over all modes add up to its rank-one contribution: 1
    assert share.sum() == pytest.approx(1.0, abs=1e-9)


def test_mesh_participation_is_the_frequency_sensitivity_to_the_mesh_stiffness():
    """Independent check: k dlambda/dk / lambda from natural frequencies at k_0 (1 +- 1e-4)."""
    k0 = modelgen.load_model(backend="c").params["k_0"]
    share = np.array([m.mesh_participation for m in modes(modelgen.load_model(backend="c"))])
    eps = 1e-4
    lam = [
        modelgen.load_model(overrides={"k_0": k0 * (1 + s)}, backend="c").natural_frequencies() ** 2
        for s in (-eps, eps)
    ]
    fd = (lam[1] - lam[0]) / (2 * eps) / modelgen.load_model(backend="c").natural_frequencies() ** 2
    assert np.allclose(share, fd, atol=1e-6)


def test_modal_damping_ratio_matches_the_damped_eigenvalues(unmodified):
    found = modes(unmodified)
    A, _ = contact_system(unmodified, unmodified.mean_input_vector(), unmodified.parameter_vector(600.0))
    s = np.linalg.eigvals(A)
    s = s[s.imag > 0]
    s = s[np.argsort(np.abs(s))]
    # light, nearly proportional damping: the modal ratio is the damped eigenvalue's to first order
    assert np.allclose([m.damping_ratio for m in found], -s.real / np.abs(s), rtol=0.02)


def test_spur_pair_is_all_mesh_with_its_damping_ratio():
    spur = modelgen.load_model(model="spur", overrides={"zeta": 0.03}, backend="c")
    (mode,) = modes(spur)
    assert mode.mesh_participation == pytest.approx(1.0, abs=1e-12)
    assert mode.damping_ratio == pytest.approx(0.03, rel=1e-9)
    assert mode.frequency == pytest.approx(1 / (2 * math.pi), rel=1e-12)


def test_only_stiffness_and_arm_are_parametric_inputs(unmodified):
    assert dict(zip(unmodified.generated.inputs, parametric_inputs(unmodified))) == {
        "k_m": True,
        "r_m": True,
        "eta": False,
    }


def test_campbell_crossings_are_where_the_mesh_order_meets_the_resonance(unmodified):
    found = modes(unmodified)
    crossings = campbell_crossings(unmodified, (100, 10000), found=found)
    f = {m.number: m.frequency for m in found}
    for c in crossings:
        assert c.order * unmodified.mesh_frequency(c.speed) == pytest.approx(c.frequency, rel=1e-12)
        expected = {
            "direct": f[c.modes[0]],
            "parametric": 2 * f[c.modes[0]],
            "combination": sum(f[i] for i in c.modes),
        }[c.kind]
        assert c.frequency == pytest.approx(expected, rel=1e-12)
    # the primary resonance of mode 1 (967 Hz) at 60 f_1 / N_p rpm, and every order that carries
    # response: the five stiffness harmonics and their products, to 12 (quasi-static content >= 1e-3)
    direct_1 = [c for c in crossings if c.kind == "direct" and c.modes == (1,)]
    assert sorted(c.order for c in direct_1) == list(range(1, 13))
    assert next(c for c in direct_1 if c.order == 1).speed == pytest.approx(60 * f[1] / 19, rel=1e-12)
    # speeds ascending; every crossing in range; weightless ones are those of modes without mesh strain
    assert all(a.speed <= b.speed for a, b in zip(crossings, crossings[1:]))
    assert all(100 <= c.speed <= 10000 for c in crossings)
    assert all(c.weight < 1e-12 for c in crossings if c.kind == "direct" and c.modes[0] in (2, 4))


def test_a_constant_stiffness_drive_has_no_parametric_weight_beyond_its_inputs():
    case1 = modelgen.load_model(
        case=1, backend="c"
    )  # only eta varies: one harmonic, no parametric input varies
    crossings = campbell_crossings(case1, (100, 10000))
    assert {c.order for c in crossings} == {1}
    assert all(c.weight == 0 for c in crossings if c.kind != "direct")
    assert any(c.weight > 0 for c in crossings if c.kind == "direct")


def test_the_campbell_table_reaches_six_mesh_orders_on_mode_5(unmodified):
    """6 f_m = f_5 at 5485.6 rpm: beyond the stiffness's 5 harmonics, carried by their products."""
    crossings = campbell_crossings(unmodified, (100, 10000))
    (six,) = [c for c in crossings if c.kind == "direct" and c.order == 6 and c.modes == (5,)]
    assert six.speed == pytest.approx(5485.6, abs=0.05) and six.weight > 1e-3
    assert campbell_orders(unmodified) >= 10 and max(c.order for c in crossings) >= 10


def test_quasi_static_content_is_one_over_the_stiffness():
    """Case 1: the static deflection follows eta alone; the unmodified drive's 1/k_m has orders
    beyond the five of k_m, falling below 1e-3 by order 13."""
    assert quasi_static_content(modelgen.load_model(case=1, backend="c"), 3) == pytest.approx(
        [0.2, 0, 0], abs=1e-9
    )
    content = quasi_static_content(modelgen.load_model(case="unmodified", backend="c"), 20)
    assert content[5] > 0.03 and np.all(content[12:] < 1e-3)
