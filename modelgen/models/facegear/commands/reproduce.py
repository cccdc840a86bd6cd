"""`modelgen reproduce`: the paper's Figs 6-15 from this model, and report.md (its stages printed, a
bar counting them)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from types import MappingProxyType

from modelgen.commands import Command
from modelgen.commands.common import busy
from modelgen.commands.options import workers_option


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--quick", action="store_true", help="coarser speed grids and fewer periods (minutes)")
    p.add_argument("--out", default="results/reproduce", help="output folder (default results/reproduce)")
    workers_option(p)


def run(args: argparse.Namespace) -> int:
    """The reproduction, each stage's line printed above the bar that counts them."""
    from modelgen.models.facegear.reproduce import reproduce

    with busy(args.bar_delay, "reproduce") as bar:

        def log(message: str) -> None:
            """A stage begins: its line printed (above the bar), its words on the bar."""
            bar.write(message, file=sys.stdout)
            bar.set_description_str(f"reproduce, stage {bar.n + 1}: {message[:50]}")
            bar.update(1)

        report = reproduce(
            Path(args.out), quick=args.quick, workers=args.workers, log=log, scheduler=args.scheduler
        )
    print(f"report -> {report}")
    return 0


COMMAND = Command(
    "reproduce",
    "the paper's Figs 6-15 from this model, and report.md",
    add_arguments,
    run,
    paths=MappingProxyType({"out": "folder"}),
    draws=True,
    order=110,
)
