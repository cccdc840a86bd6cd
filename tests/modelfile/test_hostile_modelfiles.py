"""Hostile and careless model files (issue 12, classes 1-3): each is refused with the package's error,
naming the key and the culprit, and the CLI prints it as one line with exit code 2, no traceback.

Class 1 (work an expression can cause) runs through the CLI in a child process under a memory
limit (RLIMIT_AS) and a CPU-time limit, so a regression fails the test instead of the machine.
"""

from __future__ import annotations

import resource
import subprocess
import sys
from pathlib import Path

import pytest

from modelgen.emit import model_functions
from modelgen.errors import DerivationError, ModelFileError, ModelgenError
from modelgen.modelfile.expressions import ExpressionError
from modelgen.modelfile.loader import load_model_file
from modelgen.modelfile.names import GENERATOR_NAMES
from modelgen.regenerate import generate

SPUR = Path(__file__).resolve().parents[2] / "modelgen" / "models" / "spur" / "model.toml"
MEMORY_LIMIT = 2 << 30  # bytes of address space for a probe
CPU_LIMIT = 20  # seconds of CPU time for a probe (each takes about 1.5 s)


def _spur(tmp_path: Path, *edits: tuple[str, str], name: str = "model.toml") -> Path:
    """The spur model file with each (old, new) replaced once."""
    text = SPUR.read_text()
    for old, new in edits:
        assert old in text, old
        text = text.replace(old, new, 1)
    path = tmp_path / name
    path.write_text(text)
    return path


def _limits() -> None:
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))
    resource.setrlimit(resource.RLIMIT_CPU, (CPU_LIMIT, CPU_LIMIT))


def _cli_refuses(path: Path, tmp_path: Path, *words: str) -> str:
    """Run `modelgen regenerate --model path` in a limited child: exit 2, one line naming the culprit."""
    result = subprocess.run(
        [
            sys.executable,
            "-m",
            "modelgen.cli",
            "regenerate",
            "--model",
            str(path),
            "--out",
            str(tmp_path / "out"),
        ],
        capture_output=True,
        text=True,
        timeout=2 * CPU_LIMIT,
        preexec_fn=_limits,
    )
    assert result.returncode == 2, result.stderr
    assert "Traceback" not in result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("modelgen: error:"), result.stderr
    for word in words:
        assert word in lines[0], (word, lines[0])
    return lines[0]


KINETIC = 'kinetic = "1/2*dot(x)**2"'
POTENTIAL = 'potential = "0"'


@pytest.mark.parametrize(
    ("edit", "words"),
    [
        # powers under the exponent limit one level at a time: refused before sympy computes 2**65536
        (
            (KINETIC, 'kinetic = "((((2**16)**16)**16)**16)*1/2*dot(x)**2"'),
            ["[energy] kinetic", "1e1233", "range of a double"],
        ),
        # a chain of unary minus just under the length limit: Python's parser itself gives up
        (
            (KINETIC, 'kinetic = "' + "-" * 3980 + '1/2*dot(x)**2"'),
            ["[energy] kinetic", "nested deeper than 40"],
        ),
        # nested powers of a coordinate combine: x**4096
        (
            (POTENTIAL, 'potential = "((x**16)**16)**16"'),
            ["[energy] potential", "exponent 4096", "larger than 16"],
        ),
        # a power of a power of a sum: billions of terms once expanded
        ((POTENTIAL, 'potential = "((x + 1)**16 + 1)**16"'), ["[energy] potential", "terms, more than 200"]),
        ((POTENTIAL, 'potential = "' + "9" * 3000 + '*x**2"'), ["[energy] potential", "range of a double"]),
        ((POTENTIAL, 'potential = "exp(exp(exp(100)))*x**2"'), ["[energy] potential", "range of a double"]),
    ],
)
def test_class1_expressions_that_would_exhaust_memory_or_time_are_refused(tmp_path, edit, words):
    path = _spur(tmp_path, edit)
    with pytest.raises(ExpressionError):
        load_model_file(path)
    _cli_refuses(path, tmp_path, str(path), *words)


def _parameter(name: str) -> tuple[str, str]:
    """Declare one more parameter (and use it in the potential, so the C would read it)."""
    return ("F_a = {", f'{name} = {{ description = "d", unit = "1", default = 1.0 }}\nF_a = {{')


USE = (POTENTIAL, 'potential = "0*x"')


@pytest.mark.parametrize(
    ("edits", "words"),
    [
        ([_parameter("delta")], ["[parameters] name 'delta'", "mesh coordinate"]),
        ([_parameter("delta_dot")], ["[parameters] name 'delta_dot'", "mesh coordinate"]),
        ([_parameter("x_dot")], ["[parameters] name 'x_dot'", "velocity of the coordinate 'x'"]),
        ([_parameter("x_ddot")], ["name 'x_ddot'", "acceleration of the coordinate 'x'"]),
        ([_parameter("t")], ["name 't'", "time"]),
        ([_parameter("int")], ["name 'int'", "C keyword"]),
        ([_parameter("double")], ["name 'double'", "C keyword"]),
        ([_parameter("restrict")], ["name 'restrict'", "C keyword"]),
        ([_parameter("NULL")], ["name 'NULL'", "C standard identifier"]),
        ([_parameter("exp")], ["name 'exp'", "C standard identifier"]),
        ([_parameter("INFINITY")], ["name 'INFINITY'", "C standard identifier"]),
        ([_parameter("c")], ["name 'c'", "generated C uses 'c'"]),
        ([_parameter("p")], ["name 'p'", "generated C uses 'p'"]),
        ([_parameter("X")], ["name 'X'", "generated C uses 'X'"]),
        ([_parameter("out")], ["name 'out'", "generated C uses 'out'"]),
        ([_parameter("cse0")], ["name 'cse0'", "generated C uses 'cse0'"]),
        ([_parameter("varpi")], ["name 'varpi'", "nondimensional_frequency"]),
        ([("e = {", "zeta = {")], ["[inputs] name 'zeta'", "[parameters] declares it too"]),
        (
            [("x = {", "K = {"), ('"1/2*dot(x)**2"', '"1/2*dot(K)**2"')],
            ["[coordinates] name 'K'", "generated C uses 'K'"],
        ),
        (
            [("k = {", "u = {"), ('stiffness = "k"', 'stiffness = "u"')],
            ["[inputs] name 'u'", "generated C uses 'u'"],
        ),
        (
            [("F_a = {", '"th\u03b8" = { description = "d", unit = "1" }\nF_a = {')],
            ["name 'th\u03b8'", "ASCII identifiers"],
        ),
        # a coordinate_name is the reduced state's name: it may not clash with what is declared or derived
        (
            [('coordinate_unit = "1"', 'coordinate_unit = "1"\ncoordinate_name = "zeta"')],
            ["coordinate_name 'zeta'", "declared"],
        ),
    ],
)
def test_class2_names_that_collide_are_refused_naming_the_clash(tmp_path, edits, words):
    path = _spur(tmp_path, *edits, USE)
    with pytest.raises(ModelFileError) as refused:
        load_model_file(path)
    for word in words:
        assert word in str(refused.value)


def test_class2_through_the_cli(tmp_path):
    for i, (name, why) in enumerate(
        [("delta", "mesh coordinate"), ("int", "C keyword"), ("c", "generated C uses")]
    ):
        path = _spur(tmp_path, _parameter(name), USE, name=f"m{i}.toml")
        _cli_refuses(path, tmp_path, f"[parameters] name '{name}'", why)


def test_class2_the_generator_names_are_those_the_emitter_uses(derived):
    # the refused list is kept by hand: it must hold every argument and output of the generated functions
    used = {a for f in model_functions(derived) for a in f.arguments} | {
        f.output for f in model_functions(derived)
    }
    assert used | {"c"} <= GENERATOR_NAMES


TWO = [("x = {", 'y = { description = "y", unit = "1" }\nx = {')]


@pytest.mark.parametrize(
    ("edits", "error", "words"),
    [
        (
            [(POTENTIAL, 'potential = "1e300*1e300*x**2"')],
            ExpressionError,
            ["[energy] potential", "1e600", "range of a double"],
        ),
        (
            [(POTENTIAL, 'potential = "1e-300*1e-300*x**2"')],
            ExpressionError,
            ["[energy] potential", "1e-600"],
        ),
        (
            [(POTENTIAL, 'potential = "sqrt(-1)*x**2"')],
            ExpressionError,
            ["[energy] potential", "not a real number"],
        ),
        (
            [(POTENTIAL, 'potential = "sqrt(-x**2)"')],
            ExpressionError,
            ["[energy] potential", "not real and finite"],
        ),
        (
            [(KINETIC, 'kinetic = "0"')],
            ModelFileError,
            ["[energy] kinetic", "coordinate 'x' has no kinetic energy"],
        ),
        (
            [(KINETIC, 'kinetic = "-1/2*dot(x)**2"')],
            ModelFileError,
            ["[energy] kinetic", "mass of 'x'", "never positive"],
        ),
        (
            [(KINETIC, 'kinetic = "1/2*F_a*dot(x)**2"'), ("default = 0.02", "default = -0.02")],
            ModelFileError,
            ["[energy] kinetic", "not positive definite at the declared defaults", "F_a = -0.02"],
        ),
        (TWO, ModelFileError, ["coordinate 'y' appears in no energy"]),
        (
            TWO + [(KINETIC, 'kinetic = "1/2*dot(x)**2 + 1/2*dot(y)**2 + 2*dot(x)*dot(y)"')],
            ModelFileError,
            ["not positive definite", "leading 2x2 minor (y, x) is -3"],
        ),
        (
            [(KINETIC, 'kinetic = "1/2*k*dot(x)**2"')],
            ModelFileError,
            ["[energy] kinetic", "depends on the input k"],
        ),
        (
            [(KINETIC, 'kinetic = "1/2*dot(x)**2 + x*dot(x)"')],
            ModelFileError,
            ["[energy] kinetic", "dot(x)*x"],
        ),
        (
            [(POTENTIAL, 'potential = "x**4"')],
            ModelFileError,
            ["[energy] potential", "quadratic", "depends on x"],
        ),
        ([(POTENTIAL, 'potential = "F_a*x"')], ModelFileError, ["[energy] potential", "linear in 'x'"]),
        ([('coordinate = "x"', 'coordinate = "x + 1"')], ModelFileError, ["[mesh] coordinate", "offset"]),
        (
            [('coordinate = "x"', 'coordinate = "0*x"')],
            ModelFileError,
            ["[mesh] coordinate", "depends on no coordinate"],
        ),
        (
            [('damping = "2*zeta"', 'damping = "2*zeta*x"')],
            ModelFileError,
            ["[mesh] damping", "depends on x"],
        ),
        (
            [('virtual_work = "(F_m + F_a*e)*x"', 'virtual_work = "(F_m + F_a*e)*x + dot(x)"')],
            ModelFileError,
            ["[forces] virtual_work", "velocities"],
        ),
        # each constant is a double, but the derivation divides one by the other
        (
            [(KINETIC, 'kinetic = "1/2*1e-200*dot(x)**2"'), (POTENTIAL, 'potential = "1/2*1e200*x**2"')],
            DerivationError,
            ["the derived rhs holds the constant", "range of a double"],
        ),
    ],
)
def test_class3_files_that_load_but_are_not_models_are_refused(tmp_path, edits, error, words):
    path = _spur(tmp_path, *edits)
    with pytest.raises(error) as refused:
        generate(load_model_file(path))
    assert isinstance(refused.value, ModelgenError)
    for word in words:
        assert word in str(refused.value), str(refused.value)


def test_class3_through_the_cli(tmp_path):
    cases = [
        ([(POTENTIAL, 'potential = "1e300*1e300*x**2"')], ["[energy] potential", "range of a double"]),
        ([(KINETIC, 'kinetic = "0"')], ["coordinate 'x' has no kinetic energy"]),
        ([(KINETIC, 'kinetic = "-1/2*dot(x)**2"')], ["mass of 'x'", "never positive"]),
        (TWO, ["coordinate 'y' appears in no energy"]),
    ]
    for i, (edits, words) in enumerate(cases):
        _cli_refuses(_spur(tmp_path, *edits, name=f"m{i}.toml"), tmp_path, *words)


# ---- issue 20, files: what Python would fold, round or mistake -------------------------------------


@pytest.mark.parametrize(
    ("edits", "words"),
    [
        ([('name = "spur"', f'name = "{"s" * 300}"')], ["[model] name has 300 characters, more than 64"]),
        ([(POTENTIAL, 'potential = "0*\uff58"')], ["[energy] potential", "U+FF58", "printable ASCII"]),
        (
            [(POTENTIAL, 'potential = "1e-400*x**2"')],
            ["[energy] potential", "1e-400", "below the smallest double"],
        ),
        ([_parameter("pi")], ["name 'pi'", "constant"]),
        (
            [("cos = [1.0]", "cos = [" + ", ".join(["0.0"] * 201) + "]")],
            ["[inputs.e]", "201 harmonics", "200"],
        ),
    ],
)
def test_files_python_would_fold_or_round_are_refused(tmp_path, edits, words):
    path = _spur(tmp_path, *edits)
    with pytest.raises(ModelFileError) as info:
        load_model_file(path)
    for word in words:
        assert word in str(info.value), (word, str(info.value))
    _cli_refuses(path, tmp_path, *words)


def test_a_flat_sum_is_one_level_deep_not_one_per_term(tmp_path):
    # 38 terms: a left-nested chain of 37 additions, which used to count as "nested deeper than 40"
    path = _spur(tmp_path, (POTENTIAL, 'potential = "' + " + ".join(["x**2/76"] * 38) + '"'))
    spec = load_model_file(path)
    assert str(spec.support_potential) == "x(t)**2/2"
    deep = _spur(
        tmp_path, (POTENTIAL, 'potential = "' + "(" * 25 + "x" + "+1)*2" * 25 + '"'), name="deep.toml"
    )
    with pytest.raises(ExpressionError, match="nested deeper than 40"):
        load_model_file(deep)


@pytest.mark.parametrize("name", ["l", "L", "cs", "ls", "n", "dead_zone", "mcse0", "msum3", "mcse12_2"])
def test_class2_a_state_or_input_named_as_a_kernel_variable_is_refused(tmp_path, name):
    """The lane kernels' lane loop (l, L, cs, ls), a family loop's counter and subexpressions (n,
    mcse<N>, msum<N>) and the dead zone helper share the functions that unpack the states and
    inputs: an input named l built a lane library that failed to compile (2026-12-17: the models
    then ran through CasADi). Refused for inputs and coordinates alike, naming the rule."""
    as_input = _spur(
        tmp_path, ("k = {", f"{name} = {{"), ('stiffness = "k"', f'stiffness = "{name}"'), name="i.toml"
    )
    with pytest.raises(ModelFileError) as refused:
        load_model_file(as_input)
    assert f"[inputs] name '{name}'" in str(refused.value) and "kernels use" in str(refused.value)
    as_coordinate = _spur(
        tmp_path, ("x = {", f"{name} = {{"), ('"1/2*dot(x)**2"', f'"1/2*dot({name})**2"'), name="c.toml"
    )
    with pytest.raises(ModelFileError) as refused:
        load_model_file(as_coordinate)
    assert f"[coordinates] name '{name}'" in str(refused.value) and "kernels use" in str(refused.value)


@pytest.mark.parametrize("name", ["L", "l", "n", "dead_zone", "msum0"])
def test_class2_a_parameter_may_have_a_kernel_variables_name(tmp_path, name):
    """Parameters are read from the constants c in the kernels, never unpacked beside their loop
    variables: a face width L or a tooth count n stays a parameter's name."""
    spec = load_model_file(_spur(tmp_path, _parameter(name), USE))
    assert name in [q.name for q in spec.parameters]
