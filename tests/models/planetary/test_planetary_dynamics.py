"""planetary4 with backlash, nonlinear: contact loss and a jump near the resonance of its lowest
planet mode of high mesh participation (5964 Hz, met by the first mesh harmonic at about 17 600 rpm,
where Parker's rule lets the first harmonic excite planet modes only: 26 mod 4 = 2), as Ambarisha &
Parker (J. Sound Vib. 302, 2007) find for planetary sets; located impacts on every mesh."""

from __future__ import annotations

import numpy as np
import pytest

import modelgen
from modelgen.analysis import impact_class

# one worker computes the module's sweep once (pytest-xdist would give each worker its own)
pytestmark = pytest.mark.xdist_group("planetary4-sweep")

SPEEDS = np.array([16000.0, 16250.0, 16500.0, 16750.0, 17000.0, 17250.0])  # sun rpm


@pytest.fixture(scope="module")
def planetary4():
    return modelgen.load_model(model="planetary4")


@pytest.fixture(scope="module")
def sweep(planetary4):
    # its chains speed by speed: as two lanes of one call (one step count here) they would compile
    # planetary4's lane library, 20 s of the suite (the long check's; planetary3's lanes are CI's)
    return modelgen.sweep(
        planetary4,
        SPEEDS,
        50.0,
        transient_periods=300,
        record_periods=100,
        direction="both",
        workers=2,
        lanes=False,
    )


def test_the_sweep_has_a_mesh_dimension_named_by_the_meshes(sweep, planetary4):
    names = [m.name for m in planetary4.generated.meshes]
    assert list(sweep["mesh"].values) == names and len(names) == 8
    assert sweep["mesh_delta_rms"].dims == ("direction", "speed", "mesh")
    # the variables without `mesh` are the first mesh's
    np.testing.assert_array_equal(sweep["delta_rms"].values, sweep["mesh_delta_rms"].sel(mesh="sun_1").values)


def test_the_teeth_separate_near_the_resonance_and_the_branches_differ(sweep):
    separated = sweep["mesh_separation_periods"].max("mesh")
    up, down = separated.sel(direction="up").values, separated.sel(direction="down").values
    assert up[0] == down[0] == 0, "far below the resonance the teeth stay in contact"
    assert up[-1] > 50 and down[-1] > 50, "at the resonance they separate in most periods"
    # the jump: a speed where the branch come down from the resonance still separates and the one
    # come up from below does not (backlash softens the mode)
    jumped = (down > 50) & (up == 0)
    assert jumped.any(), (up.tolist(), down.tolist())
    swing = sweep["mesh_delta_max"] - sweep["mesh_delta_min"]
    at = int(np.argmax(jumped))
    assert float(swing.sel(direction="down").isel(speed=at).max()) > 2 * float(
        swing.sel(direction="up").isel(speed=at).max()
    )


def test_each_mesh_has_its_impact_class(sweep):
    classes = impact_class(sweep, per_mesh=True)
    assert classes.dims == ("direction", "speed", "mesh")
    assert set(classes.sel(direction="up").isel(speed=0).values) == {"no impact"}
    at_resonance = classes.sel(direction="up").isel(speed=-1)
    sun = at_resonance.sel(mesh=[f"sun_{n}" for n in range(1, 5)]).values
    assert "no impact" not in set(sun), at_resonance.values.tolist()  # the sun meshes separate there


def test_located_impacts_are_counted_on_each_mesh(planetary4):
    run = modelgen.run(
        planetary4, 17000.0, 50.0, transient_periods=100, record_periods=50, locate_impacts=True
    )
    crossings = [m.crossings for m in run.meshes]
    assert all(c > 0 for c in crossings), crossings
    assert run.split_steps == sum(crossings)
    assert [m.name for m in run.meshes][:2] == ["sun_1", "sun_2"]


def test_every_mesh_has_its_dynamic_factor_and_the_free_rotation_is_no_instability(planetary4, sweep):
    from modelgen.analysis.dynamic_factor import dynamic_factor_map, rating_factor

    df = dynamic_factor_map(planetary4, [2000.0, 17000.0], 50.0, sources=("all",))
    # at rest each planet carries a quarter of the sun's torque through its sun and its ring mesh:
    # T_s / (N r_s) on all eight
    np.testing.assert_allclose(df.mesh_static_force, 50.0 / (4 * 0.0387), rtol=1e-9)
    # the sun and carrier's free rotation (multiplier exactly 1) is deflated, as the flow does
    assert np.all(df.radius < 1.0 - 1e-6), df.radius
    sun, ring = df.mesh_factor[:4, 0], df.mesh_factor[4:, 0]
    np.testing.assert_allclose(sun, sun[:1].repeat(4, axis=0), rtol=1e-9)  # equally spaced: alike
    np.testing.assert_allclose(ring, ring[:1].repeat(4, axis=0), rtol=1e-9)
    assert np.all(df.mesh_factor[:, 0, 0] < 1.0) and np.all(df.mesh_factor[:, 0, 1] > 1.0)
    # the rating factor of the sweep, every mesh's
    rated = rating_factor(sweep, planetary4)
    assert rated.dims == ("direction", "speed", "mesh")
    np.testing.assert_allclose(
        rated.values, sweep["mesh_force_max"].values / (50.0 / (4 * 0.0387)), rtol=1e-9
    )


def test_periodic_orbits_of_the_planetary_set_are_isolated_and_continue(planetary4):
    """Shooting, Floquet and continuation on 42 states with a free rotation: the rotation's neutral
    multiplier is deflated to 0 (`Model.neutral_directions`), the others are the orbit's own."""
    from modelgen.orbits.continuation import continue_orbit
    from modelgen.orbits.shooting import shoot

    start = modelgen.run(planetary4, 10000.0, 50.0, transient_periods=300, record_periods=2)
    orbit = shoot(planetary4, 10000.0, 50.0, start.final_state, steps=400)  # 400: a short check
    mu = np.sort(np.abs(orbit.multipliers))
    assert orbit.residual < 1e-8
    assert mu[0] < 1e-12 and 0.9 < mu[-1] < 1.0  # the free rotation's, then lightly damped modes
    assert start.separation_periods == 0  # stable in contact, as the run says
    branch = continue_orbit(
        planetary4, orbit, (9900.0, 10100.0), max_points=4, step=0.05, max_step=0.2, steps=400
    )
    assert len(branch.speed) == 4 and all(branch.stable) and branch.speed[-1] > 10020.0
