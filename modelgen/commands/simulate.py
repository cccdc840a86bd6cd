"""`modelgen simulate`: one speed, its time series, phase portrait and spectrum."""

from __future__ import annotations

import argparse
from pathlib import Path
from types import MappingProxyType

from modelgen.commands import Command
from modelgen.commands.common import run_load
from modelgen.commands.options import run_options, speed_option
from modelgen.errors import ModelgenError
from modelgen.fileio import write_atomic
from modelgen.units import length_scale, quantity


def add_arguments(p: argparse.ArgumentParser) -> None:
    run_options(p)
    speed_option(
        p, "the model's drive.speed (the face gear's pinion rpm, the spur's Omega)", type=float, required=True
    )
    p.add_argument("--out", default="results", help="output folder (default: results)")
    p.add_argument(
        "--csv",
        action="store_true",
        help="also write every sample of the recorded periods as CSV (tens of MB at the default 100 periods)",
    )


def run(args: argparse.Namespace) -> int:
    """One speed, its time series, phase portrait and spectrum."""
    from modelgen.plots import run_panels
    from modelgen.runtime import load_model
    from modelgen.simulate import run as run_once

    model = load_model(args.params, model=args.model, case=args.case)
    args.load = run_load(args, model)
    result = run_once(
        model,
        args.speed,
        args.load,
        transient_periods=args.transient,
        record_periods=args.record,
        method=args.method,
        locate_impacts=args.locate_impacts,
        series_stride=1,
    )
    if result.diverged:
        raise ModelgenError(f"the run diverged: {result.reason}")
    out = Path(args.out)
    drive = model.drive
    case = "" if model.case is None else f"-case{model.case}"
    speed_tag = drive.speed_tag()
    load_tag = drive.load_tag()
    stem = f"simulate-{args.speed:g}{speed_tag}-{args.load:g}{load_tag}{case}"
    title = (
        f"{model.name}{'' if model.case is None else f', case {model.case}'}: "
        f"{drive.speed_setting(args.speed)}, {drive.load_setting(args.load)} "
        f"({result.method}, {result.steps_per_period} steps per mesh period)"
    )
    png = run_panels(
        result,
        model.mesh_frequency(args.speed),
        model.state_names,
        out / f"{stem}.png",
        mesh_coordinate=model.generated.mesh_coordinate,
        mesh_unit=model.generated.mesh_unit,
        title=title,
    )
    meshes = model.generated.mesh_names
    if len(meshes) > 1:  # the samples hold every mesh's deflection, then every mesh's force
        names = [*model.state_names, *(f"deflection_{m}" for m in meshes), *(f"force_{m}" for m in meshes)]
    else:
        names = [*model.state_names, "mesh_deflection", "mesh_force"]
    table = (
        "time_s,"
        + ",".join(names)
        + "\n"
        + "\n".join(
            f"{k * result.sample_interval:.9e}," + ",".join(f"{v:.9e}" for v in row)
            for k, row in enumerate(result.samples)
        )
    )
    if args.csv:
        write_atomic(out / f"{stem}.csv", table + "\n")
    setting = (
        f"{drive.speed_setting(args.speed)}, {drive.load_setting(args.load)}"
        f"{'' if model.case is None else f', case {model.case}'}"
    )
    if len(meshes) > 1:
        print(f"{setting}, {len(meshes)} meshes:")
        for mesh in result.meshes:
            print(
                "  "
                + _mesh_line(
                    model.generated.mesh_unit,
                    mesh.name,
                    mesh.delta,
                    mesh.separation_periods,
                    mesh.backside_periods,
                    args.record,
                )
            )
    else:
        print(
            f"{setting}: "
            + _mesh_line(
                model.generated.mesh_unit,
                model.generated.mesh_coordinate,
                result.delta,
                result.separation_periods,
                result.backside_periods,
                args.record,
            )
        )
    print(f"panels -> {png}" + (f"\ntime series -> {out / (stem + '.csv')}" if args.csv else ""))
    return 0


def _mesh_line(unit: str, name: str, d, separated: int, backside: int, periods: int) -> str:
    """One mesh's deflection (rms, mean, range) and its periods of separation and back-side contact."""
    scale = length_scale(unit, d)
    shown = lambda v: quantity(v, unit, ".4g", scale=scale)  # noqa: E731
    return (
        f"{name} rms {shown(d.rms)}, mean {shown(d.mean)}, range {shown(d.min)} .. {shown(d.max)}; "
        f"separation in {separated} and back-side contact in {backside} of {periods} periods"
    )


COMMAND = Command(
    "simulate",
    "one speed: time series, phase portrait, spectrum",
    add_arguments,
    run,
    paths=MappingProxyType({"params": "file", "out": "folder"}),
    draws=True,
    order=50,
)
