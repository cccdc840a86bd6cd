"""Runs with located impacts (`run(..., locate_impacts=True)`, the generated `NAME_run_rk4_located`):
the plain kernel's numbers where nothing crosses +-B, RK4's order restored where the teeth impact
(step halving, and against CVODES), and the option carried through sweeps into the store."""

import numpy as np
import pytest

import modelgen
from modelgen.errors import ModelgenError, ParameterError
from modelgen.simulate import run, steps_per_period
from modelgen.sweeps import sweep, sweep_fingerprint as _fingerprint


def change(P: np.ndarray, Q: np.ndarray) -> float:
    """Relative change of a Poincaré point: positions and velocities each by their largest entry
    (as benchmarks/convergence.py)."""
    half = len(P) // 2
    return max(
        np.max(np.abs(P[:half] - Q[:half])) / np.max(np.abs(Q[:half])),
        np.max(np.abs(P[half:] - Q[half:])) / np.max(np.abs(Q[half:])),
    )


@pytest.fixture(scope="module")
def spur():
    return modelgen.load_model(model="spur", backend="c")


@pytest.fixture(scope="module")
def unmodified():
    return modelgen.load_model(case="unmodified", backend="c")


@pytest.fixture(scope="module")
def models(spur, unmodified):
    return {"spur": spur, "unmodified": unmodified, "case1": modelgen.load_model(case=1, backend="c")}


@pytest.mark.parametrize(
    "which, rpm, torque", [("case1", 6000.0, 600.0), ("unmodified", 6000.0, 600.0), ("spur", 1.3, 0.1)]
)
def test_where_nothing_crosses_the_located_run_is_the_plain_one(which, rpm, torque, models):
    model = models[which]
    # start in mesh: from zeros the transient itself would cross the backlash
    X0 = run(model, rpm, torque, transient_periods=200, record_periods=1).final_state
    plain = run(model, rpm, torque, transient_periods=10, record_periods=5, initial_state=X0, series_stride=7)
    located = run(
        model,
        rpm,
        torque,
        transient_periods=10,
        record_periods=5,
        initial_state=X0,
        series_stride=7,
        locate_impacts=True,
    )
    assert located.locate_impacts and not plain.locate_impacts
    assert located.split_steps == 0 and located.separation_periods == located.backside_periods == 0
    scale = np.max(np.abs(plain.poincare), axis=0)
    assert np.max(np.abs(located.poincare - plain.poincare) / scale) < 1e-12
    np.testing.assert_allclose(located.samples, plain.samples, rtol=1e-12, atol=0)
    np.testing.assert_allclose(located.delta + located.force, plain.delta + plain.force, rtol=1e-12)


IMPACTING = [  # period-1 responses with tooth separation: (model, speed, load, transient periods)
    ("spur", 0.88, 0.1, 400),  # the softening window's upper branch
    ("unmodified", 3000.0, 600.0, 300),  # single- and back-side impacts (README's step-count table)
    ("unmodified", 10000.0, 600.0, 300),
]


@pytest.mark.parametrize("which, rpm, torque, transient", IMPACTING)
def test_through_impacts_halving_the_step_converges_only_when_the_crossings_are_located(
    which, rpm, torque, transient, models
):
    model = models[which]
    n = steps_per_period(model, rpm)
    mesh = model.state_names.index(model.generated.mesh_coordinate)
    changes = {}
    for located in (False, True):
        a, b = (
            run(
                model,
                rpm,
                torque,
                transient_periods=transient,
                record_periods=4,
                steps=k * n,
                locate_impacts=located,
            )
            for k in (1, 2)
        )
        assert a.separation_periods == 4  # impacts in every recorded period
        # period-1 (to 1e-5: at 10000 rpm the face gear still drifts by 3e-6 after 300 periods)
        assert np.ptp(b.poincare[:, mesh]) < 1e-5 * np.max(np.abs(b.poincare[:, mesh]))
        changes[located] = change(a.poincare[-1], b.poincare[-1])
        if located:
            assert a.split_steps >= 2 * 4  # out of contact and back, each period
    assert (
        changes[True] < 1e-6 < changes[False]
    )  # the 1e-6 criterion of the impact-free points, met only located
    assert changes[True] < changes[False] / 10


def test_the_located_run_agrees_with_cvodes_through_impacts(spur, unmodified):
    for Omega in (0.85, 0.88):
        cv, plain, located = (
            run(spur, Omega, 0.1, transient_periods=300, record_periods=4, method=m, locate_impacts=loc)
            for m, loc in (("cvodes", False), ("rk4", False), ("rk4", True))
        )
        assert cv.separation_periods == located.separation_periods == 4
        assert (
            change(located.poincare[-1], cv.poincare[-1]) < 1e-6 < change(plain.poincare[-1], cv.poincare[-1])
        )
        assert abs(located.delta[0] - cv.delta[0]) < abs(plain.delta[0] - cv.delta[0]) / 10
    # the face gear from a converged state (short, for speed): the same ordering
    X0 = run(
        unmodified, 10000.0, 600.0, transient_periods=300, record_periods=1, locate_impacts=True
    ).final_state
    cv, plain, located = (
        run(
            unmodified,
            10000.0,
            600.0,
            transient_periods=20,
            record_periods=2,
            initial_state=X0,
            method=m,
            locate_impacts=loc,
        )
        for m, loc in (("cvodes", False), ("rk4", False), ("rk4", True))
    )
    assert change(located.poincare[-1], cv.poincare[-1]) < 1e-6 < change(plain.poincare[-1], cv.poincare[-1])


def test_sweeps_pass_the_option_to_the_workers_and_into_the_store(spur, tmp_path):
    speeds = [0.85, 0.88]
    located = sweep(
        spur, speeds, 0.1, transient_periods=200, record_periods=3, workers=2, locate_impacts=True
    )
    plain = sweep(spur, speeds, 0.1, transient_periods=200, record_periods=3, workers=2)
    for k, Omega in enumerate(speeds):  # each worker ran the kernel it was asked for
        r = run(spur, Omega, 0.1, transient_periods=200, record_periods=3, locate_impacts=True)
        np.testing.assert_array_equal(located["poincare"].values[k], r.poincare)
        assert not np.array_equal(plain["poincare"].values[k], r.poincare)
    assert located.attrs["locate_impacts"] == 1 and plain.attrs["locate_impacts"] == 0
    assert located.attrs["fingerprint"] != plain.attrs["fingerprint"]
    # a store of one kind refuses the other
    store = tmp_path / "plain.nc"
    sweep(spur, speeds, 0.1, transient_periods=20, record_periods=2, workers=1, store=store)
    with pytest.raises(ModelgenError, match="holds a different sweep"):
        sweep(
            spur,
            speeds,
            0.1,
            transient_periods=20,
            record_periods=2,
            workers=1,
            store=store,
            locate_impacts=True,
        )
    settings = {"torque": 0.1, "transient_periods": 20, "record_periods": 2, "locate_impacts": False}
    assert _fingerprint(spur, np.array(speeds), np.zeros(2), settings) != _fingerprint(
        spur, np.array(speeds), np.zeros(2), dict(settings, locate_impacts=True)
    )


def test_bad_located_arguments_are_refused(spur):
    with pytest.raises(ParameterError, match="locate_impacts applies to method 'rk4'"):
        run(spur, 0.88, 0.1, method="cvodes", locate_impacts=True)
    with pytest.raises(ParameterError, match="locate_impacts = 'yes' is refused"):
        run(spur, 0.88, 0.1, locate_impacts="yes")
    with pytest.raises(ParameterError, match="locate_impacts applies to method 'rk4'"):
        sweep(spur, [0.88], 0.1, method="cvodes", locate_impacts=True)
