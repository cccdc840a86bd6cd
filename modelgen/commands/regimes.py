"""`modelgen regimes`: the speed x load chart of the motion type and the impacts (a chain per load, lanes)."""

from __future__ import annotations

import argparse
from pathlib import Path
from types import MappingProxyType

import numpy as np

from modelgen.commands import Command
from modelgen.commands.common import _said, speeds_from_text, with_bar
from modelgen.commands.options import (
    load_option,
    locate_option,
    model_options,
    period_options,
    speed_option,
    workers_option,
)
from modelgen.fileio import write_atomic


def add_arguments(p: argparse.ArgumentParser) -> None:
    model_options(p)
    speed_option(
        p, "speeds, start:stop:count or a,b,c (the model's drive.speed)", metavar="SPEEDS", required=True
    )
    load_option(
        p, "loads, start:stop:count or a,b,c (the model's drive.load)", metavar="LOADS", required=True
    )
    p.add_argument("--direction", default="up", choices=("up", "down"), help="order of each load's chain")
    period_options(p)
    locate_option(p)
    workers_option(p)
    p.add_argument("--out", default="results/regimes", help="output folder (default results/regimes)")


def run(args: argparse.Namespace) -> int:
    """The speed x load chart of the motion type and the impacts (a chain per load, lanes)."""
    from modelgen.analysis.regimes import regime_chart
    from modelgen.plots import regime_map
    from modelgen.runtime import load_model

    speeds = speeds_from_text(args.speed, _said(args, "speed"))
    loads = speeds_from_text(args.load, _said(args, "load"))
    model = load_model(args.params, model=args.model, case=args.case)
    ds = with_bar(args.bar_delay, "regime chart", regime_chart)(
        model,
        speeds,
        loads,
        direction=args.direction,
        transient_periods=args.transient,
        record_periods=args.record,
        workers=args.workers,
        scheduler=args.scheduler,
        locate_impacts=args.locate_impacts,
    )
    out = Path(args.out)
    write_atomic(out / "regimes.nc", ds.to_netcdf(None, engine="scipy"))
    png = regime_map(ds, out / "regimes.png")
    kinds, counts = np.unique(ds["motion"].values, return_counts=True)
    print(
        f"regime chart of {model.name}{'' if model.case is None else f', case {model.case}'}: {len(loads)} loads "
        f"x {len(speeds)} speeds, {args.direction} chains, {ds.attrs['lanes']} lanes per kernel call: "
        + ", ".join(f"{k} {c}" for k, c in zip(kinds, counts))
    )
    for q, row in zip(loads, ds["impact"].values):
        first = np.nonzero(row != "no impact")[0]
        where = f"impacts from {model.drive.speed_quantity(speeds[first[0]])}" if len(first) else "no impact"
        print(f"  {model.drive.load_setting(q)}: {where}")
    print(f"chart -> {out / 'regimes.nc'}\nmap -> {png}")
    return 0


COMMAND = Command(
    "regimes",
    "speed x load chart of the motion type and the impacts (a chain per load, lanes)",
    add_arguments,
    run,
    paths=MappingProxyType({"params": "file", "out": "folder"}),
    draws=True,
    order=100,
)
