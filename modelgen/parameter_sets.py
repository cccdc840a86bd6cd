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
import sys
from collections.abc import Mapping
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path
from types import MappingProxyType
from typing import Any

from modelgen.errors import ParameterError
from modelgen.fourier import FourierSeries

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
    """A parameter set's part of the derivation document: equation numbers of its source by step
    (keys as `modelgen.docs.STEPS`), and paragraphs printed after a step."""

    equation_numbers: Mapping[str, str] = field(default_factory=dict)
    paragraphs: Mapping[str, str] = field(default_factory=dict)


class ParameterSet:
    """The interface a parameter set implements (subclass it; the defaults are "has none").

    `supplies` names the generated model's parameters it gives values to; every other parameter
    of a model (the load apart) takes the model file's default or an override.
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
def _load(name: str, value: str) -> ParameterSet:
    found = _entry_points(tuple(sys.path))[name].load()
    if not isinstance(found, ParameterSet):
        raise ParameterError(
            f"parameter set '{name}' ({value}) is not a modelgen.parameter_sets.ParameterSet "
            f"but {type(found).__name__}"
        )
    return found


def find(name: str) -> ParameterSet:
    """The installed parameter set of this name (an entry point of the group modelgen.parameter_sets).

    Parameters
    ----------
    name : str
        As a model file's `[drive] parameter_set` names it.

    Returns
    -------
    ParameterSet
        Refused with the installed names if there is none of this name.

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
