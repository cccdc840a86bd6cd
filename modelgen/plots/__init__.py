"""Figures (matplotlib): arrays in, PNG out, one module per kind of figure.

maps         the bifurcation map of a sweep, with the dynamic factor, with continued branches
runs         the panels of one run: time series, phase portrait, spectrum
campbell     the Campbell diagram over the dynamic factor
stability    the parametric-instability chart (Floquet)
state_grids  basins of attraction and regime maps over a grid
panels       the dynamic-factor panel and the marked speeds, shared by maps and campbell
figure_tools saving a figure whole

Importing them chooses no matplotlib backend (the command line sets Agg). A model's own figures
(the face gear's tooth contact) live in its wing, not here.
"""

from modelgen.plots.campbell import campbell_diagram
from modelgen.plots.figure_tools import save_figure
from modelgen.plots.maps import bifurcation_map, continuation_map, map_with_dynamic_factor
from modelgen.plots.runs import run_panels
from modelgen.plots.stability import stability_chart
from modelgen.plots.state_grids import REGIMES, basin_map, grid_extent, regime_labels, regime_map

# kept for this session's importers of the old module (tests/analysis/test_settling.py); the
# coordinator removes it once they import modelgen.plots.state_grids
from modelgen.plots.state_grids import _basin_figure  # noqa: F401

__all__ = [
    "REGIMES",
    "basin_map",
    "bifurcation_map",
    "campbell_diagram",
    "continuation_map",
    "grid_extent",
    "map_with_dynamic_factor",
    "regime_labels",
    "regime_map",
    "run_panels",
    "save_figure",
    "stability_chart",
]
