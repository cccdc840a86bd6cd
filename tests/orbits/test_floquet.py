"""Floquet multipliers: their crossings, the Mathieu equation's first instability tongue, and the
face gear's parametric-instability chart."""

import numpy as np
import pytest

import modelgen
from modelgen.orbits.floquet import crossing, is_stable, mathieu_chart, parametric_chart


def test_crossings_are_named_by_where_the_multiplier_leaves():
    inside = np.array([0.5, 0.2])
    assert crossing(inside, np.array([1.2, 0.2])) == "fold"
    assert crossing(inside, np.array([-1.3, 0.2])) == "period-doubling"
    assert (
        crossing(np.array([0.9 + 0.1j, 0.9 - 0.1j]), np.array([1.0 + 0.2j, 1.0 - 0.2j])) == "neimark-sacker"
    )
    assert crossing(inside, np.array([0.9, 0.1])) is None
    assert is_stable(inside) and not is_stable(np.array([1.01, 0.1]))


@pytest.mark.parametrize("q", [0.05, 0.1])
def test_mathieu_chart_reproduces_the_first_tongue(q):
    a = np.arange(0.8, 1.2, 5e-4)
    radius = mathieu_chart(a, [q], steps=200)[0]
    unstable = a[radius > 1 + 1e-9]
    # to second order in q the tongue is 1 - q - q^2/8 < a < 1 + q - q^2/8
    assert unstable.min() == pytest.approx(1 - q - q**2 / 8, abs=1e-3)
    assert unstable.max() == pytest.approx(1 + q - q**2 / 8, abs=1e-3)
    assert np.all(np.diff(unstable) < 1e-3)  # one interval
    # outside the tongues the undamped Mathieu equation is neutrally stable (|mu| = 1)
    assert np.max(radius[(a < 0.85) | (a > 1.15)]) == pytest.approx(1.0, abs=1e-6)


def test_face_gear_parametric_chart():
    m = modelgen.load_model(case="unmodified")
    f1 = m.natural_frequencies()[0]
    speeds = np.arange(3000.0, 9001.0, 200.0)
    chart = parametric_chart(m, speeds, [0.0, 1.0, 2.0])
    # constant stiffness: a damped linear system, stable at every speed
    assert not chart.unstable[0].any() and np.max(chart.radius[0]) < 1
    # the model's own variation is stable (the paper's drive has no parametric instability)
    assert not chart.unstable[1].any()
    # doubled, the principal parametric resonance of mode 1 (mesh frequency = 2 f_1) opens
    principal = 2 * f1 * 60 / 19
    assert chart.unstable[2].any()
    near = np.abs(speeds - principal) < 400
    assert chart.unstable[2][near].any()
