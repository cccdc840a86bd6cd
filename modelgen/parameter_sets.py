"""Parameter sets: what supplies a model's values when its model file says `[drive] parameter_set = NAME`.

A parameter set is a plugin, found by name among the entry points of the group
`modelgen.parameter_sets` (the way xarray finds its backends and pytest its plugins): the face gear
ships one; a user adds another by installing a package that declares

    [project.entry-points."modelgen.parameter_sets"]
    mydrive = "mydrive:PARAMETER_SET"

with no change to modelgen. A parameter set reads its own parameter file (values with their
provenance), gives the generated model's parameters their values, supplies the time-varying inputs
of a case, and may carry a reference table (the paper's Table 3), an operating range, speeds a
publication names, and its own paragraphs of the derivation document. Models that name no parameter
set take the model file's declared defaults and input series (`modelgen.declared_values`).

Nothing here imports a parameter set: generic modules find them through `find`.
"""

from __future__ import annotations

import functools
import math
import numbers
import pickle
import reprlib
import sys
from collections.abc import Mapping
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np

from modelgen.errors import ModelgenError, ParameterError
from modelgen.fourier import MAX_HARMONICS, FourierSeries
from modelgen.texts import equation_number_problem, note_problem

GROUP = "modelgen.parameter_sets"


def _plain(mapping: Mapping) -> dict:
    return {k: _plain(v) if isinstance(v, Mapping) else v for k, v in mapping.items()}


@dataclass(frozen=True)
class ModelParameters:
    """A resolved parameter set: every value, where each came from, and the file's other tables
    ([expected], [operation], ...: information, not parameters)."""

    values: Mapping[str, Any]
    sources: Mapping[str, str] = field(
        default_factory=dict
    )  # "default", "file", "override", "derived (eq ...)"
    path: str = ""
    tables: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)
    parameter_set: str = ""  # the parameter set that resolved it ("": a model file's declared values)

    def __getitem__(self, key: str) -> Any:
        return self.values[key]

    def __reduce__(self):
        """Picklable (workers, Dask): the read-only views travel as plain dicts."""
        return (
            type(self),
            (_plain(self.values), _plain(self.sources), self.path, _plain(self.tables), self.parameter_set),
        )


@dataclass(frozen=True)
class Inputs:
    """The inputs of one case: a series in the mesh phase per input name, and the mesh frequency per
    unit of speed (Hz per rpm for the face gear: N_p / 60)."""

    series: Mapping[str, FourierSeries]
    frequency_per_speed: float


@dataclass(frozen=True)
class Reference:
    """A published table to compare the model with: natural frequencies in Hz, mode by mode."""

    label: str  # "Table 3"
    natural_frequencies_hz: tuple[float, ...]
    note: str = ""  # what is compared with what
    models: tuple[str, ...] = ()  # the models it is a reference for (empty: every model of the set)

    def applies_to(self, model: str) -> bool:
        return not self.models or model in self.models


@dataclass(frozen=True)
class MarkedSpeed:
    """A speed a publication names (a resonance, a jump, chaos), marked in Campbell diagrams."""

    speed: float
    where: str  # "Fig 14(3)"
    what: str


@dataclass(frozen=True)
class OperatingRange:
    """The speeds and loads the parameter file says the drive runs at (None: it does not say)."""

    speeds: tuple[float, float] | None = None
    loads: tuple[float, ...] = ()


@dataclass(frozen=True)
class DerivationNotes:
    """A parameter set's part of the derivation document and of the generated C: equation numbers of
    its source by step (keys as `modelgen.derivation_page.STEPS`), and paragraphs printed after a step.

    The derivation page heads its steps with the equation numbers, and the generated C's function
    descriptions (`modelgen.emit.model_functions`) cite those of "state_section" (rhs),
    "reduced_mass", "reduced_stiffness", "damping" (the matrices), "mesh_coordinate"
    (mesh_deflection) and "mesh_force" (mesh_force, half_backlash), and no others: a model without a
    parameter set, or a set without notes, cites none."""

    equation_numbers: Mapping[str, str] = field(default_factory=dict)
    paragraphs: Mapping[str, str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        """Notes reach the derivation page: each passes modelgen.texts' rules or is refused by step."""
        for kind, entries, problem in (
            ("equation number", self.equation_numbers, equation_number_problem),
            ("paragraph", self.paragraphs, note_problem),
        ):
            if not isinstance(entries, Mapping):
                raise ParameterError(f"derivation notes: {kind}s must be a mapping of step to text")
            for step, text in entries.items():
                why = problem(text)
                if why is not None:
                    raise ParameterError(f"derivation notes: the {kind} of step {step!r} is refused: {why}")


class ParameterSet:
    """The interface a parameter set implements (subclass it; the defaults are "has none").

    `supplies` names the generated model's parameters it gives values to; every other parameter
    of a model (the load apart) takes the model file's default or an override.

    modelgen trusts no plugin: `find` hands out each one wrapped (`CheckedParameterSet`), and a model
    is loaded only once everything its set supplies passed these checks, before any build or run.
    What a plugin must do, and what is checked:

    1. `name` is the name of its entry point; `cases` a tuple of ints or strings (() for none) with
       `default_case` among them (None without cases); `supplies` a tuple of strings; `notes` a
       DerivationNotes of strings.
    2. `check_case(case)` returns one of `cases` (None when it has none) or raises ParameterError.
    3. `resolve(path, overrides)` returns a ModelParameters: `values` a mapping of string keys,
       `parameter_set` equal to `name`, picklable (worker processes rebuild the model from it).
    4. `model_values(params)` returns a mapping from names in `supplies` to real numbers (int,
       float, numpy's; not bool or str), giving every supplied parameter the model has; each value
       is checked against the model file's sign and range of its parameter exactly as a value of
       the model file's own.
    5. `inputs(params, case)` returns Inputs: a FourierSeries per input of the model, of finite
       coefficients, at most `fourier.MAX_HARMONICS` harmonics each, not falling below 0 (sampled
       over a mesh period) where the model file declares the input positive or nonnegative; and a
       `frequency_per_speed` that is a finite number > 0.
    6. `reference(params)` returns None or a Reference: a label, natural frequencies that are finite
       numbers > 0, a note and the model names, strings.
    7. `operating_range(params)` returns an OperatingRange: speeds None or (low, high), finite, with
       0 < low < high; loads finite numbers, each checked against the model file's rule of its load.
    8. `marked_speeds()` returns a tuple of MarkedSpeed: speeds finite and > 0, `where` and `what`
       strings.

    A list is taken where a tuple is asked for. A plugin's ParameterError (or other ModelgenError)
    reaches the user as it is; any other exception, and any return that breaks these rules, is a
    one-line ParameterError naming the set and the method ("parameter set 'NAME' failed in resolve:
    ValueError: ...", "parameter set 'NAME' resolve returned a list [...], expected ...").
    """

    name: str = ""
    cases: tuple = ()  # the cases it supplies inputs for; () when it has none
    default_case: object = None
    supplies: tuple[str, ...] = ()
    notes: DerivationNotes = DerivationNotes()

    def check_case(self, case: object) -> object:
        """The case (default_case for None), refused with the list if unknown."""
        case = self.default_case if case is None else case
        if not self.cases:
            if case is not None:
                owner = (
                    f"parameter set '{self.name}'"
                    if self.name
                    else "a model whose model file names no parameter set"
                )
                raise ParameterError(f"case {case!r} is refused: {owner} has no cases")
            return None
        if isinstance(case, (bool, float)) or case not in self.cases:
            names = [repr(c) for c in self.cases]
            listed = names[0] if len(names) == 1 else f"{', '.join(names[:-1])} or {names[-1]}"
            raise ParameterError(f"case {case!r} is unknown: choose one of {listed}")
        return case

    def resolve(self, path: str | Path | None, overrides: Mapping[str, Any] | None) -> ModelParameters:
        """Read the parameter file (None: the set's own reference file), apply overrides, check."""
        raise NotImplementedError

    def model_values(self, params: ModelParameters) -> Mapping[str, float]:
        """Values of the generated model's parameters named in `supplies`."""
        raise NotImplementedError

    def inputs(self, params: ModelParameters, case: object) -> Inputs:
        """The inputs of a case, by the model file's input names."""
        raise NotImplementedError

    def reference(self, params: ModelParameters) -> Reference | None:
        return None

    def operating_range(self, params: ModelParameters) -> OperatingRange:
        return OperatingRange()

    def marked_speeds(self) -> tuple[MarkedSpeed, ...]:
        return ()


def one_line(text: object, limit: int = 300) -> str:
    """`text` on one line (a plugin's message may hold newlines) and at most `limit` characters; an
    object whose str() itself raises is named by its type."""
    try:
        flat = " ".join(str(text).split())
    except Exception:
        flat = f"(a {type(text).__name__} that cannot be shown)"
    return flat if len(flat) <= limit else flat[: limit - 3] + "..."


def shown(value: object) -> str:
    """A value as a refusal shows it: None, or its type and a short repr ("a list [1, 2]")."""
    if value is None:
        return "None"
    kind = type(value).__name__
    try:
        text = reprlib.repr(value)
    except Exception:  # a plugin's object whose repr raises
        text = "(that cannot be shown)"
    return f"{'an' if kind[:1] in 'aeiou' else 'a'} {kind} {one_line(text, 80)}"


def real_number(value: object) -> float | None:
    """`value` as a float if it is a real number (int, float, numpy's; not a bool or a string), else
    None (an int beyond any float too); finite or not, for the caller's rule to judge."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        return None
    try:
        return float(value)
    except (OverflowError, TypeError, ValueError):
        return None


class CheckedParameterSet(ParameterSet):
    """An installed plugin as modelgen uses it (what `find` returns): every call of the plugin is
    wrapped, and everything it returns is checked for the obligations of `ParameterSet` (its numbered
    list), so a plugin that raises or returns the wrong thing is one line naming it and the method,
    never a traceback nor a silent wrong number. `plugin` is the plugin itself."""

    def __init__(self, plugin: ParameterSet, name: str):
        self.plugin = plugin
        self.name = name
        self._owner = f"parameter set '{name}'"
        self.cases = tuple(
            self._sequence("cases", self._attribute("cases"), self._is_case, "an int or a str")
        )
        self.default_case = self._attribute("default_case")
        if self.cases and (not self._is_case(self.default_case) or self.default_case not in self.cases):
            raise ParameterError(
                f"{self._owner} default_case is {shown(self.default_case)}, expected one of its cases"
            )
        supplies = self._attribute("supplies")
        self.supplies = tuple(self._sequence("supplies", supplies, lambda v: isinstance(v, str), "a str"))
        notes = self._attribute("notes")
        if not (
            isinstance(notes, DerivationNotes)
            and all(
                isinstance(m, Mapping)
                and all(isinstance(k, str) and isinstance(v, str) for k, v in m.items())
                for m in (notes.equation_numbers, notes.paragraphs)
            )
        ):
            raise ParameterError(
                f"{self._owner} notes is {shown(notes)}, expected a DerivationNotes of strings by step"
            )
        self.notes = notes

    # calling the plugin
    def _attribute(self, key: str) -> Any:
        try:
            return getattr(self.plugin, key)
        except Exception as exc:
            raise ParameterError(self._failed(key, exc)) from exc

    def _failed(self, method: str, exc: BaseException) -> str:
        return f"{self._owner} failed in {method}: {type(exc).__name__}: {one_line(exc)}"

    def _call(self, method: str, *args: Any) -> Any:
        """The plugin's `method`: its own ModelgenError as it is (on one line), any other as one line."""
        try:
            return getattr(self.plugin, method)(*args)
        except ModelgenError as exc:
            text = str(exc)
            if text.strip() and "\n" not in text and "\r" not in text:
                raise
            raise ParameterError(self._failed(method, exc)) from exc
        except Exception as exc:
            raise ParameterError(self._failed(method, exc)) from exc

    def _refuse(self, method: str, got: object, expected: str) -> ParameterError:
        return ParameterError(f"{self._owner} {method} returned {shown(got)}, expected {expected}")

    @staticmethod
    def _is_case(value: object) -> bool:
        return isinstance(value, (int, str)) and not isinstance(value, bool)

    def _sequence(self, what: str, value: object, test, item: str) -> list:
        """`value` as a list if it is a tuple or list whose every item passes `test`."""
        if not isinstance(value, (tuple, list)):
            raise ParameterError(f"{self._owner} {what} is {shown(value)}, expected a tuple (each {item})")
        for v in value:
            if not test(v):
                raise ParameterError(f"{self._owner} {what} holds {shown(v)}, expected {item}")
        return list(value)

    def _number(self, method: str, what: str, value: object, positive: bool = False) -> float:
        found = real_number(value)
        if found is None or not math.isfinite(found) or (positive and not found > 0):
            rule = "a finite number > 0" if positive else "a finite number"
            raise ParameterError(f"{self._owner} {method} returned {what} = {shown(value)}, expected {rule}")
        return found

    def _strings(self, method: str, what: str, value: object) -> tuple[str, ...]:
        if not isinstance(value, (tuple, list)) or not all(isinstance(v, str) for v in value):
            raise ParameterError(
                f"{self._owner} {method} returned {what} = {shown(value)}, expected a tuple of str"
            )
        return tuple(value)

    def _text(self, method: str, what: str, value: object) -> str:
        if not isinstance(value, str):
            raise ParameterError(f"{self._owner} {method} returned {what} = {shown(value)}, expected a str")
        return value

    # the interface, checked
    def check_case(self, case: object) -> object:
        found = self._call("check_case", case)
        if self.cases and (not self._is_case(found) or found not in self.cases):
            raise self._refuse("check_case", found, "one of its cases")
        if not self.cases and found is not None:
            raise self._refuse("check_case", found, "None (it has no cases)")
        return found

    def resolve(self, path: str | Path | None, overrides: Mapping[str, Any] | None) -> ModelParameters:
        found = self._call("resolve", path, overrides)
        if not isinstance(found, ModelParameters):
            raise self._refuse("resolve", found, "a modelgen.parameter_sets.ModelParameters")
        if not isinstance(found.values, Mapping) or not all(isinstance(k, str) for k in found.values):
            raise ParameterError(
                f"{self._owner} resolve returned values {shown(found.values)}, expected a mapping of str keys"
            )
        for what in ("sources", "tables"):
            if not isinstance(getattr(found, what), Mapping):
                raise ParameterError(
                    f"{self._owner} resolve returned {what} {shown(getattr(found, what))}, expected a mapping"
                )
        if not all(isinstance(t, Mapping) for t in found.tables.values()):
            raise ParameterError(f"{self._owner} resolve returned tables that are not all mappings")
        if not isinstance(found.path, str):
            raise ParameterError(f"{self._owner} resolve returned path {shown(found.path)}, expected a str")
        if found.parameter_set != self.name:
            raise ParameterError(
                f"{self._owner} resolve returned values of parameter set {found.parameter_set!r}, "
                f"expected its own name: ModelParameters(..., parameter_set={self.name!r})"
            )
        try:
            pickle.dumps(found)
        except Exception as exc:
            raise ParameterError(
                f"{self._owner} resolve returned values that cannot be pickled (worker processes rebuild "
                f"the model from them): {type(exc).__name__}: {one_line(exc)}"
            ) from exc
        return found

    def model_values(self, params: ModelParameters) -> Mapping[str, float]:
        found = self._call("model_values", params)
        if not isinstance(found, Mapping):
            raise self._refuse("model_values", found, "a mapping of parameter names to numbers")
        values: dict[str, float] = {}
        for key, value in found.items():
            if not isinstance(key, str) or key not in self.supplies:
                raise ParameterError(
                    f"{self._owner} model_values gives {key!r}, which is not in its supplies "
                    f"({', '.join(self.supplies) or 'none'})"
                )
            number = real_number(value)
            if number is None:
                raise ParameterError(
                    f"{self._owner} model_values gives {key} = {shown(value)}, expected a number"
                )
            values[key] = number
        return values

    def inputs(self, params: ModelParameters, case: object) -> Inputs:
        found = self._call("inputs", params, case)
        if not isinstance(found, Inputs):
            raise self._refuse("inputs", found, "a modelgen.parameter_sets.Inputs")
        if not isinstance(found.series, Mapping):
            raise ParameterError(
                f"{self._owner} inputs returned series {shown(found.series)}, expected a mapping of "
                "input names to FourierSeries"
            )
        series: dict[str, FourierSeries] = {}
        for key, value in found.series.items():
            if not isinstance(key, str) or not isinstance(value, FourierSeries):
                raise ParameterError(
                    f"{self._owner} inputs returned input {key!r} = {shown(value)}, expected a "
                    "modelgen.fourier.FourierSeries"
                )
            terms = {}
            for part in ("cos", "sin"):
                given = getattr(value, part)
                if not isinstance(given, (tuple, list)):
                    raise ParameterError(
                        f"{self._owner} inputs returned input '{key}' {part} = {shown(given)}, expected a "
                        "tuple of numbers"
                    )
                if len(given) > MAX_HARMONICS:
                    raise ParameterError(
                        f"{self._owner} inputs returned input '{key}' with {len(given)} {part} harmonics, "
                        f"more than the limit of {MAX_HARMONICS}"
                    )
                terms[part] = tuple(
                    self._number("inputs", f"input '{key}' {part}[{i}]", c) for i, c in enumerate(given)
                )
            mean = self._number("inputs", f"input '{key}' mean", value.mean)
            series[key] = FourierSeries(mean, terms["cos"], terms["sin"])
        frequency = self._number("inputs", "frequency_per_speed", found.frequency_per_speed, positive=True)
        return Inputs(series, frequency)

    def reference(self, params: ModelParameters) -> Reference | None:
        found = self._call("reference", params)
        if found is None:
            return None
        if not isinstance(found, Reference):
            raise self._refuse("reference", found, "None or a modelgen.parameter_sets.Reference")
        frequencies = found.natural_frequencies_hz
        if not isinstance(frequencies, (tuple, list)) or not frequencies:
            raise ParameterError(
                f"{self._owner} reference returned natural_frequencies_hz = {shown(frequencies)}, expected "
                "a tuple of finite numbers > 0"
            )
        return Reference(
            self._text("reference", "label", found.label),
            tuple(
                self._number("reference", f"natural_frequencies_hz[{i}]", f, positive=True)
                for i, f in enumerate(frequencies)
            ),
            self._text("reference", "note", found.note),
            self._strings("reference", "models", found.models),
        )

    def operating_range(self, params: ModelParameters) -> OperatingRange:
        found = self._call("operating_range", params)
        if not isinstance(found, OperatingRange):
            raise self._refuse("operating_range", found, "a modelgen.parameter_sets.OperatingRange")
        speeds = found.speeds
        if speeds is not None:
            if not isinstance(speeds, (tuple, list)) or len(speeds) != 2:
                raise ParameterError(
                    f"{self._owner} operating_range returned speeds = {shown(speeds)}, expected None or "
                    "(low, high)"
                )
            low, high = (
                self._number("operating_range", f"speeds {end}", v, positive=True)
                for end, v in zip(("low", "high"), speeds)
            )
            if not low < high:
                raise ParameterError(
                    f"{self._owner} operating_range returned speeds = ({low:g}, {high:g}), expected "
                    "(low, high) with low < high"
                )
            speeds = (low, high)
        loads = found.loads
        if not isinstance(loads, (tuple, list)):
            raise ParameterError(
                f"{self._owner} operating_range returned loads = {shown(loads)}, expected a tuple of numbers"
            )
        return OperatingRange(
            speeds, tuple(self._number("operating_range", f"loads[{i}]", t) for i, t in enumerate(loads))
        )

    def marked_speeds(self) -> tuple[MarkedSpeed, ...]:
        found = self._call("marked_speeds")
        if not isinstance(found, (tuple, list)):
            raise self._refuse("marked_speeds", found, "a tuple of modelgen.parameter_sets.MarkedSpeed")
        marks = []
        for i, mark in enumerate(found):
            if not isinstance(mark, MarkedSpeed):
                raise ParameterError(
                    f"{self._owner} marked_speeds returned [{i}] = {shown(mark)}, expected a "
                    "modelgen.parameter_sets.MarkedSpeed"
                )
            marks.append(
                MarkedSpeed(
                    self._number("marked_speeds", f"[{i}].speed", mark.speed, positive=True),
                    self._text("marked_speeds", f"[{i}].where", mark.where),
                    self._text("marked_speeds", f"[{i}].what", mark.what),
                )
            )
        return tuple(marks)


@functools.lru_cache(maxsize=8)
def _entry_points(path: tuple[str, ...]) -> Mapping[str, metadata.EntryPoint]:
    return MappingProxyType({ep.name: ep for ep in metadata.entry_points(group=GROUP)})


def available() -> tuple[str, ...]:
    """Names of the installed parameter sets.

    Returns
    -------
    tuple of str
        Sorted; each the name of an entry point of the group `modelgen.parameter_sets`.

    Examples
    --------
    >>> from modelgen.parameter_sets import available
    >>> "facegear" in available()  # the face gear's, declared in modelgen's own pyproject.toml
    True
    """
    return tuple(sorted(_entry_points(tuple(sys.path))))


@functools.lru_cache(maxsize=32)
def _load(name: str, value: str) -> CheckedParameterSet:
    try:
        found = _entry_points(tuple(sys.path))[name].load()
    except Exception as exc:  # the plugin's module does not import, or lacks the object named
        raise ParameterError(
            f"parameter set '{name}' ({value}) failed to load: {type(exc).__name__}: {one_line(exc)}"
        ) from exc
    if not isinstance(found, ParameterSet):
        raise ParameterError(
            f"parameter set '{name}' ({value}) is not a modelgen.parameter_sets.ParameterSet "
            f"but {type(found).__name__}"
        )
    if isinstance(found, CheckedParameterSet):
        found = found.plugin
    own = getattr(found, "name", None)
    if own != name:
        raise ParameterError(
            f"parameter set '{name}' ({value}) names itself {shown(own)}: its name must be its entry point's"
        )
    return CheckedParameterSet(found, name)


def find(name: str) -> CheckedParameterSet:
    """The installed parameter set of this name (an entry point of the group modelgen.parameter_sets),
    wrapped so that each of its calls and returns is checked (`CheckedParameterSet`).

    Parameters
    ----------
    name : str
        As a model file's `[drive] parameter_set` names it.

    Returns
    -------
    CheckedParameterSet
        The plugin behind its checks (`plugin`: the plugin itself); refused with the installed names
        if there is none of this name.

    Examples
    --------
    >>> from modelgen.parameter_sets import find
    >>> values = find("facegear").resolve(None, None)  # its parameter file, with provenance
    >>> values["teeth_pinion"], values["m_p"], values.sources["teeth_pinion"]
    (19, 0.19, 'file')
    """
    points = _entry_points(tuple(sys.path))
    if name not in points:
        known = ", ".join(sorted(points)) or "none"
        raise ParameterError(
            f"parameter set '{name}' is not installed: installed are {known} "
            f"(a package declares one as an entry point of the group '{GROUP}')"
        )
    return _load(name, points[name].value)
