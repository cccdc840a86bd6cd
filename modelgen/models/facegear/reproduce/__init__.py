"""The paper's reproduction (`modelgen reproduce`): the runs and figures (`runs`), what they show
(`findings`), the claims graded against it (`claims`) and report.md's text (`report`)."""

from modelgen.models.facegear.reproduce.runs import reproduce

__all__ = ["reproduce"]
