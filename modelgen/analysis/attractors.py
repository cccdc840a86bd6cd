"""Coexisting attractors at one speed: runs from many initial states, grouped by their Poincaré sets."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from modelgen.drive_names import drive_aliases
from modelgen.analysis.motion import Motion, classify_motion
from modelgen.limits import DEFAULT_LIMITS, Limits
from modelgen.runtime import Model
from modelgen.sweeps import sweep_states
from modelgen.value_rules import check_integer, check_tolerance, check_workers


@dataclass(frozen=True)
class Attractor:
    motion: Motion
    poincare: np.ndarray  # (periods, n_states) of one run that ended on it
    delta_rms: float
    share: float  # of the initial states that ended on it (the basin share)
    members: tuple[int, ...]  # indices of those initial states


def _same(a: np.ndarray, b: np.ndarray, ma: Motion, mb: Motion, scale: np.ndarray, tol: float) -> bool:
    """Periodic: the same points (each near a point of the other). Otherwise the same points, or
    (two samples of one chaotic attractor are not the same points) the same statistics: means
    within a tenth of the spread, spreads within a fifth. Transients are compared like that too
    (their points never coincide); runs whose Poincaré values are not finite group together."""
    if "diverged" in (ma.kind, mb.kind):
        return ma.kind == mb.kind
    if (ma.kind == "period-n") != (mb.kind == "period-n") or ma.period != mb.period:
        return False
    d = np.linalg.norm((a[:, None, :] - b[None, :, :]) / scale, axis=2)
    if d.min(axis=1).max() < tol and d.min(axis=0).max() < tol:
        return True
    if ma.kind == "period-n":
        return False
    spread = np.maximum(a.std(axis=0), b.std(axis=0))
    spread[spread == 0] = 1.0
    return bool(
        np.all(np.abs(a.mean(axis=0) - b.mean(axis=0)) < 0.1 * spread)
        and np.all(np.abs(a.std(axis=0) - b.std(axis=0)) < 0.2 * spread)
    )


@drive_aliases
def coexisting_attractors(
    model: Model,
    speed: float,
    load: float,
    initial_states: Sequence,
    *,
    transient_periods: int = 600,
    record_periods: int = 64,
    tol: float = 1e-3,
    workers: int | None = None,
    locate_impacts: bool = False,
    limits: Limits = DEFAULT_LIMITS,
    scheduler: str | None = None,
) -> list[Attractor]:
    """Distinct attractors reached from `initial_states` (a grid or random set), most shared first;
    locate_impacts: runs split their steps at the crossings of +-B (accurate through impacts).

    Parameters
    ----------
    model, speed, load, transient_periods, record_periods, locate_impacts, limits :
        As for `run` (the limits reach every run, in whichever worker it runs).
    initial_states : sequence of arrays
        The states to start from (a grid, a random set, the final states of an up and a down sweep).
    tol : float
        Poincaré points closer than this (relative to the state's size) are one attractor.
    workers : int, optional
        Local processes (default all cores).
    scheduler : str, optional
        "tcp://host:port" of a Dask scheduler to run on instead of local processes (the same
        tasks, each a whole lane batch; the same numbers bit for bit).

    Returns
    -------
    list of Attractor
        Each distinct attractor: its motion class, Poincaré points and share of the initial states.

    Examples
    --------
    >>> import modelgen
    >>> from modelgen.analysis import coexisting_attractors
    >>> spur = modelgen.load_model(model="spur")  # inside its jump window: in mesh, or losing contact
    >>> ds = modelgen.sweep(spur, [0.75, 0.8, 0.85], 0.1, direction="both", record_periods=8, workers=1)
    >>> starts = list(ds["final_state"].sel(speed=0.85).values)  # the up and the down sweep's
    >>> [a.share for a in coexisting_attractors(spur, 0.85, 0.1, starts, record_periods=16, workers=1)]
    [0.5, 0.5]
    """
    # checked before the runs (sweep_states checks the rest): a motion class needs two points
    check_tolerance("tol", tol)
    check_integer("record_periods", record_periods, 2, "(a motion class needs two Poincaré points)")
    check_workers(workers)
    results = sweep_states(
        model,
        speed,
        load,
        initial_states,
        transient_periods=transient_periods,
        record_periods=record_periods,
        workers=workers,
        locate_impacts=locate_impacts,
        limits=limits,
        scheduler=scheduler,
    )
    finished = [(i, r) for i, r in enumerate(results) if not r.diverged]
    if not finished:
        return []
    scale = np.max([np.max(np.abs(r.poincare), axis=0) for _, r in finished], axis=0)
    scale[scale == 0] = 1.0
    motions = {i: classify_motion(r.poincare) for i, r in finished}
    groups: list[list[int]] = []
    for i, r in finished:
        for group in groups:
            g = group[0]
            if _same(results[g].poincare, r.poincare, motions[g], motions[i], scale, tol):
                group.append(i)
                break
        else:
            groups.append([i])
    attractors = [
        Attractor(
            motions[g[0]],
            results[g[0]].poincare,
            results[g[0]].delta[0],
            len(g) / len(results),
            tuple(g),
        )
        for g in groups
    ]
    return sorted(attractors, key=lambda a: -a.share)
