"""Where the C templates and the committed generated models live, installed or in a checkout.

A wheel carries them as `modelgen/_templates` and `modelgen/_generated`; a source checkout
(editable install, or tests run from the repository) has them beside the package.
"""

from __future__ import annotations

from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent


def _first_existing(*candidates: Path) -> Path:
    for candidate in candidates:
        if candidate.is_dir():
            return candidate
    return candidates[0]


def templates_dir() -> Path:
    """The folder of jinja2 C templates."""
    return _first_existing(_PACKAGE / "_templates", _PACKAGE.parent / "templates")


def generated_dir() -> Path:
    """The folder of committed generated models (`generated/NAME/...`)."""
    return _first_existing(_PACKAGE / "_generated", _PACKAGE.parent / "generated")


# The model a run uses when none is named: the first shipped model (generated/facegear)
DEFAULT_MODEL = "facegear"
