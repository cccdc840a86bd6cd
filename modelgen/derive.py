"""Symbolic derivation (sympy): ModelSpec -> DerivedModel.

Stages, each a function below, in the paper's order:
  1. Lagrange's equations (eq 7) of T, V and the mesh dissipation -> M, K, Gamma, NF1, F_ex (eqs 5-16)
  2. reduction to the relative mesh coordinate (eqs 17-24), where the torsional coordinates
     carry no stiffness; otherwise the full coordinates are kept
  3. proportional damping C = alpha {M} + beta {K} (eq 25)
  4. the state equation, in physical time for the generated code and in tau = varpi t (eqs 26-28)
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from functools import lru_cache

import sympy as sp
from sympy.matrices.exceptions import NonInvertibleMatrixError

from modelgen.errors import DerivationError
from modelgen.spec import ModelSpec, Quantity

Matrix = sp.ImmutableMatrix


@dataclass(frozen=True)
class FullSystem:
    """Eq 16, M q'' + K q + Gamma^T (k_m f(delta) + c_m delta') = F_ex, in plain symbols."""

    coordinates: tuple[sp.Symbol, ...]
    velocities: tuple[sp.Symbol, ...]
    kinetic_energy: sp.Expr
    potential_energy: sp.Expr
    mesh_coordinate: sp.Expr
    lagrange_equations: tuple[sp.Expr, ...]  # eq 7, linear mesh (f(delta) = delta), lhs - Q
    mass: Matrix  # eq 9
    stiffness: Matrix  # eq 10
    gamma: Matrix  # eq 6, a row
    mesh_force: sp.Expr  # k_m f(delta) + c_m delta_dot, in the symbols delta, delta_dot
    external_force: Matrix  # eq 12 (times the excitation factor of eq 47)
    damping: Matrix  # alpha M + beta K, which eq 25 becomes after the reduction


@dataclass(frozen=True)
class ReducedSystem:
    """Eq 19, {M} x'' + C x' + {K} x + NF = F, in the coordinates the state equation uses."""

    reduced: bool  # True when eqs 17-24 applied, False when the full coordinates are kept
    reason: str
    coordinates: tuple[sp.Symbol, ...]
    velocities: tuple[sp.Symbol, ...]
    eliminated: tuple[str, ...]
    mass: Matrix  # eq 20
    stiffness: Matrix  # eq 21
    psi: sp.Expr  # eq 24 (0 when not reduced)
    mesh_column: Matrix  # NF = mesh_column * (k_m f(delta) + c_m delta_dot), eq 22
    force: Matrix  # eq 23 with eq 47
    damping: Matrix  # eq 25
    linear_stiffness: Matrix  # {K} + k_m * mesh_column * d(delta)/dx, at f(delta) = delta
    linear_damping: Matrix  # C + c_m * mesh_column * d(delta_dot)/dx_dot
    mesh_coordinate: sp.Expr  # delta in these coordinates
    mesh_velocity: sp.Expr


@dataclass(frozen=True)
class StateEquation:
    """Eqs 26-28. `rhs` and `jacobian` are in physical time; A_tau, B_tau in tau = varpi t."""

    state: tuple[sp.Symbol, ...]
    mesh_force: sp.Expr  # k_m f(delta) + c_m delta_dot in the state's coordinates
    rhs: Matrix
    jacobian: Matrix
    A_tau: Matrix
    B_tau: Matrix
    # (rhs, jacobian) with f(delta) forced to each branch of the backlash (Backlash.SIDES), for
    # integrators that locate the crossings of |delta| = B; empty without a nonlinearity
    sides: tuple[tuple[Matrix, Matrix], ...] = ()


@dataclass(frozen=True)
class DerivedModel:
    spec: ModelSpec
    full: FullSystem
    reduced: ReducedSystem
    state: StateEquation
    parameters: tuple[Quantity, ...]
    inputs: tuple[Quantity, ...]
    state_descriptions: tuple[tuple[str, str, str], ...]  # (name, description, unit) per state


def _plain_symbols(spec: ModelSpec) -> tuple[dict, tuple[sp.Symbol, ...], tuple[sp.Symbol, ...]]:
    """Replacement of q_i(t), q_i'(t) and the input functions by plain real symbols."""
    t = spec.time
    q = tuple(sp.Symbol(c.name, real=True) for c in spec.coordinates)
    qd = tuple(sp.Symbol(c.name + "_dot", real=True) for c in spec.coordinates)
    replace: dict = {}
    for c, qs, qds in zip(spec.coordinates, q, qd):
        replace[sp.Derivative(c.function, t)] = qds
    for c, qs in zip(spec.coordinates, q):
        replace[c.function] = qs
    for function, quantity in spec.inputs:
        replace[function] = quantity.symbol
    return replace, q, qd


def _plain(expr, replace: dict):
    """Apply the plain-symbol replacement, derivatives first."""
    derivs = {k: v for k, v in replace.items() if isinstance(k, sp.Derivative)}
    rest = {k: v for k, v in replace.items() if not isinstance(k, sp.Derivative)}
    return expr.xreplace(derivs).xreplace(rest)


def lagrange(spec: ModelSpec) -> FullSystem:
    """Stage 1: Lagrange's equations (eq 7) and their split into eqs 8-16."""
    t = spec.time
    qf = [c.function for c in spec.coordinates]
    qdf = [sp.diff(f, t) for f in qf]
    delta = spec.mesh_coordinate
    gamma_f = [sp.diff(delta, f) for f in qf]  # eq 6
    if any(g.has(*qf) for g in gamma_f):
        raise DerivationError("the mesh coordinate must be linear in the coordinates (eq 5)")
    k_m = spec.mesh_stiffness
    mesh_potential = sp.Rational(1, 2) * k_m * delta**2
    delta_dot_f = sum(g * v for g, v in zip(gamma_f, qdf))  # Gamma q' (the contact's velocity)
    dissipation = sp.Rational(1, 2) * spec.mesh_damping * delta_dot_f**2
    potential = spec.support_potential + mesh_potential
    equations = []
    for f, v in zip(qf, qdf):
        lhs = (
            sp.diff(sp.diff(spec.kinetic_energy, v), t)
            - sp.diff(spec.kinetic_energy, f)
            + sp.diff(potential, f)
            + sp.diff(dissipation, v)
            - sp.diff(spec.virtual_work, f)
        )
        equations.append(sp.expand(lhs))

    replace, q, qd = _plain_symbols(spec)
    qdd = [sp.Symbol(c.name + "_ddot", real=True) for c in spec.coordinates]
    acc = {sp.Derivative(f, (t, 2)): s for f, s in zip(qf, qdd)}
    plain_eqs = [_plain(e.xreplace(acc), replace) for e in equations]
    M = Matrix(plain_eqs).jacobian(qdd)
    grad_support = Matrix([sp.diff(spec.support_potential, f) for f in qf])
    K = Matrix(_plain(grad_support, replace)).jacobian(q)
    gamma = Matrix([[_plain(g, replace) for g in gamma_f]])
    F_ex = Matrix([_plain(sp.diff(spec.virtual_work, f), replace) for f in qf])
    if any(x.has(*q, *qd) for x in F_ex):
        raise DerivationError("the external forces must not depend on the coordinates")
    k_m_s = _plain(k_m, replace)
    c_m = spec.mesh_damping
    delta_plain = _plain(delta, replace)
    qv, qdv = Matrix(q), Matrix(qd)
    # The Lagrange equations must be exactly M q'' + K q + Gamma^T (k_m delta + c_m Gamma q') - F_ex:
    # anything else (a time-varying inertia, a velocity-dependent force) the split below would lose.
    assembled = M * Matrix(qdd) + K * qv + gamma.T * (k_m_s * delta_plain + c_m * (gamma * qdv)[0]) - F_ex
    residual = [sp.simplify(sp.expand(a - e)) for a, e in zip(assembled, plain_eqs)]
    if any(r != 0 for r in residual):
        raise DerivationError(f"Lagrange's equations have terms outside eqs 8-16: {residual}")
    if any(M[i, j].has(*q, *qd) for i in range(M.rows) for j in range(M.cols)):
        raise DerivationError("the mass matrix must be constant (eq 9)")

    delta_s, delta_dot_s = sp.Symbol("delta", real=True), sp.Symbol("delta_dot", real=True)
    f = spec.nonlinearity(delta_s) if spec.nonlinearity is not None else delta_s
    alpha, beta = spec.rayleigh
    return FullSystem(
        coordinates=q,
        velocities=qd,
        kinetic_energy=_plain(spec.kinetic_energy, replace),
        potential_energy=_plain(potential, replace),
        mesh_coordinate=delta_plain,
        lagrange_equations=tuple(plain_eqs),
        mass=M,
        stiffness=K,
        gamma=gamma,
        mesh_force=k_m_s * f + c_m * delta_dot_s,
        external_force=F_ex,
        damping=Matrix(alpha * M + beta * K),
    )


def reduce_to_mesh_coordinate(spec: ModelSpec, full: FullSystem) -> ReducedSystem:
    """Stage 2 (eqs 17-24) and 3 (eq 25).

    Coordinates that the support potential does not contain (the torsional ones) appear only
    through delta: they are replaced by delta itself, whose equation is Gamma q'' = Gamma M^-1
    (F_ex - K q - NF1) (eq 17), and the rigid-body rotation drops out. A model whose every
    coordinate carries stiffness keeps its full coordinates.
    """
    q, qd = full.coordinates, full.velocities
    n = len(q)
    eliminated = [i for i, c in enumerate(spec.coordinates) if not spec.support_potential.has(c.function)]
    retained = [i for i in range(n) if i not in eliminated]
    alpha, beta = spec.rayleigh
    k_m = _plain(spec.mesh_stiffness, _plain_symbols(spec)[0])
    c_m = spec.mesh_damping
    M, K, G, F = full.mass, full.stiffness, full.gamma, full.external_force

    def finish(x, xd, Mr, Kr, psi, col, Fr, d_delta, reduced, reason, names):
        C = Matrix(alpha * Mr + beta * Kr)
        delta_x = sum(d * xi for d, xi in zip(d_delta, x))
        delta_xd = sum(d * xi for d, xi in zip(d_delta, xd))
        row = Matrix([list(d_delta)])
        return ReducedSystem(
            reduced=reduced,
            reason=reason,
            coordinates=tuple(x),
            velocities=tuple(xd),
            eliminated=tuple(names),
            mass=Matrix(Mr),
            stiffness=Matrix(Kr),
            psi=psi,
            mesh_column=Matrix(col),
            force=Matrix(Fr),
            damping=C,
            linear_stiffness=Matrix(Kr + k_m * Matrix(col) * row),
            linear_damping=Matrix(C + c_m * Matrix(col) * row),
            mesh_coordinate=delta_x,
            mesh_velocity=delta_xd,
        )

    gamma_e = [G[i] for i in eliminated]
    coupled = any(M[i, j] != 0 for i in retained for j in eliminated)
    if not eliminated or all(g == 0 for g in gamma_e) or coupled:
        why = (
            "every coordinate carries support stiffness"
            if not eliminated
            else "the stiffness-free coordinates do not enter the mesh coordinate"
            if all(g == 0 for g in gamma_e)
            else "the mass matrix couples the stiffness-free coordinates to the others"
        )
        return finish(q, qd, M, K, 0, G.T, F, list(G), False, f"The full coordinates are kept: {why}.", [])

    Minv = _inverse(spec, M, "the mass matrix (eq 9)")
    g = sp.simplify((G * Minv * G.T)[0, 0])
    psi = sp.expand((G * Minv * K * Matrix(q))[0, 0])  # eq 24
    if psi.has(*(q[i] for i in eliminated)):
        raise DerivationError("Psi (eq 24) depends on an eliminated coordinate")
    # the reduced state's mesh coordinate, named as the model file says ([mesh] coordinate_name)
    name = spec.mesh_coordinate_name
    delta, delta_dot = sp.Symbol(name, real=True), sp.Symbol(name + "_dot", real=True)
    x = [q[i] for i in retained] + [delta]
    xd = [qd[i] for i in retained] + [delta_dot]
    nr = len(retained)
    Mr = sp.zeros(nr + 1, nr + 1)
    Kr = sp.zeros(nr + 1, nr + 1)
    for a, i in enumerate(retained):
        for b, j in enumerate(retained):
            Mr[a, b] = M[i, j]
            Kr[a, b] = K[i, j]
        Kr[nr, a] = sp.diff(psi, q[i])  # eq 21, last row
    Mr[nr, nr] = 1  # eq 20
    col = [G[i] for i in retained] + [g]  # eq 22
    Fr = [F[i] for i in retained] + [sp.expand((G * Minv * F)[0, 0])]  # eqs 23, 47
    names = [spec.coordinates[i].name for i in eliminated]
    reason = (
        f"The coordinates {', '.join(names)} carry no support stiffness (they are absent from V "
        f"but for the mesh term), so they enter the equations only through delta: the reduction replaces "
        f"them by delta, and any rigid-body motion that leaves delta unchanged drops out."
    )
    return finish(x, xd, Mr, Kr, psi, col, Fr, [0] * nr + [1], True, reason, names)


def state_equation(spec: ModelSpec, full: FullSystem, red: ReducedSystem) -> StateEquation:
    """Stage 4: X = (x, x') (eq 27); X' = A X + B (F - NF) (eqs 26, 28)."""
    x, xd = Matrix(red.coordinates), Matrix(red.velocities)
    mesh = full.mesh_force.xreplace(
        {
            sp.Symbol("delta", real=True): red.mesh_coordinate,
            sp.Symbol("delta_dot", real=True): red.mesh_velocity,
        }
    )
    Minv = _inverse(spec, red.mass, "the reduced mass matrix (eq 20)")
    acc = Minv * (red.force - red.mesh_column * mesh - red.damping * xd - red.stiffness * x)
    rhs = Matrix([*xd, *acc])
    X = (*red.coordinates, *red.velocities)
    n = len(red.coordinates)
    w = spec.nondimensional_frequency
    A = sp.zeros(2 * n, 2 * n)
    A[:n, n:] = sp.eye(n)
    A[n:, :n] = -Minv * red.stiffness / w**2
    A[n:, n:] = -Minv * red.damping / w
    B = sp.zeros(2 * n, n)
    B[n:, :] = Minv / w**2
    sides = []
    if spec.nonlinearity is not None:  # the right-hand side on each side of the backlash, smooth beyond it
        delta_s = sp.Symbol("delta", real=True)
        for branch in spec.nonlinearity.branches(delta_s):
            forced = full.mesh_force.xreplace({spec.nonlinearity(delta_s): branch}).xreplace(
                {delta_s: red.mesh_coordinate, sp.Symbol("delta_dot", real=True): red.mesh_velocity}
            )
            side = Matrix(
                [*xd, *(Minv * (red.force - red.mesh_column * forced - red.damping * xd - red.stiffness * x))]
            )
            sides.append((side, Matrix(side.jacobian(X))))
    return StateEquation(
        state=X,
        mesh_force=mesh,
        rhs=rhs,
        jacobian=Matrix(rhs.jacobian(X)),
        A_tau=Matrix(A),
        B_tau=Matrix(B),
        sides=tuple(sides),
    )


def _inverse(spec: ModelSpec, matrix: Matrix, what: str) -> Matrix:
    """matrix^-1, or the package's error (a model file's loader proves or checks it positive definite first)."""
    try:
        return matrix.inv()
    except NonInvertibleMatrixError:
        raise DerivationError(
            f"model '{spec.name}': {what} is singular (its determinant is 0): every coordinate "
            "needs kinetic energy of its own"
        ) from None


def _check_constants(spec: ModelSpec, state: StateEquation, red: ReducedSystem) -> None:
    """Every number of the derived equations is a double the C compiler accepts: combining the
    energies can make one the file's own constants were not (1e-300 mass, 1e300 force)."""
    big, small = sys.float_info.max, sys.float_info.min
    matrices = {
        "rhs": state.rhs,
        "jacobian": state.jacobian,
        "mass matrix": red.mass,
        "stiffness matrix": red.linear_stiffness,
        "damping matrix": red.linear_damping,
        "mesh force": Matrix([state.mesh_force]),
        "mesh deflection": Matrix([red.mesh_coordinate]),
    }
    for i, (rhs, jac) in enumerate(state.sides):
        matrices[f"rhs ({i})"], matrices[f"jacobian ({i})"] = rhs, jac
    for what, matrix in matrices.items():
        for number in matrix.atoms(sp.Number):
            parts = (number.p, number.q) if number.is_Rational else (number,)
            if any(abs(x) > big or (x != 0 and abs(x) < small) for x in (*parts, number)):
                raise DerivationError(
                    f"model '{spec.name}': the derived {what} holds the constant {sp.N(number, 3)}, "
                    "outside the range of a double: rescale the model's units"
                )


@lru_cache(maxsize=16)
def _stages(spec: ModelSpec) -> tuple[FullSystem, ReducedSystem, StateEquation]:
    """The four stages of one spec, kept for the process: an equal spec (frozen, compared by its
    sympy expressions) derives the same equations, so `regenerate --check`, a test session or a
    notebook that derives a model again pays sympy's seconds once."""
    full = lagrange(spec)  # energies -> eqs 8-16
    red = reduce_to_mesh_coordinate(spec, full)  # eqs 8-16 -> eqs 19-25
    state = state_equation(spec, full, red)  # eqs 19-25 -> eqs 26-28
    _check_constants(spec, state, red)
    return full, red, state


def derive(spec: ModelSpec) -> DerivedModel:
    """ModelSpec -> DerivedModel, through the four stages above."""
    full, red, state = _stages(spec)
    described = {c.name: (c.description, c.unit) for c in spec.coordinates}
    described[spec.mesh_coordinate_name] = (spec.mesh_coordinate_description, spec.mesh_coordinate_unit)
    rows = []
    for s in red.coordinates:
        desc, unit = described[s.name]
        rows.append((s.name, desc, unit))
    for s in red.coordinates:
        desc, unit = described[s.name]
        rows.append(
            (s.name + "_dot", f"rate of {s.name}", "1" if unit == "1" else unit + "/s")
        )  # nondimensional: per unit time
    return DerivedModel(
        spec=spec,
        full=full,
        reduced=red,
        state=state,
        parameters=spec.parameters,
        inputs=tuple(qty for _, qty in spec.inputs),
        state_descriptions=tuple(rows),
    )
