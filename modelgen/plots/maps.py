"""The bifurcation map of a sweep (the paper's Figs 6-7, 15): Poincaré points against speed, alone,
over the dynamic factor, or beneath continued branches. Thin layer: a Dataset in, PNG out."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from modelgen.plots.figure_tools import save_figure
from modelgen.plots.panels import dynamic_factor_panel, speed_marks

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
    speed_marks((ax, bx), marks, lo, hi)
    if len(directions) > 1 or marks:
        ax.legend(markerscale=6, loc="best", fontsize=8)
    dynamic_factor_panel(bx, dynamic_factor, log=False)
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
        (`modelgen.orbits.continuation.section_deflections`), whether each orbit is stable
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
    >>> from modelgen.orbits.continuation import section_deflections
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
