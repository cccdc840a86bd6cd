"""`modelgen reproduce --quick` runs end to end and writes every figure and the report."""

from modelgen.cli import main


def test_reproduce_quick_writes_every_figure_and_the_report(tmp_path, capsys):
    assert main(["reproduce", "--quick", "--out", str(tmp_path)]) == 0
    report = (tmp_path / "report.md").read_text()
    figures = sorted(p.name for p in tmp_path.glob("fig*.png"))
    assert [name[:5] for name in figures] == [f"fig{k:02d}" for k in range(6, 16)]
    for name in figures:
        assert (tmp_path / name).read_bytes()[:4] == b"\x89PNG"
        assert name in report
    claims = report.split("## Calibration")[0]
    rows = [line for line in claims.splitlines() if line.startswith("| ") and "verdict" not in line]
    assert len(rows) == 9  # one row per claim of Sect. 3
    assert all("reproduced**" in row for row in rows)  # each with a verdict
    assert "## Calibration" in report and "combinations" in report  # the search and its outcome
    # the jump and period-doubling claims carry the continuation's verdict beside the sweeps'
    assert "continuation: " in report and "continuation of the period-1 branch: " in report
