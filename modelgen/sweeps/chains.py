"""A sweep's speeds as tasks: every chain's speeds in order, lane batches of independent speeds.

`run_chains` runs what is not done yet through an `Executor` (`modelgen.execute`): a continued
chain's speed starts from its predecessor's final state; independent speeds run one task each, or
W neighbours at a time through the lane kernel; an up and a down chain whose speeds take one step
count run side by side, each chain's next speed a lane of one task. A worker receives its task (or
batch) and the sweep's `RunPlan`, nothing else.
"""

from __future__ import annotations


from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

import numpy as np

from modelgen.execute import Executor
from modelgen.lanes import run_points
from modelgen.runtime import Model
from modelgen.runtime.plan import RunPlan
from modelgen.runtime.point import OperatingPoint
from modelgen.simulate import RunResult, run_point


@dataclass(frozen=True)
class Task:
    """One speed of one chain: what a worker needs besides the model and the plan."""

    chain: str  # "independent", "up" or "down"
    index: int  # position in the ascending speeds
    speed: float
    load: float
    initial_state: tuple[float, ...]
    series_stride: int | None = None  # keep every n-th sample as a series (None: none)


def _run_task(model: Model, task: Task, plan: RunPlan) -> RunResult:
    """Worker side: one speed of a chain, as the plan says."""
    point = model.at(task.speed, task.load)
    return run_point(point, plan, np.array(task.initial_state), task.series_stride)


def _run_batch(model: Model, tasks: tuple[Task, ...], plan: RunPlan) -> list[RunResult]:
    """Worker side: independent speeds W at a time through the lane kernel, with the plan's one
    step count (`lane_batches`) and the tasks' one series stride."""
    points = [model.at(t.speed, t.load) for t in tasks]
    return run_points(
        points, plan, np.array([t.initial_state for t in tasks]), series_stride=tasks[0].series_stride
    )


def lane_batches(
    points: Sequence[OperatingPoint], width: int, plan: RunPlan, equal_steps: bool = False
) -> list[tuple[list[int], int]]:
    """The independent points cut into fixed batches of up to `width`, each with its step count:
    fixed by index, so that a resumed sweep runs every speed with the same steps. Without
    `equal_steps`, batches of `width` neighbours take the largest step count of their speeds (so
    that each still meets the step rule); with it (a sweep that keeps series, or several sweeps run
    as one), a batch holds points of one step count only, wherever they are in `points` (in the
    order of their first, so the slowest first), so that every point runs with its own count and
    equals a speed-by-speed run bit for bit."""
    steps = [plan.steps_at(p) for p in points]
    out = []
    if not equal_steps:
        for first in range(0, len(points), width):
            indices = list(range(first, min(first + width, len(points))))
            out.append((indices, max(steps[i] for i in indices)))
        return out
    groups: dict[int, list[int]] = {}
    for i, count in enumerate(steps):
        groups.setdefault(count, []).append(i)  # a dict keeps the order of each count's first point
    for count, group in groups.items():
        out += [(group[k : k + width], count) for k in range(0, len(group), width)]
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


def _resume_points(chains: dict, done: dict, X0: np.ndarray) -> tuple[dict[str, int], dict[str, np.ndarray]]:
    """Per chain, the next position to run and the state it starts from, after what is done."""
    cursor: dict[str, int] = {}
    carried: dict[str, np.ndarray] = {}
    for name, order in chains.items():
        position, state = 0, X0
        while position < len(order) and (name, order[position]) in done:
            r = done[(name, order[position])]
            if name != "independent" and not r.diverged:
                state = r.final_state
            position += 1
        cursor[name], carried[name] = position, state
    return cursor, carried


def run_chains(
    points: Sequence[OperatingPoint],
    X0: np.ndarray,
    chains: dict[str, list[int]],
    done: dict,
    plan: RunPlan,
    lanes: int,
    stride_of: Callable[[OperatingPoint], int | None],
    executor: Executor,
    partial=None,
    progress=None,
    own_steps: bool = False,
) -> dict[tuple[str, int], RunResult]:
    """Run what is not done: every chain's speeds in order, each from its predecessor's final state;
    independent ones `lanes` neighbours per task where lanes > 1, and an up and a down chain side by
    side as two lanes of one task where lanes > 1 (their speeds share one step count: `lane_choice`).
    The plan's limits reach every run, in whichever worker it runs (they change no result, so a
    sweep resumed with other limits uses the speeds already stored). With `own_steps`, every
    independent point runs with its own step count even without series (`lane_batches`)."""
    results = dict(done)
    cursor, carried = _resume_points(chains, done, X0)
    paired = lanes > 1 and set(chains) == {"up", "down"}

    def task(name: str, i: int, state) -> Task:
        p = points[i]
        return Task(name, i, p.speed, p.load, tuple(state), stride_of(p))

    def pending_tasks(name: str) -> list[Task]:
        order = chains[name]
        if name == "independent":
            return [task(name, i, X0) for i in order if (name, i) not in results]
        if cursor[name] >= len(order):
            return []
        return [task(name, order[cursor[name]], carried[name])]

    def submit(ran: Task | tuple[Task, ...]) -> None:
        if isinstance(ran, tuple):
            in_flight[executor.submit(_run_batch, (ran, plan))] = ran
        else:
            in_flight[executor.submit(_run_task, (ran, plan))] = ran

    def submit_pair() -> None:  # each chain's next speed, two lanes of one call (or the one left)
        pair = tuple(t for name in chains for t in pending_tasks(name))
        if pair:
            submit(pair if len(pair) > 1 else pair[0])

    in_flight: dict = {}
    if paired:
        submit_pair()
    elif lanes > 1 and "independent" in chains:  # W neighbouring speeds per task, the slowest first
        pending = {t.index: t for t in pending_tasks("independent")}
        series = own_steps or any(t.series_stride is not None for t in pending.values())
        for indices, steps in lane_batches(points, lanes, plan, equal_steps=series):
            batch = tuple(pending[i] for i in indices if i in pending)
            if series and len(batch) == 1:  # a point whose step count no other shares
                submit(batch[0])
            elif batch:
                in_flight[executor.submit(_run_batch, (batch, replace(plan, steps=steps)))] = batch
    else:  # each chain's first speed, or every independent speed (ascending: the slowest first)
        for name in chains:
            for t in pending_tasks(name):
                submit(t)
    while in_flight:
        for future in executor.wait(list(in_flight)):
            ran = in_flight.pop(future)
            batch = ran if isinstance(ran, tuple) else (ran,)
            found = future.result()
            found = found if isinstance(ran, tuple) else [found]
            for one, result in zip(batch, found):
                results[(one.chain, one.index)] = result
                if partial is not None:
                    partial.save(one, result)
                if one.chain == "independent":
                    continue
                if not result.diverged:
                    carried[one.chain] = result.final_state
                cursor[one.chain] += 1
            if progress:
                progress(len(batch))
            if paired:
                submit_pair()
            elif not isinstance(ran, tuple) and ran.chain != "independent":
                for nxt in pending_tasks(ran.chain):
                    submit(nxt)
    return results
