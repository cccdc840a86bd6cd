"""`modelgen reproduce --quick` runs end to end and writes every figure and the report, the same
report as before the session that moved the reproduction into the face gear's wing (issue 22)."""

import re
from pathlib import Path

from modelgen.cli import main

# report.md of `modelgen reproduce --quick` at the session's start (commit f68375c), its time and
# load elided: the tables of every claim, the unloading ratio and the calibration, number for number
QUICK_REPORT = Path(__file__).with_name("quick_report.md")
TIMED = re.compile(r" in \d+ s \([^)]*\):")


def _untimed(report: str) -> str:
    return TIMED.sub(" in (time and load elided):", report, count=1)


def test_reproduce_quick_writes_every_figure_and_the_report(tmp_path, capsys):
    assert main(["reproduce", "--quick", "--out", str(tmp_path)]) == 0
    report = (tmp_path / "report.md").read_text()
    assert _untimed(report) == QUICK_REPORT.read_text(), (
        f"the quick reproduction's report moved from {QUICK_REPORT.name}: every run behind it is meant to stay "
        "bit for bit (if a change means to move it, write the new report there, its time elided)"
    )
    figures = sorted(p.name for p in tmp_path.glob("*.png"))
    assert sorted({name[:5] for name in figures if name.startswith("fig")}) == [
        f"fig{k:02d}" for k in range(6, 16)
    ]
    # Figs 13-15 and the Campbell diagram for both cases the paper's Sect. 3.3 names
    for stem in ("fig13-rms-mean-up-down", "fig14-coexisting", "fig15-bifurcation-zoom", "campbell"):
        assert {f"{stem}-case2.png", f"{stem}-unmodified.png"} <= set(figures)
    for name in figures:
        assert (tmp_path / name).read_bytes()[:4] == b"\x89PNG"
        assert name in report
    claims = report.split("## What unloads the mesh")[0]
    rows = [line for line in claims.splitlines() if line.startswith("| ") and "verdict" not in line]
    assert (
        len(rows) == 4 + 2 * 4 + 1
    )  # four Sect. 3.1 claims, four Sect. 3.3 claims on two cases, the modification
    assert all(
        len(row.split(" | ")) == 6 for row in rows
    )  # claim, case, tool, speed found, what is shown, verdict
    assert all(row.rstrip(" |").endswith(("reproduced**", "reproduced in kind**")) for row in rows)
    assert (
        sum("| case 2 (" in row for row in rows) == 4
        and sum("| unmodified (Fig 15" in row for row in rows) == 4
    )
    # a claim not reproduced names its mechanism; the unloading ratio, contradictions and calibration are there
    assert all(
        "unloading ratio" in row or "no positive exponent" in row
        for row in rows
        if row.endswith("**not reproduced** |") and ("case 2" in row or "unmodified (Fig 15" in row)
    )
    for section in (
        "## What unloads the mesh",
        "## Where the paper contradicts itself",
        "## Calibration",
    ):
        assert section in report
    assert "continuation: " in report and "changes of period in the sweeps and the continuation: " in report
    # a generated report has no history: no README quotes; shares of starts are not basin shares
    assert "README" not in report and " starts)" in report
    assert not re.search(r"\(\d+ %\)", report.split("## What unloads")[0])  # no "(83 %)" shares
    # the rating dynamic factor beside the unloading ratio; the paper's words and this project's inference apart
    assert "rating dynamic factor" in report and "F_max / F_static" in report
    assert "this project's inference" in report and "period-1 → period-3" in report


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


# ---- the report's reasoning, row by row, on small made-up findings (fast) ------------------------

import numpy as np  # noqa: E402
import pytest  # noqa: E402
import xarray as xr  # noqa: E402

import modelgen  # noqa: E402


@pytest.fixture(scope="module")
def unmodified():
    from modelgen.analysis.dynamic_factor import dynamic_factor_map
    from modelgen.analysis.resonance import modes

    model = modelgen.load_model(case="unmodified", backend="c")
    return model, modes(model), dynamic_factor_map(model, [5200.0, 5300.0, 6600.0], 600.0)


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


def test_fig14_titles_the_case_and_gives_each_attractor_one_colour(unmodified, monkeypatch, tmp_path):
    from modelgen.models.facegear.reproduce import runs as reproduce
    from modelgen.analysis import classify_motion
    from modelgen.analysis.attractors import Attractor
    from modelgen.simulate import run

    model = unmodified[0]
    r = run(model, 5651.0, 600.0, transient_periods=50, record_periods=4)
    motion = classify_motion(r.poincare)
    found = [
        Attractor(motion, r.poincare, 0.0, 5 / 6, tuple(range(5))),
        Attractor(motion, r.poincare, 0.0, 1 / 6, (5,)),
    ]
    kept = {}
    monkeypatch.setattr(reproduce, "save_figure", lambda fig, path: kept.setdefault("fig", fig))
    fig = reproduce._coexisting(
        model, {5651.0: found}, model.frequency_per_speed, "unmodified", tmp_path / "f.png"
    )
    assert fig._suptitle.get_text() == "Coexisting solutions, unmodified, 600 N m (Fig 14)"
    portrait, spectrum = fig.axes[:2]
    colours = [line.get_color() for line in portrait.get_lines()]
    assert (
        colours[0] == colours[1] != colours[2] == colours[3]
    )  # each attractor's orbit and its Poincaré points
    assert [line.get_color() for line in spectrum.get_lines()] == [colours[0], colours[2]]
    assert [t.get_text() for t in portrait.get_legend().get_texts()] == [
        f"{reproduce.motion_name(motion)} (5 of 6 starts)",
        f"{reproduce.motion_name(motion)} (1 of 6 starts)",
    ]
