"""`modelgen reproduce --quick` runs end to end and writes every figure and the report."""

from modelgen.cli import main


def test_reproduce_quick_writes_every_figure_and_the_report(tmp_path, capsys):
    assert main(["reproduce", "--quick", "--out", str(tmp_path)]) == 0
    report = (tmp_path / "report.md").read_text()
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
    # a claim not reproduced names its mechanism; the dynamic factor, contradictions and README corrections are there
    assert all(
        "dynamic factor" in row or "no positive exponent" in row
        for row in rows
        if row.endswith("**not reproduced** |") and ("case 2" in row or "unmodified (Fig 15" in row)
    )
    for section in (
        "## What unloads the mesh",
        "## Where the paper contradicts itself",
        "## Statements of the README this report overturns",
        "## Calibration",
    ):
        assert section in report
    assert "continuation: " in report and "continuation of the period-1 branch: " in report


def test_the_claims_are_data_and_the_table_is_written_from_them_in_one_place():
    from modelgen.reproduce import NOT, REPRODUCED, Claim, _claims_table

    rows = [
        Claim("a | b", "case 2 (text)", "sweep", "5631", "shown", REPRODUCED),
        Claim("c", "unmodified", "t", "none", "x", NOT),
    ]
    table = _claims_table(rows)
    assert table[0].startswith("| claim of the paper |") and len(table) == 2 + len(rows)
    assert table[2] == "| a / b | case 2 (text) | sweep | 5631 | shown | **reproduced** |"
    assert table[3].endswith("| **not reproduced** |")
