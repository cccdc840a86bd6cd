"""`modelgen reproduce --quick` runs end to end and writes every figure and the report, the same
report as before the session that moved the reproduction into the face gear's wing (issue 22); the
figures' own choices (Fig 14's title and colours)."""

import re
from pathlib import Path

from tests.conftest import quick_reproduction

# report.md of `modelgen reproduce --quick` at the session's start (commit f68375c), its time and
# load elided: the tables of every claim, the unloading ratio and the calibration, number for number
QUICK_REPORT = Path(__file__).with_name("quick_report.md")
TIMED = re.compile(r" in \d+ s \([^)]*\):")


def _untimed(report: str) -> str:
    return TIMED.sub(" in (time and load elided):", report, count=1)


# The reference was written on an x86-64 machine with AVX2 and FMA3 and without AVX-512: numpy picks
# its sin/cos kernels (which tabulate the inputs) by these, so on another CPU the inputs may differ in
# their last bits, and a chaotic run then in its printed digits; there only the verdicts are compared.
RECORDED_ON = {"AVX2": True, "FMA3": True, "AVX512F": False}


def _same_cpu_kind() -> bool:
    try:
        from numpy._core._multiarray_umath import __cpu_features__ as features
    except ImportError:  # numpy < 2
        from numpy.core._multiarray_umath import __cpu_features__ as features
    return all(bool(features.get(name)) == value for name, value in RECORDED_ON.items())


def _verdicts(report: str) -> list[str]:
    """The claims table's verdict column."""
    claims = report.split("## What unloads the mesh")[0]
    return [line.rsplit(" | ", 1)[-1] for line in claims.splitlines() if line.startswith("| ")]


def test_reproduce_quick_writes_every_figure_and_the_report():
    tmp_path = quick_reproduction()  # the CLI's `reproduce --quick`, once per test run
    report = (tmp_path / "report.md").read_text()
    if _same_cpu_kind():
        assert _untimed(report) == QUICK_REPORT.read_text(), (
            f"the quick reproduction's report moved from {QUICK_REPORT.name}: every run behind it is meant to "
            "stay bit for bit (if a change means to move it, write the new report there, its time elided)"
        )
    else:
        assert _verdicts(report) == _verdicts(QUICK_REPORT.read_text())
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


def test_the_zoom_cases_run_at_once_and_a_failure_in_one_is_raised():
    import pytest

    from modelgen.models.facegear.reproduce.runs import _at_once

    assert _at_once({2: lambda: "two", "unmodified": lambda: "one"}) == {2: "two", "unmodified": "one"}

    def broken():
        raise ValueError("case 2 failed")

    with pytest.raises(ValueError, match="case 2 failed"):
        _at_once({2: broken, "unmodified": lambda: "one"})
