"""The flow over whole mesh periods and its monodromy matrix from the variational equations in the
generated C. The monodromy is the derivative of the computed map (central differences agree); at
orbits that cross |delta| = B the agreement improves with the step, so the continuous backlash
force needs no saltation matrix (one would leave an O(1) difference)."""

import numpy as np
import pytest

import modelgen
from modelgen.errors import ParameterError
from modelgen.orbits.shooting import state_scale
from modelgen.orbits.flow import flow


def fd_monodromy(model, rpm, torque, X, *, steps=None, eps=1e-6):
    scale = state_scale(X)
    columns = []
    for i in range(len(X)):
        e = np.zeros(len(X))
        e[i] = eps * scale[i]
        plus = flow(model, rpm, torque, X + e, steps=steps, monodromy=False).state
        minus = flow(model, rpm, torque, X - e, steps=steps, monodromy=False).state
        columns.append((plus - minus) / (2 * e[i]))
    return np.stack(columns, axis=1), scale


def mismatch(model, rpm, torque, X, steps=None):
    F = flow(model, rpm, torque, X, steps=steps)
    FD, scale = fd_monodromy(model, rpm, torque, X, steps=steps)
    S = np.diag(scale)
    scaled = np.linalg.solve(S, F.monodromy) @ S
    return float(
        np.max(np.abs(np.linalg.solve(S, FD - F.monodromy) @ S)) / np.max(np.abs(scaled))
    ), F.split_steps


@pytest.fixture(scope="module")
def spur_impacting():
    m = modelgen.load_model(model="spur", overrides={"F_a": 0.3})
    r = modelgen.run(m, 0.5, 0.1, transient_periods=300, record_periods=2, initial_state=[1.1, 0.0])
    assert r.backside_periods == 2  # double-sided impacts: four crossings of |delta| = B a period
    return m, r.final_state


def test_in_mesh_the_multipliers_are_the_damped_oscillators():
    m = modelgen.load_model(model="spur")
    X = modelgen.run(m, 1.3, 0.1, initial_state=[1.1, 0.0]).final_state
    F = flow(m, 1.3, 0.1, X)
    assert F.split_steps == 0
    T = 2 * np.pi / 1.3
    np.testing.assert_allclose(np.abs(np.linalg.eigvals(F.monodromy)), np.exp(-0.05 * T), rtol=1e-6)
    assert mismatch(m, 1.3, 0.1, X)[0] < 1e-7


def test_monodromy_matches_finite_differences_across_impacts(spur_impacting):
    m, X = spur_impacting
    error, splits = mismatch(m, 0.5, 0.1, X)
    assert splits == 4 and error < 1e-5


def test_no_saltation_is_needed_the_difference_vanishes_with_the_step(spur_impacting):
    m, X = spur_impacting
    coarse, fine = mismatch(m, 0.5, 0.1, X, steps=160)[0], mismatch(m, 0.5, 0.1, X, steps=640)[0]
    assert fine < coarse / 8 and fine < 1e-7


def test_face_gear_monodromy_with_impacts_matches_finite_differences():
    """A piece ends a little past its crossing (by the step's dense output's error), so the computed
    map has a term the monodromy leaves out, of the size of that overshoot: 1.1e-7 at 1600 steps
    (7.1e-8 when the crossings were located to 1e-13 of the step by trial steps); it falls with the
    step as the rest (3.7e-9 at 3200 steps)."""
    m = modelgen.load_model(case=1)
    X = modelgen.run(m, 3000.0, 10.0, transient_periods=300, record_periods=2).final_state
    coarse, splits = mismatch(m, 3000.0, 10.0, X, steps=400)
    fine = mismatch(m, 3000.0, 10.0, X, steps=1600)[0]
    assert splits > 0 and fine < 2e-7 and fine < coarse / 8


def test_flow_refuses_bad_arguments():
    m = modelgen.load_model(model="spur")
    with pytest.raises(ParameterError, match="the state must be 2 finite numbers ordered delta, delta_dot"):
        flow(m, 1.0, 0.1, [1.0])
    with pytest.raises(ParameterError, match="periods = 0 is refused"):
        flow(m, 1.0, 0.1, [1.0, 0.0], periods=0)
    with pytest.raises(ParameterError, match="speed Omega = 0.0 is refused"):
        flow(m, 0.0, 0.1, [1.0, 0.0])


@pytest.mark.parametrize(
    ("side", "overrides", "load", "X0"),
    [
        ("above", {}, 0.1, [1.1, 0.0]),  # in mesh: delta > b
        ("gap", {"b": 50.0, "F_a": 0.02}, 0.0, [0.0, 0.0]),  # free flight inside the backlash
        ("below", {}, -0.5, [-1.5, 0.0]),  # back-side contact: delta < -b
    ],
)
def test_each_sides_generated_rhs_is_the_models_on_that_side(side, overrides, load, X0):
    # the flow integrates the right-hand side forced to each side's weights (rhs_forced), the sweep
    # kernel the piecewise rhs: where the orbit stays on one side the two runs agree to rounding
    m = modelgen.load_model(model="spur", overrides=overrides)
    X = modelgen.run(m, 1.3, load, transient_periods=200, record_periods=1, initial_state=X0).final_state
    F = flow(m, 1.3, load, X, periods=3)
    assert F.split_steps == 0
    r = modelgen.run(m, 1.3, load, transient_periods=0, record_periods=3, initial_state=X, steps=F.steps)
    np.testing.assert_allclose(F.state, r.final_state, rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize(
    ("name", "kwargs", "rpm", "load", "X0", "rtol"),
    [
        ("spur", {"overrides": {"F_a": 0.3}}, 0.5, 0.1, [1.1, 0.0], 1e-7),  # double-sided impacts
        ("facegear", {"case": 2}, 6000.0, 600.0, None, 1e-7),  # in mesh, time-varying arm
        ("facegear", {"case": 1}, 3000.0, 10.0, None, 1e-5),  # impacts
    ],
)
def test_monodromy_equals_cvodes_sensitivities(name, kwargs, rpm, load, X0, rtol):
    # an independent evaluation: CasADi's CVODES on the generated CasADi Functions, the monodromy from
    # its forward sensitivities (no variational equation of ours, no step splitting)
    m = modelgen.load_model(model=name, **kwargs)
    X = modelgen.run(m, rpm, load, transient_periods=300, record_periods=2, initial_state=X0).final_state
    ours = flow(m, rpm, load, X, steps=4 * modelgen.simulate.steps_per_period(m, rpm))
    reference = flow(m, rpm, load, X, method="cvodes")
    S = np.diag(state_scale(X))
    scaled = lambda M: np.linalg.solve(S, M) @ S  # noqa: E731
    assert np.max(np.abs(scaled(ours.monodromy - reference.monodromy))) < rtol * np.max(
        np.abs(scaled(reference.monodromy))
    )
    assert np.max(np.abs(ours.state - reference.state) / state_scale(X)) < 100 * rtol


def test_shooting_without_a_compiler_goes_through_cvodes():
    from modelgen.orbits.shooting import shoot

    c, cas = (
        modelgen.load_model(model="spur", backend="c"),
        modelgen.load_model(model="spur", backend="casadi"),
    )
    a = shoot(c, 1.3, 0.1, [1.1, 0.0], steps=640)
    b = shoot(cas, 1.3, 0.1, [1.1, 0.0])
    np.testing.assert_allclose(b.state, a.state, rtol=1e-8)
    np.testing.assert_allclose(np.abs(b.multipliers), np.abs(a.multipliers), rtol=1e-8)


def test_the_point_forms_of_the_orbit_family_equal_the_keyword_forms():
    from modelgen.orbits.continuation import continue_orbit, continue_orbit_at
    from modelgen.orbits.flow import flow_at
    from modelgen.orbits.shooting import shoot, shoot_at

    m = modelgen.load_model(model="spur")
    point, plan = m.at(1.3, 0.1), modelgen.RunPlan(steps=200)
    a, b = flow(m, 1.3, 0.1, [1.1, 0.0], periods=2, steps=200), flow_at(point, [1.1, 0.0], plan, periods=2)
    assert np.array_equal(a.state, b.state) and np.array_equal(a.monodromy, b.monodromy)
    orbit = shoot(m, 1.3, 0.1, [1.1, 0.0])
    at = shoot_at(point, [1.1, 0.0], modelgen.RunPlan())
    assert np.array_equal(orbit.state, at.state) and orbit.iterations == at.iterations
    one = continue_orbit(m, orbit, (1.2, 1.4))
    other = continue_orbit_at(m, orbit, (1.2, 1.4), modelgen.RunPlan())
    assert np.array_equal(one.speed, other.speed) and np.array_equal(one.states, other.states)
    with pytest.raises(ParameterError, match="steps = 1 is refused: a mesh period needs at least 2 steps"):
        flow(m, 1.3, 0.1, [1.1, 0.0], steps=1)
    with pytest.raises(ParameterError, match="monodromy = 'no' is refused: it must be True or False"):
        flow(m, 1.3, 0.1, [1.1, 0.0], monodromy="no")


@pytest.mark.parametrize(
    "kwargs, speed, load, transient, periods",
    [(dict(case="unmodified"), 6600.0, 600.0, 100, 2), (dict(model="planetary3"), 10000.0, 50.0, 30, 1)],
)
def test_the_state_alone_is_the_flows_state_bit_for_bit(kwargs, speed, load, transient, periods):
    # without the variational equation the state takes the same steps and the same split steps
    model = modelgen.load_model(**kwargs)
    start = modelgen.run(
        model, speed, load, transient_periods=transient, record_periods=1, locate_impacts=True
    )
    whole = flow(model, speed, load, start.final_state, periods=periods)
    alone = flow(model, speed, load, start.final_state, periods=periods, monodromy=False)
    assert whole.split_steps > 0 and alone.split_steps == whole.split_steps
    assert np.array_equal(alone.state, whole.state) and alone.monodromy is None


def test_the_state_alone_through_cvodes_is_its_flows_state(spur_impacting):
    model, X = spur_impacting
    whole = flow(model, 0.5, 0.1, X, method="cvodes")
    alone = flow(model, 0.5, 0.1, X, method="cvodes", monodromy=False)
    assert alone.monodromy is None and np.array_equal(alone.state, whole.state)
