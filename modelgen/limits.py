"""Bounds on what an argument can make modelgen allocate or compute, checked before any work.

A run's RK4 steps grow as 1/speed and its samples with the periods; a chart's tables with the
steps; a map's Python loop with its runs, speeds or periods. Each entry point that scales takes
`limits=` and passes it on to every run it makes (in worker processes and on a cluster too); the
defaults keep one call within a few GiB and a few minutes of one core. Raise them by passing
`Limits(...)` with larger values (math.inf: no limit).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, fields

import numpy as np

from modelgen.errors import ParameterError, ResourceLimitError


@dataclass(frozen=True)
class Limits:
    """The most steps, bytes and Python-loop items one call may take; each a whole number > 0 or
    math.inf (no limit), refused by name otherwise (a NaN would silently disable every check)."""

    max_steps: int = 4_000_000_000  # RK4 steps of one run or flow (about 4 minutes at 60 ns a step)
    max_array_bytes: int = 2 * 1024**3  # any one array a call allocates (2 GiB)
    max_items: int = 10_000_000  # runs, speeds, periods or table terms a call loops over in Python

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            whole = isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_))
            if isinstance(value, (float, np.floating)) and (value == math.inf or value.is_integer()):
                whole = True
            if not whole or not value > 0:
                number = isinstance(value, (int, float, np.number)) and not isinstance(
                    value, (bool, np.bool_)
                )
                shown = count_text(value) if number else repr(value)[:40]
                raise ParameterError(
                    f"Limits({f.name}={shown}) is refused: it must be a whole number > 0 (math.inf: no limit)"
                )
            object.__setattr__(self, f.name, value if value == math.inf else int(value))


DEFAULT_LIMITS = Limits()


def count_text(value) -> str:
    """`value` for a message, in at most about 10 characters whatever its size: exact below 10^6,
    else 3 significant digits (an int too large for a float as well: 10**400 is '1e+400')."""
    if isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_)):
        value = int(value)
        if abs(value) < 10**6:
            return str(value)
        try:
            return f"{float(value):.3g}"
        except OverflowError:
            exponent = int(math.log10(abs(value)))
            while abs(value) < 10**exponent:  # log10 rounded up at 10**k - 1
                exponent -= 1
            lead = abs(value) // 10 ** (exponent - 2) / 100
            return f"{'-' if value < 0 else ''}{lead:.3g}e+{exponent}"
    try:
        return f"{float(value):.3g}"
    except (TypeError, ValueError, OverflowError):
        return repr(value)[:20]


_LONG_NUMBER = re.compile(r"(?<![\w.])\d{10,}(?![\w.])")


def _compact(what: str) -> str:
    """`what` with every run of 10 or more digits written as `count_text` writes it (a caller's message
    may hold a 300-digit period count)."""
    return _LONG_NUMBER.sub(lambda m: count_text(int(m.group())), what)


def check_steps(steps: int, what: str, limits: Limits = DEFAULT_LIMITS, unit: str = "RK4 steps") -> None:
    """Refuse a computation of more than limits.max_steps RK4 steps (or as many other `unit`s)."""
    if not steps <= limits.max_steps:  # a NaN estimate is refused too
        raise ResourceLimitError(
            f"{_compact(what)} would take {count_text(steps)} {unit}, more than the limit of "
            f"{count_text(limits.max_steps)} (raise it with limits=Limits(max_steps=...), or ask for fewer periods "
            "or a higher speed)"
        )


def check_array(count: float, item_bytes: int, what: str, limits: Limits = DEFAULT_LIMITS) -> None:
    """Refuse an array of `count` items of `item_bytes` beyond limits.max_array_bytes."""
    try:
        need = float(count) * item_bytes
    except OverflowError:  # an int beyond any float
        need = math.inf
    if not need <= limits.max_array_bytes:  # a NaN estimate is refused too
        raise ResourceLimitError(
            f"{_compact(what)} would need {count_text(need / 1024**3)} GiB, more than the limit of "
            f"{count_text(limits.max_array_bytes / 1024**3)} GiB (raise it with limits=Limits(max_array_bytes=...), "
            "or ask for less)"
        )


def check_items(items: int, what: str, limits: Limits = DEFAULT_LIMITS) -> None:
    """Refuse a Python loop over more than limits.max_items items (runs, speeds, periods, terms):
    each costs microseconds at least, so the count is known and bounded before the loop starts."""
    if not items <= limits.max_items:
        raise ResourceLimitError(
            f"{_compact(what)} would loop over {count_text(items)} items in Python, more than the limit of "
            f"{count_text(limits.max_items)} (raise it with limits=Limits(max_items=...), or ask for fewer)"
        )
