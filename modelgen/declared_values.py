"""The parameter values of a model declared in its model file (defaults and allowed ranges, as the
generated model.json carries them), with a user's values from a TOML table or a dict, each checked
before any run; and its inputs from the model file's series. `DeclaredValues` is the parameter set
(`modelgen.parameter_sets`) of every model whose model file names none.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from modelgen.errors import ParameterError
from modelgen.fileio import read_toml
from modelgen.parameter_sets import Inputs, ModelParameters, OperatingRange, ParameterSet, Reference
from modelgen.value_rules import SIGNS, Rule, between, check
from modelgen.fourier import MAX_HARMONICS, FourierSeries, rectangular_wave
from modelgen.parameter_expressions import evaluate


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
        sign = SIGNS[self.sign].rule
        if self.bounds is None:
            return sign
        within = between(*self.bounds, closed_low=True, closed_high=True)
        return Rule(
            f"{sign.text} and in [{self.bounds[0]:g}, {self.bounds[1]:g}]",
            lambda v: sign.test(v) and within.test(v),
        )

    def check(self, value: Any) -> float:
        check(self.name, value, self.rule(), f"{self.description}, {self.unit}")
        return float(value)


def read_values_file(path: str | Path) -> dict[str, Any]:
    """A flat TOML table `name = value`."""
    return read_toml(path, "parameter file")


def resolve(
    declared: tuple[DeclaredParameter, ...],
    path: str | Path | None = None,
    overrides: Mapping[str, Any] | None = None,
    *,
    model: str = "",
) -> ModelParameters:
    """Defaults, then the file's values, then the overrides; unknown names, missing values and
    values outside their sign or range are refused, naming the parameter and the rule."""
    by_name = {d.name: d for d in declared}
    values: dict[str, float] = {}
    sources: dict[str, str] = {}
    for d in declared:
        if d.default is not None:
            values[d.name], sources[d.name] = d.default, "default"
    for origin, given in (
        ("file", read_values_file(path) if path is not None else {}),
        ("override", overrides or {}),
    ):
        for name, value in given.items():
            if name not in by_name:
                raise ParameterError(
                    f"parameter '{name}' ({origin}) is unknown to model '{model}': known are "
                    f"{', '.join(by_name)}"
                )
            values[name], sources[name] = by_name[name].check(value), origin
    missing = [d.name for d in declared if d.name not in values]
    if missing:
        raise ParameterError(
            f"model '{model}' has no default for {', '.join(missing)}: give "
            f"{'it' if len(missing) == 1 else 'them'} in a parameter file or as overrides"
        )
    return ModelParameters(values, sources, str(path or ""))


def evaluate_term(t: Any, values: Mapping[str, float], what: str = "input series coefficient") -> float:
    """A term's value: a number, a parameter's name, or an expression of parameters (as model.json
    carries a ParameterExpression: {"text": ..., "tree": ...}); refused unless finite."""
    if isinstance(t, Mapping):
        return evaluate(t.get("tree"), values, text=str(t.get("text")))
    if hasattr(t, "tree") and hasattr(t, "text"):  # a modelgen.spec.ParameterExpression itself
        return evaluate(t.tree, values, text=t.text)
    if isinstance(t, str):
        if t not in values:
            raise ParameterError(f"{what} {t!r} names no parameter with a value")
        value = values[t]
    elif isinstance(t, (int, float)) and not isinstance(t, bool):
        value = t
    else:
        raise ParameterError(f"{what} {t!r} is neither a number, a parameter's name nor an expression")
    if not math.isfinite(value):
        raise ParameterError(f"{what} {t!r} = {value!r} is not finite")
    return float(value)


def evaluate_series(series: Mapping[str, Any], values: Mapping[str, float]) -> FourierSeries:
    """An input's series from model.json, its terms (parameter names, expressions) replaced by
    values: mean, cos and sin, or mean and a rectangular wave of a contact ratio
    (`modelgen.fourier.rectangular_wave`), then shifted by its phase (mesh periods; 0 leaves the
    series as it is, bit for bit)."""

    def term(t: Any) -> float:
        return evaluate_term(t, values)

    wave = series.get("wave")
    if wave is None:
        found = FourierSeries(
            term(series["mean"]),
            tuple(map(term, series.get("cos", ()))),
            tuple(map(term, series.get("sin", ()))),
        )
    else:
        contact_ratio = evaluate_term(wave["contact_ratio"], values, "contact_ratio")
        if contact_ratio < 1:
            raise ParameterError(
                f"contact_ratio {wave['contact_ratio']!r} = {contact_ratio!r} is refused: it must be >= 1 "
                "(a pair of teeth is always in contact)"
            )
        harmonics = wave["harmonics"]
        if not (
            isinstance(harmonics, int) and not isinstance(harmonics, bool) and 1 <= harmonics <= MAX_HARMONICS
        ):
            raise ParameterError(f"wave harmonics {harmonics!r} must be an integer in 1..{MAX_HARMONICS}")
        found = rectangular_wave(
            term(series["mean"]),
            evaluate_term(wave["variation"], values, "variation"),
            contact_ratio,
            harmonics,
        )
    phase = series.get("phase", 0.0)
    return found if phase == 0 else found.shifted(evaluate_term(phase, values, "phase"))


def check_supplied_values(
    owner: str,
    values: Mapping[str, float],
    supplies: tuple[str, ...],
    declared: tuple[DeclaredParameter, ...],
    load: str,
) -> dict[str, float]:
    """The values a parameter set's `model_values` gives, each checked against the model file's sign
    and range of its parameter exactly as a value of the model file's own (a plugin's m_e = -1 or
    B < 0 would give 0 Hz or a sweep of nonsense); a supplied parameter the model has but the set
    gives no value is refused too (its supplies replace the model file's default; a run sets the
    `load`). `owner` names the set in the message."""
    by_name = {d.name: d for d in declared}
    missing = [n for n in supplies if n in by_name and n != load and n not in values]
    if missing:
        raise ParameterError(
            f"{owner} model_values gives no value to {', '.join(missing)}, which it supplies"
        )
    checked = dict(values)
    for name, value in values.items():
        if name in by_name:
            try:
                checked[name] = by_name[name].check(value)
            except ParameterError as exc:
                raise ParameterError(f"{owner} model_values: {exc}") from None
    return checked


def lowest_value(series: FourierSeries) -> float:
    """The least of a series' values at 16 points per harmonic (at least 64) over one mesh period,
    by one inverse FFT: a value below a sign's bound there breaks the sign for certain."""
    harmonics = series.harmonics
    points = 1 << max(6, math.ceil(math.log2(16 * (harmonics + 1))))
    spectrum = np.zeros(points // 2 + 1, dtype=complex)
    spectrum[0] = points * series.mean
    cos = np.zeros(harmonics)
    sin = np.zeros(harmonics)
    cos[: len(series.cos)] = series.cos
    sin[: len(series.sin)] = series.sin
    spectrum[1 : harmonics + 1] = points * (cos - 1j * sin) / 2
    return float(np.fft.irfft(spectrum, points).min())


def check_input_signs(owner: str, series: Mapping[str, FourierSeries], signs: Mapping[str, str]) -> None:
    """Refuse an input whose series falls below its model file's sign over a mesh period (a mesh
    stiffness or an arm that turns negative): 'positive' needs every sampled value > 0,
    'nonnegative' >= 0 (to round-off of the coefficients' size)."""
    for name, sign in signs.items():
        if sign == "real" or name not in series:
            continue
        found = series[name]
        lowest = lowest_value(found)
        size = abs(found.mean) + sum(map(abs, found.cos)) + sum(map(abs, found.sin))
        if not (lowest > 0 if sign == "positive" else lowest >= -1e-12 * size):
            raise ParameterError(
                f"{owner} inputs: input '{name}' falls to {lowest:.6g} over a mesh period: its model file "
                f"declares it {sign} (every value {'> 0' if sign == 'positive' else '>= 0'})"
            )


def check_loads(owner: str, loads: tuple[float, ...], rule: DeclaredParameter | None) -> None:
    """Refuse an operating range's load that breaks the model file's sign or range of the load."""
    if rule is None:
        return
    for load in loads:
        try:
            rule.check(load)
        except ParameterError as exc:
            raise ParameterError(f"{owner} operating_range: {exc}") from None


def mesh_frequency_per_speed(frequency: float | Mapping[str, Any], values: Mapping[str, float]) -> float:
    """The drive's frequency_per_speed: a number, or an expression of parameters (model.json's
    {"text": ..., "tree": ...}) evaluated with `values`; refused unless finite and > 0."""
    if not (isinstance(frequency, Mapping) or hasattr(frequency, "tree")):
        return frequency
    value = evaluate_term(frequency, values, "frequency_per_speed")
    if not value > 0:
        raise ParameterError(
            f"frequency_per_speed {_text(frequency)!r} = {value!r} is refused: it must be a finite number > 0"
        )
    return value


def _text(expression: Any) -> str:
    return str(expression.get("text") if isinstance(expression, Mapping) else expression.text)


class DeclaredValues(ParameterSet):
    """The parameter set of a model file that names none: its declared defaults (a flat TOML file
    or overrides over them) and its input series, no cases."""

    def __init__(
        self,
        model: str,
        declared: tuple[DeclaredParameter, ...],
        series: Mapping[str, Any],
        frequency_per_speed: float | Mapping[str, Any],
        speed_range: tuple[float, float] | None = None,
        reference: Mapping[str, Any] | None = None,
        load: str | None = None,
    ):
        self.model = model
        self.declared = declared
        self.series = series
        self.frequency_per_speed = frequency_per_speed
        self.supplies = tuple(d.name for d in declared)
        self.speed_range = speed_range
        self.published = (
            None
            if reference is None
            else Reference(
                str(reference["label"]),
                tuple(float(v) for v in reference["natural_frequencies_hz"]),
                str(reference.get("note", "")),
            )
        )
        self.load = load

    def check_case(self, case: object) -> object:
        if case is not None:
            raise ParameterError(
                f"case {case!r} is refused: model '{self.model}' has no cases (its model file "
                "names no parameter set that has them)"
            )
        return None

    def resolve(self, path: str | Path | None, overrides: Mapping[str, Any] | None) -> ModelParameters:
        return resolve(self.declared, path, overrides, model=self.model)

    def model_values(self, params: ModelParameters) -> Mapping[str, float]:
        return dict(params.values)

    def reference(self, params: ModelParameters) -> Reference | None:
        """The model file's [reference] (published frequencies of its defaults), while every value but
        the load is its default: another value makes another drive, which the table does not hold."""
        if self.published is None:
            return None
        if any(
            d.name != self.load and params.values.get(d.name, d.default) != d.default for d in self.declared
        ):
            return None
        return self.published

    def operating_range(self, params: ModelParameters) -> OperatingRange:
        """The model file's [drive] speed_range (None where it declares none); no loads of its own."""
        return OperatingRange(speeds=self.speed_range)

    def inputs(self, params: ModelParameters, case: object) -> Inputs:
        self.check_case(case)
        return Inputs(
            {n: evaluate_series(s, params.values) for n, s in self.series.items()},
            mesh_frequency_per_speed(self.frequency_per_speed, params.values),
        )
