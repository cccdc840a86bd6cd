"""Shim for this session: the face gear's geometry moved to `modelgen.models.facegear.geometry`
(its `limits` is now `radial_limits`); `modelgen.geometry.arm`, `.tca` and `.limits` are those
modules, kept until the last importers move (the coordinator removes this package)."""
