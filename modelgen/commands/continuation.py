"""`modelgen continue`: periodic orbits continued in speed, their branches, folds and period doublings."""

from __future__ import annotations

import argparse
from pathlib import Path
from types import MappingProxyType

import numpy as np

from modelgen.commands import Command
from modelgen.commands.common import _said, _speed_range
from modelgen.commands.options import load_option, model_options, speed_option
from modelgen.fileio import write_atomic
from modelgen.units import setting, span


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
    p.add_argument("--workers", type=int, help="local processes for the sweeps (default: all cores)")
    p.add_argument("--out", default="results/continue", help="output folder (default results/continue)")


def run(args: argparse.Namespace) -> int:
    """Periodic orbits continued in speed, their branches, folds and period doublings."""
    from tqdm import tqdm

    from modelgen.orbits.continuation import check_speed_tol, section_deflections, trace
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
            progress=bar.update,
        )
    drive = model.drive
    width = max((b.period for b in traced.branches), default=1)
    rows = [
        ",".join(
            ["branch", "period", "point", "speed", "stable", "max_abs_multiplier"]
            + [f"section{j}_{model.generated.mesh_coordinate}" for j in range(width)]
            + list(model.state_names)
        )
    ]
    drawn = []
    for i, b in enumerate(traced.branches):
        deflection = section_deflections(model, b, args.load)
        drawn.append((b.rpm, deflection, b.stable, b.period))
        for k in range(len(b.rpm)):
            sections = list(deflection[k]) + [float("nan")] * (width - b.period)
            rows.append(
                ",".join(
                    [
                        str(i),
                        str(b.period),
                        str(k),
                        f"{b.rpm[k]:.10g}",
                        str(int(b.stable[k])),
                        f"{abs(b.multipliers[k][0]):.8g}",
                    ]
                    + [f"{v:.9e}" for v in sections]
                    + [f"{v:.9e}" for v in b.states[k]]
                )
            )
    write_atomic(out / "branches.csv", "\n".join(rows) + "\n")
    events = traced.bifurcations
    lines = ["kind,period,speed,max_abs_multiplier,multipliers"]
    marks = []
    u0 = model.inputs_at_phase([0.0])[0]
    p = model.parameter_vector(args.load)
    for e in events:
        d = float(np.ravel(model.backend("mesh_deflection", e.state, u0, p))[0])
        marks.append((e.kind, e.rpm, d))
        mus = " ".join(f"{m.real:.6g}{m.imag:+.6g}j" for m in e.multipliers[:4])
        lines.append(f"{e.kind},{e.period},{e.rpm:.10g},{abs(e.multipliers[0]):.8g},{mus}")
    write_atomic(out / "bifurcations.csv", "\n".join(lines) + "\n")
    write_atomic(out / "sweep.nc", traced.sweep.to_netcdf(None, engine="scipy"))
    png = continuation_map(traced.sweep, drawn, marks, out / "continuation.png")
    print(
        f"{len(traced.branches)} branch(es), {sum(len(b.rpm) for b in traced.branches)} orbits; "
        f"{len(events)} bifurcation(s):"
    )
    for kind, speed, d in marks:
        print(f"  {kind:16s} at {setting(drive['speed'], speed, drive['speed_unit'], '.6g')}")
    for i, b in enumerate(traced.branches):
        print(
            f"  branch {i}: period-{b.period}, {span(drive['speed'], b.rpm.min(), b.rpm.max(), drive['speed_unit'], '.6g')}, "
            f"{int(b.stable.sum())} of "
            f"{len(b.rpm)} orbits stable; {b.stopped}"
        )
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
