"""One formatter for a value with its unit (modelgen.units), used by the command's printouts: no
doubled units ("rpm 3000 rpm"), µm not um, a dimensionless unit not printed."""

import pytest

from modelgen.cli import main
from modelgen.units import length_scale, quantities, quantity, setting, span, unit_text


def test_a_setting_named_as_its_unit_prints_the_unit_once():
    assert setting("rpm", 3000, "rpm") == "3000 rpm"
    assert setting("T_1", 600, "N m") == "T_1 = 600 N m"
    assert setting("Omega", 0.9, "1") == "Omega = 0.9"
    assert span("rpm", 100, 10000, "rpm") == "100..10000 rpm"
    assert span("Omega", 0.1, 2, "1") == "Omega 0.1..2"


def test_metres_are_scaled_and_micrometres_spelled_with_mu():
    assert quantity(2.0461e-4, "m", ".5g") == "204.61 µm"
    assert quantity(0.0123, "m", ".3g") == "12.3 mm"
    assert quantity(2.5, "m") == "2.5 m"
    assert quantity(0.5, "m/s") == "0.5 m/s"
    assert quantities([2.0461e-4, -1.259e-4], "m", ".4g") == "204.6, -125.9 µm"  # one scale, unit once
    assert length_scale("m", [1e-5, 2e-3]) == (1e3, "mm")
    assert unit_text("um") == "µm" and unit_text("urad") == "µrad" and unit_text("1") == ""
    assert quantity(0.9, "1") == "0.9"


def test_the_commands_print_each_unit_once(tmp_path, capsys):
    assert main(["simulate", "--rpm", "3000", "--torque", "600", "--transient", "20", "--record", "4",
                 "--out", str(tmp_path)]) == 0  # fmt: skip
    out = capsys.readouterr().out
    assert out.startswith("3000 rpm, T_1 = 600 N m, case 1: delta rms ") and "rpm 3000" not in out
    assert " µm" in out and " um" not in out
    assert main(["simulate", "--model", "spur", "--speed", "0.9", "--load", "0.1", "--record", "4",
                 "--out", str(tmp_path)]) == 0  # fmt: skip
    out = capsys.readouterr().out
    assert out.startswith("Omega = 0.9, F_m = 0.1: delta rms ") and " 1," not in out


@pytest.mark.parametrize("words", [["3000..6000 rpm"]])
def test_the_chart_prints_its_speed_range_with_its_unit(tmp_path, capsys, words):
    argv = [
        "chart",
        "--case",
        "unmodified",
        "--rpm",
        "3000:6000:3",
        "--variation",
        "0,1",
        "--out",
        str(tmp_path),
    ]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert all(w in out for w in words) and "rpm 3000" not in out
