"""The flow over whole mesh periods and its derivative (the monodromy matrix), for shooting and
Floquet analysis.

`flow` runs the generated C (`NAME_flow`): RK4 on the state and the variational equation
Phi' = J Phi with the generated Jacobian, each step that crosses |delta| = B split at the crossing,
so that the computed map is smooth like the true flow and Phi is its exact derivative. The sweep
kernel (`NAME_run_rk4`) does not split steps unless asked (`run(..., locate_impacts=True)`, the
same split step in C): it is the fast path for attractors, this the one for Newton's method.
`method="cvodes"` takes CasADi's CVODES on the generated CasADi Functions instead, Phi from its
forward sensitivities: the independent check of the C, and the path where no compiler is available.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import lru_cache

import casadi
import numpy as np

from modelgen.drive_names import drive_aliases
from modelgen.errors import ModelgenError, ParameterError
from modelgen.value_rules import check_integer
from modelgen.limits import DEFAULT_LIMITS, Limits, check_steps
from modelgen.runtime import Model
from modelgen.runtime.plan import RunPlan
from modelgen.runtime.point import OperatingPoint
from modelgen.simulate import input_coefficients, phase_dae


@dataclass(frozen=True)
class Flow:
    """X(n T) from X(0), and d X(n T) / d X(0); T the mesh period."""

    state: np.ndarray
    monodromy: np.ndarray | None  # None: asked for the state alone (`flow_at(..., monodromy=False)`)
    steps: int  # RK4 steps per mesh period (before splitting)
    split_steps: int  # steps split at a backlash boundary


@drive_aliases
def flow(
    model: Model,
    speed: float,
    load: float,
    X0,
    *,
    periods: int = 1,
    steps: int | None = None,
    method: str | None = None,
    limits: Limits = DEFAULT_LIMITS,
    monodromy: bool = True,
) -> Flow:
    """The state after `periods` mesh periods from X0, and the derivative of that map.

    Parameters
    ----------
    model, speed, load :
        As for `run`.
    X0 : array_like, shape (n_states,)
        The state at mesh phase 0.
    periods : int
        Mesh periods to integrate.
    steps : int, optional
        RK4 steps per mesh period before splitting at the crossings of +-B.
    method : {'rk4', 'cvodes'}, optional
        The generated C (default where it is built) or CVODES with forward sensitivities.
    limits : Limits
        The steps the flow may take.
    monodromy : bool
        False: the state alone (`monodromy` None), by the same steps, at about a ninth of the cost
        (no variational equation).

    Returns
    -------
    Flow
        `state` and `monodromy` (d state / d X0), `steps`, `split_steps`.

    Examples
    --------
    >>> import modelgen, numpy as np
    >>> from modelgen.orbits.flow import flow
    >>> spur = modelgen.load_model(model="spur")
    >>> r = modelgen.run(spur, 1.3, 0.1, transient_periods=200, record_periods=1)
    >>> f = flow(spur, 1.3, 0.1, r.final_state)
    >>> f.monodromy.shape, bool(np.allclose(f.state, r.final_state, atol=1e-8))
    ((2, 2), True)
    """
    plan = RunPlan(method=method, steps=None if steps is None else flow_steps(steps), limits=limits)
    return flow_at(model.at(speed, load), X0, plan, periods=periods, monodromy=monodromy)


def flow_steps(steps) -> int:
    """A flow's steps per mesh period: at least 2, said in the flow's words."""
    steps = int(steps)
    if steps < 2:
        raise ParameterError(f"steps = {steps} is refused: a mesh period needs at least 2 steps")
    return steps


def flow_at(point: OperatingPoint, X0, plan: RunPlan, *, periods: int = 1, monodromy: bool = True) -> Flow:
    """`flow` at an operating point (`Model.at`): the plan's method, steps per mesh period (None:
    the step rule at the point) and limits; its periods and bound do not apply.

    Parameters
    ----------
    point : OperatingPoint
        The speed and load.
    X0 : array_like, shape (n_states,)
        The state at mesh phase 0.
    plan : RunPlan
        The method, the steps and the limits.
    periods : int
        Mesh periods to integrate.
    monodromy : bool
        False: the state alone (`monodromy` None), by the same steps, without the variational
        equation (the generated C's flow; CVODES drops its sensitivities).

    Returns
    -------
    Flow
        As `flow` returns it.

    Examples
    --------
    >>> import modelgen
    >>> from modelgen.orbits.flow import flow_at
    >>> spur = modelgen.load_model(model="spur")
    >>> flow_at(spur.at(1.3, 0.1), [1.1, 0.0], modelgen.RunPlan(steps=200)).monodromy.shape
    (2, 2)
    """
    model = point.model
    plan = plan.resolved(model)
    n = len(model.state_names)
    X0 = np.ascontiguousarray(X0, dtype=float).reshape(-1)
    if X0.shape != (n,) or not np.all(np.isfinite(X0)):
        raise ParameterError(f"the state must be {n} finite numbers ordered {', '.join(model.state_names)}")
    check_integer("periods", periods, 1)
    if not isinstance(monodromy, (bool, np.bool_)):
        raise ParameterError(f"monodromy = {monodromy!r} is refused: it must be True or False")
    steps = plan.steps_at(point)
    check_steps(steps * int(periods), f"a flow over {periods} mesh periods of {steps} steps", plan.limits)
    omega = 2.0 * np.pi * point.mesh_frequency
    p = point.parameters
    if plan.method == "cvodes":
        found = _flow_cvodes(model, X0, p, omega, int(periods), steps)
        return found if monodromy else replace(found, monodromy=None)
    coef, H = input_coefficients(model)
    X, counts = np.empty(n), np.zeros(model.generated.n_meshes, dtype=np.int64)
    Phi = np.empty((n, n)) if monodromy else None
    code = model.backend.kernels["flow"](
        X0=X0,
        coef=coef,
        H=H,
        omega=omega,
        p=p,
        steps=steps,
        n_periods=int(periods),
        X_final=X,
        Phi=Phi,
        counts=counts,
    )
    if code:
        raise ModelgenError(f"the flow became non-finite at speed {point.speed:g} from the given state")
    neutral = model.neutral_directions()
    if neutral.shape[1] and Phi is not None:  # a free rotation: Phi R = R; deflated to Phi - R R^T, 1 -> 0
        Phi = Phi - neutral @ neutral.T
    return Flow(X, Phi, steps, int(counts.sum()))


@lru_cache(maxsize=16)
def _cvodes_flow_function(model: Model, periods: int, rtol: float, atol: float) -> casadi.Function:
    """(x0, P) -> (xf, d xf / d x0) over `periods` mesh periods, in the mesh phase (`phase_dae`)."""
    dae = phase_dae(model)
    n = len(model.state_names)
    opts = {"reltol": rtol, "abstol": atol, "max_num_steps": 10**6, "disable_internal_warnings": True}
    integrator = casadi.integrator("flow", "cvodes", dae, 0.0, 2.0 * math.pi * periods, opts)
    x0, p = casadi.MX.sym("x0", n), casadi.MX.sym("p", dae["p"].shape[0])
    xf = integrator(x0=x0, p=p)["xf"]
    return casadi.Function("flow", [x0, p], [xf, casadi.jacobian(xf, x0)])


def _flow_cvodes(
    model: Model,
    X0: np.ndarray,
    p: np.ndarray,
    omega: float,
    periods: int,
    steps: int | None,
    rtol: float = 1e-12,
    atol: float = 1e-16,
) -> Flow:
    try:
        xf, jac = _cvodes_flow_function(model, periods, rtol, atol)(X0, np.r_[p, omega])
    except RuntimeError as exc:
        raise ModelgenError(f"CVODES failed on the flow: {str(exc).splitlines()[-1][:200]}") from None
    return Flow(np.asarray(xf).reshape(-1), np.asarray(jac), int(steps or 0), 0)
