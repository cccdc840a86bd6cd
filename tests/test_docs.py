"""The documentation's sources, checked without building the site: the derivations' display
equations fit the site's column, the CLI reference's help text names no build machine's path, and
the gallery's figures lay out their labels inside the figure."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest
import sympy as sp

from modelgen.docs import COLUMN_EM, latex_width
from modelgen.resources import generated_dir

ROOT = Path(__file__).resolve().parents[1]
DISPLAY = re.compile(r"^\$\$\n(.*?)\n\$\$$", re.S | re.M)
# a LaTeX source line of a display equation: one row of a matrix or of aligned lines (the old fully
# expanded forms had lines of 700-1200 characters)
MAX_LINE = 250
MODELS = sorted(p.parent.name for p in generated_dir().glob("*/derivation.md"))


def _displays(model: str) -> list[str]:
    return DISPLAY.findall((generated_dir() / model / "derivation.md").read_text())


@pytest.mark.parametrize("model", MODELS)
def test_every_display_equation_of_the_derivation_fits_the_column(model):
    displays = _displays(model)
    assert len(displays) > 20
    wide = {round(latex_width(d), 1): d[:80] for d in displays if latex_width(d) > COLUMN_EM}
    assert not wide, f"{len(wide)} of {len(displays)} display equations are wider than {COLUMN_EM} em: {wide}"
    long = [line[:80] for d in displays for line in d.splitlines() if len(line) > MAX_LINE]
    assert not long, long


@pytest.mark.parametrize("model", MODELS)
def test_the_backlash_function_is_printed_once_and_named_elsewhere(model):
    text = (generated_dir() / model / "derivation.md").read_text()
    assert text.count("\\begin{cases}") == 1  # its definition; f(delta) everywhere else
    assert "f(\\delta)" in text
    assert "P = " in text  # the mesh force, named once defined


def test_the_width_estimate_flags_the_fully_expanded_forms():
    """The estimate is what the check above relies on: the expanded Lagrange equation and the
    10 x 10 {A} the page printed before are far over the column; a short one is within it."""
    from modelgen.derive import derive
    from modelgen.regenerate import SHIPPED_MODELS

    model = derive(SHIPPED_MODELS["facegear"]())
    expanded = sp.latex(model.full.lagrange_equations[0])
    assert latex_width(expanded) > 3 * COLUMN_EM
    assert latex_width(sp.latex(model.state.A_tau, mat_delim="[", mat_str="matrix")) > COLUMN_EM
    assert latex_width("\\frac{d}{dt}x_{p} = \\dot{x_{p}}") < 10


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
