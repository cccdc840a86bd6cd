"""The recorded interface of the generated C: templates use exactly their context, the header and
model.json come from the same records, and the runtime's bindings and calls follow them."""

import ctypes
import json
import re

import jinja2.meta
import numpy as np
import pytest

from modelgen.emit import interfaces, side_functions, model_functions
from modelgen.emit.c_code import C_TEMPLATES, HEADER_TEMPLATE, c_context, environment, header_context
from modelgen.regenerate import generate_all
from modelgen.resources import generated_dir, templates_dir
from modelgen.runtime import CBackend, GeneratedModel


def _undeclared(name: str) -> set[str]:
    env = environment()
    return jinja2.meta.find_undeclared_variables(env.parse((templates_dir() / name).read_text()))


def test_every_template_is_one_of_the_rendered_ones():
    assert {p.name for p in templates_dir().glob("*.j2")} == set(C_TEMPLATES) | {HEADER_TEMPLATE}


def test_c_templates_use_exactly_the_context_they_are_given(derived):
    functions = model_functions(derived)
    context = c_context(
        derived, functions + side_functions(derived), "0" * 64, interfaces(derived, functions)
    )
    used = {name: _undeclared(name) for name in C_TEMPLATES}
    for name, variables in used.items():  # model.c.j2 includes the others: they share its context
        assert variables <= set(context), f"{name} uses variables no one passes: {variables - set(context)}"
    assert set().union(*used.values()) == set(context), (
        f"unused context keys: {set(context) - set().union(*used.values())}"
    )


def test_header_template_uses_exactly_its_context(derived):
    context = header_context(derived, "0" * 64, interfaces(derived, model_functions(derived)))
    assert _undeclared(HEADER_TEMPLATE) == set(context)


@pytest.mark.parametrize("name", ["facegear", "spur"])
def test_header_and_manifest_come_from_the_same_interfaces(name):
    root = generated_dir() / name
    header = (root / f"{name}.h").read_text()
    source = (root / f"{name}.c").read_text()
    info = json.loads((root / "model.json").read_text())
    assert f'#include "{name}.h"' in source and info["c_header"] == f"{name}.h"
    recorded = [f["interface"] for f in info["functions"]] + info["kernels"]
    assert {k["name"] for k in info["kernels"]} >= {
        "run_rk4",
        "run_rk4_located",
        "flow",
        "rhs_batch",
        "input_hash",
    }
    for fn in recorded:  # every prototype in the header, each argument with its recorded type
        assert f"{fn['c_symbol']}(" in header
        start = header.index(f"{fn['c_symbol']}(")
        declaration = " ".join(header[start : header.index(";", start)].split())
        for a in fn["arguments"]:
            assert (
                f"{a['c_type']}{'restrict ' if a['c_type'].endswith('*') else ' '}{a['name']}" in declaration
            )
    run = next(k for k in info["kernels"] if k["name"] == "run_rk4")
    assert run["returns"] == "int" and [c["code"] for c in run["return_codes"]] == [0, 1, 2]


def test_a_header_disagreeing_with_the_source_does_not_compile(tmp_path):
    """The header is part of the build: a prototype that no longer matches its definition is an error."""
    from modelgen import build
    from modelgen.errors import BuildError

    root = generated_dir() / "spur"
    header = (root / "spur.h").read_text().replace("long stride)", "int stride)", 1)
    with pytest.raises(BuildError, match="conflicting types"):
        build.build((root / "spur.c").read_text(), "spur", {"spur.h": header})


def test_bindings_are_derived_from_model_json():
    generated = GeneratedModel.read("spur")
    backend = CBackend(generated)
    kinds = {"c_void_p": ctypes.c_void_p, "c_long": ctypes.c_long, "c_double": ctypes.c_double}
    for name, interface in generated.kernels.items():
        kernel = backend.kernels[name]
        assert kernel.cfunction.argtypes == [kinds[a.ctype] for a in interface.arguments], name
    assert backend.kernels["run_rk4"].cfunction.restype is ctypes.c_int
    assert backend.kernels["input_hash"]().decode() == generated.input_hash
    assert backend.kernels["n_states"]() == len(generated.states)


def test_kernels_are_called_by_name_and_refuse_wrong_arrays():
    generated = GeneratedModel.read("spur")
    batch = CBackend(generated).kernels["rhs_batch"]
    n = 3
    X, u = np.zeros((n, 2)), np.ones((n, 2))
    p, dX = np.array([0.05, 0.1, 0.1, 1.0]), np.empty((n, 2))
    assert batch(n=n, X=X, u=u, p=p, dX=dX) is None and np.all(np.isfinite(dX))
    with pytest.raises(TypeError, match="missing"):
        batch(n=n, X=X, u=u, p=p)
    with pytest.raises(TypeError, match="unknown"):
        batch(n=n, X=X, u=u, p=p, dX=dX, extra=1)
    with pytest.raises(ValueError, match="6 are needed"):
        batch(n=n, X=X, u=u, p=p, dX=np.empty(5))
    with pytest.raises(TypeError, match="float64"):
        batch(n=n, X=X.astype(np.float32), u=u, p=p, dX=dX)
    with pytest.raises(TypeError, match="contiguous"):
        batch(n=n, X=np.zeros((2, n)).T, u=u, p=p, dX=dX)
    readonly = np.empty((n, 2))
    readonly.flags.writeable = False
    with pytest.raises(TypeError, match="read-only"):
        batch(n=n, X=X, u=u, p=p, dX=readonly)


def test_generated_files_include_the_header():
    for model in generate_all(["spur"]):
        assert {rel for rel, _ in model.files} >= {"spur.c", "spur.h", "model.json"}


@pytest.mark.parametrize("name", ["facegear", "facegear8", "spur"])
def test_one_rk4_step_serves_the_sweep_kernels_and_the_flow(name):
    source = (generated_dir() / name / f"{name}.c").read_text()
    step = source.index(f"static inline void {name}_step(")
    body = source[step : source.index("\n}\n", step)]
    assert (
        source.count("(h / 6.0)") == body.count("(h / 6.0)") == 2
    )  # the state's and Phi's combination, once
    plain = source[source.index(f"int {name}_run_rk4(") : source.index(f"int {name}_run_rk4_located(")]
    assert f"{name}_step({name.upper()}_PIECEWISE, " in plain and f"{name}_rhs_c(" not in plain


@pytest.mark.parametrize("name", ["facegear", "facegear8", "spur"])
def test_one_side_enum_and_no_literal_sizes_in_the_kernels(name):
    """The C names a side of the backlash one way (enum NAME_side, mapped from delta in one
    function), and the kernels' sizes by the header's macros."""
    source = (generated_dir() / name / f"{name}.c").read_text()
    upper = name.upper()
    assert (
        f"enum {name}_side {{ {upper}_PIECEWISE = -1, {upper}_ABOVE = 0, {upper}_GAP = 1, {upper}_BELOW = 2 }};"
        in source
    )
    assert source.count(f"{name}_side_of(double d, double B)") == 1
    assert not re.search(r"\bmode\b", source) and "side == 3" not in source and "<< 1" not in source
    n = len(json.loads((generated_dir() / name / "model.json").read_text())["states"])
    kernels = re.sub(r"/\*.*?\*/", "", source[source.index(f"static void {name}_inputs_at(") :], flags=re.S)
    assert f"N = {upper}_N_STATES" in kernels and f"N = {n} " not in kernels
    assert not re.search(rf"\bdouble [^;=(]*\b\w+\[{n}\]", kernels)  # no array declared with a literal size


def test_hoisted_constants_are_named_by_what_they_stand_for():
    source = (generated_dir() / "facegear" / "facegear.c").read_text()
    body = source[source.index("static void facegear_constants(") :]
    body = body[: body.index("\n}\n")]
    entries = re.findall(r"^    c\[(\d+)\] = .*;  /\* (.+) \*/$", body, re.M)
    assert entries and [int(k) for k, _ in entries] == list(range(len(entries)))
    assert ("1/m_p" in dict(entries).values()) and all(text.strip() for _, text in entries)


def test_function_descriptions_cite_only_the_parameter_sets_equation_numbers():
    """The spur pair follows no paper's numbering: its functions cite none; the face gear's cite the
    numbers of its parameter set's notes."""
    from modelgen.models.facegear.parameter_set import NOTES
    from modelgen.parameter_sets import DerivationNotes

    spur = GeneratedModel.read("spur")
    described = [k.description for k in spur.kernels.values()]
    described += [f.interface.description for f in spur.functions.values()]
    assert not [d for d in described if re.search(r"\beqs? \d", d)]
    header = (generated_dir() / "spur" / "spur.h").read_text()
    assert not re.search(r"\beqs? \d", header)
    face = {f.name: f.interface.description for f in GeneratedModel.read("facegear").functions.values()}
    assert (
        "(eqs 26-28)" in face["rhs"]
        and "(eq 20)" in face["mass_matrix"]
        and "(eq 4)" in face["mesh_deflection"]
    )
    assert NOTES.equation_numbers["state_section"] == "eqs 26-28"
    bare = {f.name: f.doc for f in model_functions(derived_spur(), DerivationNotes())}
    assert not [d for d in bare.values() if "eq" in d.split()]


def derived_spur():
    from modelgen.derive import derive
    from modelgen.regenerate import SHIPPED_MODELS

    return derive(SHIPPED_MODELS["spur"]())


@pytest.mark.parametrize("name", ["facegear", "spur"])
def test_the_c_names_its_model_file_and_modelgens_version(name):
    from modelgen.version import __version__

    for suffix in (".c", ".h"):
        head = (generated_dir() / name / f"{name}{suffix}").read_text().split("*/", 1)[0]
        assert f" * Model file: models/{name}/model.toml\n" in head
        assert f"Generated by modelgen {__version__} (sympy " in head
    info = json.loads((generated_dir() / name / "model.json").read_text())
    assert info["model_file"] == f"models/{name}/model.toml" and info["modelgen_version"] == __version__


def test_the_kernels_prose_comes_from_their_records():
    """Above each kernel's definition in NAME.c and its prototype in NAME.h stands the same prose, each
    argument and return code of its record."""
    from modelgen.emit.c_code import interface_comment

    generated = GeneratedModel.read("spur")
    source = (generated_dir() / "spur" / "spur.c").read_text()
    header = (generated_dir() / "spur" / "spur.h").read_text()
    for name in ("run_rk4", "run_rk4_located", "run_rk4_lanes", "run_rk4_lanes_located", "flow", "rhs_batch"):
        kernel = generated.kernels[name]
        prose = interface_comment(kernel)
        assert f"{prose}\n{kernel.prototype()}\n{{" in source, name
        assert f"{prose}\n{kernel.prototype()};" in header, name
        for a in kernel.arguments:
            assert f"  {a.name} " in prose
        for code, _ in kernel.return_codes:
            assert f"returns {code}: " in prose


@pytest.mark.parametrize("name", ["spur", "facegear", "facegear8"])
def test_every_located_kernel_takes_the_one_forced_right_hand_side(name):
    """One mesh as several: the located steps, the flow and the located lanes integrate the
    right-hand side forced to a side by its weights (NAME_rhs_forced), with no function per side and
    no blending of sides in the lanes."""
    source = (generated_dir() / name / f"{name}.c").read_text()
    assert f"static void {name}_rhs_forced_c(" in source and f"{name}_rhs_forced_c_lanes(" in source
    assert f"{name}_jacobian_forced_c(" in source
    assert not re.search(rf"\b{name}_(rhs|jacobian)_(above|gap|below)", source)
    assert "side_k" not in source
