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

import numpy as np
import xarray as xr

from modelgen.analysis.impacts import impact_of
from modelgen.analysis.motion import classify_motion, motion_name
from modelgen.errors import ParameterError
from modelgen.lanes import chain_lanes, lane_width, speed_note
from modelgen.runtime import Model
from modelgen.limits import DEFAULT_LIMITS, Limits, check_array, check_items, count_text
from modelgen.simulate import DIVERGENCE_BOUND, check_run, check_size, steps_per_period
from modelgen.execute import Executor
from modelgen.value_rules import (
    check_bound,
    check_integer,
    check_speeds,
    check_state,
    check_workers,
    real_array,
)

DIRECTIONS = ("up", "down")
# the chart's load dimension: not "load", which `Dataset.load` (a method) shadows as an attribute
LOAD = "load_value"


def _reduced(r) -> tuple[str, int, str, float]:
    """(motion, period, impact, rms of delta) of one run, where it ran."""
    if r.diverged:
        return "diverged", 0, impact_of(r), np.nan
    motion = classify_motion(r.poincare)
    return motion_name(motion), motion.period or 0, impact_of(r), r.delta[0]


def _chains(
    model: Model, speeds, loads, transient, record, bound, start, locate_impacts=False, limits=DEFAULT_LIMITS
):
    """Worker side: the chains of these loads over the speeds (in order), reduced run by run."""
    rows = chain_lanes(
        model,
        speeds,
        loads,
        np.repeat(np.asarray(start, dtype=float)[None, :], len(loads), axis=0),
        transient_periods=transient,
        record_periods=record,
        bound=bound,
        locate_impacts=locate_impacts,
        reduce=_reduced,
        limits=limits,
    )
    kind, period, impact, rms = (np.array([[run[f] for run in row] for row in rows]) for f in range(4))
    return kind.astype(object), period.astype(np.int32), impact.astype(object), rms.astype(float)


def _check_work(model: Model, speeds, loads, transient_periods, record_periods, limits: Limits) -> None:
    """Refuse a chart whose cells (each a run, reduced in Python), whose tables (per cell: two
    object and two string entries, a period and an rms), whose lanes' Poincaré points or whose
    slowest run exceed `limits`, before anything is allocated or any worker starts."""
    check_run(model, float(speeds[0]), float(loads[0]), transient_periods, record_periods, None, "rk4")
    cells = len(loads) * len(speeds)
    what = f"a regime chart of {count_text(len(loads))} loads x {count_text(len(speeds))} speeds"
    check_items(cells, what, limits)
    check_array(cells, 400, f"{what} (its motion, period, impact and rms per cell)", limits)
    n = len(model.state_names)
    check_array(len(loads) * (int(record_periods) + 2) * n, 8, f"{what} (its lanes' Poincaré points)", limits)
    check_size(model, steps_per_period(model, float(speeds[0])), transient_periods, record_periods, 0, limits)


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
    initial_state : array, optional
        Where every chain starts (zeros by default).
    workers : int, optional
        Local processes (default all cores): the loads are split between them.
    locate_impacts : bool
        Split the steps that cross +-B, as `run(..., locate_impacts=True)` (the located lane kernel).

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
    check_workers(workers)
    check_bound(bound)
    speeds = np.sort(check_speeds("speeds", speeds, speed_note(model)))
    loads = real_array("loads", loads, "a finite number or a flat sequence of them")
    if loads.ndim > 1 or loads.size < 1:
        raise ParameterError(f"loads has shape {loads.shape}: a regime chart needs a flat sequence of loads")
    loads = loads.reshape(-1)
    if len(np.unique(speeds)) != len(speeds):
        raise ParameterError("speeds are refused: they must be distinct")
    _check_work(model, speeds, loads, transient_periods, record_periods, limits)
    if len(np.unique(loads)) != len(loads):
        raise ParameterError("loads are refused: they must be distinct (each is a row of the chart)")
    start = (
        np.zeros(len(model.state_names))
        if initial_state is None
        else check_state("initial_state", initial_state, model.state_names)
    )
    for q in loads:
        check_run(
            model,
            float(speeds[0]),
            float(q),
            transient_periods,
            record_periods,
            start,
            "rk4",
            locate_impacts=locate_impacts,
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
    arguments = [
        (
            order,
            loads[g],
            int(transient_periods),
            int(record_periods),
            float(bound),
            start,
            bool(locate_impacts),
            limits,
        )
        for g in groups
    ]
    with Executor(model, workers, None) as executor:
        done = executor.gather(_chains, arguments)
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
    ds["speed"].attrs.update(long_name=drive["speed_description"], units=drive["speed_unit"])
    ds[LOAD].attrs.update(long_name=f"load {drive['load']}", units=drive["load_unit"])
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
        locate_impacts=int(bool(locate_impacts)),
        transient_periods=int(transient_periods),
        record_periods=int(record_periods),
        speed_parameter=drive["speed"],
        speed_unit=drive["speed_unit"],
        load_parameter=drive["load"],
        load_unit=drive["load_unit"],
        lanes=width,
        model_input_hash=model.generated.input_hash,
    )
    return ds
