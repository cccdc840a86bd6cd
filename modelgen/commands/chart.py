"""`modelgen chart`: the parametric-instability chart of the linear time-varying model (Floquet)."""

from __future__ import annotations

import argparse
from pathlib import Path
from types import MappingProxyType

import numpy as np

from modelgen.commands import Command
from modelgen.commands.common import _said, speeds_from_text
from modelgen.commands.options import model_options, speed_option
from modelgen.errors import ParameterError
from modelgen.fileio import write_atomic


def add_arguments(p: argparse.ArgumentParser) -> None:
    model_options(
        p,
        case_help="the parameter set's case (default: the first whose mesh stiffness varies, the face "
        "gear's 3; its 1 and 2 hold it constant)",
    )
    speed_option(p, "speeds, start:stop:count or a,b,c", required=True)
    p.add_argument(
        "--variation",
        default="0:3:31",
        help="factors on the mesh stiffness's variation, start:stop:count (default 0:3:31)",
    )
    p.add_argument(
        "--input",
        help="the mesh-stiffness input whose variation is scaled (default: the model's mesh stiffness, "
        "the face gear's k_m)",
    )
    p.add_argument("--out", default="results/chart", help="output folder (default results/chart)")


def _varies(model, name: str) -> bool:
    """Whether the model's input `name` varies in the mesh phase (True for an unknown name: the chart
    itself refuses that, naming the inputs)."""
    names = model.generated.inputs
    return name not in names or not model.input_series()[names.index(name)].is_constant


def _chart_model(args: argparse.Namespace):
    """The model the chart scales, the input and a note: the case given, or (none given) the default
    case if its input varies, else the first of the parameter set's cases in which it does."""
    from modelgen.runtime import load_model

    model = load_model(args.params, model=args.model, case=args.case)
    stiffness = args.input or model.generated.mesh_stiffness or "k_m"
    if args.case is not None or _varies(model, stiffness):
        return model, stiffness, ""
    for case in model.parameter_set.cases:
        try:
            other = load_model(args.params, model=args.model, case=case)
        except ParameterError:  # a case the model file does not allow
            continue
        if _varies(other, stiffness):
            note = f" (its default case {model.case!r} holds {stiffness} constant; give --case to choose)"
            return other, stiffness, note
    return model, stiffness, ""  # no case varies it: the chart refuses, naming the input


def _chart_by_factor(model, speeds: np.ndarray, variation: np.ndarray, stiffness: str, delay: float):
    """`parametric_chart`, one variation factor at a time (the rows are independent; every call with
    the steps of the lowest speed, as one call takes), so that a bar counts the factors done.

    Parameters
    ----------
    speeds : array_like, shape (n,)
        The chart's speeds.
    variation : array_like, shape (m,)
        The factors on the mesh stiffness's variation, one row each.
    """
    from tqdm import tqdm

    from modelgen.orbits.floquet import StabilityChart, parametric_chart
    from modelgen.simulate import steps_per_period

    first = parametric_chart(model, speeds, variation[:1], stiffness_input=stiffness)  # refuses first
    steps = steps_per_period(model, float(np.min(speeds)))
    rows = [first.radius]
    with tqdm(total=len(variation), initial=1, unit="factor", desc="chart", disable=None, delay=delay) as bar:
        for e in variation[1:]:
            found = parametric_chart(model, speeds, [e], stiffness_input=stiffness, steps=steps)
            rows.append(found.radius)
            bar.update(1)
    return StabilityChart(first.speeds, variation, np.concatenate(rows))


def run(args: argparse.Namespace) -> int:
    """The parametric-instability chart of the linear time-varying model (Floquet)."""
    from modelgen.plots import stability_chart

    speeds = speeds_from_text(args.speed, _said(args, "speed"))
    variation = speeds_from_text(args.variation, "--variation")
    if np.any(variation < 0) or not np.all(np.isfinite(variation)):
        raise ParameterError(
            f"--variation {args.variation!r} is refused: the factors must be finite and >= 0"
        )
    model, stiffness, note = _chart_model(args)
    drive = model.drive
    chart = _chart_by_factor(model, speeds, variation, stiffness, args.bar_delay)
    print(
        f"parametric chart of {model.name}{'' if model.case is None else f', case {model.case}'}{note}: "
        f"{stiffness}'s variation scaled by {variation.min():g}..{variation.max():g} ({len(variation)} factors), "
        f"{drive.speed_span(speeds.min(), speeds.max())}"
    )
    out = Path(args.out)
    lines = ["variation," + ",".join(f"{s:.10g}" for s in speeds)]
    lines += [f"{e:.10g}," + ",".join(f"{r:.10g}" for r in row) for e, row in zip(variation, chart.radius)]
    write_atomic(out / "stability-chart.csv", "\n".join(lines) + "\n")
    png = stability_chart(chart, model.drive, out / "stability-chart.png")
    unstable = chart.unstable
    print(
        f"{int(unstable.sum())} of {unstable.size} (variation, speed) points parametrically unstable "
        f"(spectral radius > 1); largest radius {chart.radius.max():.4g}"
    )
    for e, row in zip(variation, unstable):
        if row.any():
            runs = np.split(np.nonzero(row)[0], np.nonzero(np.diff(np.nonzero(row)[0]) > 1)[0] + 1)
            spans = [
                f"{speeds[r[0]]:g}" if len(r) == 1 else f"{speeds[r[0]]:g}-{speeds[r[-1]]:g}" for r in runs
            ]
            unit = drive.speed_unit_text()
            print(f"  variation {e:g}: unstable at {'; '.join(spans)}{f' {unit}' if unit else ''}")
    print(f"chart -> {png}\nradii -> {out / 'stability-chart.csv'}")
    return 0


COMMAND = Command(
    "chart",
    "parametric-instability chart of the linear time-varying model (Floquet)",
    add_arguments,
    run,
    paths=MappingProxyType({"params": "file", "out": "folder"}),
    draws=True,
    order=80,
)
