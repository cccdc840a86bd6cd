"""Moved to `modelgen.plots.figure_tools`; this re-export stays for the session's other importers
(modelgen.models.facegear.figures) and is then removed."""

from modelgen.plots.figure_tools import save_figure

__all__ = ["save_figure"]
