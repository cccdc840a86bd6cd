"""The Model users hold: a generated model with its parameter values and inputs.

Its rooms: this one (names, what its parameter set knows, the parameter vector, operating points,
the right-hand side and Jacobian), `inputs` (`ModelInputs`: the inputs at a speed) and `modes`
(`ModelModes`: the linearised model and its natural frequencies). `load_model`
(`modelgen.runtime`) builds it; it never imports sympy.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from modelgen.drive_names import drive_aliases
from modelgen.errors import ParameterError
from modelgen.manifest import GeneratedModel
from modelgen.parameter_sets import (
    Inputs,
    MarkedSpeed,
    ModelParameters,
    OperatingRange,
    ParameterSet,
    Reference,
)
from modelgen.runtime.drive import Drive
from modelgen.runtime.inputs import ModelInputs
from modelgen.runtime.modes import ModelModes
from modelgen.runtime.point import OperatingPoint
from modelgen.value_rules import check_real

if TYPE_CHECKING:
    from modelgen.runtime import Recipe


class Model(ModelInputs, ModelModes):
    """A generated model with its parameter values and inputs: right-hand side, Jacobian, modes.

    Runs are set by a speed and a load; the model's drive says their names and units (the face
    gear's pinion rpm and torque T_1, the spur pair's Omega and F_m). Its parameter set
    (`parameter_set`) resolved `params` and supplies the inputs of its `case`.

    Parameters
    ----------
    generated : GeneratedModel
        The generated files (`generated/NAME/model.json` and what it names).
    backend : CBackend or CasadiBackend
        Where the functions are evaluated: the compiled C, or CasADi without a compiler.
    parameter_set : ParameterSet
        The plugin that resolved the values (`modelgen.parameter_sets`).
    params : ModelParameters
        The values with their sources.
    case : object
        The parameter set's case (the face gear's 1, 2, 3 or "unmodified"; None for a set without).
    inputs : Inputs
        The case's input series and mesh frequency per unit speed.
    base : mapping
        The value of every generated parameter but the load.
    recipe : Recipe
        What a worker process rebuilds the model from.

    Notes
    -----
    Built by `load_model`, which checks every value first; a user does not call this constructor.
    """

    def __init__(
        self,
        generated: GeneratedModel,
        backend,
        parameter_set: ParameterSet,
        params: ModelParameters,
        case: object,
        inputs: Inputs,
        base: Mapping[str, float],
        recipe: Recipe,
    ):
        self.generated = generated
        self.backend = backend
        self.parameter_set = parameter_set
        self.params = params
        self.case = case
        self._series = dict(inputs.series)
        self.frequency_per_speed = float(inputs.frequency_per_speed)
        self._base = dict(base)
        self._recipe = recipe
        self._drive = Drive.from_manifest(generated.drive)
        self._load = self._drive.load
        self._load_rule = next((d for d in generated.declared if d.name == self._load), None)
        self._highest: float | None = None

    # names
    @property
    def name(self) -> str:
        return self.generated.name

    @property
    def state_names(self) -> tuple[str, ...]:
        return self.generated.states

    @property
    def drive(self) -> Drive:
        """The speed's and the load's names, units and meaning in this model's runs (`Drive`)."""
        return self._drive

    # what its parameter set knows
    @property
    def reference(self) -> Reference | None:
        """A published table this model is compared with (the face gear's Table 3), or None.

        Returns
        -------
        Reference or None
            The table's label and values (its `natural_frequencies_hz`), where it applies to this
            model.

        Examples
        --------
        >>> import modelgen
        >>> face = modelgen.load_model(case="unmodified")
        >>> face.reference.label, face.reference.natural_frequencies_hz
        ('Table 3', (967.0, 1294.0, 6515.0, 7065.0, 10430.0))
        >>> modelgen.load_model(model="spur").reference is None
        True
        """
        found = self.parameter_set.reference(self.params)
        return found if found is not None and found.applies_to(self.name) else None

    @property
    def operating_range(self) -> OperatingRange:
        """The speeds and loads its parameter set says this model is meant to run at.

        Returns
        -------
        OperatingRange
            `speeds`, (low, high) in the drive's speed unit or None, and `loads`, (low, high) in
            its load unit or ().

        Examples
        --------
        >>> import modelgen
        >>> modelgen.load_model(case="unmodified").operating_range
        OperatingRange(speeds=(100.0, 10000.0), loads=(10.0, 600.0))
        """
        return self.parameter_set.operating_range(self.params)

    @property
    def marked_speeds(self) -> tuple[MarkedSpeed, ...]:
        """The speeds its parameter set marks (where a figure of the paper shows something).

        Returns
        -------
        tuple of MarkedSpeed
            Each `speed`, `where` it is shown and `what` happens there; () where none are marked.

        Examples
        --------
        >>> import modelgen
        >>> marked = modelgen.load_model(case="unmodified").marked_speeds
        >>> len(marked), marked[0].speed, marked[0].where
        (14, 2500.0, 'Fig 6')
        """
        return self.parameter_set.marked_speeds()

    # the parameters and operating points
    @drive_aliases
    def parameter_vector(self, load: float) -> np.ndarray:
        """The parameter values at a load, in the generated code's parameter order: the p of `rhs`.

        The load is checked (a finite number; a declared load also for its sign and range).

        Parameters
        ----------
        load : float
            The load in the model's drive (`drive`: the face gear's pinion torque T_1 in N m, the
            spur pair's F_m).

        Returns
        -------
        ndarray, shape (n_parameters,)
            One value per name of `generated.parameters`, the load among them.

        Examples
        --------
        >>> import modelgen
        >>> spur = modelgen.load_model(model="spur")
        >>> spur.generated.parameters, spur.parameter_vector(0.1).tolist()
        (('zeta', 'b', 'F_m', 'F_a'), [0.05, 1.0, 0.1, 0.02])
        >>> p = modelgen.load_model(case="unmodified").parameter_vector(100.0)
        >>> p.shape, float(p[-1])  # T_1 last
        ((16,), 100.0)
        """
        values = dict(self._base, **{self._load: self._checked_load(load)})
        return np.array([values[n] for n in self.generated.parameters])

    def _checked_load(self, load) -> float:
        """The load, refused unless a finite number (a declared load also within its sign and range)."""
        drive = self.drive
        load = check_real(f"load {drive.load} (torque)", load, f"({drive.load_unit})")
        if self._load_rule is not None:  # a declared load: its sign and range too
            self._load_rule.check(load)
        return load

    @drive_aliases
    def at(self, speed: float, load: float) -> OperatingPoint:
        """This model at one speed and one load, checked once: what runs there take.

        Parameters
        ----------
        speed : float
            The speed in the model's drive (`drive`: the face gear's pinion rpm, the spur pair's
            Omega): a finite number > 0.
        load : float
            The load in the model's drive (the face gear's pinion torque T_1 in N m, the spur pair's
            F_m): a finite number (a declared load also within its sign and range).

        Returns
        -------
        OperatingPoint
            Its mesh frequency, parameter vector (read-only), input series and input tables.

        Raises
        ------
        ParameterError
            Naming the speed or the load, where either breaks its rule.

        Examples
        --------
        >>> import modelgen
        >>> point = modelgen.load_model(case="unmodified").at(6000.0, 100.0)
        >>> point.mesh_frequency, float(point.parameters[-1])  # 19 teeth at 100 rev/s; T_1 last
        (1900.0, 100.0)
        """
        speed = self._speed(speed)
        load = self._checked_load(load)
        values = dict(self._base, **{self._load: load})
        parameters = np.array([values[n] for n in self.generated.parameters])
        parameters.flags.writeable = False
        return OperatingPoint(
            self, speed, load, self.frequency_per_speed * speed, parameters, self.input_series()
        )

    # dynamics
    def _state(self, X) -> np.ndarray:
        X = np.ascontiguousarray(X, dtype=float)
        if X.shape != (len(self.state_names),):
            raise ParameterError(
                f"state X has shape {X.shape}: it must be ({len(self.state_names)},), ordered {', '.join(self.state_names)}"
            )
        return X

    @drive_aliases
    def rhs(self, t: float, X, speed: float, load: float) -> np.ndarray:
        """dX/dt in SI units and physical seconds; X = [x, x_dot] in `state_names` order.

        Parameters
        ----------
        t : float
            The time in seconds (per unit time for a dimensionless model): it sets the inputs.
        X : array_like, shape (n_states,)
            The state, in `state_names` order.
        speed : float
            The speed in the model's drive (`drive`: the face gear's pinion rpm, the spur pair's
            Omega).
        load : float
            The load in the model's drive (`drive`: the face gear's pinion torque T_1 in N m, the
            spur pair's F_m).

        Returns
        -------
        ndarray, shape (n_states,)
            dX/dt, in `state_names` order.

        Examples
        --------
        >>> import modelgen
        >>> spur = modelgen.load_model(model="spur")
        >>> spur.rhs(0.0, [1.5, 0.2], 1.0, 0.1).tolist()  # delta beyond the backlash b = 1
        [0.2, -0.4]
        >>> spur.rhs(0.0, [0.5, 0.2], 1.0, 0.1).tolist()  # inside it: no mesh force
        [0.2, 0.1]
        """
        return self.backend("rhs", self._state(X), self.input_vector(t, speed), self.parameter_vector(load))

    @drive_aliases
    def jacobian(self, t: float, X, speed: float, load: float) -> np.ndarray:
        """d(dX/dt)/dX at (t, X).

        Parameters
        ----------
        t : float
            The time in seconds (per unit time for a dimensionless model): it sets the inputs.
        X : array_like, shape (n_states,)
            The state, in `state_names` order.
        speed : float
            The speed in the model's drive (`drive`: the face gear's pinion rpm, the spur pair's
            Omega).
        load : float
            The load in the model's drive (`drive`: the face gear's pinion torque T_1 in N m, the
            spur pair's F_m).

        Returns
        -------
        ndarray, shape (n_states, n_states)
            The Jacobian of `rhs`: row i is d(dX_i/dt)/dX.

        Examples
        --------
        >>> import modelgen
        >>> spur = modelgen.load_model(model="spur")
        >>> spur.jacobian(0.0, [1.5, 0.2], 1.0, 0.1).tolist()  # stiffness k = 1, damping 2 zeta
        [[0.0, 1.0], [-1.0, -0.1]]
        """
        return self.backend(
            "jacobian", self._state(X), self.input_vector(t, speed), self.parameter_vector(load)
        )

    def __repr__(self) -> str:
        """Short: '<Model spur, 2 states (delta, delta_dot), the model file's defaults, backend c>'."""
        names = self.state_names
        shown = ", ".join(names) if len(names) <= 4 else f"{', '.join(names[:3])}, ..., {names[-1]}"
        case = "" if self.case is None else f", case {self.case!r}"
        source = Path(self.params.path).name if self.params.path else "defaults"
        values = (
            f"parameter set {self.parameter_set.name} ({source})"
            if self.parameter_set.name
            else f"the model file's {source}"
        )
        return (
            f"<Model {self.name}{case}, {len(names)} states ({shown}), {values}, backend {self.backend.name}>"
        )

    def __reduce__(self):
        """Rebuild in another process (workers, Dask) from the parameter values and the case (and a
        user's generated folder, carried for a worker that cannot see it)."""
        return (self._recipe.rebuild, ())
