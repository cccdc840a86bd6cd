"""Where a sweep's motion changes: period doublings, chaotic speeds, jump windows, first impacts.

Motion classes (or a sweep's Dataset) in, speeds out. `modelgen reproduce` and `modelgen calibrate`
both ask these questions of the up and down sweeps, so they are answered once, here; whether a
speed is "at the paper's" is `near`, with the tolerance the caller gives.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import xarray as xr

from modelgen.analysis.impacts import impact_class
from modelgen.analysis.jumps import JumpWindow
from modelgen.analysis.motion import Motion, classify_motion
from modelgen.drive_names import drive_aliases

DIRECTIONS = ("up", "down")


@dataclass(frozen=True)
class PeriodDoubling:
    """A speed where the motion goes from period n at the speed before to period 2n."""

    speed: float
    from_period: int
    to_period: int

    @property
    def rpm(self):
        """`speed` under the face gear's name (modelgen.drive_names)."""
        return self.speed

    @property
    def text(self) -> str:
        return f"P{self.from_period} -> P{self.to_period}"


def motion_classes(ds: xr.Dataset) -> list[Motion]:
    """The motion class of every speed of a one-direction sweep, from its Poincaré points.

    Parameters
    ----------
    ds : Dataset
        A sweep (one direction: `ds.sel(direction="up")` of a "both" sweep).

    Returns
    -------
    list of Motion
        In the sweep's speed order (`classify_motion` of each speed's Poincaré points).

    Examples
    --------
    >>> import modelgen
    >>> from modelgen.analysis import motion_classes
    >>> spur = modelgen.load_model(model="spur")
    >>> ds = modelgen.sweep(spur, [0.5, 1.2], 0.1, record_periods=8, workers=1)
    >>> from modelgen.analysis.motion import motion_name
    >>> [motion_name(m) for m in motion_classes(ds)]  # a Motion's kind is 'period-n', with its period
    ['period-1', 'period-1']
    """
    return [classify_motion(ds["poincare"].isel(speed=k).values) for k in range(ds.sizes["speed"])]


def up_down_classes(ds: xr.Dataset) -> dict[str, list[Motion]]:
    """direction ("up", "down") -> the motion class of every speed, of a sweep with direction="both".

    Parameters
    ----------
    ds : Dataset
        A sweep with direction="both" (its `direction` dimension holds "up" and "down").

    Returns
    -------
    dict of str to list of Motion
        "up" and "down" -> `motion_classes` of that direction, in the sweep's speed order.

    Examples
    --------
    >>> import modelgen, numpy as np
    >>> from modelgen.analysis import up_down_classes
    >>> spur = modelgen.load_model(model="spur")
    >>> ds = modelgen.sweep(spur, np.linspace(0.6, 1.1, 51), 0.1, direction="both",
    ...                     transient_periods=300, record_periods=16, workers=1)
    >>> classes = up_down_classes(ds)
    >>> sorted(classes), len(classes["up"]), len(classes["down"])
    (['down', 'up'], 51, 51)
    >>> from modelgen.analysis.motion import motion_name
    >>> {motion_name(m) for m in classes["up"] + classes["down"]}  # both branches of the jump
    {'period-1'}
    """
    return {d: motion_classes(ds.sel(direction=d)) for d in DIRECTIONS}


@drive_aliases
def period_doublings(speed: Sequence[float], motions: Sequence[Motion]) -> list[PeriodDoubling]:
    """P_n -> P_2n between neighbouring speeds, in the order of `speed` (the sweep's order).

    Parameters
    ----------
    speed : sequence of float
        The speeds, in the sweep's order (`rpm=` is an alias).
    motions : sequence of Motion
        Their motion classes (`motion_classes`).

    Returns
    -------
    list of PeriodDoubling
        The speed where period n became 2n, and n and 2n.

    Examples
    --------
    >>> from modelgen.analysis import classify_motion, period_doublings
    >>> motions = [classify_motion(x * 8) for x in ([1.0], [1.0, 2.0], [1.0, 2.0])]
    >>> period_doublings([1.0, 2.0, 3.0], motions)
    [PeriodDoubling(speed=2.0, from_period=1, to_period=2)]
    """
    periods = [m.period if m.kind == "period-n" else None for m in motions]
    return [
        PeriodDoubling(float(speed[k]), periods[k - 1], periods[k])
        for k in range(1, len(periods))
        if periods[k - 1] and periods[k] and periods[k] == 2 * periods[k - 1]
    ]


def chaotic_indices(motions: Sequence[Motion]) -> list[int]:
    """Positions of the speeds classified chaotic."""
    return [k for k, m in enumerate(motions) if m.kind == "chaotic"]


@drive_aliases
def chaotic_speeds(speed: Sequence[float], motions: Sequence[Motion]) -> list[float]:
    """The speeds classified chaotic.

    Parameters
    ----------
    speed : sequence of float
        The speeds, in the sweep's order (`rpm=` is an alias).
    motions : sequence of Motion
        Their motion classes (`motion_classes`).

    Returns
    -------
    list of float
        The speeds whose motion is "chaotic", in the order of `speed`.

    Examples
    --------
    >>> import modelgen, numpy as np
    >>> from modelgen.analysis import chaotic_speeds, classify_motion, up_down_classes
    >>> spur = modelgen.load_model(model="spur")
    >>> ds = modelgen.sweep(spur, np.linspace(0.6, 1.1, 51), 0.1, direction="both",
    ...                     transient_periods=300, record_periods=16, workers=1)
    >>> chaotic_speeds(ds["speed"].values, up_down_classes(ds)["down"])  # period 1 throughout
    []
    >>> x = [0.3]  # the logistic map at r = 4 is chaotic
    >>> for _ in range(299):
    ...     x.append(4 * x[-1] * (1 - x[-1]))
    >>> regular, chaos = classify_motion(np.ones(300)), classify_motion(np.array(x))
    >>> chaotic_speeds([0.6, 0.7, 0.8, 0.9, 1.0], [regular, chaos, chaos, regular, chaos])
    [0.7, 0.8, 1.0]
    """
    return [float(speed[k]) for k in chaotic_indices(motions)]


@drive_aliases
def chaos_onsets(speed: Sequence[float], motions: Sequence[Motion]) -> list[float]:
    """The first speed of every run of consecutive chaotic speeds.

    A run is of neighbours in the order of `speed`, and its first speed is the first in that order
    (the lowest, for the ascending speeds of a sweep's Dataset, in either direction).

    Parameters
    ----------
    speed : sequence of float
        The speeds, in the sweep's order (`rpm=` is an alias).
    motions : sequence of Motion
        Their motion classes (`motion_classes`).

    Returns
    -------
    list of float
        One speed per run of chaotic speeds, in the order of `speed`.

    Examples
    --------
    >>> import modelgen, numpy as np
    >>> from modelgen.analysis import chaos_onsets, classify_motion, up_down_classes
    >>> spur = modelgen.load_model(model="spur")
    >>> ds = modelgen.sweep(spur, np.linspace(0.6, 1.1, 51), 0.1, direction="both",
    ...                     transient_periods=300, record_periods=16, workers=1)
    >>> chaos_onsets(ds["speed"].values, up_down_classes(ds)["up"])  # period 1 throughout
    []
    >>> x = [0.3]  # the logistic map at r = 4 is chaotic
    >>> for _ in range(299):
    ...     x.append(4 * x[-1] * (1 - x[-1]))
    >>> regular, chaos = classify_motion(np.ones(300)), classify_motion(np.array(x))
    >>> chaos_onsets([0.6, 0.7, 0.8, 0.9, 1.0], [regular, chaos, chaos, regular, chaos])
    [0.7, 1.0]
    """
    return [float(speed[k]) for k in chaotic_indices(motions) if k == 0 or motions[k - 1].kind != "chaotic"]


def first_impact(ds: xr.Dataset, kind: str = "single-sided impact", direction: str = "up") -> float | None:
    """The lowest speed of one direction of a sweep whose impact class is `kind`, or None.

    Parameters
    ----------
    ds : Dataset
        A sweep with direction="both" (its separation_periods and backside_periods).
    kind : {'single-sided impact', 'double-sided impact', 'no impact'}
        The impact class looked for (`impact_class`).
    direction : {'up', 'down'}
        The sweep direction looked at.

    Returns
    -------
    float or None
        The lowest speed of that direction with that class; None if no speed has it.

    Examples
    --------
    >>> import modelgen, numpy as np
    >>> from modelgen.analysis import first_impact
    >>> spur = modelgen.load_model(model="spur")
    >>> ds = modelgen.sweep(spur, np.linspace(0.6, 1.1, 51), 0.1, direction="both",
    ...                     transient_periods=300, record_periods=16, workers=1)
    >>> first_impact(ds), first_impact(ds, direction="down")  # up: in mesh through the window
    (0.91, 0.8)
    >>> first_impact(ds, "double-sided impact") is None  # no back-side contact
    True
    """
    labels = impact_class(ds).sel(direction=direction).values
    speeds = ds["speed"].values[labels == kind]
    return float(speeds[0]) if len(speeds) else None


def near(speed: float, target: float, tol: float) -> bool:
    """`speed` within the relative tolerance `tol` of `target`."""
    return abs(speed / target - 1.0) <= tol


def matched(found: Sequence[float], targets: Sequence[float], tol: float) -> list[float]:
    """The targets some found speed is near."""
    return [t for t in targets if any(near(s, t, tol) for s in found)]


def windows_at(windows: Sequence[JumpWindow], start: float, end: float, tol: float) -> list[JumpWindow]:
    """The jump windows whose both ends are near (`start`, `end`)."""
    return [w for w in windows if near(w.start, start, tol) and near(w.end, end, tol)]
