"""Speed sweeps: many runs, in parallel or continued from speed to speed, resumable, as xarray.

`sweep(model, speeds, load, ...)` runs `modelgen.simulate.run` at every speed and returns an
`xarray.Dataset`. Directions: "independent" (every speed from the same initial state, in parallel),
"up" / "down" (each speed starts from the previous speed's final state, Sect. 3.3), "both" (an up
and a down chain, run side by side and kept apart along a `direction` dimension).

With `store=PATH`, each finished speed is saved at once under PATH.partial/ (one small file each,
written whole or not at all); a sweep started again with the same arguments skips what is there,
and continued chains go on from the stored final state, so the numbers equal an uninterrupted run.
The finished sweep is written to PATH (NetCDF) and the partial folder removed.

Each speed file starts with a line holding its sha256 and carries the store's fingerprint, so a
resumed sweep verifies every file it uses: a damaged one (cut short, a byte changed) is computed
again with a warning naming it; one from another sweep is refused by name; a stray file is left
alone with a warning. Local worker processes die with the sweep (even under SIGKILL), and Ctrl-C
stops it with one message saying what is saved and how to resume.

speed_sweep    sweep_points (and sweep): the speeds of a drive, independent or chained, resumable;
               sweep_loads: independent sweeps at several loads run as one
state_sweep    sweep_states_at (and sweep_states): one speed from many initial states
variant_sweep  sweep_variants_at (and sweep_variants): up/down sweeps of a model's variants, a lane each
checks         the points and arguments every sweep checks first, SweepSettings, lanes, series

Each takes operating points (`Model.at`) and a `RunPlan`, which checked themselves; the keyword forms
build them and call it.
dataset        the Dataset, its attributes, NetCDF
store          the per-speed files, the fingerprint, checksums and resuming
chains         the tasks: chains of speeds, lane batches (run by `modelgen.execute.Executor`)
"""

from __future__ import annotations

from modelgen.execute import scheduler_address
from modelgen.sweeps.checks import DIRECTIONS, SweepSettings
from modelgen.sweeps.dataset import FIGURES
from modelgen.sweeps.speed_sweep import sweep, sweep_loads, sweep_points
from modelgen.sweeps.state_sweep import sweep_states, sweep_states_at
from modelgen.sweeps.store import sweep_fingerprint
from modelgen.sweeps.variant_sweep import sweep_variants, sweep_variants_at

__all__ = [
    "DIRECTIONS",
    "FIGURES",
    "SweepSettings",
    "scheduler_address",
    "sweep",
    "sweep_fingerprint",
    "sweep_loads",
    "sweep_points",
    "sweep_states",
    "sweep_states_at",
    "sweep_variants",
    "sweep_variants_at",
]
