"""The API's names for what drives a run: `speed` and `load` (their meaning and unit are the
model's drive: the face gear's pinion rpm and torque T_1, the spur pair's Omega and F_m), with the
face gear's `rpm` and `torque` (and `rpm_range`) accepted as keyword aliases."""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import TypeVar

ALIASES = {"rpm": "speed", "torque": "load", "rpm_range": "speed_range"}

F = TypeVar("F", bound=Callable)


def drive_aliases(function: F) -> F:
    """Let `function(speed=..., load=...)` also be called as `function(rpm=..., torque=...)`."""

    @functools.wraps(function)
    def call(*args, **kwargs):
        for alias, name in ALIASES.items():
            if alias in kwargs:
                if name in kwargs:
                    raise TypeError(f"{function.__name__}() got {name} and its alias {alias}: give one")
                kwargs[name] = kwargs.pop(alias)
        return function(*args, **kwargs)

    return call  # type: ignore[return-value]
