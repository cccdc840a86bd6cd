"""Up/down sweeps of variants of one model (other parameter values), a lane per variant:
`sweep_variants_at(models, points, plan, ...)`, and `sweep_variants` its keyword form."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
import xarray as xr

from modelgen.drive_names import drive_aliases
from modelgen.errors import ParameterError
from modelgen.execute import Executor
from modelgen.lanes import chain_points, lane_width, variant_vectors
from modelgen.limits import DEFAULT_LIMITS, Limits, check_items, count_text
from modelgen.runtime import Model
from modelgen.runtime.plan import RunPlan
from modelgen.runtime.point import OperatingPoint
from modelgen.simulate import DIVERGENCE_BOUND
from modelgen.sweeps.chains import chain_orders
from modelgen.sweeps.checks import SweepSettings, check_sweep, speed_points
from modelgen.sweeps.dataset import build_dataset
from modelgen.sweeps.store import sweep_fingerprint


@dataclass(frozen=True)
class VariantChain:
    """One chain of speeds for a group of variants: what a worker needs besides the model and plan."""

    speeds: tuple[float, ...]  # in the chain's order
    load: float
    starts: np.ndarray  # shape (variants, n_states): where each variant's chain starts
    vectors: np.ndarray  # shape (variants, n_parameters): each variant's parameter vector


def _variant_chain(model: Model, chain: VariantChain, plan: RunPlan) -> list[list]:
    """Worker side: one chain's speeds (in order) for these variants' parameter vectors, as lanes
    (the plan's method None: the lane kernel where the C is built, as `chain_lanes` runs it)."""
    rows = [[model.at(s, chain.load)] * len(chain.starts) for s in chain.speeds]
    return chain_points(rows, replace(plan, method=None), chain.starts, parameter_vectors=chain.vectors)


@drive_aliases
def sweep_variants(
    models: Sequence[Model],
    speed: Sequence[float],
    load: float,
    *,
    direction: str = "both",
    transient_periods: int = 300,
    record_periods: int = 100,
    initial_state=None,
    workers: int | None = None,
    locate_impacts: bool = False,
    bound: float = DIVERGENCE_BOUND,
    limits: Limits = DEFAULT_LIMITS,
    scheduler: str | None = None,
) -> list[xr.Dataset]:
    """Up/down sweeps of variants of one model (other parameter values: backlash, damping), a lane
    per variant: at each speed of a chain the variants run side by side in one lane-kernel call.

    Parameters
    ----------
    models : sequence of Model
        The variants: the same generated model with the same inputs, mesh and highest natural
        frequency (`lanes.variant_vectors` refuses others; load_model with other `overrides`).
    direction : {'up', 'down', 'both'}
        The chains (independent speeds already run in lanes in `sweep`).
    speed, load, transient_periods, record_periods, initial_state, workers, locate_impacts, bound, limits, scheduler :
        As for `sweep`.

    Returns
    -------
    list of xarray.Dataset
        One per variant, each equal to `sweep(variant, ...)` in every variable bit for bit (its
        attribute `lanes` says the lanes it ran in).

    Examples
    --------
    >>> import modelgen
    >>> variants = [modelgen.load_model(model="spur", overrides={"zeta": z}) for z in (0.02, 0.1)]
    >>> light, damped = modelgen.sweep_variants(
    ...     variants, [0.8, 0.9, 1.0], 0.1, transient_periods=200, record_periods=4, workers=1)
    >>> [ds["separation_periods"].sel(direction="up").values.tolist() for ds in (light, damped)]
    [[4, 4, 4], [0, 0, 4]]
    """
    models = list(models)
    if not models:
        raise ParameterError("models must hold at least one variant")
    plan = RunPlan(transient_periods, record_periods, "rk4", locate_impacts, bound, limits=limits)
    points = speed_points(models[0], speed, load, limits, 2 if direction == "both" else 1)
    return sweep_variants_at(
        models,
        points,
        plan,
        direction=direction,
        initial_state=initial_state,
        workers=workers,
        scheduler=scheduler,
    )


def sweep_variants_at(
    models: Sequence[Model],
    points: Sequence[OperatingPoint],
    plan: RunPlan,
    *,
    direction: str = "both",
    initial_state=None,
    workers: int | None = None,
    scheduler: str | None = None,
) -> list[xr.Dataset]:
    """`sweep_variants` at the operating points of the first variant (`Model.at`), as `plan` says
    (the lane kernel: its method None or 'rk4'); the other variants run at the same speeds and load.

    Parameters
    ----------
    models : sequence of Model
        The variants (as for `sweep_variants`).
    points : sequence of OperatingPoint
        The speeds, at one load, of the first variant.
    plan : RunPlan
        The periods, bound and limits of every run.
    direction, initial_state, workers, scheduler :
        As for `sweep_variants`.

    Returns
    -------
    list of xarray.Dataset
        One per variant, as `sweep_variants` returns them.

    Examples
    --------
    >>> import modelgen
    >>> from modelgen.sweeps import sweep_variants_at
    >>> variants = [modelgen.load_model(model="spur", overrides={"zeta": z}) for z in (0.02, 0.1)]
    >>> points = [variants[0].at(s, 0.1) for s in (0.8, 0.9, 1.0)]
    >>> light, damped = sweep_variants_at(
    ...     variants, points, modelgen.RunPlan(transient_periods=200, record_periods=4), workers=1)
    >>> damped["separation_periods"].sel(direction="up").values.tolist()
    [0, 0, 4]
    """
    models = list(models)
    if not models:
        raise ParameterError("models must hold at least one variant")
    if direction == "independent":
        raise ParameterError(
            "direction 'independent' is refused here: sweep_variants runs chains ('up', 'down', 'both'); "
            "independent speeds of each variant already run in lanes in sweep"
        )
    if plan.method not in (None, "rk4"):
        raise ParameterError(f"method {plan.method!r} is refused here: variants run in the RK4 lane kernel")
    plan = replace(plan, method="rk4")
    model = models[0]
    points, X0 = check_sweep(points, plan, direction, initial_state, workers, scheduler)
    if points[0].model is not model:
        raise ParameterError("sweep_variants_at's points must be of its first variant (Model.at)")
    speeds, load = np.array([p.speed for p in points]), points[0].load
    check_items(
        len(models) * len(speeds) * (2 if direction == "both" else 1),
        f"{count_text(len(models))} variants' sweeps of {count_text(len(speeds))} speeds",
        plan.limits,
    )
    vectors = variant_vectors(model, models, load)
    width = lane_width(model)
    settings = SweepSettings(load, direction, lanes=width)
    chains = chain_orders(direction, len(speeds))
    # a task per chain and group of W variants
    groups = [slice(k, min(k + width, len(models))) for k in range(0, len(models), width)]
    tasks = [(name, g) for name in chains for g in groups]
    arguments = [
        (
            VariantChain(
                tuple(speeds[chains[name]].tolist()),
                load,
                np.repeat(X0[None, :], g.stop - g.start, axis=0),
                vectors[g],
            ),
            plan,
        )
        for name, g in tasks
    ]
    with Executor(model, workers, scheduler) as executor:
        done = executor.gather(_variant_chain, arguments)
    results: list[dict] = [{} for _ in models]
    for (name, g), rows in zip(tasks, done):
        for k, row in zip(range(g.start, g.stop), rows):
            for i, r in zip(chains[name], row):
                results[k][(name, i)] = r
    entries = settings.entries(plan)
    return [
        build_dataset(
            [m.at(p.speed, load) for p in points],
            X0,
            chains,
            found,
            plan,
            settings,
            sweep_fingerprint(m, speeds, X0, entries),
        )
        for m, found in zip(models, results)
    ]
