"""The speed sweep: `sweep_points(points, plan, ...)` runs every operating point (independent, or
chains up and down from speed to speed), resumable from a store, and returns an xarray Dataset;
`sweep(model, speeds, load, ...)` is its keyword form."""

from __future__ import annotations

import logging
import os
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np
import xarray as xr

from modelgen.drive_names import drive_aliases
from modelgen.errors import Interrupted, ParameterError
from modelgen.execute import Executor
from modelgen.limits import DEFAULT_LIMITS, Limits
from modelgen.runtime import Model
from modelgen.runtime.plan import RunPlan
from modelgen.runtime.point import OperatingPoint
from modelgen.simulate import DIVERGENCE_BOUND, RunResult
from modelgen.sweeps.chains import chain_orders, run_chains
from modelgen.sweeps.checks import SweepSettings, check_sweep, lane_choice, series_outputs, speed_points
from modelgen.value_rules import check_loads
from modelgen.sweeps.dataset import build_dataset
from modelgen.sweeps.store import (
    PartialStore,
    load_finished,
    sweep_arguments,
    sweep_fingerprint,
    write_finished,
)

_log = logging.getLogger("modelgen.sweeps")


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
    initial_state : array_like, shape (n_states,), optional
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
        each batch with the largest step count of its speeds (with series: only neighbours of one
        step count, so every speed keeps its own); with direction 'both' and one step count at
        every speed, the up and the down chain as two lanes of one call (each chain's runs bit for
        bit its own). None (default) wherever it serves (RK4, plain or located), False speed by
        speed. The lanes a call holds are the Dataset's attribute `lanes`.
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
        `poincare` (speed, period, state), `poincare_deflection`, `final_state`, `delta_*` and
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
    plan = RunPlan(transient_periods, record_periods, method, locate_impacts, bound, limits=limits)
    points = speed_points(model, speed, load, limits, 2 if direction == "both" else 1)
    return sweep_points(
        points,
        plan,
        direction=direction,
        initial_state=initial_state,
        workers=workers,
        store=store,
        scheduler=scheduler,
        series=series,
        samples_per_period=samples_per_period,
        progress=progress,
        lanes=lanes,
    )


def sweep_points(
    points: Sequence[OperatingPoint],
    plan: RunPlan,
    *,
    direction: str = "independent",
    initial_state=None,
    workers: int | None = None,
    store: str | os.PathLike | None = None,
    scheduler: str | None = None,
    series: Sequence[str] = (),
    samples_per_period: int = 32,
    progress: Callable[[int], object] | None = None,
    lanes: bool | None = None,
) -> xr.Dataset:
    """`sweep` over operating points of one model at one load (`Model.at`), as `plan` says.

    Parameters
    ----------
    points : sequence of OperatingPoint
        The speeds, at one load (distinct; sorted in the result).
    plan : RunPlan
        The periods, method, bound, steps and limits of every run (resolved against the model).
    direction, initial_state, workers, store, scheduler, series, samples_per_period, progress, lanes :
        As for `sweep`.

    Returns
    -------
    xarray.Dataset
        As `sweep` returns it; its fingerprint holds the plan's fields.

    Examples
    --------
    >>> import modelgen
    >>> from modelgen.sweeps import sweep_points
    >>> spur = modelgen.load_model(model="spur")
    >>> plan = modelgen.RunPlan(transient_periods=200, record_periods=4)
    >>> ds = sweep_points([spur.at(s, 0.1) for s in (0.8, 0.9, 1.3)], plan, workers=1)
    >>> ds["separation_periods"].values.tolist()
    [0, 4, 0]
    """
    points, X0 = check_sweep(points, plan, direction, initial_state, workers, scheduler, store)
    model = points[0].model
    plan = plan.resolved(model)
    outputs = series_outputs(model, series, samples_per_period)
    settings = SweepSettings(
        points[0].load,
        direction,
        outputs,
        int(samples_per_period) if outputs else 0,
        lane_choice(model, lanes, direction, plan, points),
    )
    _log.info(
        "sweep: %d speeds %s, %s, %s",
        len(points),
        direction,
        f"{settings.lanes} lanes per kernel call" if settings.lanes > 1 else "speed by speed",
        f"{workers or os.cpu_count()} local workers" if scheduler is None else f"Dask scheduler {scheduler}",
    )
    speeds = np.array([p.speed for p in points])
    entries = settings.entries(plan)
    fingerprint = sweep_fingerprint(model, speeds, X0, entries)
    arguments = sweep_arguments(model, speeds, X0, entries) if store is not None else None
    store_path = Path(store) if store is not None else None
    if store_path is not None and store_path.exists():
        finished = load_finished(store_path, fingerprint, arguments)
        if finished is not None:  # None: its bytes are damaged, so it is computed again (it warned)
            _log.info(
                "sweep: store %s is already complete (the same sweep): read, nothing computed", store_path
            )
            return finished
    chains = chain_orders(direction, len(points))
    partial = PartialStore(store_path, fingerprint, arguments) if store_path is not None else None

    stride_of = _series_stride(plan, settings.samples_per_period)
    try:
        with Executor(
            model, workers, scheduler
        ) as executor:  # first: a scheduler that does not answer leaves no store
            done: dict[tuple[str, int], RunResult] = {}
            if partial is not None:
                done = partial.load(chains, speeds)
                if progress and done:
                    progress(len(done))
            results = run_chains(
                points, X0, chains, done, plan, settings.lanes, stride_of, executor, partial, progress
            )
    except KeyboardInterrupt:
        raise _interrupted(partial, len(points) * len(chains), store_path) from None
    else:
        dataset = build_dataset(points, X0, chains, results, plan, settings, fingerprint)
        if store_path is not None:
            write_finished(dataset, store_path)
            partial.remove()
    finally:
        if partial is not None:
            partial.unlock()  # however the sweep ends (the store's lock: one writer at a time)
    return dataset


@drive_aliases
def sweep_loads(
    model: Model,
    speed: Sequence[float],
    loads: Sequence[float],
    *,
    transient_periods: int = 300,
    record_periods: int = 100,
    initial_state=None,
    workers: int | None = None,
    scheduler: str | None = None,
    method: str | None = None,
    locate_impacts: bool = False,
    bound: float = DIVERGENCE_BOUND,
    series: Sequence[str] = (),
    samples_per_period: int = 32,
    progress: Callable[[int], object] | None = None,
    limits: Limits = DEFAULT_LIMITS,
    lanes: bool | None = None,
) -> tuple[xr.Dataset, ...]:
    """Independent sweeps of one model over the same speeds at several loads, run as one: a speed
    takes one step count at every load, so its runs fill a lane-kernel call together where one
    sweep's neighbours would not (the reproduction's two loads: 78 % of the lanes busy, against
    54 % load by load). Every run takes its own speed's step count (as a sweep that keeps series),
    so each Dataset equals `sweep(model, speed, load, ...)`'s at the same settings bit for bit.

    Parameters
    ----------
    loads : sequence of float
        The loads (distinct), one Dataset each, in this order.
    model, speed, transient_periods, record_periods, initial_state, workers, scheduler, method :
        As for `sweep` with direction 'independent'.
    locate_impacts, bound, series, samples_per_period, progress, limits, lanes :
        As for `sweep`. There is no store: a sweep that must resume after it is stopped runs alone
        (`sweep(..., store=PATH)`).

    Returns
    -------
    tuple of xarray.Dataset
        One per load, as `sweep` returns it.

    Examples
    --------
    >>> import modelgen
    >>> spur = modelgen.load_model(model="spur")
    >>> light, heavy = modelgen.sweep_loads(
    ...     spur, [0.8, 0.9, 1.3], [0.1, 0.2], transient_periods=200, record_periods=4, workers=1)
    >>> light.identical(modelgen.sweep(spur, [0.8, 0.9, 1.3], 0.1, transient_periods=200, record_periods=4, workers=1))
    True
    >>> float(heavy.attrs["load"]), light["separation_periods"].values.tolist()
    (0.2, [0, 4, 0])
    """
    plan = RunPlan(transient_periods, record_periods, method, locate_impacts, bound, limits=limits)
    chosen = check_loads("loads", loads, max(int(np.size(loads)), 1), per="sweep")
    if np.ndim(loads) != 1 or len(np.unique(chosen)) != len(chosen):
        raise ParameterError(
            f"loads = {loads!r} is refused: give a sequence of distinct loads, one Dataset each"
        )
    sets = []
    for load in chosen:
        points, X0 = check_sweep(
            speed_points(model, speed, float(load), limits),
            plan,
            "independent",
            initial_state,
            workers,
            scheduler,
        )
        sets.append(points)
    plan = plan.resolved(model)
    outputs = series_outputs(model, series, samples_per_period)
    every = [p for points in sets for p in points]
    width = lane_choice(model, lanes, "independent", plan, every)
    sample = int(samples_per_period) if outputs else 0
    settings = [SweepSettings(points[0].load, "independent", outputs, sample, width) for points in sets]
    _log.info("sweep: %d speeds at %d loads as one, %d lanes per kernel call", len(sets[0]), len(sets), width)

    stride_of = _series_stride(plan, sample)
    try:
        with Executor(model, workers, scheduler) as executor:
            results = run_chains(
                every,
                X0,
                chain_orders("independent", len(every)),
                {},
                plan,
                width,
                stride_of,
                executor,
                progress=progress,
                own_steps=True,
            )
    except KeyboardInterrupt:
        raise Interrupted(
            "sweep_loads interrupted: nothing is saved (a sweep that must resume runs alone, with a store)"
        ) from None
    n, datasets = len(sets[0]), []
    for k, (points, mine) in enumerate(zip(sets, settings)):
        found = {("independent", i): results[("independent", k * n + i)] for i in range(n)}
        speeds = np.array([p.speed for p in points])
        fingerprint = sweep_fingerprint(model, speeds, X0, mine.entries(plan))
        datasets.append(
            build_dataset(points, X0, chain_orders("independent", n), found, plan, mine, fingerprint)
        )
    return tuple(datasets)


def _series_stride(plan: RunPlan, samples: int) -> Callable[[OperatingPoint], int | None]:
    """A point's series stride: every stride-th step kept, about `samples` a mesh period (None: none)."""

    def stride_of(point: OperatingPoint) -> int | None:
        return max(1, plan.steps_at(point) // samples) if samples else None

    return stride_of


def _interrupted(partial: PartialStore | None, total: int, store_path: Path | None) -> Interrupted:
    """What Ctrl-C says: what is saved, and how to resume."""
    if partial is None:
        return Interrupted("sweep interrupted: nothing is saved (give a store to keep the finished speeds)")
    return Interrupted(
        f"sweep interrupted: {partial.saved} of {total} speeds are saved in {partial.root}; "
        f"run the same sweep again with the same store {store_path} to resume from them"
    )
