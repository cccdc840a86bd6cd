"""Basins of attraction at one speed: a grid (or any set) of initial states, each run through the
lane kernel to its steady state, labelled by the attractor it reaches, with that attractor's motion
class and impact class; the distinct attractors are the Dataset's `attractor` coordinate.

A label is given only to a run that has settled. Each worker tests every run's recorded Poincaré
points (`motion.unsettled`): periodic throughout the record with its minimal period, or with no
difference |x[k+n] - x[k]| still falling, it has settled; a run whose differences at some period
settle only inside the record, or are still falling, has not. Such a run is continued from its
final state, its transient doubled each time (300, 600, 1200, ... periods before the record) up to
`max_transient_periods` (default 2000, or the transient if longer: the face gear needs about 1000
above 6000 rpm); still unsettled there, it is labelled -2, "not settled", and belongs to no
attractor. The Dataset's `transient` says how long each run ran before its record.

Each worker reduces its runs at once (their Poincaré points never travel): a periodic run to its
n points, any other to the mean and spread of its points and its deflection sequence. A periodic
run's period is then the minimal one within `tol` (its n points repeat with a divisor of n to
`tol` of the state's size: one attractor, the grouping's resolution). Runs are grouped as
`coexisting_attractors` groups them: periodic ones by their points (within `tol` of the state's
size), the others by their statistics; each non-periodic group is classified (quasi-periodic,
chaotic) from its first member's deflection sequence, and a group that classification finds still
converging ('transient') is not settled either. Motions are named by `motion.motion_name`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np
import xarray as xr

from modelgen.analysis.impacts import impact_of
from modelgen.analysis.motion import Motion, classify_motion, motion_name, periodic_motion, unsettled
from modelgen.drive_names import drive_aliases
from modelgen.errors import ParameterError
from modelgen.lanes import batch_size, lane_width, run_points
from modelgen.limits import DEFAULT_LIMITS, Limits, check_array, check_items, count_text
from modelgen.runtime import Model
from modelgen.runtime.plan import RunPlan
from modelgen.runtime.point import OperatingPoint
from modelgen.simulate import DIVERGENCE_BOUND, check_size
from modelgen.execute import Executor, check_scheduler
from modelgen.value_rules import check_integer, check_state, check_states, check_tolerance, check_workers

MAX_PERIOD = 16  # periods sought per run (longer ones count as non-periodic)
POINTS = 16  # Poincaré points kept per attractor in the Dataset
LONGEST_TRANSIENT = 2000  # periods: the default cap on a run continued while it has not settled
NOT_SETTLED = -2  # the label of a run still unsettled at the cap (-1: diverged)


def grid_states(
    model: Model,
    grid: Mapping[str, tuple[float, float, int]],
    base=None,
    *,
    limits: Limits = DEFAULT_LIMITS,
) -> tuple[dict, np.ndarray]:
    """The axes ({state name: values}) and the initial states (one per grid point, the first axis
    slowest) of a grid over one or two state coordinates, the other states at `base` (zeros); each
    axis and the grid checked against `limits` before it is built."""
    names = list(model.state_names)
    if not isinstance(grid, Mapping):
        raise ParameterError(f"grid = {grid!r} is refused: give {{state name: (low, high, count)}}")
    if not 1 <= len(grid) <= 2:
        raise ParameterError(f"grid has {len(grid)} axes: give one or two state coordinates")
    axes = {}
    for name, spec in grid.items():
        if name not in names:
            raise ParameterError(
                f"grid axis {name!r} is not a state of {model.name}: its states are {', '.join(names)}"
            )
        try:
            low, high, count = spec
            if isinstance(low, (str, bytes)) or isinstance(high, (str, bytes)):
                raise TypeError("a string is no bound")
            low, high = float(low), float(high)
        except (TypeError, ValueError):
            raise ParameterError(
                f"grid axis {name!r} = {spec!r} is refused: give (low, high, count), two numbers and an integer"
            ) from None
        if not (np.isfinite(low) and np.isfinite(high) and low < high):
            raise ParameterError(f"grid axis {name!r}: low {low!r} must be below high {high!r}, both finite")
        if not isinstance(count, (int, np.integer)) or isinstance(count, bool) or count < 2:
            raise ParameterError(f"grid axis {name!r}: count {count!r} must be an integer >= 2")
        check_array(count, 8, f"grid axis {name!r} of {count_text(count)} points", limits)
        axes[name] = np.linspace(low, high, int(count))
    start = np.zeros(len(names)) if base is None else check_state("base", base, names)
    runs = int(np.prod([len(v) for v in axes.values()], dtype=object))
    check_array(runs * (len(names) + len(axes)), 8, f"a grid of {count_text(runs)} initial states", limits)
    mesh = np.meshgrid(*axes.values(), indexing="ij")
    states = np.repeat(start[None, :], mesh[0].size, axis=0)
    for name, values in zip(axes, mesh):
        states[:, names.index(name)] = values.reshape(-1)
    return axes, states


def _verdict(r, coordinate) -> tuple:
    """(kind, period, signature, rms, sequence, impact) of one run: 'diverged', 'period-n' (its
    last n points), 'not settled', or 'other' (the mean and spread of its points, its sequence)."""
    impact = impact_of(r)
    if r.diverged:
        return ("diverged", None, None, None, None, impact)
    motion = periodic_motion(r.poincare, max_period=MAX_PERIOD)
    if motion is not None and motion.kind == "period-n":
        return ("period-n", motion.period, r.poincare[-motion.period :], r.delta[0], None, impact)
    if unsettled(r.poincare, max_period=MAX_PERIOD) is not None:
        return ("not settled", None, None, r.delta[0], None, impact)
    stats = np.stack([r.poincare.mean(axis=0), r.poincare.std(axis=0)])
    return ("other", None, stats, r.delta[0], r.poincare[:, coordinate], impact)


def next_transient(done: int, record: int, longest: int) -> int | None:
    """The transient of a run's next attempt (periods before its record): double the last, at
    least one record on, at most `longest`; None once no attempt fits."""
    after = min(max(2 * done, done + record), longest)
    return after if after >= done + record else None


@dataclass(frozen=True)
class BasinPart:
    """Some initial states at one point: what a worker needs besides the model and the plan."""

    speed: float
    load: float
    states: np.ndarray  # shape (runs, n_states)
    coordinate: int  # the mesh coordinate's position in the state
    longest: int  # the longest transient a run not yet settled is continued to


def _reduce(model: Model, part: BasinPart, plan: RunPlan) -> list:
    """Worker side: run the states in lanes, continue those not settled (up to `part.longest`
    periods before the record), keep of each what grouping needs and the transient it had."""
    out: list = [None] * len(part.states)
    todo, starts = np.arange(len(part.states)), np.asarray(part.states)
    done = extra = plan.transient_periods
    record, point = plan.record_periods, model.at(part.speed, part.load)
    while True:
        runs = run_points([point] * len(todo), replace(plan, transient_periods=extra), starts)
        for i, r in zip(todo, runs):
            out[i] = (*_verdict(r, part.coordinate), done)
        again = [k for k, i in enumerate(todo) if out[i][0] == "not settled"]
        after = next_transient(done, record, part.longest)
        if not again or after is None:
            return out
        starts = np.array([runs[k].final_state for k in again])
        todo, extra, done = todo[again], after - done - record, after


def _grid_runs(grid) -> int:
    """The grid points a grid asks for, from its counts alone (0 where a count is not an integer:
    grid_states refuses it), so that the work is known before anything is built."""
    try:
        counts = [spec[2] for spec in grid.values()]
    except (AttributeError, TypeError, IndexError, KeyError):
        return 0
    ok = all(isinstance(c, (int, np.integer)) and not isinstance(c, (bool, np.bool_)) for c in counts)
    return int(np.prod([max(int(c), 0) for c in counts], dtype=object)) if ok and counts else 0


def _check_work(point: OperatingPoint, plan: RunPlan, runs: int, longest: int) -> None:
    """Refuse a basin map whose runs (each its own run, reduced and grouped in Python), whose memory
    (per run: its state, its reduced points, a deflection sequence, labels) or whose longest run
    (continued to `longest` periods before its record) exceed the plan's limits, before any grid
    is built or any worker starts."""
    model, limits, record = point.model, plan.limits, plan.record_periods
    n = len(model.state_names)
    check_items(runs, f"a basin map of {count_text(runs)} runs", limits)
    check_array(
        runs * ((MAX_PERIOD + 4) * n + record + 50),
        8,
        f"a basin map of {count_text(runs)} runs (its states, reduced runs and labels)",
        limits,
    )
    transient = max(plan.transient_periods, longest)
    check_size(model, plan.steps_at(point), transient, record, 0, limits)


def _matches(kind, period, signature, rep, scale, tol) -> bool:
    if kind != rep[0] or period != rep[1]:
        return False
    if kind == "diverged":
        return True
    if kind == "period-n":
        d = np.linalg.norm((signature[:, None, :] - rep[2][None, :, :]) / scale, axis=2)
        return bool(d.min(axis=1).max() < tol and d.min(axis=0).max() < tol)
    mean, spread = signature
    other_mean, other_spread = rep[2]
    width = np.maximum(spread, other_spread)
    width[width == 0] = 1.0
    return bool(
        np.all(np.abs(mean - other_mean) < 0.1 * width)
        and np.all(np.abs(spread - other_spread) < 0.2 * width)
    )


@drive_aliases
def basins(
    model: Model,
    speed: float,
    load: float,
    *,
    grid: Mapping[str, tuple[float, float, int]] | None = None,
    initial_states: Sequence | None = None,
    base=None,
    transient_periods: int = 300,
    record_periods: int = 100,
    tol: float = 1e-3,
    workers: int | None = None,
    bound: float = DIVERGENCE_BOUND,
    max_transient_periods: int | None = None,
    limits: Limits = DEFAULT_LIMITS,
    scheduler: str | None = None,
) -> xr.Dataset:
    """The attractor each initial state reaches at one speed, and the distinct attractors.

    Parameters
    ----------
    model, speed, load, transient_periods, record_periods, bound, limits :
        As for `run`.
    grid : mapping, optional
        {state name: (low, high, count)} over one or two state coordinates; the other states at
        `base`.
    base : array_like, shape (n_states,), optional
        The state the grid varies from (zeros by default).
    initial_states : array_like, shape (runs, n_states), optional
        The states to start from instead of a grid.
    tol : float
        Periodic attractors whose points lie within this (relative to the state's size) are one,
        and a period is the minimal one to this.
    workers : int, optional
        Local processes (default all cores).
    max_transient_periods : int, optional
        The longest transient a run not yet settled is continued to (default 2000, or
        `transient_periods` if longer); one still unsettled there is labelled "not settled".
    scheduler : str, optional
        "tcp://host:port" of a Dask scheduler to run on instead of local processes (the same
        tasks, each a whole lane batch; the same numbers bit for bit).

    Returns
    -------
    Dataset
        `basin` (the attractor each initial state reaches: over the grid's axes, or `run`; -1
        where the run diverged, -2 where it had not settled), `motion` (its name, as
        `motion.motion_name`), `impact` and `transient` (the periods run before its record) per
        initial state; per attractor (coordinate `attractor`): `kind` (the motion's name),
        `period`, `share` (its basin's share), `delta_rms`, `points` (up to 16 Poincaré points);
        the initial states as `initial_state`, the states' units as `state_unit`.

    Examples
    --------
    >>> import modelgen
    >>> spur = modelgen.load_model(model="spur")  # in its jump window: in mesh, or losing contact
    >>> ds = modelgen.basins(spur, 0.85, 0.1, grid={"delta": (-2.0, 3.0, 6), "delta_dot": (-1.5, 1.5, 6)},
    ...                      record_periods=16, workers=1)
    >>> ds["basin"].shape, sorted(ds["kind"].values.tolist()), float(ds["share"].sum())
    ((6, 6), ['period-1', 'period-1'], 1.0)
    """
    # every argument is checked before any grid is built or any worker starts
    check_integer("record_periods", record_periods, 2, "(a motion class needs two Poincaré points)")
    plan = RunPlan(transient_periods, record_periods, bound=bound, limits=limits)
    return basins_at(
        model.at(speed, load),
        plan,
        grid=grid,
        initial_states=initial_states,
        base=base,
        tol=tol,
        workers=workers,
        max_transient_periods=max_transient_periods,
        scheduler=scheduler,
    )


def basins_at(
    point: OperatingPoint,
    plan: RunPlan,
    *,
    grid: Mapping[str, tuple[float, float, int]] | None = None,
    initial_states: Sequence | None = None,
    base=None,
    tol: float = 1e-3,
    workers: int | None = None,
    max_transient_periods: int | None = None,
    scheduler: str | None = None,
) -> xr.Dataset:
    """`basins` at an operating point (`Model.at`), as `plan` says (its record at least two periods;
    the lane kernel, RK4: its method None or 'rk4').

    Parameters
    ----------
    point : OperatingPoint
        The speed and load.
    plan : RunPlan
        The transient, record, bound, steps and limits of every run.
    grid, initial_states, base, tol, workers, max_transient_periods, scheduler :
        As for `basins`.

    Returns
    -------
    Dataset
        As `basins` returns it.

    Examples
    --------
    >>> import modelgen
    >>> from modelgen.analysis.basins import basins_at
    >>> spur = modelgen.load_model(model="spur")
    >>> ds = basins_at(spur.at(0.85, 0.1), modelgen.RunPlan(record_periods=16),
    ...                initial_states=[[0.0, 0.0], [1.0, 0.0]], workers=1)
    >>> ds["basin"].values.tolist(), float(ds["share"].sum())
    ([0, 1], 1.0)
    """
    model = point.model
    check_integer("record_periods", plan.record_periods, 2, "(a motion class needs two Poincaré points)")
    if plan.method not in (None, "rk4"):
        raise ParameterError(f"method {plan.method!r} is refused here: basins run in the RK4 lane kernel")
    check_tolerance("tol", tol)
    check_workers(workers)
    check_scheduler(scheduler)
    longest = LONGEST_TRANSIENT if max_transient_periods is None else max_transient_periods
    longest = max(
        check_integer("max_transient_periods", longest, 0, "(periods before the record)"),
        plan.transient_periods,
    )
    if (grid is None) == (initial_states is None):
        raise ParameterError("basins needs a grid or initial_states (one of them)")
    if grid is None and base is not None:
        raise ParameterError("base is refused with initial_states: it is the state a grid varies from")
    if grid is not None:
        _check_work(point, plan, _grid_runs(grid), longest)
        axes, states = grid_states(model, grid, base, limits=plan.limits)
    else:
        axes, states = {}, check_states("initial_states", initial_states, model.state_names, None, "run")
    _check_work(point, plan, len(states), longest)
    coordinate = list(model.state_names).index(model.generated.mesh_coordinate)
    chunk = batch_size(len(states), lane_width(model), workers)
    parts = [slice(k, min(k + chunk, len(states))) for k in range(0, len(states), chunk)]
    tasks = [(BasinPart(point.speed, point.load, states[s], coordinate, longest), plan) for s in parts]
    with Executor(model, workers, scheduler) as executor:
        done = executor.gather(_reduce, tasks)
    reduced = [run for runs in done for run in runs]  # the parts are consecutive, in order
    return _dataset(point, plan, axes, states, reduced, tol, longest)


def minimal_period(points: np.ndarray, scale: np.ndarray, tol: float) -> int:
    """The smallest divisor d of len(points) with each point within `tol` (relative to `scale`, as
    attractors are told apart) of the one d further on: the period at the grouping's resolution."""
    n = len(points)
    for d in range(1, n):
        if n % d == 0:
            gap = np.linalg.norm((np.roll(points, -d, axis=0) - points) / scale, axis=1)
            if gap.max() < tol:
                return d
    return n


def _group(reduced: list, tol: float) -> tuple[np.ndarray, list[tuple], list[Motion]]:
    """The attractor of each reduced run (-1: diverged, -2: not settled), the attractors'
    representatives and their motions; each periodic run taken at its minimal period within tol."""
    finished = [r for r in reduced if r[0] == "period-n"]
    scale = np.max([np.max(np.abs(r[2]), axis=0) for r in finished], axis=0) if finished else None
    if scale is not None:
        scale[scale == 0] = 1.0
    for k, r in enumerate(reduced):  # each periodic run at its minimal period within tol
        if r[0] == "period-n" and (d := minimal_period(r[2], scale, tol)) < r[1]:
            reduced[k] = (r[0], d, r[2][-d:], *r[3:])
    representatives: list[tuple] = []
    labels = np.full(len(reduced), -1)
    for k, (kind, period, signature, rms, sequence, _impact, _transient) in enumerate(reduced):
        if kind == "diverged":
            continue
        if kind == "not settled":
            labels[k] = NOT_SETTLED
            continue
        for a, rep in enumerate(representatives):
            if _matches(kind, period, signature, rep, scale, tol):
                labels[k] = a
                break
        else:
            labels[k] = len(representatives)
            representatives.append((kind, period, signature, rms, sequence))
    motions: list[Motion] = [
        classify_motion(sequence)
        if kind == "other"
        else Motion("period-n", period, None, period, "its points repeat")
        for kind, period, signature, rms, sequence in representatives
    ]
    # a group its classification finds still converging has not settled either: no attractor
    kept = [a for a, m in enumerate(motions) if m.kind != "transient"]
    renumber = np.full(len(representatives) + 2, NOT_SETTLED)
    renumber[np.array(kept, dtype=int)] = np.arange(len(kept))
    renumber[-1] = -1  # renumber[-1]: diverged stays -1; renumber[-2]: not settled stays -2
    labels = renumber[labels]
    representatives = [representatives[a] for a in kept]
    motions = [motions[a] for a in kept]
    return labels, representatives, motions


def _dataset(point: OperatingPoint, plan: RunPlan, axes, states, reduced, tol, longest) -> xr.Dataset:
    model = point.model
    labels, representatives, motions = _group(reduced, tol)
    count = len(representatives)
    n = len(model.state_names)
    points = np.full((count, POINTS, n), np.nan)
    for a, rep in enumerate(representatives):
        if rep[0] == "period-n":
            points[a, : min(rep[1], POINTS)] = rep[2][:POINTS]
    share = np.array([np.mean(labels == a) for a in range(count)])
    impacts = np.array([r[5] for r in reduced])
    names = [motion_name(m) for m in motions]
    motion_of_run = np.array(
        ["diverged" if lab == -1 else "not settled" if lab == NOT_SETTLED else names[lab] for lab in labels]
    )
    transients = np.array([r[6] for r in reduced], dtype=np.int32)
    shape = tuple(len(v) for v in axes.values()) or (len(reduced),)
    dims = tuple(axes) or ("run",)
    data = {
        "basin": (dims, labels.reshape(shape)),
        "motion": (dims, motion_of_run.reshape(shape)),
        "impact": (dims, impacts.reshape(shape)),
        "transient": (dims, transients.reshape(shape)),
        "initial_state": ((*dims, "state"), states.reshape(*shape, n)),
        "kind": ("attractor", np.array(names, dtype=str)),
        "period": ("attractor", np.array([m.period or 0 for m in motions], dtype=np.int32)),
        "share": ("attractor", share),
        "delta_rms": ("attractor", np.array([rep[3] for rep in representatives], dtype=float)),
        "points": (("attractor", "point", "state"), points),
    }
    coords = {
        **axes,
        "attractor": np.arange(count),
        "state": list(model.state_names),
        "state_unit": ("state", list(model.generated.state_units)),
        "point": np.arange(POINTS),
    }
    ds = xr.Dataset(data, coords=coords)
    for name in axes:
        ds[name].attrs["units"] = model.generated.state_units[list(model.state_names).index(name)]
    ds["basin"].attrs["long_name"] = (
        "the attractor each initial state reaches (-1: diverged, -2: not settled at the longest transient)"
    )
    ds["motion"].attrs["long_name"] = (
        "the motion each initial state reaches (modelgen.analysis.motion.motion_name)"
    )
    ds["transient"].attrs.update(
        long_name="mesh periods run before the recorded ones (continued while not settled)", units="periods"
    )
    ds["period"].attrs["long_name"] = "period in mesh periods (0: not periodic)"
    ds["points"].attrs["long_name"] = (
        "Poincare points of each attractor (periodic ones; NaN beyond its period)"
    )
    ds.attrs.update(
        title=f"modelgen basins of attraction of {model.generated.title}",
        model=model.name,
        case=str(model.case),
        speed=point.speed,
        speed_parameter=model.drive.speed,
        speed_unit=model.drive.speed_unit,
        load=point.load,
        load_parameter=model.drive.load,
        load_unit=model.drive.load_unit,
        transient_periods=plan.transient_periods,
        max_transient_periods=int(longest),
        record_periods=plan.record_periods,
        tol=float(tol),
        lanes=lane_width(model),
        model_input_hash=model.generated.input_hash,
    )
    return ds
