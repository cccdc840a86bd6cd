"""One speed, one run: transient then record, returning the Poincaré section and the per-speed figures.

Two methods:
  "rk4"     fixed-step Runge-Kutta 4 with an integer number of steps per mesh period, the whole run
            inside one call of the generated C (`NAME_run_rk4`); the inputs are tabulated once at
            the stage phases, which do not depend on the speed. With `locate_impacts=True`
            (`NAME_run_rk4_located`) every step in which delta crosses +-B is split at the crossing,
            as in the flow, so RK4 keeps its order through impacts instead of dropping to first.
  "cvodes"  CasADi's adaptive CVODES (BDF) on the same CasADi Functions, in the mesh phase
            theta = 2 pi f_m t, sampled at the same phases; the reference the default is checked by.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field
from functools import lru_cache
from typing import NamedTuple

import casadi
import numpy as np

from modelgen.drive_names import drive_aliases
from modelgen.value_rules import check_integer, check_state
from modelgen.limits import DEFAULT_LIMITS, Limits, check_array, check_steps, count_text
from modelgen.runtime import CasadiBackend, Model
from modelgen.runtime.plan import (
    DIVERGENCE_BOUND,
    MIN_STEPS_PER_MESH_PERIOD,
    STEPS_PER_INPUT_HARMONIC,
    STEPS_PER_NATURAL_PERIOD,
    RunPlan,
    rule_steps,
)
from modelgen.runtime.point import OperatingPoint
from modelgen.runtime.point import stage_table as stage_table  # re-exported: the benchmarks' name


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


@dataclass(frozen=True)
class RunResult:
    """What one run at one speed gives (SI units; force in N). `delta` and `force` are `Statistics`
    (rms, mean, max, min: named, and tuples as before)."""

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
    samples: np.ndarray | None = field(default=None, repr=False)  # (n_samples, n_states + 2)
    series_dt: float = 0.0  # the time between two samples
    locate_impacts: bool = False  # steps were split at the crossings of +-B
    split_steps: int = 0  # crossings of +-B located in the recorded periods (locate_impacts only)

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
    def series(self) -> np.ndarray | None:
        """`samples` under its former name (kept while callers move to `samples`)."""
        return self.samples

    @property
    def rpm(self):
        """`speed` under the face gear's name (modelgen.drive_names)."""
        return self.speed

    @property
    def torque(self) -> float:
        """`load` under the face gear's name (modelgen.drive_names)."""
        return self.load


_dataclass_init = RunResult.__init__


@functools.wraps(_dataclass_init)
def _init(self, *args, series=None, **kwargs) -> None:
    """The dataclass's __init__, taking `series=` as `samples=` too (its former name)."""
    if series is not None:
        if kwargs.get("samples") is not None:
            raise TypeError("RunResult() got samples and its former name series: give one")
        kwargs["samples"] = series
    _dataclass_init(self, *args, **kwargs)


RunResult.__init__ = _init  # type: ignore[method-assign]


@drive_aliases
def steps_per_period(
    model: Model,
    speed: float,
    *,
    per_natural_period: float = STEPS_PER_NATURAL_PERIOD,
    per_input_harmonic: float = STEPS_PER_INPUT_HARMONIC,
    minimum: int = MIN_STEPS_PER_MESH_PERIOD,
) -> int:
    """RK4 steps per mesh period: `per_natural_period` steps per period of the highest natural
    frequency, `per_input_harmonic` per period of the highest harmonic of a time-varying input,
    and never fewer than `minimum`. The count is the largest of the three.

    Parameters
    ----------
    model : Model
        From `load_model`.
    speed : float
        The speed in the model's drive (`model.drive`: the face gear's pinion rpm, the spur pair's
        Omega); `rpm=` is an alias.
    per_natural_period : float
        RK4 steps per period of `model.highest_natural_frequency`.
    per_input_harmonic : float
        RK4 steps per period of the highest harmonic of the inputs that vary in time.
    minimum : int
        The fewest steps per mesh period.

    Returns
    -------
    int
        RK4 steps per mesh period.

    Examples
    --------
    >>> import modelgen
    >>> from modelgen.simulate import steps_per_period
    >>> spur = modelgen.load_model(model="spur")
    >>> steps_per_period(spur, 1.0)  # e's one harmonic: 160 steps
    160
    >>> steps_per_period(spur, 1.0, per_input_harmonic=50)  # 32 and 50 are fewer than the minimum
    96
    """
    return rule_steps(
        model,
        model.mesh_frequency(speed),
        per_natural_period=per_natural_period,
        per_input_harmonic=per_input_harmonic,
        minimum=minimum,
    )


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


def initial(model: Model, state) -> np.ndarray:
    """The initial state of a run: zeros for None, else checked, shape (n_states,)."""
    if state is None:
        return np.zeros(len(model.state_names))
    return check_state("initial_state", state, model.state_names)


def _diverged(speed, load, method, steps, poincare, final, reason, locate_impacts=False) -> RunResult:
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


def check_size(
    model: Model,
    steps: int,
    transient_periods: int,
    record_periods: int,
    stride: int,
    limits: Limits = DEFAULT_LIMITS,
) -> None:
    """Refuse a run whose steps or arrays exceed `limits`, before anything is allocated."""
    n = len(model.state_names)
    what = (
        f"a run of {count_text(transient_periods)} + {count_text(record_periods)} mesh periods of "
        f"{count_text(steps)} steps"
    )
    check_steps(steps * (int(transient_periods) + int(record_periods)), what, limits)
    check_array(2 * steps * max(len(model.generated.inputs), 1), 8, f"{what} (its input table)", limits)
    # the table evaluates every harmonic term of every input at its 2 * steps phases
    terms = sum(len(s.cos) + len(s.sin) for s in model.input_series())
    check_steps(
        2 * steps * max(terms, 1),
        f"tabulating the inputs of {what} ({count_text(terms)} harmonic terms at {count_text(2 * steps)} phases)",
        limits,
        unit="input evaluations",
    )
    check_array(record_periods * n, 8, f"{what} (its Poincaré points)", limits)
    if stride:
        check_array(
            record_periods * steps / stride * (n + 2),
            8,
            f"{what} (its series, every {count_text(stride)}-th sample)",
            limits,
        )


@drive_aliases
def run(
    model: Model,
    speed: float,
    load: float,
    *,
    transient_periods: int = 300,
    record_periods: int = 100,
    initial_state=None,
    method: str | None = None,
    steps: int | None = None,
    series_stride: int | None = None,
    bound: float = DIVERGENCE_BOUND,
    locate_impacts: bool = False,
    limits: Limits = DEFAULT_LIMITS,
) -> RunResult:
    """Integrate one speed from `initial_state` and record its steady state.

    Parameters
    ----------
    model : Model
        From `load_model`.
    speed, load : float
        The speed and the load in the model's drive (`model.drive`: the face gear's pinion rpm and
        torque T_1, the spur pair's Omega and F_m); `rpm=` and `torque=` are aliases.
    transient_periods, record_periods : int
        Mesh periods run first and thrown away, then recorded.
    initial_state : array_like, shape (n_states,), optional
        The state to start from, in `model.state_names` order (zeros by default).
    method : {'rk4', 'cvodes'}, optional
        Fixed-step RK4 in the generated C (default; without a compiler it runs as 'cvodes'), or
        CasADi's adaptive CVODES.
    steps : int, optional
        RK4 steps per mesh period (default: `steps_per_period`'s rule).
    series_stride : int, optional
        Keep every n-th sample of [state, mesh deflection, mesh force] as `samples`.
    bound : float
        A state beyond it (m, m/s) is a blow-up: the run is marked diverged.
    locate_impacts : bool
        Split every RK4 step where delta crosses +-B at the crossing, so that impacting responses
        converge like impact-free ones; False keeps the plain kernel's results bit for bit.
    limits : Limits
        The steps and memory a run may take (`modelgen.limits`).

    Returns
    -------
    RunResult
        Poincaré points (one per recorded period), final state, rms/mean/max/min of the mesh
        deflection and force, periods with separation and back-side contact.

    Examples
    --------
    >>> import modelgen
    >>> spur = modelgen.load_model(model="spur")
    >>> r = modelgen.run(spur, 1.3, 0.1, transient_periods=200, record_periods=4)
    >>> r.poincare.shape, r.separation_periods, r.diverged
    ((4, 2), 0, False)
    """
    plan = RunPlan(transient_periods, record_periods, method, locate_impacts, bound, steps, limits)
    return run_point(model.at(speed, load), plan, initial_state, series_stride)


def run_point(
    point: OperatingPoint,
    plan: RunPlan,
    initial_state=None,
    series_stride: int | None = None,
) -> RunResult:
    """One run at an operating point, as `plan` says: what `run` does, from checked records.

    Parameters
    ----------
    point : OperatingPoint
        The model at a speed and a load (`Model.at`).
    plan : RunPlan
        The periods, method, step count, bound and limits (resolved against the point's model here).
    initial_state : array_like, shape (n_states,), optional
        The state to start from, in `state_names` order (zeros by default).
    series_stride : int, optional
        Keep every n-th sample of [state, mesh deflection, mesh force] as `samples` (0 or None: none).

    Returns
    -------
    RunResult
        As `run` returns it.

    Examples
    --------
    >>> import modelgen
    >>> from modelgen.simulate import run_point
    >>> spur = modelgen.load_model(model="spur")
    >>> r = run_point(spur.at(1.3, 0.1), modelgen.RunPlan(transient_periods=200, record_periods=4))
    >>> r.poincare.shape, r.separation_periods, r.diverged
    ((4, 2), 0, False)
    """
    model = point.model
    plan = plan.resolved(model)
    X0 = initial(model, initial_state)
    steps = plan.steps_at(point)
    if series_stride is not None:
        check_integer("series_stride", series_stride, 0, "(0: no series)")
    stride = int(series_stride) if series_stride else 0
    # CVODES keeps every sample of the record, as a series of stride 1
    check_size(
        model,
        steps,
        plan.transient_periods,
        plan.record_periods,
        stride if plan.method == "rk4" else 1,
        plan.limits,
    )
    if plan.method == "cvodes":
        return _run_cvodes(point, plan, X0, steps, stride)
    return _run_rk4(point, plan, X0, steps, stride)


def _run_rk4(point: OperatingPoint, plan: RunPlan, X0: np.ndarray, steps: int, stride: int) -> RunResult:
    """One call of the generated RK4 kernel (located where the plan says)."""
    model = point.model
    n = len(model.state_names)
    n_record = plan.record_periods
    h = 1.0 / (point.mesh_frequency * steps)
    X_final = np.empty(n)
    poincare = np.full((n_record, n), np.nan)
    stats = np.empty(8)
    counts = np.zeros(4, dtype=np.int64)  # the plain kernel fills the first 3
    samples = np.full(((n_record * steps + stride - 1) // stride if stride else 1, n + 2), np.nan)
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
        series_dt=h * stride if stride else 0.0,
        locate_impacts=plan.locate_impacts,
        split_steps=int(counts[3]),
    )


def kernel_result(
    speed, load, steps, code, counts, poincare, final, stats, n_record, bound, **extra
) -> RunResult:
    """The RunResult of a generated RK4 kernel's outputs (one run, or one lane): its return code,
    counts (separated periods, back-side periods, periods completed), Poincare points, final state
    and the statistics' eight sums."""
    if code:
        what = "state became non-finite" if code == 1 else f"|state| exceeded {bound:g}"
        return _diverged(
            speed,
            load,
            "rk4",
            steps,
            poincare,
            final,
            f"{what} in mesh period {int(counts[2])}",
            extra.get("locate_impacts", False),
        )
    samples = n_record * steps
    return RunResult(
        float(speed),
        float(load),
        "rk4",
        steps,
        poincare,
        final,
        _figures(stats[:4], samples),
        _figures(stats[4:], samples),
        int(counts[0]),
        int(counts[1]),
        **extra,
    )


def phase_dae(model: Model) -> dict:
    """The state equation in the mesh phase theta for CasADi's integrators: dX/dtheta =
    g(X, u(theta), p) / omega, the parameters P = [p, omega], omega = 2 pi f_m."""
    rhs = CasadiBackend(model.generated).function("rhs")
    X = casadi.SX.sym("X", len(model.state_names))
    theta = casadi.SX.sym("theta")
    P = casadi.SX.sym("P", len(model.generated.parameters) + 1)
    u = casadi.vertcat(*(series.symbolic(theta, casadi.cos, casadi.sin) for series in model.input_series()))
    return {"x": X, "p": P, "t": theta, "ode": rhs(X, u, P[:-1]) / P[-1]}


@lru_cache(maxsize=32)
def _cvodes_integrators(
    model: Model, n_transient: int, n_record: int, samples_per_period: int, rtol: float, atol: float
):
    """CVODES in the mesh phase (`phase_dae`)."""
    cas = CasadiBackend(model.generated)
    dae = phase_dae(model)
    opts = {"reltol": rtol, "abstol": atol, "max_num_steps": 10**8}
    two_pi = 2.0 * math.pi
    transient = (
        casadi.integrator("transient", "cvodes", dae, 0.0, [two_pi * n_transient], opts)
        if n_transient
        else None
    )
    grid = two_pi * (n_transient + np.arange(1, n_record * samples_per_period + 1) / samples_per_period)
    record = casadi.integrator("record", "cvodes", dae, two_pi * n_transient, list(grid), opts)
    return (
        transient,
        record,
        cas.function("mesh_deflection").map(n_record * samples_per_period),
        cas.function("mesh_force").map(n_record * samples_per_period),
        cas.function("half_backlash"),
    )


def _run_cvodes(
    point: OperatingPoint,
    plan: RunPlan,
    X0: np.ndarray,
    samples: int,
    stride: int,
    rtol: float = 1e-10,
    atol: float = 1e-14,
) -> RunResult:
    """CVODES in the mesh phase, sampled `samples` times a period (its statistics from every sample)."""
    model, speed, load = point.model, point.speed, point.load
    n_record, bound = plan.record_periods, plan.bound
    transient, record, deflection, force, half_backlash = _cvodes_integrators(
        model, plan.transient_periods, n_record, samples, rtol, atol
    )
    p = point.parameters
    omega = 2.0 * math.pi * point.mesh_frequency
    P = np.r_[p, omega]
    n = len(model.state_names)
    try:
        X = np.asarray(transient(x0=X0, p=P)["xf"]).reshape(-1) if transient is not None else X0
        grid = np.asarray(record(x0=X, p=P)["xf"])  # (n, n_record * samples), at the end of each sample
    except RuntimeError as exc:
        return _diverged(
            speed,
            load,
            "cvodes",
            samples,
            np.full((n_record, n), np.nan),
            X0,
            f"CVODES failed: {str(exc).splitlines()[-1][:200]}",
        )
    # samples at the start of each step: the record's initial state, then all but the last grid point
    starts = np.concatenate([X[:, None], grid[:, :-1]], axis=1)
    theta = 2.0 * math.pi * np.arange(n_record * samples) / samples
    U = model.inputs_at_phase(theta).T
    Pm = np.repeat(p[:, None], n_record * samples, axis=1)
    d = np.asarray(deflection(starts, U, Pm)).reshape(-1)
    F = np.asarray(force(starts, U, Pm)).reshape(-1)
    B = float(np.asarray(half_backlash(p)).reshape(-1)[0])
    poincare = grid[:, samples - 1 :: samples].T.copy()
    final = grid[:, -1].copy()
    if not np.all(np.isfinite(grid)) or np.max(np.abs(grid)) > bound:
        return _diverged(
            speed,
            load,
            "cvodes",
            samples,
            poincare,
            final,
            f"|state| exceeded {bound:g} or became non-finite",
        )
    per_period = lambda mask: int(np.sum(np.any(mask.reshape(n_record, samples), axis=1)))  # noqa: E731
    stat = lambda v: (float(np.sqrt(np.mean(v * v))), float(np.mean(v)), float(np.max(v)), float(np.min(v)))  # noqa: E731
    return RunResult(
        speed,
        load,
        "cvodes",
        samples,
        poincare,
        final,
        stat(d),
        stat(F),
        per_period(np.abs(d) <= B),
        per_period(d < -B),
        samples=np.c_[starts.T, d, F][::stride] if stride else None,
        series_dt=stride / (samples * point.mesh_frequency) if stride else 0.0,
    )
