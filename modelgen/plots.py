"""Figures: the bifurcation map of a sweep (the paper's Figs 6-7, 15) and the panels of one run
(time series, phase portrait with Poincaré points, spectrum in mesh orders: Fig 14). Thin layer:
arrays in, PNG out. The tooth-contact figures (Fig 3: modelgen.plots_tooth_contact) and the
basin and regime maps (modelgen.plots_state_grids) live in their own modules and are imported
here, so `modelgen.plots.X` reaches every figure."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from modelgen.analysis.spectra import spectrum  # noqa: E402
from modelgen.figure_tools import save_figure  # noqa: E402
from modelgen.plots_state_grids import (  # noqa: E402, F401
    REGIMES,
    _basin_figure,
    basin_map,
    grid_extent,
    regime_labels,
    regime_map,
)
from modelgen.plots_tooth_contact import arm_of_meshing_force, contact_path, on_tooth  # noqa: E402, F401
from modelgen.simulate import RunResult  # noqa: E402


COLORS = {"up": "tab:red", "down": "tab:blue", "independent": "k"}


def _mesh_scale(ds: xr.Dataset) -> tuple[float, str]:
    unit = ds.attrs.get("mesh_unit", "m")
    return (1e6, "µm") if unit == "m" else (1.0, unit)


def _speed_label(ds: xr.Dataset) -> str:
    attrs = ds["speed"].attrs
    unit = attrs.get("units", "speed")
    return attrs.get("long_name", "speed") + ("" if unit == "1" else f" ({unit})")


def _section(block: xr.Dataset, state: str | None) -> np.ndarray:
    """(rpm, period) Poincaré values of `state`; None: the mesh deflection (a stored variable, or
    the state delta of a sweep written before it was stored)."""
    if state is None:
        return (
            block["poincare_deflection"].values
            if "poincare_deflection" in block
            else block["poincare"].sel(state="delta").values
        )
    return block["poincare"].sel(state=state).values


def _map(ax, ds: xr.Dataset, state: str | None, *, alpha: float = 0.8) -> list[str]:
    scale, _ = _mesh_scale(ds)
    directions = (
        list(ds["direction"].values) if "direction" in ds.dims else [ds.attrs.get("direction", "independent")]
    )
    for direction in directions:
        block = ds.sel(direction=direction) if "direction" in ds.dims else ds
        points = _section(block, state) * scale  # (rpm, period)
        rpm = np.repeat(block["speed"].values[:, None], points.shape[1], axis=1)
        ax.plot(
            rpm.ravel(),
            points.ravel(),
            ".",
            ms=1.5,
            color=COLORS.get(str(direction), "k"),
            alpha=alpha,
            label=f"{direction} sweep" if len(directions) > 1 else None,
            rasterized=True,
        )
        bad = block["diverged"].values
        if bad.any():
            ax.plot(
                block["speed"].values[bad], np.zeros(bad.sum()), "x", color="tab:orange", label="diverged"
            )
    return directions


def _title(ds: xr.Dataset, what: str) -> str:
    unit = ds.attrs.get("load_unit", "1")
    load = f"{ds.attrs.get('load_parameter', 'load')} = {ds.attrs.get('load', '?')}" + (
        "" if unit == "1" else f" {unit}"
    )
    case = ds.attrs.get("case", "None")
    return f"{what}, {ds.attrs.get('model', '')} {load}" + ("" if case == "None" else f", case {case}")


def bifurcation_map(ds: xr.Dataset, path: Path, state: str | None = None) -> Path:
    """Poincaré points of `state` against speed; up and down sweeps in red and blue.

    Diverged speeds are marked with an orange cross at zero.

    Parameters
    ----------
    ds : xarray.Dataset
        A sweep (`modelgen.sweep`): one chain, or up and down chains side by side (a `direction`
        dimension, ``direction="both"``).
    path : path
        Where the PNG is written (its folder is created).
    state : str, optional
        The state whose Poincaré points are drawn (one of the model's `state_names`); None
        (default): the mesh deflection.

    Returns
    -------
    Path
        The written figure.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import tempfile, modelgen
    >>> from pathlib import Path
    >>> from modelgen.plots import bifurcation_map
    >>> spur = modelgen.load_model(model="spur")
    >>> ds = modelgen.sweep(spur, [0.8, 0.9, 1.3], 0.1, transient_periods=200, record_periods=4, workers=1)
    >>> png = bifurcation_map(ds, Path(tempfile.mkdtemp()) / "figures" / "map.png")
    >>> png.exists(), png.suffix, png.stat().st_size > 10_000
    (True, '.png', True)
    """
    fig, ax = plt.subplots(figsize=(9, 4.8))
    directions = _map(ax, ds, state)
    ax.set_xlabel(_speed_label(ds))
    ax.set_ylabel(f"Poincaré {state or 'mesh deflection'} ({_mesh_scale(ds)[1]})")
    ax.set_title(_title(ds, "Bifurcation map"))
    ax.grid(alpha=0.3)
    if len(directions) > 1 or ds["diverged"].values.any():
        ax.legend(markerscale=6, loc="best")
    fig.tight_layout()
    return save_figure(fig, path)


# colours of the dynamic-factor panel's sources: none is a level's (red, purple), the marks' (grey) or
# the unstable ticks' (black)
SOURCE_COLOURS = ("tab:blue", "tab:green", "tab:brown", "tab:cyan", "tab:olive", "tab:pink")
MARK_COLOUR = "0.45"


def _dynamic_factor_panel(bx, df, *, log: bool) -> None:
    """The unloading ratio DF by source against speed with its separation and back-side levels,
    unstable speeds ticked, and the rating dynamic factor (max / static mesh force) of all inputs."""
    floor = 1e-3
    others = iter(SOURCE_COLOURS * (1 + len(df.sources) // len(SOURCE_COLOURS)))
    for k, source in enumerate(df.sources):
        values = np.maximum(df.factor[k], floor) if log else df.factor[k]
        bx.plot(
            df.speeds,
            values,
            lw=1.6 if source == "all" else 0.9,
            color="k" if source == "all" else next(others),
            label="unloading ratio, all inputs" if source == "all" else f"{source} alone",
        )
        unstable = df.radius[k] >= 1.0
        if unstable.any():
            bx.plot(
                df.speeds[unstable],
                np.full(unstable.sum(), 1.5 * floor if log else 0.0),
                "|",
                color="k",
                label="linear system unstable" if k == 0 else None,
            )
    if getattr(df, "rating", None) is not None:
        bx.plot(
            df.speeds,
            df.rating[0],
            "--",
            color="k",
            lw=1.0,
            label="rating dynamic factor F_max / F_static (K_v), all inputs",
        )
    bx.axhline(df.separation_level, color="tab:red", ls="--", lw=1, label="teeth separate (DF = 1)")
    bx.axhline(
        df.backside_level,
        color="tab:purple",
        ls=":",
        lw=1,
        label=f"back-side contact (DF = {df.backside_level:.2f})",
    )
    if log:
        bx.set_yscale("log")
        top = max(float(np.nanmax(df.factor)), float(np.nanmax(df.rating)) if df.rating is not None else 0.0)
        bx.set_ylim(floor, max(10.0, 1.5 * top))
    bx.set_ylabel("unloading ratio DF, rating factor (1)")
    bx.legend(fontsize=7, ncol=3, loc="best")


def _speed_marks(axes, marks, lo: float, hi: float, label: str = "marked speeds") -> None:
    """Grey vertical lines at the marked speeds on every axis (one legend entry, `label`, on the
    first), their labels along the first's top, staggered downwards where neighbours would overlap."""
    inside = sorted((float(s), text) for s, text in marks if lo <= s <= hi)
    for a in axes:
        for k, (speed, _) in enumerate(inside):
            a.axvline(
                speed,
                color=MARK_COLOUR,
                lw=0.7,
                ls="-.",
                alpha=0.8,
                label=label if k == 0 and a is axes[0] else None,
            )
        a.grid(alpha=0.3)
    if not inside:
        return
    first = axes[0]
    width = first.get_window_extent().width or 1.0  # pixels
    gap = 11.0 * first.figure.dpi / 72.0 / width * (hi - lo)  # a rotated 6-pt label is about 8 pt wide
    last: list[float] = []  # the last label's speed on each row
    for speed, text in inside:
        row = next((r for r, s in enumerate(last) if speed - s >= gap), len(last))
        if row == len(last):
            last.append(speed)
        last[row] = speed
        first.annotate(
            text,
            (speed, 1.0),
            xycoords=("data", "axes fraction"),
            xytext=(0, -2 - 24 * row),
            textcoords="offset points",
            rotation=90,
            fontsize=6,
            color="0.25",
            va="top",
            ha="center",
            bbox=dict(boxstyle="square,pad=0.1", fc="white", ec="none", alpha=0.7),
        )


def map_with_dynamic_factor(
    ds: xr.Dataset,
    dynamic_factor,
    path: Path,
    *,
    state: str | None = None,
    marks: tuple[tuple[float, str], ...] = (),
) -> Path:
    """A bifurcation map with, beneath it on the same speed axis, the unloading ratio by source and
    the rating dynamic factor.

    The lower panel draws the unloading ratio's separation and back-side levels and ticks the speeds
    where the linear system is unstable: each band of impacts beside the source that unloads the mesh;
    the rating factor (max dynamic / static mesh force) is drawn dashed, to compare with a rating.

    Parameters
    ----------
    ds : xarray.Dataset
        A sweep (`modelgen.sweep`), as for `bifurcation_map`.
    dynamic_factor : DynamicFactorMap
        From `modelgen.analysis.dynamic_factor.dynamic_factor_map` over the sweep's speed range.
    path : path
        Where the PNG is written (its folder is created).
    state : str, optional
        The state whose Poincaré points are drawn; None (default): the mesh deflection.
    marks : sequence of (float, str)
        Speeds drawn as vertical lines on both panels, with their labels; those outside the
        sweep's speed range are left out.

    Returns
    -------
    Path
        The written figure.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import tempfile, modelgen
    >>> from pathlib import Path
    >>> from modelgen.analysis.dynamic_factor import dynamic_factor_map
    >>> from modelgen.plots import map_with_dynamic_factor
    >>> spur = modelgen.load_model(model="spur")
    >>> ds = modelgen.sweep(spur, [0.8, 0.9, 1.3], 0.1, transient_periods=200, record_periods=4, workers=1)
    >>> df = dynamic_factor_map(spur, ds["speed"].values, 0.1)
    >>> path = Path(tempfile.mkdtemp()) / "map-df.png"
    >>> png = map_with_dynamic_factor(ds, df, path, marks=((1.0, "resonance"),))
    >>> png == path, png.stat().st_size > 10_000
    (True, True)
    """
    fig, (ax, bx) = plt.subplots(2, 1, figsize=(10, 7.5), sharex=True, gridspec_kw={"height_ratios": [3, 2]})
    directions = _map(ax, ds, state)
    ax.set_ylabel(f"Poincaré {state or 'mesh deflection'} ({_mesh_scale(ds)[1]})")
    ax.set_title(_title(ds, "Bifurcation map") + ", with the linear unloading ratio and rating factor")
    lo, hi = float(ds["speed"].min()), float(ds["speed"].max())
    bx.set_xlim(lo, hi)
    fig.tight_layout()
    _speed_marks((ax, bx), marks, lo, hi)
    if len(directions) > 1 or marks:
        ax.legend(markerscale=6, loc="best", fontsize=8)
    _dynamic_factor_panel(bx, dynamic_factor, log=False)
    bx.set_xlabel(_speed_label(ds))
    fig.tight_layout()
    return save_figure(fig, path)


def continuation_map(
    ds: xr.Dataset,
    branches: list[tuple[np.ndarray, np.ndarray, np.ndarray, int]],
    bifurcations: list[tuple[str, float, float]],
    path: Path,
    state: str | None = None,
) -> Path:
    """The sweep's bifurcation map with the continued branches over it.

    Each branch is drawn stable solid and unstable dashed, coloured by its period; folds, period
    doublings, Neimark-Sacker points, branch points and corners are marked.

    Parameters
    ----------
    ds : xarray.Dataset
        A sweep (`modelgen.sweep`), drawn faintly beneath the branches.
    branches : list of (array, array, array, int)
        Per continued branch (`modelgen.continue_orbit`): its speeds (`Branch.rpm`), the mesh
        deflection at each orbit's n Poincaré points, shape (points, n)
        (`modelgen.continuation.section_deflections`), whether each orbit is stable
        (`Branch.stable`), and its period n.
    bifurcations : list of (str, float, float)
        (kind, speed, mesh deflection) of each point marked; kind one of 'fold',
        'period-doubling', 'neimark-sacker', 'branch-point', 'corner' (`Branch.bifurcations`).
    path : path
        Where the PNG is written (its folder is created).
    state : str, optional
        The sweep's state drawn; None (default): the mesh deflection, which the branches show.

    Returns
    -------
    Path
        The written figure.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import tempfile, modelgen
    >>> from pathlib import Path
    >>> from modelgen.continuation import section_deflections
    >>> from modelgen.plots import continuation_map
    >>> spur = modelgen.load_model(model="spur")  # its softening jump: the in-mesh branch folds back
    >>> ds = modelgen.sweep(spur, [0.8, 0.9, 1.0], 0.1, transient_periods=200, record_periods=4, workers=1)
    >>> start = modelgen.shoot(spur, 0.8, 0.1, ds["final_state"].values[0])
    >>> branch = modelgen.continue_orbit(spur, start, (0.7, 1.0))
    >>> drawn = [(branch.rpm, section_deflections(spur, branch, 0.1), branch.stable, branch.period)]
    >>> marks = [(b.kind, b.speed, b.state[0]) for b in branch.bifurcations]  # the spur's delta
    >>> sorted({kind for kind, _, _ in marks})
    ['fold']
    >>> png = continuation_map(ds, drawn, marks, Path(tempfile.mkdtemp()) / "continuation.png")
    >>> png.exists(), png.suffix, png.stat().st_size > 10_000
    (True, '.png', True)
    """
    scale, unit = _mesh_scale(ds)
    fig, ax = plt.subplots(figsize=(9, 5.2))
    _map(ax, ds, state, alpha=0.35)
    colours = {1: "k", 2: "tab:green", 4: "tab:purple"}
    for speed, deflection, stable, period in branches:
        runs = np.split(np.arange(len(speed)), np.nonzero(np.diff(stable.astype(int)))[0] + 1)
        for j in range(deflection.shape[1]):
            y = deflection[:, j] * scale
            for run in runs:
                idx = np.r_[run[0] - 1, run] if run[0] > 0 else run  # join to the previous run
                flag = bool(stable[run[0]])
                ax.plot(
                    speed[idx],
                    y[idx],
                    "-" if flag else "--",
                    color=colours.get(period, "tab:gray"),
                    lw=1.3,
                    label=f"period-{period} {'stable' if flag else 'unstable'}",
                )
    markers = {
        "fold": ("o", "tab:orange"),
        "period-doubling": ("s", "tab:purple"),
        "neimark-sacker": ("^", "tab:cyan"),
        "branch-point": ("D", "tab:brown"),
        "corner": ("v", "tab:red"),
    }
    for kind, speed, deflection in bifurcations:
        marker, colour = markers[kind]
        ax.plot([speed], [deflection * scale], marker, color=colour, ms=7, mfc="none", mew=1.6)
    for kind, (marker, colour) in markers.items():
        if any(b[0] == kind for b in bifurcations):
            ax.plot([], [], marker, color=colour, mfc="none", mew=1.6, label=kind)
    ax.set_xlabel(_speed_label(ds))
    ax.set_ylabel(f"Poincaré {state or 'mesh deflection'} ({unit})")
    ax.set_title(_title(ds, "Continuation over the sweep"))
    ax.grid(alpha=0.3)
    handles, labels = ax.get_legend_handles_labels()
    unique = dict(zip(labels, handles))
    ax.legend(unique.values(), unique.keys(), markerscale=1.5, loc="best", fontsize=8)
    fig.tight_layout()
    return save_figure(fig, path)


def stability_chart(chart, drive, path: Path) -> Path:
    """Spectral radius of the linear time-varying model over (speed, variation).

    The unstable region (radius > 1) is shaded, its boundary drawn where the grid has one.

    Parameters
    ----------
    chart : StabilityChart
        From `modelgen.analysis.floquet.parametric_chart`: `speeds`, `variation` and `radius`
        over (variation, speed).
    drive : mapping
        The model's `drive` (`model.drive`): its `speed_description` and `speed_unit` label the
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
    >>> from modelgen.analysis.floquet import parametric_chart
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
    unit = drive["speed_unit"]
    ax.set_xlabel(drive["speed_description"] + ("" if unit == "1" else f" ({unit})"))
    ax.set_ylabel("mesh-stiffness variation (1: the model's)")
    ax.set_title("Parametric instability (Floquet multipliers of the linear time-varying model)")
    fig.tight_layout()
    return save_figure(fig, path)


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

    The deflection is the series' mesh-deflection column, so that any model works (a reduced one
    has it as a state; one in full coordinates, such as the 8DOF drive, only as an output); its
    velocity is the state's where there is one, else the series' time derivative.

    Parameters
    ----------
    result : RunResult
        From `modelgen.run` with a `series_stride` (1: every step), so that it has a `series`.
    mesh_frequency : float
        The run's mesh frequency, `model.mesh_frequency(speed)` (Hz, or per unit time): the
        Poincaré sections and the spectrum's mesh orders.
    state_names : tuple of str
        The model's `state_names`: the series' columns before the mesh deflection.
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
        If the run has no series (it was run without `series_stride`).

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
    if result.series is None:
        raise ValueError("run_panels needs a run recorded with series_stride")
    n = len(state_names)
    scale, unit = (1e6, "µm") if mesh_unit == "m" else (1.0, mesh_unit)
    rate_unit = "m/s" if mesh_unit == "m" else f"{mesh_unit} per unit time"
    time_scale, time_unit = (1e3, "ms") if mesh_unit == "m" else (1.0, "time")
    delta = result.series[:, n] * scale
    velocity_name = f"{mesh_coordinate}_dot"
    if velocity_name in state_names:
        delta_dot = result.series[:, state_names.index(velocity_name)]
    else:
        delta_dot = np.gradient(result.series[:, n], result.series_dt)
    t = np.arange(len(delta)) * result.series_dt
    per_period = max(1, int(round(1.0 / (mesh_frequency * result.series_dt))))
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
    orders, amplitude = spectrum(delta, result.series_dt, mesh_frequency)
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


def campbell_diagram(
    found,
    crossings,
    drive,
    frequency_per_speed: float,
    speed_range,
    path: Path,
    *,
    orders: int,
    dynamic_factor=None,
    marks: tuple[tuple[float, str], ...] = (),
) -> Path:
    """The Campbell diagram: natural frequencies, mesh orders n f_m and their crossings.

    The natural frequencies' line width is by mesh participation, the crossings (direct,
    parametric, combination) are sized by weight, every mesh order a crossing has is drawn and
    labelled; below it, the unloading ratio by source with the separation and back-side levels and
    the rating dynamic factor; `marks` (speed, label) drawn grey on both, one legend entry, their
    labels staggered where they would overlap.

    Parameters
    ----------
    found : tuple of Mode
        From `modelgen.analysis.resonance.modes`.
    crossings : tuple of Crossing
        From `modelgen.analysis.resonance.campbell_crossings` over `speed_range`.
    drive : mapping
        The model's `drive` (`model.drive`): its `speed_description` and `speed_unit` label the
        axes.
    frequency_per_speed : float
        The mesh frequency per unit of speed (`model.frequency_per_speed`): the slope of the
        order lines.
    speed_range : (float, float)
        The speeds drawn, (low, high), in the model's unit.
    path : path
        Where the PNG is written (its folder is created).
    orders : int
        The mesh orders 1 .. `orders` drawn (the command line's: the highest crossing's order);
        never fewer than the highest order among `crossings`.
    dynamic_factor : DynamicFactorMap, optional
        From `modelgen.analysis.dynamic_factor.dynamic_factor_map` over `speed_range`, drawn in
        a panel beneath; None (default): the diagram alone.
    marks : sequence of (float, str)
        Speeds drawn as vertical lines on every panel, with their labels; those outside
        `speed_range` are left out.

    Returns
    -------
    Path
        The written figure.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import tempfile, modelgen, numpy as np
    >>> from pathlib import Path
    >>> from modelgen.analysis.dynamic_factor import dynamic_factor_map
    >>> from modelgen.analysis.resonance import campbell_crossings, modes
    >>> from modelgen.plots import campbell_diagram
    >>> spur = modelgen.load_model(model="spur")
    >>> found = modes(spur)
    >>> crossings = campbell_crossings(spur, (0.5, 2.5), found=found)
    >>> df = dynamic_factor_map(spur, np.linspace(0.5, 2.5, 21), 0.1)
    >>> png = campbell_diagram(found, crossings, spur.drive, spur.frequency_per_speed, (0.5, 2.5),
    ...                        Path(tempfile.mkdtemp()) / "campbell.png",
    ...                        orders=max(c.order for c in crossings), dynamic_factor=df,
    ...                        marks=((1.0, "resonance"),))
    >>> png.exists(), png.suffix, png.stat().st_size > 10_000
    (True, '.png', True)
    """
    lo, hi = speed_range
    rows = 2 if dynamic_factor is not None else 1
    fig, axes = plt.subplots(
        rows,
        1,
        figsize=(11, 8.5 if rows == 2 else 5.5),
        sharex=True,
        squeeze=False,
        gridspec_kw={"height_ratios": [3, 2][:rows]},
    )
    ax = axes[0, 0]
    unit = drive["speed_unit"]
    speed_label = drive["speed_description"] + ("" if unit == "1" else f" ({unit})")
    freq_unit = "Hz" if unit != "1" else "per unit time"
    per_speed = frequency_per_speed
    top = (
        max(max(c.frequency for c in crossings) if crossings else 0.0, max(m.frequency for m in found)) * 1.08
    )
    speeds = np.array([lo, hi])
    orders = max(int(orders), max((c.order for c in crossings), default=0))
    for n in range(1, orders + 1):
        ax.plot(speeds, n * per_speed * speeds, "-", color="0.55", lw=0.8)
        end = min(hi, top / (n * per_speed))
        # an order leaving through the top is named above the frame, clear of the speed labels inside
        at_top = end < hi
        ax.annotate(
            f"{n}×",
            (end, n * per_speed * end),
            fontsize=8,
            color="0.4",
            xytext=(0, 2) if at_top else (2, -8),
            textcoords="offset points",
            ha="center" if at_top else "left",
            va="bottom" if at_top else "baseline",
            annotation_clip=False,
        )
    label_gap = 0.035 * top  # two mode labels closer than this (about a line of 7-pt text) would overlap
    left_last = -np.inf
    for m in found:
        share = 0.0 if np.isnan(m.mesh_participation) else max(m.mesh_participation, 0.0)
        ax.axhline(m.frequency, color="tab:blue", lw=0.6 + 3.0 * share, alpha=0.35 + 0.65 * share)
        on_left = m.frequency - left_last >= label_gap  # else at the right end, clear of its neighbour
        left_last = m.frequency if on_left else left_last
        ax.annotate(
            f"mode {m.number}: {m.frequency:.4g} {freq_unit}, mesh {100 * share:.1f} %, ζ {100 * m.damping_ratio:.2f} %",
            (lo if on_left else hi, m.frequency),
            fontsize=7,
            color="tab:blue",
            xytext=(2, 2) if on_left else (-2, 2),
            textcoords="offset points",
            ha="left" if on_left else "right",
        )
    styles = {
        "direct": ("o", "tab:red"),
        "parametric": ("s", "tab:green"),
        "combination": ("D", "tab:purple"),
    }
    heaviest = max((c.weight for c in crossings), default=0.0) or 1.0
    for kind, (marker, color) in styles.items():
        chosen = [c for c in crossings if c.kind == kind]
        if chosen:
            ax.scatter(
                [c.speed for c in chosen],
                [c.frequency for c in chosen],
                s=[8 + 160 * c.weight / heaviest for c in chosen],
                marker=marker,
                facecolors="none",
                edgecolors=color,
                label=f"{kind} (n f_m = "
                + {"direct": "f_i", "parametric": "2 f_i", "combination": "f_i + f_j"}[kind]
                + ")",
            )
    ax.set_ylim(0, top)
    ax.set_ylabel(f"frequency ({freq_unit})")
    ax.set_title(
        f"Campbell diagram, mesh orders 1-{orders}: markers sized by mesh participation × harmonic content",
        pad=14,  # the names of the orders that leave through the top stand above the frame
    )
    axes[-1, 0].set_xlim(lo, hi)
    axes[-1, 0].set_xlabel(speed_label)
    fig.tight_layout()
    _speed_marks(list(axes[:, 0]), marks, lo, hi)
    ax.legend(loc="upper left", fontsize=8, bbox_to_anchor=(0.0, 0.80))
    if dynamic_factor is not None:
        _dynamic_factor_panel(axes[1, 0], dynamic_factor, log=True)
    fig.tight_layout()
    return save_figure(fig, path)
