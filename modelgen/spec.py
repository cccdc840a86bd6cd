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


Term = float | str  # a number, or the name of a parameter


@dataclass(frozen=True)
class InputSeries:
    """An input as mean + sum cos_r cos(r theta) + sin_r sin(r theta) in the mesh phase theta;
    each coefficient a number or a parameter's name (the runtime evaluates it)."""

    mean: Term
    cos: tuple[Term, ...] = ()
    sin: tuple[Term, ...] = ()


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
    frequency_per_speed: float | None = None  # Hz per speed unit; None: from the parameter set
    load: str = "load"
    load_unit: str = "1"
    parameter_set: str | None = None
    cases: tuple | None = None  # the parameter set's cases this model allows (None: all)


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

    def branches(self, delta: sp.Expr) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
        """f(delta) on each side, in the order of SIDES: each a smooth function beyond its side."""
        B = self.half_backlash
        return (delta - B, sp.Integer(0), delta + B)


@dataclass(frozen=True)
class ModelSpec:
    """A gear drive as data: the inputs of Lagrange's equations (eq 7) and of the mesh law.

    The mesh force along the line of action is k_m(t) f(delta) + c_m delta_dot (eq 15), with
    delta the mesh coordinate; the mesh potential 1/2 k_m delta^2 (part of eq 3) is kept
    apart from the support potential so that f can replace delta in it.
    """

    name: str
    title: str
    source: str
    time: sp.Symbol
    coordinates: tuple[Coordinate, ...]
    kinetic_energy: sp.Expr
    support_potential: sp.Expr
    mesh_coordinate: sp.Expr
    mesh_stiffness: sp.Expr  # an input function of time, k_m(t)
    mesh_damping: sp.Expr  # c_m, a parameter or an expression of parameters
    nonlinearity: Backlash | None
    virtual_work: sp.Expr  # of the external torques: its gradient is F_ex (eq 12)
    rayleigh: tuple[sp.Expr, sp.Expr]  # alpha, beta of eq 25 (zeros: no proportional damping)
    nondimensional_frequency: sp.Symbol  # varpi of tau = varpi t (eq 26)
    parameters: tuple[Quantity, ...]  # order = order of the generated parameter vector p
    inputs: tuple[tuple[sp.Expr, Quantity], ...]  # (input function of time, its plain symbol)
    mesh_coordinate_name: str = "delta"
    mesh_coordinate_description: str = "displacement along the line of action"
    mesh_coordinate_unit: str = "m"
    drive: Drive = Drive()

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
            sp.srepr(self.mesh_coordinate),
            sp.srepr(self.mesh_stiffness),
            sp.srepr(self.mesh_damping),
            "none" if self.nonlinearity is None else sp.srepr(self.nonlinearity.half_backlash),
            sp.srepr(self.virtual_work),
            *map(sp.srepr, self.rayleigh),
            sp.srepr(self.nondimensional_frequency),
            *(q.text() for q in self.parameters),
            *(sp.srepr(f) + q.text() for f, q in self.inputs),
            self.mesh_coordinate_name,
            self.mesh_coordinate_description,
            self.mesh_coordinate_unit,
            repr(self.drive),
        ]
        return "\n".join(parts)
