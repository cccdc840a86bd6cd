"""The `modelgen` command: modes beside Table 3, JSON, and errors as one line with an exit code."""

import json
from pathlib import Path
import subprocess
import sys

import pytest

from modelgen.cli import main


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


def test_regenerate_model_alias_checks_too(tmp_path, monkeypatch):
    from modelgen import regenerate
    from modelgen.cli import regenerate_main

    # the small models (the planetary sets' half minute is for .ci/run's regenerate --check)
    small = ("facegear", "idler", "spur")
    monkeypatch.setattr(regenerate, "SHIPPED_MODELS", {n: regenerate.SHIPPED_MODELS[n] for n in small})
    assert regenerate_main(["--check"]) == 0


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


def test_python_dash_m_modelgen_is_the_command():
    import subprocess
    import sys

    done = subprocess.run(
        [sys.executable, "-m", "modelgen", "--version"], capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 0 and done.stdout.startswith("modelgen "), done.stderr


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
