"""The shared detectors on motion sequences and sweeps whose bifurcations are known by construction."""

import numpy as np
import pytest
import xarray as xr

from modelgen.analysis.bifurcations import (
    PeriodDoubling,
    chaos_onsets,
    chaotic_speeds,
    first_impact,
    matched,
    motion_classes,
    near,
    period_doublings,
    up_down_classes,
    windows_at,
)
from modelgen.analysis.jumps import JumpWindow
from modelgen.analysis.motion import Motion


def motion(kind: str, period: int | None = None) -> Motion:
    return Motion(kind, period, None, period or 0, "constructed")


P = {n: motion("period-n", n) for n in (1, 2, 3, 4, 6)}
CHAOS, QUASI = motion("chaotic"), motion("quasi-periodic")


def test_period_doublings_are_p_n_to_p_2n_between_neighbours_only():
    rpm = np.arange(10.0)
    motions = [P[1], P[2], P[4], CHAOS, P[2], P[3], P[6], QUASI, P[1], P[2]]
    found = period_doublings(rpm, motions)
    assert found == [
        PeriodDoubling(1.0, 1, 2),
        PeriodDoubling(2.0, 2, 4),
        PeriodDoubling(6.0, 3, 6),
        PeriodDoubling(9.0, 1, 2),
    ]
    assert [d.text for d in found[:2]] == ["P1 -> P2", "P2 -> P4"]
    # a halving, a tripling, a doubling across a non-periodic speed are none
    assert period_doublings(rpm[:4], [P[2], P[1], P[3], P[6]]) == [PeriodDoubling(3.0, 3, 6)]
    assert period_doublings(rpm[:3], [P[1], CHAOS, P[2]]) == []


def test_period_doublings_follow_the_sweeps_order():
    # a down sweep: speeds descending, the doubling at the lower speed
    assert period_doublings([300.0, 200.0, 100.0], [P[1], P[1], P[2]]) == [PeriodDoubling(100.0, 1, 2)]


def test_chaotic_speeds_and_the_onsets_of_their_runs():
    rpm = np.array([10.0, 20, 30, 40, 50, 60])
    motions = [CHAOS, CHAOS, P[1], CHAOS, QUASI, CHAOS]
    assert chaotic_speeds(rpm, motions) == [10.0, 20.0, 40.0, 60.0]
    assert chaos_onsets(rpm, motions) == [10.0, 40.0, 60.0]
    assert chaos_onsets(rpm, [P[1]] * 6) == []


def test_near_matched_and_windows_at_use_the_relative_tolerance():
    assert near(101.9, 100.0, 0.02) and not near(102.1, 100.0, 0.02) and near(98.1, 100.0, 0.02)
    assert matched([5770.0, 6000.0], (5762.0, 6545.0), 0.02) == [5762.0]
    windows = [
        JumpWindow(5600.0, 5700.0, 5650.0, 5610.0, 0.1),
        JumpWindow(6000.0, 6100.0, 6050.0, 6010.0, 0.1),
    ]
    assert windows_at(windows, 5631.0, 5701.0, 0.02) == windows[:1]
    assert windows_at(windows, 5631.0, 6100.0, 0.02) == []


def _sweep(poincare_up, poincare_down, separation, backside) -> xr.Dataset:
    rpm = np.array([100.0, 200.0, 300.0])
    return xr.Dataset(
        {
            "poincare": (("direction", "speed", "period", "state"), np.stack([poincare_up, poincare_down])),
            "separation_periods": (("direction", "speed"), np.array(separation)),
            "backside_periods": (("direction", "speed"), np.array(backside)),
        },
        coords={"direction": ["up", "down"], "speed": rpm},
    )


def test_on_a_constructed_sweep_the_classes_doublings_and_first_impact():
    period = np.arange(16)
    one = np.ones((16, 2))
    two = np.stack([np.where(period % 2, 1.0, 2.0), np.ones(16)], axis=1)
    up = np.stack([one, two, two])
    down = np.stack([one, one, two])
    ds = _sweep(up, down, [[0, 3, 3], [0, 0, 0]], [[0, 0, 2], [0, 0, 0]])
    classes = up_down_classes(ds)
    assert [(m.kind, m.period) for m in classes["up"]] == [("period-n", 1), ("period-n", 2), ("period-n", 2)]
    assert [m.period for m in motion_classes(ds.sel(direction="down"))] == [1, 1, 2]
    assert period_doublings(ds["speed"].values, classes["up"]) == [PeriodDoubling(200.0, 1, 2)]
    assert first_impact(ds) == 200.0
    assert first_impact(ds, "double-sided impact") == 300.0
    assert first_impact(ds, direction="down") is None


@pytest.mark.parametrize("kind", ["single-sided impact", "double-sided impact", "no impact"])
def test_first_impact_of_a_sweep_without_any_is_none_unless_asked_for_none(kind):
    ds = _sweep(np.ones((3, 16, 2)), np.ones((3, 16, 2)), [[0, 0, 0]] * 2, [[0, 0, 0]] * 2)
    assert first_impact(ds, kind) == (100.0 if kind == "no impact" else None)
