"""`modelgen modes`: the natural frequencies beside the reference table, as text or JSON."""

import json
from pathlib import Path

import pytest

from modelgen.cli import main

ROOT = Path(__file__).resolve().parents[2]  # the checkout


def test_modes_prints_table_3_beside_the_model(capsys):
    assert main(["modes"]) == 0
    out = capsys.readouterr().out
    for ref in ("967", "1294", "6515", "7065", "10430"):
        assert ref in out
    assert "largest deviation from Table 3" in out


def test_modes_json(capsys):
    assert main(["modes", "--json", "--case", "unmodified"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["case"] == "unmodified"
    assert [m["reference_hz"] for m in data["modes"]] == [967.0, 1294.0, 6515.0, 7065.0, 10430.0]
    assert all(abs(m["relative_error"]) < 0.01 for m in data["modes"])


def test_modes_reports_mesh_participation_and_damping(capsys):
    assert main(["modes", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    shares = [m["mesh_participation"] for m in data["modes"]]
    assert abs(shares[1]) < 1e-9 and abs(shares[3]) < 1e-9 and sum(shares) == pytest.approx(1.0, abs=1e-9)
    assert all(0.005 < m["damping_ratio"] < 0.05 for m in data["modes"])
    assert main(["modes", "--model", "spur"]) == 0
    out = capsys.readouterr().out
    assert "Table 3" not in out and "100.00%" in out


def test_a_model_without_a_dead_zone_reports_its_mesh_strain(tmp_path, capsys):
    spur = ROOT / "modelgen" / "models" / "spur" / "model.toml"
    text = spur.read_text().replace('nonlinearity = "backlash"', 'nonlinearity = "none"', 1)
    text = text.replace('name = "spur"', 'name = "spurlinear"', 1)
    text = "\n".join(line for line in text.splitlines() if not line.startswith("half_backlash"))
    (tmp_path / "model.toml").write_text(text)
    assert main(["regenerate", "--model", str(tmp_path / "model.toml"), "--out", str(tmp_path / "gen")]) == 0
    capsys.readouterr()
    assert main(["modes", "--model", str(tmp_path / "gen" / "spurlinear")]) == 0
    out = capsys.readouterr().out
    assert "rigid" not in out and "100.00%" in out, out  # the one mode is all mesh spring
