"""Basins of attraction at one speed: a grid (or any set) of initial states, each run through the
lane kernel to its steady state, labelled by the attractor it reaches, with that attractor's motion
class and impact class; the distinct attractors are the Dataset's `attractor` coordinate.

Each worker reduces its runs at once (their Poincaré points never travel): a periodic run to its
n points, any other to the mean and spread of its points and its deflection sequence. Runs are then
grouped as `coexisting_attractors` groups them: periodic ones by their points (within `tol` of the
state's size), the others by their statistics; each non-periodic group is classified (quasi-periodic,
chaotic, transient) from its first member's deflection sequence.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import xarray as xr

from modelgen.analysis.impacts import impact_of
from modelgen.analysis.motion import Motion, classify_motion, periodic_motion
from modelgen.drive_names import drive_aliases
from modelgen.errors import ParameterError
from modelgen.lanes import batch_size, lane_width, run_lanes
from modelgen.limits import DEFAULT_LIMITS, Limits, check_array, check_items, count_text
from modelgen.runtime import Model
from modelgen.simulate import DIVERGENCE_BOUND, check_run, check_size, steps_per_period
from modelgen.sweeps.execute import Executor
from modelgen.value_rules import (
    check_bound,
    check_integer,
    check_state,
    check_states,
    check_tolerance,
    check_workers,
)

MAX_PERIOD = 16  # periods sought per run (longer ones count as non-periodic)
POINTS = 16  # Poincaré points kept per attractor in the Dataset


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


def _reduce(model: Model, speed, load, states, transient, record, bound, coordinate, limits=DEFAULT_LIMITS):
    """Worker side: run the states in lanes, keep of each what grouping needs."""
    out = []
    for r in run_lanes(
        model,
        [speed] * len(states),
        load,
        initial_states=states,
        transient_periods=transient,
        record_periods=record,
        bound=bound,
        limits=limits,
    ):
        impact = impact_of(r)
        if r.diverged:
            out.append(("diverged", None, None, None, None, impact))
            continue
        motion = periodic_motion(r.poincare, max_period=MAX_PERIOD)
        if motion is not None and motion.kind == "period-n":
            out.append(("period-n", motion.period, r.poincare[-motion.period :], r.delta[0], None, impact))
        else:
            stats = np.stack([r.poincare.mean(axis=0), r.poincare.std(axis=0)])
            out.append(("other", None, stats, r.delta[0], r.poincare[:, coordinate], impact))
    return out


def _grid_runs(grid) -> int:
    """The grid points a grid asks for, from its counts alone (0 where a count is not an integer:
    grid_states refuses it), so that the work is known before anything is built."""
    try:
        counts = [spec[2] for spec in grid.values()]
    except (AttributeError, TypeError, IndexError, KeyError):
        return 0
    ok = all(isinstance(c, (int, np.integer)) and not isinstance(c, (bool, np.bool_)) for c in counts)
    return int(np.prod([max(int(c), 0) for c in counts], dtype=object)) if ok and counts else 0


def _check_work(
    model: Model, speed, load, runs: int, transient_periods, record_periods, limits: Limits
) -> None:
    """Refuse a basin map whose runs (each its own run, reduced and grouped in Python), whose memory
    (per run: its state, its reduced points, a deflection sequence, labels) or whose longest run
    exceed `limits`, before any grid is built or any worker starts."""
    check_run(model, speed, load, transient_periods, record_periods, None, "rk4")
    n = len(model.state_names)
    check_items(runs, f"a basin map of {count_text(runs)} runs", limits)
    check_array(
        runs * ((MAX_PERIOD + 4) * n + int(record_periods) + 50),
        8,
        f"a basin map of {count_text(runs)} runs (its states, reduced runs and labels)",
        limits,
    )
    check_size(model, steps_per_period(model, speed), transient_periods, record_periods, 0, limits)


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
    limits: Limits = DEFAULT_LIMITS,
) -> xr.Dataset:
    """The attractor each initial state reaches at one speed, and the distinct attractors.

    Parameters
    ----------
    model, speed, load, transient_periods, record_periods, bound, limits :
        As for `run`.
    grid : mapping, optional
        {state name: (low, high, count)} over one or two state coordinates; the other states at
        `base`.
    base : array, optional
        The state the grid varies from (zeros by default).
    initial_states : array, optional
        (runs, states) instead of a grid.
    tol : float
        Periodic attractors whose points lie within this (relative to the state's size) are one.
    workers : int, optional
        Local processes (default all cores).

    Returns
    -------
    Dataset
        `basin` (the attractor each initial state reaches: over the grid's axes, or `run`; -1
        where the run diverged), `motion` and `impact` per initial state; per attractor (coordinate
        `attractor`): `kind`, `period`, `share` (its basin's share), `delta_rms`, `points` (up to
        16 Poincaré points); the initial states as `initial_state`.

    Examples
    --------
    >>> import modelgen
    >>> spur = modelgen.load_model(model="spur")  # in its jump window: in mesh, or losing contact
    >>> ds = modelgen.basins(spur, 0.85, 0.1, grid={"delta": (-2.0, 3.0, 6), "delta_dot": (-1.5, 1.5, 6)},
    ...                      record_periods=16, workers=1)
    >>> ds["basin"].shape, sorted(ds["kind"].values.tolist()), float(ds["share"].sum())
    ((6, 6), ['period-n', 'period-n'], 1.0)
    """
    # every argument is checked before any grid is built or any worker starts
    check_integer("record_periods", record_periods, 2, "(a motion class needs two Poincaré points)")
    check_run(model, speed, load, transient_periods, record_periods, None, "rk4")
    check_tolerance("tol", tol)
    check_workers(workers)
    check_bound(bound)
    if (grid is None) == (initial_states is None):
        raise ParameterError("basins needs a grid or initial_states (one of them)")
    if grid is None and base is not None:
        raise ParameterError("base is refused with initial_states: it is the state a grid varies from")
    if grid is not None:
        _check_work(model, speed, load, _grid_runs(grid), transient_periods, record_periods, limits)
        axes, states = grid_states(model, grid, base, limits=limits)
    else:
        axes, states = {}, check_states("initial_states", initial_states, model.state_names, None, "run")
    # a bad speed, load or period count is refused before any worker starts
    check_run(model, speed, load, transient_periods, record_periods, states[0], "rk4")
    _check_work(model, speed, load, len(states), transient_periods, record_periods, limits)
    coordinate = list(model.state_names).index(model.generated.mesh_coordinate)
    chunk = batch_size(len(states), lane_width(model), workers)
    fixed = (float(speed), float(load))
    run_args = (int(transient_periods), int(record_periods), float(bound), coordinate, limits)
    parts = [slice(k, min(k + chunk, len(states))) for k in range(0, len(states), chunk)]
    with Executor(model, workers, None) as executor:
        done = executor.gather(_reduce, [(*fixed, states[part], *run_args) for part in parts])
    reduced = [run for runs in done for run in runs]  # the parts are consecutive, in order
    return _dataset(model, speed, load, axes, states, reduced, tol, transient_periods, record_periods)


def _dataset(model, speed, load, axes, states, reduced, tol, transient, record) -> xr.Dataset:
    finished = [r for r in reduced if r[0] == "period-n"]
    scale = np.max([np.max(np.abs(r[2]), axis=0) for r in finished], axis=0) if finished else None
    if scale is not None:
        scale[scale == 0] = 1.0
    representatives: list[tuple] = []
    labels = np.full(len(reduced), -1)
    for k, (kind, period, signature, rms, sequence, _impact) in enumerate(reduced):
        if kind == "diverged":
            continue
        for a, rep in enumerate(representatives):
            if _matches(kind, period, signature, rep, scale, tol):
                labels[k] = a
                break
        else:
            labels[k] = len(representatives)
            representatives.append((kind, period, signature, rms, sequence))
    motions: list[Motion] = []
    for kind, period, signature, rms, sequence in representatives:
        motions.append(
            classify_motion(sequence)
            if kind == "other"
            else Motion("period-n", period, None, period, "its points repeat")
        )
    count = len(representatives)
    n = len(model.state_names)
    points = np.full((count, POINTS, n), np.nan)
    for a, rep in enumerate(representatives):
        if rep[0] == "period-n":
            points[a, : min(rep[1], POINTS)] = rep[2][:POINTS]
    share = np.array([np.mean(labels == a) for a in range(count)])
    impacts = np.array([r[5] for r in reduced])
    motion_of_run = np.array(["diverged" if lab < 0 else motions[lab].kind for lab in labels])
    shape = tuple(len(v) for v in axes.values()) or (len(reduced),)
    dims = tuple(axes) or ("run",)
    data = {
        "basin": (dims, labels.reshape(shape)),
        "motion": (dims, motion_of_run.reshape(shape)),
        "impact": (dims, impacts.reshape(shape)),
        "initial_state": ((*dims, "state"), states.reshape(*shape, n)),
        "kind": ("attractor", np.array([m.kind for m in motions], dtype=str)),
        "period": ("attractor", np.array([m.period or 0 for m in motions], dtype=np.int32)),
        "share": ("attractor", share),
        "delta_rms": ("attractor", np.array([rep[3] for rep in representatives], dtype=float)),
        "points": (("attractor", "point", "state"), points),
    }
    coords = {
        **axes,
        "attractor": np.arange(count),
        "state": list(model.state_names),
        "point": np.arange(POINTS),
    }
    ds = xr.Dataset(data, coords=coords)
    ds["basin"].attrs["long_name"] = "the attractor each initial state reaches (-1: diverged)"
    ds["period"].attrs["long_name"] = "period in mesh periods (0: not periodic)"
    ds["points"].attrs["long_name"] = (
        "Poincare points of each attractor (periodic ones; NaN beyond its period)"
    )
    ds.attrs.update(
        title=f"modelgen basins of attraction of {model.generated.title}",
        model=model.name,
        case=str(model.case),
        speed=float(speed),
        speed_parameter=model.drive["speed"],
        speed_unit=model.drive["speed_unit"],
        load=float(load),
        load_parameter=model.drive["load"],
        load_unit=model.drive["load_unit"],
        transient_periods=int(transient),
        record_periods=int(record),
        tol=float(tol),
        lanes=lane_width(model),
        model_input_hash=model.generated.input_hash,
    )
    return ds
