"""The commands that write and run models: regenerate, sweep, simulate and continue."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from modelgen.commands.common import _said, _speed_range, speeds_from_text
from modelgen.errors import Interrupted, ModelgenError, PathError
from modelgen.fileio import write_atomic
from modelgen.resources import generated_dir
from modelgen.units import length_scale, quantity, setting, span


def _regenerate(args: argparse.Namespace) -> int:
    from modelgen.regenerate import generate_all, stale_files, write

    out = Path(args.out) if args.out else generated_dir()
    emitted = generate_all(files=[Path(f) for f in args.model] if args.model else None)
    if args.model and not args.out and not args.check:
        from modelgen.regenerate import MODELS_DIR, SHIPPED_MODELS

        for file, model in zip(args.model, emitted):
            shipped = MODELS_DIR / model.name / "model.toml"
            if model.name in SHIPPED_MODELS and Path(file).resolve() != shipped.resolve():
                raise PathError(
                    f"--model {file} is refused without --out: it names its model '{model.name}', a shipped model, "
                    f"whose files in {out / model.name} it would overwrite; give --out DIR (then load it as "
                    f"--model DIR/{model.name}, or load_model(model='DIR/{model.name}'))"
                )
    if args.check:
        problems = stale_files(out, emitted)
        if problems:
            print("modelgen: generated files are stale; run `modelgen regenerate`:", file=sys.stderr)
            for problem in problems:
                print(f"  {problem}", file=sys.stderr)
            return 1
        print(f"generated files in {out} are up to date ({sum(len(m.files) for m in emitted)} files)")
        return 0
    changed = write(out, emitted)
    for model in emitted:
        print(
            f"{model.name}: {len(model.files)} files in {out / model.name} (input hash {model.input_hash[:12]})"
        )
    print(f"{len(changed)} file(s) changed" if changed else "no file changed")
    return 0


def _sweep(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from modelgen.plots import bifurcation_map
    from modelgen.runtime import load_model
    from modelgen.sweeps import scheduler_address, sweep

    speeds = speeds_from_text(args.rpm, _said(args, "rpm"))
    if args.scheduler is not None:
        scheduler_address(args.scheduler)
    model = load_model(args.params, model=args.model, case=args.case)
    total = len(speeds) * (2 if args.direction == "both" else 1)
    existed = Path(args.out).is_file()  # a finished store: read if it is this sweep's (nothing computed)
    with tqdm(
        total=total,
        unit="speed",
        desc=f"sweep {setting(model.drive['load'], args.torque, model.drive['load_unit'])}",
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
                args.torque,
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


def _simulate(args: argparse.Namespace) -> int:
    from modelgen.plots import run_panels
    from modelgen.runtime import load_model
    from modelgen.simulate import run

    model = load_model(args.params, model=args.model, case=args.case)
    result = run(
        model,
        args.rpm,
        args.torque,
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
    speed_tag = "rpm" if drive["speed_unit"] == "rpm" else drive["speed"]
    load_tag = drive["load_unit"].replace(" ", "") if drive["load_unit"] != "1" else drive["load"]
    stem = f"simulate-{args.rpm:g}{speed_tag}-{args.torque:g}{load_tag}{case}"
    title = (
        f"{model.name}{'' if model.case is None else f', case {model.case}'}: "
        f"{setting(drive['speed'], args.rpm, drive['speed_unit'])}, {setting(drive['load'], args.torque, drive['load_unit'])} "
        f"({result.method}, {result.steps_per_period} steps per mesh period)"
    )
    png = run_panels(
        result,
        model.mesh_frequency(args.rpm),
        model.state_names,
        out / f"{stem}.png",
        mesh_coordinate=model.generated.mesh_coordinate,
        mesh_unit=model.generated.mesh_unit,
        title=title,
    )
    names = [*model.state_names, "mesh_deflection", "mesh_force"]
    table = (
        "time_s,"
        + ",".join(names)
        + "\n"
        + "\n".join(
            f"{k * result.series_dt:.9e}," + ",".join(f"{v:.9e}" for v in row)
            for k, row in enumerate(result.series)
        )
    )
    if args.csv:
        write_atomic(out / f"{stem}.csv", table + "\n")
    d = result.delta
    scale = length_scale(model.generated.mesh_unit, d)
    shown = lambda v: quantity(v, model.generated.mesh_unit, ".4g", scale=scale)  # noqa: E731
    print(
        f"{setting(drive['speed'], args.rpm, drive['speed_unit'])}, {setting(drive['load'], args.torque, drive['load_unit'])}"
        f"{'' if model.case is None else f', case {model.case}'}: {model.generated.mesh_coordinate} rms "
        f"{shown(d.rms)}, mean {shown(d.mean)}, range {shown(d.min)} .. {shown(d.max)}; "
        f"separation in {result.separation_periods} and back-side contact in {result.backside_periods} of {args.record} periods"
    )
    print(f"panels -> {png}" + (f"\ntime series -> {out / (stem + '.csv')}" if args.csv else ""))
    return 0


def _continue(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from modelgen.continuation import check_speed_tol, section_deflections, trace
    from modelgen.plots import continuation_map
    from modelgen.runtime import load_model

    lo, hi = _speed_range(args.rpm, _said(args, "rpm"))
    check_speed_tol(args.speed_tol, lo, hi)
    model = load_model(args.params, model=args.model, case=args.case)
    out = Path(args.out)
    with tqdm(
        total=2 * args.points, unit="speed", desc="sweep up and down", smoothing=0.1, disable=None
    ) as bar:
        traced = trace(
            model,
            args.torque,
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
        deflection = section_deflections(model, b, args.torque)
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
    p = model.parameter_vector(args.torque)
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
