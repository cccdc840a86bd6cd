"""`modelgen continue`: periodic orbits continued in speed, their branches, folds and period doublings."""

from __future__ import annotations

import argparse
from pathlib import Path
from types import MappingProxyType


from modelgen.commands import Command
from modelgen.commands.common import _said, _speed_range
from modelgen.commands.options import load_option, model_options, speed_option, workers_option
from modelgen.fileio import write_atomic


def add_arguments(p: argparse.ArgumentParser) -> None:
    model_options(p)
    load_option(
        p,
        "the run's load, the model's drive.load (the face gear's pinion torque T_1 in N m)",
        type=float,
        required=True,
    )
    speed_option(p, "speed range low:high (e.g. 5500:7500)", required=True)
    p.add_argument(
        "--points", type=int, default=101, help="speeds of the up and down sweeps drawn under the branches"
    )
    p.add_argument(
        "--transient", type=int, default=300, help="transient mesh periods of the sweeps (default 300)"
    )
    p.add_argument("--record", type=int, default=32, help="recorded mesh periods of the sweeps (default 32)")
    p.add_argument(
        "--speed-tol",
        type=float,
        help="tolerance of the located bifurcation speeds (default 1e-4 of the range)",
    )
    workers_option(p, " for the sweeps")
    p.add_argument("--out", default="results/continue", help="output folder (default results/continue)")


def run(args: argparse.Namespace) -> int:
    """Periodic orbits continued in speed, their branches, folds and period doublings."""
    from tqdm import tqdm

    from modelgen.analysis.continuation_report import bifurcations_table, branches_table, continuation_text
    from modelgen.orbits.continuation import check_speed_tol, trace
    from modelgen.plots import continuation_map
    from modelgen.runtime import load_model

    lo, hi = _speed_range(args.speed, _said(args, "speed"))
    check_speed_tol(args.speed_tol, lo, hi)
    model = load_model(args.params, model=args.model, case=args.case)
    out = Path(args.out)
    with tqdm(
        total=2 * args.points, unit="speed", desc="sweep up and down", smoothing=0.1, disable=None
    ) as bar:
        traced = trace(
            model,
            args.load,
            (lo, hi),
            sweep_points=args.points,
            transient_periods=args.transient,
            record_periods=args.record,
            speed_tol=args.speed_tol,
            workers=args.workers,
            scheduler=args.scheduler,
            progress=bar.update,
        )
    branches, drawn = branches_table(model, traced, args.load)
    write_atomic(out / "branches.csv", branches)
    bifurcations, marks = bifurcations_table(model, traced.bifurcations, args.load)
    write_atomic(out / "bifurcations.csv", bifurcations)
    write_atomic(out / "sweep.nc", traced.sweep.to_netcdf(None, engine="scipy"))
    png = continuation_map(traced.sweep, drawn, marks, out / "continuation.png")
    print("\n".join(continuation_text(model, traced, marks)))
    print(
        f"branches -> {out / 'branches.csv'}\nbifurcations -> {out / 'bifurcations.csv'}\n"
        f"sweeps -> {out / 'sweep.nc'}\nfigure -> {png}"
    )
    return 0


COMMAND = Command(
    "continue",
    "periodic orbits continued in speed: branches, folds, period doublings",
    add_arguments,
    run,
    paths=MappingProxyType({"params": "file", "out": "folder"}),
    draws=True,
    order=70,
)
