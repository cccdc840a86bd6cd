"""The face-gear parameter file: derived quantities, direct values, and every refusal's message."""

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from modelgen.errors import ParameterError, PathError
from modelgen.models.facegear.parameter_file import REFERENCE_FILE, effective_mass, load_parameters


@pytest.fixture(scope="module")
def reference():
    return load_parameters()


def test_reference_derives_what_the_reconstruction_notes_say(reference):
    assert reference["k_px"] == pytest.approx(1.257e7, rel=1e-3) and reference.sources["k_px"].startswith(
        "derived"
    )
    assert reference["k_gz"] == pytest.approx(1.668e9, rel=1e-3)
    assert reference["contact_ratio"] == pytest.approx(reference.expected["tregold_contact_ratio"], abs=0.01)
    assert reference["k_tp"] * reference["contact_ratio"] == pytest.approx(reference["k_0"])
    m_e = effective_mass(reference.values)
    assert reference["c_m"] == pytest.approx(2 * 0.02 * math.sqrt(reference["k_0"] * m_e))
    assert reference["R_p"] == pytest.approx(2.5e-3 * 19 / 2)


def test_derived_quantities_can_be_given_directly():
    p = load_parameters(overrides={"k_px": 2.5e7, "c_m": 123.0, "contact_ratio": 1.4})
    assert p["k_px"] == 2.5e7 and p.sources["k_px"] == "override"
    assert p["k_py"] == pytest.approx(1.257e7, rel=1e-3)  # still derived
    assert p["c_m"] == 123.0
    assert p["k_tp"] == pytest.approx(p["k_0"] / 1.4)


def test_k_tp_alone_sets_k_0(tmp_path):
    text = REFERENCE_FILE.read_text().replace("k_0 = 3.0e8", "k_tp = 2.0e8")
    path = tmp_path / "p.toml"
    path.write_text(text)
    p = load_parameters(path)
    assert p["k_0"] == pytest.approx(2.0e8 * p["contact_ratio"])


def test_mesh_damping_follows_changed_masses():
    heavier = load_parameters(overrides={"m_p": 0.38})
    assert heavier["c_m"] > load_parameters()["c_m"]


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        ({"m_p": -0.19}, r"'m_p' = -0\.19 is refused: it must be a finite number > 0"),
        ({"m_g": 0.0}, r"'m_g' = 0\.0 is refused: it must be a finite number > 0"),
        ({"J_p": float("nan")}, r"'J_p' = nan is refused: it must be a finite number > 0"),
        ({"k_0": float("inf")}, r"'k_0' = inf is refused"),
        ({"half_backlash": -1e-6}, r"'half_backlash' = -1e-06 is refused: it must be a finite number >= 0"),
        (
            {"load_ratio": 1.5},
            r"'load_ratio' = 1\.5 is refused: it must be a finite number in \[0\.0, 1\.0\)",
        ),
        ({"teeth_pinion": 19.5}, r"'teeth_pinion' = 19\.5 is refused: it must be an integer >= 1"),
        ({"m_p": True}, r"'m_p' = True is refused"),
        ({"m_p": "0.19"}, r"'m_p' = '0\.19' is refused"),
        (
            {"pressure_angle_deg": 60.0},
            r"'pressure_angle_deg' = 60\.0 is refused: it must be a finite number in \(0\.0, 45\.0\)",
        ),
        (
            {"contact_ratio": 2.0},
            r"'contact_ratio' = 2 is refused: eq 40's rectangular mesh stiffness holds only for 1 <= contact ratio < 2",
        ),
        ({"contact_ratio": 0.9}, r"'contact_ratio' = 0\.9 is refused"),
        ({"addendum_coefficient": 2.5}, r"'contact_ratio' = .* is refused: eq 40"),
        ({"mass_pinion": 0.2}, r"override 'mass_pinion' is not a parameter; known keys: teeth_pinion"),
        (
            {"arm_harmonic_amplitudes": [0.001]},
            r"'arm_harmonic_amplitudes' has 1 entries: it must have arm_harmonics = 5",
        ),
        (
            {"arm_harmonic_amplitudes": [0.03, 0.03, 0, 0, 0]},
            r"'arm_harmonic_amplitudes' is refused: the sum of the arm harmonics' magnitudes",
        ),
        (
            {"k_0": 3e8, "k_tp": 1e8},
            r"'k_0' = .* and 'k_tp' = .* are refused together: eq 40 needs k_0 = ICR \* k_tp",
        ),
        ({"face_gear_inner_radius_mm": 60.0}, r"the inner radius must be below the outer radius"),
        (
            {"pinion_shaft": {"steps": [{"length": 0.1, "diameter": -1}], "L_l": 0.05, "L_r": 0.05}},
            r"'pinion_shaft' = .* is refused: it must be a table with steps",
        ),
    ],
)
def test_bad_parameters_are_refused_with_the_key_and_the_rule(overrides, message):
    with pytest.raises(ParameterError, match=message):
        load_parameters(overrides=overrides)


def _edited(tmp_path, old, new):
    text = REFERENCE_FILE.read_text()
    assert old in text
    path = tmp_path / "edited.toml"
    path.write_text(text.replace(old, new))
    return path


def test_unknown_key_in_file_is_refused_with_its_section(tmp_path):
    path = _edited(tmp_path, "m_p = 0.190", "m_p = 0.190\nm_pinion = 0.2")
    with pytest.raises(ParameterError, match=r"parameter 'm_pinion' in \[system\] of .* is unknown"):
        load_parameters(path)


def test_unknown_section_is_refused(tmp_path):
    path = _edited(tmp_path, "[operation]", "[extras]\nx = 1\n\n[operation]")
    with pytest.raises(ParameterError, match=r"section \[extras\] .* is unknown"):
        load_parameters(path)


def test_negative_mass_in_file_is_refused(tmp_path):
    path = _edited(tmp_path, "m_g = 0.850", "m_g = -0.850")
    with pytest.raises(ParameterError, match=r"'m_g' = -0\.85 is refused"):
        load_parameters(path)


def test_missing_required_key_is_named(tmp_path):
    path = _edited(tmp_path, "J_g = 1.55e-3", "")
    with pytest.raises(ParameterError, match=r"parameter 'J_g' is missing"):
        load_parameters(path)


def test_missing_and_malformed_files(tmp_path):
    with pytest.raises(PathError, match="does not exist"):
        load_parameters(tmp_path / "nope.toml")
    with pytest.raises(PathError, match="is a folder"):
        load_parameters(tmp_path)
    bad = tmp_path / "bad.toml"
    bad.write_text("[system\nm_p = 1")
    with pytest.raises(ParameterError, match="is not valid TOML"):
        load_parameters(bad)


@settings(max_examples=40, deadline=None)
@given(
    name=st.sampled_from(["m_p", "m_g", "J_p", "J_g", "k_0", "r_m", "youngs_modulus", "bearing_stiffness"]),
    value=st.one_of(st.floats(max_value=0.0), st.just(float("nan")), st.just(float("-inf"))),
)
def test_any_nonpositive_or_nonfinite_physical_quantity_is_refused(name, value):
    with pytest.raises(ParameterError, match=f"'{name}'"):
        load_parameters(overrides={name: value})


@settings(max_examples=30, deadline=None)
@given(
    m_p=st.floats(0.01, 10.0),
    J_g=st.floats(1e-5, 1e-1),
    zeta=st.floats(0.0, 0.2),
)
def test_any_positive_set_resolves_to_finite_values(m_p, J_g, zeta):
    p = load_parameters(overrides={"m_p": m_p, "J_g": J_g, "mesh_damping_ratio": zeta})
    assert all(math.isfinite(p[k]) for k in ("c_m", "k_px", "k_gz", "contact_ratio"))
