"""Shooting finds periodic orbits, stable or not; a stable one is the sweep's attractor and its
multipliers are those of a finite-difference monodromy."""

import numpy as np
import pytest

import modelgen
from modelgen.orbits.shooting import shoot, state_scale
from modelgen.errors import ModelgenError
from modelgen.orbits.flow import flow


def test_stable_orbit_is_the_sweeps_attractor_with_fd_multipliers():
    m = modelgen.load_model(case=2)
    ds = modelgen.sweep(m, [6000.0], 600.0, transient_periods=1500, record_periods=4, workers=1)
    attractor = ds["final_state"].values[0]
    orbit = shoot(m, 6000.0, 600.0, ds["poincare"].values[0, 0])
    assert orbit.stable and orbit.period == 1 and orbit.residual < 1e-10
    scale = state_scale(orbit.state)
    assert np.max(np.abs(orbit.state - attractor) / scale) < 1e-6  # the sweep kernel's attractor
    columns = []
    for i in range(len(orbit.state)):
        e = np.zeros(len(orbit.state))
        e[i] = 1e-6 * scale[i]
        columns.append(
            (flow(m, 6000.0, 600.0, orbit.state + e).state - flow(m, 6000.0, 600.0, orbit.state - e).state)
            / (2 * e[i])
        )
    fd = np.sort_complex(np.linalg.eigvals(np.stack(columns, axis=1)))
    np.testing.assert_allclose(np.sort_complex(orbit.multipliers), fd, atol=1e-6)


def test_shooting_finds_the_unstable_orbit_a_sweep_cannot():
    from modelgen.orbits.continuation import continue_orbit

    m = modelgen.load_model(model="spur")
    branch = continue_orbit(m, shoot(m, 0.6, 0.1, [1.1, 0.0]), (0.6, 1.2))
    k = np.nonzero(~branch.stable & (np.abs(branch.rpm - 0.85) < 0.01))[0][0]
    orbit = shoot(m, float(branch.rpm[k]), 0.1, branch.states[k] * (1 + 1e-3))
    assert not orbit.stable and abs(orbit.multipliers[0]) > 1
    assert np.allclose(orbit.state, branch.states[k], rtol=1e-6)
    # a simulation started on it leaves it for one of the two attractors
    r = modelgen.run(
        m, orbit.rpm, 0.1, transient_periods=400, record_periods=2, initial_state=orbit.state * (1 + 1e-6)
    )
    assert np.max(np.abs(r.final_state - orbit.state)) > 1e-2


def test_shooting_says_when_it_finds_nothing():
    m = modelgen.load_model(model="spur")
    with pytest.raises(ModelgenError, match="shooting found no period-1 orbit at 0.85"):
        shoot(m, 0.85, 0.1, [1.35, 0.0], max_iterations=3)
