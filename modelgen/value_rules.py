"""Checking parameter values against named rules, before any code is generated or run.

A rule is a predicate with the sentence that states it; `check` refuses a value with a
message naming the key, the value and the rule.
"""

from __future__ import annotations

import math
import numbers
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from modelgen.errors import ParameterError


@dataclass(frozen=True)
class Rule:
    """A named condition on one value: `test(value)` must be true."""

    text: str
    test: Callable[[Any], bool]


def _is_real(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


REAL = Rule("must be a finite number", lambda v: _is_real(v) and math.isfinite(v))
POSITIVE = Rule("must be a finite number > 0", lambda v: REAL.test(v) and v > 0)
NONNEGATIVE = Rule("must be a finite number >= 0", lambda v: REAL.test(v) and v >= 0)
INTEGER = Rule("must be an integer", lambda v: isinstance(v, int) and not isinstance(v, bool))
POSITIVE_INTEGER = Rule("must be an integer >= 1", lambda v: INTEGER.test(v) and v >= 1)
NONNEGATIVE_INTEGER = Rule("must be an integer >= 0", lambda v: INTEGER.test(v) and v >= 0)


@dataclass(frozen=True)
class Sign:
    """A model file's sign of a quantity: the rule its values obey, and the sympy assumptions its
    symbol carries (so the derivation may simplify sqrt(m**2) to m)."""

    name: str
    rule: Rule
    assumptions: tuple[tuple[str, bool], ...]


# The one vocabulary of signs (model files, declared values, the generated manifest)
SIGNS = {
    "positive": Sign("positive", POSITIVE, (("real", True), ("positive", True))),
    "nonnegative": Sign("nonnegative", NONNEGATIVE, (("real", True), ("nonnegative", True))),
    "real": Sign("real", REAL, (("real", True),)),
}


def sign_of(symbol: Any) -> str:
    """The name of the strongest sign a (sympy) symbol's assumptions give."""
    return "positive" if symbol.is_positive else "nonnegative" if symbol.is_nonnegative else "real"


def between(low: float, high: float, *, closed_low: bool = False, closed_high: bool = False) -> Rule:
    lo = "[" if closed_low else "("
    hi = "]" if closed_high else ")"
    return Rule(
        f"must be a finite number in {lo}{low}, {high}{hi}",
        lambda v: (
            REAL.test(v)
            and (v >= low if closed_low else v > low)
            and (v <= high if closed_high else v < high)
        ),
    )


def check(name: str, value: Any, rule: Rule, why: str = "") -> None:
    """Refuse `value` of parameter `name` unless it satisfies `rule`."""
    if not rule.test(value):
        reason = f" ({why})" if why else ""
        raise ParameterError(f"parameter '{name}' = {value!r} is refused: it {rule.text}{reason}")


def check_integer(name: str, value: Any, minimum: int, note: str = "") -> int:
    """Refuse `value` of argument `name` unless it is an integer >= minimum (numpy's too, not a
    bool); `note` is added to the rule, e.g. '(0: no series)'."""
    ok = isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_)) and value >= minimum
    if not ok:
        raise ParameterError(
            f"{name} = {value!r} is refused: it must be an integer >= {minimum}"
            + (f" {note}" if note else "")
        )
    return int(value)


# ---- the arguments of the entry points (runs, lanes, sweeps, analyses) -------------------------

TOLERANCE_FLOOR = 1e-14  # a relative tolerance below this is round-off: no two points would ever match


def is_number(value: Any) -> bool:
    """A real number (numpy's too), not a bool, a string or a complex number."""
    return isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))


def _shown(value: Any) -> str:
    """`value` as a message shows it: short (a large array by its shape)."""
    if isinstance(value, np.ndarray) and value.size > 8:
        return f"an array of shape {value.shape} ({value.dtype})"
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def check_positive(name: str, value: Any, note: str = "") -> float:
    """Refuse `value` of argument `name` unless it is a finite real number > 0 (numpy's too; not a
    bool or a string); `note` is added to the rule, e.g. its unit."""
    if not (is_number(value) and math.isfinite(value) and value > 0):
        raise ParameterError(
            f"{name} = {_shown(value)} is refused: it must be a finite number > 0"
            + (f" {note}" if note else "")
        )
    return float(value)


def check_real(name: str, value: Any, note: str = "") -> float:
    """Refuse `value` of argument `name` unless it is a finite real number (numpy's too; not a bool
    or a string); `note` is added to the rule, e.g. its unit."""
    if not (is_number(value) and math.isfinite(value)):
        raise ParameterError(
            f"{name} = {_shown(value)} is refused: it must be a finite number" + (f" {note}" if note else "")
        )
    return float(value)


def check_tolerance(name: str, value: Any) -> float:
    """Refuse a relative tolerance outside [TOLERANCE_FLOOR, 1): at 0, NaN or below round-off no two
    points match (every run its own attractor), at 1 or more every two do."""
    if not (is_number(value) and math.isfinite(value) and TOLERANCE_FLOOR <= value < 1):
        raise ParameterError(
            f"{name} = {_shown(value)} is refused: a relative tolerance must be a finite number in "
            f"[{TOLERANCE_FLOOR:g}, 1) (below it is round-off, so no two points would match; from 1 on all would)"
        )
    return float(value)


def check_workers(value: Any, name: str = "workers") -> int | None:
    """None (all cores) or an integer >= 1: the one check of every entry point's local processes."""
    return None if value is None else check_integer(name, value, 1, "(or None for all cores)")


def check_bound(value: Any, name: str = "bound") -> float:
    """The divergence bound of a run: a finite number > 0 (m, m/s; a state beyond it is a blow-up)."""
    return check_positive(name, value, "(m, m/s: a state beyond it marks the run diverged)")


def real_array(name: str, value: Any, expected: str) -> np.ndarray:
    """`value` as a float array of finite real numbers, or ParameterError naming `name`, its value
    and `expected` (strings, None, mappings, booleans, complex and ragged input are refused; numpy
    would otherwise parse a string, warn on complex or fail deep inside a run)."""
    refused = ParameterError(f"{name} = {_shown(value)} is refused: it must be {expected}")
    if value is None or isinstance(value, (str, bytes, Mapping, set, frozenset)):
        raise refused
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            array = np.asarray(value)
    except (TypeError, ValueError, OverflowError, Warning):
        raise refused from None
    if array.dtype.kind == "O":
        if not all(is_number(v) for v in array.reshape(-1)):
            raise refused
    elif array.dtype.kind not in "iuf":  # bool, complex, strings, bytes, dates
        raise refused
    out = array.astype(float)
    if not np.all(np.isfinite(out)):
        bad = out.reshape(-1)[~np.isfinite(out.reshape(-1))][0]
        raise ParameterError(f"{name} holds {float(bad)!r}: it must be {expected}")
    return out


def check_state(name: str, value: Any, names: Sequence[str]) -> np.ndarray:
    """One state: len(names) finite real numbers in that order (any shape of that size, as a row)."""
    rule = f"{len(names)} finite numbers ordered {', '.join(names)}"
    try:
        state = real_array(name, value, rule).reshape(-1)
    except ParameterError:
        state = None
    if state is None or state.shape != (len(names),):
        raise ParameterError(f"{name} must be {rule}: got {_shown(value)}")
    return state


def check_states(
    name: str,
    value: Any,
    names: Sequence[str],
    rows: int | None = None,
    per: str = "speed",
    item: str = "a state",
) -> np.ndarray:
    """States (or other vectors: `item`), one a row: a (rows, len(names)) array of finite real
    numbers (`rows` None: any number >= 1); too few or too many rows are refused, not cut or left over."""
    n = len(names)
    shape = f"({'runs' if rows is None else rows}, {n})"
    rule = f"an array of shape {shape} of finite real numbers, {item} ({', '.join(names)}) per {per}"
    states = real_array(name, value, rule)
    if states.ndim != 2 or states.shape[1] != n or (rows is None and not len(states)):
        raise ParameterError(f"{name} has shape {states.shape}: it must be {rule}")
    if rows is not None and len(states) != rows:
        raise ParameterError(
            f"{name} has {len(states)} row{'' if len(states) == 1 else 's'} for {rows} {per}s: it must be {rule} (none left over)"
        )
    return states


def check_speeds(name: str, value: Any, note: str = "") -> np.ndarray:
    """Speeds: a number or a flat, non-empty sequence of finite numbers > 0 (a string is refused, not
    iterated); `note` is added to the rule, e.g. the drive's speed and unit."""
    suffix = f" ({note})" if note else ""
    if isinstance(value, (str, bytes)):
        raise ParameterError(
            f"{name} = {value!r} is refused: give a number or a sequence of numbers, the speeds{suffix}, "
            "not a string"
        )
    speeds = (
        real_array(name, value, f"a sequence of finite numbers > 0{suffix}") if not is_number(value) else None
    )
    if speeds is None:
        speeds = np.array([float(value)])
    if speeds.ndim > 1:
        raise ParameterError(f"{name} has shape {speeds.shape}: it must be a flat sequence of speeds{suffix}")
    speeds = speeds.reshape(-1)
    if speeds.size == 0:
        raise ParameterError(f"{name} is refused: it must be a non-empty sequence of speeds{suffix}")
    bad = speeds[~(np.isfinite(speeds) & (speeds > 0))]
    if bad.size:
        raise ParameterError(
            f"{name} = {float(bad[0])!r} is refused: every speed must be a finite number > 0{suffix}"
        )
    return speeds


def check_loads(name: str, value: Any, count: int, per: str = "speed") -> np.ndarray:
    """One load for all `count` runs, or one per run: finite real numbers (their signs and ranges are
    the model's parameter rules, `Model.parameter_vector`)."""
    if isinstance(value, (str, bytes)):
        raise ParameterError(f"{name} = {value!r} is refused: give a number or one per {per}, not a string")
    loads = real_array(name, value, f"a finite number, or one per {per}")
    if loads.ndim == 0:
        return np.full(count, float(loads))
    if loads.shape != (count,):
        raise ParameterError(f"{name} has {loads.size} values for {count} {per}s: give one, or one per {per}")
    return loads
