"""This checkout's generated C against another checkout's (a clone at an earlier commit), in one
process, calls made in turn: the located lanes, the located scalar runs and the plain lanes on the
same speeds, through the Python API. Both models take this checkout's Python; only their generated
C differs, so the ratios are the kernels' (a shared machine's drift hits both alike).

For the face gear (unmodified, 600 N m, 64 speeds 2000-9000 rpm, 128 steps x 100 periods, as
benchmarks/lanes.py) or planetary4 (--model planetary4: 8 speeds 16000-18000 rpm through its planet
mode, 50 N m, 1600 steps x 20 periods, as benchmarks/planetary.py).

Prints figures; asserts nothing. Run: git clone . /tmp/before && git -C /tmp/before checkout REV,
then python benchmarks/against.py /tmp/before [--model planetary4] [--repeat 7]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

import modelgen
from timing import paired  # benchmarks/timing.py, beside this script
from modelgen.lanes import run_lanes


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("before", type=Path, help="the other checkout (its generated/ folder is used)")
    ap.add_argument("--model", choices=("facegear", "planetary4"), default="facegear")
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args()
    if args.model == "facegear":
        options = dict(case="unmodified", backend="c")
        speeds, load, steps, periods = np.linspace(2000.0, 9000.0, 64), 600.0, 128, 100
    else:
        options = dict(backend="c")
        speeds, load, steps, periods = np.linspace(16000.0, 18000.0, 8), 50.0, 1600, 20
    now = modelgen.load_model(model=args.model, **options)
    before = modelgen.load_model(model=str(args.before / "generated" / args.model), **options)
    common = dict(transient_periods=periods - 1, record_periods=1, steps=steps)

    def lanes(model, located):
        return lambda: run_lanes(model, speeds, load, locate_impacts=located, **common)

    def scalar(model):
        return lambda: [modelgen.run(model, s, load, locate_impacts=True, **common) for s in speeds]

    print(f"{args.model}: {len(speeds)} speeds, {steps} steps x {periods} periods; before = {args.before}")
    times = {}
    for name, make in (
        ("located lanes", lambda m: lanes(m, True)),
        ("located scalar runs", scalar),
        ("plain lanes", lambda m: lanes(m, False)),
    ):
        make(before)(), make(now)()  # built and warm
        t_before, t_now, ratio = paired(make(before), make(now), args.repeat)
        times[name] = (t_before, t_now)
        print(
            f"{name:20s} before {t_before * 1e3:8.1f} ms, now {t_now * 1e3:8.1f} ms: "
            f"now {1 / ratio:.3f}x the time (median of {args.repeat} calls in turn)"
        )
    for i, label in enumerate(("before", "now")):
        located, scalar_runs, plain = (times[k][i] for k in times)
        print(
            f"{label:6s}: located lanes {located / plain:.2f}x the plain lanes' time, "
            f"{scalar_runs / located:.2f}x faster than the located scalar runs"
        )


if __name__ == "__main__":
    main()
