"""The commands of the paper's reproduction: reproduce and calibrate."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from modelgen.commands.common import busy


def _reproduce(args: argparse.Namespace) -> int:
    from modelgen.reproduce import reproduce

    with busy(args.bar_delay, "reproduce") as bar:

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
        write_outcome,
    )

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
