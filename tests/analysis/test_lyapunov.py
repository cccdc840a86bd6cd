"""The Lyapunov estimate at operating points with a run plan equals the keyword form bit for bit."""

import pytest

import modelgen
from modelgen.analysis.lyapunov import lyapunov_points, lyapunov_speeds
from modelgen.errors import ParameterError


def test_lyapunov_points_equal_lyapunov_speeds():
    spur = modelgen.load_model(model="spur")
    speeds = [0.5, 1.3, 0.9]
    by_keyword = lyapunov_speeds(spur, speeds, 0.1, transient_periods=50, periods=10)
    plan = modelgen.RunPlan(transient_periods=50)
    assert lyapunov_points([spur.at(s, 0.1) for s in speeds], plan, periods=10) == by_keyword
    with pytest.raises(ParameterError, match="operating points of one model"):
        lyapunov_points([], plan, periods=10)
