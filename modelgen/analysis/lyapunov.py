"""Largest Lyapunov exponent.

`lyapunov_exponent` integrates any right-hand side with its variational equation v' = J(t, x) v
(fixed-step RK4) and renormalises v; `lyapunov` applies the two-trajectory method with
renormalisation (Benettin et al.) to a gear model at one speed, each mesh period in the generated C.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from modelgen.drive_names import drive_aliases
from modelgen.errors import ModelgenError, ParameterError
from modelgen.execute import Executor, check_scheduler
from modelgen.lanes import lane_width, run_points, speed_note
from modelgen.runtime import Model
from modelgen.runtime.plan import RunPlan
from modelgen.runtime.point import OperatingPoint
from modelgen.limits import DEFAULT_LIMITS, Limits, check_items, check_steps, count_text
from modelgen.simulate import check_size, run, run_point
from modelgen.value_rules import (
    check_integer,
    check_positive,
    check_speeds,
    check_states,
    check_workers,
    is_number,
    real_array,
)


def lyapunov_exponent(
    rhs: Callable,
    jacobian: Callable,
    x0,
    *,
    dt: float,
    steps: int,
    transient_steps: int = 0,
    t0: float = 0.0,
    limits: Limits = DEFAULT_LIMITS,
) -> float:
    """Largest exponent (1/time unit of rhs) of x' = rhs(t, x), J = jacobian(t, x).

    x and a tangent vector v (v' = J v) are integrated together by fixed-step RK4; v is brought
    back to length 1 after every step, and the exponent is the mean growth of ``log |v|`` per unit
    time over the `steps` that follow the `transient_steps`.

    Parameters
    ----------
    rhs : callable
        The right-hand side: rhs(t, x) -> array.
    jacobian : callable
        Its Jacobian d rhs / dx: jacobian(t, x) -> (n, n) array.
    x0 : array_like, shape (n,)
        The state at `t0`.
    dt : float
        The RK4 step, in the time unit of `rhs`.
    steps : int
        Steps over which the growth is averaged.
    transient_steps : int
        Steps run first and not counted (the state and v settle).
    t0 : float
        The time the integration starts at.
    limits : Limits
        Each step is a Python loop's item (`modelgen.limits`: max_items).

    Returns
    -------
    float
        The largest Lyapunov exponent per unit time; > 0 is chaos.

    Examples
    --------
    >>> import numpy as np
    >>> from modelgen.analysis import lyapunov_exponent
    >>> zeta = 0.05  # x'' + 2 zeta x' + x = 0: every solution decays like exp(-zeta t)
    >>> def rhs(t, x):
    ...     return np.array([x[1], -2 * zeta * x[1] - x[0]])
    >>> def jacobian(t, x):
    ...     return np.array([[0.0, 1.0], [-1.0, -2 * zeta]])
    >>> round(lyapunov_exponent(rhs, jacobian, [1.0, 0.0], dt=0.05, steps=2000), 3)
    -0.05
    >>> def lorenz(t, x):  # s = 10, r = 28, b = 8/3: chaotic, largest exponent about 0.906
    ...     return np.array([10 * (x[1] - x[0]), x[0] * (28 - x[2]) - x[1], x[0] * x[1] - 8 / 3 * x[2]])
    >>> def lorenz_jacobian(t, x):
    ...     return np.array([[-10.0, 10.0, 0.0], [28 - x[2], -1.0, -x[0]], [x[1], x[0], -8 / 3]])
    >>> exponent = lyapunov_exponent(lorenz, lorenz_jacobian, [1.0, 1.0, 1.0], dt=0.01, steps=10000,
    ...                              transient_steps=1000)
    >>> round(exponent, 1)
    0.9
    """
    if not (callable(rhs) and callable(jacobian)):
        raise ParameterError("rhs and jacobian are refused: both must be functions of (t, x)")
    x = real_array("x0", x0, "a state: a flat sequence of finite real numbers")
    if x.ndim != 1 or not x.size:
        raise ParameterError(f"x0 has shape {x.shape}: it must be a flat sequence of finite real numbers")
    dt = check_positive("dt", dt, "(the RK4 step)")
    check_integer("steps", steps, 1, "(steps averaged over)")
    check_integer("transient_steps", transient_steps, 0)
    if not (is_number(t0) and math.isfinite(t0)):
        raise ParameterError(f"t0 = {t0!r} is refused: it must be a finite number")
    if isinstance(steps, (int, np.integer)) and isinstance(transient_steps, (int, np.integer)):
        total_steps = int(transient_steps) + int(steps)
        check_items(total_steps, f"lyapunov_exponent's {count_text(total_steps)} RK4 steps", limits)
    n = len(x)
    t = t0

    def f(t, y):
        xs, v = y[:n], y[n:]
        return np.concatenate([rhs(t, xs), jacobian(t, xs) @ v])

    def step(t, y):
        k1 = f(t, y)
        k2 = f(t + dt / 2, y + dt / 2 * k1)
        k3 = f(t + dt / 2, y + dt / 2 * k2)
        k4 = f(t + dt, y + dt * k3)
        return y + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)

    v = np.ones(n) / math.sqrt(n)
    y = np.concatenate([x, v])
    total = 0.0
    for k in range(transient_steps + steps):
        y = step(t, y)
        t += dt
        norm = np.linalg.norm(y[n:])
        if k >= transient_steps:
            total += math.log(norm)
        y[n:] /= norm
    return total / (steps * dt)


SEPARATION_FLOOR = 1e-12  # a smaller scaled separation is lost in the round-off of the states


def _check_options(periods, separation, seed) -> None:
    """Refuse a period count, separation or seed the estimate cannot use, before any run."""
    check_integer("periods", periods, 1, "(mesh periods averaged over)")
    check_positive("separation", separation, "(scaled by the state's amplitude)")
    if not SEPARATION_FLOOR <= separation < 1:
        raise ParameterError(
            f"separation = {separation!r} is refused: it must be in [{SEPARATION_FLOOR:g}, 1) of the state's "
            "amplitude (below it the distance is round-off; from 1 on it is no small perturbation)"
        )
    check_integer("seed", seed, 0)


def _final(result, period: int) -> np.ndarray:
    """A run's final state; a run that diverged has no exponent: said, instead of a NaN or a number
    measured beyond the bound (`period` 0: the transient)."""
    if result.diverged:
        where = f"in mesh period {period} of the estimate" if period else "in the transient"
        raise ModelgenError(
            f"lyapunov at speed {result.speed:g}: a trajectory diverged {where} ({result.reason})"
        )
    return result.final_state


def _distance(a, b, scale, speed, period: int) -> float:
    """The scaled distance of the two trajectories; refused when it is no longer a distance."""
    d = float(np.linalg.norm((b - a) / scale))
    if not math.isfinite(d) or d == 0.0:
        raise ModelgenError(
            f"lyapunov at speed {speed:g}: the two trajectories' distance became {d!r} in mesh period "
            f"{period} (a larger separation measures it)"
        )
    return d


def _check_work(points: Sequence[OperatingPoint], plan: RunPlan, periods) -> None:
    """Refuse an estimate whose runs (two a period per speed, each started from Python) or whose
    steps at its slowest speed (the transient, then two trajectories over `periods`) exceed the
    plan's limits, before the first run."""
    if not (isinstance(periods, (int, np.integer)) and periods > 0 and len(points)):
        return  # refused by name with the other options
    slowest = min(points, key=lambda p: p.speed)
    limits, transient = plan.limits, plan.transient_periods
    runs = len(points) * (2 * int(periods) + 1)
    check_items(
        runs, f"lyapunov over {count_text(periods)} periods at {count_text(len(points))} speeds", limits
    )
    steps = plan.steps_at(slowest)
    check_size(slowest.model, steps, transient, 1, 1, limits)  # the reference run keeps a series
    check_steps(
        steps * (transient + 1 + 2 * int(periods)),
        f"lyapunov at speed {slowest.speed:g}: a transient of {count_text(transient)} mesh periods and two "
        f"trajectories over {count_text(periods)} of {count_text(steps)} steps",
        limits,
    )


@dataclass(frozen=True)
class GearLyapunov:
    per_second: float
    per_mesh_period: float
    periods: int


@drive_aliases
def lyapunov(
    model: Model,
    speed: float,
    load: float,
    *,
    transient_periods: int = 300,
    periods: int = 200,
    initial_state=None,
    separation: float = 1e-8,
    seed: int = 0,
    limits: Limits = DEFAULT_LIMITS,
) -> GearLyapunov:
    """Two-trajectory estimate at one speed, renormalised every mesh period; distances are measured
    with each state scaled by its amplitude over a period of the reference trajectory.

    Parameters
    ----------
    model, speed, load, transient_periods, initial_state, limits :
        As for `run` (the limits bound the whole estimate: its transient and both trajectories).
    periods : int
        Mesh periods over which the separation's growth is averaged.
    separation : float
        Initial (scaled) distance of the second trajectory.
    seed : int
        Picks the second trajectory's direction (reproducibly).

    Returns
    -------
    GearLyapunov
        The largest exponent per second (per unit time) and per mesh period; > 0 is chaos.

    Examples
    --------
    >>> import modelgen
    >>> from modelgen.analysis.lyapunov import lyapunov
    >>> spur = modelgen.load_model(model="spur")  # in mesh at Omega = 0.5: decays, near -zeta
    >>> exponent = lyapunov(spur, 0.5, 0.1, transient_periods=50, periods=50)
    >>> bool(-0.06 < exponent.per_second < -0.03)
    True
    """
    _check_options(periods, separation, seed)
    point = model.at(speed, load)
    plan = RunPlan(transient_periods, 1, "rk4", limits=limits)
    _check_work([point], plan, periods)
    speed, load = point.speed, point.load
    base = run(
        model,
        speed,
        load,
        transient_periods=plan.transient_periods,
        record_periods=1,
        initial_state=initial_state,
        series_stride=1,
        limits=limits,
    )
    scale = np.max(np.abs(base.samples[:, : len(model.state_names)]), axis=0)
    scale[scale == 0] = 1.0
    rng = np.random.default_rng(seed)
    direction = rng.normal(size=len(scale))
    a = _final(base, 0)
    b = a + separation * scale * direction / np.linalg.norm(direction)
    total = 0.0
    for period in range(1, periods + 1):
        a = _final(
            run(model, speed, load, transient_periods=0, record_periods=1, initial_state=a, limits=limits),
            period,
        )
        b = _final(
            run(model, speed, load, transient_periods=0, record_periods=1, initial_state=b, limits=limits),
            period,
        )
        d = _distance(a, b, scale, speed, period)
        total += math.log(d / separation)
        b = a + (b - a) * (separation / d)
    per_period = total / periods
    return GearLyapunov(per_period * point.mesh_frequency, per_period, periods)


def lyapunov_speeds(
    model: Model,
    speeds,
    load: float,
    *,
    transient_periods: int = 300,
    periods: int = 200,
    initial_states=None,
    separation: float = 1e-8,
    seed: int = 0,
    limits: Limits = DEFAULT_LIMITS,
    workers: int | None = 1,
    scheduler: str | None = None,
) -> list[GearLyapunov]:
    """`lyapunov` at several speeds, the reference and the perturbed trajectory of each a pair of
    lanes (`modelgen.lanes`): speeds with the same steps per mesh period share kernel calls, W/2
    speeds a call, so each estimate equals `lyapunov` at its speed bit for bit (tested). Each call's
    speeds are one task, run here, in local processes or on a Dask cluster.

    Parameters
    ----------
    model, load, transient_periods, periods, separation, seed, limits :
        As for `lyapunov`.
    speeds : sequence of float
        The speeds.
    initial_states : array_like, shape (len(speeds), n_states), optional
        (speeds, states): where each speed's reference starts (zeros by default).
    workers : int, optional
        Local processes for the tasks (default 1: this process; None: all cores).
    scheduler : str, optional
        "tcp://host:port" of a Dask scheduler to run the tasks on instead (the same numbers bit
        for bit).

    Returns
    -------
    list of GearLyapunov
        In the order of `speeds`.

    Examples
    --------
    >>> import modelgen
    >>> from modelgen.analysis.lyapunov import lyapunov, lyapunov_speeds
    >>> spur = modelgen.load_model(model="spur")
    >>> many = lyapunov_speeds(spur, [0.5, 1.3], 0.1, transient_periods=50, periods=20)
    >>> many[1] == lyapunov(spur, 1.3, 0.1, transient_periods=50, periods=20)
    True
    """
    speeds = [float(s) for s in check_speeds("speeds", speeds, speed_note(model))]
    _check_options(periods, separation, seed)
    plan = RunPlan(transient_periods, 1, "rk4", limits=limits)
    return lyapunov_points(
        [model.at(s, load) for s in speeds],
        plan,
        periods=periods,
        initial_states=initial_states,
        separation=separation,
        seed=seed,
        workers=workers,
        scheduler=scheduler,
    )


def _references(
    chunk: list[OperatingPoint], plan: RunPlan, steps: int, starts_at, separation: float, seed: int
) -> tuple[np.ndarray, list[np.ndarray]]:
    """As `lyapunov`: each point's reference after the transient (`steps` per period), its scale,
    and the perturbed state beside it (the pairs of lanes of the estimate)."""
    starts, scales = [], []
    reference = RunPlan(plan.transient_periods, 1, steps=steps, limits=plan.limits)
    for point, start in zip(chunk, starts_at):
        n = len(point.model.state_names)
        base = run_point(point, reference, start, 1)
        scale = np.max(np.abs(base.samples[:, :n]), axis=0)
        scale[scale == 0] = 1.0
        direction = np.random.default_rng(seed).normal(size=n)
        a = _final(base, 0)
        starts += [a, a + separation * scale * direction / np.linalg.norm(direction)]
        scales.append(scale)
    return np.array(starts), scales


def lyapunov_points(
    points: Sequence[OperatingPoint],
    plan: RunPlan,
    *,
    periods: int = 200,
    initial_states=None,
    separation: float = 1e-8,
    seed: int = 0,
    workers: int | None = 1,
    scheduler: str | None = None,
) -> list[GearLyapunov]:
    """`lyapunov_speeds` at operating points of one model (`Model.at`), the plan's transient, steps
    and limits (its record is one period a step of the estimate).

    Parameters
    ----------
    points : sequence of OperatingPoint
        The speeds (and loads).
    plan : RunPlan
        The transient, steps and limits.
    periods, initial_states, separation, seed, workers, scheduler :
        As for `lyapunov_speeds`.

    Returns
    -------
    list of GearLyapunov
        In the order of `points`.

    Examples
    --------
    >>> import modelgen
    >>> from modelgen.analysis.lyapunov import lyapunov, lyapunov_points
    >>> spur = modelgen.load_model(model="spur")
    >>> (one,) = lyapunov_points([spur.at(1.3, 0.1)], modelgen.RunPlan(transient_periods=50), periods=20)
    >>> one == lyapunov(spur, 1.3, 0.1, transient_periods=50, periods=20)
    True
    """
    points = list(points)
    _check_options(periods, separation, seed)
    model = points[0].model if points else None
    if model is None or any(not isinstance(p, OperatingPoint) or p.model is not model for p in points):
        raise ParameterError("lyapunov_points needs operating points of one model (Model.at)")
    n = len(model.state_names)
    starts_at = (
        np.zeros((len(points), n))
        if initial_states is None
        else check_states("initial_states", initial_states, model.state_names, len(points))
    )
    _check_work(points, plan, periods)
    check_workers(workers)
    check_scheduler(scheduler)
    width = max(2, lane_width(model) // 2 * 2)
    groups: dict[int, list[int]] = {}
    for k, point in enumerate(points):
        groups.setdefault(plan.steps_at(point), []).append(k)
    chunks = [
        members[first : first + width // 2]
        for members in groups.values()
        for first in range(0, len(members), width // 2)
    ]
    tasks = [
        (
            LyapunovChunk(
                tuple(points[k].speed for k in chunk),
                tuple(points[k].load for k in chunk),
                starts_at[chunk],
                plan.steps_at(points[chunk[0]]),
            ),
            plan,
            periods,
            separation,
            seed,
        )
        for chunk in chunks
    ]
    with Executor(model, workers, scheduler) as executor:
        done = executor.gather(_chunk_exponents, tasks)
    out = {k: found for chunk, estimates in zip(chunks, done) for k, found in zip(chunk, estimates)}
    return [out[k] for k in range(len(points))]


@dataclass(frozen=True)
class LyapunovChunk:
    """One task of `lyapunov_points`: speeds of one step count, a lane pair each, and their starts."""

    speeds: tuple[float, ...]
    loads: tuple[float, ...]
    starts: np.ndarray  # (speeds, states)
    steps: int


def _chunk_exponents(
    model: Model, chunk: LyapunovChunk, plan: RunPlan, periods: int, separation: float, seed: int
) -> list[GearLyapunov]:
    """The exponents of one chunk, where the executor runs it (`model` is the executor's): each
    reference and its perturbed twin side by side, renormalised every period."""
    points = [model.at(s, q) for s, q in zip(chunk.speeds, chunk.loads)]
    step = RunPlan(0, 1, steps=chunk.steps, limits=plan.limits)
    states, scales = _references(points, plan, chunk.steps, chunk.starts, separation, seed)
    totals = np.zeros(len(points))
    lane_points = [point for point in points for _ in (0, 1)]
    for period in range(1, periods + 1):
        ends = run_points(lane_points, step, states)
        states = np.array([_final(r, period) for r in ends])
        for j, point in enumerate(points):
            a, b = states[2 * j], states[2 * j + 1]
            d = _distance(a, b, scales[j], point.speed, period)
            totals[j] += math.log(d / separation)
            states[2 * j + 1] = a + (b - a) * (separation / d)
    return [
        GearLyapunov(totals[j] / periods * point.mesh_frequency, totals[j] / periods, periods)
        for j, point in enumerate(points)
    ]
