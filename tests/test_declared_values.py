"""Declared parameters (model-file defaults and ranges): defaults, then a file, then overrides;
unknown names, missing values and values outside their sign or range are refused by name."""

import pytest
from hypothesis import given
from hypothesis import strategies as st

from modelgen.errors import ParameterError, PathError
from modelgen.declared_values import DeclaredParameter, evaluate_series, resolve

DECLARED = (
    DeclaredParameter("zeta", "damping ratio", "1", "nonnegative", 0.05, (0.0, 1.0)),
    DeclaredParameter("k", "stiffness", "N/m", "positive", None, None),
    DeclaredParameter("F", "force", "N", "real", 2.0, (-10.0, 10.0)),
)


def test_defaults_then_file_then_overrides(tmp_path):
    path = tmp_path / "values.toml"
    path.write_text("k = 3.0\nF = 4.0\n")
    p = resolve(DECLARED, path, {"F": -1.0}, model="m")
    assert dict(p.values) == {"zeta": 0.05, "k": 3.0, "F": -1.0}
    assert dict(p.sources) == {"zeta": "default", "k": "file", "F": "override"}


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        (
            {"k": 1.0, "zeta": 1.5},
            r"parameter 'zeta' = 1.5 is refused: it must be a finite number >= 0 and in \[0, 1\]",
        ),
        ({"k": -1.0}, r"parameter 'k' = -1.0 is refused: it must be a finite number > 0 \(stiffness, N/m\)"),
        ({"k": 1.0, "F": float("nan")}, "parameter 'F' = nan is refused"),
        ({"k": 1.0, "F": "2"}, "parameter 'F' = '2' is refused"),
        ({"k": 1.0, "G": 1.0}, "parameter 'G' .override. is unknown to model 'm': known are zeta, k, F"),
        ({}, "model 'm' has no default for k: give it"),
    ],
)
def test_bad_values_are_refused_by_name(overrides, message):
    with pytest.raises(ParameterError, match=message):
        resolve(DECLARED, None, overrides, model="m")


def test_a_missing_or_malformed_file_is_refused(tmp_path):
    with pytest.raises(PathError, match="does not exist"):
        resolve(DECLARED, tmp_path / "none.toml", model="m")
    bad = tmp_path / "bad.toml"
    bad.write_text("k = = 1")
    with pytest.raises(ParameterError, match="is not valid TOML"):
        resolve(DECLARED, bad, model="m")


def test_series_coefficients_name_parameters():
    s = evaluate_series({"mean": "k", "cos": [0.5, "F"], "sin": []}, {"k": 3.0, "F": 2.0})
    assert (s.mean, s.cos, s.sin) == (3.0, (0.5, 2.0), ())
    assert s(0.0) == pytest.approx(5.5)


@given(st.floats(allow_nan=True, allow_infinity=True))
def test_a_value_is_taken_exactly_when_its_sign_and_range_allow_it(value):
    ok = value == value and 0.0 <= value <= 1.0  # nonnegative and in [0, 1]
    try:
        p = resolve(DECLARED, None, {"k": 1.0, "zeta": value}, model="m")
    except ParameterError as exc:
        assert not ok and "parameter 'zeta'" in str(exc)
    else:
        assert ok and p.values["zeta"] == value
