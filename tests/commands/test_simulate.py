"""`modelgen simulate`: the panels and the time series of one speed."""

from modelgen.cli import main


def test_simulate_command_writes_panels_and_series(tmp_path, capsys):
    assert (
        main(
            [
                "simulate",
                "--rpm",
                "5651",
                "--torque",
                "600",
                "--case",
                "2",
                "--transient",
                "30",
                "--record",
                "10",
                "--csv",
                "--out",
                str(tmp_path),
            ]
        )
        == 0
    )
    png = tmp_path / "simulate-5651rpm-600Nm-case2.png"
    csv = tmp_path / "simulate-5651rpm-600Nm-case2.csv"
    assert png.read_bytes()[:4] == b"\x89PNG"
    header = csv.read_text().splitlines()[0].split(",")
    assert header[:2] == ["time_s", "x_p"] and header[-2:] == ["mesh_deflection", "mesh_force"]
    assert "delta rms" in capsys.readouterr().out
