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
from modelgen.units import length_scale, quantity, span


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


def run(args: argparse.Namespace) -> int:
    """The Campbell diagram (modes, mesh orders, parametric resonances) and the dynamic factor."""
    from modelgen.analysis.dynamic_factor import dynamic_factor_map
    from modelgen.analysis.resonance import campbell_crossings, modes
    from modelgen.analysis.sources import response_sources
    from modelgen.plots import campbell_diagram
    from modelgen.runtime import load_model

    model = load_model(args.params, model=args.model, case=args.case)
    drive, operating = model.drive, model.operating_range
    found = modes(model)
    if args.speed:
        lo, hi = _speed_range(args.speed, _said(args, "speed"))
    elif operating.speeds is not None:  # the parameter file's operating range
        lo, hi = operating.speeds
    else:  # up to 1.5 times the speed at which the mesh frequency meets the highest mode
        lo, hi = 0.0, 1.5 * found[-1].frequency / model.frequency_per_speed
        lo = hi / 200.0
    crossings = campbell_crossings(model, (lo, hi), found=found)
    torque = args.load
    if torque is None:  # the heaviest load the parameter file names, or the model file's default load
        declared = next((d for d in model.generated.declared if d.name == drive["load"]), None)
        torque = max(operating.loads) if operating.loads else (None if declared is None else declared.default)
    df = None
    if torque is not None:
        if args.points < 2:
            raise ParameterError(f"--points {args.points} is refused: it must be at least 2")
        check_items(args.points, f"--points {count_text(args.points)} (speeds of the dynamic-factor map)")
        df = with_bar(args.bar_delay, f"dynamic-factor map, {args.points} speeds", dynamic_factor_map)(
            model, np.linspace(lo, hi, args.points), float(torque)
        )
    marks = tuple((m.speed, f"{m.speed:g}") for m in model.marked_speeds)
    out = Path(args.out)
    orders = max((c.order for c in crossings), default=1)
    png = campbell_diagram(
        found,
        crossings,
        drive,
        model.frequency_per_speed,
        (lo, hi),
        out / "campbell.png",
        orders=orders,
        dynamic_factor=df,
        marks=marks,
    )
    unit = drive["speed_unit"]
    lines = [f"speed_{unit.replace(' ', '')},order,kind,modes,frequency,weight"]
    lines += [
        f"{c.speed:.8g},{c.order},{c.kind},{' '.join(map(str, c.modes))},{c.frequency:.8g},{c.weight:.6g}"
        for c in crossings
    ]
    write_atomic(out / "crossings.csv", "\n".join(lines) + "\n")
    if df is not None:
        # DF: the unloading ratio; rating: max dynamic / static mesh force (ISO 6336-1 K_v)
        head = ",".join(f"DF_{s},radius_{s},rating_{s}" for s in df.sources)
        rows = [
            f"{s:.8g},"
            + ",".join(
                f"{df.factor[k, j]:.6g},{df.radius[k, j]:.8g},{df.rating[k, j]:.6g}"
                for k in range(len(df.sources))
            )
            for j, s in enumerate(df.speeds)
        ]
        write_atomic(
            out / "dynamic-factor.csv", f"speed_{unit.replace(' ', '')},{head}\n" + "\n".join(rows) + "\n"
        )
    case = "" if model.case is None else f", case {model.case}"
    print(
        f"Campbell diagram of {model.name}{case}, {span(drive['speed'], lo, hi, unit)}: {len(crossings)} crossings "
        f"(mesh orders 1..{orders})"
    )
    weightless = [c for c in crossings if c.weight <= 1e-12]
    print(f"{'speed':>10}  {'order':>5}  {'kind':<11}  {'modes':<6}  {'frequency':>10}  {'weight':>9}")
    for c in crossings:
        if c.weight <= 1e-12:
            continue
        print(
            f"{c.speed:10.5g}  {c.order:5d}  {c.kind:<11}  {' '.join(map(str, c.modes)):<6}  {c.frequency:10.5g}  {c.weight:9.3g}"
        )
    if weightless:
        print(
            f"(and {len(weightless)} crossings of weight 0, in crossings.csv: modes without mesh strain, or no parametric input)"
        )
    if model.marked_speeds:
        print(
            "the speeds its source names (marked), with the resonance the in-contact response there meets"
            if df is not None
            else "the speeds its source names (marked):"
        )
        sources = (
            response_sources(model, [m.speed for m in model.marked_speeds], float(torque), found=found)
            if df is not None
            else [None] * len(model.marked_speeds)
        )
        for mark, source in zip(model.marked_speeds, sources):
            hint = ""
            # the resonance from the response (its largest harmonic near a mode), not the nearest crossing
            if source is not None:
                ranked = source.ranked()[:3]
                scale = length_scale(model.generated.mesh_unit, [a for _, a in ranked])
                top = ", ".join(
                    f"order {n} {quantity(a, model.generated.mesh_unit, '.3g', scale=scale)}"
                    for n, a in ranked
                )
                hint = f"; largest harmonics of the response in contact: {top}; " + (
                    "none within 10 % of a mode"
                    if source.order is None
                    else f"order {source.order} "
                    f"({quantity(source.amplitudes[source.order - 1], model.generated.mesh_unit, '.3g', scale=scale)}) "
                    f"meets mode {source.mode} "
                    f"({source.order} f_m = f{source.mode} at {source.crossing_speed:.0f} {unit})"
                )
            print(f"  {mark.speed:6.0f} {unit} {mark.where}: {mark.what}{hint}")
    if df is not None:
        for level, what in (
            (df.separation_level, "teeth separate"),
            (df.backside_level, "back-side contact"),
        ):
            for k, source in enumerate(df.sources):
                speeds = df.reaching(level, source)
                print(
                    f"unloading ratio DF of {source if source != 'all' else 'all inputs'} reaches {level:.3g} ({what}) at: "
                    + (
                        ", ".join(f"{s:.5g}" for s in speeds) + f" {unit}"
                        if len(speeds)
                        else "no speed in the range"
                    )
                )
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
