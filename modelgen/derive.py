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
    gamma: Matrix  # eq 6, a row per mesh
    mesh_force: sp.Expr  # k_m f(delta) + c_m delta_dot, in the symbols delta, delta_dot (the first mesh)
    external_force: Matrix  # eq 12 (times the excitation factor of eq 47)
    damping: Matrix  # alpha M + beta K, which eq 25 becomes after the reduction
    mesh_coordinates: tuple[sp.Expr, ...] = ()  # delta_i = Gamma_i q, per mesh
    mesh_forces: tuple[sp.Expr, ...] = ()  # k_i f(delta_i) + c_i delta_i_dot in mesh_symbols, per mesh
    mesh_symbols: tuple[tuple[sp.Symbol, sp.Symbol], ...] = ()  # (delta_i, delta_i_dot), per mesh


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
    mesh_column: Matrix  # NF = mesh_column * (k_i f(delta_i) + c_i delta_i_dot), eq 22: a column per mesh
    force: Matrix  # eq 23 with eq 47
    damping: Matrix  # eq 25
    linear_stiffness: Matrix  # {K} + k_m * mesh_column * d(delta)/dx, at f(delta) = delta
    linear_damping: Matrix  # C + c_m * mesh_column * d(delta_dot)/dx_dot
    mesh_coordinate: sp.Expr  # delta in these coordinates (the first mesh)
    mesh_velocity: sp.Expr
    mesh_coordinates: tuple[sp.Expr, ...] = ()  # delta_i in these coordinates, per mesh
    mesh_velocities: tuple[sp.Expr, ...] = ()


@dataclass(frozen=True)
class StateEquation:
    """Eqs 26-28. `rhs` and `jacobian` are in physical time; A_tau, B_tau in tau = varpi t."""

    state: tuple[sp.Symbol, ...]
    mesh_force: sp.Expr  # k_m f(delta) + c_m delta_dot in the state's coordinates
    rhs: Matrix
    jacobian: Matrix
    A_tau: Matrix
    B_tau: Matrix
    mesh_forces: tuple[sp.Expr, ...] = ()  # per mesh, in the state's coordinates
    # with a backlash: (rhs, jacobian) with each mesh's f(delta_i) forced to w_i (delta_i - o_i B_i),
    # w_i = 1, o_i = +-1 in contact above or below, w_i = 0 in the gap: one function for every
    # combination of sides (3^n of them), its weights (w_1 .. w_n, o_1 .. o_n) an argument, smooth
    # in the state for fixed weights, for the integrators that locate the crossings of |delta_i| = B_i
    forced: tuple[Matrix, Matrix] | None = None
    weights: tuple[sp.Symbol, ...] = ()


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
    gammas_f = [[sp.diff(mesh.coordinate, f) for f in qf] for mesh in spec.meshes]  # eq 6, per mesh
    if any(g.has(*qf) for row in gammas_f for g in row):
        raise DerivationError("the mesh coordinate must be linear in the coordinates (eq 5)")
    mesh_potential = sum(
        (sp.Rational(1, 2) * mesh.stiffness * mesh.coordinate**2 for mesh in spec.meshes), sp.S.Zero
    )
    dissipation = sum(
        (
            sp.Rational(1, 2)
            * mesh.damping
            * sum(g * v for g, v in zip(row, qdf)) ** 2  # Gamma q': the contact's velocity
            for mesh, row in zip(spec.meshes, gammas_f)
        ),
        sp.S.Zero,
    )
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
    gamma = Matrix([[_plain(g, replace) for g in row] for row in gammas_f])
    F_ex = Matrix([_plain(sp.diff(spec.virtual_work, f), replace) for f in qf])
    if any(x.has(*q, *qd) for x in F_ex):
        raise DerivationError("the external forces must not depend on the coordinates")
    qv, qdv = Matrix(q), Matrix(qd)
    deltas = [_plain(mesh.coordinate, replace) for mesh in spec.meshes]
    # The Lagrange equations must be exactly M q'' + K q + sum Gamma_i^T (k_i delta_i + c_i Gamma_i q')
    # - F_ex: anything else (a time-varying inertia, a velocity-dependent force) the split would lose.
    assembled = M * Matrix(qdd) + K * qv - F_ex
    for i, (mesh, delta_plain) in enumerate(zip(spec.meshes, deltas)):
        row = gamma[i, :]
        assembled += row.T * (_plain(mesh.stiffness, replace) * delta_plain + mesh.damping * (row * qdv)[0])
    residual = [sp.expand(a - e) for a, e in zip(assembled, plain_eqs)]
    residual = [r if r == 0 else sp.simplify(r) for r in residual]  # simplify only what expand leaves
    if any(r != 0 for r in residual):
        raise DerivationError(f"Lagrange's equations have terms outside eqs 8-16: {residual}")
    if any(M[i, j].has(*q, *qd) for i in range(M.rows) for j in range(M.cols)):
        raise DerivationError("the mass matrix must be constant (eq 9)")

    symbols = _mesh_symbols(spec)
    forces = []
    for mesh, (delta_s, delta_dot_s) in zip(spec.meshes, symbols):
        f = mesh.nonlinearity(delta_s) if mesh.nonlinearity is not None else delta_s
        forces.append(_plain(mesh.stiffness, replace) * f + mesh.damping * delta_dot_s)
    alpha, beta = spec.rayleigh
    return FullSystem(
        coordinates=q,
        velocities=qd,
        kinetic_energy=_plain(spec.kinetic_energy, replace),
        potential_energy=_plain(potential, replace),
        mesh_coordinate=deltas[0],
        lagrange_equations=tuple(plain_eqs),
        mass=M,
        stiffness=K,
        gamma=gamma,
        mesh_force=forces[0],
        external_force=F_ex,
        damping=Matrix(alpha * M + beta * K),
        mesh_coordinates=tuple(deltas),
        mesh_forces=tuple(forces),
        mesh_symbols=symbols,
    )


def _mesh_symbols(spec: ModelSpec) -> tuple[tuple[sp.Symbol, sp.Symbol], ...]:
    """(delta_i, delta_i_dot) of each mesh: delta, delta_dot for one mesh (the paper's), else named by
    the meshes (delta_sun_1, ...)."""
    if len(spec.meshes) == 1:
        return ((sp.Symbol("delta", real=True), sp.Symbol("delta_dot", real=True)),)
    return tuple(
        (sp.Symbol(f"delta_{m.name}", real=True), sp.Symbol(f"delta_{m.name}_dot", real=True))
        for m in spec.meshes
    )


def reduce_to_mesh_coordinate(spec: ModelSpec, full: FullSystem) -> ReducedSystem:
    """Stage 2 (eqs 17-24) and 3 (eq 25).

    Coordinates that the support potential does not contain (the torsional ones) appear only
    through the mesh deflections: they are replaced by the deflections themselves, whose equations
    are Gamma q'' = Gamma M^-1 (F_ex - K q - NF1) (eq 17, a row per mesh), and the rigid-body
    rotation drops out. A model whose every coordinate carries stiffness keeps its full coordinates.
    """
    q, qd = full.coordinates, full.velocities
    n, meshes = len(q), len(spec.meshes)
    eliminated = [i for i, c in enumerate(spec.coordinates) if not spec.support_potential.has(c.function)]
    retained = [i for i in range(n) if i not in eliminated]
    replace = _plain_symbols(spec)[0]
    k = [_plain(mesh.stiffness, replace) for mesh in spec.meshes]
    c = [mesh.damping for mesh in spec.meshes]
    M, K, G, F = full.mass, full.stiffness, full.gamma, full.external_force

    def finish(x, xd, Mr, Kr, psi, col, Fr, d_delta, reduced, reason, names):
        linear = _linear_matrices(spec, k, c, Mr, Kr, Matrix(col), d_delta)
        deltas = tuple(sum(di * xi for di, xi in zip(d, x)) for d in d_delta)
        velocities = tuple(sum(di * xi for di, xi in zip(d, xd)) for d in d_delta)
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
            damping=linear[0],
            linear_stiffness=linear[1],
            linear_damping=linear[2],
            mesh_coordinate=deltas[0],
            mesh_velocity=velocities[0],
            mesh_coordinates=deltas,
            mesh_velocities=velocities,
        )

    gamma_e = [G[r, i] for r in range(meshes) for i in eliminated]
    why = _kept_reason(spec, M, gamma_e, retained, eliminated)
    if why is not None:
        rows = [list(G[r, :]) for r in range(meshes)]
        return finish(q, qd, M, K, 0, G.T, F, rows, False, f"The full coordinates are kept: {why}.", [])
    Minv = _inverse(spec, M, "the mass matrix (eq 9)")
    g = (G * Minv * G.T).applyfunc(sp.simplify)  # eq 22's last block
    if meshes > 1 and g.rank(simplify=True) < meshes:
        raise DerivationError(
            f"model '{spec.name}': the mesh deflections are not independent through the stiffness-free "
            "coordinates (Gamma M^-1 Gamma^T is singular), so they cannot replace them: give those "
            "coordinates a support (a torsional spring, a speed controller)"
        )
    psi = [sp.expand((G[r, :] * Minv * K * Matrix(q))[0, 0]) for r in range(meshes)]  # eq 24
    if any(p.has(*(q[i] for i in eliminated)) for p in psi):
        raise DerivationError("Psi (eq 24) depends on an eliminated coordinate")
    # the reduced state's mesh coordinates, named as the model file says ([mesh] coordinate_name,
    # or the meshes' names)
    deltas = [sp.Symbol(mesh.name, real=True) for mesh in spec.meshes]
    deltas_dot = [sp.Symbol(mesh.name + "_dot", real=True) for mesh in spec.meshes]
    x = [q[i] for i in retained] + deltas
    xd = [qd[i] for i in retained] + deltas_dot
    nr = len(retained)
    Mr = sp.zeros(nr + meshes, nr + meshes)
    Kr = sp.zeros(nr + meshes, nr + meshes)
    for a, i in enumerate(retained):
        for b, j in enumerate(retained):
            Mr[a, b] = M[i, j]
            Kr[a, b] = K[i, j]
        for r in range(meshes):
            Kr[nr + r, a] = sp.diff(psi[r], q[i])  # eq 21, last rows
    for r in range(meshes):
        Mr[nr + r, nr + r] = 1  # eq 20
    col = sp.zeros(nr + meshes, meshes)  # eq 22
    for r in range(meshes):
        for a, i in enumerate(retained):
            col[a, r] = G[r, i]
        for s_ in range(meshes):
            col[nr + s_, r] = g[s_, r]
    Fr = [F[i] for i in retained] + [
        sp.expand((G[r, :] * Minv * F)[0, 0]) for r in range(meshes)
    ]  # eqs 23, 47
    names = [spec.coordinates[i].name for i in eliminated]
    which = "delta" if meshes == 1 else "the mesh deflections"
    reason = (
        f"The coordinates {', '.join(names)} carry no support stiffness (they are absent from V "
        f"but for the mesh term), so they enter the equations only through {which}: the reduction replaces "
        f"them by {which}, and any rigid-body motion that leaves {which} unchanged drops out."
    )
    d_delta = [[0] * nr + [1 if s_ == r else 0 for s_ in range(meshes)] for r in range(meshes)]
    return finish(
        x, xd, Mr, Kr, psi[0] if meshes == 1 else Matrix(psi), col, Fr, d_delta, True, reason, names
    )


def _linear_matrices(spec: ModelSpec, k, c, Mr, Kr, col: Matrix, d_delta) -> tuple[Matrix, Matrix, Matrix]:
    """C = alpha {M} + beta {K} (eq 25) and the system linearised at f(delta) = delta: {K} and C plus
    each mesh's stiffness and damping along its column and row (eqs 21-22)."""
    alpha, beta = spec.rayleigh
    C = Matrix(alpha * Mr + beta * Kr)
    rows = [Matrix([list(d)]) for d in d_delta]
    meshes, size = len(spec.meshes), Mr.shape[0]
    if meshes == 1:  # the paper's one mesh, as eqs 21-22 write it
        K_lin, C_lin = Kr + k[0] * col * rows[0], C + c[0] * col * rows[0]
    else:
        K_lin = Kr + sum((k[i] * col[:, i] * rows[i] for i in range(meshes)), sp.zeros(size, size))
        C_lin = C + sum((c[i] * col[:, i] * rows[i] for i in range(meshes)), sp.zeros(size, size))
    return C, Matrix(K_lin), Matrix(C_lin)


def _kept_reason(
    spec: ModelSpec, M: Matrix, gamma_e: list, retained: list[int], eliminated: list[int]
) -> str | None:
    """Why the full coordinates are kept (None: the reduction applies)."""
    meshes = len(spec.meshes)
    if not eliminated:
        return "every coordinate carries support stiffness"
    if all(g == 0 for g in gamma_e):
        return "the stiffness-free coordinates do not enter the mesh coordinate"
    if any(M[i, j] != 0 for i in retained for j in eliminated):
        return "the mass matrix couples the stiffness-free coordinates to the others"
    if meshes > 1 and (meshes > len(eliminated) or Matrix(meshes, len(eliminated), gamma_e).rank() < meshes):
        return (
            f"the {meshes} mesh deflections cannot replace the {len(eliminated)} stiffness-free "
            f"coordinates ({', '.join(spec.coordinates[i].name for i in eliminated)}): they are "
            "not independent functions of them"
        )
    return None


def state_equation(spec: ModelSpec, full: FullSystem, red: ReducedSystem) -> StateEquation:
    """Stage 4: X = (x, x') (eq 27); X' = A X + B (F - NF) (eqs 26, 28)."""
    to_state = {}
    for (delta_s, delta_dot_s), d, dd in zip(full.mesh_symbols, red.mesh_coordinates, red.mesh_velocities):
        to_state[delta_s], to_state[delta_dot_s] = d, dd
    forces = tuple(force.xreplace(to_state) for force in full.mesh_forces)
    Minv = _inverse(spec, red.mass, "the reduced mass matrix (eq 20)")
    rhs = _state_rhs(red, Minv, forces)
    X = (*red.coordinates, *red.velocities)
    n = len(red.coordinates)
    w = spec.nondimensional_frequency
    A = sp.zeros(2 * n, 2 * n)
    A[:n, n:] = sp.eye(n)
    A[n:, :n] = -Minv * red.stiffness / w**2
    A[n:, n:] = -Minv * red.damping / w
    B = sp.zeros(2 * n, n)
    B[n:, :] = Minv / w**2
    forced_pair, weights = None, ()
    if len(spec.meshes) > 1 or spec.nonlinearity is not None:
        forced_pair, weights = _forced(spec, full, red, Minv, to_state)
    if len(spec.meshes) > 1:
        slopes = [_slope(mesh, d) for mesh, d in zip(spec.meshes, red.mesh_coordinates)]
        jacobian = _assembled_jacobian(spec, red, Minv, slopes)
    else:
        jacobian = Matrix(rhs.jacobian(X))
    return StateEquation(
        state=X,
        mesh_force=forces[0],
        rhs=rhs,
        jacobian=jacobian,
        A_tau=Matrix(A),
        B_tau=Matrix(B),
        mesh_forces=forces,
        forced=forced_pair,
        weights=weights,
    )


def _state_rhs(red: ReducedSystem, Minv: Matrix, forces) -> Matrix:
    """X' = (x', M^-1 (F - N P - C x' - K x)) for the meshes' forces P (eqs 26-28): one mesh's
    force multiplies its column itself, several meshes' are a column."""
    x, xd = Matrix(red.coordinates), Matrix(red.velocities)
    mesh = forces[0] if len(forces) == 1 else Matrix(forces)
    return Matrix(
        [*xd, *(Minv * (red.force - red.mesh_column * mesh - red.damping * xd - red.stiffness * x))]
    )


def _forced(
    spec: ModelSpec, full: FullSystem, red: ReducedSystem, Minv: Matrix, to_state: dict
) -> tuple[tuple[Matrix, Matrix], tuple[sp.Symbol, ...]]:
    """The right-hand side and Jacobian with each mesh's f(delta_i) replaced by w_i (delta_i - o_i B_i),
    smooth in the state for fixed weights (w_i, o_i); a mesh without backlash keeps f = delta (w_i = 1,
    o_i = 0 by the caller). One mesh's Jacobian is differentiated, several meshes' assembled."""
    x, xd = Matrix(red.coordinates), Matrix(red.velocities)
    n_mesh = len(spec.meshes)
    # named as the generated C reads them, w[i] and w[n + i] (the C reserves the name w)
    w = tuple(sp.Symbol(f"w[{i}]", real=True) for i in range(n_mesh))
    o = tuple(sp.Symbol(f"w[{n_mesh + i}]", real=True) for i in range(n_mesh))
    forces = []
    for i, (mesh, force, (delta_s, _)) in enumerate(zip(spec.meshes, full.mesh_forces, full.mesh_symbols)):
        if mesh.nonlinearity is not None:
            branch = w[i] * (delta_s - o[i] * mesh.nonlinearity.half_backlash)
            force = force.xreplace({mesh.nonlinearity(delta_s): branch})
        forces.append(force.xreplace(to_state))
    rhs = _state_rhs(red, Minv, forces)
    if n_mesh == 1:
        return (rhs, Matrix(rhs.jacobian([*x, *xd]))), (*w, *o)
    slopes = [w[i] if mesh.nonlinearity is not None else sp.S.One for i, mesh in enumerate(spec.meshes)]
    return (rhs, _assembled_jacobian(spec, red, Minv, slopes)), (*w, *o)


def _slope(mesh, delta: sp.Expr) -> sp.Expr:
    """f'(delta) of a mesh's force law: 1 in contact, 0 in the backlash (1 without backlash)."""
    if mesh.nonlinearity is None:
        return sp.S.One
    B = mesh.nonlinearity.half_backlash
    return sp.Piecewise((1, delta > B), (1, delta < -B), (0, True))


def _assembled_jacobian(spec: ModelSpec, red: ReducedSystem, Minv: Matrix, slopes: list[sp.Expr]) -> Matrix:
    """d(dX/dt)/dX of several meshes, assembled rather than differentiated (sympy's diff of 40
    right-hand sides full of dead zones takes tens of seconds): the right-hand side is
    [x'; M^-1 (F - sum_i n_i (k_i f_i(delta_i) + c_i delta_i') - C x' - K x)] with delta_i = Gamma_i x,
    so its Jacobian is [[0, I], [-M^-1 (K + N D_k Gamma), -M^-1 (C + N D_c Gamma)]] with N the mesh
    columns, D_k = diag(k_i f_i'(delta_i)) and D_c = diag(c_i)."""
    x = list(red.coordinates)
    n = len(x)
    gamma = Matrix(list(red.mesh_coordinates)).jacobian(x)
    replace = _plain_symbols(spec)[0]
    D_k = sp.diag(*[_plain(m.stiffness, replace) * f for m, f in zip(spec.meshes, slopes)])
    D_c = sp.diag(*[m.damping for m in spec.meshes])
    col = red.mesh_column
    J = sp.zeros(2 * n, 2 * n)
    J[:n, n:] = sp.eye(n)
    J[n:, :n] = -Minv * (red.stiffness + col * D_k * gamma)
    J[n:, n:] = -Minv * (red.damping + col * D_c * gamma)
    return Matrix(J.applyfunc(sp.expand))


def _inverse(spec: ModelSpec, matrix: Matrix, what: str) -> Matrix:
    """matrix^-1, or the package's error (a model file's loader proves or checks it positive definite first)."""
    # the usual mass matrix is diagonal: sympy's elimination would take minutes on 40 coordinates
    if matrix.is_diagonal():
        if any(matrix[i, i] == 0 for i in range(matrix.rows)):
            raise DerivationError(
                f"model '{spec.name}': {what} is singular (its determinant is 0): every coordinate "
                "needs kinetic energy of its own"
            )
        return Matrix(sp.diag(*[1 / matrix[i, i] for i in range(matrix.rows)]))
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
        "mesh deflection": Matrix(list(red.mesh_coordinates)),
    }
    if state.forced is not None:
        matrices["rhs (forced)"], matrices["jacobian (forced)"] = state.forced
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
    for mesh in spec.meshes:
        described[mesh.name] = (mesh.description, mesh.unit)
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
