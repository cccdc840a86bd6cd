"""Hostile and careless arguments of the newer entry points (issue 20, "arguments the newer entry
points do not check"): each is refused in one line naming the argument, its value and the rule,
before any work (no grid, no worker, no run, no screening), never a traceback or a silent answer."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import modelgen
from modelgen.models.facegear import calibration
from modelgen.analysis import basins as basins_module
from modelgen.analysis import classify_motion, coexisting_attractors, lyapunov_exponent
from modelgen.analysis import regimes as regimes_module
from modelgen.analysis.basins import basins
from modelgen.analysis.lyapunov import lyapunov, lyapunov_speeds
from modelgen.analysis.motion import periodic_motion
from modelgen.analysis.regimes import regime_chart
from modelgen.cli import main
from modelgen.errors import ModelgenError, ParameterError
from modelgen.lanes import chain_lanes, run_lanes, variant_vectors
from modelgen.simulate import run
from modelgen.sweeps import sweep, sweep_states
from tests.refusals import captured

GRID = {"delta": (-1.0, 1.0, 2)}
ZEROS = np.zeros((2, 2))


@pytest.fixture(scope="module")
def spur():
    return modelgen.load_model(model="spur")


@pytest.fixture
def no_work(monkeypatch):
    """Any worker pool, lane run or sweep of states started is a failure: refusals come first."""

    def started(*args, **kwargs):
        raise AssertionError("work started before the arguments were checked")

    for module in (basins_module, regimes_module):
        monkeypatch.setattr(module, "Executor", started)
    monkeypatch.setattr("modelgen.analysis.attractors.sweep_states", started)
    monkeypatch.setattr(calibration, "screen", started)


def _refused(call, *words: str, error=ParameterError) -> str:
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a ComplexWarning (or any) is no refusal
        with pytest.raises(error) as caught:
            call()
    message = str(caught.value)
    assert "\n" not in message, message
    for word in words:
        assert word in message, (word, message)
    return message


def _cli_refused(capsys, *argv: str, words=()) -> str:
    return captured(capsys, main(list(argv)), *words)


def test_a_tolerance_at_which_no_points_or_all_match_is_refused(spur, no_work):
    for tol in (float("nan"), 0.0, -1e-3, 1e-300, 1.0, float("inf"), "1e-3", None, True):
        _refused(lambda: basins(spur, 0.85, 0.1, grid=GRID, tol=tol), "tol = ", "relative tolerance")
        _refused(lambda: coexisting_attractors(spur, 0.85, 0.1, ZEROS, tol=tol), "tol = ")
        _refused(lambda: classify_motion([1.0, 2.0] * 8, tol=tol), "tol = ")
        _refused(lambda: periodic_motion([1.0, 2.0] * 8, tol=tol), "tol = ")
    _refused(lambda: classify_motion([1.0, 2.0] * 8, max_period=0), "max_period = 0")
    _refused(lambda: classify_motion([1.0, 2.0] * 8, chaos_rate=float("nan")), "chaos_rate = nan")
    assert classify_motion([1.0, 2.0] * 8, tol=1e-3).period == 2  # a sound tolerance still works


def test_lyapunov_refuses_period_counts_and_separations_it_cannot_use(spur):
    cases = [
        ({"periods": 0}, "periods = 0"),
        ({"periods": -5}, "periods = -5"),
        ({"periods": 2.5}, "periods = 2.5"),
        ({"separation": 0.0}, "separation = 0.0"),
        ({"separation": -1e-8}, "separation = -1e-08"),
        ({"separation": float("nan")}, "separation = nan"),
        ({"separation": 1e-300}, "round-off"),
        ({"separation": 2.0}, "no small perturbation"),
        ({"separation": "1e-8"}, "separation = '1e-8'"),
        ({"seed": -1}, "seed = -1"),
    ]
    for kwargs, words in cases:
        _refused(lambda: lyapunov(spur, 0.5, 0.1, transient_periods=2, **kwargs), words)
        _refused(lambda: lyapunov_speeds(spur, [0.5, 1.3], 0.1, transient_periods=2, **kwargs), words)

    def rhs(t, x):
        return -x

    def jacobian(t, x):
        return -np.eye(1)

    for kwargs, words in [
        ({"steps": 0}, "steps = 0"),
        ({"dt": 0.0}, "dt = 0.0"),
        ({"transient_steps": -1}, "transient_steps = -1"),
    ]:
        options = {"dt": 0.1, "steps": 10, **kwargs}
        _refused(lambda: lyapunov_exponent(rhs, jacobian, [1.0], **options), words)
    _refused(lambda: lyapunov_exponent(rhs, jacobian, [1j], dt=0.1, steps=10), "x0 = ")


def test_initial_states_with_too_few_or_too_many_rows_are_refused(spur, no_work):
    for rows in (1, 3):
        states = np.zeros((rows, 2))
        _refused(
            lambda: lyapunov_speeds(spur, [0.5, 1.3], 0.1, transient_periods=2, initial_states=states),
            f"initial_states has {rows} row",
            "for 2 speeds",
        )
        _refused(
            lambda: run_lanes(spur, [0.5, 1.3], 0.1, initial_states=states, record_periods=2),
            f"initial_states has {rows} row",
        )
    for states in (np.zeros((2, 3)), np.zeros(2), np.zeros((0, 2)), [[0.0, 0.0], [0.0]]):
        _refused(lambda: basins(spur, 0.85, 0.1, initial_states=states), "initial_states")
        _refused(lambda: sweep_states(spur, 0.85, 0.1, states), "initial_states")
        _refused(lambda: chain_lanes(spur, [0.9], 0.1, states), "initial_states")
    _refused(lambda: basins(spur, 0.85, 0.1, initial_states=ZEROS, base=[0.0, 0.0]), "base is refused")


def test_worker_counts_are_refused_by_one_check_everywhere(spur, no_work):
    for workers in (0, -1, 2.5, "2", True, float("nan")):
        said = {
            _refused(lambda: basins(spur, 0.85, 0.1, grid=GRID, workers=workers), "workers = "),
            _refused(lambda: regime_chart(spur, [0.9], [0.1], workers=workers), "workers = "),
            _refused(lambda: sweep(spur, [0.9], 0.1, workers=workers), "workers = "),
            _refused(lambda: sweep_states(spur, 0.9, 0.1, ZEROS, workers=workers), "workers = "),
            _refused(lambda: coexisting_attractors(spur, 0.9, 0.1, ZEROS, workers=workers), "workers = "),
        }
        assert len(said) == 1, said  # one check, one message
    with pytest.raises(AssertionError, match="work started"):  # numpy's integers pass the check
        basins(spur, 0.85, 0.1, grid=GRID, workers=np.int64(2))


def test_divergence_bounds_are_refused_everywhere(spur, no_work):
    for bound in (0.0, -1.0, float("nan"), float("inf"), "1e3", None, True):
        for call in (
            lambda: run(spur, 0.9, 0.1, bound=bound),
            lambda: run_lanes(spur, [0.9, 1.0], 0.1, bound=bound),
            lambda: chain_lanes(spur, [0.9], 0.1, ZEROS, bound=bound),
            lambda: basins(spur, 0.85, 0.1, grid=GRID, bound=bound),
            lambda: regime_chart(spur, [0.9], [0.1], bound=bound),
            lambda: sweep_states(spur, 0.9, 0.1, ZEROS, bound=bound),
            lambda: sweep(spur, [0.9], 0.1, bound=bound),
        ):
            _refused(call, "bound = ", "finite number > 0")


def test_parameter_vectors_obey_the_parameter_rules_and_carry_the_runs_load(spur):
    good = variant_vectors(spur, [spur, spur], 0.1)  # zeta, b, F_m, F_a
    for column, value, words in [
        (0, -1.0, "parameter 'zeta' = -1.0 is refused"),
        (1, 1e9, "parameter 'b' = 1000000000.0 is refused"),
        (0, np.nan, "parameter_vectors holds nan"),
        (2, 0.2, "its load F_m = 0.2 differs from the run's load 0.1"),
    ]:
        bad = good.copy()
        bad[1, column] = value
        _refused(lambda: run_lanes(spur, [0.9, 1.0], 0.1, parameter_vectors=bad, record_periods=2), words)
    for bad in (good[:1], np.vstack([good, good]), good[:, :3], [["0.05", 1.0, 0.1, 0.02]] * 2, "x"):
        _refused(lambda: run_lanes(spur, [0.9, 1.0], 0.1, parameter_vectors=bad), "parameter_vectors")
    # the load entry agrees with the run's load, so the RunResult names the load it ran at
    runs = run_lanes(
        spur,
        [0.9, 1.0],
        [0.1, 0.2],
        parameter_vectors=np.array([good[0], spur.parameter_vector(0.2)]),
        transient_periods=2,
        record_periods=2,
    )
    assert [r.load for r in runs] == [0.1, 0.2]


def test_record_periods_below_two_are_refused_before_any_run(spur, no_work, capsys, tmp_path):
    for record in (1, 0, -3, 1.5, "2"):
        _refused(lambda: basins(spur, 0.85, 0.1, grid=GRID, record_periods=record), "record_periods = ")
        _refused(lambda: regime_chart(spur, [0.9], [0.1], record_periods=record), "record_periods = ")
        _refused(
            lambda: coexisting_attractors(spur, 0.9, 0.1, ZEROS, record_periods=record), "record_periods = "
        )
    out = str(tmp_path / "regimes")
    _cli_refused(
        capsys, "regimes", "--model", "spur", "--speed", "0.8,0.9", "--load", "0.1", "--record", "1",
        "--out", out, words=("record_periods = 1", "two Poincaré points"),
    )  # fmt: skip
    _cli_refused(
        capsys, "basins", "--model", "spur", "--speed", "0.85", "--load", "0.1", "--grid", "delta:-1:1:3",
        "--workers", "0", "--out", str(tmp_path / "basins"), words=("workers = 0",),
    )  # fmt: skip


def test_calibrate_checks_every_argument_before_screening(no_work, capsys, tmp_path):
    cases = [
        ({"transient": -5}, "transient = -5"),
        ({"record": 1}, "record = 1"),
        ({"speeds": 1}, "speeds = 1"),
        ({"workers": 0}, "workers = 0"),
        ({"top": 0}, "top = 0"),
        ({"confirm": -1}, "confirm = -1"),
        ({"confirm_speeds": 1}, "confirm_speeds = 1"),
        ({"confirm_transient": -1}, "confirm_transient = -1"),
        ({"lanes": "yes"}, "lanes = 'yes'"),
        ({"transient_periods": 10}, "does not know transient_periods"),
        ({"log": "print"}, "log = 'print'"),
        ({"space": {"case": (2,)}}, "space = "),
        (
            {"space": dict(calibration.SCREEN_SPACE, contact_ratio=(1.4, 5.0))},
            "space['contact_ratio'] value 5.0",
        ),
        ({"space": dict(calibration.SCREEN_SPACE, alpha_scale="1")}, "space['alpha_scale'] = '1'"),
        ({"space": dict(calibration.SCREEN_SPACE, case=(2, 7))}, "space['case'] value 7"),
        ({"backlash": (50e-6, -1e-6)}, "backlash value -1e-06"),
        ({"backlash": ()}, "backlash = ()"),
    ]
    for kwargs, words in cases:
        _refused(lambda: calibration.calibrate(**kwargs), words)
    _refused(lambda: calibration.score_many([calibration.REFERENCE], record=1), "record = 1")
    _cli_refused(
        capsys, "calibrate", "--transient", "-5", "--out", str(tmp_path / "c.json"), words=("transient = -5",)
    )


def test_type_misuse_is_refused_in_one_line_not_a_traceback(spur, no_work):
    cases = [
        (lambda: run(spur, 0.9, 0.1, initial_state=[1j, 0.0]), "initial_state must be 2 finite numbers"),
        (lambda: run(spur, 0.9, 0.1, initial_state="ab"), "initial_state must be 2 finite numbers"),
        (lambda: run(spur, 0.9, 0.1, initial_state=[None, 0.0]), "initial_state must be 2 finite numbers"),
        (lambda: run_lanes(spur, None, 0.1), "speeds = None"),
        (lambda: run_lanes(spur, [[0.9, 1.0]], 0.1), "speeds has shape (1, 2)"),
        (lambda: run_lanes(spur, [0.9], "0.1"), "loads = '0.1'"),
        (lambda: run_lanes(spur, [0.9], [0.1j]), "loads = "),
        (lambda: run_lanes(spur, [0.9, 1.0], 0.1, initial_states=[[1j, 0], [0, 0]]), "initial_states = "),
        (lambda: chain_lanes(spur, [0.9], 0.1, ZEROS, reduce="kind"), "reduce = 'kind'"),
        (lambda: basins(spur, 0.85, 0.1, grid=[("delta", -1, 1, 3)]), "grid = "),
        (lambda: basins(spur, 0.85, 0.1, grid={"delta": ("-1", "1", 3)}), "grid axis 'delta'"),
        (lambda: basins(spur, 0.85, 0.1, grid={"delta": (-1.0, 1.0, 3, 4)}), "give (low, high, count)"),
        (lambda: basins(spur, 0.85, 0.1, grid=GRID, base=[1j, 0.0]), "base must be 2 finite numbers"),
        (lambda: basins(spur, 0.85, 0.1, initial_states=[["0", "0"]]), "initial_states = "),
        (lambda: regime_chart(spur, [0.9], "abc"), "loads = 'abc'"),
        (lambda: regime_chart(spur, [0.9], [[0.1, 0.2]]), "loads has shape (1, 2)"),
        (lambda: regime_chart(spur, [0.9], [0.1, 0.1]), "loads are refused: they must be distinct"),
        (lambda: regime_chart(spur, [0.9], [0.1], initial_state=[1j, 0]), "initial_state must be"),
        (lambda: sweep_states(spur, 0.9, 0.1, "ab"), "initial_states = 'ab'"),
        (lambda: sweep_states(spur, 0.9, 0.1, None), "initial_states = None"),
        (lambda: lyapunov(spur, 0.5, 0.1, seed="0"), "seed = '0'"),
        (lambda: lyapunov(spur, 0.5, 0.1, transient_periods=2, initial_state=[1j, 0]), "initial_state must"),
        (lambda: lyapunov_speeds(spur, None, 0.1), "speeds = None"),
    ]
    for call, words in cases:
        _refused(call, words)
    for samples in ([1j, 2.0] * 8, ["1", "2"] * 8, [None, 1.0] * 8, [True, False] * 8):
        _refused(lambda: classify_motion(samples), "classify_motion needs", error=ModelgenError)


def test_a_string_where_speeds_are_expected_is_refused_not_iterated(spur, no_work):
    for call in (
        lambda: chain_lanes(spur, "0.9", 0.1, ZEROS),
        lambda: run_lanes(spur, "0.9", 0.1),
        lambda: lyapunov_speeds(spur, "0.9", 0.1),
        lambda: regime_chart(spur, "0.9", [0.1]),
        lambda: sweep(spur, "0.9", 0.1),
    ):
        message = _refused(call, "'0.9' is refused", "not a string", "sequence of numbers")
        assert "0.0" not in message, message
    _refused(lambda: chain_lanes(spur, [0.9, -1.0], 0.1, ZEROS), "-1.0 is refused", "every speed must be")
    _refused(lambda: chain_lanes(spur, [], 0.1, ZEROS), "non-empty sequence of speeds")
