"""The dynamic-factor map: the linear steady state's unloading of the mesh, against sweeps."""

import numpy as np
import pytest

import modelgen
from modelgen.analysis.dynamic_factor import dynamic_factor_map
from modelgen.errors import ModelgenError, ParameterError
from modelgen.sweeps import sweep


def _first_separation(ds) -> float:
    separated = ds["separation_periods"].values > 0
    return float(ds["speed"].values[np.argmax(separated)]) if separated.any() else np.nan


@pytest.mark.parametrize(
    "model_args, speeds, load",
    [
        # the spur pair below its resonance: F_a / F_m = 0.2, zeta 0.05
        (dict(model="spur"), np.linspace(0.80, 0.95, 31), 0.1),
        # the unmodified face gear at 600 N m, where its stiffness harmonics first unload the mesh
        (dict(case="unmodified"), np.arange(5200.0, 5351.0, 10.0), 600.0),
    ],
)
def test_separation_starts_where_the_dynamic_factor_reaches_one(model_args, speeds, load):
    model = modelgen.load_model(backend="c", **model_args)
    df = dynamic_factor_map(model, speeds, load)
    onsets = df.reaching(1.0)
    assert len(onsets) >= 1
    ds = sweep(model, speeds, load, direction="up", transient_periods=300, record_periods=20, workers=1)
    first = _first_separation(ds)
    step = speeds[1] - speeds[0]
    # the sweep's first separating speed is the first grid speed at or beyond DF = 1
    assert onsets[0] <= first < onsets[0] + step + 1e-9
    # and below it the sweep's response is the linear one: DF < 1 there
    assert np.all(df.factor[0][speeds < first] < 1.0)


def test_linear_steady_state_is_the_swept_response_in_contact():
    """Below separation the model is linear: the sweep's min delta is the map's unloading."""
    model = modelgen.load_model(case="unmodified", backend="c")
    speeds = np.array([4000.0, 6000.0])
    df = dynamic_factor_map(model, speeds, 600.0)
    ds = sweep(model, speeds, 600.0, transient_periods=800, record_periods=10, workers=1)
    predicted = df.static_deflection - df.factor[0] * (df.static_deflection - df.half_backlash)
    assert np.all(ds["separation_periods"].values == 0)
    # the sweep samples at step starts, as the map does; equal to the transient's decay and the steps
    assert np.allclose(ds["delta_min"].values, predicted, rtol=2e-4)


def test_under_eq_47_the_dynamic_factor_does_not_depend_on_the_load():
    model = modelgen.load_model(case=2, backend="c")
    speeds = np.array([3000.0, 6500.0])
    light, heavy = (dynamic_factor_map(model, speeds, t) for t in (10.0, 600.0))
    assert np.allclose(light.factor, heavy.factor, rtol=1e-9)
    assert heavy.static_deflection - heavy.half_backlash == pytest.approx(
        60 * (light.static_deflection - light.half_backlash), rel=1e-9
    )


def test_sources_are_each_input_alone_and_all_together():
    model = modelgen.load_model(case=1, backend="c")  # only eta varies: its own map is the whole one
    df = dynamic_factor_map(model, np.array([2500.0, 3050.0]), 600.0)
    assert df.sources == ("all", "eta")
    assert np.allclose(df.factor[0], df.factor[1], rtol=1e-12)
    # load ratio 0.2 near the first mode's resonance: the fluctuation alone separates the teeth
    assert df.factor[0][1] > 1 > df.factor[0][0]
    assert df.backside_level == pytest.approx(
        1 + 2 * df.half_backlash / (df.static_deflection - df.half_backlash)
    )


def test_bad_requests_are_refused():
    model = modelgen.load_model(case=1, backend="c")
    with pytest.raises(ParameterError, match="k_m"):
        dynamic_factor_map(model, [3000.0], 600.0, sources=("k_m",))  # constant in case 1
    with pytest.raises(ParameterError):
        dynamic_factor_map(model, [-1.0], 600.0)
    with pytest.raises(ModelgenError, match="backlash"):
        dynamic_factor_map(model, [3000.0], 0.0)


def test_rating_dynamic_factor_is_the_largest_mesh_force_over_the_static_one():
    """Below separation the sweep's largest mesh force over the static one is the map's `rating`;
    the static force is k_0 (delta_static - B) and the unloading ratio is kept as `factor`."""
    from modelgen.analysis.dynamic_factor import rating_factor, static_mesh_force

    model = modelgen.load_model(case="unmodified", backend="c")
    speeds = np.array([4000.0, 6000.0])
    df = dynamic_factor_map(model, speeds, 600.0)
    assert df.static_force == pytest.approx(
        model.params["k_0"] * (df.static_deflection - df.half_backlash), rel=1e-9
    )
    assert static_mesh_force(model, 600.0) == pytest.approx(df.static_force, rel=1e-12)
    assert df.unloading is df.factor and df.rating.shape == df.factor.shape
    ds = sweep(model, speeds, 600.0, transient_periods=800, record_periods=10, workers=1)
    assert np.allclose(rating_factor(ds, model).values, df.rating[0], rtol=5e-4)
    # the rating factor exceeds 1 by the force's fluctuation: at least eta's 20 %
    assert np.all(df.rating[0] > 1.2)


def test_steady_state_is_the_maps_solution_and_carries_the_stiffness_products():
    from modelgen.analysis.dynamic_factor import steady_state

    model = modelgen.load_model(case="unmodified", backend="c")
    df = dynamic_factor_map(model, [5300.0], 600.0)
    (state,) = steady_state(model, 5300.0, 600.0)
    unloading = (state.static_deflection - state.deflection.min()) / (
        state.static_deflection - df.half_backlash
    )
    assert unloading == pytest.approx(df.factor[0, 0], rel=1e-12)
    assert state.force.max() / state.static_force == pytest.approx(df.rating[0, 0], rel=1e-12)
    h = state.harmonics(12)
    assert h[5] > 10 * h[3]  # order 6 (near f_5), not 4, carries the response at 5300 rpm


@pytest.fixture(scope="module")
def idler():
    return modelgen.load_model(model="idler")


def test_every_mesh_has_its_unloading_and_rating_factor_the_nonlinear_run_confirms(idler):
    """The idler train, in contact at these speeds: each mesh's DF and rating factor of the linear
    steady state (numpy's RK4 of the contact system) against the generated kernel's run."""
    speeds = np.array([2000.0, 5000.0, 8000.0])
    df = dynamic_factor_map(idler, speeds, 20.0, sources=("all",))
    assert df.meshes == ("mesh_12", "mesh_23") and df.mesh_factor.shape == (2, 1, 3)
    np.testing.assert_array_equal(df.factor, df.mesh_factor[0])  # the map's own figures: the first mesh's
    second = df.of_mesh("mesh_23")
    np.testing.assert_array_equal(second.factor, df.mesh_factor[1])
    assert second.static_force == df.mesh_static_force[1]
    # the idler's torque balance: one force through both meshes, T_1 / r_1 at rest
    np.testing.assert_allclose(df.mesh_static_force, 20.0 / 0.025, rtol=1e-9)
    assert not np.allclose(df.mesh_factor[0], df.mesh_factor[1], rtol=1e-2)  # the meshes differ
    for j, speed in enumerate(speeds):
        r = modelgen.run(idler, speed, 20.0, transient_periods=2000, record_periods=50)
        for i, mesh in enumerate(r.meshes):
            assert mesh.separation_periods == 0
            static = df.mesh_static_deflection[i]
            unloading = (static - mesh.delta.min) / (static - df.mesh_half_backlash[i])
            assert unloading == pytest.approx(df.mesh_factor[i, 0, j], rel=2e-4)
            assert mesh.force.max / df.mesh_static_force[i] == pytest.approx(
                df.mesh_rating[i, 0, j], rel=2e-4
            )
    with pytest.raises(
        ParameterError, match="mesh 'mesh_9' is not one of the map's meshes: mesh_12, mesh_23"
    ):
        df.of_mesh("mesh_9")
