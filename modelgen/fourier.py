"""Periodic inputs as Fourier series in the mesh phase theta = 2*pi*f_m*t.

Every time-varying input of a model (mesh stiffness, arm of meshing force, excitation factor)
is one of these: the generated code takes the input's value, never its formula, so a new
series (a new TCA, more harmonics) needs no new C.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# Harmonics of one input a model file or parameter set may give: the face gear's TCA series use 24;
# tabulating a series costs its harmonics at every RK4 step of a mesh period, and a step count
# per period grows with the highest harmonic (simulate.steps_per_period), so more is refused.
MAX_HARMONICS = 200


@dataclass(frozen=True)
class FourierSeries:
    """value(theta) = mean + sum_r cos_r[r-1] cos(r theta) + sin_r[r-1] sin(r theta)."""

    mean: float
    cos: tuple[float, ...] = ()
    sin: tuple[float, ...] = ()

    @property
    def harmonics(self) -> int:
        return max(len(self.cos), len(self.sin))

    @property
    def is_constant(self) -> bool:
        return not any(self.cos) and not any(self.sin)

    def __call__(self, theta: np.ndarray | float) -> np.ndarray | float:
        """The series' value at the mesh phase `theta`.

        Parameters
        ----------
        theta : float or array_like, shape (n,)
            Mesh phases (rad); any shape.

        Returns
        -------
        float or numpy.ndarray, shape (n,)
            A float for a scalar `theta`, else an array of its shape.
        """
        theta = np.asarray(theta, dtype=float)
        value = np.full_like(theta, self.mean)
        for r, c in enumerate(self.cos, start=1):
            value = value + c * np.cos(r * theta)
        for r, s in enumerate(self.sin, start=1):
            value = value + s * np.sin(r * theta)
        return value if value.ndim else float(value)

    def symbolic(self, theta, cos, sin):
        """The series as an expression of `theta`, with the given cos and sin (CasADi's, say)."""
        value = self.mean
        for r, c in enumerate(self.cos, start=1):
            if c:
                value = value + c * cos(r * theta)
        for r, s in enumerate(self.sin, start=1):
            if s:
                value = value + s * sin(r * theta)
        return value

    @staticmethod
    def constant(value: float) -> "FourierSeries":
        return FourierSeries(float(value))
