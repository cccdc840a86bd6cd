"""Moved to `modelgen.orbits.continuation` (issue 22): this old path re-exports it during the move."""

from modelgen.orbits.continuation import (
    Bifurcation,
    Branch,
    Traced,
    check_speed_tol,
    continue_orbit,
    orbit_scale,
    section_deflections,
    switch_at_period_doubling,
    trace,
)

__all__ = [
    "Bifurcation",
    "Branch",
    "Traced",
    "check_speed_tol",
    "continue_orbit",
    "orbit_scale",
    "section_deflections",
    "switch_at_period_doubling",
    "trace",
]
