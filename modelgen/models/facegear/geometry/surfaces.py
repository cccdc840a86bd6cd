"""The tooth surfaces, derived with sympy and evaluated vectorised (numpy), lengths in mm.

Frames (eq 34): S_m is fixed, with the shaper axis along z_m through the origin and the face-gear
axis along y_m through the origin (shaft angle 90 deg); S_s turns with the shaper by phi_s about
z_m, S_2 with the face gear by phi_2 = phi_s N_s / N_g about y_m. The pinion axis is parallel to
the shaper's, moved along the face-gear axis by E = r_ps - r_p so that the pinion and the shaper
are in internal tangency (E = 0 when they are identical).

A flank is one side of a tooth space (eq 30, upper sign): the involute of base radius r_b with
theta_o (eq 32), optionally with a parabolic profile modification that removes
a (rho - rho_0)^2 along the normal, rho = r_b theta the roll length and rho_0 that of the pitch point.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import sympy as sp

# symbols shared by the expressions below
theta, u, theta_o, r_b, a_mod, rho_0 = sp.symbols("theta u theta_o r_b a rho_0", real=True)
phi_s, m_2s = sp.symbols("phi_s m_2s", real=True)
phi_1, phi_2, E = sp.symbols("phi_1 phi_2 E", real=True)
r_bs, theta_os = sp.symbols("r_bs theta_os", real=True)  # the shaper's r_b and theta_o


def rotation_z(angle) -> sp.Matrix:
    return sp.Matrix([[sp.cos(angle), -sp.sin(angle), 0], [sp.sin(angle), sp.cos(angle), 0], [0, 0, 1]])


def face_gear_frame(angle) -> sp.Matrix:
    """A(phi_2): S_m -> S_2, so that M_2s = A(phi_2) R_z(phi_s) is eq 34."""
    return sp.Matrix([[sp.cos(angle), 0, -sp.sin(angle)], [-sp.sin(angle), 0, -sp.cos(angle)], [0, 1, 0]])


def flank() -> tuple[sp.Matrix, sp.Matrix]:
    """Position and unit normal (into the space) of a modified involute flank (eqs 30-31)."""
    q = theta_o + theta
    r = sp.Matrix([r_b * (sp.sin(q) - theta * sp.cos(q)), -r_b * (sp.cos(q) + theta * sp.sin(q)), u])
    n = sp.Matrix([-sp.cos(q), -sp.sin(q), 0])
    r = r - a_mod * (r_b * theta - rho_0) ** 2 * n  # parabolic profile modification
    t = r.diff(theta).cross(r.diff(u))
    return r, t / sp.sqrt(t[0] ** 2 + t[1] ** 2)


@dataclass(frozen=True)
class Derivation:
    """The expressions the numeric functions are made of (kept for the tests and documents)."""

    flank_r: sp.Matrix
    flank_n: sp.Matrix
    meshing: sp.Expr  # f(u_s, theta_s, phi_s) = n_s . v_s2 (eq 33)
    meshing_u: sp.Expr  # its solution u_s(theta_s, phi_s)
    face_r: sp.Matrix  # r_2(theta_s, phi_s) (eq 33)
    face_n: sp.Matrix
    residual: sp.Matrix  # TCA: pinion and face gear share position and normal
    unknowns: tuple[sp.Symbol, ...]


@lru_cache(maxsize=1)
def derivation() -> Derivation:
    r, n = flank()
    shaper = {a_mod: 0, r_b: r_bs, theta_o: theta_os}
    r_shaper = r.subs(shaper)
    n_shaper = sp.Matrix(
        [-sp.cos(theta_os + theta), -sp.sin(theta_os + theta), 0]
    )  # eq 31 (the flank normal at a = 0)
    M2s = face_gear_frame(phi_s / m_2s) * rotation_z(phi_s)
    relative_velocity = (M2s * r_shaper).diff(phi_s)  # of the shaper over the gear, per unit phi_s
    meshing = sp.fu(
        ((M2s * n_shaper).T * relative_velocity)[0]
    )  # -> u cos(phi_s + theta + theta_os)/m_2s - r_bs
    (u_s,) = sp.solve(meshing, u)
    face_r = (M2s * r_shaper).subs(u, u_s)
    face_n = M2s * n_shaper
    # TCA unknowns: pinion flank (theta_1, u_1), face-gear flank (theta_s, phi_s), face-gear turn phi_2
    th1, u1, ths = sp.symbols("theta_1 u_1 theta_s", real=True)
    pinion = {theta: th1, u: u1}
    r1 = rotation_z(phi_1) * r.subs(pinion) + sp.Matrix([0, -E, 0])
    n1 = rotation_z(phi_1) * n.subs(pinion)
    A2 = face_gear_frame(phi_2).T
    r2 = A2 * face_r.subs(theta, ths)
    n2 = A2 * face_n.subs(theta, ths)
    residual = sp.Matrix([*(r1 - r2), n2[2], n1[0] * n2[1] - n1[1] * n2[0]])
    return Derivation(r, n, meshing, u_s, face_r, face_n, residual, (th1, u1, ths, phi_s, phi_2))


@dataclass(frozen=True)
class Flank:
    """Numbers of one flank: base radius, theta_o (eq 32), modification a (1/mm), rho_0."""

    r_b: float
    theta_o: float
    a: float = 0.0
    rho_0: float = 0.0


@lru_cache(maxsize=1)
def numeric():
    """Vectorised numpy functions of the derived expressions."""
    d = derivation()
    flank_args = (theta, u, r_b, theta_o, a_mod, rho_0)
    face_args = (theta, phi_s, r_bs, theta_os, m_2s)
    tca_args = (*d.unknowns, phi_1, r_b, theta_o, a_mod, rho_0, r_bs, theta_os, m_2s, E)
    res = d.residual
    jac = res.jacobian(sp.Matrix(d.unknowns))
    return {
        "flank_r": sp.lambdify(flank_args, list(d.flank_r), "numpy", cse=True),
        "flank_n": sp.lambdify(flank_args, list(d.flank_n), "numpy", cse=True),
        "meshing": sp.lambdify((u, theta, phi_s, r_bs, theta_os, m_2s), d.meshing, "numpy", cse=True),
        "meshing_u": sp.lambdify(face_args, d.meshing_u, "numpy", cse=True),
        "face_r": sp.lambdify(face_args, list(d.face_r), "numpy", cse=True),
        "face_n": sp.lambdify(face_args, list(d.face_n), "numpy", cse=True),
        "residual": sp.lambdify(tca_args, list(res), "numpy", cse=True),
        "jacobian": sp.lambdify(tca_args, jac.tolist(), "numpy", cse=True),
    }


def broadcast(values) -> np.ndarray:
    """Stack a lambdified vector result into an array (scalars broadcast)."""
    arrays = np.broadcast_arrays(*[np.asarray(v, dtype=float) for v in values])
    return np.stack(arrays, axis=0)
