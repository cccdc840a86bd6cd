"""The commands on the modes and the resonances: modes, campbell and tca."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from modelgen.commands.common import _said, _speed_range, with_bar
from modelgen.errors import ParameterError
from modelgen.fileio import write_atomic
from modelgen.limits import check_items, count_text
from modelgen.resources import DEFAULT_MODEL
from modelgen.units import length_scale, quantity, span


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


def _tca(args: argparse.Namespace) -> int:
    from modelgen.geometry.arm import fit_arm
    from modelgen.geometry.limits import check_radial_limits, checked_design
    from modelgen.geometry.modification_fit import calibrate_modification
    from modelgen.geometry.tca import tooth_contact_analysis
    from modelgen.parameter_sets import find
    from modelgen.plots import arm_of_meshing_force, contact_path
    from modelgen.runtime import GeneratedModel

    # the TCA reads the design data of the default model's parameter set (the face gear's parameter file)
    params = find(GeneratedModel.read(DEFAULT_MODEL).drive["parameter_set"]).resolve(args.params, None)
    values = dict(params.values)
    if args.calibrate:
        cal = with_bar(args.bar_delay, "calibrating the modification", calibrate_modification)(values)
        print(
            f"calibrated profile_modification_per_mm = {cal.modification:.4g} (arm {cal.arm_range[0]:.2f} .. "
            f"{cal.arm_range[1]:.2f} mm against the target {cal.target[0]} .. {cal.target[1]} mm, rms misfit {cal.misfit:.2f} mm)"
        )
        values["profile_modification_per_mm"] = cal.modification
    design = checked_design(values, modified=args.modified)
    limits = check_radial_limits(design)
    result = with_bar(args.bar_delay, "tooth contact analysis", tooth_contact_analysis)(design)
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
