"""A sweep's speeds as tasks: every chain's speeds in order, lane batches of independent speeds.

`run_chains` runs what is not done yet through an `Executor` (`modelgen.execute`): a continued
chain's speed starts from its predecessor's final state; independent speeds run one task each, or
W neighbours at a time through the lane kernel.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from modelgen.execute import Executor
from modelgen.lanes import run_lanes
from modelgen.limits import DEFAULT_LIMITS, Limits
from modelgen.runtime import Model
from modelgen.simulate import RunResult, run, steps_per_period


@dataclass(frozen=True)
class Task:
    """One speed of one chain: what a worker needs besides the model."""

    chain: str  # "independent", "up" or "down"
    index: int  # position in the ascending rpm array
    rpm: float
    initial_state: tuple[float, ...]


def _run_task(
    model: Model,
    task: Task,
    torque: float,
    transient: int,
    record: int,
    method: str,
    bound: float,
    samples_per_period: int,
    locate_impacts: bool = False,
    limits: Limits = DEFAULT_LIMITS,
) -> RunResult:
    """Worker side: one speed of a chain (`run`), its series sampled about `samples_per_period` times a period."""
    stride = max(1, steps_per_period(model, task.rpm) // samples_per_period) if samples_per_period else None
    return run(
        model,
        task.rpm,
        torque,
        transient_periods=transient,
        record_periods=record,
        initial_state=np.array(task.initial_state),
        method=method,
        bound=bound,
        series_stride=stride,
        locate_impacts=locate_impacts,
        limits=limits,
    )


def _run_batch(
    model: Model,
    tasks: tuple[Task, ...],
    steps: int,
    torque: float,
    transient: int,
    record: int,
    bound: float,
    locate_impacts: bool = False,
    limits: Limits = DEFAULT_LIMITS,
) -> list[RunResult]:
    """Independent speeds W at a time through the lane kernel, with one step count (the largest of
    their fixed batch's, so that each still meets the step rule)."""
    return run_lanes(
        model,
        [t.rpm for t in tasks],
        torque,
        transient_periods=transient,
        record_periods=record,
        initial_states=np.array([t.initial_state for t in tasks]),
        steps=steps,
        bound=bound,
        locate_impacts=locate_impacts,
        limits=limits,
    )


def lane_batches(speeds, width: int, steps_of) -> list[tuple[list[int], int]]:
    """The independent speeds (ascending) cut into fixed batches of `width` neighbours, each with its
    step count: fixed by index, so that a resumed sweep runs every speed with the same steps."""
    out = []
    for first in range(0, len(speeds), width):
        indices = list(range(first, min(first + width, len(speeds))))
        out.append((indices, max(steps_of(float(speeds[i])) for i in indices)))
    return out


def chain_orders(direction: str, n: int) -> dict[str, list[int]]:
    """The order speeds run in, per chain (indices into the ascending speeds)."""
    up, down = list(range(n)), list(range(n - 1, -1, -1))
    return {
        "independent": {"independent": up},
        "up": {"up": up},
        "down": {"down": down},
        "both": {"up": up, "down": down},
    }[direction]


def run_chains(
    speeds, X0, chains, done, settings, executor: Executor, partial, progress, limits=DEFAULT_LIMITS
):
    """Run what is not done: every chain's speeds in order, each from its predecessor's final state.
    `limits` reach every run, in whichever worker it runs (they are not in `settings`: they do not
    change a result, so a sweep resumed with other limits uses the speeds already stored)."""
    results = dict(done)
    continued = {name: name != "independent" for name in chains}
    # per chain: the next position to run and the state it starts from
    cursor: dict[str, int] = {}
    carried: dict[str, np.ndarray] = {}
    for name, order in chains.items():
        position = 0
        state = X0
        while position < len(order) and (name, order[position]) in done:
            r = done[(name, order[position])]
            if continued[name] and not r.diverged:
                state = r.final_state
            position += 1
        cursor[name], carried[name] = position, state

    def pending_tasks(name: str):
        order = chains[name]
        if not continued[name]:
            return [Task(name, i, float(speeds[i]), tuple(X0)) for i in order if (name, i) not in results]
        if cursor[name] >= len(order):
            return []
        i = order[cursor[name]]
        return [Task(name, i, float(speeds[i]), tuple(carried[name]))]

    args = (
        settings["torque"],
        settings["transient_periods"],
        settings["record_periods"],
        settings["method"],
        settings["bound"],
        settings["samples_per_period"],
        settings["locate_impacts"],
        limits,
    )
    in_flight = {}
    width = settings.get("lanes", 1)
    # independent speeds: slowest (lowest rpm, most steps per period) first, for balance; with
    # lanes, W neighbouring speeds per task
    for name in chains:
        pending = pending_tasks(name)
        if width > 1 and not continued[name]:
            by_index = {t.index: t for t in pending}
            for indices, steps in lane_batches(
                speeds, width, functools.partial(steps_per_period, executor.model)
            ):
                batch = tuple(by_index[i] for i in indices if i in by_index)
                if batch:
                    lane_args = (steps, args[0], args[1], args[2], args[4], args[6], limits)
                    in_flight[executor.submit(_run_batch, (batch, *lane_args))] = batch
            continue
        for task in pending:
            in_flight[executor.submit(_run_task, (task, *args))] = task
    while in_flight:
        finished = executor.wait(list(in_flight))
        for future in finished:
            task = in_flight.pop(future)
            if isinstance(task, tuple):  # a batch of lanes
                for one, result in zip(task, future.result()):
                    results[(one.chain, one.index)] = result
                    if partial is not None:
                        partial.save(one, result)
                if progress:
                    progress(len(task))
                continue
            result = future.result()
            results[(task.chain, task.index)] = result
            if partial is not None:
                partial.save(task, result)
            if progress:
                progress(1)
            if continued[task.chain]:
                if not result.diverged:
                    carried[task.chain] = result.final_state
                cursor[task.chain] += 1
                for nxt in pending_tasks(task.chain):
                    in_flight[executor.submit(_run_task, (nxt, *args))] = nxt
    return results
