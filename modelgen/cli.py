"""The `modelgen` command: a thin layer that turns arguments into calls and errors into one line."""

from __future__ import annotations

import argparse
import contextlib
import json
import logging
import re
import sys
import threading
import time
import warnings
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np

from modelgen.errors import Interrupted, ModelgenError, ParameterError, PathError
from modelgen.fileio import check_input_file, check_output_file, check_output_folder, write_atomic
from modelgen.limits import check_array, check_items, count_text
from modelgen.resources import DEFAULT_MODEL, generated_dir
from modelgen.units import length_scale, quantities, quantity, setting, span, unit_text

MODEL_HELP = (
    "a shipped model (facegear, facegear8, spur) or the folder of a generated model "
    "(what `modelgen regenerate --model FILE --out DIR` writes as DIR/NAME)"
)


def version_text() -> str:
    """'modelgen 0.1.0; generated/ written with sympy 1.14.0 (facegear, spur)': the package's version and
    sympy's that wrote the shipped generated models (their model.json), without importing sympy."""
    from importlib import metadata

    from modelgen.version import __version__

    written: dict[str, list[str]] = {}
    for info in sorted(generated_dir().glob("*/model.json")):
        try:
            found = str(json.loads(info.read_text()).get("sympy_version") or "an unrecorded version")
        except (OSError, ValueError):
            found = "an unreadable model.json"
        written.setdefault(found, []).append(info.parent.name)
    if not written:
        return f"modelgen {__version__}; no generated model in {generated_dir()}"
    parts = [f"sympy {found} ({', '.join(names)})" for found, names in written.items()]
    text = f"modelgen {__version__}; generated/ written with {' and '.join(parts)}"
    try:
        installed = metadata.version("sympy")
    except metadata.PackageNotFoundError:
        installed = None
    if installed is not None and set(written) != {installed}:
        text += f"; sympy {installed} is installed"
    return text


class _Version(argparse.Action):
    """--version: `version_text()`, then exit 0."""

    def __init__(self, option_strings, dest=argparse.SUPPRESS, default=argparse.SUPPRESS, help=None):
        super().__init__(option_strings, dest, nargs=0, default=default, help=help)

    def __call__(self, parser, namespace, values, option_string=None):
        print(version_text())
        parser.exit()


BAR_DELAY = 2.0  # seconds before a progress bar shows: a quick step shows none


@contextlib.contextmanager
def _busy(desc: str) -> Iterator:
    """A progress bar on stderr for a step that reports no progress of its own: its description and
    the time elapsed, refreshed twice a second, shown after 2 s. As tqdm decides (disable=None): never
    where stderr is no terminal (a pipe, a log, the tests), so printed output stays clean."""
    from tqdm import tqdm

    bar = tqdm(desc=desc, bar_format="{desc} [{elapsed}]", disable=None, delay=BAR_DELAY, leave=False)
    stop = threading.Event()

    def tick() -> None:
        while not stop.wait(0.5):
            bar.update(0)  # redrawn (the elapsed time) once BAR_DELAY has passed, as tqdm's delay says

    ticker = threading.Thread(target=tick, daemon=True)
    if not bar.disable:
        ticker.start()
    try:
        yield bar
    finally:
        stop.set()
        if ticker.is_alive():
            ticker.join()
        bar.close()


def _with_bar(desc: str, function: Callable) -> Callable:
    """`function`, run under `_busy(desc)` (a call that reports no progress of its own)."""

    def call(*args, **kwargs):
        with _busy(desc):
            return function(*args, **kwargs)

    return call


def _case(text: str) -> object:
    return int(text) if text.isdigit() else text


class _Said(argparse.Action):
    """Stores the value and the option string the user typed (--speed or --rpm), so that an error
    names the option as it was given."""

    def __call__(self, parser, namespace, values, option_string=None):
        setattr(namespace, self.dest, values)
        setattr(namespace, f"said_{self.dest}", option_string)


def _said(args: argparse.Namespace, dest: str) -> str:
    """The option string the user gave for `dest` (its first name if none was given)."""
    return getattr(args, f"said_{dest}", None) or {"rpm": "--speed", "torque": "--load"}[dest]


def speeds_from_text(text: str, option: str = "--speed") -> np.ndarray:
    """'start:stop:count' (inclusive, like numpy.linspace) or a comma-separated list of numbers."""
    try:
        if ":" in text:
            start, stop, count = text.split(":")
            if not float(count).is_integer() or int(float(count)) < 1:
                raise ValueError
            check_array(float(count), 8, f"{option} {text!r} ({float(count):.3g} speeds)")
            return np.linspace(float(start), float(stop), int(float(count)))
        return np.array([float(x) for x in text.split(",")])
    except ValueError:
        raise ParameterError(
            f"{option} {text!r} is refused: give start:stop:count (e.g. 100:10000:991) or a list a,b,c"
        ) from None


def _regenerate(args: argparse.Namespace) -> int:
    from modelgen.regenerate import generate_all, stale_files, write

    out = Path(args.out) if args.out else generated_dir()
    emitted = generate_all(files=[Path(f) for f in args.model] if args.model else None)
    if args.model and not args.out and not args.check:
        from modelgen.regenerate import SHIPPED_MODELS, MODELS_DIR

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


def _modes(args: argparse.Namespace) -> int:
    from modelgen.analysis.resonance import modes
    from modelgen.runtime import load_model

    model = load_model(args.params, model=args.model, case=args.case)
    found = modes(model)
    reference = model.reference  # a published table its parameter set compares this model with (Table 3)
    table = list(reference.natural_frequencies_hz) if reference else []
    rows = []
    for i, m in enumerate(found):
        ref = table[i] if i < len(table) else None
        rows.append(
            {
                "mode": m.number,
                "frequency_hz": float(m.frequency),
                "reference_hz": ref,
                "relative_error": None if ref is None else float((m.frequency - ref) / ref),
                "mesh_participation": None if np.isnan(m.mesh_participation) else float(m.mesh_participation),
                "damping_ratio": None if np.isnan(m.damping_ratio) else float(m.damping_ratio),
            }
        )
    if args.json:
        print(
            json.dumps(
                {
                    "model": model.name,
                    "case": model.case,
                    "backend": model.backend.name,
                    "parameters": model.params.path,
                    "reference": reference.label if reference else None,
                    "modes": rows,
                },
                indent=2,
            )
        )
        return 0
    physical = model.generated.mesh_unit == "m"
    print(
        f"Natural frequencies of {model.name} (linearised in mesh contact at the inputs' means; backend {model.backend.name})"
    )
    ref_head = f"  {reference.label + ' (Hz)':>12}  {'rel. error':>10}" if table else ""
    print(
        f"{'mode':>4}  {'model (Hz)' if physical else 'frequency':>11}{ref_head}  {'mesh strain':>11}  {'damping':>8}"
        + ("" if physical else "   (nondimensional: per unit time)")
    )
    for row in rows:
        value = f"{row['frequency_hz']:11.1f}" if physical else f"{row['frequency_hz']:11.5g}"
        ref = ""
        if table:
            ref = "" if row["reference_hz"] is None else f"{row['reference_hz']:12.0f}"
            err = "" if row["relative_error"] is None else f"{100 * row['relative_error']:+9.3f}%"
            ref = f"  {ref:>12}  {err:>10}"
        share = row["mesh_participation"]
        if share is None:  # a rigid-body mode has no strain; otherwise the share could not be measured
            share = "rigid" if row["frequency_hz"] == 0 else "n/a"
        else:
            share = f"{100 * (share if abs(share) > 1e-12 else 0.0):10.2f}%"
        zeta = "" if row["damping_ratio"] is None else f"{100 * row['damping_ratio']:7.3f}%"
        print(f"{row['mode']:>4}  {value}{ref}  {share:>11}  {zeta:>8}")
    if table:
        worst = max(abs(r["relative_error"]) for r in rows if r["relative_error"] is not None)
        print(f"largest deviation from {reference.label}: {100 * worst:.3f} %")
    print("mesh strain: the mode's share of strain energy in the mesh spring; damping: modal damping ratio")
    return 0


def _speed_range(text: str, option: str = "--speed") -> tuple[float, float]:
    parts = text.split(":")
    try:
        if len(parts) != 2:
            raise ValueError
        lo, hi = float(parts[0]), float(parts[1])
        if not (0 < lo < hi) or not np.isfinite(hi):
            raise ValueError
    except ValueError:
        raise ParameterError(
            f"{option} {text!r} is refused: give low:high with 0 < low < high (e.g. 5500:7500)"
        ) from None
    return lo, hi


def _campbell(args: argparse.Namespace) -> int:
    from modelgen.analysis.dynamic_factor import dynamic_factor_map
    from modelgen.analysis.resonance import campbell_crossings, modes
    from modelgen.analysis.sources import response_sources
    from modelgen.plots import campbell_diagram
    from modelgen.runtime import load_model

    model = load_model(args.params, model=args.model, case=args.case)
    drive, operating = model.drive, model.operating_range
    found = modes(model)
    if args.rpm:
        lo, hi = _speed_range(args.rpm, _said(args, "rpm"))
    elif operating.speeds is not None:  # the parameter file's operating range
        lo, hi = operating.speeds
    else:  # up to 1.5 times the speed at which the mesh frequency meets the highest mode
        lo, hi = 0.0, 1.5 * found[-1].frequency / model.frequency_per_speed
        lo = hi / 200.0
    crossings = campbell_crossings(model, (lo, hi), found=found)
    torque = args.torque
    if torque is None:  # the heaviest load the parameter file names, or the model file's default load
        declared = next((d for d in model.generated.declared if d.name == drive["load"]), None)
        torque = max(operating.loads) if operating.loads else (None if declared is None else declared.default)
    df = None
    if torque is not None:
        if args.points < 2:
            raise ParameterError(f"--points {args.points} is refused: it must be at least 2")
        check_items(args.points, f"--points {count_text(args.points)} (speeds of the dynamic-factor map)")
        df = _with_bar(f"dynamic-factor map, {args.points} speeds", dynamic_factor_map)(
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


def _tca(args: argparse.Namespace) -> int:
    from modelgen.geometry.arm import fit_arm
    from modelgen.geometry.modification_fit import calibrate_modification
    from modelgen.geometry.limits import check_radial_limits, checked_design
    from modelgen.geometry.tca import tooth_contact_analysis
    from modelgen.parameter_sets import find
    from modelgen.plots import arm_of_meshing_force, contact_path
    from modelgen.runtime import GeneratedModel

    # the TCA reads the design data of the default model's parameter set (the face gear's parameter file)
    params = find(GeneratedModel.read(DEFAULT_MODEL).drive["parameter_set"]).resolve(args.params, None)
    values = dict(params.values)
    if args.calibrate:
        cal = _with_bar("calibrating the modification", calibrate_modification)(values)
        print(
            f"calibrated profile_modification_per_mm = {cal.modification:.4g} (arm {cal.arm_range[0]:.2f} .. "
            f"{cal.arm_range[1]:.2f} mm against the target {cal.target[0]} .. {cal.target[1]} mm, rms misfit {cal.misfit:.2f} mm)"
        )
        values["profile_modification_per_mm"] = cal.modification
    design = checked_design(values, modified=args.modified)
    limits = check_radial_limits(design)
    result = _with_bar("tooth contact analysis", tooth_contact_analysis)(design)
    kind = "modified" if args.modified else "standard"
    print(
        f"{kind} drive: N_p = {design.teeth_pinion}, N_s = {design.teeth_shaper}, N_g = {design.teeth_face_gear}, "
        f"modification a = {design.modification:g} /mm; {result.contact} contact"
    )
    print(
        f"face width {design.inner_radius:g} .. {design.outer_radius:g} mm; limits: undercut below "
        f"{limits.undercut_radius:.3f} mm, pointed beyond {limits.pointed_radius:.3f} mm"
    )
    lo, hi = result.active
    print(f"active cycle: pinion rotation {np.degrees(lo):.3f} .. {np.degrees(hi):.3f} deg")
    print(f"{'phi_1 (deg)':>11} {'TE (µrad)':>10} {'r_m (mm)':>9} {'z_2 (mm)':>9}  edge")
    active = result.in_active()
    for p, keep in list(zip(result.points, active))[:: max(1, len(result.points) // 25)]:
        if keep:
            print(
                f"{np.degrees(p.phi_1):11.3f} {p.transmission_error * 1e6:10.2f} {p.arm:9.3f} "
                f"{p.face_point[2]:9.3f}  {', '.join(p.edges)}"
            )
    arms = result.arm[active]
    print(
        f"arm of meshing force over the active cycle: {arms.min():.3f} .. {arms.max():.3f} mm (mean {arms.mean():.3f})"
    )
    edges = result.edge_contacts()
    print(
        "edge contact: " + (", ".join(sorted({e for _, e in edges})) if edges else "none in the active cycle")
    )
    fit = (
        fit_arm(result, params["contact_ratio"], params["arm_harmonics"])
        if result.contact == "point"
        else None
    )
    if fit is not None:
        mean = params["r_m"]
        print(
            f"eq 36 series with {params['arm_harmonics']} harmonics (TCA mean {fit.series.mean:.3f} mm; the "
            f"model keeps r_m = {mean * 1e3:g} mm):"
        )
        print("arm_harmonic_amplitudes = [" + ", ".join(f"{s * 1e-3:.6e}" for s in fit.series.sin) + "]")
        print("arm_harmonic_cos_amplitudes = [" + ", ".join(f"{c * 1e-3:.6e}" for c in fit.series.cos) + "]")
        print(
            f"fit error over the cycle: max {100 * fit.max_error:.2f} %, rms {100 * fit.rms_error:.2f} % of the mean arm"
            " (the arm jumps at the transfer to the next pair; a finite series overshoots there)"
        )
    out = Path(args.out)
    print(
        f"figures -> {contact_path(result, out / f'fig3a-contact-{kind}.png')}, "
        f"{arm_of_meshing_force(result, fit, out / f'fig3b-arm-{kind}.png')}"
    )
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


def _chart_by_factor(model, speeds: np.ndarray, variation: np.ndarray, stiffness: str):
    """`parametric_chart`, one variation factor at a time (the rows are independent; every call with
    the steps of the lowest speed, as one call takes), so that a bar counts the factors done."""
    from tqdm import tqdm

    from modelgen.analysis.floquet import StabilityChart, parametric_chart
    from modelgen.simulate import steps_per_period

    first = parametric_chart(model, speeds, variation[:1], stiffness_input=stiffness)  # refuses first
    steps = steps_per_period(model, float(np.min(speeds)))
    rows = [first.radius]
    with tqdm(
        total=len(variation), initial=1, unit="factor", desc="chart", disable=None, delay=BAR_DELAY
    ) as bar:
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
    chart = _chart_by_factor(model, speeds, variation, stiffness)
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


def grid_from_text(text: str) -> dict[str, tuple[float, float, int]]:
    """'name:low:high:count[,name:low:high:count]' -> {name: (low, high, count)}."""
    grid = {}
    for part in text.split(","):
        pieces = part.strip().split(":")
        try:
            if len(pieces) != 4 or not pieces[0] or not float(pieces[3]).is_integer():
                raise ValueError
            name, low, high, count = pieces[0], float(pieces[1]), float(pieces[2]), int(float(pieces[3]))
        except ValueError:
            raise ParameterError(
                f"--grid {text!r} is refused: give name:low:high:count for one or two states, comma-separated "
                "(e.g. delta:-2e-4:4e-4:200,delta_dot:-0.2:0.2:200)"
            ) from None
        if name in grid:
            raise ParameterError(f"--grid {text!r} is refused: state {name!r} is given twice")
        grid[name] = (low, high, count)
    check_array(float(np.prod([c for _, _, c in grid.values()])), 8, f"--grid {text!r}")
    return grid


def _basins(args: argparse.Namespace) -> int:
    from modelgen.analysis.basins import basins
    from modelgen.analysis.motion import motion_name
    from modelgen.fileio import write_atomic as write
    from modelgen.plots import basin_map
    from modelgen.runtime import load_model

    grid = grid_from_text(args.grid)
    model = load_model(args.params, model=args.model, case=args.case)
    ds = _with_bar("basins", basins)(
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
    ds = _with_bar("regime chart", regime_chart)(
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


def _reproduce(args: argparse.Namespace) -> int:
    from modelgen.reproduce import reproduce

    with _busy("reproduce") as bar:

        def log(message: str) -> None:
            """A stage begins: its line printed (above the bar), its words on the bar."""
            bar.write(message, file=sys.stdout)
            bar.set_description_str(f"reproduce, stage {bar.n + 1}: {message[:50]}")
            bar.update(1)

        report = reproduce(Path(args.out), quick=args.quick, workers=args.workers, log=log)
    print(f"report -> {report}")
    return 0


def _calibrate(args: argparse.Namespace) -> int:
    from modelgen.calibration import (
        CALIBRATION_FILE,
        PHENOMENA,
        SCREEN_SPACE,
        calibrate,
        combinations,
        is_baseline,
    )
    from modelgen.calibration import write_outcome

    candidates = calibrate(
        top=args.top, confirm=args.confirm, transient=args.transient, workers=args.workers, log=print
    )
    best = candidates[0]
    print(
        f"{len(candidates)} candidates swept; best scores {best.score:.2f} of {len(PHENOMENA)} on {best.speeds} speeds "
        f"with {best.values}"
    )
    for c in candidates:
        if is_baseline(c.values):
            print(
                f"  the reference values on case {c.values['case']} score {c.score:.2f} on {c.speeds} speeds"
            )
    for name, shown in zip(PHENOMENA, best.shown):
        print(f"  {shown:.1f}  {name}")
    path = write_outcome(candidates, Path(args.out), screened=len(combinations(SCREEN_SPACE)))
    print(f"search -> {path} (the package's own record, read by reproduce, is {CALIBRATION_FILE})")
    return 0


CASE_HELP = "the parameter set's case (the face gear's: 1 (default), 2, 3 or unmodified)"


def _model_options(p: argparse.ArgumentParser, case_help: str = CASE_HELP) -> None:
    """--model, --case, --params: which generated model, its case and its parameter file."""
    p.add_argument("--model", default=DEFAULT_MODEL, help=MODEL_HELP)
    p.add_argument("--case", type=_case, help=case_help)
    p.add_argument("--params", help="parameter TOML file (default: the reference set)")


def _locate_option(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--locate-impacts",
        action="store_true",
        help="rk4: split each step where delta crosses +-B at "
        "the crossing (accurate through impacts; about 1.1-1.3x the cost)",
    )


def _period_options(p: argparse.ArgumentParser) -> None:
    """--transient, --record: the mesh periods each run throws away, then records."""
    p.add_argument("--transient", type=int, default=300, help="transient mesh periods")
    p.add_argument("--record", type=int, default=100, help="recorded mesh periods")


def _workers_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--workers", type=int, help="local processes (default: all cores)")


class _DefaultsInHelp(argparse.HelpFormatter):
    """Every option's default at the end of its help (argparse's own, without None and False)."""

    def _get_help_string(self, action):
        text = action.help or ""
        if action.default in (None, False, argparse.SUPPRESS) or not action.option_strings:
            return text
        return f"{text} (default: %(default)s)"


_STATED_DEFAULT = re.compile(r"\s*\(default:? [^()]*(\([^()]*\)[^()]*)*\)")


def _defaults_in_help(parser: argparse.ArgumentParser) -> argparse.ArgumentParser:
    """One way of stating defaults: the help texts' own "(default ...)" give way to the formatter's."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                _defaults_in_help(sub)
        elif action.help and action.default not in (None, False, argparse.SUPPRESS):
            action.help = _STATED_DEFAULT.sub("", action.help)
    parser.formatter_class = _DefaultsInHelp
    return parser


def parser() -> argparse.ArgumentParser:
    return _defaults_in_help(_parser())


class _OneLineParser(argparse.ArgumentParser):
    """argparse, whose refusals are one line like every other error (`--help` shows the usage)."""

    def error(self, message: str):
        self.exit(2, f"modelgen: error: {self.prog}: {message} (see --help)\n")


def _parser() -> argparse.ArgumentParser:
    top = _OneLineParser(prog="modelgen", description=__doc__)
    top.add_argument(
        "--version",
        action=_Version,
        help="print the package's version and the sympy version that wrote generated/, and exit",
    )
    top.add_argument(
        "-v", "--verbose", action="store_true", help="log what each stage does and how long it takes"
    )
    sub = top.add_subparsers(dest="command", required=True)
    regen = sub.add_parser(
        "regenerate", help="rewrite generated/ (derivation docs, C, CasADi) deterministically"
    )
    regen.add_argument("--check", action="store_true", help="write nothing; exit 1 naming the stale files")
    regen.add_argument(
        "--out", help="output folder (default: generated/ of this checkout or of the installed package)"
    )
    regen.add_argument(
        "--model",
        action="append",
        help="a model file (TOML) to generate instead of the shipped models; repeatable",
    )
    regen.set_defaults(run=_regenerate, paths={"model": "file", "out": "folder"})
    modes = sub.add_parser(
        "modes",
        help="natural frequencies, mesh strain and damping of each mode (beside a reference table where the "
        "parameter set has one: the face gear's Table 3)",
    )
    _model_options(modes)
    modes.add_argument("--json", action="store_true", help="print JSON")
    modes.set_defaults(run=_modes, paths={"params": "file"})

    camp = sub.add_parser(
        "campbell", help="Campbell diagram (modes, mesh orders, parametric resonances) and dynamic factor"
    )
    _model_options(camp)
    camp.add_argument(
        "--speed",
        "--rpm",
        dest="rpm",
        action=_Said,
        metavar="SPEED",
        help="speed range low:high (default: the parameter file's operating range, 100:10000 rpm for the "
        "face gear; else up to 1.5x "
        "the speed where the mesh frequency meets the highest mode)",
    )
    camp.add_argument(
        "--load",
        "--torque",
        dest="torque",
        action=_Said,
        metavar="LOAD",
        type=float,
        help="load of the dynamic-factor map (default: the parameter file's heaviest, 600 N m for the face gear; "
        "else the load's declared default)",
    )
    camp.add_argument(
        "--points", type=int, default=400, help="speeds of the dynamic-factor map (default 400)"
    )
    camp.add_argument("--out", default="results/campbell", help="output folder (default results/campbell)")
    camp.set_defaults(run=_campbell, paths={"params": "file", "out": "folder"})

    def common(p: argparse.ArgumentParser) -> None:
        _model_options(p)
        p.add_argument(
            "--load",
            "--torque",
            dest="torque",
            action=_Said,
            metavar="LOAD",
            type=float,
            required=True,
            help="the run's load, the model's drive.load (the face gear's pinion "
            "torque T_1 in N m, the spur's F_m)",
        )
        _period_options(p)
        p.add_argument(
            "--method", default="rk4", help="rk4 (generated C, default) or cvodes (CasADi, adaptive)"
        )
        _locate_option(p)

    sw = sub.add_parser("sweep", help="speed sweep: Poincare sections and per-speed figures to NetCDF")
    common(sw)
    sw.add_argument(
        "--speed",
        "--rpm",
        dest="rpm",
        action=_Said,
        metavar="SPEED",
        required=True,
        help="speeds, start:stop:count (e.g. 100:10000:991) or a,b,c, of the "
        "model's drive.speed (the face gear's pinion rpm, the spur's Omega)",
    )
    sw.add_argument("--direction", default="independent", help="independent, up, down or both")
    sw.add_argument("--out", required=True, help="NetCDF file; an interrupted sweep resumes from it")
    _workers_option(sw)
    sw.add_argument("--scheduler", help="address of a Dask scheduler (tcp://host:port) to run on")
    sw.add_argument("--plot", help="write the bifurcation map to this PNG")
    sw.add_argument(
        "--no-lanes",
        action="store_true",
        help="run independent speeds one by one with the scalar "
        "kernel (default: W neighbouring speeds per call of the lane kernel, W = 8 on AVX-512)",
    )
    sw.set_defaults(run=_sweep, paths={"params": "file", "out": "output", "plot": "output"})

    sim = sub.add_parser("simulate", help="one speed: time series, phase portrait, spectrum")
    common(sim)
    sim.add_argument(
        "--speed",
        "--rpm",
        dest="rpm",
        action=_Said,
        metavar="SPEED",
        type=float,
        required=True,
        help="the model's drive.speed (the face gear's pinion rpm, the spur's Omega)",
    )
    sim.add_argument("--out", default="results", help="output folder (default: results)")
    sim.add_argument(
        "--csv",
        action="store_true",
        help="also write every sample of the recorded periods as CSV (tens of MB at the default 100 periods)",
    )
    sim.set_defaults(run=_simulate, paths={"params": "file", "out": "folder"})

    tca = sub.add_parser(
        "tca", help="tooth contact analysis: contact path, arm of meshing force, eq 36 series"
    )
    tca.add_argument(
        "--modified", action="store_true", help="the modified drive (shaper N_s, profile modification)"
    )
    tca.add_argument(
        "--calibrate", action="store_true", help="first calibrate the modification to the paper's arm range"
    )
    tca.add_argument("--params", help="parameter TOML file (default: the reference set)")
    tca.add_argument("--out", default="results/tca", help="folder for the Fig 3a/3b analogs")
    tca.set_defaults(run=_tca, paths={"params": "file", "out": "folder"})

    con = sub.add_parser(
        "continue", help="periodic orbits continued in speed: branches, folds, period doublings"
    )
    _model_options(con)
    con.add_argument(
        "--load",
        "--torque",
        dest="torque",
        action=_Said,
        metavar="LOAD",
        type=float,
        required=True,
        help="the run's load, the model's drive.load (the face gear's pinion torque T_1 in N m)",
    )
    con.add_argument(
        "--speed",
        "--rpm",
        dest="rpm",
        action=_Said,
        metavar="SPEED",
        required=True,
        help="speed range low:high (e.g. 5500:7500)",
    )
    con.add_argument(
        "--points", type=int, default=101, help="speeds of the up and down sweeps drawn under the branches"
    )
    con.add_argument(
        "--transient", type=int, default=300, help="transient mesh periods of the sweeps (default 300)"
    )
    con.add_argument(
        "--record", type=int, default=32, help="recorded mesh periods of the sweeps (default 32)"
    )
    con.add_argument(
        "--speed-tol",
        type=float,
        help="tolerance of the located bifurcation speeds (default 1e-4 of the range)",
    )
    con.add_argument("--workers", type=int, help="local processes for the sweeps (default: all cores)")
    con.add_argument("--out", default="results/continue", help="output folder (default results/continue)")
    con.set_defaults(run=_continue, paths={"params": "file", "out": "folder"})

    chart = sub.add_parser(
        "chart", help="parametric-instability chart of the linear time-varying model (Floquet)"
    )
    _model_options(
        chart,
        case_help="the parameter set's case (default: the first whose mesh stiffness varies, the face "
        "gear's 3; its 1 and 2 hold it constant)",
    )
    chart.add_argument(
        "--speed",
        "--rpm",
        dest="rpm",
        action=_Said,
        metavar="SPEED",
        required=True,
        help="speeds, start:stop:count or a,b,c",
    )
    chart.add_argument(
        "--variation",
        default="0:3:31",
        help="factors on the mesh stiffness's variation, start:stop:count (default 0:3:31)",
    )
    chart.add_argument(
        "--input",
        help="the mesh-stiffness input whose variation is scaled (default: the model's mesh stiffness, "
        "the face gear's k_m)",
    )
    chart.add_argument("--out", default="results/chart", help="output folder (default results/chart)")
    chart.set_defaults(run=_chart, paths={"params": "file", "out": "folder"})

    bas = sub.add_parser(
        "basins", help="basins of attraction at one speed over a grid of initial states (lanes)"
    )
    _model_options(bas)
    bas.add_argument(
        "--speed",
        "--rpm",
        dest="rpm",
        action=_Said,
        metavar="SPEED",
        type=float,
        required=True,
        help="the model's drive.speed (the face gear's pinion rpm)",
    )
    bas.add_argument(
        "--load",
        "--torque",
        dest="torque",
        action=_Said,
        metavar="LOAD",
        type=float,
        required=True,
        help="the run's load, the model's drive.load (the face gear's T_1 in N m)",
    )
    bas.add_argument(
        "--grid",
        required=True,
        help="name:low:high:count for one or two states, comma-separated "
        "(states as in the sweep Dataset; the others start at 0), e.g. "
        "delta:-2e-4:4e-4:200,delta_dot:-0.2:0.2:200",
    )
    _period_options(bas)
    _workers_option(bas)
    bas.add_argument("--out", default="results/basins", help="output folder (default results/basins)")
    bas.set_defaults(run=_basins, paths={"params": "file", "out": "folder"})

    reg = sub.add_parser(
        "regimes", help="speed x load chart of the motion type and the impacts (a chain per load, lanes)"
    )
    _model_options(reg)
    reg.add_argument(
        "--speed",
        "--rpm",
        dest="rpm",
        action=_Said,
        metavar="SPEEDS",
        required=True,
        help="speeds, start:stop:count or a,b,c (the model's drive.speed)",
    )
    reg.add_argument(
        "--load",
        "--torque",
        dest="torque",
        action=_Said,
        metavar="LOADS",
        required=True,
        help="loads, start:stop:count or a,b,c (the model's drive.load)",
    )
    reg.add_argument("--direction", default="up", choices=("up", "down"), help="order of each load's chain")
    _period_options(reg)
    _locate_option(reg)
    _workers_option(reg)
    reg.add_argument("--out", default="results/regimes", help="output folder (default results/regimes)")
    reg.set_defaults(run=_regimes, paths={"params": "file", "out": "folder"})

    rep = sub.add_parser("reproduce", help="the paper's Figs 6-15 from this model, and report.md")
    rep.add_argument("--quick", action="store_true", help="coarser speed grids and fewer periods (minutes)")
    rep.add_argument("--out", default="results/reproduce", help="output folder (default results/reproduce)")
    _workers_option(rep)
    rep.set_defaults(run=_reproduce, paths={"out": "folder"})

    cal = sub.add_parser(
        "calibrate",
        help="search of case, contact ratio, stiffness harmonics, damping, load ratio and "
        "backlash against the speeds of Sect. 3.3 (dynamic-factor screen, then sweeps)",
    )
    cal.add_argument("--out", default="results/calibration.json", help="where the search is written (JSON)")
    cal.add_argument(
        "--transient",
        type=int,
        default=1000,
        help="transient mesh periods of each diagnostic run (default 1000)",
    )
    cal.add_argument(
        "--top", type=int, default=4, help="screened combinations swept, each with every backlash (default 4)"
    )
    cal.add_argument(
        "--confirm",
        type=int,
        default=3,
        help="best candidates swept again on the 10 rpm grid, with the reference values (default 3; 0: none)",
    )
    _workers_option(cal)
    cal.set_defaults(run=_calibrate, paths={"out": "output"})
    return top


def _check_paths(args: argparse.Namespace) -> None:
    """Refuse an unusable path before any work: inputs readable files, outputs writable (see `paths=`)."""
    for option, kind in args.paths.items():
        value = getattr(args, option)
        if value is None or (
            kind != "file" and getattr(args, "check", False)
        ):  # regenerate --check writes nothing
            continue
        for item in value if isinstance(value, list) else [value]:
            {"file": check_input_file, "folder": check_output_folder, "output": check_output_file}[kind](
                item, f"--{option}"
            )


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """A warning as one line (what and why), not the source line that raised it."""
    text = str(message).splitlines()[0] if str(message) else category.__name__
    print(text if text.startswith("modelgen:") else f"modelgen: warning: {text}", file=sys.stderr)


INTERRUPTED = 130  # the shell's code for a process ended by SIGINT (128 + 2)


def main(argv: list[str] | None = None) -> int:
    """Run one command; a ModelgenError is one line and exit code 2, Ctrl-C one line and 130."""
    args = parser().parse_args(argv)
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING, format="%(message)s")
    shown = warnings.showwarning
    warnings.showwarning = _show_warning
    started = time.perf_counter()
    try:
        _check_paths(args)
        code = args.run(args)
        logging.getLogger("modelgen").info("%s took %.2f s", args.command, time.perf_counter() - started)
        return code
    except ModelgenError as exc:
        print(f"modelgen: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as exc:
        said = (
            f"modelgen: {exc}"
            if isinstance(exc, Interrupted) and args.command == "sweep"
            else (f"modelgen: {args.command} interrupted: its outputs may be incomplete; run it again")
        )
        print(said, file=sys.stderr)
        return INTERRUPTED
    finally:
        warnings.showwarning = shown


def regenerate_main(argv: list[str] | None = None) -> int:
    """`regenerate-model`: the same as `modelgen regenerate`."""
    return main(["regenerate", *(sys.argv[1:] if argv is None else argv)])


if __name__ == "__main__":
    sys.exit(main())
