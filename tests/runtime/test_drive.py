"""Drive: a model's speed and load, typed, and how the CLI, a Dataset and a figure write them."""

import pytest

import modelgen
from modelgen.runtime import Drive


@pytest.fixture(scope="module")
def face():
    return modelgen.load_model(case="unmodified").drive


@pytest.fixture(scope="module")
def spur():
    return modelgen.load_model(model="spur").drive


def test_a_models_drive_is_typed_from_its_manifest(face, spur):
    assert isinstance(face, Drive) and isinstance(spur, Drive)
    assert (face.speed, face.speed_unit, face.load, face.load_unit) == ("rpm", "rpm", "T_1", "N m")
    assert (face.parameter_set, face.frequency_per_speed) == ("facegear", None)
    assert (spur.speed, spur.speed_unit, spur.load, spur.parameter_set) == ("Omega", "1", "F_m", None)
    assert spur.frequency_per_speed == pytest.approx(0.15915494309189535)
    with pytest.raises(AttributeError):
        face.speed = "Omega"  # type: ignore[misc]


def test_the_drive_writes_speeds_and_loads_as_the_cli_and_figures_did(face, spur):
    assert face.speed_axis_label() == "pinion speed (rpm)"
    assert spur.speed_axis_label() == "excitation frequency by the natural frequency"
    assert face.speed_long_name() == "pinion speed"
    assert spur.speed_long_name() == "excitation frequency by the natural frequency (Omega)"
    assert face.speed_note() == "rpm: pinion speed, rpm"
    assert (face.speed_setting(3000), spur.speed_setting(0.9)) == ("3000 rpm", "Omega = 0.9")
    assert (face.load_setting(600), spur.load_setting(0.1)) == ("T_1 = 600 N m", "F_m = 0.1")
    assert (face.speed_span(100, 10000), spur.speed_span(0.1, 2)) == ("100..10000 rpm", "Omega 0.1..2")
    assert (face.speed_quantity(3000), spur.speed_quantity(0.9)) == ("3000 rpm", "0.9")
    assert (face.speed_tag(), face.load_tag(), spur.speed_tag(), spur.load_tag()) == (
        "rpm",
        "Nm",
        "Omega",
        "F_m",
    )
    assert face.load_long_name() == "load T_1" and spur.speed_unit_text() == ""
    assert face.attributes() == dict(
        speed_parameter="rpm", speed_unit="rpm", load_parameter="T_1", load_unit="N m"
    )
