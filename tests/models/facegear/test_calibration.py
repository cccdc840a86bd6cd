"""The calibration's screen and scoring: graded per phenomenon, Table 3 kept, best first."""

import pytest

from modelgen.models.facegear.calibration import (
    PHENOMENA,
    REFERENCE,
    SCREEN_SPACE,
    combinations,
    calibrate,
    score,
    screen,
)
from modelgen.errors import ParameterError


def test_reference_choice_is_scored_per_phenomenon_and_keeps_table_3():
    c = score(REFERENCE, speeds=5, transient=100, record=16, workers=1)
    assert len(c.shown) == len(PHENOMENA) and c.score == sum(c.shown)
    assert (
        set(c.shown) <= {0.0, 0.5, 1.0} or 0 < c.shown[3] <= 1
    )  # graded: 1, 0.5, 0 (doubling: matched share)
    assert c.shown[0] == 1.0  # light load is periodic below 2500 rpm
    assert c.table3_deviation < 0.002


def test_screen_sees_separation_only_where_the_stiffness_varies():
    # case 2's dynamic factor stays far below 1 in 5000-7500 rpm; the eq 40 stiffness lifts it past 1
    assert screen(REFERENCE, points=11) == 0.0
    assert screen(dict(REFERENCE, case="unmodified"), points=11) > 0.0


def test_constant_stiffness_cases_do_not_repeat_the_stiffness_levers():
    combos = combinations(SCREEN_SPACE)
    case2 = [c for c in combos if c["case"] == 2]
    assert len(case2) == 2 * 2 * 2 * 3  # alpha, beta, mesh damping, load ratio only
    assert len({tuple(sorted(c.items(), key=lambda kv: kv[0])) for c in combos}) == len(combos)


def test_search_orders_best_first_and_includes_the_reference():
    space = {
        "case": (2, "unmodified"),
        "contact_ratio": (1.506,),
        "mesh_stiffness_harmonics": (5,),
        "alpha_scale": (1.0,),
        "beta_scale": (1.0,),
        "mesh_damping_ratio": (0.02,),
        "load_ratio": (0.2,),
    }
    found = calibrate(
        space,
        (50e-6,),
        top=1,
        confirm=1,
        confirm_speeds=4,
        confirm_transient=60,
        speeds=3,
        transient=50,
        record=8,
        workers=1,
    )
    assert [c.score for c in found] == sorted((c.score for c in found), reverse=True)
    assert any(c.values == REFERENCE for c in found)
    if found[0].score == found[-1].score:  # ties go to the smallest change from the reference
        assert found[0].values == REFERENCE
    # the top screened combination (unmodified) and the reference values on each case of the space
    assert sorted(str(c.values["case"]) for c in found) == ["2", "unmodified"]
    # the best and the baselines scored again on the finer grid come first
    assert [c.speeds for c in found] == [4, 4] and [c.transient for c in found] == [60, 60]
    with pytest.raises(ParameterError):
        calibrate(space, top=0)


def test_candidates_that_share_inputs_are_scored_as_lanes_with_the_numbers_of_their_own_sweeps():
    from modelgen import load_model
    from modelgen.models.facegear import calibration

    choices = [
        dict(REFERENCE, case="unmodified", half_backlash=b, mesh_damping_ratio=z)
        for b, z in ((20e-6, 0.02), (50e-6, 0.01), (100e-6, 0.02))
    ] + [dict(REFERENCE, case="unmodified", load_ratio=0.3)]  # other inputs: a group of its own
    reference = load_model().params
    models = [load_model(case=c["case"], overrides=calibration._overrides(reference, c)) for c in choices]
    assert calibration._lane_groups(models) == [[0, 1, 2], [3]]
    options = dict(speeds=5, transient=60, record=12, workers=1)
    together = calibration.score_many(choices, **options)
    alone = calibration.score_many(choices, lanes=False, **options)
    assert together == alone
