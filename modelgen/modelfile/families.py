"""Repeated members written once: a model file's [families] expanded before it is read.

A planetary gear set has N planets, each with the same coordinates, energies and two meshes. The
model file writes them once, in an indexed family:

    [families.planet]
    index = "n"            # the placeholder {n} runs over 1 .. count
    count = 4              # {n.count} stands for the count everywhere

    [coordinates]
    "zeta_{n}" = { description = "planet {n} radial translation", unit = "m" }

Every table entry whose key holds ``{n}`` becomes ``count`` entries, ``{n}`` replaced by 1 .. count in
the key and in every text of its value; ``{n.count}`` is replaced everywhere. The expansion is text
substitution of integers only, before any check, so the expanded file is read and refused exactly
as one written out by hand (nothing here is evaluated). A placeholder outside a repeated entry, an
unknown placeholder, or an expansion past MAX_ENTRIES entries is refused.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

from modelgen.errors import ModelFileError

MAX_COUNT = 64  # members of one family
MAX_ENTRIES = 20_000  # table entries of the expanded file
_PLACEHOLDER = re.compile(r"\{([a-z])(?:\.count)?\}")
_INDEX = re.compile(r"[a-z]")


def expand_families(data: dict, path: Path) -> dict:
    """`data` (a model file's TOML) with its [families] expanded and removed."""
    families = data.get("families")
    if families is None:
        return data  # a file without families is read as it is (braces there are plain text)
    where = f"model file {path}, [families]"
    if not isinstance(families, dict) or not families:
        raise ModelFileError(f'{where} must be a table of families, [families.NAME] index = "n", count = 4')
    indices: dict[str, int] = {}
    for name, family in families.items():
        if not (isinstance(family, dict) and set(family) <= {"index", "count", "description"}):
            raise ModelFileError(
                f"{where} {name}: a family has index (one lowercase letter), count and optionally description"
            )
        index, count = family.get("index"), family.get("count")
        if not (isinstance(index, str) and _INDEX.fullmatch(index)):
            raise ModelFileError(f'{where} {name}: index {index!r} must be one lowercase letter, as "n"')
        if index in indices:
            raise ModelFileError(f"{where} {name}: index '{index}' is another family's too")
        if not (isinstance(count, int) and not isinstance(count, bool) and 1 <= count <= MAX_COUNT):
            raise ModelFileError(f"{where} {name}: count {count!r} must be an integer from 1 to {MAX_COUNT}")
        indices[index] = count
    out = {k: v for k, v in data.items() if k != "families"}
    for index, count in indices.items():
        out = _expand(out, index, count, path, [0])
    _refuse_placeholders(out, path, indices)
    return out


def _substitute(value: Any, index: str, member: int | None, count: int) -> Any:
    """`value` with {index} -> member (when given) and {index.count} -> count in every text."""
    if isinstance(value, str):
        value = value.replace("{" + index + ".count}", str(count))
        return value if member is None else value.replace("{" + index + "}", str(member))
    if isinstance(value, dict):
        return {
            _substitute(k, index, member, count): _substitute(v, index, member, count)
            for k, v in value.items()
        }
    if isinstance(value, list):
        return [_substitute(v, index, member, count) for v in value]
    return value


def _expand(table: dict, index: str, count: int, path: Path, entries: list[int]) -> dict:
    """One family over one table, recursively: repeated keys become `count` entries."""
    out: dict = {}
    token = "{" + index + "}"
    for key, value in table.items():
        members = range(1, count + 1) if token in key else (None,)
        for member in members:
            new_key = _substitute(key, index, member, count)
            new_value = _substitute(value, index, member, count) if member is not None else value
            if isinstance(new_value, dict):
                new_value = _expand(new_value, index, count, path, entries)
            elif member is None:
                new_value = _substitute(new_value, index, None, count)
            if new_key in out:
                raise ModelFileError(
                    f"model file {path}: the family of {token} makes the key '{new_key}' twice"
                )
            entries[0] += 1
            if entries[0] > MAX_ENTRIES:
                raise ModelFileError(
                    f"model file {path}: the families expand to more than {MAX_ENTRIES} entries"
                )
            out[new_key] = new_value
    return out


def _refuse_placeholders(value: Any, path: Path, indices: dict[str, int], where: str = "") -> None:
    """No {...} placeholder is left: each was a family's index inside a repeated entry."""
    if isinstance(value, dict):
        for k, v in value.items():
            _refuse_placeholders(k, path, indices, f"{where}.{k}" if where else str(k))
            _refuse_placeholders(v, path, indices, f"{where}.{k}" if where else str(k))
    elif isinstance(value, list):
        for v in value:
            _refuse_placeholders(v, path, indices, where)
    elif isinstance(value, str):
        found = _PLACEHOLDER.search(value)
        if found is not None:
            name = found.group(1)
            why = (
                f"'{{{name}}}' is used outside an entry whose key holds it (the entry is not repeated)"
                if name in indices
                else f"'{{{name}}}' is no family's placeholder ([families.NAME] index)"
            )
            raise ModelFileError(f"model file {path}: [{where or 'file'}] is refused: {why}")


def family_members(data: dict) -> tuple[dict, ...]:
    """Each family's members by section, read from the file before `expand_families`: for each
    family {"name", "index", "count", SECTION: ((member names of one repeated key), ...)} for the
    sections whose repeated keys name things (coordinates, parameters, inputs, meshes). The
    generated code may evaluate a family's members in a loop where their equations are alike."""
    families = data.get("families")
    if not isinstance(families, dict):
        return ()
    out = []
    for name, family in families.items():
        index, count = family["index"], family["count"]
        token = "{" + index + "}"
        members: dict = {"name": name, "index": index, "count": count}
        for section in ("coordinates", "parameters", "inputs", "meshes"):
            table = data.get(section)
            keys = [k for k in table if token in k] if isinstance(table, dict) else []
            members[section] = tuple(
                tuple(_substitute(k, index, m, count) for m in range(1, count + 1)) for k in keys
            )
        out.append(members)
    return tuple(out)
