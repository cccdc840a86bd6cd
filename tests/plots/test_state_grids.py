"""The grid figures' arithmetic: a grid axis's cells span half a step beyond its first and last
values, and each motion name falls in its regime."""

import numpy as np

from modelgen.plots.state_grids import REGIMES, grid_extent, regime_labels


def test_a_grid_axis_spans_its_cells():
    assert grid_extent(np.array([0.0, 1.0, 2.0])) == (-0.5, 2.5)
    assert grid_extent(np.array([3.0])) == (2.5, 3.5)


def test_each_motion_falls_in_its_regime():
    motion = np.array([["period-1", "period-2"], ["chaotic", "diverged"]])
    period = np.array([[1, 2], [0, 0]])
    labels = regime_labels(motion, period)
    assert [[REGIMES[k] for k in row] for row in labels] == [
        ["period-1", "period-n (n > 1)"],
        ["chaotic", "diverged"],
    ]
