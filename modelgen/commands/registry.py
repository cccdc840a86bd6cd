"""The registered commands: the entry points of the group `modelgen.commands`, each loaded and
checked; one that does not load, is no `Command`, names itself otherwise or repeats a name is
refused in one line (a warning) and left out, so that the others still run."""

from __future__ import annotations

import argparse
import warnings
from importlib import metadata

from modelgen.commands import GROUP, Command

OWN = "modelgen"  # the distribution whose commands are taken first (a plugin cannot replace them)


class CommandWarning(UserWarning):
    """A registered command that is refused (shown as one line; the other commands still run)."""


def _one_line(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()
    return f"{type(exc).__name__}: {text[0]}" if text else type(exc).__name__


def _refused(point: metadata.EntryPoint, why: str) -> None:
    warnings.warn(
        f"modelgen: warning: command '{point.name}' ({point.value}) is refused: {why}",
        CommandWarning,
        stacklevel=3,
    )


def _points() -> list[metadata.EntryPoint]:
    """The group's entry points, modelgen's own first (in their declared order), then the others'."""
    points = list(metadata.entry_points(group=GROUP))
    own = [p for p in points if p.dist is not None and p.dist.name == OWN]
    return own + [p for p in points if p not in own]


def _checked(point: metadata.EntryPoint) -> Command | None:
    try:
        found = point.load()
    except Exception as exc:  # noqa: BLE001 (a plugin's import may fail any way; it is refused, not raised)
        _refused(point, f"it failed to load ({_one_line(exc)})")
        return None
    if not isinstance(found, Command):
        _refused(point, f"it is {type(found).__name__}, not a modelgen.commands.Command")
        return None
    if found.name != point.name:
        _refused(point, f"it names itself {found.name!r}: its name must be its entry point's")
        return None
    try:
        found.add_arguments(argparse.ArgumentParser(prog=f"modelgen {found.name}", add_help=False))
    except Exception as exc:  # noqa: BLE001
        _refused(point, f"its add_arguments failed ({_one_line(exc)})")
        return None
    return found


def registered() -> tuple[Command, ...]:
    """The commands to offer, in their `order`; a refused one left out.

    Returns
    -------
    tuple of Command
        Unique names: modelgen's own are taken first, and a plugin's command of a name already
        taken is refused.
    """
    commands: dict[str, Command] = {}
    for point in _points():
        if point.name in commands:
            _refused(point, f"the name is taken (by {commands[point.name].run.__module__})")
            continue
        found = _checked(point)
        if found is not None:
            commands[found.name] = found
    return tuple(sorted(commands.values(), key=lambda command: command.order))
