"""Moved to `modelgen.orbits.flow` (issue 22): this old path re-exports it during the move."""

from modelgen.orbits.flow import Flow, flow

__all__ = ["Flow", "flow"]
