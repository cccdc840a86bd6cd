"""The face gear's parameter set, the plugin its model files name (`[drive] parameter_set = "facegear"`,
an entry point of the group modelgen.parameter_sets in pyproject.toml).

It reads the face gear's parameter file (`parameter_file.py`), gives the model files' symbols their
values, supplies the inputs of the four cases (`inputs.py`), the paper's Table 3, its operating range,
the speeds its Sect. 3 names (`paper.py`) and the paper's equation numbers for the derivation document.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from modelgen.errors import ParameterError
from modelgen.models.facegear import inputs as case_inputs
from modelgen.models.facegear.paper import CLAIMED_SPEEDS
from modelgen.models.facegear.parameter_file import load_parameters, symbol_values
from modelgen.parameter_sets import (
    DerivationNotes,
    Inputs,
    MarkedSpeed,
    ModelParameters,
    OperatingRange,
    ParameterSet,
    Reference,
)
from modelgen.value_rules import POSITIVE, REAL, Rule

# The paper's equation numbers by derivation step: the derivation page heads its steps with them and
# the generated C's function descriptions cite them.
NOTES = DerivationNotes(
    equation_numbers={
        "energies": "eqs 1-4",
        "coordinates": "1",
        "kinetic": "2",
        "potential": "3",
        "mesh_coordinate": "4",
        "lagrange": "eqs 5-16",
        "gamma": "6",
        "lagrange_equations": "eq 7",
        "split": "eq 8",
        "mass": "9",
        "stiffness": "10",
        "external_force": "12, 47",
        "mesh_force": "14, 15",
        "reduction": "eqs 17-24",
        "reduced_coordinates": "18",
        "reduced_mass": "20",
        "psi": "24",
        "reduced_stiffness": "21",
        "reduced_mesh_force": "22",
        "reduced_force": "23, 47",
        "damping_section": "eq 25",
        "damping": "25",
        "state_section": "eqs 26-28",
        "state_equation": "eq 26",
        "state": "27",
        "A": "28",
        "B": "28",
    },
    paragraphs={
        "external_force": (
            "The torques carry the excitation factor $\\eta(t) = 1 + \\rho \\sin(2\\pi f_m t)$ of eq 47; "
            "the unloaded transmission error of eq 46 is $\\rho\\,\\Gamma\\mathbf M^{-1}\\mathbf F_{ex}\\sin(2\\pi f_m t)$, "
            "which is the same term. The load torque is $T_2 = T_1 \\bar r_m / R_p$, so that it balances $T_1$ at the mean arm."
        ),
        "mesh_force": (
            "With a time-varying arm $r_m(t)$, $\\frac{d}{dt}(\\Gamma\\mathbf q)$ would add "
            "$\\dot\\Gamma\\mathbf q$; like the paper (eq 17, $\\ddot\\delta = \\Gamma\\ddot{\\mathbf q}$), the model neglects "
            "the $\\dot r_m$ terms. They vanish for a constant arm, where the reduction below is exact."
        ),
        "state": (
            "The printed eq 28 puts a minus sign on $\\{\\mathbf B\\}$; with $+(\\mathbf F - \\mathbf{NF})$ in eq 26 the "
            "sign must be plus, as here."
        ),
        "linearisation": (
            "The paper's Table 3 lists those of its 6DOF drive (model `facegear`; `modelgen modes` "
            "compares them)."
        ),
    },
)


def _check_list(
    params: ModelParameters,
    table: str,
    key: str,
    value: Any,
    rule: Rule,
    what: str,
    length: int | None = None,
) -> None:
    """Refuse an [expected] or [operation] entry of the parameter file that is not a list of numbers
    obeying `rule` (of `length` items), naming the key and the file: what reference and
    operating_range read from it (`what` says what it must be)."""
    if not (
        isinstance(value, (list, tuple))
        and (length is None or len(value) == length)
        and all(rule.test(v) for v in value)
    ):
        raise ParameterError(f"{key} = {value!r} in [{table}] of {params.path} is refused: it must be {what}")


class FaceGearParameterSet(ParameterSet):
    """The seed paper's face-gear drive: its parameter file, cases 1, 2, 3 and 'unmodified'."""

    name = "facegear"
    cases = tuple(case_inputs.CASES)
    default_case = 1
    supplies = (
        "m_p",
        "m_g",
        "J_p",
        "J_g",
        "R_p",
        "rbar_m",
        "a",
        "k_px",
        "k_py",
        "k_gz",
        "k_gy",
        "c_m",
        "B",
        "alpha",
        "beta",
    )
    notes = NOTES

    def resolve(self, path: str | Path | None, overrides: Mapping[str, Any] | None) -> ModelParameters:
        return load_parameters(path, overrides)

    def model_values(self, params: ModelParameters) -> Mapping[str, float]:
        values = symbol_values(params, 0.0)
        return {k: values[k] for k in self.supplies}

    def inputs(self, params: ModelParameters, case: object) -> Inputs:
        found = case_inputs.mesh_inputs(params, self.check_case(case))
        return Inputs(found.as_dict(), found.teeth / 60.0)

    def reference(self, params: ModelParameters) -> Reference | None:
        table = params.tables.get("expected", {}).get("natural_frequencies_hz")
        if not table:
            return None
        _check_list(
            params, "expected", "natural_frequencies_hz", table, POSITIVE, "a list of finite numbers > 0 (Hz)"
        )
        return Reference(
            "Table 3",
            tuple(float(f) for f in table),
            "the 6DOF face gear's natural frequencies (its reduced 5DOF model's are the same; the 8DOF "
            "drive's motor and load add modes)",
            ("facegear",),
        )

    def operating_range(self, params: ModelParameters) -> OperatingRange:
        operation = params.tables.get("operation", {})
        speeds = operation.get("speed_range_rpm")
        if speeds is not None:
            _check_list(
                params,
                "operation",
                "speed_range_rpm",
                speeds,
                POSITIVE,
                "[low, high], finite numbers > 0 (rpm)",
                2,
            )
            if not speeds[0] < speeds[1]:
                raise ParameterError(
                    f"speed_range_rpm = {speeds!r} in [operation] of {params.path} is refused: it must be "
                    "[low, high] with low < high (rpm)"
                )
        torques = operation.get("pinion_torques", [])
        _check_list(params, "operation", "pinion_torques", torques, REAL, "a list of finite numbers (N m)")
        return OperatingRange(
            None if speeds is None else (float(speeds[0]), float(speeds[1])),
            tuple(float(t) for t in operation.get("pinion_torques", ())),
        )

    def marked_speeds(self) -> tuple[MarkedSpeed, ...]:
        return tuple(MarkedSpeed(c.rpm, c.figure, c.what) for c in CLAIMED_SPEEDS)


PARAMETER_SET = FaceGearParameterSet()
