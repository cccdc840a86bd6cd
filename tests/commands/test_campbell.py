"""`modelgen campbell`: the diagram, its crossings and the dynamic factor; a crawling range refused."""

from modelgen.cli import main


def test_campbell_writes_the_diagram_crossings_and_dynamic_factor(tmp_path, capsys):
    assert (
        main(
            [
                "campbell",
                "--case",
                "unmodified",
                "--rpm",
                "2000:7000",
                "--points",
                "12",
                "--out",
                str(tmp_path),
            ]
        )
        == 0
    )
    out = capsys.readouterr().out
    assert (tmp_path / "campbell.png").stat().st_size > 10_000
    rows = (tmp_path / "crossings.csv").read_text().splitlines()
    assert rows[0] == "speed_rpm,order,kind,modes,frequency,weight"
    speeds = [float(r.split(",")[0]) for r in rows[1:]]
    assert speeds == sorted(speeds) and 2000 <= speeds[0] and speeds[-1] <= 7000
    assert "3053.2      1  direct       1" in out  # the first mode's primary resonance, 60 f_1 / N_p
    assert "6585 rpm Fig 14(3)" in out and "DF of all inputs reaches 1" in out
    assert len((tmp_path / "dynamic-factor.csv").read_text().splitlines()) == 13
    assert main(["campbell", "--model", "spur", "--points", "8", "--out", str(tmp_path / "spur")]) == 0
    assert "Fig" not in capsys.readouterr().out
    assert main(["campbell", "--rpm", "7000:2000", "--out", str(tmp_path)]) == 2
    assert "--rpm '7000:2000' is refused" in capsys.readouterr().err


def test_a_crawling_speed_range_of_the_campbell_diagram_is_refused_by_its_steps(capsys, tmp_path):
    assert main(["campbell", "--rpm", "1e-300:1e-299", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert "RK4 steps" in err and "\n" not in err and "Traceback" not in err
    assert len(err) < 400  # counts are printed in short form, not with hundreds of digits


def test_campbell_of_several_meshes_reports_the_dynamic_factor_of_each(tmp_path, capsys):
    """The idler train: a DF and a rating column per mesh in the table, a line per mesh in the text."""
    assert main(["campbell", "--model", "idler", "--points", "6", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    rows = (tmp_path / "dynamic-factor.csv").read_text().splitlines()
    assert rows[0] == "speed_rpm,source,radius,DF_mesh_12,DF_mesh_23,rating_mesh_12,rating_mesh_23"
    assert len(rows) == 1 + 6 * 3  # a row per speed and source: all inputs, k_12 alone, k_23 alone
    assert [r.split(",")[1] for r in rows[1:4]] == ["all", "k_12", "k_23"]
    for mesh in ("mesh_12", "mesh_23"):
        assert f"DF of all inputs on {mesh} reaches 1 (teeth separate)" in out
    assert "DF of k_23 alone on any mesh reaches 1" in out
    assert (tmp_path / "campbell.png").stat().st_size > 10_000
