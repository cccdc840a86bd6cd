"""Calibration of the pinion's profile modification to a target range of the arm of meshing force
(the paper reports about 48.8 .. 56.0 mm for its modified drive; its modification data are unknown)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.optimize import minimize_scalar

from modelgen.models.facegear.geometry.radial_limits import checked_design
from modelgen.models.facegear.geometry.tca import tooth_contact_analysis

PAPER_ARM_RANGE_MM = (48.8, 56.0)


@dataclass(frozen=True)
class Calibration:
    modification: float  # 1/mm
    arm_range: tuple[float, float]  # mm, over the active cycle
    target: tuple[float, float]
    misfit: float  # rms of the two ends' errors, mm


def arm_range(values: Mapping[str, Any], modification: float, samples: int = 61) -> tuple[float, float]:
    v = dict(values, profile_modification_per_mm=modification)
    result = tooth_contact_analysis(checked_design(v, modified=True), samples=samples, span=1.8)
    active = result.arm[result.in_active()]
    return float(active.min()), float(active.max())


def calibrate_modification(
    values: Mapping[str, Any], target: tuple[float, float] = PAPER_ARM_RANGE_MM
) -> Calibration:
    """Least squares on the arm's two ends over log10(a) in [-4, -0.5]."""

    def misfit(log_a: float) -> float:
        lo, hi = arm_range(values, 10.0**log_a)
        return (lo - target[0]) ** 2 + (hi - target[1]) ** 2

    best = minimize_scalar(misfit, bounds=(-4.0, -0.5), method="bounded", options={"xatol": 1e-3})
    a = float(10.0**best.x)
    return Calibration(a, arm_range(values, a), tuple(target), float(np.sqrt(best.fun / 2)))
