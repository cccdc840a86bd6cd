"""Bounds on what an argument can make modelgen allocate or compute, checked before any work.

A run's RK4 steps grow as 1/speed and its samples with the periods; a chart's tables with the
steps. Each entry point that scales takes `limits=`; the defaults keep one call within a few GiB
and a few minutes of one core. Raise them by passing `Limits(...)` with larger values.
"""

from __future__ import annotations

from dataclasses import dataclass

from modelgen.errors import ResourceLimitError


@dataclass(frozen=True)
class Limits:
    max_steps: int = 4_000_000_000  # RK4 steps of one run or flow (about 4 minutes at 60 ns a step)
    max_array_bytes: int = 2 * 1024**3  # any one array a call allocates (2 GiB)


DEFAULT_LIMITS = Limits()


def check_steps(steps: int, what: str, limits: Limits = DEFAULT_LIMITS) -> None:
    """Refuse a computation of more than limits.max_steps RK4 steps."""
    if steps > limits.max_steps:
        raise ResourceLimitError(
            f"{what} would take {steps:.3g} RK4 steps, more than the limit of {limits.max_steps:.3g} "
            "(raise it with limits=Limits(max_steps=...), or ask for fewer periods or a higher speed)"
        )


def check_array(count: float, item_bytes: int, what: str, limits: Limits = DEFAULT_LIMITS) -> None:
    """Refuse an array of `count` items of `item_bytes` beyond limits.max_array_bytes."""
    need = float(count) * item_bytes
    if need > limits.max_array_bytes:
        raise ResourceLimitError(
            f"{what} would need {need / 1024**3:.3g} GiB, more than the limit of "
            f"{limits.max_array_bytes / 1024**3:.3g} GiB (raise it with limits=Limits(max_array_bytes=...), "
            "or ask for less)"
        )
