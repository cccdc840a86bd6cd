"""Up/down sweeps of variants of one model (other parameter values), a lane per variant."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import xarray as xr

from modelgen.drive_names import drive_aliases
from modelgen.errors import ParameterError
from modelgen.execute import Executor
from modelgen.lanes import chain_lanes, lane_width, variant_vectors
from modelgen.limits import DEFAULT_LIMITS, Limits, check_items, count_text
from modelgen.runtime import Model
from modelgen.simulate import DIVERGENCE_BOUND
from modelgen.sweeps.chains import chain_orders
from modelgen.sweeps.checks import check_sweep, sweep_settings
from modelgen.sweeps.dataset import build_dataset
from modelgen.sweeps.store import sweep_fingerprint


def _variant_chain(
    model: Model, speeds, load, starts, vectors, transient, record, bound, locate_impacts, limits
):
    """Worker side: one chain's speeds (in order) for these variants' parameter vectors, as lanes."""
    return chain_lanes(
        model,
        speeds,
        load,
        starts,
        parameter_vectors=vectors,
        transient_periods=transient,
        record_periods=record,
        bound=bound,
        locate_impacts=locate_impacts,
        limits=limits,
    )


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
    speed, load, transient_periods, record_periods, initial_state, workers, locate_impacts, bound, limits :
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
    rpm, torque = speed, load  # the body's names for them (modelgen.drive_names)
    models = list(models)
    if not models:
        raise ParameterError("models must hold at least one variant")
    if direction == "independent":
        raise ParameterError(
            "direction 'independent' is refused here: sweep_variants runs chains ('up', 'down', 'both'); "
            "independent speeds of each variant already run in lanes in sweep"
        )
    model = models[0]
    speeds, X0 = check_sweep(
        model,
        rpm,
        torque,
        transient_periods,
        record_periods,
        direction,
        initial_state,
        workers,
        "rk4",
        bound,
        locate_impacts,
        None,
        None,
        limits,
    )
    check_items(
        len(models) * len(speeds) * (2 if direction == "both" else 1),
        f"{count_text(len(models))} variants' sweeps of {count_text(len(speeds))} speeds",
        limits,
    )
    vectors = variant_vectors(model, models, float(torque))
    width = lane_width(model)
    settings = sweep_settings(
        torque, transient_periods, record_periods, direction, "rk4", locate_impacts, bound, width
    )
    chains = chain_orders(direction, len(speeds))
    # a task per chain and group of W variants
    groups = [slice(k, min(k + width, len(models))) for k in range(0, len(models), width)]
    tasks = [(name, g) for name in chains for g in groups]
    arguments = [
        (
            speeds[chains[name]],
            float(torque),
            np.repeat(X0[None, :], g.stop - g.start, axis=0),
            vectors[g],
            int(transient_periods),
            int(record_periods),
            float(bound),
            bool(locate_impacts),
            limits,
        )
        for name, g in tasks
    ]
    with Executor(model, workers, None) as executor:
        done = executor.gather(_variant_chain, arguments)
    results: list[dict] = [{} for _ in models]
    for (name, g), rows in zip(tasks, done):
        for k, row in zip(range(g.start, g.stop), rows):
            for i, r in zip(chains[name], row):
                results[k][(name, i)] = r
    return [
        build_dataset(m, speeds, X0, chains, found, settings, sweep_fingerprint(m, speeds, X0, settings))
        for m, found in zip(models, results)
    ]
