"""`modelgen reproduce`'s wall time, stage by stage: the quick reproduction (and the full one with
--full) on all cores, each stage from one progress line to the next (the sweeps of the maps, each
zoom case's up/down sweeps, dynamic factor and Campbell crossings, coexisting-solution searches,
continuation, the figures, the claims and the report), with its share of the whole and the machine's
load at the start and the end. Issue 24's goals: the full reproduction <= 2 min, --quick <= 15 s on
2 cores.

With --maps, one of the full run's maps with lanes and speed by speed (the lanes' gain on the
reproduction's largest stage, measured in one run). With --loads, the unmodified drive's 10 and
600 N m maps (991 speeds, 200 + 10 periods) as two sweeps against `sweep_loads`, in turn.

Asserts nothing. Run: python benchmarks/reproduce.py [--full] [--maps] [--loads] [--workers N] [--keep DIR]
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

from modelgen.models.facegear.reproduce.runs import reproduce  # noqa: E402
from timing import paired, two_process_scaling  # noqa: E402 (benchmarks/timing.py, beside this script)


def timed(quick: bool, workers: int | None, keep: Path | None = None) -> None:
    """One reproduction, stage by stage; its files kept in keep/quick or keep/full if given (to diff
    the report against another commit's)."""
    stages: list[tuple[str, float]] = []
    t0 = time.perf_counter()
    load = os.getloadavg()[0]

    def log(message: str) -> None:
        stages.append((message, time.perf_counter()))

    with tempfile.TemporaryDirectory() as scratch:
        out = Path(scratch) if keep is None else keep / ("quick" if quick else "full")
        reproduce(out, quick=quick, workers=workers, log=log)
    end = time.perf_counter()
    total = end - t0
    print(
        f"== reproduce{' --quick' if quick else ''}: {total:.1f} s on {os.cpu_count()} cores, "
        f"{workers or os.cpu_count()} workers (load {load:.1f} at the start, {os.getloadavg()[0]:.1f} at the end; "
        f"goal {'15 s' if quick else '2 min'})"
    )
    print(f"  {'seconds':>8}  {'share':>6}  stage")
    starts = [(message, at) for message, at in stages] + [("", end)]
    first = starts[0][1] - t0
    print(f"  {first:8.1f}  {100 * first / total:5.1f} %  loading the models")
    for (message, at), (_, following) in zip(starts, starts[1:]):
        print(f"  {following - at:8.1f}  {100 * (following - at) / total:5.1f} %  {message}")


def maps(workers: int | None) -> None:
    """One of the full reproduction's maps (unmodified, 600 N m, 991 speeds, 2000 + 100 periods,
    the delta series kept) with lanes and speed by speed, one after the other, and equal."""
    import numpy as np

    from modelgen.models.facegear.reproduce.findings import Grids
    from modelgen.runtime import load_model
    from modelgen.sweeps import sweep

    grids = Grids.paper()
    model = load_model(case="unmodified")
    common = dict(
        transient_periods=grids.transient,
        record_periods=grids.record,
        workers=workers,
        series=("delta",),
        samples_per_period=grids.samples_per_period,
    )
    seconds = {}
    out = {}
    for lanes in (None, False):
        t0 = time.perf_counter()
        out[lanes] = sweep(model, grids.full_rpm, 600.0, lanes=lanes, **common)
        seconds[lanes] = time.perf_counter() - t0
    same = all(
        np.array_equal(out[None][k].values, out[False][k].values, equal_nan=True)
        for k in ("poincare", "series", "delta_rms")
    )
    print(
        f"== a full map (991 speeds x 2100 periods, series kept), {os.cpu_count()} cores: lanes "
        f"({out[None].attrs['lanes']} wide, neighbours of one step count) {seconds[None]:.1f} s, speed by speed "
        f"{seconds[False]:.1f} s: {seconds[False] / seconds[None]:.2f}x; the two Datasets equal bit for bit: {same}"
    )


def loads(workers: int | None) -> None:
    """The unmodified drive's maps at 10 and 600 N m (the full grid's 991 speeds, 200 + 10 periods,
    the delta series kept) as two sweeps and as one `sweep_loads`, calls in turn, and equal."""
    from modelgen.models.facegear.reproduce.findings import Grids
    from modelgen.runtime import load_model
    from modelgen.sweeps import sweep, sweep_loads

    model, speeds = load_model(case="unmodified"), Grids.paper().full_rpm
    common = dict(transient_periods=200, record_periods=10, series=("delta",), workers=workers)
    out = {}

    def apart():
        out["apart"] = tuple(sweep(model, speeds, load, **common) for load in (10.0, 600.0))

    def together():
        out["together"] = sweep_loads(model, speeds, (10.0, 600.0), **common)

    t_apart, t_together, ratio = paired(apart, together, 3)
    same = all(a.identical(b) for a, b in zip(out["apart"], out["together"]))
    print(
        f"== the two loads' maps (991 speeds x 210 periods, series kept), {os.cpu_count()} cores: two sweeps "
        f"{t_apart:.1f} s, sweep_loads {t_together:.1f} s: {ratio:.2f}x (median of 3 in turn); the Datasets "
        f"identical: {same}"
    )


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument(
        "--full", action="store_true", help="also the full reproduction (about 11 min on 2 cores)"
    )
    ap.add_argument(
        "--maps", action="store_true", help="also one full map with lanes and without (about 3 min)"
    )
    ap.add_argument(
        "--loads", action="store_true", help="also the two loads' maps apart and as one (about 1 min)"
    )
    ap.add_argument("--workers", type=int, default=None)
    ap.add_argument(
        "--keep", type=Path, default=None, help="keep the reports and figures in KEEP/quick, KEEP/full"
    )
    args = ap.parse_args()
    print(
        f"this machine: two processes do {two_process_scaling():.2f}x the work of one (2.00 on two whole cores)"
    )
    timed(True, args.workers, args.keep)
    if args.maps:
        maps(args.workers)
    if args.loads:
        loads(args.workers)
    if args.full:
        timed(False, args.workers, args.keep)


if __name__ == "__main__":
    main()
