"""`modelgen continue`: branches, bifurcations and the map; a bad range refused."""

from modelgen.cli import main


def test_continue_writes_branches_bifurcations_and_the_map(tmp_path, capsys):
    assert (
        main(
            [
                "continue",
                "--model",
                "spur",
                "--torque",
                "0.1",
                "--rpm",
                "0.7:1.0",
                "--points",
                "7",
                "--transient",
                "100",
                "--record",
                "8",
                "--workers",
                "1",
                "--out",
                str(tmp_path),
            ]
        )
        == 0
    )
    printed = capsys.readouterr().out
    assert printed.count("fold") == 2 and "branch 0: period-1" in printed
    rows = (tmp_path / "bifurcations.csv").read_text().splitlines()
    assert rows[0].startswith("kind,period,speed") and [r.split(",")[0] for r in rows[1:]] == ["fold", "fold"]
    branches = (tmp_path / "branches.csv").read_text().splitlines()
    assert branches[0].split(",")[:6] == [
        "branch",
        "period",
        "point",
        "speed",
        "stable",
        "max_abs_multiplier",
    ]
    assert len(branches) > 50
    assert (tmp_path / "continuation.png").read_bytes()[:4] == b"\x89PNG"
    assert (tmp_path / "sweep.nc").exists()


def test_continue_refuses_a_bad_range(tmp_path, capsys):
    assert main(["continue", "--torque", "600", "--rpm", "5500", "--out", str(tmp_path)]) == 2
    assert "--rpm '5500' is refused: give low:high" in capsys.readouterr().err
    assert not any(tmp_path.iterdir())  # refused before any work
