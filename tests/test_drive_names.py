"""speed and load are the API's names for what drives a run; rpm and torque are the face gear's
aliases; a sweep's Dataset says each model's own units."""

import numpy as np
import pytest

import modelgen


@pytest.fixture(scope="module")
def spur():
    return modelgen.load_model(model="spur")


def test_speed_and_load_or_their_aliases_give_the_same_run(spur):
    by_name = modelgen.run(spur, speed=1.1, load=0.1, transient_periods=20, record_periods=4)
    by_alias = modelgen.run(spur, rpm=1.1, torque=0.1, transient_periods=20, record_periods=4)
    np.testing.assert_array_equal(by_name.poincare, by_alias.poincare)
    assert (by_name.speed, by_name.load) == (1.1, 0.1) == (by_name.rpm, by_name.torque)  # fields and aliases
    with pytest.raises(TypeError, match="got speed and its alias rpm"):
        modelgen.run(spur, speed=1.1, rpm=1.1, load=0.1)
    swept = modelgen.sweep(
        spur, speed=[0.9, 1.1], load=0.1, transient_periods=20, record_periods=4, workers=1
    )
    np.testing.assert_array_equal(swept["poincare"].values[1], by_name.poincare)


def test_a_nondimensional_sweep_says_its_own_units(spur):
    ds = modelgen.sweep(spur, [0.9, 1.1], 0.1, transient_periods=20, record_periods=4, workers=1)
    assert ds["poincare"].dims == ("speed", "period", "state")
    assert list(ds["state_unit"].values) == ["1", "1"]
    assert ds["delta_rms"].attrs["units"] == "1" and ds["force_rms"].attrs["units"] == "1"
    assert ds["speed"].attrs["units"] == "1" and "Omega" in ds["speed"].attrs["long_name"]
    assert (
        ds.attrs["speed_parameter"] == "Omega"
        and ds.attrs["load_parameter"] == "F_m"
        and ds.attrs["load"] == 0.1
    )
    text = " ".join(str(v) for var in ds.variables.values() for v in var.attrs.values()) + str(ds.attrs)
    assert "SI" not in text and "pinion" not in text and "N m" not in text


def test_the_face_gears_sweep_says_its_units():
    model = modelgen.load_model()
    ds = modelgen.sweep(model, [3000.0], 600.0, transient_periods=10, record_periods=2, workers=1)
    units = dict(zip(ds["state"].values, ds["state_unit"].values))
    assert units["delta"] == "m" and units["delta_dot"] == "m/s"
    assert (
        ds["force_max"].attrs["units"] == "N"
        and ds.attrs["load_unit"] == "N m"
        and ds.attrs["parameter_set"] == "facegear"
    )
