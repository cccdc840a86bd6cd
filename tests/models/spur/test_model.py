"""The 1DOF spur-gear pair with backlash (nondimensional, from its model file): away from
resonance it is the linear oscillator; near it, contact loss makes it soften, and an up and a down
sweep of Omega jump at different speeds, the window lying below the linear resonance."""

import numpy as np
import pytest

import modelgen
from modelgen.analysis import jump_windows
from modelgen.errors import ParameterError


@pytest.fixture(scope="module")
def spur():
    return modelgen.load_model(model="spur", backend="c")


@pytest.fixture(scope="module")
def both(spur):
    omega = np.round(np.arange(0.60, 1.2001, 0.02), 4)
    return modelgen.sweep(
        spur, omega, 0.1, direction="both", transient_periods=400, record_periods=40, initial_state=[1.1, 0.0]
    )


def test_declared_defaults_and_the_one_mode(spur):
    assert dict(spur.params.values) == {"zeta": 0.05, "b": 1.0, "F_m": 0.1, "F_a": 0.02}
    assert spur.natural_frequencies() == pytest.approx([1 / (2 * np.pi)], rel=1e-12)
    assert spur.mesh_frequency(1.0) == pytest.approx(1 / (2 * np.pi))


def test_in_mesh_it_is_the_linear_oscillator(both):
    # while the teeth stay in contact, x = b + F_m + F_a H(Omega) cos(Omega t - phase)
    zeta, F_a = 0.05, 0.02
    for direction in ("up", "down"):
        ds = both.sel(direction=direction)
        in_mesh = ds["separation_periods"].values == 0
        omega = ds["speed"].values[in_mesh]
        amplitude = (ds["delta_max"] - ds["delta_min"]).values[in_mesh] / 2
        linear = F_a / np.sqrt((1 - omega**2) ** 2 + (2 * zeta * omega) ** 2)
        assert in_mesh.sum() >= 15
        np.testing.assert_allclose(amplitude, linear, rtol=2e-3)
        np.testing.assert_allclose(ds["delta_mean"].values[in_mesh], 1.1, rtol=1e-3)


def test_up_and_down_sweeps_show_the_softening_jump(both):
    windows = jump_windows(both, "delta_rms", rtol=0.02)
    assert len(windows) == 1
    w = windows[0]
    # softening: the two branches coexist below the linear resonance Omega = 1
    assert 0.7 <= w.jump_down_rpm < w.jump_up_rpm < 1.0
    window = (both["speed"] >= w.start_rpm) & (both["speed"] <= w.end_rpm)
    up, down = (
        both.sel(direction="up").where(window, drop=True),
        both.sel(direction="down").where(window, drop=True),
    )
    amp_up = (up["delta_max"] - up["delta_min"]) / 2
    amp_down = (down["delta_max"] - down["delta_min"]) / 2
    assert np.all(amp_down > 2 * amp_up)  # the down sweep stays on the large, contact-loss branch
    assert np.all(down["separation_periods"] == 40) and np.all(up["separation_periods"] == 0)


def test_spur_refuses_what_it_does_not_have():
    with pytest.raises(ParameterError, match="model 'spur' has no cases"):
        modelgen.load_model(model="spur", case=2)
    with pytest.raises(
        ParameterError,
        match=r"parameter 'zeta' = 2.0 is refused: it must be a finite number >= 0 and in \[0, 1\]",
    ):
        modelgen.load_model(model="spur", overrides={"zeta": 2.0})
    with pytest.raises(ParameterError, match="parameter 'k_0' .* is unknown to model 'spur'"):
        modelgen.load_model(model="spur", overrides={"k_0": 1.0})
    spur = modelgen.load_model(model="spur")
    with pytest.raises(
        ParameterError, match=r"speed Omega = -1.0 is refused: it must be a finite number > 0"
    ):
        spur.mesh_frequency(-1.0)
    with pytest.raises(ParameterError, match=r"parameter 'F_m' = 500.0 is refused"):
        modelgen.run(spur, 1.0, 500.0)


def test_analysis_takes_the_spur_pair(spur):
    from modelgen.analysis import coexisting_attractors, lyapunov

    # inside the window two period-1 attractors coexist: the in-mesh one and the contact-loss one
    starts = [[1.1 + a, v] for a in (-0.3, 0.0, 0.3) for v in (-0.3, 0.0, 0.3)]
    found = coexisting_attractors(spur, 0.85, 0.1, starts)
    assert [(a.motion.kind, a.motion.period) for a in found] == [("period-n", 1)] * 2
    assert sum(len(a.members) for a in found) == 9
    # in mesh the pair is the linear oscillator, whose Lyapunov exponents are both -zeta
    estimate = lyapunov(spur, 1.3, 0.1, initial_state=[1.1, 0.0], periods=1000).per_second
    assert estimate == pytest.approx(-0.05, rel=2e-2)  # the two-trajectory estimate converges like 1/periods
