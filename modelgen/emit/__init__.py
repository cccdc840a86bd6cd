"""Emission: DerivedModel -> the files of `generated/NAME/` (C source, CasADi Functions, manifest).

`emit_model` returns the files as bytes; writing them is the regeneration driver's job.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from pathlib import Path
from dataclasses import dataclass

import sympy as sp
from sympy.printing.codeprinter import PrintMethodNotImplementedError

from modelgen.derive import DerivedModel
from modelgen.emit.c_code import MatrixFunction, emit_c, emit_header
from modelgen.emit.interface import Sizes, kernel_interfaces, matrix_interface
from modelgen.emit.casadi_functions import emit_casadi
from modelgen.errors import DerivationError
from modelgen.kernel_interface import KernelInterface
from modelgen.value_rules import sign_of
from modelgen.resources import templates_dir

# Bump when the emitted files change for a reason neither the spec nor the generator's source shows.
EMITTER_VERSION = "1"
# The generator's own source is part of the hash: a change to how a model file is read (the
# parser, spec.py's Backlash and its piecewise force), derived, documented or printed is a change to
# what the generated files came from. Globs relative to the package, every match hashed.
GENERATOR_SOURCES = (
    "spec.py",
    "texts.py",
    "parameter_sets.py",
    "value_rules.py",
    "fourier.py",
    "modelfile/*.py",
    "derive.py",
    "derivation_page.py",
    "kernel_interface.py",
    "emit/*.py",
)


def generator_sources() -> list[tuple[str, Path]]:
    """(name relative to the package, path) of every source the generated files depend on, sorted."""
    package = Path(__file__).resolve().parent.parent
    found = {
        p.relative_to(package).as_posix(): p for pattern in GENERATOR_SOURCES for p in package.glob(pattern)
    }
    return sorted(found.items())


@dataclass(frozen=True)
class EmittedModel:
    name: str
    input_hash: str
    files: tuple[tuple[str, bytes], ...]  # (path relative to generated/NAME, content)


def model_functions(model: DerivedModel) -> tuple[MatrixFunction, ...]:
    """The functions every generated model provides, as (name, arguments, matrix) data."""
    red, st = model.reduced, model.state
    return (
        MatrixFunction(
            "rhs", "dX/dt of the state equation (eqs 26-28), physical time", ("X", "u", "p"), "dX", st.rhs
        ),
        MatrixFunction("jacobian", "d(dX/dt)/dX, row-major", ("X", "u", "p"), "J", st.jacobian),
        MatrixFunction("mass_matrix", "{M} of eq 20, row-major", ("u", "p"), "M", red.mass),
        MatrixFunction(
            "stiffness_matrix",
            "{K} of eq 21 plus the mesh stiffness linearised at f(delta) = delta, row-major",
            ("u", "p"),
            "K",
            red.linear_stiffness,
        ),
        MatrixFunction(
            "damping_matrix",
            "C of eq 25 plus the mesh damping, row-major",
            ("u", "p"),
            "C",
            red.linear_damping,
        ),
        MatrixFunction(
            "mesh_deflection",
            "the mesh coordinate delta (eq 4)",
            ("X", "u", "p"),
            "out",
            sp.ImmutableMatrix([[red.mesh_coordinate]]),
        ),
        MatrixFunction(
            "mesh_force",
            "the dynamic mesh force k_m f(delta) + c_m delta_dot (eq 15)",
            ("X", "u", "p"),
            "out",
            sp.ImmutableMatrix([[st.mesh_force]]),
        ),
        MatrixFunction(
            "half_backlash",
            "B of eq 14 (0 without backlash)",
            ("p",),
            "out",
            sp.ImmutableMatrix([[model.spec.nonlinearity.half_backlash if model.spec.nonlinearity else 0]]),
        ),
    )


def side_functions(model: DerivedModel) -> tuple[MatrixFunction, ...]:
    """C-only: the right-hand side and Jacobian on each side of the backlash (smooth beyond it),
    which the generated flow integrates between located crossings of |delta| = B."""
    if model.spec.nonlinearity is None:
        return ()
    out = []
    for mode, (rhs, jac) in zip(model.spec.nonlinearity.SIDES, model.state.sides):
        out.append(
            MatrixFunction(
                f"rhs_{mode}",
                f"dX/dt with f(delta) of the {mode} side",
                ("X", "u", "p"),
                "dX",
                sp.ImmutableMatrix(rhs),
                internal=True,
            )
        )
        out.append(
            MatrixFunction(
                f"jacobian_{mode}",
                f"d(dX/dt)/dX with f(delta) of the {mode} side",
                ("X", "u", "p"),
                "J",
                sp.ImmutableMatrix(jac),
                internal=True,
            )
        )
    return tuple(out)


def input_hash(model: DerivedModel, document: str) -> str:
    """sha256 of what the generated files come from: the spec, the templates, the generator's source
    (`generator_sources`: the model-file parser, spec, derive, docs, emit) and the derivation
    document (which a parameter set's notes annotate)."""
    h = hashlib.sha256()
    h.update(model.spec.canonical_text().encode())
    h.update(b"\nderivation document\n" + document.encode())
    h.update(f"\nemitter {EMITTER_VERSION} sympy {sp.__version__}\n".encode())
    for template in sorted(templates_dir().glob("*.j2")):
        h.update(template.name.encode() + b"\n" + template.read_bytes())
    for name, path in generator_sources():
        h.update(name.encode() + b"\n" + path.read_bytes())
    return h.hexdigest()


def interfaces(model: DerivedModel, functions: tuple[MatrixFunction, ...]) -> tuple[KernelInterface, ...]:
    """The recorded interface of every exported C function: the matrix functions, then the kernels."""
    sizes = Sizes(len(model.state_descriptions), len(model.inputs), len(model.parameters))
    name = model.spec.name
    return tuple(matrix_interface(name, f, sizes) for f in functions) + kernel_interfaces(name, sizes)


def manifest(
    model: DerivedModel,
    digest: str,
    functions: tuple[MatrixFunction, ...],
    exported: tuple[KernelInterface, ...],
) -> dict:
    """What the runtime needs to call the generated code without sympy: names, orders, shapes."""
    spec = model.spec
    return {
        "name": spec.name,
        "title": spec.title,
        "source": spec.source,
        "input_hash": digest,
        "sympy_version": sp.__version__,
        "emitter_version": EMITTER_VERSION,
        "reduced": model.reduced.reduced,
        "reduction": model.reduced.reason,
        "states": [{"name": n, "description": d, "unit": u} for n, d, u in model.state_descriptions],
        "inputs": [
            {
                "name": q.name,
                "description": q.description,
                "unit": q.unit,
                "sign": sign_of(q.symbol),
                "series": None if q.series is None else dataclasses.asdict(q.series),
            }
            for q in model.inputs
        ],
        "parameters": [
            {
                "name": q.name,
                "description": q.description,
                "unit": q.unit,
                "sign": sign_of(q.symbol),
                "default": q.default,
                "range": None if q.bounds is None else list(q.bounds),
            }
            for q in model.parameters
        ],
        "mesh_coordinate": spec.mesh_coordinate_name,
        "mesh_stiffness": spec.mesh_stiffness.func.__name__,  # the input that is the mesh spring's stiffness
        "drive": dataclasses.asdict(spec.drive),
        "c_source": f"{spec.name}.c",
        "c_header": f"{spec.name}.h",
        "functions": [
            {
                "name": f.name,
                "c_symbol": c.c_symbol,
                "arguments": list(f.arguments),
                "output": f.output,
                "shape": list(f.matrix.shape),
                "casadi": f"casadi/{f.name}.casadi",
                "interface": c.as_json(),
            }
            for f, c in zip(functions, exported)
        ],
        # the other exported C functions (whole runs, the flow, the batch rhs, sizes), by their interface
        "kernels": [c.as_json() for c in exported[len(functions) :]],
    }


def emit_model(model: DerivedModel, derivation_markdown: str) -> EmittedModel:
    """DerivedModel (+ its derivation document) -> every file of generated/NAME."""
    digest = input_hash(model, derivation_markdown)
    functions = model_functions(model)
    exported = interfaces(model, functions)
    info = manifest(model, digest, functions, exported)
    try:
        c_source = emit_c(model, functions + side_functions(model), digest, exported)
    except PrintMethodNotImplementedError as exc:  # a function the derivation made that C cannot print
        raise DerivationError(
            f"model '{model.spec.name}': the derived equations cannot be printed as C: "
            f"{str(exc).splitlines()[0]}"
        ) from None
    files = [
        (f"{model.spec.name}.c", c_source.encode()),
        (f"{model.spec.name}.h", emit_header(model, digest, exported).encode()),
        ("model.json", (json.dumps(info, indent=2, sort_keys=True) + "\n").encode()),
        ("derivation.md", derivation_markdown.encode()),
    ]
    files += [(f"casadi/{name}.casadi", data) for name, data in emit_casadi(model, functions)]
    return EmittedModel(model.spec.name, digest, tuple(sorted(files)))
