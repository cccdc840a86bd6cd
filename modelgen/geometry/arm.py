"""Shim for this session: the arm series moved to `modelgen.models.facegear.geometry.arm`
(the face gear's wing, issue 22); this old path
is the same module object, kept until its last importers move (the coordinator removes it)."""

import sys

from modelgen.models.facegear.geometry import arm as _moved

sys.modules[__name__] = _moved
