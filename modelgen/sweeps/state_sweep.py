"""One speed from many initial states, run like the speeds of an independent sweep (in lanes):
`sweep_states_at(point, initial_states, plan, ...)`, and `sweep_states` its keyword form."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

from modelgen.drive_names import drive_aliases
from modelgen.execute import Executor
from modelgen.lanes import batch_size
from modelgen.limits import DEFAULT_LIMITS, Limits, check_items, count_text
from modelgen.runtime import Model
from modelgen.runtime.plan import RunPlan
from modelgen.runtime.point import OperatingPoint
from modelgen.simulate import DIVERGENCE_BOUND, RunResult, check_size
from modelgen.sweeps.chains import Task, _run_batch, _run_task
from modelgen.sweeps.checks import lane_choice
from modelgen.value_rules import check_states, check_workers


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
    initial_states : array_like, shape (runs, n_states)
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
    plan = RunPlan(transient_periods, record_periods, method, locate_impacts, bound, limits=limits)
    return sweep_states_at(model.at(speed, load), initial_states, plan, workers=workers, scheduler=scheduler)


def sweep_states_at(
    point: OperatingPoint,
    initial_states: Sequence,
    plan: RunPlan,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
) -> list[RunResult]:
    """`sweep_states` at an operating point (`Model.at`), as `plan` says.

    Parameters
    ----------
    point : OperatingPoint
        The speed and load.
    initial_states : array_like, shape (runs, n_states)
        The states to start from, in `model.state_names` order.
    plan : RunPlan
        The periods, method, bound, steps and limits of every run.
    workers, scheduler :
        As for `sweep`.

    Returns
    -------
    list of RunResult
        In the order of `initial_states`.

    Examples
    --------
    >>> import modelgen
    >>> from modelgen.sweeps import sweep_states_at
    >>> spur = modelgen.load_model(model="spur")
    >>> runs = sweep_states_at(spur.at(0.85, 0.1), [[0.0, 0.0], [1.0, 0.0]], modelgen.RunPlan(), workers=1)
    >>> [r.separation_periods for r in runs]
    [100, 0]
    """
    model = point.model
    plan = plan.resolved(model)
    if hasattr(initial_states, "__len__"):  # the states are checked one by one in Python
        check_items(len(initial_states), f"{count_text(len(initial_states))} initial states", plan.limits)
    states = check_states("initial_states", initial_states, model.state_names, None, "run")
    check_workers(workers)
    steps = plan.steps_at(point)
    check_size(model, steps, plan.transient_periods, plan.record_periods, 0, plan.limits)
    results: dict[int, RunResult] = {}
    tasks = [Task("independent", i, point.speed, point.load, tuple(x)) for i, x in enumerate(states)]
    width = lane_choice(model, None, "independent", plan)
    with Executor(model, workers, scheduler) as executor:
        if width > 1:  # one speed: the lanes share its steps, each equals its scalar run bit for bit
            batch_plan = replace(plan, steps=steps)
            chunk = batch_size(len(tasks), width, workers)
            in_flight = {
                executor.submit(_run_batch, (tuple(tasks[k : k + chunk]), batch_plan)): tuple(
                    range(k, min(k + chunk, len(tasks)))
                )
                for k in range(0, len(tasks), chunk)
            }
        else:
            in_flight = {executor.submit(_run_task, (task, plan)): (task.index,) for task in tasks}
        while in_flight:
            for future in executor.wait(list(in_flight)):
                indices = in_flight.pop(future)
                found = future.result()
                for i, result in zip(indices, found if isinstance(found, list) else [found]):
                    results[i] = result
    return [results[i] for i in range(len(states))]
