"""Moved to `modelgen.orbits.floquet` (issue 22): this old path re-exports it during the move."""

from modelgen.orbits.floquet import (
    UNIT_CIRCLE_TOL,
    StabilityChart,
    crossing,
    is_stable,
    linear_monodromy,
    linear_rk4_period,
    mathieu_chart,
    multipliers,
    parametric_chart,
    spectral_radius,
)

__all__ = [
    "UNIT_CIRCLE_TOL",
    "StabilityChart",
    "crossing",
    "is_stable",
    "linear_monodromy",
    "linear_rk4_period",
    "mathieu_chart",
    "multipliers",
    "parametric_chart",
    "spectral_radius",
]
