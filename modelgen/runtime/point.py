"""An operating point: a model at one speed and one load, validated once (`Model.at`).

It holds what every run there needs, computed once: the mesh frequency, the parameter vector of the
generated code, the input series and, per step count, the inputs tabulated at the RK4 stage phases
(shared by every point of the model: the phases do not depend on the speed).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from modelgen.fourier import FourierSeries
    from modelgen.runtime import Model


@lru_cache(maxsize=64)
def stage_table(model: Model, steps: int) -> np.ndarray:
    """Inputs at the 2*steps half-step phases of one mesh period, row-major (2*steps, n_inputs).

    The phases do not depend on the speed, so a sweep computes each table once (read-only)."""
    theta = np.pi * np.arange(2 * steps) / steps
    table = np.ascontiguousarray(model.inputs_at_phase(theta))
    table.flags.writeable = False
    return table


@dataclass(frozen=True)
class OperatingPoint:
    """A model at one speed and one load: what a run there needs, checked and computed once.

    Made by `Model.at`; equal points have the same model, speed and load.

    Parameters
    ----------
    model : Model
        The model (`load_model`).
    speed : float
        The speed in the model's drive (the face gear's pinion rpm, the spur pair's Omega): > 0.
    load : float
        The load in the model's drive (the face gear's torque T_1, the spur pair's F_m).
    mesh_frequency : float
        f_m in Hz (per unit time): `model.frequency_per_speed` times the speed.
    parameters : ndarray, shape (n_parameters,)
        The generated code's parameter vector at the load (read-only).
    inputs : tuple of FourierSeries
        The input series, in the generated code's input order.

    Examples
    --------
    >>> import modelgen
    >>> point = modelgen.load_model(model="spur").at(1.3, 0.1)
    >>> point.speed, point.load, point.parameters.tolist()
    (1.3, 0.1, [0.05, 1.0, 0.1, 0.02])
    >>> point.input_table(64).shape  # (2 * steps, n_inputs)
    (128, 2)
    """

    model: Model
    speed: float
    load: float
    mesh_frequency: float = field(compare=False)
    parameters: np.ndarray = field(compare=False, repr=False)
    inputs: tuple[FourierSeries, ...] = field(compare=False, repr=False)

    def input_table(self, steps: int) -> np.ndarray:
        """The inputs at the 2*steps half-step phases of one mesh period (read-only; one table per
        model and step count: the phases do not depend on the speed).

        Parameters
        ----------
        steps : int
            RK4 steps per mesh period.

        Returns
        -------
        ndarray, shape (2 * steps, n_inputs)
            Row j: the inputs at the mesh phase pi j / steps, in the generated code's input order.

        Examples
        --------
        >>> import modelgen
        >>> point = modelgen.load_model(model="spur").at(1.0, 0.1)
        >>> (point.input_table(2).round(12) + 0.0).tolist()  # k, e at theta = 0, pi/2, pi, 3 pi/2
        [[1.0, 1.0], [1.0, 0.0], [1.0, -1.0], [1.0, 0.0]]
        """
        return stage_table(self.model, steps)
