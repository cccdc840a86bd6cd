"""Moved to `modelgen.derivation_page` (the derivation's Markdown, not the docs/ site); this
re-export stays for the session's other importers (modelgen.regenerate) and is then removed."""

from modelgen.derivation_page import COLUMN_EM, STEPS, derivation_markdown, latex_width

__all__ = ["COLUMN_EM", "STEPS", "derivation_markdown", "latex_width"]
