"""The Model users hold: the generated code of a model, compiled (or through CasADi), with its
parameters and inputs. Reads generated/NAME (or a generated model's folder); never imports sympy.

Where a model's values come from is what its model.json says: the parameter set its model file
names (a plugin, `modelgen.parameter_sets`: values, provenance and the inputs of each case), or the
model file's declared defaults and series (`modelgen.declared_values.DeclaredValues`).
"""

from __future__ import annotations

import logging
import math
import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from modelgen.errors import BuildError, ModelgenError, ParameterError
from modelgen import parameter_sets
from modelgen.declared_values import (
    DeclaredValues,
    check_input_signs,
    check_loads,
    check_supplied_values,
    resolve,
)
from modelgen.parameter_sets import (
    Inputs,
    MarkedSpeed,
    ModelParameters,
    OperatingRange,
    ParameterSet,
    Reference,
)
from modelgen.resources import DEFAULT_MODEL
from modelgen.runtime.plan import RunPlan as RunPlan
from modelgen.runtime.point import OperatingPoint as OperatingPoint

# the manifest reader and the backends live in their own modules; imported back (as themselves)
# so that `from modelgen.runtime import CBackend, GeneratedModel, ...` keeps working
from modelgen.backends import CasadiBackend as CasadiBackend
from modelgen.backends import CBackend as CBackend
from modelgen.backends import Kernel as Kernel
from modelgen.manifest import GeneratedFunction as GeneratedFunction
from modelgen.manifest import GeneratedModel as GeneratedModel
from modelgen.manifest import KernelArgument as KernelArgument
from modelgen.manifest import KernelInterface as KernelInterface

log = logging.getLogger(__name__)


_warned_no_compiler = False


def _backend(generated: GeneratedModel, choice: str):
    global _warned_no_compiler
    if choice == "casadi":
        return CasadiBackend(generated)
    if choice == "c":
        return CBackend(generated)
    if choice != "auto":
        raise ModelgenError(f"backend {choice!r} is unknown: choose 'auto', 'c' or 'casadi'")
    try:
        return CBackend(generated)
    except BuildError as exc:
        if not _warned_no_compiler:
            warnings.warn(
                f"modelgen: the generated C could not be built, so models run through CasADi "
                f"(slower; method 'rk4' runs as 'cvodes'). Reason: {str(exc).splitlines()[0]}",
                RuntimeWarning,
                stacklevel=3,
            )
            _warned_no_compiler = True
        backend = CasadiBackend(generated)
        backend.fallback = True  # said once already: runs need not say it again
        return backend


def _check_number(value, what: str, rule: str = "a finite number", *, positive: bool = False) -> float:
    ok = (
        isinstance(value, (int, float, np.floating, np.integer))
        and not isinstance(value, bool)
        and math.isfinite(value)
    )
    if not ok or (positive and value <= 0):
        raise ParameterError(f"{what} = {value!r} is refused: it must be {rule}")
    return float(value)


@dataclass(frozen=True)
class Recipe:
    """What rebuilds a Model in another process (workers, Dask): plain, picklable values."""

    model: str  # a shipped model's name or a generated model's folder
    params: ModelParameters  # as its parameter set resolved them
    case: object
    own: dict  # overrides of the model file's own parameters (those the parameter set does not supply)
    backend: str


class Model:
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
        self._load = generated.drive["load"]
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
    def drive(self) -> Mapping[str, Any]:
        """speed, speed_unit, speed_description, load, load_unit of this model's runs."""
        return self.generated.drive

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

    def _speed(self, rpm: float) -> float:
        d = self.generated.drive
        return _check_number(
            rpm,
            f"speed {d['speed']}",
            f"a finite number > 0 ({d['speed_description']}, {d['speed_unit']})",
            positive=True,
        )

    # inputs
    def mesh_frequency(self, rpm: float) -> float:
        """Mesh (excitation) frequency in Hz (per unit time): f_m = N_p Omega / 60 for the face gear.

        Parameters
        ----------
        rpm : float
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
        return self.frequency_per_speed * self._speed(rpm)

    def mesh_phase(self, t, rpm: float):
        """The mesh phase theta = 2 pi f_m t (radians) at times t, the inputs' argument.

        Parameters
        ----------
        t : float or array_like
            Times in seconds (per unit time for a dimensionless model).
        rpm : float
            The speed in the model's drive (`drive`: the face gear's pinion rpm, the spur pair's
            Omega).

        Returns
        -------
        ndarray
            The phase at each time, of the shape of `t` (0-dimensional for a scalar).

        Examples
        --------
        >>> import modelgen
        >>> spur = modelgen.load_model(model="spur")
        >>> spur.mesh_phase([0.0, 1.0, 2.0], 0.5).tolist()
        [0.0, 0.5, 1.0]
        """
        return 2.0 * math.pi * self.mesh_frequency(rpm) * np.asarray(t, dtype=float)

    def input(self, name: str, t, rpm: float):
        """The input `name` at times t (a model's k_m, r_m, eta, ...).

        Parameters
        ----------
        name : str
            The input's name, one of `generated.inputs` (the face gear's k_m, r_m and eta, the
            spur pair's k and e).
        t : float or array_like
            Times in seconds (per unit time for a dimensionless model).
        rpm : float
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
        return self._series[name](self.mesh_phase(t, rpm))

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
        theta : float or array_like
            Mesh phases in radians (flattened).

        Returns
        -------
        ndarray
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

    @property
    def highest_natural_frequency(self) -> float:
        """The highest of `natural_frequencies` in Hz (per unit time), computed once.

        Returns
        -------
        float
            What sets the RK4 step (`modelgen.simulate.steps_per_period`).

        Examples
        --------
        >>> import modelgen
        >>> round(modelgen.load_model(case="unmodified").highest_natural_frequency, 1)
        10422.7
        """
        if self._highest is None:
            self._highest = float(self.natural_frequencies()[-1])
        return self._highest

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
        """Rebuild in another process (workers, Dask) from the parameter values and the case."""
        return (_rebuild, (self._recipe,))

    def input_vector(self, t: float, rpm: float) -> np.ndarray:
        """The inputs at time t, in the generated code's input order: the u of `rhs` and `jacobian`.

        Parameters
        ----------
        t : float
            The time in seconds (per unit time for a dimensionless model).
        rpm : float
            The speed in the model's drive (`drive`: the face gear's pinion rpm, the spur pair's
            Omega).

        Returns
        -------
        ndarray
            One value per name of `generated.inputs`.

        Examples
        --------
        >>> import numpy as np
        >>> import modelgen
        >>> spur = modelgen.load_model(model="spur")
        >>> spur.input_vector(np.pi, 1.0).round(12).tolist()  # k, e at theta = pi
        [1.0, -1.0]
        """
        theta = float(self.mesh_phase(t, rpm))
        return np.array([self._series[n](theta) for n in self.generated.inputs])

    def mean_input_vector(self) -> np.ndarray:
        """The inputs' means (the face gear's k_0 and mean arm), in the generated code's input order.

        Returns
        -------
        ndarray
            The mean of each input's Fourier series, one per name of `generated.inputs`.

        Examples
        --------
        >>> import modelgen
        >>> modelgen.load_model(model="spur").mean_input_vector().tolist()
        [1.0, 0.0]
        """
        return np.array([self._series[n].mean for n in self.generated.inputs])

    def parameter_vector(self, torque: float) -> np.ndarray:
        """The parameter values at a load, in the generated code's parameter order: the p of `rhs`.

        The load is checked (a finite number; a declared load also for its sign and range).

        Parameters
        ----------
        torque : float
            The load in the model's drive (`drive`: the face gear's pinion torque T_1 in N m, the
            spur pair's F_m).

        Returns
        -------
        ndarray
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
        values = dict(self._base, **{self._load: self._checked_load(torque)})
        return np.array([values[n] for n in self.generated.parameters])

    def _checked_load(self, load) -> float:
        d = self.generated.drive
        load = _check_number(load, f"load {d['load']} (torque)", f"a finite number ({d['load_unit']})")
        if self._load_rule is not None:  # a declared load: its sign and range too
            self._load_rule.check(load)
        return load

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

    def rhs(self, t: float, X, rpm: float, torque: float) -> np.ndarray:
        """dX/dt in SI units and physical seconds; X = [x, x_dot] in `state_names` order.

        Parameters
        ----------
        t : float
            The time in seconds (per unit time for a dimensionless model): it sets the inputs.
        X : array_like
            The state, in `state_names` order.
        rpm : float
            The speed in the model's drive (`drive`: the face gear's pinion rpm, the spur pair's
            Omega).
        torque : float
            The load in the model's drive (`drive`: the face gear's pinion torque T_1 in N m, the
            spur pair's F_m).

        Returns
        -------
        ndarray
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
        return self.backend("rhs", self._state(X), self.input_vector(t, rpm), self.parameter_vector(torque))

    def jacobian(self, t: float, X, rpm: float, torque: float) -> np.ndarray:
        """d(dX/dt)/dX at (t, X).

        Parameters
        ----------
        t : float
            The time in seconds (per unit time for a dimensionless model): it sets the inputs.
        X : array_like
            The state, in `state_names` order.
        rpm : float
            The speed in the model's drive (`drive`: the face gear's pinion rpm, the spur pair's
            Omega).
        torque : float
            The load in the model's drive (`drive`: the face gear's pinion torque T_1 in N m, the
            spur pair's F_m).

        Returns
        -------
        ndarray
            The Jacobian of `rhs`, (n_states, n_states): row i is d(dX_i/dt)/dX.

        Examples
        --------
        >>> import modelgen
        >>> spur = modelgen.load_model(model="spur")
        >>> spur.jacobian(0.0, [1.5, 0.2], 1.0, 0.1).tolist()  # stiffness k = 1, damping 2 zeta
        [[0.0, 1.0], [-1.0, -0.1]]
        """
        return self.backend(
            "jacobian", self._state(X), self.input_vector(t, rpm), self.parameter_vector(torque)
        )

    def mesh_deflection_coefficients(self, u, p) -> tuple[np.ndarray, float]:
        """(c, d) of delta = c . X + d at inputs u and parameters p: the mesh deflection is affine
        in the state (delta = Gamma q), so n + 1 evaluations give it exactly.

        Parameters
        ----------
        u : ndarray
            Inputs, in the generated code's input order (as `input_vector` gives them).
        p : ndarray
            Parameter values, in the generated code's parameter order (as `parameter_vector`
            gives them).

        Returns
        -------
        c : ndarray
            The mesh deflection's coefficient of each state, in `state_names` order.
        d : float
            Its value at the zero state.

        Examples
        --------
        >>> import modelgen
        >>> spur = modelgen.load_model(model="spur")
        >>> c, d = spur.mesh_deflection_coefficients(spur.mean_input_vector(), spur.parameter_vector(0.1))
        >>> c.tolist(), d  # delta is the state's first entry
        ([1.0, 0.0], 0.0)
        """
        n = len(self.state_names)
        d = float(np.ravel(self.backend("mesh_deflection", np.zeros(n), u, p))[0])
        c = np.array([float(np.ravel(self.backend("mesh_deflection", e, u, p))[0]) for e in np.eye(n)]) - d
        return c, d

    def linear_matrices(self, u=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """({M}, K_lin, C_lin) at inputs u (default: k_0 and the mean arm).

        The mass, stiffness and damping matrices of the system linearised at zero load, in the
        order of the generalised coordinates (the first half of `state_names`).

        Parameters
        ----------
        u : array_like, optional
            Inputs, in the generated code's input order (default: `mean_input_vector`).

        Returns
        -------
        tuple of ndarray
            M, K_lin and C_lin, each (n, n) with n the number of coordinates.

        Examples
        --------
        >>> import modelgen
        >>> M, K, C = modelgen.load_model(model="spur").linear_matrices()
        >>> M.tolist(), K.tolist(), C.tolist()
        ([[1.0]], [[1.0]], [[0.1]])
        >>> [m.shape for m in modelgen.load_model(case="unmodified").linear_matrices()]
        [(5, 5), (5, 5), (5, 5)]
        """
        u = self.mean_input_vector() if u is None else np.asarray(u, dtype=float)
        p = self.parameter_vector(0.0)
        return tuple(
            np.atleast_2d(self.backend(f"{m}_matrix", u, p)) for m in ("mass", "stiffness", "damping")
        )

    def natural_frequencies(self) -> np.ndarray:
        """Undamped natural frequencies in Hz (per unit time), ascending, of the system linearised at
        the inputs' means (k_0, the mean arm); a rigid-body mode (a free drivetrain rotation) is 0.

        Returns
        -------
        ndarray
            One frequency per generalised coordinate, from the eigenvalues of M^-1 K_lin
            (`linear_matrices`).

        Raises
        ------
        ModelgenError
            Where the matrices are not finite, the mass matrix is singular, or the system is not a
            stable undamped oscillator.

        Examples
        --------
        >>> import modelgen
        >>> face = modelgen.load_model(case="unmodified")
        >>> face.natural_frequencies().round(1).tolist()
        [966.9, 1294.7, 6502.9, 7051.0, 10422.7]
        """
        M, K, _ = self.linear_matrices()
        if not (np.all(np.isfinite(M)) and np.all(np.isfinite(K))):
            raise ModelgenError(
                f"model '{self.name}': the mass or stiffness matrix is not finite at these parameter values "
                "(a value too large or too small for double precision?)"
            )
        condition = np.linalg.cond(M)
        if not np.isfinite(condition) or condition > 1e12:
            weakest = self.state_names[int(np.argmin(np.abs(np.diag(M))))]
            raise ModelgenError(
                f"model '{self.name}': the mass matrix is singular to working precision (condition number "
                f"{condition:.3g}; smallest along '{weakest}'): check the masses and inertias"
            )
        eigenvalues = np.linalg.eigvals(np.linalg.solve(M, K))
        scale = np.max(np.abs(eigenvalues))
        rigid = np.abs(eigenvalues) <= 1e-12 * scale
        if np.max(np.abs(eigenvalues.imag)) > 1e-9 * scale or np.any((eigenvalues.real <= 0) & ~rigid):
            raise ModelgenError(
                f"the linearised system is not a stable undamped oscillator: eigenvalues {eigenvalues}"
            )
        return np.sort(np.sqrt(np.where(rigid, 0.0, eigenvalues.real))) / (2.0 * math.pi)


def _rebuild(recipe: Recipe) -> "Model":
    return load_model(
        recipe.params, model=recipe.model, case=recipe.case, overrides=recipe.own, backend=recipe.backend
    )


def _parameter_set(generated: GeneratedModel) -> ParameterSet:
    name = generated.drive.get("parameter_set")
    if name is None:
        return DeclaredValues(
            generated.name,
            generated.declared,
            generated.input_series,
            float(generated.drive["frequency_per_speed"]),
        )
    return parameter_sets.find(name)


def load_model(
    params: str | Path | ModelParameters | None = None,
    *,
    model: str | Path = DEFAULT_MODEL,
    case: object = None,
    overrides: Mapping[str, Any] | None = None,
    backend: str = "auto",
) -> Model:
    """A generated model ready to run, its values checked before any build.

    Parameters
    ----------
    params : path, ModelParameters or None
        A parameter file for the model's parameter set (None: the set's reference file, or the
        model file's declared defaults), or values a parameter set resolved already.
    model : str or Path
        A shipped model's name ('facegear', the default; 'facegear8', 'spur'), or the folder of a
        generated model (`modelgen regenerate --model FILE --out DIR` writes DIR/NAME).
    case : object, optional
        The parameter set's case (the face gear's 1, 2, 3 or 'unmodified'; default its first);
        models without cases take None.
    overrides : dict, optional
        Parameter values by name, over the file's.
    backend : {'auto', 'c', 'casadi'}
        'auto' compiles the generated C, or runs through CasADi where no compiler works (said once).

    Returns
    -------
    Model
        Its `state_names`, `rhs`, `jacobian`, `natural_frequencies`, inputs and parameters.

    Examples
    --------
    >>> import modelgen
    >>> spur = modelgen.load_model(model="spur", overrides={"zeta": 0.05})
    >>> spur.state_names
    ('delta', 'delta_dot')
    >>> float(spur.natural_frequencies()[0])  # 1/(2 pi) per unit time
    0.15915494309189535
    """
    generated = GeneratedModel.read(model)
    drive = generated.drive
    chosen = _parameter_set(generated)
    case = chosen.check_case(case)
    allowed = drive.get("cases")
    if allowed is not None and case not in allowed:
        raise ParameterError(
            f"case {case!r} is refused for model '{generated.name}': it allows "
            f"{', '.join(map(repr, allowed))} (its model file says why)"
        )
    # the model file's own parameters (those its parameter set does not supply, the load apart) take
    # their declared defaults or overrides; every other override goes to the parameter set
    overrides = dict(overrides or {})
    load = drive["load"]
    own_declared = tuple(d for d in generated.declared if d.name not in chosen.supplies and d.name != load)
    own = {k: overrides.pop(k) for k in list(overrides) if k in {d.name for d in own_declared}}
    if isinstance(params, ModelParameters):
        if params.parameter_set != chosen.name:
            raise ParameterError(
                f"model '{generated.name}' takes values of "
                f"{repr(chosen.name) if chosen.name else 'its model file'}, "
                f"these are of {repr(params.parameter_set) if params.parameter_set else 'a model file'}"
            )
        if overrides:
            raise ParameterError("overrides apply to a parameter file: pass a path or None with them")
        resolved = params
    else:
        resolved = chosen.resolve(params, overrides)
    owner = f"parameter set '{chosen.name}'" if chosen.name else f"model '{generated.name}'"
    # what the set supplies is checked as the model file's own values (its signs and ranges)
    base = check_supplied_values(
        owner, chosen.model_values(resolved), chosen.supplies, generated.declared, load
    )
    base.update(resolve(own_declared, None, own, model=generated.name).values)
    missing = [n for n in generated.parameters if n != load and n not in base]
    if missing:
        raise ParameterError(
            f"model '{generated.name}': parameter set {chosen.name or '(declared)'} gives no value to "
            f"{', '.join(missing)}, and the model file declares no default for it"
        )
    inputs = chosen.inputs(resolved, case)
    unknown = [n for n in generated.inputs if n not in inputs.series]
    if unknown:
        raise ParameterError(
            f"model '{generated.name}': parameter set {chosen.name or '(declared)'} supplies no "
            f"input {', '.join(unknown)}"
        )
    check_input_signs(owner, inputs.series, generated.input_signs)
    # asked now, so that a set's bad reference, range or marks is refused at load, not mid-run
    chosen.reference(resolved)
    check_loads(
        owner,
        chosen.operating_range(resolved).loads,
        next((d for d in generated.declared if d.name == load), None),
    )
    chosen.marked_speeds()
    log.info(
        "model %s%s: values from %s (%s), backend %s",
        generated.name,
        "" if case is None else f", case {case}",
        chosen.name or "its model file",
        resolved.path or "defaults",
        backend,
    )
    shipped = isinstance(model, str) and model == generated.name
    recipe = Recipe(model if shipped else str(generated.root.resolve()), resolved, case, own, backend)
    return Model(generated, _backend(generated, backend), chosen, resolved, case, inputs, base, recipe)
