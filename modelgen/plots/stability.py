"""Parametric instability: the spectral radius of the linear time-varying model over (speed,
variation of the mesh stiffness). Thin layer: a StabilityChart in, PNG out."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import matplotlib.pyplot as plt
import numpy as np

from modelgen.plots.figure_tools import save_figure

if TYPE_CHECKING:  # annotations only
    from modelgen.runtime.drive import Drive


def stability_chart(chart, drive: Drive, path: Path) -> Path:
    """Spectral radius of the linear time-varying model over (speed, variation).

    The unstable region (radius > 1) is shaded, its boundary drawn where the grid has one.

    Parameters
    ----------
    chart : StabilityChart
        From `modelgen.orbits.floquet.parametric_chart`: `speeds`, `variation` and `radius`
        over (variation, speed).
    drive : Drive
        The model's `drive` (`model.drive`): its `speed_axis_label()` labels the
        speed axis.
    path : path
        Where the PNG is written (its folder is created).

    Returns
    -------
    Path
        The written figure.

    Examples
    --------
    The spur pair's mesh stiffness is constant (nothing to scale), so the chart is the face gear's,
    whose unmodified case has a varying one:

    >>> import matplotlib; matplotlib.use("Agg")
    >>> import tempfile, modelgen
    >>> from pathlib import Path
    >>> from modelgen.orbits.floquet import parametric_chart
    >>> from modelgen.plots import stability_chart
    >>> model = modelgen.load_model(case="unmodified")
    >>> chart = parametric_chart(model, [5000.0, 6000.0, 7000.0], [0.0, 1.0, 2.0])
    >>> chart.unstable.tolist()  # twice the variation: unstable at 6000 rpm
    [[False, False, False], [False, False, False], [False, True, False]]
    >>> png = stability_chart(chart, model.drive, Path(tempfile.mkdtemp()) / "stability-chart.png")
    >>> png.exists(), png.suffix, png.stat().st_size > 10_000
    (True, '.png', True)
    """
    fig, ax = plt.subplots(figsize=(8, 4.8))
    radius = np.log10(np.maximum(chart.radius, 1e-12))
    mesh = ax.pcolormesh(
        chart.speeds, chart.variation, radius, shading="nearest", cmap="RdBu_r", vmin=-0.05, vmax=0.05
    )
    if (
        chart.unstable.any()
        and (~chart.unstable).any()
        and len(chart.variation) > 1
        and len(chart.speeds) > 1
    ):
        ax.contour(chart.speeds, chart.variation, chart.radius, levels=[1.0], colors="w", linewidths=1.2)
    fig.colorbar(mesh, ax=ax, label="log10 spectral radius (> 0: unstable; clipped)", extend="both")
    ax.set_xlabel(drive.speed_axis_label())
    ax.set_ylabel("mesh-stiffness variation (1: the model's)")
    ax.set_title("Parametric instability (Floquet multipliers of the linear time-varying model)")
    fig.tight_layout()
    return save_figure(fig, path)
