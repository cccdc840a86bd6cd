"""Figures: the bifurcation map of a sweep (the paper's Figs 6-7, 15) and the panels of one run
(time series, phase portrait with Poincaré points, spectrum in mesh orders: Fig 14). Thin layer:
arrays in, PNG out."""

from __future__ import annotations

import io
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from modelgen.analysis.spectra import spectrum  # noqa: E402
from modelgen.fileio import write_atomic  # noqa: E402
from modelgen.simulate import RunResult  # noqa: E402

COLORS = {"up": "tab:red", "down": "tab:blue", "independent": "k"}


def save_figure(fig, path: Path) -> Path:
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=130)
    plt.close(fig)
    write_atomic(Path(path), buffer.getvalue())
    return Path(path)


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


def on_tooth(radius: np.ndarray, height: np.ndarray, design) -> np.ndarray:
    """Where points lie on the face-gear tooth's surface: within the face width and below the top land."""
    return (
        (radius >= design.inner_radius) & (radius <= design.outer_radius) & (height <= design.face_top + 1e-9)
    )


def _masked(values: np.ndarray, keep: np.ndarray) -> np.ndarray:
    return np.where(keep, values, np.nan)  # a gap in the drawn line where the point leaves the tooth


def contact_path(result, path: Path) -> Path:
    """The paper's Fig 3a: contact points on the face-gear tooth (radius against height).

    They are drawn only where they lie on the tooth (`on_tooth`), with the face width's ends and
    the top land marked: contact lines for line contact (the standard drive), the path and its
    active part for point contact (the modified drive).

    Parameters
    ----------
    result : TCAResult
        From `modelgen.geometry.tca.tooth_contact_analysis` of a design
        (`modelgen.geometry.limits.checked_design`).
    path : path
        Where the PNG is written (its folder is created).

    Returns
    -------
    Path
        The written figure.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import tempfile
    >>> from pathlib import Path
    >>> from modelgen.geometry.limits import checked_design
    >>> from modelgen.geometry.tca import tooth_contact_analysis
    >>> from modelgen.parameter_sets import find
    >>> from modelgen.plots import contact_path
    >>> values = dict(find("facegear").resolve(None, None).values)  # the face gear's parameter file
    >>> result = tooth_contact_analysis(checked_design(values, modified=True))
    >>> result.contact
    'point'
    >>> png = contact_path(result, Path(tempfile.mkdtemp()) / "fig3a-contact.png")
    >>> png.exists(), png.suffix, png.stat().st_size > 10_000
    (True, '.png', True)
    """
    fig, ax = plt.subplots(figsize=(7, 4.5))
    d = result.design
    ax.axvspan(d.inner_radius, d.outer_radius, color="0.93", label="face width")
    for r in (d.inner_radius, d.outer_radius):
        ax.axvline(r, color="k", lw=0.8, ls=":")
    active = result.in_active()
    points = np.array([p.face_point for p in result.points])
    radius = np.hypot(points[:, 0], points[:, 1])
    if result.contact == "line":
        for line in result.lines[:: max(1, len(result.lines) // 12)]:
            r_line = np.hypot(line[:, 0], line[:, 1])
            keep = on_tooth(r_line, line[:, 2], d)
            ax.plot(_masked(r_line, keep), _masked(line[:, 2], keep), "r-", lw=1)
        ax.plot([], [], "r-", label="contact lines (standard drive)")
    else:
        keep = on_tooth(radius, points[:, 2], d)
        ax.plot(
            _masked(radius, keep),
            _masked(points[:, 2], keep),
            "-",
            color="0.6",
            lw=1,
            label="path (all pairs' range)",
        )
        ax.plot(
            _masked(radius, keep & active),
            _masked(points[:, 2], keep & active),
            "b.-",
            label="active contact (modified drive)",
        )
    ax.axhline(d.face_top, color="k", lw=0.8, ls="--", label="top land")
    ax.plot([], [], ":", color="k", lw=0.8, label="ends of the face width")
    ax.set_xlabel("face-gear radius (mm)")
    ax.set_ylabel("height z_2 (mm)")
    ax.set_title(f"Contact on the face-gear tooth ({result.contact} contact)")
    ax.legend(loc="best", fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return save_figure(fig, path)


def arm_of_meshing_force(result, fit, path: Path) -> Path:
    """The paper's Fig 3b: the arm against pinion rotation, and its fitted series over a cycle.

    Parameters
    ----------
    result : TCAResult
        From `modelgen.geometry.tca.tooth_contact_analysis`: the arm over the whole range and the
        active pair's part (left panel).
    fit : ArmFit or None
        From `modelgen.geometry.arm.fit_arm` of the result (point contact): the arm over one mesh
        cycle and its series (right panel, left empty for None).
    path : path
        Where the PNG is written (its folder is created).

    Returns
    -------
    Path
        The written figure.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import tempfile
    >>> from pathlib import Path
    >>> from modelgen.geometry.arm import fit_arm
    >>> from modelgen.geometry.limits import checked_design
    >>> from modelgen.geometry.tca import tooth_contact_analysis
    >>> from modelgen.parameter_sets import find
    >>> from modelgen.plots import arm_of_meshing_force
    >>> params = find("facegear").resolve(None, None)  # the face gear's parameter file
    >>> result = tooth_contact_analysis(checked_design(dict(params.values), modified=True))
    >>> fit = fit_arm(result, params["contact_ratio"], params["arm_harmonics"])
    >>> png = arm_of_meshing_force(result, fit, Path(tempfile.mkdtemp()) / "fig3b-arm.png")
    >>> png.exists(), png.suffix, png.stat().st_size > 10_000
    (True, '.png', True)
    """
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
    active = result.in_active()
    axes[0].plot(np.degrees(result.phi_1), result.arm, "-", color="0.6", lw=1, label="TCA, whole range")
    axes[0].plot(np.degrees(result.phi_1[active]), result.arm[active], "b-", lw=2, label="active pair")
    axes[0].set_xlabel("pinion rotation (deg)")
    axes[0].set_ylabel("arm r_m (mm)")
    axes[0].legend(loc="best")
    if fit is not None:
        axes[1].plot(fit.theta / (2 * np.pi), fit.arm, "b-", lw=2, label="TCA, one mesh cycle")
        axes[1].plot(
            fit.theta / (2 * np.pi),
            fit.series(fit.theta),
            "k--",
            label=f"{fit.series.harmonics}-term series (max err {100 * fit.max_error:.1f} %)",
        )
        axes[1].set_xlabel("mesh phase (periods)")
        axes[1].set_ylabel("arm r_m (mm)")
        axes[1].legend(loc="best")
    for ax in axes:
        ax.grid(alpha=0.3)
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


def basin_map(ds: xr.Dataset, path: Path) -> Path:
    """Basins of attraction over a grid of two state coordinates, coloured by the attractor reached.

    Each initial state is coloured by the attractor it reaches (white where it diverged), with the
    periodic attractors' Poincaré points projected on the plane (the paper's Fig 14 coexisting
    solutions, with their basins).

    Parameters
    ----------
    ds : xarray.Dataset
        From `modelgen.basins` with a `grid` over two state coordinates.
    path : path
        Where the PNG is written (its folder is created).

    Returns
    -------
    Path
        The written figure.

    Raises
    ------
    ValueError
        If the basins are not over a grid of two state coordinates.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import tempfile, modelgen
    >>> from pathlib import Path
    >>> from modelgen.plots import basin_map
    >>> spur = modelgen.load_model(model="spur")  # in its jump window: in mesh, or losing contact
    >>> ds = modelgen.basins(spur, 0.85, 0.1, grid={"delta": (-2.0, 3.0, 6), "delta_dot": (-1.5, 1.5, 6)},
    ...                      record_periods=16, workers=1)
    >>> png = basin_map(ds, Path(tempfile.mkdtemp()) / "basins.png")
    >>> png.exists(), png.suffix, png.stat().st_size > 10_000
    (True, '.png', True)
    """
    fig, _ = _basin_figure(ds)
    return save_figure(fig, path)


def _state_unit(ds: xr.Dataset, name: str) -> str:
    """The unit of state `name` as an axis label shows it ('nondimensional' for 1)."""
    if "state_unit" in ds.coords:
        unit = str(ds["state_unit"].values[list(ds["state"].values).index(name)])
    else:  # a Dataset written before the states' units were stored: its axis's own attribute
        unit = str(ds[name].attrs.get("units", "unit not recorded"))
    return "nondimensional" if unit == "1" else unit


def _basin_figure(ds: xr.Dataset):
    """basin_map's figure and axes: the axes span the grid's cells (each initial state's cell),
    whatever the markers; Poincaré points outside the grid are drawn at its edge, hollow."""
    from modelgen.analysis.motion import motion_name
    from modelgen.units import setting

    axes = [d for d in ds["basin"].dims]
    if len(axes) != 2:
        raise ValueError("basin_map draws a grid over two state coordinates")
    x, y = axes  # the grid's first axis across, its second up
    count = ds.sizes["attractor"]
    colours = plt.get_cmap("tab10")
    fig, ax = plt.subplots(figsize=(9.5, 5.2), layout="constrained")
    labels = ds["basin"].values.astype(float)
    labels[labels < 0] = np.nan
    cmap = matplotlib.colors.ListedColormap([colours(k % 10) for k in range(max(count, 1))])
    ax.pcolormesh(
        ds[x].values,
        ds[y].values,
        labels.T,
        cmap=cmap,
        vmin=-0.5,
        vmax=max(count, 1) - 0.5,
        shading="nearest",
        rasterized=True,
    )
    unsettled = ds["basin"].values == -2
    if unsettled.any():
        ax.pcolormesh(
            ds[x].values,
            ds[y].values,
            np.where(unsettled, 1.0, np.nan).T,
            cmap=matplotlib.colors.ListedColormap(["#bbbbbb"]),
            shading="nearest",
            rasterized=True,
        )
    limits = [grid_extent(ds[x].values), grid_extent(ds[y].values)]
    names = list(ds["state"].values)
    outside = False
    for a in range(count):
        kind, period, share = (
            str(ds["kind"].values[a]),
            int(ds["period"].values[a]),
            float(ds["share"].values[a]),
        )
        text = f"{motion_name(kind, period or None)}, {100 * share:.0f} % of the states"
        points = ds["points"].values[a][:, [names.index(x), names.index(y)]]
        points = points[np.all(np.isfinite(points), axis=1)]
        inside = np.all(
            [(points[:, k] >= lo) & (points[:, k] <= hi) for k, (lo, hi) in enumerate(limits)], axis=0
        )
        ax.plot(points[inside, 0], points[inside, 1], "x", color="black", ms=8, mew=2)
        if not inside.all():
            outside = True
            edge = np.clip(points[~inside], [lo for lo, _ in limits], [hi for _, hi in limits])
            ax.plot(edge[:, 0], edge[:, 1], "o", color="black", mfc="none", ms=8, mew=1.5, clip_on=False)
        ax.plot([], [], "s", color=colours(a % 10), ms=10, label=f"attractor {a}: {text}")
    if np.isnan(labels).any() and (ds["basin"].values == -1).any():
        ax.plot([], [], "s", color="white", mec="grey", ms=10, label="diverged")
    if unsettled.any():
        ax.plot([], [], "s", color="#bbbbbb", ms=10, label="not settled at the longest transient")
    ax.plot([], [], "x", color="black", label="its Poincare points")
    if outside:
        ax.plot([], [], "o", color="black", mfc="none", label="Poincare point outside the grid (at its edge)")
    ax.set_xlim(*limits[0])
    ax.set_ylim(*limits[1])
    ax.set_xlabel(f"{x} at t = 0 ({_state_unit(ds, x)})")
    ax.set_ylabel(f"{y} at t = 0 ({_state_unit(ds, y)})")
    case = ds.attrs.get("case", "None")
    speed = setting(
        str(ds.attrs.get("speed_parameter")), ds.attrs.get("speed"), str(ds.attrs.get("speed_unit"))
    )
    load = setting(str(ds.attrs.get("load_parameter")), ds.attrs.get("load"), str(ds.attrs.get("load_unit")))
    ax.set_title(
        f"basins of attraction, {ds.attrs.get('model')} at {speed}, {load}"
        + ("" if case == "None" else f", case {case}"),
        fontsize=9,
    )
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0), framealpha=0.85)
    return fig, ax


def grid_extent(values: np.ndarray) -> tuple[float, float]:
    """The span of a grid axis's cells (each value at the centre of its cell, as pcolormesh draws
    them with shading='nearest')."""
    values = np.asarray(values, dtype=float)
    if len(values) < 2:
        return float(values[0]) - 0.5, float(values[0]) + 0.5
    return (
        float(values[0] - (values[1] - values[0]) / 2),
        float(values[-1] + (values[-1] - values[-2]) / 2),
    )


REGIMES = ("period-1", "period-n (n > 1)", "transient", "quasi-periodic", "chaotic", "diverged")


def regime_labels(motion: np.ndarray, period: np.ndarray) -> np.ndarray:
    """Each cell's index in REGIMES, from its motion name ('period-1', 'period-2', ...; the internal
    'period-n' with its period in a chart written before the names, too)."""
    from modelgen.analysis.motion import motion_name

    names = np.array([motion_name(str(k), int(p)) for k, p in zip(np.ravel(motion), np.ravel(period))])
    label = np.where(np.char.startswith(names, "period-"), np.where(names == "period-1", 0, 1), 0)
    for k, name in enumerate(REGIMES[2:], start=2):
        label = np.where(names == name, k, label)  # the last four are the motion classes' own names
    return label.reshape(np.shape(motion))


def regime_map(ds: xr.Dataset, path: Path) -> Path:
    """The (speed, load) plane coloured by the motion class, with the impact boundaries drawn.

    The boundaries are where the teeth first separate (single-sided impact) and where the back side
    is hit (double-sided), drawn where the grid has more than one speed and load.

    Parameters
    ----------
    ds : xarray.Dataset
        From `modelgen.regime_chart`: `motion`, `period` and `impact` over (load_value, speed).
    path : path
        Where the PNG is written (its folder is created).

    Returns
    -------
    Path
        The written figure.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import tempfile, modelgen
    >>> from pathlib import Path
    >>> from modelgen.plots import regime_map
    >>> spur = modelgen.load_model(model="spur")
    >>> ds = modelgen.regime_chart(spur, [0.5, 0.9, 1.3], [0.05, 0.1], record_periods=16, workers=1)
    >>> png = regime_map(ds, Path(tempfile.mkdtemp()) / "regimes.png")
    >>> png.exists(), png.suffix, png.stat().st_size > 10_000
    (True, '.png', True)
    """
    label = regime_labels(ds["motion"].values, ds["period"].values)
    colours = ["#d9e6f2", "#6a9fd4", "#f2d16b", "#7fbf7f", "#c0392b", "#444444"]
    fig, ax = plt.subplots(figsize=(8, 4.8), layout="constrained")
    speeds, loads = ds["speed"].values, ds["load_value"].values
    ax.pcolormesh(
        speeds,
        loads,
        label,
        cmap=matplotlib.colors.ListedColormap(colours),
        vmin=-0.5,
        vmax=len(REGIMES) - 0.5,
        shading="nearest",
        rasterized=True,
    )
    impact = np.select(
        [ds["impact"].values == "double-sided impact", ds["impact"].values == "single-sided impact"],
        [2.0, 1.0],
        0.0,
    )
    if len(speeds) > 1 and len(loads) > 1 and impact.min() < impact.max():
        ax.contour(  # its legend entries are the two proxy lines below
            speeds,
            loads,
            impact,
            levels=[0.5, 1.5],
            colors=["black", "black"],
            linestyles=["--", "-"],
            linewidths=1.2,
        )
    for k, name in enumerate(REGIMES):
        if (label == k).any():
            ax.plot([], [], "s", color=colours[k], ms=10, label=name)
    ax.plot([], [], "--", color="black", label="edge of tooth separation (single-sided impact)")
    ax.plot([], [], "-", color="black", label="edge of back-side contact (double-sided impact)")
    unit = ds.attrs.get("speed_unit", "")
    ax.set_xlabel(f"{ds['speed'].attrs.get('long_name', 'speed')}" + ("" if unit == "1" else f" ({unit})"))
    load_unit = ds.attrs.get("load_unit", "")
    ax.set_ylabel(
        f"{ds.attrs.get('load_parameter', 'load')}" + ("" if load_unit == "1" else f" ({load_unit})")
    )
    case = ds.attrs.get("case", "None")
    ax.set_title(
        f"motion regimes, {ds.attrs.get('model')}, {ds.attrs.get('direction')} chains"
        + ("" if case == "None" else f", case {case}"),
        fontsize=9,
    )
    ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.0, 0.5))
    return save_figure(fig, path)
