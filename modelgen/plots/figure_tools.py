"""Shared by the figure modules: writing a figure as PNG, atomically.

No module of modelgen.plots chooses a matplotlib backend: the figures are drawn with pyplot on the
caller's (the command line sets Agg), so importing them leaves a user's session as it was."""

from __future__ import annotations

import io
from pathlib import Path

import matplotlib.pyplot as plt

from modelgen.fileio import write_atomic


def save_figure(fig, path: Path) -> Path:
    """Write `fig` to `path` as PNG (130 dpi) whole or not at all, and close it."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=130)
    plt.close(fig)
    write_atomic(Path(path), buffer.getvalue())
    return Path(path)
