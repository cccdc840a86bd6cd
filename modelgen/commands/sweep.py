"""`modelgen sweep`: a speed sweep, its Poincare sections and per-speed figures to NetCDF (resumable)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from types import MappingProxyType

from modelgen.commands import Command
from modelgen.commands.common import _said, run_load, speeds_from_text, sweep_speeds
from modelgen.commands.options import run_options, speed_option, workers_option
from modelgen.errors import Interrupted, PathError


def add_arguments(p: argparse.ArgumentParser) -> None:
    run_options(p)
    speed_option(
        p,
        "speeds, start:stop:count (e.g. 100:10000:991) or a,b,c, of the "
        "model's drive.speed (the face gear's pinion rpm, the spur's Omega); default: --points speeds "
        "over the model's operating range",
    )
    p.add_argument(
        "--points",
        type=int,
        default=201,
        help="speeds over the operating range when --speed is not given (201)",
    )
    p.add_argument("--direction", default="independent", help="independent, up, down or both")
    p.add_argument("--out", required=True, help="NetCDF file; an interrupted sweep resumes from it")
    workers_option(p)
    p.add_argument("--plot", help="write the bifurcation map to this PNG")
    p.add_argument(
        "--no-lanes",
        action="store_true",
        help="run independent speeds one by one with the scalar "
        "kernel (default: W neighbouring speeds per call of the lane kernel, W = 8 on AVX-512)",
    )


def run(args: argparse.Namespace) -> int:
    """A speed sweep, its Poincare sections and per-speed figures to NetCDF (resumable)."""
    from tqdm import tqdm

    from modelgen.plots import bifurcation_map
    from modelgen.runtime import load_model
    from modelgen.sweeps import sweep

    if args.speed is not None:
        speeds_from_text(args.speed, _said(args, "speed"))  # refused before the model is loaded
    model = load_model(args.params, model=args.model, case=args.case)
    speeds = sweep_speeds(args, model)
    args.load = run_load(args, model)
    total = len(speeds) * (2 if args.direction == "both" else 1)
    existed = Path(args.out).is_file()  # a finished store: read if it is this sweep's (nothing computed)
    with tqdm(
        total=total,
        unit="speed",
        desc=f"sweep {model.drive.load_setting(args.load)}",
        smoothing=0.1,
        disable=None,
    ) as bar:  # None: no bar where stderr is no terminal (a log, a pipe)
        saved = []

        def progress(count: int) -> None:
            saved.append(count)
            bar.update(count)

        try:
            ds = sweep(
                model,
                speeds,
                args.load,
                transient_periods=args.transient,
                record_periods=args.record,
                direction=args.direction,
                workers=args.workers,
                store=args.out,
                scheduler=args.scheduler,
                method=args.method,
                locate_impacts=args.locate_impacts,
                progress=progress,
                lanes=False if args.no_lanes else None,
            )
        except Interrupted:
            raise Interrupted(
                f"sweep interrupted: {sum(saved)} of {total} speeds are saved in {args.out}.partial; "
                f"run the same command again (same --out {args.out}) to resume from them"
            ) from None
    diverged = int(ds["diverged"].values.sum())
    lanes = int(ds.attrs["lanes"])
    how = f"{lanes} lanes per kernel call" if lanes > 1 else "speed by speed"
    if existed and not saved:  # no speed finished nor loaded from a partial store: it was complete
        print(
            f"modelgen: store {args.out} is already complete (the same sweep): read, nothing computed",
            file=sys.stderr,
        )
        print(f"{total} speeds read from {args.out}" + (f" ({diverged} diverged)" if diverged else ""))
    else:
        print(f"{total} speeds done ({how}) -> {args.out}" + (f" ({diverged} diverged)" if diverged else ""))
    if args.plot:
        try:
            png = bifurcation_map(ds, Path(args.plot))
        except Exception as exc:  # noqa: BLE001 (whatever failed, the NetCDF is safe and the user must hear both)
            reason = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
            raise PathError(
                f"--plot {args.plot} could not be written ({reason}); the NetCDF {args.out} is kept "
                "(run the same command again to draw the map from it)"
            ) from None
        print(f"bifurcation map -> {png}")
    return 0


COMMAND = Command(
    "sweep",
    "speed sweep: Poincare sections and per-speed figures to NetCDF",
    add_arguments,
    run,
    paths=MappingProxyType({"params": "file", "out": "output", "plot": "output"}),
    draws=True,
    order=40,
)
