"""A model file's [reference] table: published natural frequencies of its default values.

    [reference]
    label = "Lin & Parker 1999"
    note = "Table 2 of J. Vib. Acoust. 121 (1999), N = 4"
    natural_frequencies_hz = [0.0, 727.0, 727.0, ...]

Mode by mode in ascending order (a repeated frequency once per mode), at most one per coordinate;
`modelgen modes` prints them beside the model's and the relative error of each. Texts obey the rule
of every model-file text (modelgen.texts); nothing in the table is executed.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from modelgen.errors import ModelFileError
from modelgen.spec import PublishedFrequencies
from modelgen.texts import MAX_TEXT, text_problem

KEYS = {"label", "note", "natural_frequencies_hz"}
MAX_LABEL = 40  # characters: the label heads a column of the modes table


def read_reference(data: dict, path: Path, coordinates: int) -> PublishedFrequencies | None:
    """The [reference] of a model file of `coordinates` coordinates, checked; None without one."""
    if "reference" not in data:
        return None
    where = f"model file {path}, [reference]"
    table = data["reference"]
    if not isinstance(table, dict):
        raise ModelFileError(f"{where} must be a table")
    label = table.get("label")
    if not isinstance(label, str) or not label.strip():
        raise ModelFileError(f"{where} label must be a non-empty string (the column's name)")
    for key, limit in (("label", MAX_LABEL), ("note", MAX_TEXT)):
        if key in table:
            why = text_problem(table[key], limit)
            if why is not None:
                raise ModelFileError(f"{where} {key} is refused: {why}")
    note = table.get("note", "")
    values = table.get("natural_frequencies_hz")
    return PublishedFrequencies(label, _frequencies(values, where, coordinates), note)


def _frequencies(values: Any, where: str, coordinates: int) -> tuple[float, ...]:
    rule = (
        f"a list of 1 to {coordinates} finite numbers >= 0 (Hz), ascending: one per mode, at most one per "
        "coordinate"
    )
    if not isinstance(values, list) or not 1 <= len(values) <= coordinates:
        raise ModelFileError(f"{where} natural_frequencies_hz must be {rule}")
    for v in values:
        if not (isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) and v >= 0):
            raise ModelFileError(f"{where} natural_frequencies_hz: {v!r} is refused: it must be {rule}")
    if any(b < a for a, b in zip(values, values[1:])):
        raise ModelFileError(f"{where} natural_frequencies_hz must be ascending (mode by mode)")
    return tuple(float(v) for v in values)
