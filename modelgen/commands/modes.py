"""`modelgen modes`: natural frequencies, mesh strain and damping of each mode, beside a reference table."""

from __future__ import annotations

import argparse
from types import MappingProxyType
import json

import numpy as np

from modelgen.commands import Command
from modelgen.commands.options import model_options


def add_arguments(p: argparse.ArgumentParser) -> None:
    model_options(p)
    p.add_argument("--json", action="store_true", help="print JSON")


def run(args: argparse.Namespace) -> int:
    """Natural frequencies, mesh strain and damping of each mode, beside a reference table."""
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


COMMAND = Command(
    "modes",
    "natural frequencies, mesh strain and damping of each mode (beside a reference table where the "
    "parameter set has one: the face gear's Table 3)",
    add_arguments,
    run,
    paths=MappingProxyType({"params": "file"}),
    draws=False,
    order=20,
)
