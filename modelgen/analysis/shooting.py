"""Moved to `modelgen.orbits.shooting` (issue 22): this old path re-exports it during the move."""

from modelgen.orbits.shooting import PeriodicOrbit, shoot, state_scale

__all__ = ["PeriodicOrbit", "shoot", "state_scale"]
