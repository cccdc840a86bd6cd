"""Periods are minimal and a run that has not settled says so: a record that settles onto period 1
inside the record is no period-2 orbit; basin maps continue an unsettled run (its transient doubled
up to a cap) or label it "not settled"; the basin map's axes are the grid's, with units."""

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest

import modelgen
from modelgen.analysis import classify_motion
from modelgen.analysis.basins import NOT_SETTLED, minimal_period, next_transient
from modelgen.analysis.motion import motion_name, unsettled
from modelgen.plots import _basin_figure, grid_extent

GOLDEN = (np.sqrt(5) - 1) / 2
SPEED, TORQUE = 6600, 600  # the unmodified drive: the issue's cell read period 2 after 300 periods


@pytest.fixture(scope="module")
def unmodified():
    return modelgen.load_model(case="unmodified")


def flipping(points: int, r: float = 0.9, a: float = 1.5e-6) -> np.ndarray:
    """x_k = 1 + a (-r)^k: |x[k+1] - x[k]| over 1e-6 for the first points, |x[k+2] - x[k]| never."""
    k = np.arange(points)
    return np.c_[1.0 + a * (-r) ** k, 2.0 - 0.5 * a * (-r) ** k]


def test_a_record_settling_onto_period_1_is_a_transient_not_period_2():
    samples = flipping(100)
    d2 = np.max(np.abs(samples[2:] - samples[:-2]) / np.max(np.abs(samples), axis=0), axis=1)
    assert d2.max() <= 1e-6  # every pair two apart within tol: the old rule said period 2
    m = classify_motion(samples)
    assert (m.kind, m.period) == ("transient", 1), m.evidence
    assert motion_name(m) == "transient"
    assert classify_motion(samples[40:]).period == 1 and classify_motion(samples[40:]).kind == "period-n"


def test_the_gear_after_300_periods_settles_onto_period_1_not_period_2(unmodified):
    early = modelgen.run(unmodified, SPEED, TORQUE, transient_periods=300, record_periods=100)
    m = classify_motion(early.poincare)
    assert (m.kind, m.period) == ("transient", 1), m.evidence
    assert unsettled(early.poincare, max_period=16)[0] == 1
    later = modelgen.run(unmodified, SPEED, TORQUE, transient_periods=600, record_periods=100)
    assert motion_name(classify_motion(later.poincare)) == "period-1"
    assert unsettled(later.poincare, max_period=16) is None


def test_the_settling_test_on_known_sequences():
    k = np.arange(100)
    assert unsettled(np.tile([[1.0, 2.0], [3.0, -1.0]], (50, 1))) is None  # period 2, settled
    n, why = unsettled(np.c_[1 + 0.5 * 0.99**k, 0.3 * 0.99**k])  # falls 2.7-fold: still converging
    assert n == 1 and "still converging" in why
    angle = 2 * np.pi * GOLDEN * np.arange(300)
    assert (
        unsettled(np.c_[np.cos(angle), np.sin(angle)]) is None
    )  # a rotation does not settle: none to wait for
    x = np.empty(300)
    x[0] = 0.3141
    for i in range(299):
        x[i + 1] = 4.0 * x[i] * (1 - x[i])
    assert unsettled(x) is None  # chaos neither


def test_the_transient_doubles_up_to_the_cap():
    schedule, done = [300], 300
    while (done := next_transient(done, 100, 2000)) is not None:
        schedule.append(done)
    assert schedule == [300, 600, 1200, 2000]
    assert next_transient(300, 100, 300) is None and next_transient(0, 16, 100) == 16


def test_minimal_period_within_the_tolerance():
    scale = np.array([1.0, 1.0])
    two = np.array([[0.5, 0.1], [0.5 + 1e-5, 0.1]])
    assert minimal_period(two, scale, 1e-3) == 1 and minimal_period(two, scale, 1e-6) == 2
    four = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1e-6], [1.0, 0.0]])
    assert minimal_period(four, scale, 1e-3) == 2


def test_the_issues_basins_cells_are_period_1_or_not_settled(unmodified):
    """A handful of the issue's starts (its grid: delta -2e-4..4e-4 m, delta_dot -0.2..0.2 m/s)."""
    grid = {"delta": (-2e-4, 2e-4, 3), "delta_dot": (-0.2, 0.2, 2)}
    ds = modelgen.basins(unmodified, SPEED, TORQUE, grid=grid, workers=1)
    assert set(ds["motion"].values.ravel()) <= {"period-1", "not settled"}
    assert list(ds["kind"].values) == ["period-1"] and list(ds["period"].values) == [1]
    assert (ds["transient"].values > 300).any()  # continued past the default 300 periods
    assert ds.attrs["max_transient_periods"] == 2000
    # capped at the default transient: nothing is continued, and nothing is called period 2
    capped = modelgen.basins(unmodified, SPEED, TORQUE, grid=grid, workers=1, max_transient_periods=300)
    assert (capped["transient"].values == 300).all()
    assert "period-2" not in set(capped["motion"].values.ravel()) and "period-2" not in set(
        capped["kind"].values
    )
    assert ((capped["basin"].values == NOT_SETTLED) == (capped["motion"].values == "not settled")).all()
    assert (capped["basin"].values == NOT_SETTLED).any()

    fig, ax = _basin_figure(ds)
    assert ax.get_xlim() == pytest.approx(grid_extent(ds["delta"].values))
    assert ax.get_ylim() == pytest.approx(grid_extent(ds["delta_dot"].values))
    assert ax.get_xlim() == pytest.approx((-3e-4, 3e-4)) and ax.get_ylim() == pytest.approx((-0.4, 0.4))
    assert ax.get_xlabel() == "delta at t = 0 (m)" and ax.get_ylabel() == "delta_dot at t = 0 (m/s)"
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "attractor 0: period-1, 100 % of the states" in legend
    assert any("outside the grid" in t for t in legend)  # its delta_dot is about -3.2 m/s
    bbox = ax.get_legend().get_window_extent(fig.canvas.get_renderer())
    assert bbox.x0 >= ax.get_window_extent(fig.canvas.get_renderer()).x1  # beside the map, not on it


def test_a_nondimensional_grid_says_so():
    spur = modelgen.load_model(model="spur")
    ds = modelgen.basins(
        spur,
        0.85,
        0.1,
        grid={"delta": (-2.0, 3.0, 3), "delta_dot": (-1.5, 1.5, 3)},
        record_periods=16,
        workers=1,
    )
    _, ax = _basin_figure(ds)
    assert ax.get_xlabel() == "delta at t = 0 (nondimensional)"
    assert ax.get_xlim() == pytest.approx((-3.25, 4.25)) and ax.get_ylim() == pytest.approx((-2.25, 2.25))
