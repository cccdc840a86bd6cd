"""What a model is: coordinates, energies, mesh coordinate, nonlinearity, inputs and parameters.

A `ModelSpec` is plain frozen data holding sympy expressions; `modelgen.derive` turns it into
equations of motion. It says nothing of how the equations are reduced, printed or compiled.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp


@dataclass(frozen=True)
class Quantity:
    """A named symbol of the equations with its meaning and unit (a parameter or an input)."""

    symbol: sp.Symbol
    description: str
    unit: str
    default: float | None = None  # parameters: the value a run uses unless given another
    bounds: tuple[float, float] | None = None  # parameters: the allowed closed range
    series: "InputSeries | None" = None  # inputs: the input as a series in the mesh phase

    @property
    def name(self) -> str:
        return self.symbol.name

    def text(self) -> str:
        return f"{sp.srepr(self.symbol)}|{self.description}|{self.unit}|{self.default!r}|{self.bounds!r}|{self.series!r}"


@dataclass(frozen=True)
class ParameterExpression:
    """An expression of parameters (numbers, pi, arithmetic) as the model file wrote it, with its
    tree: nested tuples the runtime evaluates without sympy (`modelgen.parameter_expressions`)."""

    text: str
    tree: tuple


Term = float | str | ParameterExpression  # a number, the name of a parameter, or an expression of them


@dataclass(frozen=True)
class RectangularWave:
    """A mesh stiffness as a rectangular wave: n + 1 tooth pairs in contact for the fraction
    contact_ratio - n of each mesh period (n = floor(contact_ratio), from the period's start), n
    pairs for the rest; `variation` is the step between the two (peak to peak), and the series
    keeps `harmonics` harmonics of it."""

    contact_ratio: Term
    variation: Term
    harmonics: int


@dataclass(frozen=True)
class InputSeries:
    """An input as mean + sum cos_r cos(r theta') + sin_r sin(r theta') in the mesh phase
    theta' = theta - 2 pi phase (phase in mesh periods: planet mesh phasing); each coefficient a
    number, a parameter's name or an expression of parameters (the runtime evaluates it), or the
    harmonics of a rectangular wave around the mean."""

    mean: Term
    cos: tuple[Term, ...] = ()
    sin: tuple[Term, ...] = ()
    wave: RectangularWave | None = None
    phase: Term = 0.0


@dataclass(frozen=True)
class Drive:
    """How a run's speed and load enter the model.

    The mesh (excitation) frequency is f = frequency_per_speed * speed; a run's load sets the
    parameter `load`. `parameter_set` names an installed parameter set (`modelgen.parameter_sets`)
    that supplies the parameters and the inputs (the face gear's cases); without it, the model
    file's defaults and input series do.
    """

    speed: str = "speed"
    speed_unit: str = "1"
    speed_description: str = "speed"
    frequency_per_speed: float | ParameterExpression | None = (
        None  # Hz per speed unit; None: from the parameter set
    )
    load: str = "load"
    load_unit: str = "1"
    parameter_set: str | None = None
    cases: tuple | None = None  # the parameter set's cases this model allows (None: all)
    speed_range: tuple[float, float] | None = (
        None  # the model's operating range of speeds (a sweep's default)
    )


@dataclass(frozen=True)
class PublishedFrequencies:
    """A model file's [reference]: published natural frequencies of its default values, mode by
    mode in ascending order (Lin & Parker's table for the planetary sets), which `modes` prints
    beside the model's while no value but the load differs from its default."""

    label: str  # the column's name: "Lin & Parker 1999"
    natural_frequencies_hz: tuple[float, ...]
    note: str = ""  # where they come from


@dataclass(frozen=True)
class Family:
    """Members written once in a model file ([families.NAME]): for each repeated key of a section,
    its members' names in order (planet 1 .. N's zeta, eta, u; psi; k_s, k_r; the sun and ring
    meshes). What their equations share is for the emission to find (`modelgen.emit.families`)."""

    name: str
    count: int
    coordinates: tuple[tuple[str, ...], ...] = ()
    parameters: tuple[tuple[str, ...], ...] = ()
    inputs: tuple[tuple[str, ...], ...] = ()
    meshes: tuple[tuple[str, ...], ...] = ()


@dataclass(frozen=True)
class Coordinate:
    """A generalised coordinate q_i(t) with its meaning and unit."""

    function: sp.Function  # an applied undefined function of time, q_i(t)
    description: str
    unit: str

    @property
    def name(self) -> str:
        return self.function.func.__name__


@dataclass(frozen=True)
class Backlash:
    """Eq 14: the piecewise-linear dead zone f(delta) of half-width `half_backlash`."""

    half_backlash: sp.Symbol

    SIDES = ("above", "gap", "below")  # delta > B, |delta| <= B, delta < -B

    def __call__(self, delta: sp.Expr) -> sp.Expr:
        B = self.half_backlash
        return sp.Piecewise((delta - B, delta > B), (delta + B, delta < -B), (0, True))


@dataclass(frozen=True)
class Mesh:
    """One gear mesh: its deflection along the line of action (linear in the coordinates, eq 4),
    its stiffness input k_i(t), its damping c_i and its nonlinearity; the force it transmits is
    k_i(t) f_i(delta_i) + c_i delta_i_dot (eq 15)."""

    name: str  # the mesh's name ([meshes.NAME]; the one [mesh]: its coordinate_name, delta by default)
    coordinate: sp.Expr  # delta_i in the coordinates q_i(t)
    stiffness: sp.Expr  # an input function of time, k_i(t)
    damping: sp.Expr  # c_i, a parameter or an expression of parameters
    nonlinearity: Backlash | None
    description: str = "displacement along the line of action"
    unit: str = "m"
    section: str = "[mesh]"  # where the model file declares it, for messages ("[meshes.sun_1]")

    def text(self) -> str:
        backlash = "none" if self.nonlinearity is None else sp.srepr(self.nonlinearity.half_backlash)
        return "|".join(
            (
                self.name,
                sp.srepr(self.coordinate),
                sp.srepr(self.stiffness),
                sp.srepr(self.damping),
                backlash,
                self.description,
                self.unit,
            )
        )


@dataclass(frozen=True)
class ModelSpec:
    """A gear drive as data: the inputs of Lagrange's equations (eq 7) and of the mesh law.

    Each mesh's force along its line of action is k_i(t) f(delta_i) + c_i delta_i_dot (eq 15), with
    delta_i its deflection; the mesh potentials 1/2 k_i delta_i^2 (part of eq 3) are kept apart from
    the support potential so that f can replace delta in them. One mesh is the paper's case; a
    planetary gear set has 2N.
    """

    name: str
    title: str
    source: str
    time: sp.Symbol
    coordinates: tuple[Coordinate, ...]
    kinetic_energy: sp.Expr
    support_potential: sp.Expr
    meshes: tuple[Mesh, ...]
    virtual_work: sp.Expr  # of the external torques: its gradient is F_ex (eq 12)
    rayleigh: tuple[sp.Expr, sp.Expr]  # alpha, beta of eq 25 (zeros: no proportional damping)
    nondimensional_frequency: sp.Symbol  # varpi of tau = varpi t (eq 26)
    parameters: tuple[Quantity, ...]  # order = order of the generated parameter vector p
    inputs: tuple[tuple[sp.Expr, Quantity], ...]  # (input function of time, its plain symbol)
    drive: Drive = Drive()
    reference: PublishedFrequencies | None = None
    families: tuple[Family, ...] = ()

    # the first mesh, by the names of the one-mesh model (the paper's eqs speak of one mesh)
    @property
    def mesh(self) -> Mesh:
        return self.meshes[0]

    @property
    def mesh_coordinate(self) -> sp.Expr:
        return self.meshes[0].coordinate

    @property
    def mesh_stiffness(self) -> sp.Expr:
        return self.meshes[0].stiffness

    @property
    def mesh_damping(self) -> sp.Expr:
        return self.meshes[0].damping

    @property
    def nonlinearity(self) -> Backlash | None:
        return self.meshes[0].nonlinearity

    @property
    def mesh_coordinate_name(self) -> str:
        return self.meshes[0].name

    @property
    def mesh_coordinate_description(self) -> str:
        return self.meshes[0].description

    @property
    def mesh_coordinate_unit(self) -> str:
        return self.meshes[0].unit

    def canonical_text(self) -> str:
        """A stable text of everything the derivation reads, for the hash of generated code."""
        parts = [
            self.name,
            self.title,
            self.source,
            sp.srepr(self.time),
            *(sp.srepr(c.function) + c.description + c.unit for c in self.coordinates),
            sp.srepr(self.kinetic_energy),
            sp.srepr(self.support_potential),
            *(m.text() for m in self.meshes),
            sp.srepr(self.virtual_work),
            *map(sp.srepr, self.rayleigh),
            sp.srepr(self.nondimensional_frequency),
            *(q.text() for q in self.parameters),
            *(sp.srepr(f) + q.text() for f, q in self.inputs),
            repr(self.drive),
            *(() if self.reference is None else (repr(self.reference),)),
            *map(repr, self.families),
        ]
        return "\n".join(parts)
