"""OperatingPoint: a model at one speed and one load, checked once by Model.at."""

import math

import numpy as np
import pytest

import modelgen
from modelgen.errors import ParameterError
from modelgen.simulate import stage_table


@pytest.fixture(scope="module")
def spur():
    return modelgen.load_model(model="spur")


def test_a_point_holds_what_the_model_computes_at_its_speed_and_load(spur):
    point = spur.at(1.3, 0.1)
    assert isinstance(point, modelgen.OperatingPoint)
    assert point.mesh_frequency == spur.mesh_frequency(1.3)
    np.testing.assert_array_equal(point.parameters, spur.parameter_vector(0.1))
    assert point.inputs == spur.input_series()
    assert point.input_table(64) is stage_table(spur, 64)  # one table per model and step count
    assert point.input_table(64) is spur.at(0.7, 0.2).input_table(64)


def test_a_point_is_frozen_and_its_parameters_read_only(spur):
    point = spur.at(1.3, 0.1)
    with pytest.raises(AttributeError):
        point.speed = 2.0  # type: ignore[misc]
    with pytest.raises(ValueError):
        point.parameters[0] = 1.0


def test_points_compare_by_model_speed_and_load(spur):
    assert spur.at(1.3, 0.1) == spur.at(1.3, 0.1) and hash(spur.at(1.3, 0.1)) == hash(spur.at(1.3, 0.1))
    assert spur.at(1.3, 0.1) != spur.at(1.3, 0.2)


@pytest.mark.parametrize("speed", [0.0, -1.0, math.nan, math.inf, "1", True, None])
def test_a_bad_speed_is_refused_as_mesh_frequency_refuses_it(spur, speed):
    with pytest.raises(ParameterError, match="speed Omega") as refused:
        spur.at(speed, 0.1)
    with pytest.raises(ParameterError) as before:
        spur.mesh_frequency(speed)
    assert str(refused.value) == str(before.value)


@pytest.mark.parametrize("load", [math.nan, math.inf, "0.1", None])
def test_a_bad_load_is_refused_as_parameter_vector_refuses_it(spur, load):
    with pytest.raises(ParameterError, match="load F_m") as refused:
        spur.at(1.0, load)
    with pytest.raises(ParameterError) as before:
        spur.parameter_vector(load)
    assert str(refused.value) == str(before.value)
