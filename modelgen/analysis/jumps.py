"""Hysteresis from an up and a down sweep: where the two branches differ, and the jump speeds."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr


@dataclass(frozen=True)
class JumpWindow:
    start: float  # first speed where the branches differ
    end: float  # last speed where they differ
    jump_up: float  # the up sweep leaves its branch just after this speed
    jump_down: float  # the down sweep leaves its branch just before this speed
    largest_difference: float  # of the quantity, relative

    # the face gear's names (modelgen.drive_names)
    start_rpm = property(lambda self: self.start)
    end_rpm = property(lambda self: self.end)
    jump_up_rpm = property(lambda self: self.jump_up)
    jump_down_rpm = property(lambda self: self.jump_down)


def jump_windows(ds: xr.Dataset, quantity: str = "delta_rms", rtol: float = 0.02) -> list[JumpWindow]:
    """Windows of consecutive speeds where up and down differ by more than `rtol` (relative).

    Parameters
    ----------
    ds : Dataset
        A sweep with direction="both".
    quantity : str
        The per-speed figure compared (default the rms of the mesh deflection).
    rtol : float
        Relative difference above which the branches differ.

    Returns
    -------
    list of JumpWindow
        Each window's first and last speed, the speeds where the up and the down sweep jump, and
        the largest relative difference.

    Examples
    --------
    >>> import numpy as np, modelgen
    >>> from modelgen.analysis import jump_windows
    >>> spur = modelgen.load_model(model="spur")  # the softening jump of the spur pair
    >>> ds = modelgen.sweep(spur, np.linspace(0.7, 1.0, 7), 0.1, direction="both", record_periods=8, workers=1)
    >>> [(round(w.start, 3), round(w.end, 3)) for w in jump_windows(ds)]
    [(0.8, 0.85)]
    """
    if "direction" not in ds.dims:
        raise ValueError("jump_windows needs a sweep with direction='both'")
    speeds = ds["speed"].values
    up = ds[quantity].sel(direction="up").values
    down = ds[quantity].sel(direction="down").values
    differ = np.abs(up - down) > rtol * np.maximum(np.abs(up), np.abs(down))
    windows = []
    k = 0
    while k < len(speeds):
        if not differ[k]:
            k += 1
            continue
        j = k
        while j + 1 < len(speeds) and differ[j + 1]:
            j += 1
        windows.append(
            JumpWindow(
                float(speeds[k]),
                float(speeds[j]),
                float(speeds[j]),
                float(speeds[k]),
                float(
                    np.max(
                        np.abs(up[k : j + 1] - down[k : j + 1])
                        / np.maximum(np.abs(up[k : j + 1]), np.abs(down[k : j + 1]))
                    )
                ),
            )
        )
        k = j + 1
    return windows
