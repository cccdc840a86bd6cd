"""The Campbell diagram: the natural frequencies, the mesh orders n f_m and their crossings, over the
dynamic factor by source. Thin layer: modes and crossings in, PNG out."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import matplotlib.pyplot as plt
import numpy as np

from modelgen.plots.figure_tools import save_figure
from modelgen.plots.panels import dynamic_factor_panel, speed_marks

if TYPE_CHECKING:  # annotations only
    from modelgen.runtime.drive import Drive


def campbell_diagram(
    found,
    crossings,
    drive: Drive,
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
    drive : Drive
        The model's `drive` (`model.drive`): its `speed_axis_label()` and `speed_unit` label the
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
    speed_label = drive.speed_axis_label()
    freq_unit = "Hz" if drive.speed_unit != "1" else "per unit time"
    per_speed = frequency_per_speed
    top = (
        max(max(c.frequency for c in crossings) if crossings else 0.0, max(m.frequency for m in found)) * 1.08
    )
    orders = max(int(orders), max((c.order for c in crossings), default=0))
    _order_lines(ax, orders, per_speed, (lo, hi), top)
    _mode_lines(ax, found, (lo, hi), top, freq_unit)
    _crossing_markers(ax, crossings)
    ax.set_ylim(0, top)
    ax.set_ylabel(f"frequency ({freq_unit})")
    ax.set_title(
        f"Campbell diagram, mesh orders 1-{orders}: markers sized by mesh participation × harmonic content",
        pad=14,  # the names of the orders that leave through the top stand above the frame
    )
    axes[-1, 0].set_xlim(lo, hi)
    axes[-1, 0].set_xlabel(speed_label)
    fig.tight_layout()
    speed_marks(list(axes[:, 0]), marks, lo, hi)
    if ax.get_legend_handles_labels()[0]:  # a range without crossings or marks has nothing to name
        ax.legend(loc="upper left", fontsize=8, bbox_to_anchor=(0.0, 0.80))
    if dynamic_factor is not None:
        dynamic_factor_panel(axes[1, 0], dynamic_factor, log=True)
    fig.tight_layout()
    return save_figure(fig, path)


def _order_lines(ax, orders: int, per_speed: float, speed_range: tuple[float, float], top: float) -> None:
    """The mesh orders n f_m, n = 1 .. orders, each named at its end (above the frame if it
    leaves through the top)."""
    lo, hi = speed_range
    speeds = np.array([lo, hi])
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


def _mode_lines(ax, found, speed_range: tuple[float, float], top: float, freq_unit: str) -> None:
    """The natural frequencies, wide by mesh participation; a repeated frequency (a planetary set's
    translational pair) labelled once with its modes' numbers, each label on the left, else on the
    right, where the label below would be too close; one that fits neither is left out and named in
    a note (`modelgen modes` lists every mode)."""
    lo, hi = speed_range
    label_gap = 0.035 * top  # two mode labels closer than this (about a line of 7-pt text) would overlap
    last = {"left": -np.inf, "right": -np.inf}
    left_out = []
    for group in _repeated(found):
        for m in group:
            share = _share(m)
            ax.axhline(m.frequency, color="tab:blue", lw=0.6 + 3.0 * share, alpha=0.35 + 0.65 * share)
        m = group[0]
        side = next((s for s in ("left", "right") if m.frequency - last[s] >= label_gap), None)
        if side is None:
            left_out += [g.number for g in group]
            continue
        last[side] = m.frequency
        share = _share(m)
        numbers = ", ".join(str(g.number) for g in group)
        what = (
            "rigid body (a free rotation)"
            if m.frequency == 0
            else f"mesh {100 * share:.1f} %, ζ {100 * m.damping_ratio:.2f} %"
        )
        ax.annotate(
            f"mode{'s' if len(group) > 1 else ''} {numbers}: {m.frequency:.4g} {freq_unit}, {what}",
            (lo if side == "left" else hi, m.frequency),
            fontsize=7,
            color="tab:blue",
            xytext=(2, 2) if side == "left" else (-2, 2),
            textcoords="offset points",
            ha="left" if side == "left" else "right",
        )
    if left_out:
        ax.annotate(
            f"(modes {', '.join(map(str, left_out))}: not labelled, too close to others; `modelgen modes` lists them)",
            (0.99, 0.01),
            xycoords="axes fraction",
            fontsize=6,
            color="tab:blue",
            ha="right",
            va="bottom",
        )


def _share(mode) -> float:
    """A mode's mesh participation, 0 where it has none (a rigid-body mode) or it is negative."""
    return 0.0 if np.isnan(mode.mesh_participation) else max(mode.mesh_participation, 0.0)


def _repeated(found) -> list[list]:
    """The modes in groups of one frequency (equal to 1e-6: a repeated eigenvalue), in order."""
    groups: list[list] = []
    for m in found:
        if groups and abs(m.frequency - groups[-1][0].frequency) <= 1e-6 * max(abs(m.frequency), 1e-300):
            groups[-1].append(m)
        else:
            groups.append([m])
    return groups


def _crossing_markers(ax, crossings) -> None:
    """The crossings by kind (direct, parametric, combination), sized by weight."""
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
