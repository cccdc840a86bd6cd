"""A model file (TOML) -> ModelSpec. Every string that is an expression goes through
`parse_expression`; every key is checked, and a malformed file is refused with the key and why.

Sections: [model] name, title, source; [coordinates.NAME] description, unit; [parameters.NAME]
description, unit, sign ("positive", "nonnegative" or "real"), default, range = [low, high];
[inputs.NAME] description, unit, sign and the input's series in the mesh phase: mean, cos = [...],
sin = [...] (numbers or parameter names); [energy] kinetic, potential (velocities as dot(q));
[mesh] coordinate, coordinate_name, coordinate_description, coordinate_unit, stiffness (an input),
damping, nonlinearity ("backlash" or "none"), half_backlash; [forces] virtual_work; [damping]
rayleigh = [alpha, beta] (optional); [time] nondimensional_frequency; [drive] speed, speed_unit,
speed_description, frequency_per_speed (Hz per unit of speed: a number or an expression of
numbers), load (the parameter a run's load sets), load_unit, parameter_set (an installed parameter
set, `modelgen.parameter_sets`, that supplies the values and the inputs by case: the face gear's is
"facegear"), cases (those of its cases the model allows).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import sympy as sp

from modelgen import parameter_sets
from modelgen.errors import ModelFileError, ParameterError
from modelgen.fileio import read_toml
from modelgen.modelfile.expressions import ExpressionError, parse_expression
from modelgen.modelfile.names import MESH_COORDINATE, derived_names, refusal
from modelgen.modelfile.terms import SERIES_KEYS
from modelgen.modelfile.terms import parse_frequency_per_speed as _frequency_per_speed
from modelgen.modelfile.terms import parse_series as _series
from modelgen.modelfile.wellposed import check_well_posed
from modelgen.value_rules import SIGNS
from modelgen.modelfile.families import expand_families, family_members
from modelgen.modelfile.reference import KEYS as REFERENCE_KEYS, read_reference
from modelgen.spec import Backlash, Coordinate, Drive, Family, Mesh, ModelSpec, Quantity
from modelgen.texts import MAX_TEXT, MAX_UNIT, text_problem

SECTIONS = {
    "model": {"name", "title", "source"},
    "coordinates": None,
    "parameters": None,
    "inputs": None,
    "energy": {"kinetic", "potential"},
    "mesh": {
        "coordinate",
        "coordinate_name",
        "coordinate_description",
        "coordinate_unit",
        "stiffness",
        "damping",
        "nonlinearity",
        "half_backlash",
    },
    "meshes": None,
    "forces": {"virtual_work"},
    "damping": {"rayleigh"},
    "time": {"nondimensional_frequency"},
    "reference": REFERENCE_KEYS,
    "drive": {
        "speed",
        "speed_unit",
        "speed_description",
        "frequency_per_speed",
        "load",
        "load_unit",
        "parameter_set",
        "cases",
        "speed_range",
    },
}
MESH_KEYS = {"coordinate", "stiffness", "damping", "nonlinearity", "half_backlash", "description", "unit"}
ENERGY_TERM = re.compile(
    r"(kinetic|potential)_[A-Za-z0-9_]+"
)  # extra terms, summed into kinetic or potential
# The texts of a model file: they reach the generated C's comments, the derivation and the site
TEXTS = {
    "model": ("title", "source"),
    "mesh": ("coordinate_description", "coordinate_unit"),
    "drive": ("speed", "speed_unit", "speed_description", "load_unit"),
}
ENTRY_TEXTS = ("description", "unit")
MAX_MESHES = 64  # meshes of one model: a planetary set of 32 planets
MAX_MODEL_NAME = 64  # characters: the name prefixes file names and C identifiers
ENTRY_KEYS = {
    "coordinates": {"description", "unit", "sign"},
    "parameters": {"description", "unit", "sign", "default", "range"},
    "inputs": {"description", "unit", "sign", *SERIES_KEYS},
}


def _check_texts(data: dict, path: Path) -> None:
    """Every text of the file obeys modelgen.texts.text_problem's rule (one line of printable
    characters, no comment delimiter, trigraph or backslash), refused naming section and key."""
    found = [
        (section, key, data[section][key])
        for section, keys in TEXTS.items()
        for key in keys
        if isinstance(data.get(section), dict) and key in data[section]
    ]
    for section in ENTRY_KEYS:
        for name, entry in (data.get(section) or {}).items() if isinstance(data.get(section), dict) else ():
            if isinstance(entry, dict):
                found += [(f"{section}.{name}", key, entry[key]) for key in ENTRY_TEXTS if key in entry]
    for where, key, value in found:
        why = text_problem(value, MAX_UNIT if key.endswith("unit") else MAX_TEXT)
        if why is not None:
            raise ModelFileError(f"model file {path}: [{where}] {key} is refused: {why}")


def _table(data: dict, section: str, path: Path) -> dict:
    value = data.get(section)
    if not isinstance(value, dict):
        raise ModelFileError(f"model file {path}: section [{section}] is missing or not a table")
    return value


def _entries(data: dict, section: str, path: Path, *, sign_default: str | None) -> list[tuple[str, dict]]:
    out = []
    for name, entry in _table(data, section, path).items():
        why = refusal(name, state=section in ("coordinates", "inputs"))
        if why is not None:
            raise ModelFileError(f"model file {path}: [{section}] name '{name}' is refused: {why}")
        allowed = ENTRY_KEYS[section]
        if (
            not isinstance(entry, dict)
            or not set(entry) <= allowed
            or "description" not in entry
            or "unit" not in entry
        ):
            optional = ", ".join(sorted(allowed - {"description", "unit"}))
            raise ModelFileError(
                f"model file {path}: [{section}.{name}] needs description and unit (and may have {optional})"
            )
        sign = entry.get("sign", sign_default)
        if sign not in SIGNS:
            raise ModelFileError(
                f"model file {path}: [{section}.{name}] sign {sign!r} is unknown: choose {', '.join(SIGNS)}"
            )
        out.append((name, dict(entry, sign=sign)))
    return out


def load_model_file(path: str | Path) -> ModelSpec:
    """Read and check a model file; nothing in it is executed.

    Section by section, in this order: the sections and keys, [model], the texts, [coordinates],
    [parameters], [drive], [inputs], the names, then the expressions of [energy], [mesh], [forces],
    [damping] and [time], and [reference]; the spec is then checked to be well posed."""
    path = Path(path)
    raw = read_toml(path, "model file", ModelFileError)
    data = expand_families(raw, path)
    _check_sections(data, path)
    model = _model_table(data, path)
    _check_texts(data, path)
    t = sp.Symbol("t", real=True)
    names: dict[str, Any] = {}
    coordinates = _coordinates(data, path, t, names)
    parameters = _parameters(data, path, names)
    drive = _drive(data, path, {q.name for q in parameters})
    inputs = _inputs(data, path, t, names, {q.name for q in parameters}, drive)
    _check_names(
        path,
        coordinates,
        parameters,
        [q for _, q in inputs],
        data.get("time", {}).get("nondimensional_frequency", "varpi"),
    )
    read = _Expressions(data, path, names, t, frozenset(c.function for c in coordinates))
    rayleigh = _rayleigh(data, path, names)
    varpi_name = _varpi_name(data, path)
    declared = {c.name for c in coordinates} | {q.name for q in parameters} | {q.name for _, q in inputs}
    if "mesh" in data and "meshes" in data:
        raise ModelFileError(f"model file {path}: give one [mesh] or several [meshes.NAME], not both")
    if "meshes" in data:
        meshes = _meshes(data, path, read, {f for f, _ in inputs}, declared)
    else:
        meshes = (_one_mesh(data, path, read, {f for f, _ in inputs}, declared, coordinates, varpi_name),)
    spec = ModelSpec(
        name=str(model.get("name", "")),
        title=str(model.get("title", "")),
        source=str(model.get("source", "")),
        time=t,
        coordinates=tuple(coordinates),
        kinetic_energy=read.energy("kinetic"),
        support_potential=read.energy("potential"),
        meshes=meshes,
        virtual_work=read.expr("forces", "virtual_work"),
        rayleigh=rayleigh,
        nondimensional_frequency=sp.Symbol(varpi_name, real=True, positive=True),
        parameters=tuple(parameters),
        inputs=tuple(inputs),
        drive=drive,
        reference=read_reference(data, path, len(coordinates)),
        families=tuple(
            Family(f["name"], f["count"], f["coordinates"], f["parameters"], f["inputs"], f["meshes"])
            for f in family_members(raw)
        ),
    )
    check_well_posed(spec, f"model file {path}")
    return spec


def _check_sections(data: dict, path: Path) -> None:
    """Every section is one of SECTIONS, and every key of a fixed section one of its keys."""
    for section, content in data.items():
        if section not in SECTIONS:
            raise ModelFileError(
                f"model file {path}: section [{section}] is unknown; known: {', '.join(SECTIONS)}"
            )
        allowed = SECTIONS[section]
        if section == "energy" and isinstance(content, dict):
            allowed = allowed | {k for k in content if ENERGY_TERM.fullmatch(k)}
        if allowed is not None and isinstance(content, dict) and not set(content) <= allowed:
            extra = sorted(set(content) - allowed)[0]
            raise ModelFileError(
                f"model file {path}: key '{extra}' in [{section}] is unknown; known: {', '.join(sorted(allowed))}"
            )


def _model_table(data: dict, path: Path) -> dict:
    """[model], its name an identifier of at most MAX_MODEL_NAME characters."""
    model = _table(data, "model", path)
    if not (isinstance(model.get("name"), str) and re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", model["name"])):
        raise ModelFileError(
            f"model file {path}: [model] name must be an identifier (it prefixes the C functions: "
            "ASCII letters, digits and _, starting with a letter)"
        )
    if len(model["name"]) > MAX_MODEL_NAME:
        raise ModelFileError(
            f"model file {path}: [model] name has {len(model['name'])} characters, more than "
            f"{MAX_MODEL_NAME} (it names the generated files and C functions)"
        )
    return model


def _coordinates(data: dict, path: Path, t: sp.Symbol, names: dict[str, Any]) -> list[Coordinate]:
    """[coordinates]: each a function of time with its sign's assumptions, added to `names`."""
    coordinates = []
    for name, entry in _entries(data, "coordinates", path, sign_default="real"):
        function = sp.Function(name, **dict(SIGNS[entry["sign"]].assumptions))(t)
        coordinates.append(Coordinate(function, entry["description"], entry["unit"]))
        names[name] = function
    return coordinates


def _parameters(data: dict, path: Path, names: dict[str, Any]) -> list[Quantity]:
    """[parameters]: each a symbol with its sign, range and default, added to `names`."""
    parameters = []
    for name, entry in _entries(data, "parameters", path, sign_default="real"):
        symbol = sp.Symbol(name, **dict(SIGNS[entry["sign"]].assumptions))
        bounds = _bounds(entry, f"model file {path}: [parameters.{name}]")
        default = _default(entry, bounds, f"model file {path}: [parameters.{name}]")
        parameters.append(Quantity(symbol, entry["description"], entry["unit"], default, bounds))
        names[name] = symbol
    return parameters


def _inputs(
    data: dict, path: Path, t: sp.Symbol, names: dict[str, Any], parameters: set[str], drive: Drive
) -> list[tuple[sp.Expr, Quantity]]:
    """[inputs]: each (its function of time, its Quantity with the series), added to `names`."""
    inputs = []
    for name, entry in _entries(data, "inputs", path, sign_default="real"):
        function = sp.Function(name, **dict(SIGNS[entry["sign"]].assumptions))(t)
        series = _series(entry, f"model file {path}: [inputs.{name}]", parameters, drive)
        inputs.append(
            (
                function,
                Quantity(
                    sp.Symbol(name, **dict(SIGNS[entry["sign"]].assumptions)),
                    entry["description"],
                    entry["unit"],
                    series=series,
                ),
            )
        )
        names[name] = function
    return inputs


@dataclass(frozen=True)
class _Expressions:
    """The file's expressions by section and key, parsed over its declared names (dot(q) a velocity)."""

    data: dict
    path: Path
    names: dict[str, Any]
    t: sp.Symbol
    coordinate_functions: frozenset

    def dot(self, q):
        if q not in self.coordinate_functions:
            raise ValueError("dot() takes a coordinate")
        return sp.Derivative(q, self.t)

    def expr(self, section: str, key: str) -> sp.Expr:
        text = _table(self.data, section, self.path).get(key)
        if text is None:
            raise ModelFileError(f"model file {self.path}: [{section}] needs '{key}'")
        return parse_expression(
            text, self.names, where=f"model file {self.path}, [{section}] {key}", calls={"dot": self.dot}
        )

    def symbol(self, section: str, key: str) -> sp.Symbol:
        value = self.expr(section, key)
        if not isinstance(value, sp.Symbol):
            raise ExpressionError(f"model file {self.path}, [{section}] {key}: must name one parameter")
        return value

    def energy(self, kind: str) -> sp.Expr:
        """[energy] kinetic or potential, with its extra terms kind_NAME (a family's, one per member) added."""
        total = self.expr("energy", kind)
        for key in _table(self.data, "energy", self.path):
            if key.startswith(kind + "_"):
                total = total + self.expr("energy", key)
        return total

    def entry(self, table: dict, section: str, key: str) -> sp.Expr:
        """The expression `key` of a table that is not a section of its own ([meshes.NAME])."""
        text = table.get(key)
        if text is None:
            raise ModelFileError(f"model file {self.path}: [{section}] needs '{key}'")
        return parse_expression(
            text, self.names, where=f"model file {self.path}, [{section}] {key}", calls={"dot": self.dot}
        )


def _one_mesh(
    data: dict,
    path: Path,
    read: _Expressions,
    input_functions: set,
    declared: set[str],
    coordinates,
    varpi_name,
) -> Mesh:
    """The one [mesh] of a one-mesh model file; its reduced coordinate named coordinate_name."""
    mesh = _table(data, "mesh", path)
    stiffness = read.expr("mesh", "stiffness")
    if stiffness not in input_functions:
        raise ModelFileError(f"model file {path}, [mesh] stiffness: must name one of the [inputs]")
    nonlinearity = _nonlinearity(mesh, path)
    coordinate_name = _mesh_coordinate_name(mesh, path, declared, [c.name for c in coordinates], varpi_name)
    return Mesh(
        name=coordinate_name,
        coordinate=read.expr("mesh", "coordinate"),
        stiffness=stiffness,
        damping=read.expr("mesh", "damping"),
        nonlinearity=Backlash(read.symbol("mesh", "half_backlash")) if nonlinearity == "backlash" else None,
        description=str(mesh.get("coordinate_description", "displacement along the line of action (eq 4)")),
        unit=str(mesh.get("coordinate_unit", "m")),
    )


def _meshes(
    data: dict, path: Path, read: _Expressions, input_functions: set, declared: set[str]
) -> tuple[Mesh, ...]:
    """[meshes.NAME], one table per mesh (at most MAX_MESHES), each as [mesh] but for the reduction's
    coordinate name: coordinate, stiffness (an input), damping, nonlinearity, half_backlash,
    description and unit."""
    table = data["meshes"]
    if not isinstance(table, dict) or not table:
        raise ModelFileError(f"model file {path}: [meshes] must hold one table per mesh, [meshes.NAME]")
    if len(table) > MAX_MESHES:
        raise ModelFileError(f"model file {path}: [meshes] has {len(table)} meshes, more than {MAX_MESHES}")
    meshes = []
    for name, entry in table.items():
        section = f"meshes.{name}"
        why = refusal(name)
        if why is None and name in declared:
            why = "a coordinate, parameter or input has that name"
        if why is not None:
            raise ModelFileError(f"model file {path}: [meshes] name '{name}' is refused: {why}")
        if not isinstance(entry, dict) or not set(entry) <= MESH_KEYS or "coordinate" not in entry:
            raise ModelFileError(
                f"model file {path}: [{section}] needs coordinate, stiffness and damping (and may have "
                "nonlinearity, half_backlash, description, unit)"
            )
        for key in ("description", "unit"):
            problem = text_problem(entry.get(key, ""), MAX_UNIT if key == "unit" else MAX_TEXT)
            if problem is not None:
                raise ModelFileError(f"model file {path}: [{section}] {key} is refused: {problem}")
        stiffness = read.entry(entry, section, "stiffness")
        if stiffness not in input_functions:
            raise ModelFileError(f"model file {path}, [{section}] stiffness: must name one of the [inputs]")
        nonlinearity = _nonlinearity(entry, path, section)
        backlash = None
        if nonlinearity == "backlash":
            half = read.entry(entry, section, "half_backlash")
            if not isinstance(half, sp.Symbol):
                raise ExpressionError(
                    f"model file {path}, [{section}] half_backlash: must name one parameter"
                )
            backlash = Backlash(half)
        meshes.append(
            Mesh(
                name=name,
                coordinate=read.entry(entry, section, "coordinate"),
                stiffness=stiffness,
                damping=read.entry(entry, section, "damping"),
                nonlinearity=backlash,
                description=str(
                    entry.get("description", f"deflection of mesh {name} along its line of action")
                ),
                unit=str(entry.get("unit", "m")),
                section=f"[{section}]",
            )
        )
    return tuple(meshes)


def _nonlinearity(mesh: dict, path: Path, section: str = "mesh") -> str:
    """[mesh] nonlinearity: backlash or none (the default)."""
    nonlinearity = mesh.get("nonlinearity", "none")
    if nonlinearity not in ("backlash", "none"):
        raise ModelFileError(
            f"model file {path}, [{section}] nonlinearity {nonlinearity!r} is unknown: choose backlash or none"
        )
    return nonlinearity


def _rayleigh(data: dict, path: Path, names: dict[str, Any]) -> tuple[sp.Expr, sp.Expr]:
    """[damping] rayleigh: two parameter names [alpha, beta] (or 0), none by default."""
    rayleigh = data.get("damping", {}).get("rayleigh", ["0", "0"])
    if not (isinstance(rayleigh, list) and len(rayleigh) == 2 and all(isinstance(r, str) for r in rayleigh)):
        raise ModelFileError(f"model file {path}, [damping] rayleigh: give two parameter names [alpha, beta]")
    symbols = tuple(
        parse_expression(r, names, where=f"model file {path}, [damping] rayleigh") for r in rayleigh
    )
    for value in symbols:
        if not (isinstance(value, sp.Symbol) or value == 0):
            raise ExpressionError(f"model file {path}, [damping] rayleigh: must name two parameters")
    return symbols


def _varpi_name(data: dict, path: Path) -> str:
    """[time] nondimensional_frequency: a name, varpi by default."""
    varpi_name = data.get("time", {}).get("nondimensional_frequency", "varpi")
    if not isinstance(varpi_name, str) or not varpi_name.isidentifier():
        raise ModelFileError(f"model file {path}, [time] nondimensional_frequency: must be a name")
    return varpi_name


def _mesh_coordinate_name(
    mesh: dict, path: Path, declared: set[str], coordinates: list[str], varpi_name: str
) -> str:
    """[mesh] coordinate_name: the reduced state's name (delta by default), neither it nor its
    _dot declared or derived already."""
    coordinate_name = mesh.get("coordinate_name", MESH_COORDINATE)
    why = (
        "it must be a name"
        if not isinstance(coordinate_name, str)
        else (None if coordinate_name == MESH_COORDINATE else refusal(coordinate_name, state=True))
    )
    if why is None:
        taken = declared | set(derived_names(coordinates)) | {varpi_name}
        clash = next((n for n in (coordinate_name, coordinate_name + "_dot") if n in taken), None)
        if clash is not None:
            why = (
                f"'{clash}' is declared or derived already (the reduced state is named {coordinate_name}, "
                f"{coordinate_name}_dot)"
            )
    if why is not None:
        raise ModelFileError(
            f"model file {path}, [mesh] coordinate_name {coordinate_name!r} is refused: {why}"
        )
    return coordinate_name


def _check_names(
    path: Path, coordinates: list[Coordinate], parameters: list[Quantity], inputs: list[Quantity], varpi: Any
) -> None:
    """Every declared name means one thing: declared once, and none the derivation makes itself."""
    declared: dict[str, str] = {}
    derived = derived_names([c.name for c in coordinates])
    sections = [
        ("coordinates", [c.name for c in coordinates]),
        ("parameters", [q.name for q in parameters]),
        ("inputs", [q.name for q in inputs]),
    ]
    for section, names in sections:
        for name in names:
            if name in declared:
                raise ModelFileError(
                    f"model file {path}: [{section}] name '{name}' is refused: [{declared[name]}] "
                    "declares it too"
                )
            if name in derived:
                raise ModelFileError(
                    f"model file {path}: [{section}] name '{name}' is refused: it is {derived[name]} "
                    "in the derivation"
                )
            if name == varpi:
                raise ModelFileError(
                    f"model file {path}: [{section}] name '{name}' is refused: it is the [time] "
                    "nondimensional_frequency"
                )
            declared[name] = section


def _number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _bounds(entry: dict, where: str) -> tuple[float, float] | None:
    bounds = entry.get("range")
    if bounds is None:
        return None
    if not (
        isinstance(bounds, list)
        and len(bounds) == 2
        and all(isinstance(b, (int, float)) and not isinstance(b, bool) and not math.isnan(b) for b in bounds)
        and bounds[0] <= bounds[1]
    ):
        raise ModelFileError(
            f"{where}: range must be [low, high], two numbers with low <= high (inf allowed)"
        )
    return float(bounds[0]), float(bounds[1])


def _default(entry: dict, bounds: tuple[float, float] | None, where: str) -> float | None:
    if "default" not in entry:
        return None
    value = entry["default"]
    if isinstance(value, str):  # an expression of numbers (a family's member: 2*pi*(3 - 1)/4)
        parsed = parse_expression(value, {"pi": sp.pi}, where=f"{where} default")
        value = float(parsed) if parsed.is_number and parsed.is_real else value
    if not _number(value):
        raise ModelFileError(
            f"{where}: default {value!r} must be a finite number or an expression of numbers"
        )
    sign = entry["sign"]
    if not SIGNS[sign].rule.test(value):
        raise ModelFileError(f"{where}: default {value!r} contradicts its sign '{sign}'")
    if bounds is not None and not bounds[0] <= value <= bounds[1]:
        raise ModelFileError(f"{where}: default {value!r} is outside its range [{bounds[0]}, {bounds[1]}]")
    return float(value)


def _drive(data: dict, path: Path, parameters: set[str]) -> Drive:
    table = data.get("drive", {})
    where = f"model file {path}, [drive]"
    if not isinstance(table, dict):
        raise ModelFileError(f"{where} must be a table")
    strings = {
        k: table[k]
        for k in ("speed", "speed_unit", "speed_description", "load", "load_unit", "parameter_set")
        if k in table
    }
    for key, value in strings.items():
        if not isinstance(value, str):
            raise ModelFileError(f"{where} {key} must be a string")
    parameter_set = strings.get("parameter_set")
    known: tuple = ()
    if parameter_set is not None:
        try:
            known = parameter_sets.find(parameter_set).cases
        except ParameterError as exc:
            raise ModelFileError(f"{where} parameter_set: {exc}") from None
    load = strings.get("load")
    if load is None:
        raise ModelFileError(f"{where} needs load: the parameter a run's load sets (a torque, a force)")
    if load not in parameters:
        raise ModelFileError(
            f"{where} load '{load}' must name one of the [parameters] (a run's load sets it)"
        )
    value = _frequency_per_speed(table.get("frequency_per_speed"), where, parameter_set, parameters, load)
    cases = _cases(table.get("cases"), where, known)
    defaults = Drive()
    return Drive(
        cases=cases,
        speed=strings.get("speed", defaults.speed),
        speed_unit=strings.get("speed_unit", defaults.speed_unit),
        speed_description=strings.get("speed_description", defaults.speed_description),
        frequency_per_speed=value,
        load=load,
        load_unit=strings.get("load_unit", defaults.load_unit),
        parameter_set=parameter_set,
        speed_range=_speed_range(table.get("speed_range"), where),
    )


def _speed_range(value: Any, where: str) -> tuple[float, float] | None:
    """[drive] speed_range = [low, high]: the operating range a sweep covers by default, 0 < low < high."""
    if value is None:
        return None
    if not (
        isinstance(value, list)
        and len(value) == 2
        and all(_number(v) for v in value)
        and 0 < value[0] < value[1]
    ):
        raise ModelFileError(
            f"{where} speed_range {value!r} must be [low, high], two finite numbers with 0 < low < high"
        )
    return float(value[0]), float(value[1])


def _cases(cases: Any, where: str, known: tuple) -> tuple | None:
    """[drive] cases: a non-empty list of the parameter set's cases, or None (all of them)."""
    if cases is None:
        return None
    if not (isinstance(cases, list) and cases and all(c in known and not isinstance(c, bool) for c in cases)):
        raise ModelFileError(
            f"{where} cases {cases!r}: a non-empty list of the parameter set's cases "
            f"({', '.join(map(repr, known)) or 'none without a parameter_set'})"
        )
    return tuple(cases)
