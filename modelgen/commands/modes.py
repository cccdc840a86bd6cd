"""`modelgen modes`: natural frequencies, mesh strain and damping of each mode, beside a reference table."""

from __future__ import annotations

import argparse
import json
from types import MappingProxyType

from modelgen.commands import Command
from modelgen.commands.options import model_options


def add_arguments(p: argparse.ArgumentParser) -> None:
    model_options(p)
    p.add_argument("--json", action="store_true", help="print JSON")


def run(args: argparse.Namespace) -> int:
    """Natural frequencies, mesh strain and damping of each mode, beside a reference table."""
    from modelgen.analysis.modes_report import mode_rows, modes_document, modes_table
    from modelgen.analysis.resonance import modes
    from modelgen.runtime import load_model

    model = load_model(args.params, model=args.model, case=args.case)
    rows = mode_rows(model, modes(model))
    if args.json:
        print(json.dumps(modes_document(model, rows), indent=2))
    else:
        print("\n".join(modes_table(model, rows)))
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
