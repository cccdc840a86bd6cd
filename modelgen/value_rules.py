"""Checking parameter values against named rules, before any code is generated or run.

A rule is a predicate with the sentence that states it; `check` refuses a value with a
message naming the key, the value and the rule.
"""

from __future__ import annotations

import math
from collections.abc import Callable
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
