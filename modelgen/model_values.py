"""The parameter values of a model declared in its model file (defaults and allowed ranges, as the
generated model.json carries them), with a user's values from a TOML table or a dict, each checked
before any run. The face gear's own parameter file (derived values, cases) is
`modelgen.models.facegear.parameters`; this is what every other model uses.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from modelgen.errors import ParameterError
from modelgen.fileio import read_toml
from modelgen.parameters import NONNEGATIVE, POSITIVE, REAL, Rule, between, check
from modelgen.series import FourierSeries

SIGN_RULES = {"positive": POSITIVE, "nonnegative": NONNEGATIVE, "real": REAL}


@dataclass(frozen=True)
class DeclaredParameter:
    """One [parameters] entry of a model file, as model.json carries it."""

    name: str
    description: str
    unit: str
    sign: str = "real"
    default: float | None = None
    bounds: tuple[float, float] | None = None

    def rule(self) -> Rule:
        sign = SIGN_RULES[self.sign]
        if self.bounds is None:
            return sign
        within = between(*self.bounds, closed_low=True, closed_high=True)
        return Rule(f"{sign.text} and in [{self.bounds[0]:g}, {self.bounds[1]:g}]",
                    lambda v: sign.test(v) and within.test(v))

    def check(self, value: Any) -> float:
        check(self.name, value, self.rule(), f"{self.description}, {self.unit}")
        return float(value)


@dataclass(frozen=True)
class ModelParameters:
    """A resolved parameter set of a declared model: every value, and where each came from."""

    values: Mapping[str, float]
    sources: Mapping[str, str] = field(default_factory=dict)  # "default", "file" or "override"
    path: str = ""

    def __getitem__(self, key: str) -> float:
        return self.values[key]


def read_values_file(path: str | Path) -> dict[str, Any]:
    """A flat TOML table `name = value`."""
    return read_toml(path, "parameter file")


def resolve(declared: tuple[DeclaredParameter, ...], path: str | Path | None = None,
            overrides: Mapping[str, Any] | None = None, *, model: str = "") -> ModelParameters:
    """Defaults, then the file's values, then the overrides; unknown names, missing values and
    values outside their sign or range are refused, naming the parameter and the rule."""
    by_name = {d.name: d for d in declared}
    values: dict[str, float] = {}
    sources: dict[str, str] = {}
    for d in declared:
        if d.default is not None:
            values[d.name], sources[d.name] = d.default, "default"
    for origin, given in (("file", read_values_file(path) if path is not None else {}), ("override", overrides or {})):
        for name, value in given.items():
            if name not in by_name:
                raise ParameterError(f"parameter '{name}' ({origin}) is unknown to model '{model}': known are "
                                     f"{', '.join(by_name)}")
            values[name], sources[name] = by_name[name].check(value), origin
    missing = [d.name for d in declared if d.name not in values]
    if missing:
        raise ParameterError(f"model '{model}' has no default for {', '.join(missing)}: give "
                             f"{'it' if len(missing) == 1 else 'them'} in a parameter file or as overrides")
    return ModelParameters(values, sources, str(path or ""))


def evaluate_series(series: Mapping[str, Any], values: Mapping[str, float]) -> FourierSeries:
    """An input's series from model.json, its parameter-named coefficients replaced by values."""
    def term(t: Any) -> float:
        value = values[t] if isinstance(t, str) else float(t)
        if not math.isfinite(value):
            raise ParameterError(f"input series coefficient {t!r} = {value!r} is not finite")
        return float(value)

    return FourierSeries(term(series["mean"]), tuple(map(term, series.get("cos", ()))), tuple(map(term, series.get("sin", ()))))
