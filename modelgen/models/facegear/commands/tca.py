"""`modelgen tca`: tooth contact analysis of the face gear (Sect. 2.2-2.3): the contact path, the
arm of meshing force, its eq 36 series and the Fig 3a/3b analogs."""

from __future__ import annotations

import argparse
from pathlib import Path
from types import MappingProxyType

import numpy as np

from modelgen.commands import Command
from modelgen.commands.common import with_bar
from modelgen.models.facegear import NAME


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--modified", action="store_true", help="the modified drive (shaper N_s, profile modification)"
    )
    p.add_argument(
        "--calibrate", action="store_true", help="first calibrate the modification to the paper's arm range"
    )
    p.add_argument("--params", help="parameter TOML file (default: the reference set)")
    p.add_argument("--out", default="results/tca", help="folder for the Fig 3a/3b analogs")


def run(args: argparse.Namespace) -> int:
    """The TCA of the face gear's design: its contact path, arm of meshing force and eq 36 series, and Fig 3."""
    from modelgen.models.facegear.figures import arm_of_meshing_force, contact_path
    from modelgen.models.facegear.geometry.arm import fit_arm
    from modelgen.models.facegear.geometry.modification_fit import calibrate_modification
    from modelgen.models.facegear.geometry.radial_limits import check_radial_limits, checked_design
    from modelgen.models.facegear.geometry.tca import tooth_contact_analysis
    from modelgen.parameter_sets import find

    # the TCA reads the design data of the face gear's parameter set (its parameter file)
    params = find(NAME).resolve(args.params, None)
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


COMMAND = Command(
    "tca",
    "tooth contact analysis: contact path, arm of meshing force, eq 36 series",
    add_arguments,
    run,
    paths=MappingProxyType({"params": "file", "out": "folder"}),
    draws=True,
    order=60,
)
