"""The `modelgen` commands: each a `Command` record in its own module, registered as an entry point
of the group `modelgen.commands` (modelgen's own in its pyproject.toml; a plugin package declares
its own the same way). `modelgen.cli` assembles its parser from them (`registry.registered`).

A command's module holds what it parses (`add_arguments`) and what it does (`run`); the options
several commands share are in `options`, the progress bars and the option values read from text in
`common`. Report text lives beside its analysis, not here.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

GROUP = "modelgen.commands"


@dataclass(frozen=True)
class Command:
    """One `modelgen` command.

    Its obligations, as the command line relies on them:

    1. `name` is the word on the command line, the same as its entry point's name.
    2. `help` is the one line shown in `modelgen --help`.
    3. `add_arguments(parser)` adds its options to its own `argparse.ArgumentParser` and nothing else
       (it may be called more than once: the command line tries it before it keeps it).
    4. `run(args)` does the work and returns the exit code (0: done); it raises a
       `modelgen.errors.ModelgenError` for a refusal, which the command line prints as one line.
    5. `paths` names the options that hold paths, each as "file" (read), "folder" or "output"
       (written): they are checked before `run` is called.
    6. `draws`: whether it draws figures (the command line then selects matplotlib's Agg backend).
    7. `order`: where `modelgen --help` lists it, lower first (modelgen's own take 10 .. 120; a
       plugin's come after them unless it says otherwise). Entry points have no order of their own.
    """

    name: str
    help: str
    add_arguments: Callable[[argparse.ArgumentParser], None]
    run: Callable[[argparse.Namespace], int]
    paths: Mapping[str, str] = field(default_factory=lambda: MappingProxyType({}))
    draws: bool = False
    order: int = 1000
