"""The sympy-free record of a generated C function's interface: what emit fills, model.json carries
and the runtime reads back is one record, equal after the round trip."""

import json
import subprocess
import sys

import pytest

from modelgen.kernel_interface import KernelArgument, KernelInterface
from modelgen.manifest import GeneratedModel
from modelgen.resources import generated_dir


def test_every_recorded_interface_survives_the_round_trip_through_model_json():
    info = json.loads((generated_dir() / "facegear" / "model.json").read_text())
    generated = GeneratedModel.read("facegear")
    for recorded in info["kernels"]:
        interface = KernelInterface.from_json(recorded)
        assert interface.as_json() == recorded
        assert generated.kernels[interface.name] == interface
    run = generated.kernels["run_rk4"]
    assert run.restype == "c_int" and set(run.codes) == {0, 1, 2}
    assert [a.name for a in run.arguments if a.direction == "out"] == [
        "X_final", "poincare", "stats", "counts", "series",
    ]  # fmt: skip


def test_an_argument_of_an_unknown_type_or_direction_is_refused():
    with pytest.raises(ValueError, match="C type"):
        KernelArgument("x", "float *", "in", "a float")
    with pytest.raises(ValueError, match="direction"):
        KernelArgument("x", "double *", "both", "a state")
    with pytest.raises(ValueError, match="return type"):
        KernelInterface("f", "m_f", "nothing", (), "double *")


def test_the_prose_names_every_argument_with_its_shape_and_every_code():
    k = KernelInterface(
        "run",
        "m_run",
        "a run",
        (
            KernelArgument("X0", "const double *", "in", "the initial state", (4,)),
            KernelArgument("poincare", "double *", "out", "the samples", ("n_record", 4)),
            KernelArgument("series", "double *", "out", "every sample", None, optional=True),
            KernelArgument("n_record", "long", "in", "periods recorded"),
        ),
        "int",
        ((0, "finished"), (1, "non-finite")),
    )
    assert k.prose() == (
        "m_run: a run.",
        "  in   X0           the initial state [4]",
        "  out  poincare     the samples [n_record*4]",
        "  out  series       every sample (may be NULL)",
        "  in   n_record     periods recorded",
        "  returns 0: finished",
        "  returns 1: non-finite",
    )
    assert k.prototype() == (
        "int m_run(const double *restrict X0, double *restrict poincare, double *restrict series, long n_record)"
    )


def test_the_record_and_the_manifest_import_no_sympy():
    code = "import sys, modelgen.kernel_interface, modelgen.manifest; print('sympy' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
