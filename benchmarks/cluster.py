"""A basin map on a Dask LocalCluster against the same map on local processes (issue 25: the
cluster's overhead, goal within 10 %): 200 x 200 cells of the face gear (case 1) at 5651 rpm,
300 + 100 mesh periods, on a LocalCluster of 2 worker processes (one thread each) and on 2 local
processes, in turns, with the maps' equality; then the fixed cost of one call (connect, send the
model, ask each worker its identity) on a small map.

Prints figures; asserts nothing. Run: python benchmarks/cluster.py [--cells 200]
"""

from __future__ import annotations

import argparse
import time

import xarray as xr
from distributed import LocalCluster

import modelgen
from timing import two_process_scaling  # benchmarks/timing.py, beside this script


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--cells", type=int, default=200, help="cells per axis of the basin map")
    args = ap.parse_args()
    print(
        f"this machine: two processes do {two_process_scaling():.2f}x the work of one (2.00 on two whole cores)"
    )
    model = modelgen.load_model(case=1)
    n = args.cells
    grid = {"delta": (-2e-4, 4e-4, n), "delta_dot": (-0.2, 0.2, n)}
    with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster:
        address = cluster.scheduler_address
        modelgen.basins(model, 5651.0, 600.0, grid={"delta": (0.0, 1e-4, 2)}, scheduler=address)  # warm
        timings: dict[str, list[float]] = {"local": [], "cluster": []}
        maps = {}
        for _ in range(2):
            for where, kwargs in (("local", {"workers": 2}), ("cluster", {"scheduler": address})):
                t0 = time.perf_counter()
                maps[where] = modelgen.basins(model, 5651.0, 600.0, grid=grid, **kwargs)
                timings[where].append(time.perf_counter() - t0)
        small = {"delta": (0.0, 1e-4, 4)}
        t0 = time.perf_counter()
        modelgen.basins(
            model, 5651.0, 600.0, grid=small, transient_periods=2, record_periods=2, scheduler=address
        )
        fixed = time.perf_counter() - t0
    local, remote = min(timings["local"]), min(timings["cluster"])
    xr.testing.assert_identical(maps["local"], maps["cluster"])
    print(
        f"{n} x {n} basin map, case 1, 5651 rpm, 300 + 100 periods: 2 local processes {local:.1f} s, "
        f"LocalCluster of 2 workers {remote:.1f} s: the cluster {100 * (remote / local - 1):+.1f} % "
        f"(goal within 10 %); the maps equal: True"
    )
    print(f"one call's fixed cost on the cluster (a 4-cell map of 2 + 2 periods): {fixed:.2f} s")


if __name__ == "__main__":
    main()
