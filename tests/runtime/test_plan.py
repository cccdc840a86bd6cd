"""RunPlan: a run's settings checked once, when made, each refusal naming its keyword."""

import math

import pytest

import modelgen
from modelgen.errors import ModelgenError
from modelgen.limits import DEFAULT_LIMITS, Limits
from modelgen.runtime.plan import DIVERGENCE_BOUND, RunPlan, step_rule


@pytest.fixture(scope="module")
def spur():
    return modelgen.load_model(model="spur")


def test_the_defaults_are_the_keyword_forms_defaults():
    plan = modelgen.RunPlan()
    assert (plan.transient_periods, plan.record_periods, plan.method, plan.locate_impacts) == (
        300,
        100,
        None,
        False,
    )
    assert (plan.bound, plan.steps, plan.limits) == (DIVERGENCE_BOUND, None, DEFAULT_LIMITS)


@pytest.mark.parametrize(
    "keyword, value",
    [
        ("transient_periods", -1),
        ("transient_periods", 1.5),
        ("record_periods", 0),
        ("record_periods", True),
        ("method", "euler"),
        ("locate_impacts", "yes"),
        ("bound", 0.0),
        ("bound", math.nan),
        ("steps", 1),
        ("limits", {"max_steps": 1}),
    ],
)
def test_a_bad_field_is_refused_in_one_line_naming_its_keyword(keyword, value):
    with pytest.raises(ModelgenError) as refused:
        RunPlan(**{keyword: value})
    message = str(refused.value)
    assert "\n" not in message
    assert (keyword if keyword != "method" else "method 'euler'") in message


def test_located_impacts_are_refused_with_cvodes():
    with pytest.raises(ModelgenError, match="locate_impacts applies to method 'rk4'"):
        RunPlan(method="cvodes", locate_impacts=True)


def test_a_plan_is_frozen_and_normalised():
    import numpy as np

    plan = RunPlan(transient_periods=np.int64(3), bound=5, limits=Limits(max_steps=10))
    assert type(plan.transient_periods) is int and type(plan.bound) is float
    with pytest.raises(AttributeError):
        plan.record_periods = 4  # type: ignore[misc]


def test_resolved_chooses_the_method_the_model_runs(spur):
    plan = RunPlan(locate_impacts=True)
    resolved = plan.resolved(spur)
    assert (resolved.method, resolved.locate_impacts) == ("rk4", True)
    assert resolved.resolved(spur) is resolved
    casadi = modelgen.load_model(model="spur", backend="casadi")
    assert (plan.resolved(casadi).method, plan.resolved(casadi).locate_impacts) == ("cvodes", False)


def test_steps_at_a_point_follow_the_step_rule_unless_given(spur):
    from modelgen.simulate import steps_per_period

    point = spur.at(0.3, 0.1)
    assert RunPlan().steps_at(point) == steps_per_period(spur, 0.3)
    assert RunPlan(steps=64).steps_at(point) == 64


def test_the_fingerprint_holds_what_changes_numbers_and_not_the_limits(spur):
    fields = RunPlan(record_periods=4, limits=Limits(max_steps=10)).resolved(spur).fingerprint()
    assert fields == dict(
        transient_periods=300,
        record_periods=4,
        method="rk4",
        locate_impacts=False,
        bound=1e3,
        steps=step_rule(),
    )
    assert RunPlan(steps=64).fingerprint()["steps"] == 64
