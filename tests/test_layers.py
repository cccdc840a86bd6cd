"""The pipeline's one-way layering (import-linter contracts in .importlinter)."""

import configparser
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
LINT = "import sys; from importlinter.cli import lint_imports; sys.exit(lint_imports(config_filename=sys.argv[1]))"


def test_import_contracts_are_kept():
    run = subprocess.run(
        [sys.executable, "-c", LINT, str(ROOT / ".importlinter")], capture_output=True, text=True, cwd=ROOT
    )
    assert run.returncode == 0, run.stdout + run.stderr


def _contract(name: str) -> configparser.SectionProxy:
    config = configparser.ConfigParser()
    config.read(ROOT / ".importlinter")
    return config[f"importlinter:contract:{name}"]


def test_the_model_free_contract_covers_every_generic_module():
    """Every module and package of modelgen/ but modelgen/models/ (the shipped models and the face
    gear's wing) is a source of generic-knows-no-model: a new generic module is checked too."""
    listed = set(_contract("generic-knows-no-model")["source_modules"].split())
    package = ROOT / "modelgen"
    generic = {
        f"modelgen.{p.stem}"
        for p in package.iterdir()
        if p.name != "models"
        and ((p.suffix == ".py" and p.stem != "__init__") or (p / "__init__.py").is_file())
    }
    assert generic - listed == set(), "add these to generic-knows-no-model in .importlinter"
    assert listed - generic == set(), "these are listed but are no module of modelgen/"


def test_the_command_line_may_not_reach_a_model_even_indirectly():
    contract = _contract("cli-knows-no-model")
    assert "allow_indirect_imports" not in contract
    assert set(contract["source_modules"].split()) == {"modelgen.cli", "modelgen.commands"}
