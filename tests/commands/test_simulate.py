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


def test_simulate_of_several_meshes_reports_and_writes_every_mesh(tmp_path, capsys):
    assert (
        main(
            [
                "simulate",
                "--model",
                "idler",
                "--speed",
                "7300",
                "--transient",
                "30",
                "--record",
                "5",
                "--csv",
                "--out",
                str(tmp_path),
            ]
        )
        == 0
    )
    out = capsys.readouterr().out
    assert "7300 rpm, T_1 = 20 N m, 2 meshes:" in out
    lines = [line.strip() for line in out.splitlines() if line.startswith("  mesh_")]
    assert [line.split()[0] for line in lines] == ["mesh_12", "mesh_23"]
    rows = (tmp_path / "simulate-7300rpm-20Nm.csv").read_text().splitlines()
    header = rows[0].split(",")
    assert header[-4:] == ["deflection_mesh_12", "deflection_mesh_23", "force_mesh_12", "force_mesh_23"]
    assert all(len(r.split(",")) == len(header) for r in rows[1:50])  # a name for every column
