"""The commands that map a model over two settings: chart, basins and regimes."""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from modelgen.commands.common import _said, grid_from_text, speeds_from_text, with_bar
from modelgen.errors import ParameterError
from modelgen.fileio import write_atomic
from modelgen.units import quantities, quantity, setting, span, unit_text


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
    the steps of the lowest speed, as one call takes), so that a bar counts the factors done."""
    from tqdm import tqdm

    from modelgen.analysis.floquet import StabilityChart, parametric_chart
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


def _chart(args: argparse.Namespace) -> int:
    from modelgen.plots import stability_chart

    speeds = speeds_from_text(args.rpm, _said(args, "rpm"))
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
        f"{span(drive['speed'], speeds.min(), speeds.max(), drive['speed_unit'])}"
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
            unit = unit_text(drive["speed_unit"])
            print(f"  variation {e:g}: unstable at {'; '.join(spans)}{f' {unit}' if unit else ''}")
    print(f"chart -> {png}\nradii -> {out / 'stability-chart.csv'}")
    return 0


def _basins(args: argparse.Namespace) -> int:
    from modelgen.analysis.basins import basins
    from modelgen.analysis.motion import motion_name
    from modelgen.fileio import write_atomic as write
    from modelgen.plots import basin_map
    from modelgen.runtime import load_model

    grid = grid_from_text(args.grid)
    model = load_model(args.params, model=args.model, case=args.case)
    ds = with_bar(args.bar_delay, "basins", basins)(
        model,
        args.rpm,
        args.torque,
        grid=grid,
        transient_periods=args.transient,
        record_periods=args.record,
        workers=args.workers,
    )
    out = Path(args.out)
    write(out / "basins.nc", ds.to_netcdf(None, engine="scipy"))
    png = basin_map(ds, out / "basins.png") if len(grid) == 2 else None
    drive = model.drive
    diverged = float((ds["basin"].values == -1).mean())
    unsettled = int((ds["basin"].values == -2).sum())
    continued = int((ds["transient"].values > ds.attrs["transient_periods"]).sum())
    print(
        f"basins of {model.name}{'' if model.case is None else f', case {model.case}'} at "
        f"{setting(drive['speed'], args.rpm, drive['speed_unit'])}, {setting(drive['load'], args.torque, drive['load_unit'])}: "
        f"{ds.sizes['attractor']} attractor(s) from {ds['basin'].size} initial states "
        f"({ds.attrs['lanes']} lanes per kernel call)"
        + (f"; {100 * diverged:.1f} % diverged" if diverged else "")
    )
    if continued:
        print(
            f"  {continued} run(s) not settled after {ds.attrs['transient_periods']} periods, continued up to "
            f"{ds.attrs['max_transient_periods']}: {unsettled} still not settled (basin -2, no attractor)"
        )
    coordinate = model.generated.mesh_coordinate
    k = list(model.state_names).index(coordinate)
    for a in range(ds.sizes["attractor"]):
        points = ds["points"].values[a, :, k]
        shown = quantities(points[np.isfinite(points)][:4], model.generated.mesh_unit, ".5g")
        rms = quantity(float(ds["delta_rms"].values[a]), model.generated.mesh_unit, ".5g")
        period = int(ds["period"].values[a])
        print(
            f"  attractor {a}: {motion_name(str(ds['kind'].values[a]), period or None)}, basin "
            f"{100 * float(ds['share'].values[a]):.1f} %, rms {coordinate} {rms}"
            + (f"; Poincare {coordinate}: {shown}" if shown else "")
        )
    print(f"basins -> {out / 'basins.nc'}" + (f"\nmap -> {png}" if png else ""))
    return 0


def _regimes(args: argparse.Namespace) -> int:
    from modelgen.analysis.regimes import regime_chart
    from modelgen.plots import regime_map
    from modelgen.runtime import load_model

    speeds = speeds_from_text(args.rpm, _said(args, "rpm"))
    loads = speeds_from_text(args.torque, _said(args, "torque"))
    model = load_model(args.params, model=args.model, case=args.case)
    ds = with_bar(args.bar_delay, "regime chart", regime_chart)(
        model,
        speeds,
        loads,
        direction=args.direction,
        transient_periods=args.transient,
        record_periods=args.record,
        workers=args.workers,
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
        where = (
            f"impacts from {quantity(speeds[first[0]], model.drive['speed_unit'])}"
            if len(first)
            else "no impact"
        )
        print(f"  {setting(model.drive['load'], q, model.drive['load_unit'])}: {where}")
    print(f"chart -> {out / 'regimes.nc'}\nmap -> {png}")
    return 0
