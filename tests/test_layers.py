"""The pipeline's one-way layering (import-linter contracts in .importlinter)."""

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
