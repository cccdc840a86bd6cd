"""`modelgen chart`: the parametric-instability chart; bad variations refused; the default case."""

import pytest

from modelgen.cli import main


def test_chart_writes_the_parametric_instability_chart(tmp_path, capsys):
    assert (
        main(
            [
                "chart",
                "--case",
                "unmodified",
                "--rpm",
                "5900,6000,6100",
                "--variation",
                "0,1,2",
                "--out",
                str(tmp_path),
            ]
        )
        == 0
    )
    printed = capsys.readouterr().out
    assert "variation 2: unstable at 6000" in printed and "variation 1:" not in printed
    rows = (tmp_path / "stability-chart.csv").read_text().splitlines()
    assert rows[0] == "variation,5900,6000,6100" and len(rows) == 4
    assert (tmp_path / "stability-chart.png").read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize(
    ("variation", "message"),
    [
        ("0:2", "--variation '0:2' is refused: give start:stop:count"),
        ("-1,1", "the factors must be finite and >= 0"),
    ],
)
def test_chart_refuses_bad_variation(tmp_path, capsys, variation, message):
    assert main(["chart", "--rpm", "6000", f"--variation={variation}", "--out", str(tmp_path)]) == 2
    assert message in capsys.readouterr().err


def test_chart_without_a_case_draws_the_first_case_whose_stiffness_varies(tmp_path, capsys):
    argv = ["chart", "--rpm", "5900,6000,6100", "--variation", "0,1,2", "--out", str(tmp_path)]
    assert main(argv) == 0  # the default case 1 holds k_m constant: it used to fail always
    out = capsys.readouterr().out
    assert out.startswith("parametric chart of facegear, case 3 (its default case 1 holds k_m constant")
    assert "variation 2: unstable at" in out
    assert (tmp_path / "stability-chart.png").read_bytes()[:4] == b"\x89PNG"
    assert main(["chart", "--case", "1", *argv[1:]]) == 2  # a case given is the case drawn
    assert "input 'k_m' of model 'facegear' is constant" in capsys.readouterr().err
