"""Figures over a grid of initial states or parameters: the basins of attraction and the regime
map (period-1, period-n, ... in each cell). Thin layer: a Dataset in, PNG out."""

from __future__ import annotations

from pathlib import Path

import matplotlib
import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from modelgen.plots.figure_tools import save_figure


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
    them with shading='nearest').

    Parameters
    ----------
    values : array_like, shape (n,)
        The axis's values, ascending or descending, n >= 1 (a single value spans a cell of 1).

    Returns
    -------
    (float, float)
        The outer edges of the first and the last cell.
    """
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
    'period-n' with its period in a chart written before the names, too).

    Parameters
    ----------
    motion : array_like of str, shape (loads, speeds)
        Each cell's motion class (a regime chart's `motion`); any shape.
    period : array_like of int, shape (loads, speeds)
        Each cell's period (a regime chart's `period`), the shape of `motion`.

    Returns
    -------
    numpy.ndarray of int, shape (loads, speeds)
        Each cell's index in REGIMES, the shape of `motion`.
    """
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
