"""Shim for this session: the paper's reproduction moved to `modelgen.models.facegear.reproduce`
(issue 22); what its last importers reach here (docs/conf.py, tests/test_plots.py,
tests/analysis/test_vocabulary.py), kept until they move (the coordinator removes it)."""

from modelgen.models.facegear.reproduce.claims import _describe_classes  # noqa: F401
from modelgen.models.facegear.reproduce.runs import HARMONIC_FLOOR, _floored, reproduce  # noqa: F401
