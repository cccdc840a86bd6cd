"""Panels more than one figure draws on its axes: the dynamic factor by source beneath a map or a
Campbell diagram, and the marked speeds as labelled vertical lines."""

from __future__ import annotations

import numpy as np

# colours of the dynamic-factor panel's sources: none is a level's (red, purple), the marks' (grey) or
# the unstable ticks' (black)
SOURCE_COLOURS = ("tab:blue", "tab:green", "tab:brown", "tab:cyan", "tab:olive", "tab:pink")
MARK_COLOUR = "0.45"
# the meshes' colours (several meshes' panel): tab10 without the levels' red and purple and the grey
MESH_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:brown", "tab:pink", "tab:olive", "tab:cyan")


def dynamic_factor_panel(bx, df, *, log: bool) -> None:
    """The unloading ratio DF by source against speed with its separation and back-side levels,
    unstable speeds ticked, and the rating dynamic factor (max / static mesh force) of all inputs.

    Parameters
    ----------
    bx : matplotlib.axes.Axes
        The axes drawn on.
    df : DynamicFactorMap
        From `modelgen.analysis.dynamic_factor.dynamic_factor_map`: `speeds`, shape (speeds,);
        `factor`, `radius` and `rating`, shape (sources, speeds).
    log : bool
        A logarithmic DF axis (floored at 1e-3), as beneath the Campbell diagram.
    """
    floor = 1e-3
    if len(getattr(df, "meshes", ())) > 1:
        _meshes_lines(bx, df, log=log, floor=floor)
        return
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
        _unstable_ticks(
            bx, df.speeds, df.radius[k] >= 1.0, log, floor, "linear system unstable" if k == 0 else None
        )
    if getattr(df, "rating", None) is not None:
        _rating_line(bx, df.speeds, df.rating[0], "all inputs")
    top = max(float(np.nanmax(df.factor)), float(np.nanmax(df.rating)) if df.rating is not None else 0.0)
    _levels(bx, df.separation_level, df.backside_level, f"DF = {df.backside_level:.2f}", top, log, floor)


def _meshes_lines(bx, df, *, log: bool, floor: float) -> None:
    """Several meshes: each mesh's unloading ratio of all inputs, the largest rating factor over the
    meshes, unstable speeds ticked, separation and the lowest back-side level of the meshes."""
    k = df.sources.index("all") if "all" in df.sources else 0
    for i, mesh in enumerate(df.meshes):  # a colour each, then the colours again dash-dotted
        values = df.mesh_factor[i, k]
        bx.plot(
            df.speeds,
            np.maximum(values, floor) if log else values,
            ls="-" if i < len(MESH_COLOURS) else "-.",
            lw=0.9,
            color=MESH_COLOURS[i % len(MESH_COLOURS)],
            label=f"unloading ratio, {mesh}",
        )
    _unstable_ticks(bx, df.speeds, df.radius[k] >= 1.0, log, floor, "linear system unstable")
    rating = np.nanmax(df.mesh_rating[:, k], axis=0)
    _rating_line(bx, df.speeds, rating, "largest over the meshes")
    backside = min(df.of_mesh(i).backside_level for i in range(len(df.meshes)))
    top = max(float(np.nanmax(df.mesh_factor[:, k])), float(np.nanmax(rating)))
    _levels(bx, df.separation_level, backside, f"DF = {backside:.2f}, lowest mesh", top, log, floor)


def _unstable_ticks(bx, speeds, unstable, log: bool, floor: float, label: str | None) -> None:
    if unstable.any():
        bx.plot(
            speeds[unstable],
            np.full(unstable.sum(), 1.5 * floor if log else 0.0),
            "|",
            color="k",
            label=label,
        )


def _rating_line(bx, speeds, rating, whose: str) -> None:
    bx.plot(
        speeds,
        rating,
        "--",
        color="k",
        lw=1.0,
        label=f"rating dynamic factor F_max / F_static (K_v), {whose}",
    )


def _levels(
    bx, separation: float, backside: float, backside_text: str, top: float, log: bool, floor: float
) -> None:
    """The separation and back-side levels, the axis's scale and limits, its label and legend."""
    bx.axhline(separation, color="tab:red", ls="--", lw=1, label="teeth separate (DF = 1)")
    bx.axhline(backside, color="tab:purple", ls=":", lw=1, label=f"back-side contact ({backside_text})")
    if log:
        bx.set_yscale("log")
        bx.set_ylim(floor, max(10.0, 1.5 * top))
    bx.set_ylabel("unloading ratio DF, rating factor (1)")
    bx.legend(fontsize=7, ncol=3, loc="best")


def speed_marks(axes, marks, lo: float, hi: float, label: str = "marked speeds") -> None:
    """Grey vertical lines at the marked speeds on every axis (one legend entry, `label`, on the
    first), their labels along the first's top, staggered downwards where neighbours would overlap.

    Parameters
    ----------
    axes : sequence of matplotlib.axes.Axes
        The axes, sharing the speed axis; the labels go along the first's top.
    marks : sequence of (float, str)
        (speed, label) pairs; those outside [lo, hi] are left out.
    lo, hi : float
        The speed axis's limits.
    label : str
        The marks' one legend entry.
    """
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
