"""What the sweeps share: their points and arguments checked before any work, the sweep's own
settings (besides its run plan), and the lane width and series outputs they choose."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from modelgen.errors import ParameterError
from modelgen.execute import check_scheduler
from modelgen.fileio import check_output_file
from modelgen.lanes import lane_width
from modelgen.limits import Limits, check_array, check_items, count_text
from modelgen.runtime import Model
from modelgen.runtime.plan import RunPlan
from modelgen.runtime.point import OperatingPoint
from modelgen.simulate import check_size
from modelgen.value_rules import check_integer, check_speeds, check_state, check_workers

DIRECTIONS = ("independent", "up", "down", "both")


@dataclass(frozen=True)
class SweepSettings:
    """What a sweep runs with besides its plan and its points: with the plan, its fingerprint's
    entries and its Dataset's attributes."""

    load: float
    direction: str
    series: tuple[str, ...] = ()  # outputs kept as time series
    samples_per_period: int = 0  # about this many series samples per mesh period (0: no series)
    lanes: int = 1  # trajectories per kernel call (1: speed by speed)

    def entries(self, plan: RunPlan) -> dict[str, Any]:
        """The fingerprint's entries of the plan (resolved) and of these settings, under the names
        a store has always held them by (`torque` for the load, `steps` for the step rule)."""
        return dict(
            plan.fingerprint(),
            torque=self.load,
            direction=self.direction,
            series=list(self.series),
            samples_per_period=self.samples_per_period,
            lanes=self.lanes,
        )


def speed_points(model: Model, speed, load, limits: Limits, chains: int = 1) -> list[OperatingPoint]:
    """The operating points of a sweep's speeds (distinct; ascending), each checked once by
    `Model.at`; their count checked against `limits` before any is made."""
    drive = model.drive
    speeds = check_speeds(f"speed {drive.speed}", speed, f"{drive.speed_description}, {drive.speed_unit}")
    if len(np.unique(speeds)) != len(speeds):
        raise ParameterError(f"speed {drive.speed} is refused: the speeds must be distinct")
    check_items(chains * speeds.size, f"a sweep of {chains} x {count_text(speeds.size)} speeds", limits)
    return [model.at(float(s), load) for s in np.sort(speeds)]


def check_sweep(
    points: Sequence[OperatingPoint],
    plan: RunPlan,
    direction: str,
    initial_state=None,
    workers: int | None = None,
    scheduler: str | None = None,
    store=None,
) -> tuple[list[OperatingPoint], np.ndarray]:
    """The points in ascending speed and the initial state, or a refusal before any work: points of
    one model and one load at distinct speeds, a known direction, a sound worker count, scheduler
    and store, and what the Dataset will hold (and its slowest run) within the plan's limits."""
    points = sorted(points, key=lambda p: p.speed)
    if not points or any(not isinstance(p, OperatingPoint) for p in points):
        raise ParameterError("a sweep needs at least one operating point (Model.at)")
    model, load = points[0].model, points[0].load
    if any(p.model is not model or p.load != load for p in points):
        raise ParameterError("a sweep's points must be of one model at one load (Model.at)")
    if any(a.speed == b.speed for a, b in zip(points, points[1:])):
        raise ParameterError(f"speed {model.drive.speed} is refused: the speeds must be distinct")
    if direction not in DIRECTIONS:
        raise ParameterError(f"direction {direction!r} is unknown: choose one of {', '.join(DIRECTIONS)}")
    check_workers(workers)
    check_scheduler(scheduler)
    if store is not None:
        check_output_file(store, "store")
    X0 = initial_state_of(model, initial_state)
    # what the Dataset will hold, and the longest run (the lowest speed takes the most steps)
    chains, n, limits = 2 if direction == "both" else 1, len(points), plan.limits
    check_items(chains * n, f"a sweep of {chains} x {count_text(n)} speeds", limits)
    check_array(
        chains * n * plan.record_periods * (len(model.state_names) + 1),
        8,
        f"a sweep of {chains} x {n} speeds x {plan.record_periods} recorded periods (its Poincaré points)",
        limits,
    )
    check_size(model, plan.steps_at(points[0]), plan.transient_periods, plan.record_periods, 0, limits)
    return points, X0


def initial_state_of(model: Model, state) -> np.ndarray:
    """Where runs start: zeros for None, else the state checked, shape (n_states,)."""
    if state is None:
        return np.zeros(len(model.state_names))
    return check_state("initial_state", state, model.state_names)


def lane_choice(model: Model, lanes: bool | None, direction: str, plan: RunPlan, points=()) -> int:
    """The lanes a sweep's kernel calls hold (1: one run a call): W independent speeds, or an up
    and a down chain side by side (2) where every speed of the sweep takes one step count, so that
    each chain keeps its own runs bit for bit. Lanes serve RK4 runs (plain or located, with series
    or without); None chooses them wherever they serve."""
    if direction == "both":
        serves = plan.method == "rk4" and len({plan.steps_at(p) for p in points}) == 1
    else:
        serves = direction == "independent" and plan.method == "rk4"
    if lanes and not serves:
        raise ParameterError(
            "lanes=True is refused here: lanes run independent speeds (direction='independent'), or an up "
            "and a down chain side by side (direction='both') whose speeds all take one step count, with "
            "the RK4 kernels (method='rk4')"
        )
    if lanes is False or not serves:
        return 1
    width = lane_width(model)
    return min(width, 2) if direction == "both" else width


def series_outputs(model: Model, series: Sequence[str], samples_per_period: int) -> tuple[str, ...]:
    """The outputs a sweep keeps as time series (checked by name), and their sampling checked."""
    known = (*model.state_names, "mesh_deflection", "mesh_force")
    outputs = (series,) if isinstance(series, str) else tuple(series)
    for name in outputs:
        if name not in known:
            raise ParameterError(f"series output {name!r} is unknown: choose from {', '.join(known)}")
    if outputs:
        check_integer("samples_per_period", samples_per_period, 1)
    return outputs
