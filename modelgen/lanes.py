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
from typing import NamedTuple

import numpy as np

from modelgen.errors import ParameterError
from modelgen.limits import DEFAULT_LIMITS, Limits, check_array, check_items, count_text
from modelgen.runtime import CBackend, Model
from modelgen.simulate import (
    DIVERGENCE_BOUND,
    RunResult,
    check_run,
    check_size,
    input_coefficients,
    kernel_result,
    run,
    stage_table,
    steps_per_period,
)
from modelgen.value_rules import check_bound, check_integer, check_loads, check_speeds, check_states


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
    d = model.drive
    return f"{d['speed']}: {d['speed_description']}, {d['speed_unit']}"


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
    at = names.index(model.drive["load"])
    for k, row in enumerate(P):
        for rule, value in zip(model.generated.declared, row):
            try:
                rule.check(float(value))
            except ParameterError as error:
                raise ParameterError(f"parameter_vectors row {k}: {error}") from None
        if row[at] != loads[k]:
            raise ParameterError(
                f"parameter_vectors row {k} is refused: its load {names[at]} = {float(row[at])!r} differs "
                f"from the run's load {float(loads[k])!r} (give the vector at the run's load: variant_vectors)"
            )
    return P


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
) -> list[RunResult]:
    """One RunResult per speed (each with its load and initial state), computed W lanes at a time.

    Parameters
    ----------
    model : Model
        From `load_model`.
    speeds : sequence of float
        The runs' speeds (any order; repeats allowed: other loads or initial states).
    loads : float or sequence of float
        One load for all, or one per speed.
    transient_periods, record_periods, bound, limits :
        As for `run`.
    initial_states : array, optional
        (speeds, states); zeros by default.
    steps : int, optional
        RK4 steps per mesh period for every run (default: the largest the step rule gives any of
        them, so that each still meets it).
    locate_impacts : bool
        Split every step whose mesh deflection crosses +-B, as `run(..., locate_impacts=True)`
        does (NAME_run_rk4_lanes_located: the lanes take whole steps together, and a lane whose step
        crosses takes the scalar split step).
    parameter_vectors : array, optional
        (speeds, parameters): each run's own parameter vector, in place of the model's at its load:
        `Model.parameter_vector` of a variant of this model (other values, the same generated code
        and inputs, as `variant_vectors` checks).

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
    speeds = check_speeds("speeds", speeds, speed_note(model))
    count = len(speeds)
    check_items(count, f"{count_text(count)} runs", limits)  # each is checked in Python below
    loads = _broadcast(loads, count, "loads")
    n = len(model.state_names)
    starts = (
        np.zeros((count, n))
        if initial_states is None
        else check_states("initial_states", initial_states, model.state_names, count)
    )
    bound = check_bound(bound)
    X0 = np.array(
        [
            check_run(model, s, q, transient_periods, record_periods, x, "rk4", locate_impacts=locate_impacts)
            for s, q, x in zip(speeds, loads, starts)
        ]
    )
    if parameter_vectors is None:
        P = np.stack([model.parameter_vector(q) for q in loads])
    else:
        P = _check_vectors(model, parameter_vectors, loads)
    if steps is None:
        steps = max(steps_per_period(model, s) for s in speeds)
    steps = check_integer("steps", steps, 2, "(steps per mesh period)")
    check_size(model, steps, transient_periods, record_periods, 0, limits)
    check_array(count * (record_periods + 2) * n, 8, f"{count_text(count)} runs' Poincaré points", limits)
    if not isinstance(model.backend, CBackend) and parameter_vectors is not None:
        raise ParameterError(
            "parameter_vectors needs the generated C (a compiler): run each variant with `run`"
        )
    if not isinstance(model.backend, CBackend):  # no compiler: the runs one by one, through CasADi
        return [
            run(
                model,
                s,
                q,
                transient_periods=transient_periods,
                record_periods=record_periods,
                initial_state=x,
                steps=steps,
                bound=bound,
                locate_impacts=locate_impacts,
                limits=limits,
            )
            for s, q, x in zip(speeds, loads, X0)
        ]
    width, kernel = model.backend.lane_kernel(bool(locate_impacts))
    table = stage_table(model, steps)
    series = input_coefficients(model) if locate_impacts else None
    results: list[RunResult] = []
    for first in range(0, count, width):
        batch = list(range(first, min(first + width, count)))
        lanes = batch + [batch[-1]] * (width - len(batch))  # the last call's spare lanes repeat its last run
        results += _call(
            model,
            kernel,
            width,
            table,
            steps,
            speeds[lanes],
            loads[lanes],
            P[lanes],
            X0[lanes],
            int(transient_periods),
            int(record_periods),
            float(bound),
            series,
        )[: len(batch)]
    return results


def _call(
    model, kernel, width, table, steps, speeds, loads, P, X0, n_transient, n_record, bound, series
) -> list[RunResult]:
    """One lane-kernel call; `series` is the inputs' (coef, H) for the located kernel, else None."""
    n = X0.shape[1]
    p = P.T  # [parameter, lane]
    h = np.array([1.0 / (model.mesh_frequency(s) * steps) for s in speeds])
    X_final = np.zeros((n, width))
    poincare = np.full((n_record, n, width), np.nan)
    stats = np.zeros((8, width))
    counts = np.zeros((3 if series is None else 4, width), dtype=np.int64)
    codes = np.zeros(width, dtype=np.int64)
    status = kernel(
        X0=np.ascontiguousarray(X0.T),
        u_table=table,
        p=np.ascontiguousarray(p),
        h=h,
        lanes=width,
        steps=steps,
        n_transient=n_transient,
        n_record=n_record,
        bound=bound,
        X_final=X_final,
        poincare=poincare,
        stats=stats,
        counts=counts,
        codes=codes,
        **({} if series is None else dict(coef=series[0], H=series[1])),
    )
    if status != 0:
        raise ParameterError(f"the lane kernel refused the call (code {status}): lanes {width}")
    return [
        kernel_result(
            speeds[lane],
            loads[lane],
            steps,
            int(codes[lane]),
            counts[:, lane],
            np.ascontiguousarray(poincare[:, :, lane]),
            X_final[:, lane].copy(),
            stats[:, lane],
            n_record,
            bound,
            **({} if series is None else dict(locate_impacts=True, split_steps=int(counts[3, lane]))),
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
    ndarray
        (variants, parameters). A variant whose generated code, inputs, mesh frequency or highest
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
    speeds : sequence of float
        The speeds, in the order every chain runs them.
    loads : float or sequence of float
        One load for all chains, or one per chain.
    initial_states : array
        (chains, states): where each chain starts.
    parameter_vectors : array, optional
        (chains, parameters), from `variant_vectors`: each chain's own values.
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
    speeds = check_speeds("speeds", speeds, speed_note(model))
    states = check_states("initial_states", initial_states, model.state_names, None, "chain")
    loads = _broadcast(loads, len(states), "loads", "chain")
    check_bound(bound)
    if not callable(reduce):
        raise ParameterError(f"reduce = {reduce!r} is refused: it must be a function of a RunResult")
    # every speed's run within the limits before the first runs (the lowest speed takes the most steps)
    check_items(
        len(speeds) * len(states),
        f"{count_text(len(states))} chains of {count_text(len(speeds))} speeds",
        limits,
    )
    if len(states):
        check_run(
            model, float(speeds[0]), float(loads[0]), transient_periods, record_periods, states[0], "rk4"
        )
    steps = max(steps_per_period(model, float(s)) for s in speeds)
    check_size(model, steps, transient_periods, record_periods, 0, limits)
    out: list[list] = [[] for _ in states]
    for speed in speeds:
        results = run_lanes(
            model,
            [float(speed)] * len(states),
            loads,
            initial_states=states,
            transient_periods=transient_periods,
            record_periods=record_periods,
            steps=steps_per_period(model, float(speed)),
            bound=bound,
            locate_impacts=locate_impacts,
            parameter_vectors=parameter_vectors,
            limits=limits,
        )
        for k, r in enumerate(results):
            out[k].append(reduce(r))
            if not r.diverged:
                states[k] = r.final_state
    return out
