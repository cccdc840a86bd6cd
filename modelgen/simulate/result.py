"""What one run gives: `RunResult` (Poincaré points, final state, the mesh deflection's and force's
statistics, impact counts), built from a kernel's outputs or marked diverged."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np


class Statistics(NamedTuple):
    """rms, mean, max and min of a recorded quantity (a tuple: `rms, mean, mx, mn = r.delta` works)."""

    rms: float
    mean: float
    max: float
    min: float

    def short(self) -> str:
        """'rms 1.081, mean 1.073, max 1.273, min 0.8974': 4 significant digits."""
        return ", ".join(f"{k} {v:.4g}" for k, v in zip(self._fields, self))


def _statistics(values) -> Statistics:
    return Statistics(*(float(v) for v in values))


def _shape(value) -> str:
    return str(tuple(np.shape(value)))


class MeshResult(NamedTuple):
    """One mesh's figures of a run: its deflection's and force's statistics, the recorded periods
    with a sample in tooth separation |delta| <= B and in back-side contact delta < -B, and the
    crossings of +-B located (a located run's)."""

    name: str
    delta: Statistics
    force: Statistics
    separation_periods: int
    backside_periods: int
    crossings: int = 0


@dataclass(frozen=True)
class RunResult:
    """What one run at one speed gives (SI units; force in N). `delta` and `force` are `Statistics`
    (rms, mean, max, min: named, and tuples as before). A model of several meshes has each mesh's
    figures in `meshes` (in the model's mesh order); `delta`, `force`, `separation_periods` and
    `backside_periods` are then its first mesh's, `split_steps` the crossings of all."""

    speed: float  # the model's speed (model.drive)
    load: float  # the model's load
    method: str
    steps_per_period: int
    poincare: np.ndarray  # (record_periods, n_states): state at the end of each recorded period
    final_state: np.ndarray
    delta: Statistics  # rms, mean, max, min of the mesh deflection
    force: Statistics  # rms, mean, max, min of k_m f(delta) + c_m delta_dot
    separation_periods: int  # recorded periods with a sample in |delta| <= B
    backside_periods: int  # recorded periods with a sample in delta < -B
    diverged: bool = False
    reason: str = ""
    samples: np.ndarray | None = field(default=None, repr=False)  # (n_samples, n_states + 2 meshes)
    sample_interval: float = 0.0  # the time between two samples (s)
    locate_impacts: bool = False  # steps were split at the crossings of +-B
    split_steps: int = 0  # crossings of +-B located in the recorded periods (locate_impacts only)
    meshes: tuple[MeshResult, ...] = ()  # per mesh, for a model of several meshes (empty for one)

    def __post_init__(self) -> None:
        object.__setattr__(self, "delta", _statistics(self.delta))
        object.__setattr__(self, "force", _statistics(self.force))

    def __repr__(self) -> str:
        """Short: the run's settings and figures, the arrays by their shapes."""
        how = f"{self.method} {self.steps_per_period} steps/period" + (
            " located" if self.locate_impacts else ""
        )
        figures = (
            f"reason={self.reason[:80]!r}"
            if self.diverged
            else (
                f"delta=({self.delta.short()}), force=({self.force.short()}), "
                f"separation_periods={self.separation_periods}, backside_periods={self.backside_periods}"
            )
        )
        arrays = f"poincare {_shape(self.poincare)}" + (
            "" if self.samples is None else f", samples {_shape(self.samples)}"
        )
        return (
            f"RunResult(speed={self.speed:g}, load={self.load:g}, {how}, {figures}, "
            f"diverged={self.diverged}, {arrays})"
        )

    @property
    def rpm(self):
        """`speed` under the face gear's name (modelgen.drive_names)."""
        return self.speed

    @property
    def torque(self) -> float:
        """`load` under the face gear's name (modelgen.drive_names)."""
        return self.load


def diverged(speed, load, method, steps, poincare, final, reason, locate_impacts=False) -> RunResult:
    nan4 = (math.nan,) * 4
    return RunResult(
        float(speed),
        float(load),
        method,
        steps,
        poincare,
        final,
        nan4,
        nan4,
        0,
        0,
        True,
        reason,
        locate_impacts=bool(locate_impacts),
    )


def _figures(total: np.ndarray, count: int) -> Statistics:
    s, ss, mx, mn = total
    return _statistics((math.sqrt(max(ss / count, 0.0)), s / count, mx, mn))


def mesh_results(
    names: tuple[str, ...], stats, counts, samples: int, located: bool
) -> tuple[MeshResult, ...]:
    """Each mesh's figures from a several-mesh kernel's stats (8 per mesh) and counts (separation
    per mesh, back side per mesh, periods completed, crossings per mesh)."""
    m = len(names)
    return tuple(
        MeshResult(
            name,
            _figures(stats[8 * i : 8 * i + 4], samples),
            _figures(stats[8 * i + 4 : 8 * i + 8], samples),
            int(counts[i]),
            int(counts[m + i]),
            int(counts[2 * m + 1 + i]) if located else 0,
        )
        for i, name in enumerate(names)
    )


def kernel_result(
    speed,
    load,
    steps,
    code,
    counts,
    poincare,
    final,
    stats,
    n_record,
    bound,
    meshes: tuple[str, ...],
    **extra,
) -> RunResult:
    """The RunResult of a generated RK4 kernel's outputs (one run, or one lane): its return code,
    counts (separated periods, back-side periods per mesh, periods completed, located crossings per
    mesh), Poincare points, final state and the statistics' eight sums per mesh, for the `meshes`
    named (`GeneratedModel.mesh_names`); with several, every mesh's figures in `meshes`, the first's
    up front."""
    m = len(meshes)
    located = bool(extra.get("locate_impacts", False))
    if code:
        what = "state became non-finite" if code == 1 else f"|state| exceeded {bound:g}"
        return diverged(
            speed, load, "rk4", steps, poincare, final, f"{what} in mesh period {int(counts[2 * m])}", located
        )
    each = mesh_results(meshes, stats, counts, n_record * steps, located)
    if len(meshes) > 1:
        extra = dict(extra, meshes=each, split_steps=sum(r.crossings for r in each))
    first = each[0]
    return RunResult(
        float(speed),
        float(load),
        "rk4",
        steps,
        poincare,
        final,
        first.delta,
        first.force,
        first.separation_periods,
        first.backside_periods,
        **extra,
    )
