"""Pseudo-arclength continuation: through the folds of the spur pair's softening window (which
bracket the window of its up and down sweeps), onto the period-2 branch at a period doubling, and
along the face gear's period-1 branch."""

import numpy as np
import pytest

import modelgen
from modelgen.analysis import classify_motion, jump_windows
from modelgen.orbits.shooting import shoot
from modelgen.orbits.continuation import continue_orbit, switch_at_period_doubling, trace
from modelgen.errors import ParameterError


@pytest.fixture(scope="module")
def spur():
    return modelgen.load_model(model="spur")


def test_the_folds_bracket_the_sweeps_jump_window(spur):
    step = 0.02
    omega = np.round(np.arange(0.60, 1.2001, step), 4)
    ds = modelgen.sweep(
        spur,
        omega,
        0.1,
        direction="both",
        transient_periods=400,
        record_periods=40,
        initial_state=[1.1, 0.0],
        workers=1,
    )
    ds["amplitude"] = (ds["delta_max"] - ds["delta_min"]) / 2
    (window,) = jump_windows(ds, "amplitude", rtol=0.1)
    branch = continue_orbit(spur, shoot(spur, 0.6, 0.1, [1.1, 0.0]), (0.6, 1.2), speed_tol=1e-5)
    folds = sorted(e.rpm for e in branch.bifurcations if e.kind == "fold")
    assert len(folds) == 2 and branch.stopped.startswith("left the range")
    low, high = folds
    # the down sweep jumps between its last speed on the upper branch and the next one down
    assert window.jump_down_rpm - step < low <= window.jump_down_rpm
    assert window.jump_up_rpm <= high < window.jump_up_rpm + step
    # stable up to the first fold, unstable between them, stable after
    turns = np.nonzero(np.diff(np.sign(np.diff(branch.rpm))))[0]
    assert not branch.stable[turns[0] + 2 : turns[1]].any()
    assert branch.stable[: turns[0] - 1].all() and branch.stable[turns[1] + 2 :].all()


def test_period_doubling_is_located_and_the_period_2_branch_found():
    m = modelgen.load_model(model="spur", overrides={"F_a": 0.2})
    branch = continue_orbit(m, shoot(m, 2.0, 0.1, [1.1, 0.0]), (1.4, 2.0), direction=-1, speed_tol=1e-6)
    (pd,) = [e for e in branch.bifurcations if e.kind == "period-doubling"]
    assert abs(pd.multipliers + 1).min() < 1e-3  # a multiplier at -1
    assert 1.55 < pd.rpm < 1.65
    doubled = switch_at_period_doubling(m, pd, 0.1)
    assert doubled.period == 2 and doubled.stable and doubled.rpm < pd.rpm  # supercritical, below the speed
    # a simulation there settles on it: period-2, through both of its section points. The sweep
    # kernel steps across |delta| = B without splitting (error O(h^2) there), hence its finer step.
    r = modelgen.run(
        m, doubled.rpm, 0.1, transient_periods=1000, record_periods=8, initial_state=doubled.state, steps=1280
    )
    motion = classify_motion(r.poincare)
    assert (motion.kind, motion.period) == ("period-n", 2)
    assert (
        min(np.max(np.abs(r.poincare[-1] - doubled.state)), np.max(np.abs(r.poincare[-2] - doubled.state)))
        < 5e-5
    )


def test_trace_on_the_face_gear_keeps_one_stable_branch():
    m = modelgen.load_model(case=2)
    traced = trace(
        m, 600.0, (5900.0, 6100.0), sweep_points=5, transient_periods=200, record_periods=4, workers=1
    )
    (branch,) = traced.branches
    assert branch.stable.all() and traced.bifurcations == []
    # the branch passes through the sweep's attractors
    ups = traced.sweep.sel(direction="up")
    for speed, X in zip(ups["speed"].values[1:-1], ups["poincare"].values[1:-1, -1]):
        k = np.argmin(np.abs(branch.rpm - speed))
        assert abs(branch.rpm[k] - speed) < 60
        assert np.max(np.abs(branch.states[k] - X)) / np.max(np.abs(X)) < 5e-3


def test_continuation_refuses_bad_ranges(spur):
    orbit = shoot(spur, 0.6, 0.1, [1.1, 0.0])
    with pytest.raises(ParameterError, match="outside rpm_range"):
        continue_orbit(spur, orbit, (0.7, 1.2))
    with pytest.raises(ParameterError, match="0 < low < high"):
        continue_orbit(spur, orbit, (0.0, 1.2))
    with pytest.raises(ParameterError, match="direction 2 is refused"):
        continue_orbit(spur, orbit, (0.5, 1.2), direction=2)


def test_a_grazing_corner_it_cannot_pass_ends_the_branch_and_is_said():
    # face gear, 10 N m: the in-mesh period-1 orbit grazes delta = B near 2910 rpm, where the sweeps'
    # impacting region begins; the branch turns there and comes back along itself
    m = modelgen.load_model(case=2)
    start = modelgen.run(m, 2850.0, 10.0, transient_periods=1500, record_periods=1).final_state
    branch = continue_orbit(m, shoot(m, 2850.0, 10.0, start), (2850.0, 2950.0), max_points=400)
    assert branch.stopped.startswith("came back along itself after a corner at speed 29")
    assert 2900 < branch.rpm.max() < 2915 and branch.stable.all()
    assert not [e for e in branch.bifurcations if e.kind == "fold"]  # no false fold
    assert np.all(np.diff(branch.rpm) > 0)  # the retraced part is dropped
