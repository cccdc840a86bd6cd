"""The analysis functions on systems whose answers are known, and on the face gear where an up and
a down sweep disagree."""

import numpy as np
import pytest
import xarray as xr

import modelgen
from modelgen.analysis import (
    coexisting_attractors,
    impact_class,
    jump_windows,
    lyapunov,
    lyapunov_exponent,
    mesh_harmonics,
    spectrum,
)
from tests.conftest import long_checks


def test_lorenz_largest_exponent_is_about_0_906():
    s, r, b = 10.0, 28.0, 8.0 / 3.0

    def rhs(t, x):
        return np.array([s * (x[1] - x[0]), x[0] * (r - x[2]) - x[1], x[0] * x[1] - b * x[2]])

    def jac(t, x):
        return np.array([[-s, s, 0.0], [r - x[2], -1.0, -x[0]], [x[1], x[0], -b]])

    steps = 100000 if long_checks() else 30000
    lam = lyapunov_exponent(rhs, jac, [1.0, 1.0, 1.0], dt=0.01, steps=steps, transient_steps=1000)
    assert lam == pytest.approx(0.906, abs=0.06 if not long_checks() else 0.03)


def test_gear_exponent_negative_on_a_period_1_response_and_positive_on_chaos():
    model = modelgen.load_model(case="unmodified", backend="c")
    steady = lyapunov(model, 6000.0, 600.0, periods=100)
    assert steady.per_mesh_period < -0.01
    chaos = lyapunov(
        model, 2900.0, 10.0, transient_periods=600, periods=200
    )  # from rest: the chaotic attractor
    assert chaos.per_mesh_period > 0.02


def _constructed(up, down, separation=None, backside=None):
    rpm = np.arange(len(up)) * 10.0 + 5000.0
    data = {"delta_rms": (("direction", "speed"), np.array([up, down]))}
    if separation is not None:
        data["separation_periods"] = ("speed", np.array(separation))
        data["backside_periods"] = ("speed", np.array(backside))
    return xr.Dataset(data, coords={"direction": ["up", "down"], "speed": rpm})


def test_jump_windows_of_a_constructed_hysteresis():
    up = [1, 1, 1, 1, 1, 1, 3, 3, 3]  # up stays low until 5050, then jumps
    down = [1, 1, 3, 3, 3, 3, 3, 3, 3]  # down stays high down to 5020, then drops
    (window,) = jump_windows(_constructed(up, down))
    assert (window.start_rpm, window.end_rpm) == (5020.0, 5050.0)
    assert window.jump_up_rpm == 5050.0 and window.jump_down_rpm == 5020.0
    assert jump_windows(_constructed(up, up)) == []


def test_impact_classes():
    ds = xr.Dataset(
        {"separation_periods": ("speed", [0, 5, 5]), "backside_periods": ("speed", [0, 0, 2])},
        coords={"speed": [1.0, 2.0, 3.0]},
    )
    assert list(impact_class(ds).values) == ["no impact", "single-sided impact", "double-sided impact"]


def test_mesh_harmonics_of_a_known_signal():
    fm, n = 950.0, 20
    t = np.arange(n * 256) / (256 * fm)
    signal = 3.0 + 2.0 * np.sin(2 * np.pi * fm * t) + 0.5 * np.cos(2 * np.pi * 3 * fm * t + 0.3)
    amps = mesh_harmonics(signal, t[1] - t[0], fm)
    assert amps[0] == pytest.approx(2.0, rel=1e-9) and amps[2] == pytest.approx(0.5, rel=1e-9)
    assert amps[1] < 1e-9
    orders, _ = spectrum(signal, t[1] - t[0], fm)
    assert orders[1] == pytest.approx(1.0 / n)


def test_coexisting_attractors_where_up_and_down_disagree():
    model = modelgen.load_model(case="unmodified", backend="c")
    ds = modelgen.sweep(
        model,
        [2880.0, 2900.0, 2920.0],
        10.0,
        direction="both",
        transient_periods=300,
        record_periods=32,
        workers=2,
    )
    assert jump_windows(ds)  # the two branches differ here
    rng = np.random.default_rng(0)
    B = model.params["half_backlash"]
    states = [
        np.r_[np.zeros(4), rng.uniform(-2 * B, 3 * B), np.zeros(4), rng.uniform(-2, 2)] for _ in range(16)
    ]
    found = coexisting_attractors(model, 2900.0, 10.0, states, workers=2)
    assert len(found) >= 2
    assert sum(a.share for a in found) == pytest.approx(1.0)
    kinds = {(a.motion.kind, a.motion.period) for a in found}
    assert len(kinds) >= 2  # distinct motions, not one attractor split in two
