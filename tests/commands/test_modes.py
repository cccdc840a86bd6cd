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


def test_modes_prints_lin_and_parkers_frequencies_beside_a_planetary_set(tmp_path, capsys):
    """The model file's [reference]: while only the load differs from Table 1's set it applies."""
    assert main(["modes", "--model", "planetary4", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["reference"] == "Lin & Parker 1999"
    errors = [abs(m["relative_error"]) for m in data["modes"] if m["relative_error"] is not None]
    assert len(errors) == 20 and max(errors) < 1e-3  # every mode but the rigid one, within 0.1 %
    assert data["modes"][0]["reference_hz"] == 0.0 and data["modes"][0]["relative_error"] is None
    load_only = tmp_path / "load.toml"
    load_only.write_text("T_s = 80.0\n")
    assert main(["modes", "--model", "planetary4", "--params", str(load_only)]) == 0
    out = capsys.readouterr().out
    assert "Lin & Parker 1999 (Hz)" in out and "largest deviation from Lin & Parker 1999: 0.037 %" in out
    stiffer = tmp_path / "stiffer.toml"
    stiffer.write_text("k_sp = 6.0e8\n")
    assert main(["modes", "--model", "planetary4", "--params", str(stiffer)]) == 0
    assert "Lin & Parker" not in capsys.readouterr().out  # another drive: the table does not hold


def test_a_closed_pipe_ends_a_command_without_a_traceback():
    """`modelgen modes | head -0`: the reader is gone before the command prints; it exits 1, silently."""
    import subprocess
    import sys

    child = subprocess.Popen(
        [
            sys.executable,
            "-c",
            "import sys; from modelgen.cli import main; sys.exit(main(['modes', '--model', 'spur']))",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    child.stdout.close()  # long before the model is loaded and its table printed
    err = child.stderr.read().decode()
    assert child.wait(timeout=120) == 1 and "Traceback" not in err, err
