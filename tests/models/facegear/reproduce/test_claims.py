"""The paper's claims as data, the table written from them in one place, and the report's reasoning
row by row on small made-up findings (fast)."""

import numpy as np
import pytest
import xarray as xr


def test_the_claims_are_data_and_the_table_is_written_from_them_in_one_place():
    from modelgen.models.facegear.reproduce.claims import NOT, REPRODUCED, Claim, _claims_table

    rows = [
        Claim("a | b", "case 2 (text)", "sweep", "5631", "shown", REPRODUCED),
        Claim("c", "unmodified", "t", "none", "x", NOT),
    ]
    table = _claims_table(rows)
    assert table[0].startswith("| claim of the paper |") and len(table) == 2 + len(rows)
    assert table[2] == "| a / b | case 2 (text) | sweep | 5631 | shown | **reproduced** |"
    assert table[3].endswith("| **not reproduced** |")


def _findings(unmodified, rpm, *, classes=None, windows=(), impacts=None, delta_min=None):
    from modelgen.models.facegear.reproduce.findings import ZoomFindings

    model, found, df = unmodified
    rpm = np.asarray(rpm, dtype=float)
    coords = {"direction": ["up", "down"], "speed": rpm}
    zoom = xr.Dataset(
        {"delta_min": (("direction", "speed"), np.zeros((2, len(rpm))) if delta_min is None else delta_min)},
        coords=coords,
    )
    labels = xr.DataArray(
        np.full((2, len(rpm)), "no impact") if impacts is None else np.array(impacts),
        coords=coords,
        dims=("direction", "speed"),
    )
    return ZoomFindings(
        "unmodified", model, found, zoom, df, (), list(windows), labels, classes or {}, [], [], {}, None
    )


def test_the_jump_rows_source_is_read_off_the_response_with_each_branchs_impacts(unmodified):
    """The 5290-5315 rpm window comes from 6 f_m = f5 (order 6 carries 33 um at 5300 rpm, order 4
    2.4 um); each branch's impact class is reported: the down branch impacts on both sides."""
    from modelgen.analysis.jumps import JumpWindow
    from modelgen.models.facegear.reproduce.claims import _jump_claim

    rpm = [5290.0, 5300.0, 5315.0]
    f = _findings(
        unmodified,
        rpm,
        windows=[JumpWindow(5290.0, 5315.0, 5315.0, 5290.0, 0.3)],
        impacts=[
            ["single-sided impact"] * 3,
            ["double-sided impact", "double-sided impact", "single-sided impact"],
        ],
        delta_min=np.array([[10e-6, 5e-6, 2e-6], [-125.9e-6, -80e-6, 1e-6]]),
    )
    row = _jump_claim(f)
    shown = row.shown
    assert "order 6 (33." in shown and "meets mode 5" in shown and "6 f_m = f5 at 5485.6 rpm" in shown
    harmonics = shown.split("harmonics 1-12 of δ there (µm): ")[1].split(";")[0].split(", ")
    assert float(harmonics[5]) == pytest.approx(33.0, abs=1.0) and float(harmonics[3]) == pytest.approx(
        2.4, abs=0.2
    )
    assert "nearest resonance" not in shown and "order 4 of mode 3" not in shown
    assert "up: single-sided impact (min δ 2.0 µm" in shown
    assert "down: double-sided impact, single-sided impact (min δ -125.9 µm against -B = -50 µm)" in shown
    assert row.verdict == "**reproduced in kind**"


def _motions(periods):
    from modelgen.analysis import classify_motion

    return [classify_motion(np.tile(np.arange(1.0, p + 1.0), 24)) for p in periods]


def test_the_doubling_row_grades_each_of_the_papers_events_by_speed_and_kind(unmodified):
    """A period-1 -> period-2 -> period-1 bubble at 6579-6581 rpm (seen by both sweeps) is one
    doubling: 'in kind' for one of the paper's doublings, not the paper's 6545 rpm period-1 ->
    period-3 (another kind at its speed); the row is 'in kind', never 'reproduced' by pooling."""
    from modelgen.models.facegear.reproduce.claims import _doubling_claim

    rpm = [6570.0, 6579.0, 6581.0, 6590.0]
    periods = [1, 2, 2, 1]
    f = _findings(unmodified, rpm, classes={"up": _motions(periods), "down": _motions(periods)})
    row = _doubling_claim(f)
    found = dict(part.split(": ", 1) for part in row.found.split(", "))
    assert found["6545"].startswith("other kind") and found["5762"] == "absent"
    assert sum(v.startswith("in kind") for v in found.values()) == 1 and "reproduced" not in row.found
    assert "6545 rpm (period-1 -> period-3 with decreasing speed, then chaos): not reproduced" in row.shown
    assert row.verdict == "**reproduced in kind**"
    # a period-1 -> period-3 change in the down sweep (high to low speed) at 6545 rpm is that event
    down = _motions([3, 3, 1, 1])  # ascending speeds: period 3 below 6550, period 1 above
    f = _findings(
        unmodified, [6530.0, 6540.0, 6550.0, 6560.0], classes={"up": _motions([1] * 4), "down": down}
    )
    found = dict(part.split(": ", 1) for part in _doubling_claim(f).found.split(", "))
    assert found["6545"] == "reproduced (6540)" and found["5762"] == "absent"
