"""The `modelgen` command: modes beside Table 3, JSON, and errors as one line with an exit code."""

import json
from pathlib import Path
import subprocess
import sys

import numpy as np
import pytest

from modelgen.cli import main, speeds_from_text
from modelgen.errors import ParameterError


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


def test_bad_parameter_file_is_one_line_and_exit_code_2(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[system]\nm_p = -1.0\n")
    run = subprocess.run(
        [sys.executable, "-m", "modelgen.cli", "modes", "--params", str(bad)], capture_output=True, text=True
    )
    assert run.returncode == 2
    assert run.stderr.strip().count("\n") == 0
    assert "parameter 'm_p' = -1.0 is refused" in run.stderr
    assert "Traceback" not in run.stderr


def test_bad_case_is_refused(capsys):
    assert main(["modes", "--case", "7"]) == 2
    assert "case 7 is unknown" in capsys.readouterr().err


def test_regenerate_model_alias_checks_too(tmp_path):
    from modelgen.cli import regenerate_main

    assert regenerate_main(["--check"]) == 0


def test_sweep_command_writes_netcdf_and_the_map(tmp_path, capsys):
    import xarray as xr

    out, png = tmp_path / "s.nc", tmp_path / "map.png"
    assert (
        main(
            [
                "sweep",
                "--torque",
                "600",
                "--rpm",
                "7000:8000:3",
                "--case",
                "1",
                "--direction",
                "both",
                "--transient",
                "20",
                "--record",
                "4",
                "--workers",
                "1",
                "--out",
                str(out),
                "--plot",
                str(png),
            ]
        )
        == 0
    )
    ds = xr.load_dataset(out, engine="scipy")
    assert ds.sizes == {"direction": 2, "speed": 3, "period": 4, "state": 10}
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "6 speeds done" in capsys.readouterr().out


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


def test_sweep_command_refuses_a_bad_speed_grid(capsys):
    assert main(["sweep", "--torque", "600", "--rpm", "100..200", "--out", "x.nc"]) == 2
    assert "start:stop:count" in capsys.readouterr().err


def test_sweep_and_simulate_take_any_generated_model(tmp_path):
    import xarray as xr

    out = tmp_path / "spur.nc"
    assert (
        main(
            [
                "sweep",
                "--model",
                "spur",
                "--rpm",
                "0.8:1.0:5",
                "--torque",
                "0.1",
                "--transient",
                "50",
                "--record",
                "10",
                "--out",
                str(out),
                "--workers",
                "1",
            ]
        )
        == 0
    )
    with xr.open_dataset(out) as ds:
        assert ds["speed"].attrs["long_name"].endswith("(Omega)") and ds.attrs["load_parameter"] == "F_m"
        assert ds.sizes["speed"] == 5 and not ds["diverged"].any()
    assert (
        main(
            [
                "simulate",
                "--model",
                "spur",
                "--rpm",
                "0.85",
                "--torque",
                "0.1",
                "--transient",
                "50",
                "--record",
                "10",
                "--out",
                str(tmp_path),
            ]
        )
        == 0
    )
    assert (tmp_path / "simulate-0.85Omega-0.1F_m.png").exists()
    assert not (
        tmp_path / "simulate-0.85Omega-0.1F_m.csv"
    ).exists()  # the CSV of every sample is opt-in (--csv)
    # the 8DOF drive keeps full coordinates: its mesh deflection is an output, not a state
    assert (
        main(
            [
                "simulate",
                "--model",
                "facegear8",
                "--rpm",
                "3000",
                "--torque",
                "600",
                "--transient",
                "20",
                "--record",
                "3",
                "--out",
                str(tmp_path),
            ]
        )
        == 0
    )
    assert (tmp_path / "simulate-3000rpm-600Nm-case1.png").stat().st_size > 10_000
    out8 = tmp_path / "eight.nc"
    assert (
        main(
            [
                "sweep",
                "--model",
                "facegear8",
                "--rpm",
                "3000:3100:2",
                "--torque",
                "600",
                "--transient",
                "10",
                "--record",
                "3",
                "--workers",
                "1",
                "--out",
                str(out8),
                "--plot",
                str(tmp_path / "eight.png"),
            ]
        )
        == 0
    )
    with xr.open_dataset(out8) as ds:  # its map plots the mesh deflection at the Poincaré points, not a state
        assert ds["poincare_deflection"].shape == (2, 3) and np.all(ds["poincare_deflection"].values > 1e-4)
    assert (tmp_path / "eight.png").stat().st_size > 10_000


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


def test_speed_grid_text():
    assert np.allclose(speeds_from_text("100:10000:991")[:3], [100, 110, 120])
    assert len(speeds_from_text("100:10000:991")) == 991
    assert list(speeds_from_text("5651,5781")) == [5651.0, 5781.0]
    with pytest.raises(ParameterError, match="start:stop:count"):
        speeds_from_text("100-200")


def test_help_states_every_default_once():
    from modelgen.cli import parser

    top = parser()
    helps = {
        name: " ".join(sub.format_help().split())
        for name, sub in top._subparsers._group_actions[0].choices.items()
    }
    assert "(default: independent)" in helps["sweep"] and "(default: 101)" in helps["continue"]
    assert (
        "(default: 1000)" in helps["calibrate"]
        and "(default: results/calibration.json)" in helps["calibrate"]
    )
    from modelgen.cli import _DefaultsInHelp

    formatter = _DefaultsInHelp("modelgen")
    for name, sub in top._subparsers._group_actions[0].choices.items():
        for action in sub._actions:
            text = formatter._get_help_string(action) if action.help else ""
            stated = text.count("(default:") + text.count("(default ")
            assert stated <= 1, (name, action.dest, text)  # stated once: by the formatter, or in words


def test_regenerate_of_a_file_named_as_a_shipped_model_needs_out(tmp_path, capsys):
    from modelgen.regenerate import MODELS_DIR

    copy = tmp_path / "spur.toml"
    copy.write_text((MODELS_DIR / "spur" / "model.toml").read_text())
    assert main(["regenerate", "--model", str(copy)]) == 2
    assert "is refused without --out: it names its model 'spur', a shipped model" in capsys.readouterr().err
    assert main(["regenerate", "--model", str(copy), "--out", str(tmp_path / "gen")]) == 0
    assert (tmp_path / "gen" / "spur" / "model.json").is_file()


def test_verbose_logs_what_a_command_does(tmp_path, caplog):
    import logging

    with caplog.at_level(logging.INFO, logger="modelgen"):
        assert (
            main(
                [
                    "-v",
                    "sweep",
                    "--model",
                    "spur",
                    "--speed",
                    "0.9,1.1",
                    "--load",
                    "0.1",
                    "--record",
                    "4",
                    "--transient",
                    "10",
                    "--workers",
                    "1",
                    "--out",
                    str(tmp_path / "s.nc"),
                ]
            )
            == 0
        )
    text = caplog.text
    assert "model spur: values from its model file" in text and "lanes per kernel call" in text
    assert "sweep took" in text


# ---- issue 20, messages -------------------------------------------------------------------------


@pytest.mark.parametrize("option", ["--speed", "--rpm"])
def test_an_error_names_the_speed_option_as_it_was_typed(capsys, option, tmp_path):
    for argv in (
        ["campbell", option, "0:10", "--out", str(tmp_path)],
        ["sweep", option, "1:2:x", "--torque", "600", "--out", str(tmp_path / "s.nc")],
    ):
        assert main(argv) == 2
        err = capsys.readouterr().err.strip()
        assert err.startswith(f"modelgen: error: {option} '"), err
        assert ({"--speed", "--rpm"} - {option}).pop() not in err, err
    assert main(["regimes", option, "100:200:3", "--load", "1:2:y", "--out", str(tmp_path)]) == 2
    assert "--load '1:2:y' is refused" in capsys.readouterr().err


def test_a_model_without_a_dead_zone_reports_its_mesh_strain(tmp_path, capsys):
    spur = Path(__file__).resolve().parent.parent / "modelgen" / "models" / "spur" / "model.toml"
    text = spur.read_text().replace('nonlinearity = "backlash"', 'nonlinearity = "none"', 1)
    text = text.replace('name = "spur"', 'name = "spurlinear"', 1)
    text = "\n".join(line for line in text.splitlines() if not line.startswith("half_backlash"))
    (tmp_path / "model.toml").write_text(text)
    assert main(["regenerate", "--model", str(tmp_path / "model.toml"), "--out", str(tmp_path / "gen")]) == 0
    capsys.readouterr()
    assert main(["modes", "--model", str(tmp_path / "gen" / "spurlinear")]) == 0
    out = capsys.readouterr().out
    assert "rigid" not in out and "100.00%" in out, out  # the one mode is all mesh spring


def test_a_crawling_speed_range_of_the_campbell_diagram_is_refused_by_its_steps(capsys, tmp_path):
    assert main(["campbell", "--rpm", "1e-300:1e-299", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert "RK4 steps" in err and "\n" not in err and "Traceback" not in err
    assert len(err) < 400  # counts are printed in short form, not with hundreds of digits


@pytest.mark.parametrize(
    "argv, words",
    [
        (["sweep", "--workers", "2.5", "--torque", "600"], ["--workers", "invalid int value: '2.5'"]),
        (["basins", "--speed", "1"], ["required: --load/--torque, --grid"]),
        (["frobnicate"], ["invalid choice: 'frobnicate'"]),
        ([], ["required: command"]),
    ],
)
def test_argparses_own_refusals_are_one_line_too(capsys, argv, words):
    with pytest.raises(SystemExit) as exit_:
        main(argv)
    assert exit_.value.code == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("modelgen: error:") and "\n" not in err, err
    for word in words:
        assert word in err, (word, err)


def test_version_names_the_package_and_the_sympy_that_wrote_generated(capsys):
    import sympy

    import modelgen
    from modelgen.resources import generated_dir

    with pytest.raises(SystemExit) as exit_:
        main(["--version"])
    assert exit_.value.code == 0
    out = capsys.readouterr().out.strip()
    recorded = json.loads((generated_dir() / "facegear" / "model.json").read_text())["sympy_version"]
    assert out.startswith(f"modelgen {modelgen.__version__}; generated/ written with sympy {recorded} (")
    assert "facegear" in out and "spur" in out and "\n" not in out
    assert (f"sympy {sympy.__version__} is installed" in out) == (sympy.__version__ != recorded)


def test_chart_without_a_case_draws_the_first_case_whose_stiffness_varies(tmp_path, capsys):
    argv = ["chart", "--rpm", "5900,6000,6100", "--variation", "0,1,2", "--out", str(tmp_path)]
    assert main(argv) == 0  # the default case 1 holds k_m constant: it used to fail always
    out = capsys.readouterr().out
    assert out.startswith("parametric chart of facegear, case 3 (its default case 1 holds k_m constant")
    assert "variation 2: unstable at" in out
    assert (tmp_path / "stability-chart.png").read_bytes()[:4] == b"\x89PNG"
    assert main(["chart", "--case", "1", *argv[1:]]) == 2  # a case given is the case drawn
    assert "input 'k_m' of model 'facegear' is constant" in capsys.readouterr().err


def test_sweep_says_a_store_is_already_complete_and_names_the_argument_that_differs(tmp_path, capsys):
    out = tmp_path / "s.nc"
    argv = ["sweep", "--model", "spur", "--speed", "0.8,0.9", "--load", "0.1", "--transient", "20"]
    argv += ["--record", "4", "--workers", "1", "--out", str(out)]
    assert main(argv) == 0
    first = capsys.readouterr()
    assert "2 speeds done" in first.out and "already complete" not in first.err
    assert main(argv) == 0
    again = capsys.readouterr()
    assert (
        again.err.strip()
        == f"modelgen: store {out} is already complete (the same sweep): read, nothing computed"
    )
    assert again.out.startswith(f"2 speeds read from {out}")
    assert main([*argv[:-4], "--record", "8", *argv[-4:]]) == 2
    err = capsys.readouterr().err
    assert (
        "holds a different sweep: its record_periods (4 in the store, 8 now) differs" in err
        and err.count("\n") == 1
    )


CHART = ["chart", "--case", "unmodified", "--rpm", "5900,6000", "--variation", "0,1,2"]


def test_progress_bars_leave_piped_output_clean(tmp_path):
    import os

    done = subprocess.run(
        [sys.executable, "-m", "modelgen.cli", *CHART, "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        env={**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[1])},
    )
    assert done.returncode == 0, done.stderr
    assert done.stderr == ""  # stderr is no terminal: no bar
    assert "\r" not in done.stdout and done.stdout.startswith(
        "parametric chart of facegear, case unmodified:"
    )


def test_a_bar_on_a_terminal_stays_on_stderr(tmp_path, capsys, monkeypatch):
    import io

    import modelgen.cli as cli

    class Terminal(io.StringIO):
        def isatty(self) -> bool:
            return True

    terminal = Terminal()
    monkeypatch.setattr(cli, "BAR_DELAY", 0.0)
    monkeypatch.setattr(sys, "stderr", terminal)
    assert main([*CHART, "--out", str(tmp_path)]) == 0
    assert "chart: 100%" in terminal.getvalue() and "3/3" in terminal.getvalue()
    out = capsys.readouterr().out
    assert "\r" not in out and "chart ->" in out
    with cli._busy("a step") as bar:  # the bar of a step without progress of its own
        bar.update(0)
    assert "a step [00:00]" in terminal.getvalue()


def test_a_command_that_draws_gets_agg_from_the_command_line_and_one_that_does_not_keeps_the_backend(
    monkeypatch,
):
    import matplotlib

    import modelgen.cli as cli
    from modelgen.commands import Command

    seen = {}  # the commands that ran, and the backend the command line chose

    def look(name):
        def run(args):
            seen[name] = True
            return 0

        return run

    commands = (
        Command("quiet", "draws nothing", lambda p: None, look("quiet")),
        Command("draw", "draws", lambda p: None, look("draw"), draws=True),
    )
    monkeypatch.setattr(cli, "registered", lambda: commands)
    monkeypatch.setattr(matplotlib, "use", lambda name: seen.setdefault("use", name))
    assert main(["quiet"]) == 0 and "use" not in seen
    assert main(["draw"]) == 0 and seen["use"] == "Agg" and seen["quiet"] and seen["draw"]


def test_the_commands_that_draw_say_so():
    from modelgen.commands.registry import registered

    assert {c.name for c in registered() if not c.draws} == {"regenerate", "modes", "calibrate"}
