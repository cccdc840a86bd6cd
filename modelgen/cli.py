"""The `modelgen` command: a thin layer that turns arguments into calls and errors into one line."""

from __future__ import annotations

import argparse
import contextlib
import json
import logging
import os
import re
import sys
import time
import warnings
from collections.abc import Callable

from modelgen.commands import GROUP, Command
from modelgen.commands.common import busy, grid_from_text, speeds_from_text, with_bar  # noqa: F401 (modelgen.cli.NAME)
from modelgen.commands.registry import registered
from modelgen.errors import Interrupted, ModelgenError
from modelgen.fileio import check_input_file, check_output_file, check_output_folder
from modelgen.resources import generated_dir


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


def _busy(desc: str) -> contextlib.AbstractContextManager:
    """A progress bar on stderr for a step that reports no progress of its own (`busy`), shown after
    BAR_DELAY s."""
    return busy(BAR_DELAY, desc)


def _with_bar(desc: str, function: Callable) -> Callable:
    """`function`, run under `_busy(desc)` (a call that reports no progress of its own)."""
    return with_bar(BAR_DELAY, desc, function)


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


class _OneLineParser(argparse.ArgumentParser):
    """argparse, whose refusals are one line like every other error (`--help` shows the usage)."""

    def error(self, message: str):
        self.exit(2, f"modelgen: error: {self.prog}: {message} (see --help)\n")


def _top() -> tuple[argparse.ArgumentParser, argparse._SubParsersAction]:
    """The parser of the options before the command (--version, --verbose), and its commands' slot."""
    top = _OneLineParser(prog="modelgen", description=__doc__)
    top.add_argument(
        "--version",
        action=_Version,
        help="print the package's version and the sympy version that wrote generated/, and exit",
    )
    top.add_argument(
        "-v", "--verbose", action="store_true", help="log what each stage does and how long it takes"
    )
    top.set_defaults(bar_delay=BAR_DELAY)  # the commands' progress bars show after it (read when parsed)
    return top, top.add_subparsers(dest="command", required=True)


def _add(sub: argparse._SubParsersAction, command: Command) -> None:
    """One registered command: its own parser, its options, and what main reads back (run, paths)."""
    p = sub.add_parser(command.name, help=command.help)
    command.add_arguments(p)
    p.set_defaults(run=command.run, paths=dict(command.paths), draws=command.draws)


def parser() -> argparse.ArgumentParser:
    """The whole parser: the top options and every registered command (the entry points of the group
    `modelgen.commands`, modelgen's own first), each command's defaults stated once in its help."""
    top, sub = _top()
    for command in registered():
        _add(sub, command)
    if not sub.choices:
        raise ModelgenError(
            f"no command is registered (entry points of the group '{GROUP}'): reinstall modelgen "
            "(pip install -e . in a checkout) so that its metadata lists them"
        )
    return _defaults_in_help(top)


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


def _draws_without_a_display() -> None:
    """A command that draws writes files: matplotlib's Agg backend, chosen here (not on importing
    modelgen.plots, which leaves a user's backend alone)."""
    import matplotlib

    matplotlib.use("Agg")


def _interrupted(args: argparse.Namespace, exc: KeyboardInterrupt) -> str:
    """Ctrl-C as one line: a sweep's own words (what is saved, how to resume), else a general one."""
    if isinstance(exc, Interrupted) and args.command == "sweep":
        return f"modelgen: {exc}"
    return f"modelgen: {args.command} interrupted: its outputs may be incomplete; run it again"


def main(argv: list[str] | None = None) -> int:
    """Run one command; a ModelgenError is one line and exit code 2, Ctrl-C one line and 130."""
    shown = warnings.showwarning
    warnings.showwarning = _show_warning  # a refused plugin command is one line too
    try:
        try:
            args = parser().parse_args(argv)
        except ModelgenError as exc:
            print(f"modelgen: error: {exc}", file=sys.stderr)
            return 2
        return _run(args)
    finally:
        warnings.showwarning = shown


def _run(args: argparse.Namespace) -> int:
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING, format="%(message)s")
    started = time.perf_counter()
    try:
        _check_paths(args)
        if args.draws:
            _draws_without_a_display()
        code = args.run(args)
        logging.getLogger("modelgen").info("%s took %.2f s", args.command, time.perf_counter() - started)
        return code
    except ModelgenError as exc:
        print(f"modelgen: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as exc:
        print(_interrupted(args, exc), file=sys.stderr)
        return INTERRUPTED
    except BrokenPipeError:  # the reader went away (`modelgen modes | head`): no traceback
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())  # so that the interpreter's final flush is quiet too
        return 1


def regenerate_main(argv: list[str] | None = None) -> int:
    """`regenerate-model`: the same as `modelgen regenerate`."""
    return main(["regenerate", *(sys.argv[1:] if argv is None else argv)])


if __name__ == "__main__":
    sys.exit(main())
