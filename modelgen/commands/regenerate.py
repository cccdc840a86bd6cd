"""`modelgen regenerate`: rewrite generated/ (the derivation page, the C, the CasADi functions)
deterministically, or check it."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from types import MappingProxyType

from modelgen.commands import Command
from modelgen.errors import PathError
from modelgen.resources import generated_dir


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--check", action="store_true", help="write nothing; exit 1 naming the stale files")
    p.add_argument(
        "--out", help="output folder (default: generated/ of this checkout or of the installed package)"
    )
    p.add_argument(
        "--model",
        action="append",
        help="a model file (TOML) to generate instead of the shipped models; repeatable",
    )


def run(args: argparse.Namespace) -> int:
    """Rewrite generated/ (the derivation's page, the C, the CasADi functions) deterministically, or check it."""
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


COMMAND = Command(
    "regenerate",
    "rewrite generated/ (derivation docs, C, CasADi) deterministically",
    add_arguments,
    run,
    paths=MappingProxyType({"model": "file", "out": "folder"}),
    draws=False,
    order=10,
)
