"""A run plan: how long a run is, how it integrates and what it may cost, validated once.

A `RunPlan` is what one run, a lane batch, a sweep or an analysis shares across its operating
points (`modelgen.runtime.point.OperatingPoint`): the mesh periods run and recorded, the method,
whether impacts are located, the divergence bound, the steps per mesh period (or the rule that
picks them at each point) and the limits. It is checked when made, so nothing that receives one
checks it again.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from modelgen.backends import CBackend
from modelgen.errors import ParameterError
from modelgen.limits import DEFAULT_LIMITS, Limits
from modelgen.value_rules import check_bound, check_integer

if TYPE_CHECKING:  # the types only: a plan is made before and without any model
    from modelgen.runtime import Model
    from modelgen.runtime.point import OperatingPoint

# Chosen by the step-halving study in benchmarks/convergence.py (see the README): RK4 steps per
# period of the highest natural frequency, per period of the highest harmonic of a time-varying
# input (the rectangular mesh stiffness excites the upper modes hard), and the least per mesh period.
STEPS_PER_NATURAL_PERIOD = 32
STEPS_PER_INPUT_HARMONIC = 160
MIN_STEPS_PER_MESH_PERIOD = 96
DIVERGENCE_BOUND = 1e3  # |X_i| beyond this (m or m/s) is no gear vibration: a blow-up
METHODS = ("rk4", "cvodes")


def step_rule() -> dict[str, int]:
    """The rule's three numbers, as a sweep's fingerprint records them."""
    return {
        "per_natural_period": STEPS_PER_NATURAL_PERIOD,
        "per_input_harmonic": STEPS_PER_INPUT_HARMONIC,
        "minimum": MIN_STEPS_PER_MESH_PERIOD,
    }


def rule_steps(
    model: Model,
    mesh_frequency: float,
    *,
    per_natural_period: float = STEPS_PER_NATURAL_PERIOD,
    per_input_harmonic: float = STEPS_PER_INPUT_HARMONIC,
    minimum: int = MIN_STEPS_PER_MESH_PERIOD,
) -> int:
    """RK4 steps per mesh period at mesh frequency `mesh_frequency` (Hz, per unit time): the largest
    of `per_natural_period` steps per period of the highest natural frequency, `per_input_harmonic`
    per period of the highest harmonic of a time-varying input, and `minimum`."""
    harmonics = max((s.harmonics for s in model.input_series() if not s.is_constant), default=0)
    natural = per_natural_period * model.highest_natural_frequency / mesh_frequency
    return max(int(minimum), int(math.ceil(natural)), int(math.ceil(per_input_harmonic * harmonics)))


_warned_fallback = False


def resolve_method(model: Model, method: str | None, locate_impacts: bool = False) -> tuple[str, bool]:
    """(method, locate_impacts) a run will use: None means "rk4" where the compiled C is there;
    without it "rk4" runs as "cvodes" (slower; said once), which adapts its step and so has no
    impacts to locate."""
    global _warned_fallback
    if method is not None and method not in METHODS:
        raise ParameterError(f"method {method!r} is unknown: choose one of {', '.join(METHODS)}")
    if method is None:  # the model's load already said, once, if it runs through CasADi
        return ("rk4", locate_impacts) if isinstance(model.backend, CBackend) else ("cvodes", False)
    if method == "rk4" and not isinstance(model.backend, CBackend):
        if not _warned_fallback and not getattr(model.backend, "fallback", False):
            warnings.warn(
                "modelgen: no compiled C for this model, so method 'rk4' runs as 'cvodes' (CasADi, adaptive, "
                "slower; locate_impacts does not apply)",
                RuntimeWarning,
                stacklevel=4,
            )
            _warned_fallback = True
        return "cvodes", False
    return method, locate_impacts


@dataclass(frozen=True)
class RunPlan:
    """How a run goes, whatever its operating point: checked once, when made.

    Parameters
    ----------
    transient_periods : int
        Mesh periods run first and thrown away (>= 0).
    record_periods : int
        Mesh periods recorded (>= 1).
    method : {'rk4', 'cvodes'} or None
        Fixed-step RK4 in the generated C, or CasADi's adaptive CVODES; None: RK4 where the
        compiled C is there, else CVODES (`resolved`).
    locate_impacts : bool
        Split every RK4 step where the mesh deflection crosses +-B at the crossing (RK4 only).
    bound : float
        A state beyond it (m, m/s) is a blow-up: the run is marked diverged.
    steps : int or None
        RK4 steps per mesh period (>= 2; CVODES' samples per period); None: the step rule at each
        point (`steps_at`).
    limits : Limits
        The steps and memory a run may take (`modelgen.limits`); they change no number.

    Raises
    ------
    ParameterError
        Naming the field by its keyword, where a value breaks its rule.

    Examples
    --------
    >>> import modelgen
    >>> plan = modelgen.RunPlan(transient_periods=200, record_periods=4)
    >>> plan.record_periods, plan.method, plan.steps
    (4, None, None)
    >>> modelgen.RunPlan(record_periods=0)
    Traceback (most recent call last):
    ...
    modelgen.errors.ParameterError: record_periods = 0 is refused: it must be an integer >= 1
    """

    transient_periods: int = 300
    record_periods: int = 100
    method: str | None = None
    locate_impacts: bool = False
    bound: float = DIVERGENCE_BOUND
    steps: int | None = None
    limits: Limits = DEFAULT_LIMITS

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        set_(self, "transient_periods", check_integer("transient_periods", self.transient_periods, 0))
        set_(self, "record_periods", check_integer("record_periods", self.record_periods, 1))
        if self.method is not None and self.method not in METHODS:
            raise ParameterError(f"method {self.method!r} is unknown: choose one of {', '.join(METHODS)}")
        if not isinstance(self.locate_impacts, (bool, np.bool_)):
            raise ParameterError(
                f"locate_impacts = {self.locate_impacts!r} is refused: it must be True or False"
            )
        set_(self, "locate_impacts", bool(self.locate_impacts))
        if self.locate_impacts and self.method == "cvodes":
            raise ParameterError(
                "locate_impacts applies to method 'rk4' (the fixed-step kernel), not 'cvodes', "
                "which adapts its step by itself"
            )
        set_(self, "bound", check_bound(self.bound))
        if self.steps is not None:
            set_(self, "steps", check_integer("steps", self.steps, 2, "(steps per mesh period)"))
        if not isinstance(self.limits, Limits):
            raise ParameterError(f"limits = {self.limits!r} is refused: it must be a modelgen.limits.Limits")

    def resolved(self, model: Model) -> RunPlan:
        """This plan with its method as `model` runs it: None becomes 'rk4' where the compiled C is
        there, and 'rk4' runs as 'cvodes' without it (said once; no impacts to locate then).

        Parameters
        ----------
        model : Model
            The model the plan's runs are of (`load_model`).

        Returns
        -------
        RunPlan
            This plan where nothing changes, else a copy with the method (and locate_impacts) set.

        Examples
        --------
        >>> import modelgen
        >>> plan = modelgen.RunPlan(locate_impacts=True)
        >>> plan.resolved(modelgen.load_model(model="spur")).method
        'rk4'
        >>> resolved = plan.resolved(modelgen.load_model(model="spur", backend="casadi"))
        >>> resolved.method, resolved.locate_impacts
        ('cvodes', False)
        """
        method, locate = resolve_method(model, self.method, self.locate_impacts)
        if (method, locate) == (self.method, self.locate_impacts):
            return self
        resolved = object.__new__(RunPlan)  # its values checked already: nothing new to check
        resolved.__dict__.update(self.__dict__, method=method, locate_impacts=locate)
        return resolved

    def steps_at(self, point: OperatingPoint) -> int:
        """The steps per mesh period at `point`: `steps`, or the step rule at its mesh frequency.

        Parameters
        ----------
        point : OperatingPoint
            Where the run goes (`Model.at`).

        Returns
        -------
        int
            RK4 steps per mesh period (CVODES' samples per period): the most of 32 per period of
            the highest natural frequency, 160 per period of the highest time-varying input
            harmonic, and 96.

        Examples
        --------
        >>> import modelgen
        >>> point = modelgen.load_model(model="spur").at(1.0, 0.1)
        >>> modelgen.RunPlan().steps_at(point), modelgen.RunPlan(steps=64).steps_at(point)
        (160, 64)
        """
        if self.steps is not None:
            return self.steps
        return rule_steps(point.model, point.mesh_frequency)

    def fingerprint(self) -> dict[str, Any]:
        """What of this plan a sweep's store fingerprint holds (plain JSON values; the limits change
        no number, so they are not among them). Take it of a `resolved` plan.

        Returns
        -------
        dict
            transient_periods, record_periods, method, locate_impacts, bound, and steps (the step
            rule's three numbers where `steps` is None).

        Examples
        --------
        >>> import modelgen
        >>> modelgen.RunPlan(record_periods=4, steps=64).fingerprint()["steps"]
        64
        >>> modelgen.RunPlan().fingerprint()["steps"]
        {'per_natural_period': 32, 'per_input_harmonic': 160, 'minimum': 96}
        """
        return dict(
            transient_periods=self.transient_periods,
            record_periods=self.record_periods,
            method=self.method,
            locate_impacts=self.locate_impacts,
            bound=self.bound,
            steps=step_rule() if self.steps is None else self.steps,
        )
