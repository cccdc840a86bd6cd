"""`modelgen reproduce`'s wall time, stage by stage: the quick reproduction (and the full one with
--full) on all cores, each stage from one progress line to the next (the sweeps of the maps, each
zoom case's up/down sweeps, dynamic factor and Campbell crossings, coexisting-solution searches,
continuation, the figures, the claims and the report), with its share of the whole and the machine's
load at the start and the end. Issue 24's goals: the full reproduction <= 2 min, --quick <= 15 s on
2 cores.

Asserts nothing. Run: python benchmarks/reproduce.py [--full] [--workers N]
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


def timed(quick: bool, workers: int | None) -> None:
    stages: list[tuple[str, float]] = []
    t0 = time.perf_counter()
    load = os.getloadavg()[0]

    def log(message: str) -> None:
        stages.append((message, time.perf_counter()))

    with tempfile.TemporaryDirectory() as out:
        reproduce(Path(out), quick=quick, workers=workers, log=log)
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


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--full", action="store_true", help="also the full reproduction (about 8 min on 2 cores)")
    ap.add_argument("--workers", type=int, default=None)
    args = ap.parse_args()
    timed(True, args.workers)
    if args.full:
        timed(False, args.workers)


if __name__ == "__main__":
    main()
