"""Shooting: Newton's method on the Poincaré map (the state at whole mesh periods) finds period-n
orbits at a speed, stable or not, from a sweep's state or a guess; their Floquet multipliers come
from the same monodromy matrix."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from modelgen.drive_names import drive_aliases
from modelgen.orbits.floquet import is_stable, multipliers
from modelgen.errors import ModelgenError
from modelgen.limits import DEFAULT_LIMITS, Limits
from modelgen.orbits.flow import flow_at, flow_steps
from modelgen.runtime import Model
from modelgen.runtime.plan import RunPlan
from modelgen.runtime.point import OperatingPoint


@dataclass(frozen=True)
class PeriodicOrbit:
    """A period-n orbit: its state on the Poincaré section (mesh phase 0) and its multipliers."""

    speed: float  # the model's speed
    load: float  # the model's load
    period: int  # in mesh periods
    state: np.ndarray
    multipliers: np.ndarray  # of the n-period monodromy, largest modulus first
    monodromy: np.ndarray
    residual: float  # max |P^n(X) - X| / scale
    iterations: int
    steps: int  # RK4 steps per mesh period

    @property
    def stable(self) -> bool:
        return is_stable(self.multipliers)

    @property
    def rpm(self):
        """`speed` under the face gear's name (modelgen.drive_names)."""
        return self.speed

    @property
    def torque(self) -> float:
        """`load` under the face gear's name (modelgen.drive_names)."""
        return self.load


def state_scale(X: np.ndarray, floor: float = 1e-9) -> np.ndarray:
    """A size per coordinate for tolerances: |X_i|, but never below floor x the largest of its half
    (displacements, velocities), so that a coordinate passing near zero is not judged alone."""
    X = np.abs(np.asarray(X, dtype=float))
    n = len(X) // 2
    scale = X.copy()
    for part in (slice(0, n), slice(n, 2 * n)):
        top = np.max(X[part]) if X[part].size else 0.0
        scale[part] = np.maximum(scale[part], max(top, 1e-300) * 1e-3)
    return np.maximum(scale, floor * max(np.max(X), 1e-300))


@drive_aliases
def shoot(
    model: Model,
    speed: float,
    load: float,
    guess,
    *,
    period: int = 1,
    steps: int | None = None,
    tol: float = 1e-10,
    max_iterations: int = 40,
    scale: np.ndarray | None = None,
    limits: Limits = DEFAULT_LIMITS,
) -> PeriodicOrbit:
    """The period-`period` orbit near `guess`: damped Newton on G(X) = P^n(X) - X, with the
    Jacobian M - I from the variational equations.

    Parameters
    ----------
    model, speed, load :
        As for `run`.
    guess : array_like, shape (n_states,)
        A state near the orbit (a sweep's final state, say).
    period : int
        n of the period-n orbit, in mesh periods.
    steps, tol, max_iterations, scale :
        RK4 steps per period; the tolerance on ``|P^n(X) - X|`` relative to `scale` (default: the
        orbit's size); Newton's iterations.
    limits : Limits
        The steps every flow may take (`modelgen.limits`).

    Returns
    -------
    PeriodicOrbit
        `state`, `multipliers` (Floquet, largest modulus first), `stable`; refused with a
        ModelgenError if Newton does not converge.

    Examples
    --------
    >>> import modelgen, numpy as np
    >>> spur = modelgen.load_model(model="spur")      # in mesh at Omega = 1.3: the linear oscillator
    >>> orbit = modelgen.shoot(spur, 1.3, 0.1, [1.1, 0.0])
    >>> orbit.stable, np.round(np.abs(orbit.multipliers), 4)   # exp(-zeta T), T = 2 pi / 1.3
    (True, array([0.7853, 0.7853]))
    """
    plan = RunPlan(steps=None if steps is None else flow_steps(steps), limits=limits)
    return shoot_at(
        model.at(speed, load), guess, plan, period=period, tol=tol, max_iterations=max_iterations, scale=scale
    )


def shoot_at(
    point: OperatingPoint,
    guess,
    plan: RunPlan,
    *,
    period: int = 1,
    tol: float = 1e-10,
    max_iterations: int = 40,
    scale: np.ndarray | None = None,
) -> PeriodicOrbit:
    """`shoot` at an operating point (`Model.at`), each flow as `plan` says (`flow_at`: its method,
    steps per mesh period and limits).

    Parameters
    ----------
    point : OperatingPoint
        The speed and load.
    guess : array_like, shape (n_states,)
        A state near the orbit.
    plan : RunPlan
        The method, steps and limits of every flow.
    period, tol, max_iterations, scale :
        As for `shoot`.

    Returns
    -------
    PeriodicOrbit
        As `shoot` returns it.

    Examples
    --------
    >>> import modelgen
    >>> from modelgen.orbits.shooting import shoot_at
    >>> spur = modelgen.load_model(model="spur")
    >>> shoot_at(spur.at(1.3, 0.1), [1.1, 0.0], modelgen.RunPlan()).stable
    True
    """
    X = np.asarray(guess, dtype=float).reshape(-1).copy()
    F = flow_at(point, X, plan, periods=period)
    plan = replace(plan, steps=F.steps)  # every trial at the first flow's steps
    s = (
        state_scale(np.maximum(np.abs(X), np.abs(F.state)))
        if scale is None
        else np.asarray(scale, dtype=float)
    )
    n = len(X)
    residual = np.max(np.abs(F.state - X) / s)
    for iteration in range(max_iterations + 1):
        if residual < tol:
            mu = multipliers(F.monodromy)
            return PeriodicOrbit(
                point.speed, point.load, period, X, mu, F.monodromy, float(residual), iteration, F.steps
            )
        G = F.state - X
        try:
            dX = np.linalg.solve(F.monodromy - np.eye(n), -G)
        except np.linalg.LinAlgError:
            break
        step = 1.0
        for _ in range(12):  # halve until the residual drops
            trial = X + step * dX
            try:
                Ft = flow_at(point, trial, plan, periods=period)
            except ModelgenError:
                step *= 0.5
                continue
            r = np.max(np.abs(Ft.state - trial) / s)
            if r < residual:
                X, F, residual = trial, Ft, r
                break
            step *= 0.5
        else:
            break
    raise ModelgenError(
        f"shooting found no period-{period} orbit at {point.speed:g} from the guess "
        f"(residual {residual:.2e} after {max_iterations} Newton steps)"
    )
