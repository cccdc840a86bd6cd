"""`modelgen basins`: basins of attraction at one speed over a grid of initial states (lanes)."""

from __future__ import annotations

import argparse
from pathlib import Path
from types import MappingProxyType

import numpy as np

from modelgen.commands import Command
from modelgen.commands.common import grid_from_text, with_bar
from modelgen.commands.options import load_option, model_options, period_options, speed_option, workers_option
from modelgen.units import quantities, quantity


def add_arguments(p: argparse.ArgumentParser) -> None:
    model_options(p)
    speed_option(p, "the model's drive.speed (the face gear's pinion rpm)", type=float, required=True)
    load_option(
        p, "the run's load, the model's drive.load (the face gear's T_1 in N m)", type=float, required=True
    )
    p.add_argument(
        "--grid",
        required=True,
        help="name:low:high:count for one or two states, comma-separated "
        "(states as in the sweep Dataset; the others start at 0), e.g. "
        "delta:-2e-4:4e-4:200,delta_dot:-0.2:0.2:200",
    )
    period_options(p)
    workers_option(p)
    p.add_argument("--out", default="results/basins", help="output folder (default results/basins)")


def run(args: argparse.Namespace) -> int:
    """Basins of attraction at one speed over a grid of initial states (lanes)."""
    from modelgen.analysis.basins import basins
    from modelgen.analysis.motion import motion_name
    from modelgen.fileio import write_atomic as write
    from modelgen.plots import basin_map
    from modelgen.runtime import load_model

    grid = grid_from_text(args.grid)
    model = load_model(args.params, model=args.model, case=args.case)
    ds = with_bar(args.bar_delay, "basins", basins)(
        model,
        args.speed,
        args.load,
        grid=grid,
        transient_periods=args.transient,
        record_periods=args.record,
        workers=args.workers,
        scheduler=args.scheduler,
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
        f"{drive.speed_setting(args.speed)}, {drive.load_setting(args.load)}: "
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


COMMAND = Command(
    "basins",
    "basins of attraction at one speed over a grid of initial states (lanes)",
    add_arguments,
    run,
    paths=MappingProxyType({"params": "file", "out": "folder"}),
    draws=True,
    order=90,
)
