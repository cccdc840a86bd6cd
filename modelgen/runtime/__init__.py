"""The runtime: a generated model loaded with its values (`load_model` -> `Model`), at an operating
point (`Model.at` -> `OperatingPoint`), run as a plan says (`RunPlan`). Reads generated/NAME (or a
generated model's folder); never imports sympy.

Its rooms: this one (loading: `load_model`, the `Recipe` a worker rebuilds a model from, the
backend's choice), `carried` (a user's generated folder carried to a worker that cannot see it),
`model` (`Model`: rhs, Jacobian, parameters), `inputs` and `modes` (its inputs and its
linearisation), `point` (`OperatingPoint`), `plan` (`RunPlan`, the step rule, the method's choice)
and `drive` (`Drive`: the speed's and the load's names and units).

Where a model's values come from is what its model.json says: the parameter set its model file
names (a plugin, `modelgen.parameter_sets`: values, provenance and the inputs of each case), or the
model file's declared defaults and series (`modelgen.declared_values.DeclaredValues`).
"""

from __future__ import annotations

import logging
import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from modelgen import parameter_sets
from modelgen.backends import CasadiBackend, CBackend
from modelgen.runtime.carried import Files, folder_files, holds, materialize
from modelgen.declared_values import (
    DeclaredValues,
    check_input_signs,
    check_loads,
    check_supplied_values,
    resolve,
)
from modelgen.errors import BuildError, ModelgenError, ParameterError
from modelgen.manifest import GeneratedModel
from modelgen.parameter_sets import ModelParameters, ParameterSet
from modelgen.resources import DEFAULT_MODEL
from modelgen.runtime.drive import Drive
from modelgen.runtime.model import Model
from modelgen.runtime.plan import RunPlan
from modelgen.runtime.point import OperatingPoint

__all__ = [
    "CBackend",
    "CasadiBackend",
    "Drive",
    "GeneratedModel",
    "Model",
    "OperatingPoint",
    "Recipe",
    "RunPlan",
    "load_model",
]

log = logging.getLogger(__name__)


_warned_no_compiler = False


def _backend(generated: GeneratedModel, choice: str) -> CBackend | CasadiBackend:
    """The backend `choice` names; 'auto': the compiled C, or CasADi where it cannot be built (said
    once a process)."""
    global _warned_no_compiler
    if choice == "casadi":
        return CasadiBackend(generated)
    if choice == "c":
        return CBackend(generated)
    if choice != "auto":
        raise ModelgenError(f"backend {choice!r} is unknown: choose 'auto', 'c' or 'casadi'")
    try:
        return CBackend(generated)
    except BuildError as exc:
        if not _warned_no_compiler:
            warnings.warn(
                f"modelgen: the generated C could not be built, so models run through CasADi "
                f"(slower; method 'rk4' runs as 'cvodes'). Reason: {str(exc).splitlines()[0]}",
                RuntimeWarning,
                stacklevel=3,
            )
            _warned_no_compiler = True
        backend = CasadiBackend(generated)
        backend.fallback = True  # said once already: runs need not say it again
        return backend


@dataclass(frozen=True)
class Recipe:
    """What rebuilds a Model in another process (workers, Dask): plain, picklable values."""

    model: str  # a shipped model's name or a generated model's folder
    params: ModelParameters  # as its parameter set resolved them
    case: object
    own: dict  # overrides of the model file's own parameters (those the parameter set does not supply)
    backend: str
    # a user's generated folder, file by file as it was loaded, for a worker that cannot see it
    # (a shipped model is every worker's own)
    files: Files = ()

    def rebuild(self) -> Model:
        """The model again (in a worker process): `load_model` of these values, from the carried
        folder written into this machine's cache where the client's folder is not here."""
        model = self.model
        if self.files and not holds(Path(model), self.files):
            model = str(materialize(Path(model).name, self.files))
        return load_model(self.params, model=model, case=self.case, overrides=self.own, backend=self.backend)


def _parameter_set(generated: GeneratedModel, drive: Drive) -> ParameterSet:
    """The parameter set the model file names, or its own declared values."""
    if drive.parameter_set is None:
        return DeclaredValues(
            generated.name,
            generated.declared,
            generated.input_series,
            drive.frequency_per_speed,
            drive.speed_range,
            generated.reference,
            drive.load,
        )
    return parameter_sets.find(drive.parameter_set)


def load_model(
    params: str | Path | ModelParameters | None = None,
    *,
    model: str | Path = DEFAULT_MODEL,
    case: object = None,
    overrides: Mapping[str, Any] | None = None,
    backend: str = "auto",
) -> Model:
    """A generated model ready to run, its values checked before any build.

    Parameters
    ----------
    params : path, ModelParameters or None
        A parameter file for the model's parameter set (None: the set's reference file, or the
        model file's declared defaults), or values a parameter set resolved already.
    model : str or Path
        A shipped model's name ('facegear', the default; 'facegear8', 'spur'), or the folder of a
        generated model (`modelgen regenerate --model FILE --out DIR` writes DIR/NAME).
    case : object, optional
        The parameter set's case (the face gear's 1, 2, 3 or 'unmodified'; default its first);
        models without cases take None.
    overrides : dict, optional
        Parameter values by name, over the file's.
    backend : {'auto', 'c', 'casadi'}
        'auto' compiles the generated C, or runs through CasADi where no compiler works (said once).

    Returns
    -------
    Model
        Its `state_names`, `rhs`, `jacobian`, `natural_frequencies`, inputs and parameters.

    Examples
    --------
    >>> import modelgen
    >>> spur = modelgen.load_model(model="spur", overrides={"zeta": 0.05})
    >>> spur.state_names
    ('delta', 'delta_dot')
    >>> float(spur.natural_frequencies()[0])  # 1/(2 pi) per unit time
    0.15915494309189535
    """
    generated = GeneratedModel.read(model)
    drive = Drive.from_manifest(generated.drive)
    chosen = _parameter_set(generated, drive)
    case = chosen.check_case(case)
    allowed = drive.cases
    if allowed is not None and case not in allowed:
        raise ParameterError(
            f"case {case!r} is refused for model '{generated.name}': it allows "
            f"{', '.join(map(repr, allowed))} (its model file says why)"
        )
    # the model file's own parameters (those its parameter set does not supply, the load apart) take
    # their declared defaults or overrides; every other override goes to the parameter set
    overrides = dict(overrides or {})
    load = drive.load
    own_declared = tuple(d for d in generated.declared if d.name not in chosen.supplies and d.name != load)
    own = {k: overrides.pop(k) for k in list(overrides) if k in {d.name for d in own_declared}}
    if isinstance(params, ModelParameters):
        if params.parameter_set != chosen.name:
            raise ParameterError(
                f"model '{generated.name}' takes values of "
                f"{repr(chosen.name) if chosen.name else 'its model file'}, "
                f"these are of {repr(params.parameter_set) if params.parameter_set else 'a model file'}"
            )
        if overrides:
            raise ParameterError("overrides apply to a parameter file: pass a path or None with them")
        resolved = params
    else:
        resolved = chosen.resolve(params, overrides)
    owner = f"parameter set '{chosen.name}'" if chosen.name else f"model '{generated.name}'"
    # what the set supplies is checked as the model file's own values (its signs and ranges)
    base = check_supplied_values(
        owner, chosen.model_values(resolved), chosen.supplies, generated.declared, load
    )
    base.update(resolve(own_declared, None, own, model=generated.name).values)
    missing = [n for n in generated.parameters if n != load and n not in base]
    if missing:
        raise ParameterError(
            f"model '{generated.name}': parameter set {chosen.name or '(declared)'} gives no value to "
            f"{', '.join(missing)}, and the model file declares no default for it"
        )
    inputs = chosen.inputs(resolved, case)
    unknown = [n for n in generated.inputs if n not in inputs.series]
    if unknown:
        raise ParameterError(
            f"model '{generated.name}': parameter set {chosen.name or '(declared)'} supplies no "
            f"input {', '.join(unknown)}"
        )
    check_input_signs(owner, inputs.series, generated.input_signs)
    # asked now, so that a set's bad reference, range or marks is refused at load, not mid-run
    chosen.reference(resolved)
    check_loads(
        owner,
        chosen.operating_range(resolved).loads,
        next((d for d in generated.declared if d.name == load), None),
    )
    chosen.marked_speeds()
    log.info(
        "model %s%s: values from %s (%s), backend %s",
        generated.name,
        "" if case is None else f", case {case}",
        chosen.name or "its model file",
        resolved.path or "defaults",
        backend,
    )
    shipped = isinstance(model, str) and model == generated.name
    recipe = Recipe(
        model if shipped else str(generated.root.resolve()),
        resolved,
        case,
        own,
        backend,
        () if shipped else folder_files(generated),
    )
    return Model(generated, _backend(generated, backend), chosen, resolved, case, inputs, base, recipe)
