"""Shim for this session: the radial limits moved to `modelgen.models.facegear.geometry.radial_limits`
(the face gear's wing, issue 22); this old path
is the same module object, kept until its last importers move (the coordinator removes it)."""

import sys

from modelgen.models.facegear.geometry import radial_limits as _moved

sys.modules[__name__] = _moved
