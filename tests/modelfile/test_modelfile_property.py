"""Property: a model file is either refused with a ModelgenError, or it regenerates, its C compiles
with -Werror and agrees with its CasADi functions. The files are small random 1-2 DOF models from a
grammar of names (ordinary and hostile: C keywords, the generator's own identifiers, the
derivation's names) and expressions (ordinary and hostile constants, non-quadratic terms)."""

from __future__ import annotations

import json
import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, note, settings
from hypothesis import strategies as st

from modelgen.errors import ModelgenError
from modelgen.modelfile.loader import load_model_file
from modelgen.regenerate import generate, write
from modelgen.runtime import CasadiBackend, CBackend, GeneratedModel
from tests.conftest import long_checks

COORDINATES = ["x", "y", "q1", "theta_a"]
PARAMETERS = ["m", "m2", "k1", "kb", "zeta", "b", "F", "a_1", "J_1", "omega0"]
HOSTILE = [
    "delta",
    "delta_dot",
    "c",
    "p",
    "X",
    "u",
    "out",
    "i",
    "int",
    "double",
    "restrict",
    "NULL",
    "exp",
    "cse0",
    "t",
    "M_PI",
    "x_dot",
    "y_ddot",
    "K",
    "varpi",
    "INFINITY",
    "sin",
    "entry",
    "θ",
    "bool",
    "x",
    "m",
]
CONSTANTS = [
    "1",
    "2",
    "0.5",
    "1/3",
    "3.25",
    "1e3",
    "1e-3",
    "0",
    "-1",
    "2**-3",
    "atan(1)",
    "exp(1)",
    "sqrt(2)",
]
HOSTILE_CONSTANTS = [
    "1e300*1e300",
    "((2**16)**16)**16",
    "exp(1000)",
    "sqrt(-1)",
    "log(0)",
    "2**64",
    "1e-300*1e-300",
    "-" * 60 + "1",
    "1/0",
    "(-8)**(1/3)",
    "1e200",
    "1e-200",
    "1e300",
]
# what a file gets wrong: mostly nothing, else one hostile name, hostile constants or a term outside eqs 8-16
FLAWS = ["none", "none", "none", "name", "constant", "structure"]


def _coefficients(parameters: list[str], constants):
    """Small expressions of the parameters and constants."""
    leaf = st.one_of(constants, st.sampled_from(parameters))
    return st.recursive(
        leaf,
        lambda e: st.one_of(
            st.tuples(e, e).map(lambda ab: f"({ab[0]}*{ab[1]})"),
            st.tuples(e, e).map(lambda ab: f"({ab[0]} + {ab[1]})"),
            e.map(lambda a: f"cosh({a})"),
        ),
        max_leaves=3,
    )


def _entry(description: str, **fields) -> str:
    parts = [f"description = {json.dumps(description)}", 'unit = "1"']
    parts += [f"{k} = {json.dumps(v)}" for k, v in fields.items() if v is not None]
    return "{ " + ", ".join(parts) + " }"


@st.composite
def model_files(draw) -> tuple[str, dict[str, float]]:
    """(the text of a model file, the parameter values to compare the functions at)."""
    flaw = draw(st.sampled_from(FLAWS))
    coordinates = draw(st.lists(st.sampled_from(COORDINATES), min_size=1, max_size=2, unique=True))
    parameters = draw(st.lists(st.sampled_from(PARAMETERS), min_size=1, max_size=3, unique=True))
    stiffness = "k_m"
    if flaw == "name":  # one declared name replaced by a hostile one
        hostile = draw(st.sampled_from(HOSTILE))
        where = draw(st.sampled_from(["coordinate", "parameter", "stiffness"]))
        if where == "coordinate":
            coordinates[-1] = hostile
        elif where == "parameter":
            parameters[-1] = hostile
        else:
            stiffness = hostile
    pool = (
        st.one_of(st.sampled_from(CONSTANTS), st.sampled_from(HOSTILE_CONSTANTS))
        if flaw == "constant"
        else st.sampled_from(CONSTANTS)
    )
    constants = pool
    coefficient = _coefficients(parameters, constants)
    values, lines = (
        {},
        ['[model]\nname = "prop"\ntitle = "a random model"\nsource = "hypothesis"\n', "[coordinates]"],
    )
    lines += [f"{json.dumps(q)} = {_entry('a coordinate')}" for q in coordinates]
    lines.append("\n[parameters]")
    for name in parameters:
        sign = draw(st.sampled_from(["positive", "nonnegative", "real"]))
        default = draw(
            st.sampled_from([1.0, 0.5, 2.0, None] + ([0.0, -1.0, 1e300] if flaw == "constant" else []))
        )
        values[name] = default if default is not None else draw(st.floats(0.5, 2.0))
        lines.append(f"{json.dumps(name)} = {_entry('a parameter', sign=sign, default=default)}")
    lines.append("\n[inputs]")
    lines.append(
        f"{json.dumps(stiffness)} = {_entry('mesh stiffness', sign='positive', mean=1.0, cos=[0.1])}"
    )
    lines.append(f"e_x = {_entry('excitation', mean=0.0, cos=[1.0])}")
    kinetic = [f"1/2*{draw(coefficient)}*dot({q})**2" for q in coordinates]
    potential = [f"1/2*{draw(coefficient)}*{q}**2" for q in coordinates]
    c0, c1 = coordinates[0], coordinates[-1]
    extra_t = draw(
        st.sampled_from(
            ["", f"{draw(coefficient)}*dot({c0})*dot({c1})"]
            + (
                [f"{c0}*dot({c0})**2", f"dot({c0})", f"{c0}**2", f"k_m*dot({c0})**2"]
                if flaw == "structure"
                else []
            )
        )
    )
    extra_v = draw(
        st.sampled_from(
            ["", f"{draw(constants)}*{c0}*{c1}"]
            + (
                [f"{c0}**3", f"sin({c1})", f"{draw(coefficient)}*{c0}", f"dot({c0})*{c0}"]
                if flaw == "structure"
                else []
            )
        )
    )
    mesh = " + ".join(
        f"{draw(coefficient)}*{q}"
        for q in draw(st.lists(st.sampled_from(coordinates), min_size=1, max_size=2, unique=True))
    )
    offset = (
        draw(st.sampled_from(["", f" + {draw(constants)}", f" + {c0}**2"])) if flaw == "structure" else ""
    )
    damping = draw(coefficient)
    load = parameters[0]
    nonlinearity = draw(st.sampled_from(["backlash", "none"]))
    lines.append("\n[energy]")
    lines.append(f"kinetic = {json.dumps(' + '.join(kinetic + ([extra_t] if extra_t else [])))}")
    lines.append(f"potential = {json.dumps(' + '.join(potential + ([extra_v] if extra_v else [])))}")
    lines.append("\n[mesh]")
    lines.append(f"coordinate = {json.dumps(mesh + offset)}")
    lines.append(f"stiffness = {json.dumps(stiffness)}\ndamping = {json.dumps(damping)}")
    lines.append(f"nonlinearity = {json.dumps(nonlinearity)}")
    if nonlinearity == "backlash":
        lines.append(f"half_backlash = {json.dumps(draw(st.sampled_from(parameters)))}")
    lines.append("\n[forces]")
    lines.append(f"virtual_work = {json.dumps(f'({load} + {load}*e_x)*{coordinates[0]}')}")
    lines.append(
        f'\n[drive]\nspeed = "Omega"\nspeed_unit = "1"\nfrequency_per_speed = "1"\nload = {json.dumps(load)}'
    )
    return "\n".join(lines) + "\n", values


def _agree(a: np.ndarray, b: np.ndarray, rtol: float = 1e-9) -> bool:
    """Equal to rtol of each entry's size; non-finite entries must match exactly (nan with nan)."""
    finite = np.isfinite(a) & np.isfinite(b)
    if not np.array_equal(np.isnan(a), np.isnan(b)) or not np.array_equal(
        a[~finite & ~np.isnan(a)], b[~finite & ~np.isnan(b)]
    ):
        return False
    scale = np.maximum(np.maximum(np.abs(a[finite]), np.abs(b[finite])), 1e-300)
    return bool(
        np.all(np.abs(a[finite] - b[finite]) <= rtol * np.maximum(scale, 1e-12 * np.max(scale, initial=1.0)))
    )


def check_model_file(text: str, values: dict[str, float], seed: int = 0) -> str:
    """'refused' or 'accepted'; fails on any other exception or disagreement."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "model.toml"
        path.write_text(text)
        try:
            emitted = generate(load_model_file(path))
        except ModelgenError as exc:
            note(f"refused: {exc}")
            assert "\n" not in str(exc), "a refusal is one line"
            return "refused"
        write(Path(tmp) / "out", [emitted])
        generated = GeneratedModel.read("prop", Path(tmp) / "out")
        c, cas = CBackend(generated), CasadiBackend(generated)  # the C is compiled with -Werror
        rng = np.random.default_rng(seed)
        args = {
            "X": rng.normal(size=len(generated.states)),
            "u": 1.0 + 0.1 * rng.normal(size=len(generated.inputs)),
            "p": np.array([values[n] for n in generated.parameters]),
        }
        for fn in generated.functions.values():
            inputs = [args[a] for a in fn.arguments]
            out_c, out_cas = c(fn.name, *inputs).reshape(-1), cas(fn.name, *inputs).reshape(-1)
            assert _agree(out_c, out_cas), f"{fn.name}: C {out_c} vs CasADi {out_cas}"
        return "accepted"


@pytest.mark.slow
@settings(
    max_examples=300 if long_checks() else 15,
    deadline=None,
    derandomize=not long_checks(),
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
@given(model_files(), st.integers(0, 2**32 - 1))
def test_every_model_file_is_refused_with_a_modelgen_error_or_compiles_and_agrees(case, seed):
    text, values = case
    note(text)
    check_model_file(text, values, seed)


def test_the_grammar_makes_models_that_are_accepted():
    # the property is empty if every file is refused: an ordinary file of the grammar regenerates and agrees
    text = (
        "\n".join(
            [
                '[model]\nname = "prop"\n[coordinates]',
                'x = { description = "a", unit = "1" }\ny = { description = "b", unit = "1" }',
                '[parameters]\nm = { description = "m", unit = "1", sign = "positive", default = 2.0 }',
                'kb = { description = "k", unit = "1", sign = "nonnegative", default = 0.5 }',
                'b = { description = "B", unit = "1", sign = "nonnegative", default = 0.1 }',
                '[inputs]\nkm = { description = "k", unit = "1", sign = "positive", mean = 1.0, cos = [0.1] }',
                'e_x = { description = "e", unit = "1", mean = 0.0, cos = [1.0] }',
                '[energy]\nkinetic = "1/2*m*dot(x)**2 + 1/2*cosh(1/3)*dot(y)**2 + 1/3*dot(x)*dot(y)"',
                'potential = "1/2*kb*x**2 + 1/2*(m + atan(1))*y**2"',
                '[mesh]\ncoordinate = "x - exp(1)*y"\nstiffness = "km"\ndamping = "kb*sqrt(2)"',
                'nonlinearity = "backlash"\nhalf_backlash = "b"',
                '[forces]\nvirtual_work = "(m + m*e_x)*x"',
                '[drive]\nspeed = "Omega"\nspeed_unit = "1"\nfrequency_per_speed = "1"\nload = "m"',
            ]
        )
        + "\n"
    )
    assert check_model_file(text, {"m": 2.0, "kb": 0.5, "b": 0.1}) == "accepted"
