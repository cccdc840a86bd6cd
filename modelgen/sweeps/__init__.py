"""Speed sweeps: many runs, in parallel or continued from speed to speed, resumable, as xarray.

`sweep(model, rpm, torque, ...)` runs `modelgen.simulate.run` at every speed and returns an
`xarray.Dataset`. Directions: "independent" (every speed from the same initial state, in parallel),
"up" / "down" (each speed starts from the previous speed's final state, Sect. 3.3), "both" (an up
and a down chain, run side by side and kept apart along a `direction` dimension).

With `store=PATH`, each finished speed is saved at once under PATH.partial/ (one small file each,
written whole or not at all); a sweep started again with the same arguments skips what is there,
and continued chains go on from the stored final state, so the numbers equal an uninterrupted run.
The finished sweep is written to PATH (NetCDF) and the partial folder removed.

Each speed file starts with a line holding its sha256 and carries the store's fingerprint, so a
resumed sweep verifies every file it uses: a damaged one (cut short, a byte changed) is computed
again with a warning naming it; one from another sweep is refused by name; a stray file is left
alone with a warning. Local worker processes die with the sweep (even under SIGKILL), and Ctrl-C
stops it with one message saying what is saved and how to resume.

execute  the tasks, worker processes, the executor (local or Dask) and their lifetime
store    the per-speed files, the fingerprint, checksums and resuming
dataset  the Dataset, its attributes, NetCDF
"""

from __future__ import annotations

import logging
import os
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np
import xarray as xr

from modelgen.drive_names import drive_aliases
from modelgen.lanes import batch_size, chain_lanes, lane_width, variant_vectors
from modelgen.errors import Interrupted, ParameterError
from modelgen.value_rules import check_bound, check_integer, check_speeds, check_states, check_workers
from modelgen.fileio import check_output_file
from modelgen.limits import DEFAULT_LIMITS, Limits, check_array, check_items, count_text
from modelgen.runtime import Model
from modelgen.simulate import (
    DIVERGENCE_BOUND,
    RunResult,
    check_run,
    check_size,
    resolve_method,
    steps_per_period,
)
from modelgen.sweeps.dataset import FIGURES, build_dataset
from modelgen.sweeps.execute import Executor, Task, chain_orders, run_chains, scheduler_address
from modelgen.sweeps.store import (
    PartialStore,
    load_finished,
    sweep_arguments,
    sweep_fingerprint,
    write_finished,
)

DIRECTIONS = ("independent", "up", "down", "both")
_fingerprint = sweep_fingerprint  # the name tests/test_located.py imports

__all__ = [
    "DIRECTIONS",
    "FIGURES",
    "scheduler_address",
    "sweep",
    "sweep_fingerprint",
    "sweep_states",
    "sweep_variants",
]


# ---- checking the arguments -------------------------------------------------------------------


def _check(
    model,
    rpm,
    torque,
    transient_periods,
    record_periods,
    direction,
    initial_state,
    workers,
    method,
    bound,
    locate_impacts=False,
    scheduler=None,
    store=None,
    limits: Limits = DEFAULT_LIMITS,
):
    speeds = check_speeds(
        f"speed {model.drive['speed']}",
        rpm,
        f"{model.drive['speed_description']}, {model.drive['speed_unit']}",
    )
    if len(np.unique(speeds)) != len(speeds):
        raise ParameterError(f"speed {model.drive['speed']} is refused: the speeds must be distinct")
    if direction not in DIRECTIONS:
        raise ParameterError(f"direction {direction!r} is unknown: choose one of {', '.join(DIRECTIONS)}")
    check_bound(bound)
    check_workers(workers)
    if scheduler is not None:
        scheduler_address(scheduler)
    if store is not None:
        check_output_file(store, "store")
    # the checks of one run refuse a bad torque, period count, method or initial state before any work
    X0 = check_run(
        model,
        float(speeds[0]),
        torque,
        transient_periods,
        record_periods,
        initial_state,
        method,
        locate_impacts=locate_impacts,
    )
    # what the Dataset will hold, and the longest run (the lowest speed takes the most steps)
    chains = 2 if direction == "both" else 1
    check_items(chains * speeds.size, f"a sweep of {chains} x {count_text(speeds.size)} speeds", limits)
    check_array(
        chains * speeds.size * int(record_periods) * (len(model.state_names) + 1),
        8,
        f"a sweep of {chains} x {speeds.size} speeds x {record_periods} recorded periods (its Poincaré points)",
        limits,
    )
    check_size(
        model, steps_per_period(model, float(np.min(speeds))), transient_periods, record_periods, 0, limits
    )
    return np.sort(speeds), X0


def _settings(
    torque, transient, record, direction, method, locate_impacts, bound, lanes, outputs=(), samples=0
) -> dict:
    """What a sweep ran with: its fingerprint's and its Dataset's attributes' source."""
    return dict(
        torque=float(torque),
        transient_periods=int(transient),
        record_periods=int(record),
        direction=direction,
        method=method,
        locate_impacts=bool(locate_impacts),
        bound=float(bound),
        series=list(outputs),
        samples_per_period=int(samples) if outputs else 0,
        lanes=lanes,
    )


# ---- the sweep --------------------------------------------------------------------------------


@drive_aliases
def sweep(
    model: Model,
    speed: Sequence[float],
    load: float,
    *,
    transient_periods: int = 300,
    record_periods: int = 100,
    direction: str = "independent",
    initial_state=None,
    workers: int | None = None,
    store: str | os.PathLike | None = None,
    scheduler: str | None = None,
    method: str | None = None,
    locate_impacts: bool = False,
    bound: float = DIVERGENCE_BOUND,
    series: Sequence[str] = (),
    samples_per_period: int = 32,
    progress: Callable[[int], object] | None = None,
    limits: Limits = DEFAULT_LIMITS,
    lanes: bool | None = None,
) -> xr.Dataset:
    """Run every speed and return the Poincaré sections and per-speed figures as a Dataset.

    Parameters
    ----------
    model, load :
        As for `run`; the same load at every speed (`torque=` is an alias).
    speed : sequence of float
        The speeds (distinct; sorted in the result; `rpm=` is an alias).
    transient_periods, record_periods, method, locate_impacts, bound :
        As for `run`, at every speed.
    direction : {'independent', 'up', 'down', 'both'}
        Every speed from `initial_state` in parallel, or each from the previous speed's final
        state (Sect. 3.3), or an up and a down chain side by side (a `direction` dimension).
    initial_state : array, optional
        Where independent speeds and chains start (zeros by default).
    workers : int, optional
        Local processes (None: all cores); they die with the sweep.
    store : path, optional
        A NetCDF file to save to; each finished speed is kept at once under PATH.partial/, so a
        killed sweep started again with the same arguments resumes (bit for bit). A store already
        complete is read, not computed again (logged: "already complete"); one of other arguments is
        refused, naming the arguments that differ.
    scheduler : str, optional
        "tcp://host:port" of a Dask scheduler to run the speeds on instead.
    lanes : bool, optional
        Independent speeds W neighbours at a time through the lane kernel (`modelgen.lanes`),
        each batch with the largest step count of its speeds; None (default) wherever it serves
        (direction 'independent', RK4 plain or located, no series), False speed by speed. The width used is
        the Dataset's attribute `lanes`.
    series, samples_per_period :
        Outputs to keep as time series (state names, "mesh_deflection", "mesh_force"), about
        `samples_per_period` samples per mesh period.
    progress : callable, optional
        Called with the number of speeds newly finished (tqdm's `update` fits).
    limits : Limits
        The memory and steps the sweep may take (`modelgen.limits`).

    Returns
    -------
    xarray.Dataset
        `poincare` (rpm, period, state), `poincare_deflection`, `final_state`, `delta_*` and
        `force_*` (rms, mean, max, min), impact counts, `diverged`, and attributes with every
        parameter, the case, the input hash, the method and the step rule.

    Examples
    --------
    >>> import modelgen
    >>> spur = modelgen.load_model(model="spur")
    >>> ds = modelgen.sweep(spur, [0.8, 0.9, 1.3], 0.1, transient_periods=200, record_periods=4, workers=1)
    >>> dict(ds.sizes), ds["separation_periods"].values.tolist()   # the teeth separate at 0.9
    ({'speed': 3, 'period': 4, 'state': 2}, [0, 4, 0])
    """
    rpm, torque = speed, load  # the body's names for them (modelgen.drive_names)
    method, locate_impacts = resolve_method(model, method, locate_impacts)
    speeds, X0 = _check(
        model,
        rpm,
        torque,
        transient_periods,
        record_periods,
        direction,
        initial_state,
        workers,
        method,
        bound,
        locate_impacts,
        scheduler,
        store,
        limits,
    )
    outputs = _series_outputs(model, series, samples_per_period)
    torque = float(torque)
    settings = _settings(
        torque,
        transient_periods,
        record_periods,
        direction,
        method,
        locate_impacts,
        bound,
        _lanes(model, lanes, direction, method, locate_impacts, outputs),
        outputs,
        samples_per_period,
    )
    logging.getLogger(__name__).info(
        "sweep: %d speeds %s, %s, %s",
        len(speeds),
        direction,
        f"{settings['lanes']} lanes per kernel call" if settings["lanes"] > 1 else "speed by speed",
        f"{workers or os.cpu_count()} local workers" if scheduler is None else f"Dask scheduler {scheduler}",
    )
    fingerprint = sweep_fingerprint(model, speeds, X0, settings)
    arguments = sweep_arguments(model, speeds, X0, settings) if store is not None else None
    store_path = Path(store) if store is not None else None
    if store_path is not None and store_path.exists():
        finished = load_finished(store_path, fingerprint, arguments)
        if finished is not None:  # None: its bytes are damaged, so it is computed again (it warned)
            logging.getLogger(__name__).info(
                "sweep: store %s is already complete (the same sweep): read, nothing computed", store_path
            )
            return finished
    chains = chain_orders(direction, len(speeds))
    done: dict[tuple[str, int], RunResult] = {}
    partial = PartialStore(store_path, fingerprint, arguments) if store_path is not None else None
    try:
        with Executor(
            model, workers, scheduler
        ) as executor:  # first: a scheduler that does not answer leaves no store
            if partial is not None:
                done = partial.load(chains, speeds)
                if progress and done:
                    progress(len(done))
            results = run_chains(speeds, X0, chains, done, settings, executor, partial, progress, limits)
    except KeyboardInterrupt:
        total = len(speeds) * len(chains)
        if partial is None:
            raise Interrupted(
                "sweep interrupted: nothing is saved (give a store to keep the finished speeds)"
            ) from None
        raise Interrupted(
            f"sweep interrupted: {partial.saved} of {total} speeds are saved in {partial.root}; "
            f"run the same sweep again with the same store {store_path} to resume from them"
        ) from None
    else:
        dataset = build_dataset(model, speeds, X0, chains, results, settings, fingerprint)
        if store_path is not None:
            write_finished(dataset, store_path)
            partial.remove()
    finally:
        if partial is not None:
            partial.unlock()  # however the sweep ends (the store's lock: one writer at a time)
    return dataset


def _variant_chain(
    model: Model, speeds, load, starts, vectors, transient, record, bound, locate_impacts, limits
):
    """Worker side: one chain's speeds (in order) for these variants' parameter vectors, as lanes."""
    return chain_lanes(
        model,
        speeds,
        load,
        starts,
        parameter_vectors=vectors,
        transient_periods=transient,
        record_periods=record,
        bound=bound,
        locate_impacts=locate_impacts,
        limits=limits,
    )


@drive_aliases
def sweep_variants(
    models: Sequence[Model],
    speed: Sequence[float],
    load: float,
    *,
    direction: str = "both",
    transient_periods: int = 300,
    record_periods: int = 100,
    initial_state=None,
    workers: int | None = None,
    locate_impacts: bool = False,
    bound: float = DIVERGENCE_BOUND,
    limits: Limits = DEFAULT_LIMITS,
) -> list[xr.Dataset]:
    """Up/down sweeps of variants of one model (other parameter values: backlash, damping), a lane
    per variant: at each speed of a chain the variants run side by side in one lane-kernel call.

    Parameters
    ----------
    models : sequence of Model
        The variants: the same generated model with the same inputs, mesh and highest natural
        frequency (`lanes.variant_vectors` refuses others; load_model with other `overrides`).
    direction : {'up', 'down', 'both'}
        The chains (independent speeds already run in lanes in `sweep`).
    speed, load, transient_periods, record_periods, initial_state, workers, locate_impacts, bound, limits :
        As for `sweep`.

    Returns
    -------
    list of xarray.Dataset
        One per variant, each equal to `sweep(variant, ...)` in every variable bit for bit (its
        attribute `lanes` says the lanes it ran in).

    Examples
    --------
    >>> import modelgen
    >>> variants = [modelgen.load_model(model="spur", overrides={"zeta": z}) for z in (0.02, 0.1)]
    >>> light, damped = modelgen.sweep_variants(
    ...     variants, [0.8, 0.9, 1.0], 0.1, transient_periods=200, record_periods=4, workers=1)
    >>> [ds["separation_periods"].sel(direction="up").values.tolist() for ds in (light, damped)]
    [[4, 4, 4], [0, 0, 4]]
    """
    rpm, torque = speed, load  # the body's names for them (modelgen.drive_names)
    models = list(models)
    if not models:
        raise ParameterError("models must hold at least one variant")
    if direction == "independent":
        raise ParameterError(
            "direction 'independent' is refused here: sweep_variants runs chains ('up', 'down', 'both'); "
            "independent speeds of each variant already run in lanes in sweep"
        )
    model = models[0]
    speeds, X0 = _check(
        model,
        rpm,
        torque,
        transient_periods,
        record_periods,
        direction,
        initial_state,
        workers,
        "rk4",
        bound,
        locate_impacts,
        None,
        None,
        limits,
    )
    check_items(
        len(models) * len(speeds) * (2 if direction == "both" else 1),
        f"{count_text(len(models))} variants' sweeps of {count_text(len(speeds))} speeds",
        limits,
    )
    vectors = variant_vectors(model, models, float(torque))
    width = lane_width(model)
    settings = _settings(
        torque, transient_periods, record_periods, direction, "rk4", locate_impacts, bound, width
    )
    chains = chain_orders(direction, len(speeds))
    # a task per chain and group of W variants
    groups = [slice(k, min(k + width, len(models))) for k in range(0, len(models), width)]
    tasks = [(name, g) for name in chains for g in groups]
    arguments = [
        (
            speeds[chains[name]],
            float(torque),
            np.repeat(X0[None, :], g.stop - g.start, axis=0),
            vectors[g],
            int(transient_periods),
            int(record_periods),
            float(bound),
            bool(locate_impacts),
            limits,
        )
        for name, g in tasks
    ]
    with Executor(model, workers, None) as executor:
        done = executor.gather(_variant_chain, arguments)
    results: list[dict] = [{} for _ in models]
    for (name, g), rows in zip(tasks, done):
        for k, row in zip(range(g.start, g.stop), rows):
            for i, r in zip(chains[name], row):
                results[k][(name, i)] = r
    return [
        build_dataset(m, speeds, X0, chains, found, settings, sweep_fingerprint(m, speeds, X0, settings))
        for m, found in zip(models, results)
    ]


def _lanes(
    model: Model, lanes: bool | None, direction: str, method: str, locate_impacts: bool, outputs
) -> int:
    """The lane width the sweep's independent speeds run with (1: one by one). Lanes serve RK4 runs
    (plain or located) without series; None chooses them wherever they serve."""
    serves = direction == "independent" and method == "rk4" and not outputs
    if lanes and not serves:
        raise ParameterError(
            "lanes=True is refused here: lanes run independent speeds (direction='independent') with the "
            "RK4 kernels (method='rk4', no series)"
        )
    if lanes is False or not serves:
        return 1
    return lane_width(model)


def _series_outputs(model: Model, series: Sequence[str], samples_per_period: int) -> tuple[str, ...]:
    known = (*model.state_names, "mesh_deflection", "mesh_force")
    outputs = (series,) if isinstance(series, str) else tuple(series)
    for name in outputs:
        if name not in known:
            raise ParameterError(f"series output {name!r} is unknown: choose from {', '.join(known)}")
    if outputs:
        check_integer("samples_per_period", samples_per_period, 1)
    return outputs


@drive_aliases
def sweep_states(
    model: Model,
    speed: float,
    load: float,
    initial_states: Sequence,
    *,
    transient_periods: int = 300,
    record_periods: int = 100,
    workers: int | None = None,
    scheduler: str | None = None,
    method: str | None = None,
    bound: float = DIVERGENCE_BOUND,
    locate_impacts: bool = False,
    limits: Limits = DEFAULT_LIMITS,
) -> list[RunResult]:
    """One speed from many initial states, run like the speeds of an independent sweep (in lanes).

    Parameters
    ----------
    model, speed, load, transient_periods, record_periods, method, bound, locate_impacts :
        As for `run`.
    initial_states : sequence of array
        The states to start from, in `model.state_names` order.
    workers, scheduler, limits :
        As for `sweep`.

    Returns
    -------
    list of RunResult
        In the order of `initial_states`.

    Examples
    --------
    >>> import modelgen
    >>> spur = modelgen.load_model(model="spur")  # in its jump window two attractors coexist
    >>> runs = modelgen.sweep_states(spur, 0.85, 0.1, [[0.0, 0.0], [1.0, 0.0]], workers=1)
    >>> [r.separation_periods for r in runs]  # from rest it loses contact; from 1.0 it stays in mesh
    [100, 0]
    """
    rpm, torque = speed, load  # the body's names for them (modelgen.drive_names)
    method, locate_impacts = resolve_method(model, method, locate_impacts)
    if hasattr(initial_states, "__len__"):  # the states are checked one by one in Python
        check_items(len(initial_states), f"{count_text(len(initial_states))} initial states", limits)
    states = [
        check_run(
            model, rpm, torque, transient_periods, record_periods, x, method, locate_impacts=locate_impacts
        )
        for x in check_states("initial_states", initial_states, model.state_names, None, "run")
    ]
    check_bound(bound)
    check_workers(workers)
    check_size(model, steps_per_period(model, float(rpm)), transient_periods, record_periods, 0, limits)
    args = (
        float(torque),
        int(transient_periods),
        int(record_periods),
        method,
        float(bound),
        0,
        bool(locate_impacts),
        limits,
    )
    results: dict[int, RunResult] = {}
    tasks = [Task("independent", i, float(rpm), tuple(x)) for i, x in enumerate(states)]
    width = _lanes(model, None, "independent", method, locate_impacts, ())
    with Executor(model, workers, scheduler) as executor:
        if width > 1:  # one speed: the lanes share its steps, each equals its scalar run bit for bit
            steps = steps_per_period(model, float(rpm))
            lane_args = (
                steps,
                float(torque),
                int(transient_periods),
                int(record_periods),
                float(bound),
                bool(locate_impacts),
                limits,
            )
            chunk = batch_size(len(tasks), width, workers)
            in_flight = {
                executor.submit_batch(tuple(tasks[k : k + chunk]), lane_args): tuple(
                    range(k, min(k + chunk, len(tasks)))
                )
                for k in range(0, len(tasks), chunk)
            }
        else:
            in_flight = {executor.submit(task, args): (task.index,) for task in tasks}
        while in_flight:
            for future in executor.wait(list(in_flight)):
                indices = in_flight.pop(future)
                found = future.result()
                for i, result in zip(indices, found if isinstance(found, list) else [found]):
                    results[i] = result
    return [results[i] for i in range(len(states))]
