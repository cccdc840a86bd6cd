"""Pseudo-arclength continuation in speed of periodic orbits, through folds, with the
bifurcations on the branch located to a speed tolerance and branch switching at a period doubling.

Unknowns (X, speed), equation P^n(X; speed) - X = 0 (the Poincaré map over n mesh periods from the
generated C with its variational equations; d/d speed by central differences). Variables are
scaled (X by the starting orbit's size, the speed by the requested range), and every corrected
point is checked by its Floquet multipliers: a turning point of the speed is a fold (the ends of
a jump window), a multiplier through -1 a period doubling, a complex pair through the unit circle
a Neimark-Sacker bifurcation, a multiplier through +1 where the speed does not turn a branch point.
"""

from __future__ import annotations

import math

from dataclasses import dataclass, field, replace

import numpy as np

from modelgen.drive_names import drive_aliases
from modelgen.orbits.floquet import crossing, is_stable, multipliers
from modelgen.orbits.shooting import PeriodicOrbit, shoot_at, state_scale
from modelgen.errors import ModelgenError, ParameterError
from modelgen.value_rules import check_integer
from modelgen.orbits.flow import flow_at, flow_steps
from modelgen.limits import DEFAULT_LIMITS, Limits, check_array, check_items, check_steps, count_text
from modelgen.runtime import Model
from modelgen.runtime.plan import RunPlan
from modelgen.simulate import run_point
from modelgen.sweeps import sweep


@dataclass(frozen=True)
class Bifurcation:
    kind: str  # "fold", "period-doubling", "neimark-sacker", "branch-point" or "corner" (non-smooth turn)
    speed: float  # located to the tolerance
    state: np.ndarray
    multipliers: np.ndarray
    period: int  # of the branch it lies on

    @property
    def rpm(self):
        """`speed` under the face gear's name (modelgen.drive_names)."""
        return self.speed


@dataclass(frozen=True)
class Branch:
    """Corrected points of one branch, in order of arclength."""

    period: int
    speed: np.ndarray  # (points,)
    states: np.ndarray  # (points, n): on the Poincaré section
    multipliers: np.ndarray  # (points, n), largest modulus first
    stable: np.ndarray  # (points,) bool
    bifurcations: tuple[Bifurcation, ...] = field(default=())
    steps: int = 0
    stopped: str = ""  # why continuation ended

    @property
    def rpm(self):
        """`speed` under the face gear's name (modelgen.drive_names)."""
        return self.speed


@dataclass
class _Point:
    y: np.ndarray  # scaled (X / xs, speed / ss)
    tangent: np.ndarray
    monodromy: np.ndarray
    mu: np.ndarray


class _Problem:
    """The continuation's equations at one load: the period-n Poincaré map over the plan's flows
    (its steps fixed, its limits), X scaled by `xs` and the speed by `ss`."""

    def __init__(self, model: Model, load: float, period: int, plan: RunPlan, xs: np.ndarray, ss: float):
        self.model, self.load, self.period, self.plan, self.xs, self.ss = model, load, period, plan, xs, ss
        self.steps = plan.steps

    def flow(self, speed: float, X: np.ndarray, periods: int | None = None, monodromy: bool = True):
        """The flow over `periods` (default: the branch's period) at this speed and the load."""
        point = self.model.at(speed, self.load)
        return flow_at(point, X, self.plan, periods=periods or self.period, monodromy=monodromy)

    def unscale(self, y: np.ndarray) -> tuple[np.ndarray, float]:
        return y[:-1] * self.xs, float(y[-1] * self.ss)

    def evaluate(self, y: np.ndarray):
        """G (scaled), its Jacobian [G_X | G_s] (scaled) and the monodromy."""
        X, s = self.unscale(y)
        if not s > 0:
            raise ModelgenError(f"continuation reached a speed {s:g} <= 0")
        F = self.flow(s, X)
        ds = 1e-6 * s
        plus = self.flow(s + ds, X, monodromy=False).state  # the speed's derivative: the state alone
        minus = self.flow(s - ds, X, monodromy=False).state
        G = (F.state - X) / self.xs
        n = len(X)
        J = np.empty((n, n + 1))
        J[:, :n] = (F.monodromy - np.eye(n)) * self.xs[None, :] / self.xs[:, None]
        J[:, n] = (plus - minus) / (2 * ds) * self.ss / self.xs
        return G, J, F.monodromy

    def tangent(self, J: np.ndarray, previous: np.ndarray | None) -> np.ndarray:
        t = np.linalg.svd(J)[2][-1]
        if previous is None:
            return t if t[-1] >= 0 else -t
        return t if t @ previous >= 0 else -t

    def correct(self, y0: np.ndarray, t0: np.ndarray, step: float, tol: float, max_iterations: int = 16):
        """Damped Newton on [G(y) = 0, t0 . (y - y0) = step] from the predictor y0 + step t0. Near
        an orbit that grazes |delta| = B the map is not smooth and a full Newton step can overshoot:
        steps that raise the residual are halved."""

        def residual(y, G):
            return max(np.max(np.abs(G)), abs(t0 @ (y - y0) - step))

        y = y0 + step * t0
        G, J, M = self.evaluate(y)
        r = residual(y, G)
        for iteration in range(max_iterations):
            if r < tol and iteration > 0:
                return y, J, M, iteration
            update = np.linalg.solve(np.vstack([J, t0]), -np.concatenate([G, [t0 @ (y - y0) - step]]))
            for _ in range(10):
                trial = y + update
                Gt, Jt, Mt = self.evaluate(trial)
                rt = residual(trial, Gt)
                if rt < r or rt < tol:
                    break
                update *= 0.5
            else:
                break
            y, G, J, M, r = trial, Gt, Jt, Mt, rt
        if r < tol:
            return y, J, M, max_iterations
        raise ModelgenError(f"corrector did not converge (residual {r:.1e})")


def _positive(value) -> bool:
    return (
        isinstance(value, (int, float, np.floating, np.integer))
        and not isinstance(value, bool)
        and math.isfinite(value)
        and value > 0
    )


def check_speed_tol(speed_tol, lo: float, hi: float) -> float:
    """The tolerance bifurcations are located to: default 1e-4 of the range; refused unless > 0."""
    if speed_tol is None:
        return 1e-4 * (hi - lo)
    if not _positive(speed_tol):
        raise ParameterError(
            f"speed_tol = {speed_tol!r} is refused: it must be a finite number > 0 (a speed)"
        )
    return float(speed_tol)


def _check_branch(n: int, period: int, steps: int, max_points: int, limits: Limits) -> None:
    """Refuse a branch whose points (each corrected in Python), whose points' memory (state,
    tangent, monodromy, multipliers) or whose flows (at least three of `period` mesh periods per
    point) exceed `limits`."""
    what = f"a branch of up to {count_text(max_points)} orbits"
    check_items(max_points, what, limits)
    check_array(
        max_points * (n * n + 4 * n + 2), 8, f"{what} (their states, tangents and monodromies)", limits
    )
    check_steps(
        3 * period * steps * max_points,
        f"{what} (at least 3 flows of {count_text(period)} mesh periods of {count_text(steps)} steps each)",
        limits,
    )


@drive_aliases
def continue_orbit(
    model: Model,
    start: PeriodicOrbit,
    speed_range: tuple[float, float],
    *,
    step: float = 0.01,
    max_step: float = 0.05,
    min_step: float = 1e-6,
    max_points: int = 2000,
    tol: float = 1e-9,
    speed_tol: float | None = None,
    direction: int = 1,
    steps: int | None = None,
    limits: Limits = DEFAULT_LIMITS,
) -> Branch:
    """Continue `start` (from `shoot`) in speed across `rpm_range`, through folds, locating each
    bifurcation (fold, period doubling, Neimark-Sacker, branch point, corner).

    Parameters
    ----------
    model : Model
    start : PeriodicOrbit
        From `shoot`, at a speed inside the range.
    speed_range : (low, high)
        The model's speed range to cover (`rpm_range=` is an alias).
    step, max_step, min_step : float
        Pseudo-arclength steps, in the scaled variables.
    max_points, tol, direction, steps :
        At most this many orbits; the corrector's tolerance; +1 to increase the speed first, -1
        to decrease it; RK4 steps per period.
    speed_tol : float, optional
        Bifurcations are located to this (default 1e-4 of the range).
    limits : Limits
        The points, their memory and the steps of every flow (`modelgen.limits`), checked before
        the first orbit is corrected.

    Returns
    -------
    Branch
        Its `rpm`, `states`, `multipliers`, `stable` per orbit and the located `bifurcations`.

    Examples
    --------
    >>> import modelgen
    >>> spur = modelgen.load_model(model="spur")
    >>> branch = modelgen.continue_orbit(spur, modelgen.shoot(spur, 1.3, 0.1, [1.1, 0.0]), (1.2, 1.4))
    >>> bool(branch.stable.all()), branch.bifurcations    # in mesh: the linear oscillator
    (True, ())
    """
    plan = RunPlan(steps=flow_steps(steps) if steps else None, limits=limits)
    return continue_orbit_at(
        model,
        start,
        speed_range,
        plan,
        step=step,
        max_step=max_step,
        min_step=min_step,
        max_points=max_points,
        tol=tol,
        speed_tol=speed_tol,
        direction=direction,
    )


def _check_range(speed_range, start: PeriodicOrbit) -> tuple[float, float]:
    """(low, high) of a continuation's speed range, holding the start orbit, or a refusal."""
    lo, hi = sorted(float(r) for r in speed_range)
    if not (lo > 0 and lo < hi):
        raise ParameterError(f"rpm_range {speed_range!r} is refused: it must be two speeds 0 < low < high")
    if not lo <= start.speed <= hi:
        raise ParameterError(f"the start orbit's speed {start.speed:g} is outside rpm_range [{lo:g}, {hi:g}]")
    return lo, hi


def _check_steps(step, max_step, min_step, tol, max_points, direction) -> None:
    """Refuse pseudo-arclength steps, a tolerance, a point count or a direction continuation cannot use."""
    if direction not in (1, -1):
        raise ParameterError(f"direction {direction!r} is refused: +1 (speed up) or -1 (speed down)")
    for name, value in (("step", step), ("max_step", max_step), ("min_step", min_step), ("tol", tol)):
        if not _positive(value):
            raise ParameterError(f"{name} = {value!r} is refused: it must be a finite number > 0")
    if not min_step <= step <= max_step:
        raise ParameterError(
            f"step = {step!r} is refused: it must lie in [min_step, max_step] = [{min_step!r}, {max_step!r}]"
        )
    check_integer("max_points", max_points, 2)


def continue_orbit_at(
    model: Model,
    start: PeriodicOrbit,
    speed_range: tuple[float, float],
    plan: RunPlan,
    *,
    step: float = 0.01,
    max_step: float = 0.05,
    min_step: float = 1e-6,
    max_points: int = 2000,
    tol: float = 1e-9,
    speed_tol: float | None = None,
    direction: int = 1,
) -> Branch:
    """`continue_orbit` with every flow as `plan` says (`flow_at`: its method, its steps per mesh
    period, default the larger of the start orbit's and the step rule's at the range's low end,
    and its limits).

    Parameters
    ----------
    model : Model
    start : PeriodicOrbit
        From `shoot`, at a speed inside the range (its load is the branch's).
    speed_range : (low, high)
        The model's speed range to cover.
    plan : RunPlan
        The method, steps and limits of every flow.
    step, max_step, min_step, max_points, tol, speed_tol, direction :
        As for `continue_orbit`.

    Returns
    -------
    Branch
        As `continue_orbit` returns it.

    Examples
    --------
    >>> import modelgen
    >>> from modelgen.orbits.continuation import continue_orbit_at
    >>> spur = modelgen.load_model(model="spur")
    >>> start = modelgen.shoot(spur, 1.3, 0.1, [1.1, 0.0])
    >>> continue_orbit_at(spur, start, (1.2, 1.4), modelgen.RunPlan()).bifurcations
    ()
    """
    lo, hi = _check_range(speed_range, start)
    speed_tol = check_speed_tol(speed_tol, lo, hi)
    _check_steps(step, max_step, min_step, tol, max_points, direction)
    steps = plan.steps or max(start.steps, plan.steps_at(model.at(lo, start.load)))
    plan = replace(plan, steps=steps)
    _check_branch(len(start.state), int(start.period), int(steps), max_points, plan.limits)
    orbit = (
        start
        if steps == start.steps
        else shoot_at(model.at(start.speed, start.load), start.state, plan, period=start.period)
    )
    problem = _Problem(model, start.load, start.period, plan, orbit_scale(model, orbit, plan.limits), hi - lo)
    y = np.concatenate([orbit.state / problem.xs, [orbit.speed / problem.ss]])
    _, J, M = problem.evaluate(y)
    t = problem.tangent(J, None) * direction
    points = [_Point(y, t, M, multipliers(M))]
    events: list[Bifurcation] = []
    stopped = f"reached {max_points} points"
    corner: tuple[int, Bifurcation, int] | None = (
        None  # a corner not yet passed: (points, event, events) before it
    )
    h = step
    while len(points) < max_points:
        here = points[-1]
        try:
            y_new, J, M, iterations = problem.correct(here.y, here.tangent, h, tol)
        except (ModelgenError, np.linalg.LinAlgError):
            h *= 0.5
            if h < min_step:
                stopped = f"the corrector failed at step {h:.2e} near speed {problem.unscale(here.y)[1]:g}"
                break
            continue
        t_new = problem.tangent(J, here.tangent)
        point = _Point(y_new, t_new, M, multipliers(M))
        if np.sign(here.tangent[-1]) != np.sign(t_new[-1]) and crossing(here.mu, point.mu) is None:
            # the speed turned with no multiplier through the unit circle: a corner, where the orbit
            # grazes |delta| = B. Kept as a non-smooth fold once the branch goes on beyond it; if
            # the branch comes back along itself instead, the corner could not be passed.
            if corner is not None:  # the branch went on beyond the previous one: it was passed
                events.append(corner[1])
            X_c, s_c = problem.unscale(here.y)
            corner = (len(points), Bifurcation("corner", s_c, X_c, here.mu, problem.period), len(events))
        else:
            events += _locate(problem, here, point, speed_tol, tol)
        if corner is not None and _retraces(points[: corner[0]], y_new):
            stopped = (
                f"came back along itself after a corner at speed {corner[1].speed:g}, which it could not "
                "pass (such as grazing of |delta| = B)"
            )
            points, events, corner = points[: corner[0]], events[: corner[2]], None
            break
        points.append(point)
        X_new, speed = problem.unscale(y_new)
        if not lo <= speed <= hi:
            stopped = f"left the range at speed {speed:g}"
            break
        if problem.period % 2 == 0 and _halved(problem, X_new, speed):
            stopped = (
                f"merged into the period-{problem.period // 2} orbit at speed {speed:g} (a period doubling)"
            )
            break
        h = min(max_step, h * 1.5) if iterations <= 3 else h * (0.7 if iterations > 6 else 1.0)
    if corner is not None:
        events.append(corner[1])
    X = np.array([problem.unscale(p.y)[0] for p in points])
    speeds = np.array([problem.unscale(p.y)[1] for p in points])
    mus = np.array([p.mu for p in points])
    return Branch(
        start.period, speeds, X, mus, np.array([is_stable(m) for m in mus]), tuple(events), steps, stopped
    )


def _through(speeds: np.ndarray, states: np.ndarray, speed: float) -> list[np.ndarray]:
    """The states a traced branch passes at `speed`, one per crossing (a folded branch crosses a
    speed more than once), linearly interpolated."""
    d = speeds - speed
    out = []
    for k in np.nonzero((d[:-1] <= 0) != (d[1:] <= 0))[0]:
        w = -d[k] / (d[k + 1] - d[k])
        out.append((1 - w) * states[k] + w * states[k + 1])
    return out


def _retraces(points: list, y: np.ndarray, tol: float = 1e-4) -> bool:
    """Whether the scaled point y lies on the branch already traced."""
    ys = np.array([p.y for p in points])
    return any(np.max(np.abs(x - y[:-1])) < tol for x in _through(ys[:, -1], ys[:, :-1], y[-1]))


def _halved(problem: _Problem, X: np.ndarray, speed: float) -> bool:
    """Whether a period-2n orbit has become the period-n one (its two section points met)."""
    half = problem.flow(speed, X, problem.period // 2, monodromy=False).state
    return bool(np.max(np.abs(half - X) / problem.xs) < 1e-5)


def orbit_scale(model: Model, orbit: PeriodicOrbit, limits: Limits = DEFAULT_LIMITS) -> np.ndarray:
    """A size per coordinate: its largest |value| over the orbit (never below 1e-3 of the largest
    of its half: displacements, velocities), so that every coordinate counts alike in arclength."""
    plan = RunPlan(0, orbit.period, steps=orbit.steps, limits=limits)
    r = run_point(model.at(orbit.speed, orbit.load), plan, orbit.state, 1)
    n = len(orbit.state)
    return state_scale(np.max(np.abs(r.samples[:, :n]), axis=0))


def _locate(problem: _Problem, a: _Point, b: _Point, speed_tol: float, tol: float) -> list[Bifurcation]:
    """Bifurcations between two consecutive points, each located by bisection in arclength."""
    found = []
    if np.sign(a.tangent[-1]) != np.sign(b.tangent[-1]):
        found.append(("fold", lambda p: p.tangent[-1]))
    kind = crossing(a.mu, b.mu)
    if kind == "period-doubling":
        found.append((kind, lambda p: np.linalg.det(p.monodromy + np.eye(len(p.monodromy)))))
    elif kind == "neimark-sacker":
        found.append((kind, lambda p: _complex_radius(p.mu) - 1.0))
    elif kind == "fold" and not any(k == "fold" for k, _ in found):
        # a real multiplier through +1 where the speed does not turn: a branch point (pitchfork,
        # transcritical), where another branch crosses this one
        found.append(("branch-point", lambda p: np.linalg.det(p.monodromy - np.eye(len(p.monodromy)))))
    events = []
    for kind, test in found:
        left, right = a, b
        f_left = test(left)
        for _ in range(60):
            s_left, s_right = problem.unscale(left.y)[1], problem.unscale(right.y)[1]
            if kind == "fold":  # near a turning point the speed varies like the square of the arclength
                if problem.ss * float(np.sum((right.y - left.y) ** 2)) < speed_tol:
                    break
            elif abs(s_right - s_left) < speed_tol:
                break
            distance = float(left.tangent @ (right.y - left.y))
            try:
                y, J, M, _ = problem.correct(left.y, left.tangent, 0.5 * distance, tol)
            except (ModelgenError, np.linalg.LinAlgError):
                break
            middle = _Point(y, problem.tangent(J, left.tangent), M, multipliers(M))
            if np.sign(test(middle)) == np.sign(f_left):
                left, f_left = middle, test(middle)
            else:
                right = middle
        pick = left if abs(test(left)) <= abs(test(right)) else right
        X, s = problem.unscale(pick.y)
        if kind == "fold":  # the turning point: the extreme speed of the bracket
            speeds = [problem.unscale(p.y)[1] for p in (left, right)]
            s = max(speeds) if a.tangent[-1] > 0 else min(speeds)
        events.append(Bifurcation(kind, float(s), X, pick.mu, problem.period))
    return events


def _complex_radius(mu: np.ndarray) -> float:
    complex_ = mu[np.abs(mu.imag) > 1e-12]
    return float(np.max(np.abs(complex_))) if len(complex_) else 0.0


@drive_aliases
def switch_at_period_doubling(
    model: Model,
    event: Bifurcation,
    load: float,
    *,
    steps: int | None = None,
    limits: Limits = DEFAULT_LIMITS,
) -> PeriodicOrbit:
    """The period-2n orbit born at a period doubling: shooting on P^2n from the period-n orbit
    displaced along the eigenvector of the multiplier -1, a little to either side of the
    bifurcation speed (the new orbit's distance grows like the square root of the offset).
    `steps` per mesh period (default: the step rule at each speed) and `limits` reach every flow
    (`torque=` is an alias of `load`)."""
    if event.kind != "period-doubling":
        raise ParameterError(f"branch switching needs a period-doubling point, not a {event.kind}")
    plan = RunPlan(steps=None if steps is None else flow_steps(steps), limits=limits)
    at_event = flow_at(model.at(event.speed, load), event.state, plan, periods=event.period)
    mu, vectors = np.linalg.eig(at_event.monodromy)
    v = np.real(vectors[:, np.argmin(np.abs(mu + 1.0))])
    scale = state_scale(event.state)
    v = v / np.max(np.abs(v / scale))
    for offset in (1e-3, 3e-3, 1e-2):
        for speed in (event.speed * (1 - offset), event.speed * (1 + offset)):
            point = model.at(speed, load)
            for amplitude in (0.01, 0.03, 0.1, 0.3):
                for sign in (1.0, -1.0):
                    guess = event.state + sign * amplitude * v
                    try:
                        orbit = shoot_at(point, guess, plan, period=2 * event.period)
                    except ModelgenError:
                        continue
                    half = flow_at(
                        point,
                        orbit.state,
                        replace(plan, steps=orbit.steps),
                        periods=event.period,
                        monodromy=False,
                    )
                    if (
                        np.max(np.abs(half.state - orbit.state) / scale) > 1e-4
                    ):  # its two section points differ
                        return orbit
    raise ModelgenError(
        f"no period-{2 * event.period} orbit was found next to the period doubling at {event.speed:g}"
    )


@dataclass(frozen=True)
class Traced:
    """What `trace` finds over a speed range: the up and down sweeps, and the branches from them."""

    sweep: object  # xarray.Dataset of the up and down sweeps
    branches: tuple[Branch, ...]

    @property
    def bifurcations(self) -> list[Bifurcation]:
        return sorted((e for b in self.branches for e in b.bifurcations), key=lambda e: e.rpm)


@drive_aliases
def trace(
    model: Model,
    load: float,
    speed_range: tuple[float, float],
    *,
    sweep_points: int = 101,
    transient_periods: int = 300,
    record_periods: int = 32,
    speed_tol: float | None = None,
    max_points: int = 2000,
    workers: int | None = None,
    progress=None,
    limits: Limits = DEFAULT_LIMITS,
    scheduler: str | None = None,
) -> Traced:
    """Sweep the range up and down, and continue the periodic orbits found across it.

    The period-1 orbit is continued from the up sweep's first speed (upwards) and from the down
    sweep's first speed (downwards) where that is another branch; at each period doubling it
    switches onto the period-2 branch and continues that across the range (both ways).

    Parameters
    ----------
    model, load :
        As for `run` (`torque=` is an alias).
    speed_range : (low, high)
        The speeds to sweep and continue over (`rpm_range=` is an alias).
    sweep_points : int
        Evenly spaced speeds of the sweep, ends included.
    transient_periods, record_periods : int
        As for `sweep`.
    speed_tol : float, optional
        Bifurcations are located to this (default 1e-4 of the range).
    max_points : int
        At most this many orbits per branch (`continue_orbit`).
    workers, progress, limits, scheduler :
        As for `sweep` (the limits hold for the sweep and every branch).

    Returns
    -------
    Traced
        The `sweep` (a Dataset with an up and a down direction), the continued `branches` and their
        `bifurcations`, ordered by speed.

    Examples
    --------
    >>> import modelgen
    >>> spur = modelgen.load_model(model="spur")
    >>> traced = modelgen.trace(spur, 0.1, (0.7, 1.0), sweep_points=31, record_periods=16, workers=1)
    >>> len(traced.branches), dict(traced.sweep.sizes)["direction"]  # one branch through the window
    (1, 2)
    >>> [(e.kind, round(e.speed, 2)) for e in traced.bifurcations]  # the folds at its ends
    [('fold', 0.8), ('fold', 0.91)]
    """
    lo, hi = sorted(float(r) for r in speed_range)
    if not (lo > 0 and lo < hi):
        raise ParameterError(f"rpm_range {speed_range!r} is refused: it must be two speeds 0 < low < high")
    check_integer("sweep_points", sweep_points, 2)
    check_speed_tol(speed_tol, lo, hi)
    check_items(2 * sweep_points, f"up and down sweeps of {count_text(sweep_points)} speeds", limits)
    check_array(sweep_points, 8, f"{count_text(sweep_points)} sweep speeds", limits)
    speeds = np.linspace(lo, hi, sweep_points)
    ds = sweep(
        model,
        speeds,
        load,
        direction="both",
        transient_periods=transient_periods,
        record_periods=record_periods,
        workers=workers,
        scheduler=scheduler,
        progress=progress,
        limits=limits,
    )
    branches: list[Branch] = []
    plan = RunPlan(limits=limits)  # the flows: the step rule at each speed, within the limits
    for direction, index in (("up", 0), ("down", -1)):
        start_state = ds["final_state"].sel(direction=direction).values[index]
        try:
            orbit = shoot_at(model.at(float(speeds[index]), load), start_state, plan)
        except ModelgenError:
            continue  # no period-1 orbit there (the sweep is not periodic at that end)
        if any(_on_branch(model, b, orbit, plan) for b in branches):
            continue
        branches.append(
            continue_orbit(
                model,
                orbit,
                (lo, hi),
                direction=1 if direction == "up" else -1,
                speed_tol=speed_tol,
                max_points=max_points,
                limits=limits,
            )
        )
    for branch in list(branches):
        for event in branch.bifurcations:
            if event.kind != "period-doubling":
                continue
            try:
                doubled = switch_at_period_doubling(model, event, load, steps=branch.steps, limits=limits)
            except ModelgenError:
                continue
            if any(_on_branch(model, b, doubled, plan) for b in branches):
                continue
            for direction in (1, -1):
                part = continue_orbit(
                    model,
                    doubled,
                    (lo, hi),
                    direction=direction,
                    speed_tol=speed_tol,
                    max_points=max_points,
                    steps=branch.steps,
                    limits=limits,
                )
                branches.append(part)
    return Traced(ds, tuple(branches))


def _on_branch(model: Model, branch: Branch, orbit: PeriodicOrbit, plan: RunPlan, tol: float = 1e-3) -> bool:
    """Whether the branch passes through the orbit (through any of its n section points; the
    flows between them at the orbit's steps, within the plan's limits)."""
    if branch.period != orbit.period or len(branch.speed) < 2:
        return False
    scale = state_scale(orbit.state)
    point, at = model.at(orbit.speed, orbit.load), replace(plan, steps=orbit.steps)
    sections = [orbit.state]
    for _ in range(orbit.period - 1):
        sections.append(flow_at(point, sections[-1], at, monodromy=False).state)
    return any(
        np.max(np.abs(state - x) / scale) < tol
        for state in _through(branch.speed, branch.states, orbit.speed)
        for x in sections
    )


@drive_aliases
def section_deflections(
    model: Model, branch: Branch, load: float, *, limits: Limits = DEFAULT_LIMITS
) -> np.ndarray:
    """The mesh deflection at each of the n Poincaré points of every orbit of a period-n branch,
    shape (points, n): what a bifurcation map shows for that orbit (`torque=` is an alias of
    `load`; `limits` reach the flows between the points)."""
    u0 = model.inputs_at_phase([0.0])[0]
    p = model.parameter_vector(load)
    plan = RunPlan(steps=branch.steps or None, limits=limits)
    out = np.empty((len(branch.speed), branch.period))
    for k, (speed, X) in enumerate(zip(branch.speed, branch.states)):
        point = model.at(float(speed), load)
        for j in range(branch.period):
            out[k, j] = float(np.ravel(model.backend("mesh_deflection", X, u0, p))[0])
            if j + 1 < branch.period:
                X = flow_at(point, X, plan, monodromy=False).state
    return out
