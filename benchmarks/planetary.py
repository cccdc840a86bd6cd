"""Several meshes: planetary4 (42 states, 8 meshes with backlash), the goals of issue 23.

Prints, in one run on this machine (ratios within the run):
- ns per RK4 step of the scalar kernel (plain and located) and per trajectory-step of the lane
  kernel (plain and located) on the same speeds, steps and periods, and their ratio (goal: lanes
  >= 4x the scalar kernel);
- a 201-speed up/down sweep of (300 + 100) periods over the model's operating range, on all cores
  (goal <= 60 s on 2 cores), with --sweep;
- `modelgen regenerate` of every shipped model (goal <= 30 s), with --regenerate.

Asserts nothing. Run: python benchmarks/planetary.py [--sweep] [--regenerate]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time

import numpy as np

import modelgen
from timing import paired  # benchmarks/timing.py, beside this script
from modelgen.lanes import lane_width, run_lanes


def kernels(model, speeds: np.ndarray, steps: int, periods: int) -> None:
    """Scalar runs one by one against the lane kernel on the same speeds, plain and located."""
    width = lane_width(model)
    print(
        f"planetary4: {len(model.state_names)} states, {model.generated.n_meshes} meshes, {width} lanes, "
        f"{steps} steps per mesh period, {periods} + {periods} periods, {len(speeds)} speeds"
    )
    for located in (False, True):

        def scalar():
            for s in speeds[:width]:
                modelgen.run(
                    model,
                    s,
                    50.0,
                    transient_periods=periods,
                    record_periods=periods,
                    steps=steps,
                    locate_impacts=located,
                )

        def lanes():
            run_lanes(
                model,
                speeds,
                50.0,
                transient_periods=periods,
                record_periods=periods,
                steps=steps,
                locate_impacts=located,
            )

        a, b, ratio = paired(scalar, lanes)  # in turn: the ratio of neighbouring calls
        t_scalar = a / (width * 2 * periods * steps)
        t_lanes = b / (len(speeds) * 2 * periods * steps)
        per_step = ratio * len(speeds) / width  # the calls' ratio, per (trajectory-)step
        kind = "located" if located else "plain  "
        print(
            f"  {kind}: scalar {t_scalar * 1e9:7.1f} ns/step, lanes {t_lanes * 1e9:7.1f} ns/trajectory-step "
            f"(best of 5 each); lanes {per_step:4.2f}x the scalar kernel, median of 5 calls in turn "
            f"(goal >= 4x; {width} lanes: {width}x is every lane's instruction doing a whole step's work)"
        )


def sweep(model) -> None:
    low, high = model.operating_range.speeds
    speeds = np.linspace(low, high, 201)
    t0 = time.perf_counter()
    ds = modelgen.sweep(
        model,
        speeds,
        50.0,
        transient_periods=300,
        record_periods=100,
        direction="both",
        workers=os.cpu_count(),
    )
    elapsed = time.perf_counter() - t0
    separated = int((ds["mesh_separation_periods"].max("mesh") > 0).sum())
    print(
        f"  201-speed up/down sweep of 300 + 100 periods, {low:g}..{high:g} rpm, {os.cpu_count()} cores: "
        f"{elapsed:.1f} s (goal <= 60 s on 2 cores); {separated} of 402 runs with contact loss"
    )


def regenerate() -> None:
    t0 = time.perf_counter()
    subprocess.run(
        [sys.executable, "-m", "modelgen", "regenerate", "--check"], check=True, stdout=subprocess.DEVNULL
    )
    print(
        f"  modelgen regenerate --check of every shipped model: {time.perf_counter() - t0:.1f} s "
        f"on {os.cpu_count()} cores (goal <= 30 s)"
    )


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument(
        "--steps", type=int, default=1600, help="RK4 steps per mesh period (the model's rule: 1600)"
    )
    ap.add_argument("--periods", type=int, default=20)
    ap.add_argument("--sweep", action="store_true", help="also the 201-speed up/down sweep")
    ap.add_argument("--regenerate", action="store_true", help="also regenerate every shipped model")
    args = ap.parse_args()
    model = modelgen.load_model(model="planetary4")
    width = lane_width(model)
    speeds = np.linspace(16000.0, 18000.0, 2 * width)  # through the 5964 Hz planet mode: impacts
    run_lanes(model, speeds[:width], 50.0, transient_periods=1, record_periods=1)  # build both libraries
    kernels(model, speeds, args.steps, args.periods)
    if args.sweep:
        sweep(model)
    if args.regenerate:
        regenerate()


if __name__ == "__main__":
    main()
