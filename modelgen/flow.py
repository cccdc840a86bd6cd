"""The flow over whole mesh periods and its derivative (the monodromy matrix), for shooting and
Floquet analysis.

`flow` runs the generated C (`NAME_flow`): RK4 on the state and the variational equation
Phi' = J Phi with the generated Jacobian, each step that crosses |delta| = B split at the crossing,
so that the computed map is smooth like the true flow and Phi is its exact derivative. The sweep
kernel (`NAME_run_rk4`) does not split steps: it is the fast path for attractors, this the
accurate one for Newton's method.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from modelgen.errors import ModelgenError, ParameterError
from modelgen.runtime import CBackend, Model
from modelgen.simulate import steps_per_period


@dataclass(frozen=True)
class Flow:
    """X(n T) from X(0), and d X(n T) / d X(0); T the mesh period."""

    state: np.ndarray
    monodromy: np.ndarray
    steps: int  # RK4 steps per mesh period (before splitting)
    split_steps: int  # steps split at a backlash boundary


def input_coefficients(model: Model) -> tuple[np.ndarray, int]:
    """Per input [mean, cos_1 .. cos_H, sin_1 .. sin_H], H the most harmonics of any input."""
    series = model.input_series()
    H = max((s.harmonics for s in series), default=0)
    coef = np.zeros((max(len(series), 1), 1 + 2 * H))
    for i, s in enumerate(series):
        coef[i, 0] = s.mean
        coef[i, 1:1 + len(s.cos)] = s.cos
        coef[i, 1 + H:1 + H + len(s.sin)] = s.sin
    return np.ascontiguousarray(coef), H


def flow(model: Model, rpm: float, torque: float, X0, *, periods: int = 1, steps: int | None = None) -> Flow:
    """The state after `periods` mesh periods from X0, and the derivative of that map."""
    if not isinstance(model.backend, CBackend):
        raise ModelgenError("the flow with its derivative runs in the compiled C, which is not available here")
    n = len(model.state_names)
    X0 = np.ascontiguousarray(X0, dtype=float).reshape(-1)
    if X0.shape != (n,) or not np.all(np.isfinite(X0)):
        raise ParameterError(f"the state must be {n} finite numbers ordered {', '.join(model.state_names)}")
    if isinstance(periods, bool) or not isinstance(periods, (int, np.integer)) or periods < 1:
        raise ParameterError(f"periods = {periods!r} is refused: it must be an integer >= 1")
    steps = steps_per_period(model, rpm) if steps is None else int(steps)
    if steps < 2:
        raise ParameterError(f"steps = {steps} is refused: a mesh period needs at least 2 steps")
    omega = 2.0 * np.pi * model.mesh_frequency(rpm)
    p = model.parameter_vector(torque)
    coef, H = input_coefficients(model)
    X, Phi, counts = np.empty(n), np.empty((n, n)), np.zeros(1, dtype=np.int64)
    code = model.backend.flow(X0.ctypes.data, coef.ctypes.data, H, omega, p.ctypes.data, steps, int(periods),
                              X.ctypes.data, Phi.ctypes.data, counts.ctypes.data)
    if code:
        raise ModelgenError(f"the flow became non-finite at speed {rpm:g} from the given state")
    return Flow(X, Phi, steps, int(counts[0]))
