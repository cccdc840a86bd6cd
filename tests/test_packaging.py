"""A plain (non-editable) wheel carries the templates, the generated models and the entry points
(the commands and the parameter set)."""

import configparser
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

import hatchling  # noqa: F401  (a test extra: this test builds with it)

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    """A plain wheel of this checkout, built once for the module's tests."""
    folder = tmp_path_factory.mktemp("wheel")
    run = subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--no-deps",
            "--no-build-isolation",
            "-w",
            str(folder),
            str(ROOT),
        ],
        capture_output=True,
        text=True,
    )
    assert run.returncode == 0, run.stderr[-2000:]
    (built,) = folder.glob("modelgen-*.whl")
    return built


def test_wheel_contains_templates_and_generated_models(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    assert {
        "modelgen/_templates/model.c.j2",
        "modelgen/_templates/rk4.c.j2",
        "modelgen/_templates/variational.c.j2",
        "modelgen/_templates/crossings.c.j2",
        "modelgen/_templates/model.h.j2",
    } <= names
    for model in ("facegear", "facegear8", "spur"):
        for rel in (f"{model}.c", f"{model}.h", "model.json", "derivation.md", "casadi/rhs.casadi"):
            assert f"modelgen/_generated/{model}/{rel}" in names
        assert f"modelgen/models/{model}/model.toml" in names
    assert "modelgen/models/facegear/reference.toml" in names
    assert "modelgen/models/facegear/calibration.json" in names  # the search reproduce reports


def _entry_points(wheel: Path) -> configparser.ConfigParser:
    archive = zipfile.ZipFile(wheel)
    (info,) = [n for n in archive.namelist() if n.endswith(".dist-info/entry_points.txt")]
    points = configparser.ConfigParser(delimiters=("=",))
    points.optionxform = str  # names as written
    points.read_string(archive.read(info).decode())
    return points


def test_wheel_registers_every_command_and_the_parameter_set(wheel):
    points = _entry_points(wheel)
    commands = dict(points["modelgen.commands"])
    assert set(commands) == {
        "regenerate", "modes", "campbell", "sweep", "simulate", "tca", "continue", "chart", "basins", "regimes",
        "reproduce", "calibrate",
    }  # fmt: skip
    wing = {name for name, target in commands.items() if target.startswith("modelgen.models.facegear.")}
    assert wing == {"tca", "reproduce", "calibrate"}  # the face gear's, in its wing
    assert all(target.endswith(":COMMAND") for target in commands.values())
    assert dict(points["modelgen.parameter_sets"]) == {
        "facegear": "modelgen.models.facegear.parameter_set:PARAMETER_SET"
    }
