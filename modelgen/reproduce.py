"""Shim for this session: the paper's reproduction moved to `modelgen.models.facegear.reproduce`
(issue 22); what its last importers reach here (docs/conf.py: reproduce;
tests/analysis/test_vocabulary.py: _describe_classes), kept until they move (the coordinator
removes it)."""

from modelgen.models.facegear.reproduce import reproduce  # noqa: F401
from modelgen.models.facegear.reproduce.claims import _describe_classes  # noqa: F401
