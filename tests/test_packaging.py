"""A plain (non-editable) wheel carries the templates and the generated models."""

import subprocess
import sys
import zipfile
from pathlib import Path

import hatchling  # noqa: F401  (a test extra: this test builds with it)

ROOT = Path(__file__).resolve().parent.parent


def test_wheel_contains_templates_and_generated_models(tmp_path):
    run = subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--no-deps",
            "--no-build-isolation",
            "-w",
            str(tmp_path),
            str(ROOT),
        ],
        capture_output=True,
        text=True,
    )
    assert run.returncode == 0, run.stderr[-2000:]
    (wheel,) = tmp_path.glob("modelgen-*.whl")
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
