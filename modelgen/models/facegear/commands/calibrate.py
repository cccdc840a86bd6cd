"""`modelgen calibrate`: the search of what the paper does not give against the speeds of its
Sect. 3.3 (dynamic-factor screen, then sweeps; `modelgen.models.facegear.calibration`)."""

from __future__ import annotations

import argparse
from pathlib import Path
from types import MappingProxyType

from modelgen.commands import Command
from modelgen.commands.options import workers_option


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--out", default="results/calibration.json", help="where the search is written (JSON)")
    p.add_argument(
        "--transient",
        type=int,
        default=1000,
        help="transient mesh periods of each diagnostic run (default 1000)",
    )
    p.add_argument(
        "--top", type=int, default=4, help="screened combinations swept, each with every backlash (default 4)"
    )
    p.add_argument(
        "--confirm",
        type=int,
        default=3,
        help="best candidates swept again on the 10 rpm grid, with the reference values (default 3; 0: none)",
    )
    workers_option(p)


def run(args: argparse.Namespace) -> int:
    """The search, its best candidates and the reference values' scores printed, the whole written."""
    from modelgen.models.facegear.calibration import (
        CALIBRATION_FILE,
        PHENOMENA,
        SCREEN_SPACE,
        calibrate,
        combinations,
        is_baseline,
        write_outcome,
    )

    candidates = calibrate(
        top=args.top,
        confirm=args.confirm,
        transient=args.transient,
        workers=args.workers,
        log=print,
        scheduler=args.scheduler,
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


COMMAND = Command(
    "calibrate",
    "search of case, contact ratio, stiffness harmonics, damping, load ratio and "
    "backlash against the speeds of Sect. 3.3 (dynamic-factor screen, then sweeps)",
    add_arguments,
    run,
    paths=MappingProxyType({"out": "output"}),
    draws=False,
    order=120,
)
