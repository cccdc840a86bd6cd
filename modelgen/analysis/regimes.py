"""Speed x load regime charts: where in load and speed the drive stops being linear. Each load is
an up (or down) chain of speeds, each speed starting from the previous one's final state (Sect.
3.3); the loads are the lanes of one lane-kernel call per speed, so a chart of L loads costs about
L / W sweeps. Every chain equals `sweep(model, speeds, load, direction=...)` bit for bit (the same
steps per speed: lanes of one call share a speed).

Each run is reduced where it ran: its motion class (`classify_motion` of its Poincaré points, named
by `motion_name`: period-1, period-2, ..., transient, quasi-periodic, chaotic), its impact class and
the rms of the mesh deflection.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import xarray as xr

from modelgen.analysis.impacts import impact_of
from modelgen.analysis.motion import classify_motion, motion_name
from modelgen.errors import ParameterError
from modelgen.lanes import chain_points, lane_width, speed_note
from modelgen.runtime import Model
from modelgen.runtime.plan import RunPlan
from modelgen.runtime.point import OperatingPoint
from modelgen.limits import DEFAULT_LIMITS, Limits, check_array, check_items, count_text
from modelgen.simulate import DIVERGENCE_BOUND, check_size
from modelgen.execute import Executor, check_scheduler
from modelgen.value_rules import check_integer, check_speeds, check_state, check_workers, real_array

DIRECTIONS = ("up", "down")
# the chart's load dimension: not "load", which `Dataset.load` (a method) shadows as an attribute
LOAD = "load_value"


def _reduced(r) -> tuple[str, int, str, float]:
    """(motion, period, impact, rms of delta) of one run, where it ran."""
    if r.diverged:
        return "diverged", 0, impact_of(r), np.nan
    motion = classify_motion(r.poincare)
    return motion_name(motion), motion.period or 0, impact_of(r), r.delta[0]


@dataclass(frozen=True)
class LoadGroup:
    """Some loads' chains over the speeds: what a worker needs besides the model and the plan."""

    speeds: tuple[float, ...]  # in the chains' order
    loads: np.ndarray  # shape (loads,)
    start: np.ndarray  # shape (n_states,): where every chain starts


def _chains(model: Model, group: LoadGroup, plan: RunPlan):
    """Worker side: the chains of these loads over the speeds (in order), reduced run by run."""
    starts = np.repeat(np.asarray(group.start, dtype=float)[None, :], len(group.loads), axis=0)
    points = [[model.at(s, float(q)) for q in group.loads] for s in group.speeds]
    rows = chain_points(points, plan, starts, reduce=_reduced)
    kind, period, impact, rms = (np.array([[run[f] for run in row] for row in rows]) for f in range(4))
    return kind.astype(object), period.astype(np.int32), impact.astype(object), rms.astype(float)


def _check_work(model: Model, speeds: int, loads: int, plan: RunPlan, slowest_steps: int) -> None:
    """Refuse a chart whose cells (each a run, reduced in Python), whose tables (per cell: two
    object and two string entries, a period and an rms), whose lanes' Poincaré points or whose
    slowest run exceed the plan's limits, before anything is allocated or any worker starts."""
    limits, record = plan.limits, plan.record_periods
    cells = loads * speeds
    what = f"a regime chart of {count_text(loads)} loads x {count_text(speeds)} speeds"
    check_items(cells, what, limits)
    check_array(cells, 400, f"{what} (its motion, period, impact and rms per cell)", limits)
    n = len(model.state_names)
    check_array(loads * (record + 2) * n, 8, f"{what} (its lanes' Poincaré points)", limits)
    check_size(model, slowest_steps, plan.transient_periods, record, 0, limits)


def regime_chart(
    model: Model,
    speeds: Sequence[float],
    loads: Sequence[float],
    *,
    direction: str = "up",
    transient_periods: int = 300,
    record_periods: int = 100,
    initial_state=None,
    workers: int | None = None,
    bound: float = DIVERGENCE_BOUND,
    locate_impacts: bool = False,
    limits: Limits = DEFAULT_LIMITS,
    scheduler: str | None = None,
) -> xr.Dataset:
    """Motion class, impact class and rms of the mesh deflection over (load, speed).

    Parameters
    ----------
    model, transient_periods, record_periods, bound, limits :
        As for `run` (the limits reach every run, in whichever worker it runs).
    speeds : sequence of float
        The speeds (distinct; each chain runs them ascending for 'up', descending for 'down').
    loads : sequence of float
        The loads, each a chain in its own lane.
    direction : {'up', 'down'}
        The order of each chain.
    initial_state : array_like, shape (n_states,), optional
        Where every chain starts (zeros by default).
    workers : int, optional
        Local processes (default all cores): the loads are split between them.
    locate_impacts : bool
        Split the steps that cross +-B, as `run(..., locate_impacts=True)` (the located lane kernel).
    scheduler : str, optional
        "tcp://host:port" of a Dask scheduler to run on instead of local processes (the same
        tasks, each a whole lane batch; the same numbers bit for bit).

    Returns
    -------
    Dataset
        `motion` ('period-1', 'period-2', ..., 'transient', 'quasi-periodic', 'chaotic', 'diverged':
        `motion.motion_name`), `period`,
        `impact` and `delta_rms` over (load_value, speed), speeds ascending. The load coordinate is
        `load_value` (`ds.load_value` or `ds["load_value"]`; its attributes name the model's load):
        `ds.load` is xarray's method, and `ds["load"]` raises KeyError.

    Examples
    --------
    >>> import modelgen
    >>> spur = modelgen.load_model(model="spur")
    >>> ds = modelgen.regime_chart(spur, [0.5, 0.9, 1.3], [0.05, 0.1], record_periods=16, workers=1)
    >>> ds["motion"].shape, ds["impact"].values[0].tolist()  # the lighter load separates at resonance
    ((2, 3), ['no impact', 'single-sided impact', 'no impact'])
    >>> ds["motion"].dims, ds.load_value.values.tolist()
    (('load_value', 'speed'), [0.05, 0.1])
    """
    if direction not in DIRECTIONS:
        raise ParameterError(f"direction {direction!r} is refused: a regime chart runs chains 'up' or 'down'")
    # every argument is checked before any worker starts (a motion class needs two Poincaré points)
    check_integer("record_periods", record_periods, 2, "(a motion class needs two Poincaré points)")
    plan = RunPlan(transient_periods, record_periods, None, locate_impacts, bound, limits=limits)
    check_workers(workers)
    check_scheduler(scheduler)
    speeds = np.sort(check_speeds("speeds", speeds, speed_note(model)))
    loads = real_array("loads", loads, "a finite number or a flat sequence of them")
    if loads.ndim > 1 or loads.size < 1:
        raise ParameterError(f"loads has shape {loads.shape}: a regime chart needs a flat sequence of loads")
    loads = loads.reshape(-1)
    if len(np.unique(speeds)) != len(speeds):
        raise ParameterError("speeds are refused: they must be distinct")
    _check_work(
        model, len(speeds), len(loads), plan, plan.steps_at(model.at(float(speeds[0]), float(loads[0])))
    )
    if len(np.unique(loads)) != len(loads):
        raise ParameterError("loads are refused: they must be distinct (each is a row of the chart)")
    rows = [[model.at(float(s), float(q)) for s in speeds] for q in loads]
    return regime_chart_points(
        rows, plan, direction=direction, initial_state=initial_state, workers=workers, scheduler=scheduler
    )


def _grid_of(rows: Sequence[Sequence[OperatingPoint]]) -> tuple[Model, np.ndarray, np.ndarray]:
    """The model, the ascending speeds and the loads of a chart's points, or a refusal: one model,
    each row one load, each column one speed, speeds and loads distinct."""
    rows = [list(row) for row in rows]
    if not rows or not rows[0] or any(len(row) != len(rows[0]) for row in rows):
        raise ParameterError(
            "a regime chart's points must be rows (one per load) of equal length (one per speed)"
        )
    if any(not isinstance(p, OperatingPoint) for row in rows for p in row):
        raise ParameterError("a regime chart's points must be operating points (Model.at)")
    model = rows[0][0].model
    speed = np.array([[p.speed for p in row] for row in rows])
    load = np.array([[p.load for p in row] for row in rows])
    if any(p.model is not model for row in rows for p in row):
        raise ParameterError("a regime chart's points must be of one model")
    if not (np.all(speed == speed[0]) and np.all(load == load[:, :1])):
        raise ParameterError("a regime chart's points must share each row's load and each column's speed")
    speeds, loads = speed[0], load[:, 0]
    if len(np.unique(speeds)) != len(speeds):
        raise ParameterError("speeds are refused: they must be distinct")
    if len(np.unique(loads)) != len(loads):
        raise ParameterError("loads are refused: they must be distinct (each is a row of the chart)")
    if np.any(np.diff(speeds) < 0):
        raise ParameterError("a regime chart's speeds must ascend along each row")
    return model, speeds, loads


def regime_chart_points(
    rows: Sequence[Sequence[OperatingPoint]],
    plan: RunPlan,
    *,
    direction: str = "up",
    initial_state=None,
    workers: int | None = None,
    scheduler: str | None = None,
) -> xr.Dataset:
    """`regime_chart` over a grid of operating points (`Model.at`), as `plan` says: `rows[i][j]` at
    load i and speed j (speeds ascending along each row); the record at least two periods, the
    lane kernel (its method None or 'rk4').

    Parameters
    ----------
    rows : sequence of sequence of OperatingPoint
        One row per load, one point per speed.
    plan : RunPlan
        The transient, record, bound, located impacts and limits of every run.
    direction, initial_state, workers, scheduler :
        As for `regime_chart`.

    Returns
    -------
    Dataset
        As `regime_chart` returns it.

    Examples
    --------
    >>> import modelgen
    >>> from modelgen.analysis.regimes import regime_chart_points
    >>> spur = modelgen.load_model(model="spur")
    >>> rows = [[spur.at(s, q) for s in (0.5, 0.9, 1.3)] for q in (0.05, 0.1)]
    >>> ds = regime_chart_points(rows, modelgen.RunPlan(record_periods=16), workers=1)
    >>> ds["impact"].values[0].tolist()
    ['no impact', 'single-sided impact', 'no impact']
    """
    if direction not in DIRECTIONS:
        raise ParameterError(f"direction {direction!r} is refused: a regime chart runs chains 'up' or 'down'")
    check_integer("record_periods", plan.record_periods, 2, "(a motion class needs two Poincaré points)")
    if plan.method not in (None, "rk4"):
        raise ParameterError(
            f"method {plan.method!r} is refused here: a regime chart runs the RK4 lane kernel"
        )
    check_workers(workers)
    check_scheduler(scheduler)
    model, speeds, loads = _grid_of(rows)
    _check_work(model, len(speeds), len(loads), plan, plan.steps_at(rows[0][0]))
    start = (
        np.zeros(len(model.state_names))
        if initial_state is None
        else check_state("initial_state", initial_state, model.state_names)
    )
    order = speeds if direction == "up" else speeds[::-1]
    width = lane_width(model)
    cores = workers or os.cpu_count() or 1
    # loads in groups of whole lane batches, about one group per core
    per_group = width * max(1, int(np.ceil(len(loads) / (width * cores))))
    groups = [slice(k, min(k + per_group, len(loads))) for k in range(0, len(loads), per_group)]
    kind = np.empty((len(loads), len(speeds)), dtype=object)
    period = np.zeros((len(loads), len(speeds)), dtype=np.int32)
    impact = np.empty((len(loads), len(speeds)), dtype=object)
    rms = np.full((len(loads), len(speeds)), np.nan)
    tasks = [(LoadGroup(tuple(order.tolist()), loads[g], start), plan) for g in groups]
    with Executor(model, workers, scheduler) as executor:
        done = executor.gather(_chains, tasks)
    for g, (k, p, i, r) in zip(groups, done):
        if direction == "down":  # back to ascending speeds
            k, p, i, r = k[:, ::-1], p[:, ::-1], i[:, ::-1], r[:, ::-1]
        kind[g], period[g], impact[g], rms[g] = k, p, i, r
    drive = model.drive
    ds = xr.Dataset(
        {
            "motion": ((LOAD, "speed"), kind.astype(str)),
            "period": ((LOAD, "speed"), period),
            "impact": ((LOAD, "speed"), impact.astype(str)),
            "delta_rms": ((LOAD, "speed"), rms),
        },
        coords={LOAD: loads, "speed": speeds},
    )
    ds["speed"].attrs.update(long_name=drive.speed_description, units=drive.speed_unit)
    ds[LOAD].attrs.update(long_name=f"load {drive.load}", units=drive.load_unit)
    ds["delta_rms"].attrs.update(
        long_name=f"rms of the mesh deflection {model.generated.mesh_coordinate}",
        units=model.generated.mesh_unit,
    )
    ds["period"].attrs["long_name"] = "period of a periodic motion, in mesh periods (0: not periodic)"
    ds.attrs.update(
        title=f"modelgen regime chart of {model.generated.title}",
        model=model.name,
        case=str(model.case),
        direction=direction,
        locate_impacts=int(plan.locate_impacts),
        transient_periods=plan.transient_periods,
        record_periods=plan.record_periods,
        speed_parameter=drive.speed,
        speed_unit=drive.speed_unit,
        load_parameter=drive.load,
        load_unit=drive.load_unit,
        lanes=width,
        model_input_hash=model.generated.input_hash,
    )
    return ds
