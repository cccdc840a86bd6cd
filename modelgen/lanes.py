"""Many runs per generated-kernel call: `run_lanes` integrates a batch of trajectories (speeds,
loads, initial states) W at a time through NAME_run_rk4_lanes, the generated kernel that advances W
lanes in lockstep with vector instructions (W = 8 on AVX-512, 4 on AVX2, 1 otherwise). Each lane
equals a scalar `simulate.run` of the same speed, load, initial state and steps bit for bit.

Lanes of one call share the steps per mesh period (the tabulated inputs are periodic in the mesh
phase, so they serve every speed); a batch takes the largest of its speeds' step counts, so each
speed still meets the convergence rule.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Sequence
from dataclasses import replace
from typing import NamedTuple

import numpy as np

from modelgen.errors import ParameterError
from modelgen.limits import DEFAULT_LIMITS, Limits, check_array, check_items, count_text
from modelgen.runtime import CBackend, Model
from modelgen.runtime.plan import DIVERGENCE_BOUND, RunPlan
from modelgen.runtime.point import OperatingPoint, stage_table
from modelgen.simulate import RunResult, check_size, input_coefficients, kernel_result, run_point
from modelgen.simulate.rk4 import series_rows
from modelgen.value_rules import check_integer, check_loads, check_speeds, check_states


def lane_width(model: Model) -> int:
    """The lanes one kernel call advances together for this model on this machine (1 without a
    compiler: runs then go one by one).

    Parameters
    ----------
    model : Model
        From `load_model`; its C backend builds the vector kernel on first use.

    Returns
    -------
    int
        8 with AVX-512, 4 with AVX2, 1 otherwise or on the CasADi backend.

    Examples
    --------
    >>> import modelgen
    >>> from modelgen.lanes import lane_width
    >>> lane_width(modelgen.load_model(model="spur")) in (1, 4, 8)
    True
    >>> lane_width(modelgen.load_model(model="spur", backend="casadi"))
    1
    """
    return model.backend.lane_kernel()[0] if isinstance(model.backend, CBackend) else 1


def speed_note(model: Model) -> str:
    """The drive's speed, as the refusal of a bad speed names it (`value_rules.check_speeds`)."""
    return model.drive.speed_note()


def batch_size(count: int, width: int, workers: int | None) -> int:
    """Runs per worker task: whole lane batches, about four tasks per core (balance against overhead)."""
    cores = workers or os.cpu_count() or 1
    return width * max(1, math.ceil(count / (width * cores * 4)))


def _broadcast(values, count: int, what: str, per: str = "speed") -> np.ndarray:
    return check_loads(what, values, count, per)


def _check_vectors(model: Model, vectors, loads: np.ndarray) -> np.ndarray:
    """Refuse parameter vectors that break the model's parameter rules (signs, ranges) or whose load
    differs from the run's: each run's RunResult names its load, so the two must agree."""
    names = model.generated.parameters
    P = check_states("parameter_vectors", vectors, names, len(loads), "run", "a parameter vector")
    for k, row in enumerate(P):
        for rule, value in zip(model.generated.declared, row):
            try:
                rule.check(float(value))
            except ParameterError as error:
                raise ParameterError(f"parameter_vectors row {k}: {error}") from None
    _check_loads(model, P, loads)
    return P


def _check_loads(model: Model, P: np.ndarray, loads: np.ndarray) -> None:
    """Refuse parameter vectors, shape (n_runs, n_parameters), whose load differs from their run's."""
    names = model.generated.parameters
    at = names.index(model.drive.load)
    for k, row in enumerate(P):
        if row[at] != loads[k]:
            raise ParameterError(
                f"parameter_vectors row {k} is refused: its load {names[at]} = {float(row[at])!r} differs "
                f"from the run's load {float(loads[k])!r} (give the vector at the run's load: variant_vectors)"
            )


def run_lanes(
    model: Model,
    speeds: Sequence[float],
    loads,
    *,
    transient_periods: int = 300,
    record_periods: int = 100,
    initial_states=None,
    steps: int | None = None,
    bound: float = DIVERGENCE_BOUND,
    locate_impacts: bool = False,
    parameter_vectors=None,
    limits: Limits = DEFAULT_LIMITS,
    series_stride: int | None = None,
) -> list[RunResult]:
    """One RunResult per speed (each with its load and initial state), computed W lanes at a time.

    Parameters
    ----------
    model : Model
        From `load_model`.
    speeds : array_like, shape (n_speeds,)
        The runs' speeds (any order; repeats allowed: other loads or initial states).
    loads : float or array_like, shape (n_speeds,)
        One load for all, or one per speed.
    transient_periods, record_periods, bound, limits :
        As for `run`.
    initial_states : array_like, shape (n_speeds, n_states), optional
        Each run's initial state; zeros by default.
    steps : int, optional
        RK4 steps per mesh period for every run (default: the largest the step rule gives any of
        them, so that each still meets it).
    locate_impacts : bool
        Split every step whose mesh deflection crosses +-B, as `run(..., locate_impacts=True)`
        does (NAME_run_rk4_lanes_located: the lanes take whole steps together, and a lane whose step
        crosses takes the scalar split step).
    parameter_vectors : array_like, shape (n_speeds, n_parameters), optional
        Each run's own parameter vector, in place of the model's at its load:
        `Model.parameter_vector` of a variant of this model (other values, the same generated code
        and inputs, as `variant_vectors` checks).
    series_stride : int, optional
        Keep every n-th recorded sample of each run as its series (`RunResult.samples`), as `run`
        does; None keeps none.

    Returns
    -------
    list of RunResult
        In the order of `speeds`; a run that diverged is marked as `run` marks it, the others
        are unaffected.

    Examples
    --------
    >>> import modelgen
    >>> from modelgen.lanes import run_lanes
    >>> spur = modelgen.load_model(model="spur")
    >>> together = run_lanes(spur, [0.9, 1.3], 0.1, transient_periods=50, record_periods=4, steps=64)
    >>> alone = modelgen.run(spur, 1.3, 0.1, transient_periods=50, record_periods=4, steps=64)
    >>> bool((together[1].poincare == alone.poincare).all())  # bit for bit
    True
    """
    plan = RunPlan(transient_periods, record_periods, None, locate_impacts, bound, steps, limits)
    speeds = check_speeds("speeds", speeds, speed_note(model))
    count = len(speeds)
    check_items(count, f"{count_text(count)} runs", limits)  # each is checked in Python below
    loads = _broadcast(loads, count, "loads")
    points = [model.at(s, q) for s, q in zip(speeds, loads)]
    return run_points(
        points, plan, initial_states, parameter_vectors=parameter_vectors, series_stride=series_stride
    )


def _one_model(points, what: str) -> Model:
    """The model of every point of `points` (one model: the lanes of a call share its code)."""
    model = points[0].model if len(points) and isinstance(points[0], OperatingPoint) else None
    for k, point in enumerate(points):
        if not isinstance(point, OperatingPoint) or point.model is not model:
            raise ParameterError(
                f"{what}[{k}] = {point!r:.80} is refused: every point must be an OperatingPoint of one model "
                "(Model.at)"
            )
    if model is None:
        raise ParameterError(f"{what} is refused: give at least one operating point (Model.at)")
    return model


def run_points(
    points: Sequence[OperatingPoint],
    plan: RunPlan,
    initial_states=None,
    *,
    parameter_vectors=None,
    series_stride: int | None = None,
) -> list[RunResult]:
    """One RunResult per operating point, W lanes a kernel call: what `run_lanes` does, from
    checked records.

    Parameters
    ----------
    points : sequence of OperatingPoint
        The runs' points, all of one model (`Model.at`); speeds and loads may differ.
    plan : RunPlan
        As for every run; the call takes one step count, `plan.steps` or the largest the step rule
        gives any point. Without the compiled C (or with method 'cvodes') the points run one by one.
    initial_states : array_like, shape (n_points, n_states), optional
        Each run's initial state; zeros by default.
    parameter_vectors : array_like, shape (n_points, n_parameters), optional
        Each run's own parameter vector (a variant's, `variant_vectors`), at its point's load.
    series_stride : int, optional
        Keep every n-th recorded sample of each run as its series; None keeps none.

    Returns
    -------
    list of RunResult
        In the order of `points`.

    Examples
    --------
    >>> import modelgen
    >>> from modelgen.lanes import run_points
    >>> spur = modelgen.load_model(model="spur")
    >>> plan = modelgen.RunPlan(transient_periods=50, record_periods=4, steps=64)
    >>> [r.separation_periods for r in run_points([spur.at(0.9, 0.1), spur.at(1.3, 0.1)], plan)]
    [4, 0]
    """
    model = _one_model(points, "points")
    count = len(points)
    check_items(count, f"{count_text(count)} runs", plan.limits)
    n = len(model.state_names)
    X0 = (
        np.zeros((count, n))
        if initial_states is None
        else check_states("initial_states", initial_states, model.state_names, count)
    )
    loads = np.array([p.load for p in points])
    if parameter_vectors is None:
        P = np.stack([p.parameters for p in points])
    else:
        P = _check_vectors(model, parameter_vectors, loads)
    steps = plan.steps if plan.steps is not None else max(plan.steps_at(p) for p in points)
    if series_stride is not None:
        check_integer("series_stride", series_stride, 1)
    return _run_points(
        points, plan.resolved(model), steps, X0, P, parameter_vectors is not None, series_stride
    )


def _run_points(
    points, plan: RunPlan, steps: int, X0, P, variants: bool, stride: int | None = None
) -> list[RunResult]:
    """`run_points` after its checks: `plan` resolved, one step count, states and vectors (n_points, .)."""
    model = points[0].model
    count, n = X0.shape
    check_size(model, steps, plan.transient_periods, plan.record_periods, stride or 0, plan.limits)
    check_array(
        count * (plan.record_periods + 2) * n, 8, f"{count_text(count)} runs' Poincaré points", plan.limits
    )
    if stride:
        rows = series_rows(plan.record_periods, steps, stride)
        check_array(
            count * rows * (n + 2 * model.generated.n_meshes),
            8,
            f"{count_text(count)} runs' series",
            plan.limits,
        )
    if plan.method != "rk4" and variants:
        raise ParameterError(
            "parameter_vectors needs the generated C (a compiler): run each variant with `run`"
        )
    if plan.method != "rk4":  # no compiler: the runs one by one, through CasADi
        one = replace(plan, steps=steps)
        return [run_point(p, one, x, stride) for p, x in zip(points, X0)]
    width, kernel = model.backend.lane_kernel(plan.locate_impacts)
    table = stage_table(model, steps)
    coefficients = input_coefficients(model) if plan.locate_impacts else None
    results: list[RunResult] = []
    for first in range(0, count, width):
        batch = list(range(first, min(first + width, count)))
        lanes = batch + [batch[-1]] * (width - len(batch))  # the last call's spare lanes repeat its last run
        results += _call(
            kernel,
            width,
            table,
            steps,
            [points[k] for k in lanes],
            P[lanes],
            X0[lanes],
            plan,
            coefficients,
            stride,
        )[: len(batch)]
    return results


def _call(
    kernel, width, table, steps, points, P, X0, plan: RunPlan, coefficients, stride=None
) -> list[RunResult]:
    """One lane-kernel call; `coefficients` are the inputs' (coef, H) for the located kernel, else None;
    `stride`: every stride-th recorded sample kept as each lane's series (None: none)."""
    n_record = plan.record_periods
    n = X0.shape[1]
    p = P.T  # [parameter, lane]
    h = np.array([1.0 / (point.mesh_frequency * steps) for point in points])
    X_final = np.zeros((n, width))
    poincare = np.full((n_record, n, width), np.nan)
    model = points[0].model
    meshes = model.generated.n_meshes
    stats = np.zeros((8 * meshes, width))
    counts = np.zeros(((2 if coefficients is None else 3) * meshes + 1, width), dtype=np.int64)
    codes = np.zeros(width, dtype=np.int64)
    rows = series_rows(n_record, steps, stride) if stride else 0
    samples = np.full((rows, n + 2 * meshes, width), np.nan) if stride else None
    status = kernel(
        X0=np.ascontiguousarray(X0.T),
        u_table=table,
        p=np.ascontiguousarray(p),
        h=h,
        lanes=width,
        steps=steps,
        n_transient=plan.transient_periods,
        n_record=n_record,
        bound=plan.bound,
        X_final=X_final,
        poincare=poincare,
        stats=stats,
        counts=counts,
        codes=codes,
        series=samples,
        stride=stride or 1,
        **({} if coefficients is None else dict(coef=coefficients[0], H=coefficients[1])),
    )
    if status != 0:
        raise ParameterError(f"the lane kernel refused the call (code {status}): lanes {width}")
    return [
        kernel_result(
            points[lane].speed,
            points[lane].load,
            steps,
            int(codes[lane]),
            counts[:, lane],
            np.ascontiguousarray(poincare[:, :, lane]),
            X_final[:, lane].copy(),
            stats[:, lane],
            n_record,
            plan.bound,
            meshes=model.generated.mesh_names,
            samples=None if samples is None else np.ascontiguousarray(samples[:, :, lane]),
            sample_interval=float(h[lane]) * stride if stride else 0.0,
            **({} if coefficients is None else dict(locate_impacts=True, split_steps=int(counts[3, lane]))),
        )
        for lane in range(width)
    ]


class LaneKey(NamedTuple):
    """What the lanes of one call share: models with equal keys can run as each other's lanes."""

    generated_model: str  # the input hash of the generated code
    inputs: bytes  # the input series' coefficients
    mesh_frequency: float  # per unit speed
    highest_natural_frequency: float  # it sets the steps per period


def lane_key(model: Model) -> LaneKey:
    """The model's `LaneKey` (variants that differ only in backlash or damping share one)."""
    return LaneKey(
        model.generated.input_hash,
        input_coefficients(model)[0].tobytes(),
        model.mesh_frequency(1.0),
        model.highest_natural_frequency,
    )


def variant_vectors(model: Model, variants: Sequence[Model], load: float) -> np.ndarray:
    """The parameter vectors of variants of `model` at `load`, for `run_lanes(parameter_vectors=)`.

    Parameters
    ----------
    model : Model
        The model whose lanes the variants run in.
    variants : sequence of Model
        The same generated model with other parameter values (`load_model(overrides=...)`).
    load : float
        The load of every run.

    Returns
    -------
    ndarray, shape (n_variants, n_parameters)
        One parameter vector per variant. A variant whose generated code, inputs, mesh frequency or highest
        natural frequency differ from the model's is refused by name (the lanes of one call share
        the input table and the steps per period).

    Examples
    --------
    >>> import modelgen
    >>> from modelgen.lanes import variant_vectors
    >>> spur = modelgen.load_model(model="spur")
    >>> damped = modelgen.load_model(model="spur", overrides={"zeta": 0.1})
    >>> variant_vectors(spur, [spur, damped], 0.1).shape
    (2, 4)
    """
    key = lane_key(model)
    rows = []
    for k, variant in enumerate(variants):
        theirs = lane_key(variant)
        differs = [name.replace("_", " ") for name, a, b in zip(LaneKey._fields, key, theirs) if a != b]
        if differs:
            raise ParameterError(
                f"variant {k} is refused as a lane of {model.name}: its {', '.join(differs)} differ "
                "(lanes of one call share the generated code, the input table and the steps per period)"
            )
        rows.append(variant.parameter_vector(load))
    return np.array(rows)


def chain_lanes(
    model: Model,
    speeds: Sequence[float],
    loads,
    initial_states,
    *,
    parameter_vectors=None,
    transient_periods: int = 300,
    record_periods: int = 100,
    bound: float = DIVERGENCE_BOUND,
    locate_impacts: bool = False,
    reduce: Callable[[RunResult], object] = lambda r: r,
    limits: Limits = DEFAULT_LIMITS,
) -> list[list]:
    """Chains side by side, the lanes of one call per speed.

    Chain k runs `speeds` in order at load k (and parameter vector k), each speed from the chain's
    previous final state (the last that did not diverge), as an up or down sweep does; each speed
    takes its own step count, so each chain equals its `sweep(..., direction='up' or 'down')` bit
    for bit.

    Parameters
    ----------
    model : Model
        From `load_model`.
    speeds : array_like, shape (n_speeds,)
        The speeds, in the order every chain runs them.
    loads : float or array_like, shape (n_chains,)
        One load for all chains, or one per chain.
    initial_states : array_like, shape (n_chains, n_states)
        Where each chain starts.
    parameter_vectors : array_like, shape (n_chains, n_parameters), optional
        From `variant_vectors`: each chain's own values.
    transient_periods, record_periods, bound, locate_impacts, limits :
        As for `run` (the limits hold for every speed, checked before the first runs).
    reduce : callable, optional
        Applied to each RunResult where it ran (default: keep the RunResult).

    Returns
    -------
    list of list
        [chain][speed]: `reduce` of each run.

    Examples
    --------
    >>> import numpy as np, modelgen
    >>> from modelgen.lanes import chain_lanes
    >>> spur = modelgen.load_model(model="spur")
    >>> rows = chain_lanes(spur, [0.8, 0.9, 1.0], [0.05, 0.3], np.zeros((2, 2)), transient_periods=200,
    ...                    record_periods=4, reduce=lambda r: r.separation_periods)
    >>> rows  # the lighter load loses contact
    [[4, 4, 4], [0, 0, 0]]
    """
    plan = RunPlan(transient_periods, record_periods, None, locate_impacts, bound, None, limits)
    speeds = check_speeds("speeds", speeds, speed_note(model))
    states = check_states("initial_states", initial_states, model.state_names, None, "chain")
    loads = _broadcast(loads, len(states), "loads", "chain")
    size = len(speeds) * len(states)
    check_items(size, f"{count_text(len(states))} chains of {count_text(len(speeds))} speeds", limits)
    rows = [[model.at(s, q) for q in loads] for s in speeds]
    return chain_points(rows, plan, states, parameter_vectors=parameter_vectors, reduce=reduce)


def chain_points(
    rows: Sequence[Sequence[OperatingPoint]],
    plan: RunPlan,
    initial_states,
    *,
    parameter_vectors=None,
    reduce: Callable[[RunResult], object] = lambda r: r,
) -> list[list]:
    """Chains side by side, one lane call per row of points: what `chain_lanes` does, from checked
    records.

    Parameters
    ----------
    rows : sequence of sequence of OperatingPoint
        rows[i][k]: chain k's point at step i, all of one model; chain k runs rows[0][k],
        rows[1][k], ... each from its previous final state (the last that did not diverge).
    plan : RunPlan
        As for every run; each row takes one step count, `plan.steps` or the largest the step rule
        gives its points (the limits are checked for the longest row before the first runs).
    initial_states : array_like, shape (n_chains, n_states)
        Where each chain starts.
    parameter_vectors : array_like, shape (n_chains, n_parameters), optional
        From `variant_vectors`: each chain's own values (at its points' loads).
    reduce : callable, optional
        Applied to each RunResult where it ran (default: keep the RunResult).

    Returns
    -------
    list of list
        [chain][row]: `reduce` of each run.

    Examples
    --------
    >>> import numpy as np, modelgen
    >>> from modelgen.lanes import chain_points
    >>> spur = modelgen.load_model(model="spur")
    >>> rows = [[spur.at(s, 0.05), spur.at(s, 0.3)] for s in (0.8, 0.9, 1.0)]
    >>> plan = modelgen.RunPlan(transient_periods=200, record_periods=4)
    >>> chain_points(rows, plan, np.zeros((2, 2)), reduce=lambda r: r.separation_periods)
    [[4, 4, 4], [0, 0, 0]]
    """
    rows = [tuple(row) for row in rows]
    model = _one_model([p for row in rows for p in row], "rows")
    states = check_states("initial_states", initial_states, model.state_names, None, "chain")
    for i, row in enumerate(rows):
        if len(row) != len(states):
            raise ParameterError(
                f"rows[{i}] holds {len(row)} points for {len(states)} chains: give one point per chain"
            )
    if not callable(reduce):
        raise ParameterError(f"reduce = {reduce!r} is refused: it must be a function of a RunResult")
    check_items(
        len(rows) * len(states),
        f"{count_text(len(states))} chains of {count_text(len(rows))} speeds",
        plan.limits,
    )
    if parameter_vectors is not None:
        parameter_vectors = _check_vectors(model, parameter_vectors, np.array([p.load for p in rows[0]]))
    # each row's steps, and the longest row within the limits before the first runs
    steps = [plan.steps if plan.steps is not None else max(plan.steps_at(p) for p in row) for row in rows]
    check_size(model, max(steps), plan.transient_periods, plan.record_periods, 0, plan.limits)
    plan = plan.resolved(model)
    out: list[list] = [[] for _ in states]
    for row, row_steps in zip(rows, steps):
        if parameter_vectors is None:
            P = np.stack([p.parameters for p in row])
        else:
            P = parameter_vectors
            _check_loads(model, P, np.array([p.load for p in row]))
        results = _run_points(row, plan, row_steps, states.copy(), P, parameter_vectors is not None)
        for k, r in enumerate(results):
            out[k].append(reduce(r))
            if not r.diverged:
                states[k] = r.final_state
    return out
