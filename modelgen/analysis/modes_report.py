"""What `modelgen modes` reports, beside `resonance.modes`: one row per mode (its frequency, the
reference table's where the parameter set has one, the relative error, the mesh strain share and
the damping ratio), as JSON or as the printed table."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from modelgen.analysis.resonance import Mode


def mode_rows(model, found: Sequence[Mode]) -> list[dict]:
    """One dict per mode, beside the reference table of the model's parameter set (Table 3 for the
    face gear) where it has one; None where a value is missing or could not be measured."""
    reference = model.reference
    table = list(reference.natural_frequencies_hz) if reference else []
    rows = []
    for i, m in enumerate(found):
        ref = table[i] if i < len(table) else None
        rows.append(
            {
                "mode": m.number,
                "frequency_hz": float(m.frequency),
                "reference_hz": ref,
                # none against a published 0 Hz (a rigid-body mode): it has no relative error
                "relative_error": None if not ref else float((m.frequency - ref) / ref),
                "mesh_participation": None if np.isnan(m.mesh_participation) else float(m.mesh_participation),
                "damping_ratio": None if np.isnan(m.damping_ratio) else float(m.damping_ratio),
                **(
                    {
                        "mesh_shares": {
                            mesh.name: None if np.isnan(x) else float(x)
                            for mesh, x in zip(model.generated.meshes, m.mesh_shares)
                        }
                    }
                    if m.mesh_shares
                    else {}
                ),
            }
        )
    return rows


def modes_document(model, rows: list[dict]) -> dict:
    """`modelgen modes --json`: the model, its case, backend, parameter file, reference and rows."""
    reference = model.reference
    return {
        "model": model.name,
        "case": model.case,
        "backend": model.backend.name,
        "parameters": model.params.path,
        "reference": reference.label if reference else None,
        "modes": rows,
    }


def _row_line(row: dict, physical: bool, reference_width: int) -> str:
    """One mode's line; `reference_width` the reference column's (0: no reference)."""
    value = f"{row['frequency_hz']:11.1f}" if physical else f"{row['frequency_hz']:11.5g}"
    ref = ""
    if reference_width:
        ref = "" if row["reference_hz"] is None else f"{row['reference_hz']:g}"
        err = "" if row["relative_error"] is None else f"{100 * row['relative_error']:+9.3f}%"
        ref = f"  {ref:>{reference_width}}  {err:>10}"
    share = row["mesh_participation"]
    if share is None:  # a rigid-body mode has no strain; otherwise the share could not be measured
        share = "rigid" if row["frequency_hz"] == 0 else "n/a"
    else:
        share = f"{100 * (share if abs(share) > 1e-12 else 0.0):10.2f}%"
    zeta = "" if row["damping_ratio"] is None else f"{100 * row['damping_ratio']:7.3f}%"
    each = "".join(
        f"  {'' if x is None else f'{100 * x:7.2f}%':>8}" for x in row.get("mesh_shares", {}).values()
    )
    return f"{row['mode']:>4}  {value}{ref}  {share:>11}  {zeta:>8}{each}"


def modes_table(model, rows: list[dict]) -> list[str]:
    """The lines `modelgen modes` prints: a heading, one line per mode, the largest deviation from
    the reference table (if any) and what the columns mean."""
    reference = model.reference
    with_reference = bool(reference and list(reference.natural_frequencies_hz))
    physical = model.generated.mesh_unit == "m"
    width = max(12, len(reference.label) + 5) if with_reference else 0
    ref_head = f"  {reference.label + ' (Hz)':>{width}}  {'rel. error':>10}" if with_reference else ""
    lines = [
        f"Natural frequencies of {model.name} (linearised in mesh contact at the inputs' means; backend {model.backend.name})",
        f"{'mode':>4}  {'model (Hz)' if physical else 'frequency':>11}{ref_head}  {'mesh strain':>11}  {'damping':>8}"
        + (
            "".join(f"  {m.name[:8]:>8}" for m in model.generated.meshes)
            if model.generated.n_meshes > 1
            else ""
        )
        + ("" if physical else "   (nondimensional: per unit time)"),
    ]
    lines += [_row_line(row, physical, width) for row in rows]
    if with_reference:
        worst = max(abs(r["relative_error"]) for r in rows if r["relative_error"] is not None)
        lines.append(f"largest deviation from {reference.label}: {100 * worst:.3f} %")
    lines.append(
        f"mesh strain: the mode's share of strain energy in the mesh spring{'s' if model.generated.n_meshes > 1 else ''}; "
        "damping: modal damping ratio"
        + (
            "; then each mesh's share (a repeated frequency's split between its modes is one basis of many)"
            if model.generated.n_meshes > 1
            else ""
        )
    )
    return lines
