"""Method 'rk4': fixed-step Runge-Kutta 4 with an integer number of steps per mesh period, the whole
run inside one call of the generated C (`NAME_run_rk4`, or `NAME_run_rk4_located`, which splits every
step whose mesh deflection crosses +-B at the crossing); the inputs tabulated once at the stage phases."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from modelgen.runtime import Model
from modelgen.runtime.plan import RunPlan
from modelgen.runtime.point import OperatingPoint
from modelgen.simulate.result import RunResult, kernel_result


@lru_cache(maxsize=64)
def input_coefficients(model: Model) -> tuple[np.ndarray, int]:
    """Per input [mean, cos_1 .. cos_H, sin_1 .. sin_H] (read-only), H the most harmonics of any
    input: what the generated code evaluates the inputs from between table points (once per model,
    as `stage_table`)."""
    series = model.input_series()
    H = max((s.harmonics for s in series), default=0)
    coef = np.zeros((max(len(series), 1), 1 + 2 * H))
    for i, s in enumerate(series):
        coef[i, 0] = s.mean
        coef[i, 1 : 1 + len(s.cos)] = s.cos
        coef[i, 1 + H : 1 + H + len(s.sin)] = s.sin
    coef = np.ascontiguousarray(coef)
    coef.flags.writeable = False
    return coef, H


def series_rows(record_periods: int, steps: int, stride: int) -> int:
    """Rows of a run's series: every stride-th of its record's steps, the first included."""
    return (record_periods * steps + stride - 1) // stride


def run_rk4(point: OperatingPoint, plan: RunPlan, X0: np.ndarray, steps: int, stride: int) -> RunResult:
    """One call of the generated RK4 kernel (located where the plan says)."""
    model = point.model
    n = len(model.state_names)
    n_record = plan.record_periods
    h = 1.0 / (point.mesh_frequency * steps)
    X_final = np.empty(n)
    poincare = np.full((n_record, n), np.nan)
    meshes = model.generated.n_meshes
    stats = np.empty(8 * meshes)
    counts = np.zeros(3 * meshes + 1, dtype=np.int64)  # the plain kernel fills the first 2 meshes + 1
    samples = np.full((series_rows(n_record, steps, stride) if stride else 1, n + 2 * meshes), np.nan)
    arguments = dict(
        X0=X0,
        u_table=point.input_table(steps),
        p=point.parameters,
        steps=steps,
        h=h,
        n_transient=plan.transient_periods,
        n_record=n_record,
        bound=plan.bound,
        X_final=X_final,
        poincare=poincare,
        stats=stats,
        counts=counts,
        series=samples if stride else None,
        stride=stride or 1,
    )
    if plan.locate_impacts:
        coef, H = input_coefficients(model)
        code = model.backend.kernels["run_rk4_located"](coef=coef, H=H, **arguments)
    else:
        code = model.backend.kernels["run_rk4"](**arguments)
    return kernel_result(
        point.speed,
        point.load,
        steps,
        code,
        counts,
        poincare,
        X_final,
        stats,
        n_record,
        plan.bound,
        samples=samples if stride else None,
        sample_interval=h * stride if stride else 0.0,
        locate_impacts=plan.locate_impacts,
        split_steps=int(counts[3]),
        meshes=model.generated.mesh_names,
    )
