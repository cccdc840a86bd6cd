"""The face gear's parameter file: schema, derived quantities (eqs 37-44) and validation.

`load_parameters` reads a TOML file shaped like `reference.toml` (sections [design], [system],
[operation], [expected]), applies flat overrides, refuses anything that breaks a rule, and
derives what is not given: pitch radius, Tregold contact ratio (eqs 37-39), single-tooth
stiffness k_tp (eq 40), support stiffnesses (eqs 41-44) and the mesh damping c_m. Any derived
quantity can be given directly instead (a measured bearing stiffness, say).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from types import MappingProxyType
from typing import Any

from modelgen.models.facegear import gearing
from modelgen.errors import ParameterError
from modelgen.fileio import read_toml
from modelgen.fourier import MAX_HARMONICS
from modelgen.parameter_sets import ModelParameters
from modelgen.value_rules import (
    NONNEGATIVE,
    NONNEGATIVE_INTEGER,
    POSITIVE,
    POSITIVE_INTEGER,
    Rule,
    between,
    check,
)

REFERENCE_FILE = Path(__file__).with_name("reference.toml")
HARMONICS = Rule(
    f"must be an integer in [0, {MAX_HARMONICS}] (harmonics of an input)",
    lambda v: NONNEGATIVE_INTEGER.test(v) and v <= MAX_HARMONICS,
)

SHAFT = Rule(
    "must be a table with steps = [{length, diameter}, ...] (each > 0) and L_l, L_r > 0",
    lambda v: (
        isinstance(v, Mapping)
        and set(v) == {"steps", "L_l", "L_r"}
        and isinstance(v["steps"], list)
        and len(v["steps"]) > 0
        and all(
            isinstance(s, Mapping)
            and set(s) == {"length", "diameter"}
            and POSITIVE.test(s["length"])
            and POSITIVE.test(s["diameter"])
            for s in v["steps"]
        )
        and POSITIVE.test(v["L_l"])
        and POSITIVE.test(v["L_r"])
    ),
)
AMPLITUDES = Rule(
    "must be a list of finite numbers",
    lambda v: (
        isinstance(v, (list, tuple))
        and all(isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) for x in v)
    ),
)


# Plausible physical ranges: far outside them the model's numbers lose meaning in double precision
# (a mass of 1e-300 kg makes the mass matrix singular, one of 1e300 kg turns modes into 0 Hz)
def _plausible(low: float, high: float, *, zero: bool = False) -> Rule:
    inside = between(low, high, closed_low=zero)
    return Rule(
        f"must be a finite number {'>=' if zero else '>'} {low if zero else 0:g} within the plausible range "
        f"{'[' if zero else '('}{low:g}, {high:g})",
        inside.test,
    )


MASS = _plausible(1e-6, 1e6)  # kg
INERTIA = _plausible(1e-12, 1e6)  # kg m^2
LENGTH = _plausible(1e-5, 10.0)  # m
STIFFNESS = _plausible(1.0, 1e15)  # N/m
MODULUS = _plausible(1e6, 1e13)  # Pa
BACKLASH = _plausible(0.0, 0.01, zero=True)  # m

# Every key a parameter file or an override may set, with its rule and unit.
KEYS: dict[str, tuple[Rule, str, str]] = {
    # design data (Table 1, reconstructed)
    "teeth_pinion": (POSITIVE_INTEGER, "1", "N_p"),
    "teeth_face_gear": (POSITIVE_INTEGER, "1", "N_g"),
    "teeth_shaper": (POSITIVE_INTEGER, "1", "N_s, the shaper that generates the face gear"),
    "module_mm": (POSITIVE, "mm", "module"),
    "pressure_angle_deg": (between(0.0, 45.0), "deg", "normal pressure angle a"),
    "shaft_angle_deg": (between(0.0, 180.0), "deg", "shaft angle gamma"),
    "addendum_coefficient": (POSITIVE, "1", "addendum / module"),
    "dedendum_coefficient": (POSITIVE, "1", "dedendum / module"),
    "face_gear_inner_radius_mm": (POSITIVE, "mm", "inner radius of the face-gear teeth"),
    "face_gear_outer_radius_mm": (POSITIVE, "mm", "outer radius of the face-gear teeth"),
    "profile_modification_per_mm": (NONNEGATIVE, "1/mm", "parabolic profile modification of the pinion"),
    # system parameters (Table 2, reconstructed)
    "m_p": (MASS, "kg", "pinion mass (a mass)"),
    "m_g": (MASS, "kg", "face-gear mass (a mass)"),
    "J_p": (INERTIA, "kg m^2", "pinion moment of inertia"),
    "J_g": (INERTIA, "kg m^2", "face-gear moment of inertia"),
    "R_p": (LENGTH, "m", "pinion pitch radius (derived: module * N_p / 2)"),
    "r_m": (LENGTH, "m", "mean arm of meshing force"),
    "k_0": (STIFFNESS, "N/m", "mean mesh stiffness (eq 40)"),
    "k_tp": (STIFFNESS, "N/m", "single-tooth mesh stiffness (derived: k_0 / ICR, eq 40)"),
    "contact_ratio": (POSITIVE, "1", "Tregold contact ratio ICR (derived: eqs 37-39)"),
    "mesh_stiffness_harmonics": (HARMONICS, "1", "N in eqs 13 and 40"),
    "arm_harmonics": (HARMONICS, "1", "N in eq 36"),
    "arm_harmonic_amplitudes": (AMPLITUDES, "m", "r_mv1..r_mvN of eq 36 (sine terms)"),
    "arm_harmonic_cos_amplitudes": (AMPLITUDES, "m", "cosine terms eq 36 omits (the phase of a fitted arm)"),
    "mesh_damping_ratio": (NONNEGATIVE, "1", "zeta in c_m = 2 zeta sqrt(k_0 m_e)"),
    "c_m": (NONNEGATIVE, "N s/m", "mesh damping (derived from mesh_damping_ratio)"),
    "rayleigh_alpha": (NONNEGATIVE, "1/s", "alpha of eq 25"),
    "rayleigh_beta": (NONNEGATIVE, "s", "beta of eq 25"),
    "half_backlash": (BACKLASH, "m", "B of eq 14"),
    "load_ratio": (between(0.0, 1.0, closed_low=True), "1", "rho of eqs 46-47"),
    "youngs_modulus": (MODULUS, "Pa", "E of eq 41"),
    "shear_modulus": (MODULUS, "Pa", "G of eq 45"),
    "bearing_stiffness": (STIFFNESS, "N/m", "k_Bx = k_By of eq 43"),
    "pinion_shaft": (SHAFT, "", "pinion shaft (eqs 41-42)"),
    "face_gear_shaft": (SHAFT, "", "face-gear shaft (eqs 41-42)"),
    "k_px": (STIFFNESS, "N/m", "pinion support stiffness x (derived: eqs 41-44)"),
    "k_py": (STIFFNESS, "N/m", "pinion support stiffness y (derived: eqs 41-44)"),
    "k_gz": (STIFFNESS, "N/m", "face-gear support stiffness z (derived: eqs 41-44)"),
    "k_gy": (STIFFNESS, "N/m", "face-gear support stiffness y (derived: eqs 41-44)"),
}
PARAMETER_SECTIONS = ("design", "system")
INFO_SECTIONS = {
    "operation": {"pinion_torques", "speed_range_rpm"},
    "expected": {"natural_frequencies_hz", "tregold_contact_ratio"},
}


class FaceGearParameters(ModelParameters):
    """A resolved, checked face-gear parameter set; its file's [expected] and [operation] tables too."""

    @property
    def expected(self) -> Mapping[str, Any]:
        return self.tables.get("expected", {})

    @property
    def operation(self) -> Mapping[str, Any]:
        return self.tables.get("operation", {})


def effective_mass(v: Mapping[str, Any]) -> float:
    a = math.radians(v["pressure_angle_deg"])
    c2 = math.cos(a) ** 2
    return 1.0 / (
        v["R_p"] ** 2 * c2 / v["J_p"] + v["r_m"] ** 2 * c2 / v["J_g"] + 1.0 / v["m_p"] + 1.0 / v["m_g"]
    )


def _read_file(path: Path) -> tuple[dict, dict, dict]:
    data = read_toml(path, "parameter file")
    flat: dict[str, Any] = {}
    info: dict[str, dict] = {}
    for section, content in data.items():
        if section in PARAMETER_SECTIONS:
            if not isinstance(content, dict):
                raise ParameterError(f"[{section}] in {path} must be a table")
            for key, value in content.items():
                if key not in KEYS:
                    raise ParameterError(
                        f"parameter '{key}' in [{section}] of {path} is unknown; known keys: {', '.join(KEYS)}"
                    )
                if key in flat:
                    raise ParameterError(f"parameter '{key}' is given twice in {path}")
                flat[key] = value
        elif section in INFO_SECTIONS:
            unknown = set(content) - INFO_SECTIONS[section]
            if unknown:
                raise ParameterError(
                    f"key '{sorted(unknown)[0]}' in [{section}] of {path} is unknown; known: "
                    f"{', '.join(sorted(INFO_SECTIONS[section]))}"
                )
            info[section] = dict(content)
        else:
            raise ParameterError(
                f"section [{section}] of {path} is unknown; known: {', '.join([*PARAMETER_SECTIONS, *INFO_SECTIONS])}"
            )
    return flat, info.get("expected", {}), info.get("operation", {})


def load_parameters(
    path: str | Path | None = None, overrides: Mapping[str, Any] | None = None
) -> FaceGearParameters:
    """Read, merge, check and complete a face-gear parameter set (None: the reference set)."""
    path = Path(path) if path is not None else REFERENCE_FILE
    given, expected, operation = _read_file(path)
    sources = {k: "file" for k in given}
    for key, value in (overrides or {}).items():
        if key not in KEYS:
            raise ParameterError(f"override '{key}' is not a parameter; known keys: {', '.join(KEYS)}")
        given[key] = value
        sources[key] = "override"
    for key, value in given.items():
        rule, _, meaning = KEYS[key]
        check(key, value, rule, meaning)
    values = _complete(given, sources)
    tables = {"expected": MappingProxyType(expected), "operation": MappingProxyType(operation)}
    return FaceGearParameters(
        MappingProxyType(values), MappingProxyType(sources), str(path), MappingProxyType(tables), "facegear"
    )


def _require(values: Mapping[str, Any], key: str, needed_for: str) -> Any:
    if key not in values:
        raise ParameterError(f"parameter '{key}' is missing: it is needed for {needed_for}")
    return values[key]


def _complete(given: dict[str, Any], sources: dict[str, str]) -> dict[str, Any]:
    """Derive every quantity not given, then check the rules that involve several keys."""
    v = dict(given)
    for key in ("m_p", "m_g", "J_p", "J_g", "r_m", "pressure_angle_deg", "teeth_pinion"):
        _require(v, key, "the equations of motion")

    def derive(key: str, eq: str, compute) -> None:
        if key not in v:
            v[key] = compute()
            sources[key] = f"derived ({eq})"

    derive(
        "R_p",
        "module * N_p / 2",
        lambda: gearing.pitch_radius(_require(v, "module_mm", "R_p"), _require(v, "teeth_pinion", "R_p")),
    )
    derive(
        "contact_ratio",
        "eqs 37-39",
        lambda: gearing.tregold_contact_ratio(
            _require(v, "teeth_pinion", "the contact ratio"),
            _require(v, "teeth_face_gear", "the contact ratio"),
            _require(v, "module_mm", "the contact ratio"),
            v["pressure_angle_deg"],
            _require(v, "shaft_angle_deg", "the contact ratio"),
            _require(v, "addendum_coefficient", "the contact ratio"),
        ),
    )
    icr = v["contact_ratio"]
    if not 1.0 <= icr < 2.0:
        raise ParameterError(
            f"parameter 'contact_ratio' = {icr:.4g} is refused: eq 40's rectangular mesh stiffness "
            "holds only for 1 <= contact ratio < 2"
        )
    if "k_0" not in v and "k_tp" in v:
        v["k_0"] = v["k_tp"] * icr
        sources["k_0"] = "derived (k_tp * ICR, eq 40)"
    derive("k_tp", "k_0 / ICR, eq 40", lambda: _require(v, "k_0", "the mesh stiffness") / icr)
    if not math.isclose(v["k_tp"] * icr, v["k_0"], rel_tol=1e-9):
        raise ParameterError(
            f"parameters 'k_0' = {v['k_0']!r} and 'k_tp' = {v['k_tp']!r} are refused together: "
            f"eq 40 needs k_0 = ICR * k_tp with ICR = {icr:.6g}"
        )
    for key, shaft in (
        ("k_px", "pinion_shaft"),
        ("k_py", "pinion_shaft"),
        ("k_gz", "face_gear_shaft"),
        ("k_gy", "face_gear_shaft"),
    ):
        derive(key, "eqs 41-44", lambda shaft=shaft, key=key: _support(v, shaft, key))
    derive("mesh_stiffness_harmonics", "default", lambda: 5)
    derive("arm_harmonics", "default", lambda: len(v.get("arm_harmonic_amplitudes", ())) or 5)
    derive("arm_harmonic_amplitudes", "default: constant arm", lambda: [0.0] * v["arm_harmonics"])
    derive(
        "arm_harmonic_cos_amplitudes",
        "default: sine terms only, as eq 36",
        lambda: [0.0] * v["arm_harmonics"],
    )
    for key in ("arm_harmonic_amplitudes", "arm_harmonic_cos_amplitudes"):
        v[key] = tuple(float(x) for x in v[key])
        if len(v[key]) != v["arm_harmonics"]:
            raise ParameterError(
                f"parameter '{key}' has {len(v[key])} entries: it must have arm_harmonics = {v['arm_harmonics']} (N of eq 36)"
            )
    if sum(abs(x) for x in v["arm_harmonic_amplitudes"] + v["arm_harmonic_cos_amplitudes"]) >= v["r_m"]:
        raise ParameterError(
            "parameter 'arm_harmonic_amplitudes' is refused: the sum of the arm harmonics' magnitudes must be "
            f"below the mean arm r_m = {v['r_m']} so that r_m(t) stays positive"
        )
    for key, default in (
        ("rayleigh_alpha", 0.0),
        ("rayleigh_beta", 0.0),
        ("half_backlash", 0.0),
        ("load_ratio", 0.0),
    ):
        derive(key, "default", lambda default=default: default)
    derive(
        "c_m",
        "2 zeta sqrt(k_0 m_e)",
        lambda: gearing.mesh_damping(_require(v, "mesh_damping_ratio", "c_m"), v["k_0"], effective_mass(v)),
    )
    inner, outer = v.get("face_gear_inner_radius_mm"), v.get("face_gear_outer_radius_mm")
    if inner is not None and outer is not None and not inner < outer:
        raise ParameterError(
            f"parameters 'face_gear_inner_radius_mm' = {inner} and 'face_gear_outer_radius_mm' = {outer} "
            "are refused: the inner radius must be below the outer radius"
        )
    return v


def _support(v: Mapping[str, Any], shaft_key: str, key: str) -> float:
    shaft = _require(v, shaft_key, key)
    steps = [(s["length"], s["diameter"]) for s in shaft["steps"]]
    return gearing.support_stiffness(
        _require(v, "youngs_modulus", key),
        steps,
        shaft["L_l"],
        shaft["L_r"],
        _require(v, "bearing_stiffness", key),
    )


def symbol_values(params: ModelParameters, torque: float) -> dict[str, float]:
    """Values of the face-gear model files' parameter symbols (the vector p), by symbol name: the
    parameter file's keys are the paper's quantities in its units, the model files' names the symbols."""
    v = params.values
    return {
        "m_p": v["m_p"],
        "m_g": v["m_g"],
        "J_p": v["J_p"],
        "J_g": v["J_g"],
        "R_p": v["R_p"],
        "rbar_m": v["r_m"],
        "a": math.radians(v["pressure_angle_deg"]),
        "k_px": v["k_px"],
        "k_py": v["k_py"],
        "k_gz": v["k_gz"],
        "k_gy": v["k_gy"],
        "c_m": v["c_m"],
        "B": v["half_backlash"],
        "alpha": v["rayleigh_alpha"],
        "beta": v["rayleigh_beta"],
        "T_1": float(torque),
    }
