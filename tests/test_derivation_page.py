"""The derivation page (modelgen.derivation_page), checked on generated/NAME/derivation.md: its
display equations fit the site's column, repeated subexpressions are printed by name."""

from __future__ import annotations

import re

import pytest
import sympy as sp

from modelgen.derivation_page import COLUMN_EM, latex_width
from modelgen.resources import generated_dir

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
