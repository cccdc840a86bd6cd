"""Single runs: the generated C RK4 against a numpy RK4 of the same expressions and against CVODES,
step-halving convergence, the per-speed figures, and divergence."""

import math

import numpy as np
import pytest
import sympy as sp

import modelgen
from modelgen.errors import ParameterError
from modelgen.simulate import run, stage_table, steps_per_period
from tests.conftest import long_checks


@pytest.fixture(scope="module")
def unmodified():
    return modelgen.load_model(case="unmodified", backend="c")


def numpy_rk4(derived, model, rpm, torque, periods, steps, X0):
    """RK4 written in numpy over a lambdify of the derived right-hand side, same stage table."""
    syms = [
        *derived.state.state,
        *(q.symbol for q in derived.inputs),
        *(q.symbol for q in derived.parameters),
    ]
    f = sp.lambdify(syms, list(derived.state.rhs), modules="numpy")
    p = model.parameter_vector(torque)
    g = lambda X, u: np.array(f(*X, *u, *p), dtype=float)  # noqa: E731
    table = stage_table(model, steps)
    h = 1.0 / (model.mesh_frequency(rpm) * steps)
    X = np.array(X0, dtype=float)
    ends = []
    for _ in range(periods):
        for j in range(steps):
            u0, u1, u2 = table[2 * j], table[2 * j + 1], table[(2 * j + 2) % (2 * steps)]
            k1 = g(X, u0)
            k2 = g(X + 0.5 * h * k1, u1)
            k3 = g(X + 0.5 * h * k2, u1)
            k4 = g(X + h * k3, u2)
            X = X + (h / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4)
        ends.append(X.copy())
    return np.array(ends)


def test_c_rk4_equals_numpy_rk4_of_the_same_expressions(derived, unmodified):
    X0 = np.r_[np.zeros(4), 4e-5, np.zeros(5)]
    for rpm, torque in ((3000.0, 600.0), (5651.0, 10.0)):
        steps = 40
        ref = numpy_rk4(derived, unmodified, rpm, torque, 3, steps, X0)
        r = run(unmodified, rpm, torque, transient_periods=0, record_periods=3, steps=steps, initial_state=X0)
        scale = np.max(np.abs(ref), axis=0)
        assert np.max(np.abs(r.poincare - ref) / scale) < 1e-12


def _change(P, Q):
    return max(
        np.max(np.abs(P[:5] - Q[:5])) / np.max(np.abs(Q[:5])),
        np.max(np.abs(P[5:] - Q[5:])) / np.max(np.abs(Q[5:])),
    )


@pytest.mark.parametrize("case", [1, "unmodified"])
@pytest.mark.parametrize("rpm", [100.0, 2900.0, 9900.0])
def test_halving_the_default_step_changes_period_1_points_by_less_than_1e_6(case, rpm):
    model = modelgen.load_model(case=case, backend="c")
    n = steps_per_period(model, rpm)
    transient = 300  # the points must be the period-1 steady state
    a = run(model, rpm, 600.0, transient_periods=transient, record_periods=4, steps=n)
    b = run(model, rpm, 600.0, transient_periods=transient, record_periods=4, steps=2 * n)
    assert _change(a.poincare[-1], b.poincare[-1]) < 1e-6
    assert a.separation_periods == a.backside_periods == 0  # a smooth (impact-free) response


@pytest.mark.slow
def test_fixed_step_default_agrees_with_adaptive_cvodes():
    model = modelgen.load_model(case=1, backend="c")
    transient = 200 if long_checks() else 40
    for rpm in (6000.0, 9900.0):
        rk4 = run(model, rpm, 600.0, transient_periods=transient, record_periods=5)
        cv = run(model, rpm, 600.0, transient_periods=transient, record_periods=5, method="cvodes")
        assert cv.steps_per_period == rk4.steps_per_period  # sampled at the same phases
        assert _change(rk4.poincare[-1], cv.poincare[-1]) < 1e-6
        assert rk4.delta[0] == pytest.approx(cv.delta[0], rel=1e-6)
        assert rk4.force[2] == pytest.approx(cv.force[2], rel=1e-5)


def test_figures_match_the_sampled_series(unmodified):
    r = run(unmodified, 3000.0, 600.0, transient_periods=20, record_periods=10, series_stride=1)
    n = len(unmodified.state_names)
    d, F = r.samples[:, n], r.samples[:, n + 1]
    assert len(d) == 10 * r.steps_per_period
    assert np.array_equal(d, r.samples[:, 4])  # the mesh deflection is the state delta
    assert r.delta == pytest.approx((math.sqrt(np.mean(d * d)), np.mean(d), d.max(), d.min()), rel=1e-12)
    assert r.force == pytest.approx((math.sqrt(np.mean(F * F)), np.mean(F), F.max(), F.min()), rel=1e-12)
    B = unmodified.params["half_backlash"]
    periods = d.reshape(10, -1)
    assert r.separation_periods == int(np.sum(np.any(np.abs(periods) <= B, axis=1)))
    assert r.backside_periods == int(np.sum(np.any(periods < -B, axis=1)))
    assert r.separation_periods > 0 and r.backside_periods > 0  # resonance: double-sided impacts
    # force = k_m f(delta) + c_m delta_dot at the sample phases
    k = unmodified.input("k_m", np.arange(len(d)) * r.sample_interval, 3000.0)
    f = np.where(d > B, d - B, np.where(d < -B, d + B, 0.0))
    assert np.allclose(
        F, k * f + unmodified.params["c_m"] * r.samples[:, 9], rtol=1e-9, atol=1e-9 * np.abs(F).max()
    )
    # the Poincaré points are the states at the period ends: the next period's first sample
    assert np.allclose(
        r.poincare[:-1], r.samples[r.steps_per_period :: r.steps_per_period, :n], rtol=0, atol=0
    )


def test_an_unstable_step_is_reported_as_diverged(unmodified):
    r = run(unmodified, 100.0, 600.0, transient_periods=5, record_periods=5, steps=8)
    assert r.diverged and ("non-finite" in r.reason or "exceeded" in r.reason)
    assert "mesh period" in r.reason
    assert np.all(np.isnan(r.delta))


def test_bad_run_arguments_are_refused(unmodified):
    with pytest.raises(ParameterError, match="rpm"):
        run(unmodified, -5.0, 10.0)
    with pytest.raises(ParameterError, match="record_periods = 0 is refused"):
        run(unmodified, 1000.0, 10.0, record_periods=0)
    with pytest.raises(ParameterError, match="method 'euler' is unknown"):
        run(unmodified, 1000.0, 10.0, method="euler")
    with pytest.raises(ParameterError, match="initial_state must be 10 finite numbers"):
        run(unmodified, 1000.0, 10.0, initial_state=[0.0] * 3)


def test_step_count_follows_the_frequencies(unmodified):
    constant = modelgen.load_model(case=1, backend="c")
    f_top = constant.highest_natural_frequency
    assert steps_per_period(constant, 100.0) == math.ceil(32 * f_top / constant.mesh_frequency(100.0))
    assert steps_per_period(constant, 10000.0) == 160  # 32 per natural period at 3167 Hz mesh frequency
    assert steps_per_period(unmodified, 10000.0) == 800  # 160 per period of the 5th stiffness harmonic


def test_a_run_result_has_a_short_repr_and_named_figures():
    spur = modelgen.load_model(model="spur")
    r = run(spur, 0.9, 0.1, record_periods=8, series_stride=1)
    text = repr(r)
    assert len(text) < 300, text
    for part in (
        "speed=0.9",
        "load=0.1",
        "rk4",
        f"{r.steps_per_period} steps/period",
        "delta=(rms ",
        "force=(",
    ):
        assert part in text
    assert "separation_periods=8" in text and "diverged=False" in text
    assert "poincare (8, 2)" in text and f"samples {r.samples.shape}" in text  # shapes, not contents
    # named, and a tuple in the order it always had: rms, mean, max, min
    rms, mean, mx, mn = r.delta
    assert (r.delta.rms, r.delta.mean, r.delta.max, r.delta.min) == (rms, mean, mx, mn) == tuple(r.delta)
    assert r.delta[0] == r.delta.rms and r.delta[3] == r.delta.min and len(r.delta) == 4
    assert r.force.max == r.force[2] and r.force._fields == ("rms", "mean", "max", "min")
    assert r.delta.max >= r.delta.mean >= r.delta.min
    diverged = run(spur, 0.9, 0.1, bound=1e-3)
    assert diverged.diverged and "diverged=True" in repr(diverged) and len(repr(diverged)) < 300


def test_samples_keep_their_former_name_series_for_now():
    spur = modelgen.load_model(model="spur")
    r = modelgen.run(spur, 0.9, 0.1, transient_periods=20, record_periods=2, series_stride=4)
    assert r.samples.shape == (80, 4)
