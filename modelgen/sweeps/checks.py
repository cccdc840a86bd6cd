"""What the sweeps share: their arguments checked before any work, the settings they ran with,
and the lane width and series outputs they choose."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from modelgen.errors import ParameterError
from modelgen.execute import scheduler_address
from modelgen.fileio import check_output_file
from modelgen.lanes import lane_width
from modelgen.limits import DEFAULT_LIMITS, Limits, check_array, check_items, count_text
from modelgen.runtime import Model
from modelgen.simulate import check_run, check_size, steps_per_period
from modelgen.value_rules import check_bound, check_integer, check_speeds, check_workers

DIRECTIONS = ("independent", "up", "down", "both")


def check_sweep(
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


def sweep_settings(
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


def lane_choice(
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


def series_outputs(model: Model, series: Sequence[str], samples_per_period: int) -> tuple[str, ...]:
    known = (*model.state_names, "mesh_deflection", "mesh_force")
    outputs = (series,) if isinstance(series, str) else tuple(series)
    for name in outputs:
        if name not in known:
            raise ParameterError(f"series output {name!r} is unknown: choose from {', '.join(known)}")
    if outputs:
        check_integer("samples_per_period", samples_per_period, 1)
    return outputs
