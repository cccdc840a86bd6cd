"""The documentation's sources, checked without building the site: the CLI reference's help text
names no build machine's path, and the gallery's figures lay out their labels inside the figure."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

from modelgen.resources import generated_dir

ROOT = Path(__file__).resolve().parents[2]


def test_the_regenerate_help_names_no_absolute_path(capsys):
    from modelgen.cli import main

    with pytest.raises(SystemExit) as exit:
        main(["regenerate", "--help"])
    assert exit.value.code == 0
    out = " ".join(capsys.readouterr().out.split())  # argparse wraps the help
    assert str(generated_dir()) not in out and str(ROOT) not in out
    assert "generated/ of this checkout or of the installed package" in out


def _figure_calls(path: Path) -> list[ast.Call]:
    calls = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute):
            if node.func.attr in ("subplots", "figure", "subplot_mosaic"):
                calls.append(node)
    return calls


@pytest.mark.parametrize(
    "example", sorted((ROOT / "docs" / "examples").glob("plot_*.py")), ids=lambda p: p.name
)
def test_every_gallery_figure_lays_out_its_labels(example):
    """A figure saved without a layout engine cuts its x-axis label off (the gallery's figures did)."""
    for call in _figure_calls(example):
        assert any(k.arg == "layout" for k in call.keywords), f"{example.name}:{call.lineno}: no layout="


def test_the_gallery_shows_the_face_gear():
    examples = sorted((ROOT / "docs" / "examples").glob("plot_*.py"))
    facegear = [
        p.name for p in examples if "load_model(case=" in p.read_text() or "facegear" in p.read_text()
    ]
    assert len(facegear) >= 3, facegear  # the TCA, a jump window, basins at a coexistence speed
