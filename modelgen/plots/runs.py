"""The panels of one run (the paper's Fig 14): time series, phase portrait with its Poincaré points,
spectrum in mesh orders. Thin layer: a RunResult in, PNG out."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from modelgen.analysis.spectra import spectrum
from modelgen.plots.figure_tools import save_figure
from modelgen.simulate import RunResult


def run_panels(
    result: RunResult,
    mesh_frequency: float,
    state_names: tuple[str, ...],
    path: Path,
    periods_shown: int = 5,
    *,
    mesh_coordinate: str = "delta",
    mesh_unit: str = "m",
    title: str | None = None,
) -> Path:
    """Time series, phase portrait (with Poincaré points) and spectrum of the mesh deflection of one run.

    The deflection is the samples' mesh-deflection column, so that any model works (a reduced one
    has it as a state; one in full coordinates, such as the 8DOF drive, only as an output); its
    velocity is the state's where there is one, else the samples' time derivative.

    Parameters
    ----------
    result : RunResult
        From `modelgen.run` with a `series_stride` (1: every step), so that it has its
        `samples`, shape (n_samples, n_states + 2 meshes): the states, the (first) mesh deflection, then
        the other meshes' and the mesh forces.
    mesh_frequency : float
        The run's mesh frequency, `model.mesh_frequency(speed)` (Hz, or per unit time): the
        Poincaré sections and the spectrum's mesh orders.
    state_names : tuple of str
        The model's `state_names`: the samples' columns before the mesh deflection.
    path : path
        Where the PNG is written (its folder is created).
    periods_shown : int
        The last mesh periods drawn in the time series.
    mesh_coordinate : str
        The mesh deflection's name (`model.generated.mesh_coordinate`); the state
        ``<mesh_coordinate>_dot``, if there is one, is its velocity.
    mesh_unit : str
        The mesh deflection's unit (`model.generated.mesh_unit`): 'm' is drawn in µm over ms,
        any other as it is over the model's time.
    title : str, optional
        The figure's title (default: the run's rpm, torque in N m, method and steps per period).

    Returns
    -------
    Path
        The written figure.

    Raises
    ------
    ValueError
        If the run has no samples (it was run without `series_stride`).

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import tempfile, modelgen
    >>> from pathlib import Path
    >>> from modelgen.plots import run_panels
    >>> spur = modelgen.load_model(model="spur")
    >>> r = modelgen.run(spur, 1.3, 0.1, transient_periods=200, record_periods=8, series_stride=1)
    >>> png = run_panels(r, spur.mesh_frequency(1.3), spur.state_names, Path(tempfile.mkdtemp()) / "run.png",
    ...                  mesh_coordinate=spur.generated.mesh_coordinate, mesh_unit=spur.generated.mesh_unit,
    ...                  title="spur pair, Omega = 1.3, F_m = 0.1")
    >>> png.exists(), png.suffix, png.stat().st_size > 10_000
    (True, '.png', True)
    """
    if result.samples is None:
        raise ValueError("run_panels needs a run recorded with series_stride")
    n = len(state_names)
    scale, unit = (1e6, "µm") if mesh_unit == "m" else (1.0, mesh_unit)
    rate_unit = "m/s" if mesh_unit == "m" else f"{mesh_unit} per unit time"
    time_scale, time_unit = (1e3, "ms") if mesh_unit == "m" else (1.0, "time")
    delta = result.samples[:, n] * scale
    velocity_name = f"{mesh_coordinate}_dot"
    if velocity_name in state_names:
        delta_dot = result.samples[:, state_names.index(velocity_name)]
    else:
        delta_dot = np.gradient(result.samples[:, n], result.sample_interval)
    t = np.arange(len(delta)) * result.sample_interval
    per_period = max(1, int(round(1.0 / (mesh_frequency * result.sample_interval))))
    sections = np.arange(0, len(delta), per_period)  # the starts of the recorded periods
    shown = slice(max(0, len(delta) - periods_shown * per_period), len(delta))
    symbol = "δ" if mesh_coordinate == "delta" else mesh_coordinate
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.2))
    axes[0].plot((t[shown] - t[shown][0]) * time_scale, delta[shown], "k-", lw=0.8)
    axes[0].set_xlabel(f"time ({time_unit})")
    axes[0].set_ylabel(f"{symbol} ({unit})")
    axes[0].set_title(f"last {periods_shown} mesh periods")
    axes[1].plot(delta, delta_dot, "k-", lw=0.5)
    axes[1].plot(
        delta[sections], delta_dot[sections], "o", mfc="none", color="tab:red", label="Poincaré points"
    )
    axes[1].set_xlabel(f"{symbol} ({unit})")
    axes[1].set_ylabel(f"d{symbol}/dt ({rate_unit})")
    axes[1].set_title("phase portrait")
    axes[1].legend(loc="best")
    orders, amplitude = spectrum(delta, result.sample_interval, mesh_frequency)
    keep = orders <= 8.5
    axes[2].plot(orders[keep], amplitude[keep], "k-", lw=0.8)
    axes[2].set_xlabel("frequency (mesh orders, f / f_m)")
    axes[2].set_ylabel(f"amplitude of {symbol} ({unit})")
    axes[2].set_title("spectrum")
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.suptitle(
        title
        or f"{result.rpm:g} rpm, {result.torque:g} N m ({result.method}, "
        f"{result.steps_per_period} steps per mesh period)"
    )
    fig.tight_layout()
    return save_figure(fig, path)
