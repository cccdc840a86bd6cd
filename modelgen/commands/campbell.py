"""`modelgen campbell`: the Campbell diagram (modes, mesh orders, parametric resonances) and the dynamic factor."""

from __future__ import annotations

import argparse
from pathlib import Path
from types import MappingProxyType

import numpy as np

from modelgen.commands import Command
from modelgen.commands.common import _said, _speed_range, with_bar
from modelgen.commands.options import load_option, model_options, speed_option
from modelgen.errors import ParameterError
from modelgen.fileio import write_atomic
from modelgen.limits import check_items, count_text


def add_arguments(p: argparse.ArgumentParser) -> None:
    model_options(p)
    speed_option(
        p,
        "speed range low:high (default: the parameter file's operating range, 100:10000 rpm for the "
        "face gear; else up to 1.5x "
        "the speed where the mesh frequency meets the highest mode)",
    )
    load_option(
        p,
        "load of the dynamic-factor map (default: the parameter file's heaviest, 600 N m for the face gear; "
        "else the load's declared default)",
        type=float,
    )
    p.add_argument("--points", type=int, default=400, help="speeds of the dynamic-factor map (default 400)")
    p.add_argument("--out", default="results/campbell", help="output folder (default results/campbell)")


def _speed_range_of(args: argparse.Namespace, model, found) -> tuple[float, float]:
    """--speed, else the parameter file's operating range, else up to 1.5 times the speed at which
    the mesh frequency meets the highest mode."""
    if args.speed:
        return _speed_range(args.speed, _said(args, "speed"))
    if model.operating_range.speeds is not None:
        return model.operating_range.speeds
    hi = 1.5 * found[-1].frequency / model.frequency_per_speed
    return hi / 200.0, hi


def _load_of(args: argparse.Namespace, model) -> float | None:
    """--load, else the heaviest load the parameter file names, else the model file's default load."""
    if args.load is not None:
        return args.load
    operating = model.operating_range
    declared = next((d for d in model.generated.declared if d.name == model.drive.load), None)
    return max(operating.loads) if operating.loads else (None if declared is None else declared.default)


def run(args: argparse.Namespace) -> int:
    """The Campbell diagram (modes, mesh orders, parametric resonances) and the dynamic factor."""
    from modelgen.analysis.campbell_report import campbell_text, crossings_table, dynamic_factor_table
    from modelgen.analysis.dynamic_factor import dynamic_factor_map
    from modelgen.analysis.resonance import campbell_crossings, modes
    from modelgen.plots import campbell_diagram
    from modelgen.runtime import load_model

    model = load_model(args.params, model=args.model, case=args.case)
    drive = model.drive
    found = modes(model)
    lo, hi = _speed_range_of(args, model, found)
    crossings = campbell_crossings(model, (lo, hi), found=found)
    load = _load_of(args, model)
    df = None
    if load is not None:
        if args.points < 2:
            raise ParameterError(f"--points {args.points} is refused: it must be at least 2")
        check_items(args.points, f"--points {count_text(args.points)} (speeds of the dynamic-factor map)")
        df = with_bar(args.bar_delay, f"dynamic-factor map, {args.points} speeds", dynamic_factor_map)(
            model, np.linspace(lo, hi, args.points), float(load)
        )
    out = Path(args.out)
    png = campbell_diagram(
        found,
        crossings,
        drive,
        model.frequency_per_speed,
        (lo, hi),
        out / "campbell.png",
        orders=max((c.order for c in crossings), default=1),
        dynamic_factor=df,
        marks=tuple((m.speed, f"{m.speed:g}") for m in model.marked_speeds),
    )
    write_atomic(out / "crossings.csv", crossings_table(crossings, drive.speed_unit))
    if df is not None:
        write_atomic(out / "dynamic-factor.csv", dynamic_factor_table(df, drive.speed_unit))
    print("\n".join(campbell_text(model, found, crossings, (lo, hi), df, load)))
    print(
        f"figure -> {png}\ncrossings -> {out / 'crossings.csv'}"
        + ("" if df is None else f"\ndynamic factor -> {out / 'dynamic-factor.csv'}")
    )
    return 0


COMMAND = Command(
    "campbell",
    "Campbell diagram (modes, mesh orders, parametric resonances) and dynamic factor",
    add_arguments,
    run,
    paths=MappingProxyType({"params": "file", "out": "folder"}),
    draws=True,
    order=30,
)
