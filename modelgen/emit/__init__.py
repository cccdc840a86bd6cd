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
from modelgen.parameter_sets import DerivationNotes
from modelgen.kernel_interface import KernelInterface
from modelgen.value_rules import sign_of
from modelgen.resources import templates_dir
from modelgen.version import __version__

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
    "parameter_expressions.py",
    "modelfile/*.py",
    "derive.py",
    "derivation_page.py",
    "derivation_layout.py",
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


def citation(notes: DerivationNotes, step: str) -> str:
    """ " (eq 20)", " (eqs 26-28)": where the parameter set's source numbers `step`, else ""."""
    number = notes.equation_numbers.get(step)
    if not number:
        return ""
    if number.startswith("eq"):
        return f" ({number})"
    return f" ({'eqs' if any(ch in number for ch in ',-') else 'eq'} {number})"


def model_functions(
    model: DerivedModel, notes: DerivationNotes = DerivationNotes()
) -> tuple[MatrixFunction, ...]:
    """The functions every generated model provides, as (name, arguments, matrix) data; each says
    what it computes in the framework's words, with the equation numbers of the parameter set's
    source where its notes give them (`DerivationNotes.equation_numbers`, keyed by derivation step)."""
    red, st = model.reduced, model.state

    def cite(step: str) -> str:
        return citation(notes, step)

    meshes = model.spec.meshes
    backlash = [m.nonlinearity.half_backlash if m.nonlinearity else 0 for m in meshes]
    if len(meshes) == 1:
        deflection_doc = f"the mesh coordinate delta{cite('mesh_coordinate')}"
        force_doc = f"the dynamic mesh force k_m f(delta) + c_m delta_dot{cite('mesh_force')}"
        backlash_doc = f"the half backlash B (0 without backlash) of the mesh law{cite('mesh_force')}"
    else:
        named = ", ".join(m.name for m in meshes)
        deflection_doc = f"each mesh's deflection delta_i ({named})"
        force_doc = f"each mesh's dynamic force k_i f(delta_i) + c_i delta_i_dot ({named})"
        backlash_doc = f"each mesh's half backlash B_i (0 without backlash) ({named})"
    return (
        MatrixFunction(
            "rhs",
            f"dX/dt of the state equation{cite('state_section')}, physical time",
            ("X", "u", "p"),
            "dX",
            st.rhs,
        ),
        MatrixFunction("jacobian", "d(dX/dt)/dX, row-major", ("X", "u", "p"), "J", st.jacobian),
        MatrixFunction(
            "mass_matrix",
            f"the reduced mass matrix{cite('reduced_mass')}, row-major",
            ("u", "p"),
            "M",
            red.mass,
        ),
        MatrixFunction(
            "stiffness_matrix",
            f"the reduced stiffness matrix{cite('reduced_stiffness')} plus the mesh stiffness linearised at "
            "f(delta) = delta, row-major",
            ("u", "p"),
            "K",
            red.linear_stiffness,
        ),
        MatrixFunction(
            "damping_matrix",
            f"the proportional damping matrix{cite('damping')} plus the mesh damping, row-major",
            ("u", "p"),
            "C",
            red.linear_damping,
        ),
        MatrixFunction(
            "mesh_deflection",
            deflection_doc,
            ("X", "u", "p"),
            "out",
            sp.ImmutableMatrix([list(red.mesh_coordinates)]),
        ),
        MatrixFunction(
            "mesh_force", force_doc, ("X", "u", "p"), "out", sp.ImmutableMatrix([list(st.mesh_forces)])
        ),
        MatrixFunction("half_backlash", backlash_doc, ("p",), "out", sp.ImmutableMatrix([backlash])),
    )


def side_functions(model: DerivedModel) -> tuple[MatrixFunction, ...]:
    """C-only: the right-hand side and Jacobian with each mesh's backlash forced to the side its
    weights w name (smooth beyond it), one function for every side: the located kernels and the flow
    integrate it between located crossings of |delta_i| = B_i, each lane with its own weights."""
    if model.state.forced is None:  # no backlash
        return ()
    rhs, jac = model.state.forced
    what = "with each mesh's f(delta_i) = w_i (delta_i - o_i B_i), w = (w_1 .. w_n, o_1 .. o_n) its side"
    return (
        MatrixFunction(
            "rhs_forced", f"dX/dt {what}", ("X", "u", "p", "w"), "dX", sp.ImmutableMatrix(rhs), internal=True
        ),
        MatrixFunction(
            "jacobian_forced",
            f"d(dX/dt)/dX {what}",
            ("X", "u", "p", "w"),
            "J",
            sp.ImmutableMatrix(jac),
            internal=True,
        ),
    )


def input_hash(model: DerivedModel, document: str, model_file: str = "") -> str:
    """sha256 of what the generated files come from: the spec, the templates, the generator's source
    (`generator_sources`: the model-file parser, spec, derive, docs, emit) and the derivation
    document (which a parameter set's notes annotate), the model file's name and modelgen's version
    (both of which the C names)."""
    h = hashlib.sha256()
    h.update(model.spec.canonical_text().encode())
    h.update(f"\nmodel file {model_file}\nmodelgen {__version__}\n".encode())
    h.update(b"\nderivation document\n" + document.encode())
    h.update(f"\nemitter {EMITTER_VERSION} sympy {sp.__version__}\n".encode())
    for template in sorted(templates_dir().glob("*.j2")):
        h.update(template.name.encode() + b"\n" + template.read_bytes())
    for name, path in generator_sources():
        h.update(name.encode() + b"\n" + path.read_bytes())
    return h.hexdigest()


def interfaces(model: DerivedModel, functions: tuple[MatrixFunction, ...]) -> tuple[KernelInterface, ...]:
    """The recorded interface of every exported C function: the matrix functions, then the kernels."""
    sizes = Sizes(
        len(model.state_descriptions), len(model.inputs), len(model.parameters), len(model.spec.meshes)
    )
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
        # every mesh, in the order of the kernels' per-mesh outputs (deflections, forces, statistics)
        "meshes": [
            {
                "name": m.name,
                "description": m.description,
                "unit": m.unit,
                "stiffness": m.stiffness.func.__name__,
                "backlash": m.nonlinearity is not None,
            }
            for m in spec.meshes
        ],
        "drive": dataclasses.asdict(spec.drive),
        **({} if spec.reference is None else {"reference": dataclasses.asdict(spec.reference)}),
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


def emit_model(
    model: DerivedModel,
    derivation_markdown: str,
    notes: DerivationNotes = DerivationNotes(),
    model_file: str = "",
) -> EmittedModel:
    """DerivedModel (+ its derivation document, the parameter set's notes that numbered it, and the
    name of the model file it came from, which the C names) -> every file of generated/NAME."""
    digest = input_hash(model, derivation_markdown, model_file)
    functions = model_functions(model, notes)
    exported = interfaces(model, functions)
    info = manifest(model, digest, functions, exported) | {
        "model_file": model_file,
        "modelgen_version": __version__,
    }
    try:
        c_source = emit_c(model, functions + side_functions(model), digest, exported, model_file)
    except PrintMethodNotImplementedError as exc:  # a function the derivation made that C cannot print
        raise DerivationError(
            f"model '{model.spec.name}': the derived equations cannot be printed as C: "
            f"{str(exc).splitlines()[0]}"
        ) from None
    files = [
        (f"{model.spec.name}.c", c_source.encode()),
        (f"{model.spec.name}.h", emit_header(model, digest, exported, model_file).encode()),
        ("model.json", (json.dumps(info, indent=2, sort_keys=True) + "\n").encode()),
        ("derivation.md", derivation_markdown.encode()),
    ]
    files += [(f"casadi/{name}.casadi", data) for name, data in emit_casadi(model, functions)]
    return EmittedModel(model.spec.name, digest, tuple(sorted(files)))
