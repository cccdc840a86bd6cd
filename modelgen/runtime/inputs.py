"""The inputs of a model (its k_m, r_m, eta, ...): Fourier series of the mesh phase, at a speed.

`ModelInputs` is the part of `Model` that evaluates them (a room of its own: `Model` inherits it);
it reads the model's `_series` (name -> FourierSeries), `frequency_per_speed`, `generated.inputs`
and `drive`.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from modelgen.drive_names import drive_aliases
from modelgen.errors import ParameterError
from modelgen.value_rules import check_positive

if TYPE_CHECKING:
    from modelgen.fourier import FourierSeries
    from modelgen.manifest import GeneratedModel
    from modelgen.runtime.drive import Drive


class ModelInputs:
    """The inputs' methods of `Model`: mesh frequency and phase, input values and vectors."""

    # what it reads of the Model it is part of
    name: str
    generated: GeneratedModel
    drive: Drive
    frequency_per_speed: float
    _series: dict[str, FourierSeries]

    def _speed(self, speed: float) -> float:
        """The speed, refused unless a finite number > 0 (naming the drive's speed and unit)."""
        drive = self.drive
        return check_positive(
            f"speed {drive.speed}", speed, f"({drive.speed_description}, {drive.speed_unit})"
        )

    @drive_aliases
    def mesh_frequency(self, speed: float) -> float:
        """Mesh (excitation) frequency in Hz (per unit time): f_m = N_p Omega / 60 for the face gear.

        Parameters
        ----------
        speed : float
            The speed in the model's drive (`drive`: the face gear's pinion rpm, the spur pair's
            Omega).

        Returns
        -------
        float
            `frequency_per_speed` times the speed.

        Examples
        --------
        >>> import modelgen
        >>> modelgen.load_model(case="unmodified").mesh_frequency(6000.0)  # 19 teeth at 100 rev/s
        1900.0
        >>> modelgen.load_model(model="spur").mesh_frequency(1.0)  # 1/(2 pi) per unit time
        0.15915494309189535
        """
        return self.frequency_per_speed * self._speed(speed)

    @drive_aliases
    def mesh_phase(self, t, speed: float):
        """The mesh phase theta = 2 pi f_m t (radians) at times t, the inputs' argument.

        Parameters
        ----------
        t : float or array_like, shape (n_times,)
            Times in seconds (per unit time for a dimensionless model).
        speed : float
            The speed in the model's drive (`drive`: the face gear's pinion rpm, the spur pair's
            Omega).

        Returns
        -------
        ndarray, shape of `t`
            The phase at each time (0-dimensional for a scalar `t`).

        Examples
        --------
        >>> import modelgen
        >>> spur = modelgen.load_model(model="spur")
        >>> spur.mesh_phase([0.0, 1.0, 2.0], 0.5).tolist()
        [0.0, 0.5, 1.0]
        """
        return 2.0 * math.pi * self.mesh_frequency(speed) * np.asarray(t, dtype=float)

    @drive_aliases
    def input(self, name: str, t, speed: float):
        """The input `name` at times t (a model's k_m, r_m, eta, ...).

        Parameters
        ----------
        name : str
            The input's name, one of `generated.inputs` (the face gear's k_m, r_m and eta, the
            spur pair's k and e).
        t : float or array_like, shape (n_times,)
            Times in seconds (per unit time for a dimensionless model).
        speed : float
            The speed in the model's drive (`drive`: the face gear's pinion rpm, the spur pair's
            Omega).

        Returns
        -------
        float or ndarray
            The input's Fourier series at the mesh phases of `t`; a constant input is one number.

        Examples
        --------
        >>> import modelgen
        >>> spur = modelgen.load_model(model="spur")
        >>> spur.input("e", [0.0, 0.5, 1.0], 1.0).round(4).tolist()  # e = cos(theta)
        [1.0, 0.8776, 0.5403]
        >>> face = modelgen.load_model(case="unmodified")
        >>> face.input("eta", [0.0, 1 / 7600], 6000.0).round(4).tolist()  # at 0 and 1/4 mesh period
        [1.0, 1.2]
        """
        if name not in self._series:
            raise ParameterError(
                f"input '{name}' is unknown to model '{self.name}': known are {', '.join(self._series)}"
            )
        return self._series[name](self.mesh_phase(t, speed))

    def input_series(self) -> tuple:
        """The FourierSeries of each input, in the generated code's input order.

        Returns
        -------
        tuple of FourierSeries
            One per name of `generated.inputs`, functions of the mesh phase (radians).

        Examples
        --------
        >>> import modelgen
        >>> spur = modelgen.load_model(model="spur")
        >>> spur.input_series()
        (FourierSeries(mean=1.0, cos=(), sin=()), FourierSeries(mean=0.0, cos=(1.0,), sin=()))
        >>> [s.harmonics for s in modelgen.load_model(case="unmodified").input_series()]
        [5, 0, 1]
        """
        return tuple(self._series[n] for n in self.generated.inputs)

    def inputs_at_phase(self, theta) -> np.ndarray:
        """Inputs at mesh phases theta (radians), shape (len(theta), n_inputs).

        Parameters
        ----------
        theta : float or array_like, shape (n_phases,)
            Mesh phases in radians (flattened).

        Returns
        -------
        ndarray, shape (n_phases, n_inputs)
            One row per phase, one column per input in `generated.inputs` order.

        Examples
        --------
        >>> import numpy as np
        >>> import modelgen
        >>> spur = modelgen.load_model(model="spur")
        >>> spur.inputs_at_phase([0.0, np.pi]).tolist()  # columns k, e
        [[1.0, 1.0], [1.0, -1.0]]
        >>> modelgen.load_model(case="unmodified").inputs_at_phase(np.linspace(0, 1, 7)).shape
        (7, 3)
        """
        theta = np.asarray(theta, dtype=float).reshape(-1)
        return np.stack([np.broadcast_to(s(theta), theta.shape) for s in self.input_series()], axis=1)

    @drive_aliases
    def input_vector(self, t: float, speed: float) -> np.ndarray:
        """The inputs at time t, in the generated code's input order: the u of `rhs` and `jacobian`.

        Parameters
        ----------
        t : float
            The time in seconds (per unit time for a dimensionless model).
        speed : float
            The speed in the model's drive (`drive`: the face gear's pinion rpm, the spur pair's
            Omega).

        Returns
        -------
        ndarray, shape (n_inputs,)
            One value per name of `generated.inputs`.

        Examples
        --------
        >>> import numpy as np
        >>> import modelgen
        >>> spur = modelgen.load_model(model="spur")
        >>> spur.input_vector(np.pi, 1.0).round(12).tolist()  # k, e at theta = pi
        [1.0, -1.0]
        """
        theta = float(self.mesh_phase(t, speed))
        return np.array([self._series[n](theta) for n in self.generated.inputs])

    def mean_input_vector(self) -> np.ndarray:
        """The inputs' means (the face gear's k_0 and mean arm), in the generated code's input order.

        Returns
        -------
        ndarray, shape (n_inputs,)
            The mean of each input's Fourier series, one per name of `generated.inputs`.

        Examples
        --------
        >>> import modelgen
        >>> modelgen.load_model(model="spur").mean_input_vector().tolist()
        [1.0, 0.0]
        """
        return np.array([self._series[n].mean for n in self.generated.inputs])
