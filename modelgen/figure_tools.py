"""Shared by the figure modules (modelgen.plots, plots_tooth_contact, plots_state_grids): writing a
figure as PNG, atomically."""

from __future__ import annotations

import io
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from modelgen.fileio import write_atomic  # noqa: E402


def save_figure(fig, path: Path) -> Path:
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=130)
    plt.close(fig)
    write_atomic(Path(path), buffer.getvalue())
    return Path(path)
